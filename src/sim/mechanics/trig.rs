//! Trigonometry of the links: sin θ_i and cos θ_i of the absolute angles θ = L q, and
//! their update by angle addition, sin(θ + d) = sin θ cos d + cos θ sin d, with short
//! Taylor polynomials for the small increments of an integration step (exact to rounding
//! below the stated bounds). The kinematics ([`super::arm`]), the dynamics and the
//! closed-loop kernels ([`super::control`]) all start from a [`LinkTrig`], and
//! [`TrigCarrier`] carries it along an RK4 run: stage postures by angle addition from the
//! step's start, refreshed exactly every [`TRIG_REFRESH`] steps.

// Index loops here spell out the subscripts of the formulas they implement.
#![allow(clippy::needless_range_loop)]

use nalgebra::SVector;

use super::fused::{Madd, Plain};
use super::lanes::F2;

/// Sines and cosines of the absolute link angles θ_i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkTrig<const N: usize> {
    pub sin: [f64; N],
    pub cos: [f64; N],
}

impl<const N: usize> LinkTrig<N> {
    /// Evaluates the trigonometry of the absolute angles θ = L q.
    #[inline]
    pub fn new(q: &SVector<f64, N>) -> Self {
        let mut theta = [0.0; N];
        let mut acc = 0.0;
        for i in 0..N {
            acc += q[i];
            theta[i] = acc;
        }
        Self::from_angles(&theta)
    }

    /// Evaluates the trigonometry of given absolute angles θ.
    #[inline]
    pub fn from_angles(theta: &[f64; N]) -> Self {
        let mut sin = [0.0; N];
        let mut cos = [0.0; N];
        for i in 0..N {
            let (s, c) = theta[i].sin_cos();
            sin[i] = s;
            cos[i] = c;
        }
        LinkTrig { sin, cos }
    }

    /// The trigonometry of θ + L δq from that of θ (δq in relative joint angles);
    /// see [`LinkTrig::rotated`].
    #[inline(always)]
    pub fn advanced(&self, dq: &SVector<f64, N>) -> Self {
        let mut d = [0.0; N];
        let mut acc = 0.0;
        for i in 0..N {
            acc += dq[i];
            d[i] = acc;
        }
        self.rotated(&d)
    }

    /// The trigonometry of θ + d from that of θ (d in absolute angles), by the
    /// angle-addition formulas sin(θ + d) = sin θ cos d + cos θ sin d. Exact to rounding;
    /// cheap because the increments of an integration step are small: below
    /// [`TINY_ANGLE`] short Taylor polynomials suffice (see [`tiny_sin_cos`]).
    #[inline(always)]
    pub fn rotated(&self, d: &[f64; N]) -> Self {
        self.rotated_with::<Plain>(d)
    }

    /// [`LinkTrig::rotated`] in the rounding `A`.
    #[inline(always)]
    pub(crate) fn rotated_with<A: Madd>(&self, d: &[f64; N]) -> Self {
        // One test for all links keeps longer polynomials and library calls (and the
        // register spills a call forces) off the common path.
        if d.iter().all(|v| v.abs() < TINY_ANGLE) {
            self.added::<A>(&d.map(tiny_sin_cos_with::<A>))
        } else {
            self.rotated_large(d)
        }
    }

    /// The angle addition itself, from sin d and cos d.
    #[inline(always)]
    fn added<A: Madd>(&self, sc: &[(f64, f64); N]) -> Self {
        let mut sin = [0.0; N];
        let mut cos = [0.0; N];
        for i in 0..N {
            let (sd, cd) = sc[i];
            sin[i] = A::madd(self.cos[i], sd, self.sin[i] * cd);
            cos[i] = A::madd(-self.sin[i], sd, self.cos[i] * cd);
        }
        LinkTrig { sin, cos }
    }

    /// [`LinkTrig::rotated`] for the half-step offsets of RK4's middle stages, h/2 θ̇:
    /// below [`HALF_ANGLE`] the cosine needs one term less (see [`half_sin_cos`]);
    /// larger offsets take [`LinkTrig::rotated`].
    #[inline(always)]
    pub fn rotated_half(&self, d: &[f64; N]) -> Self {
        self.rotated_half_with::<Plain>(d)
    }

    /// [`LinkTrig::rotated_half`] in the rounding `A`.
    #[inline(always)]
    pub(crate) fn rotated_half_with<A: Madd>(&self, d: &[f64; N]) -> Self {
        if d.iter().all(|v| v.abs() < HALF_ANGLE) {
            self.added::<A>(&d.map(half_sin_cos_with::<A>))
        } else {
            self.rotated_with::<A>(d)
        }
    }

    #[cold]
    #[inline(never)]
    fn rotated_large(&self, d: &[f64; N]) -> Self {
        self.added::<Plain>(&d.map(small_sin_cos))
    }
}

/// The link trigonometry in the form a closed-loop evaluation holds it ([`LinkTrig`], or
/// lanes of it), carried along an RK4 run by [`TrigCarrier`].
pub(crate) trait CarriedTrig<const N: usize>: Copy {
    /// From the trigonometry of the links.
    fn exact(t: &LinkTrig<N>) -> Self;
    /// Back to the trigonometry of the links.
    fn link_trig(&self) -> LinkTrig<N>;
    /// See [`LinkTrig::rotated`].
    fn rotated(&self, d: &[f64; N]) -> Self;
    /// See [`LinkTrig::rotated_half`].
    fn rotated_half(&self, d: &[f64; N]) -> Self;

    /// [`CarriedTrig::rotated`] in the rounding `A`. By default the form's own rounding
    /// (the lane pairs of SSE2 have no fused multiply-add).
    #[inline(always)]
    fn rotated_with<A: Madd>(&self, d: &[f64; N]) -> Self {
        self.rotated(d)
    }

    /// [`CarriedTrig::rotated_half`] in the rounding `A` (see [`CarriedTrig::rotated_with`]).
    #[inline(always)]
    fn rotated_half_with<A: Madd>(&self, d: &[f64; N]) -> Self {
        self.rotated_half(d)
    }
}

impl<const N: usize> CarriedTrig<N> for LinkTrig<N> {
    #[inline(always)]
    fn exact(t: &LinkTrig<N>) -> Self {
        *t
    }

    #[inline(always)]
    fn link_trig(&self) -> LinkTrig<N> {
        *self
    }

    #[inline(always)]
    fn rotated(&self, d: &[f64; N]) -> Self {
        LinkTrig::rotated(self, d)
    }

    #[inline(always)]
    fn rotated_half(&self, d: &[f64; N]) -> Self {
        LinkTrig::rotated_half(self, d)
    }

    #[inline(always)]
    fn rotated_with<A: Madd>(&self, d: &[f64; N]) -> Self {
        LinkTrig::rotated_with::<A>(self, d)
    }

    #[inline(always)]
    fn rotated_half_with<A: Madd>(&self, d: &[f64; N]) -> Self {
        LinkTrig::rotated_half_with::<A>(self, d)
    }
}

/// Stepping a closed loop with RK4 while carrying the link trigonometry along:
/// stage postures are reached from the step's start by angle addition, and the start
/// of each step from the previous one, refreshed exactly every [`TRIG_REFRESH`] steps.
pub(crate) struct TrigCarrier<const N: usize, T: CarriedTrig<N>> {
    pub base: T,
    since_refresh: usize,
}

/// Steps between exact re-evaluations of the carried trigonometry.
pub const TRIG_REFRESH: usize = 64;

impl<const N: usize, T: CarriedTrig<N>> TrigCarrier<N, T> {
    /// Starts at absolute link angles θ.
    pub fn new(theta: &[f64; N]) -> Self {
        TrigCarrier {
            base: T::exact(&LinkTrig::from_angles(theta)),
            since_refresh: 0,
        }
    }

    /// The trigonometry at θ_base + d, the posture of RK4 stage `stage`; the middle
    /// stages are half steps (see [`LinkTrig::rotated_half`]).
    #[inline(always)]
    pub fn at(&self, stage: usize, d: &[f64; N]) -> T {
        self.at_with::<Plain>(stage, d)
    }

    /// [`TrigCarrier::at`] in the rounding `A`.
    #[inline(always)]
    pub fn at_with<A: Madd>(&self, stage: usize, d: &[f64; N]) -> T {
        if stage < 3 {
            self.base.rotated_half_with::<A>(d)
        } else {
            self.base.rotated_with::<A>(d)
        }
    }

    /// The trigonometry at the base, as a [`LinkTrig`].
    pub fn base_link_trig(&self) -> LinkTrig<N> {
        self.base.link_trig()
    }

    /// Moves the base by the increment `delta` of a step that ended at `theta_new`.
    #[inline(always)]
    pub fn advance(&mut self, theta_new: &[f64; N], delta: &[f64; N]) {
        self.advance_with::<Plain>(theta_new, delta);
    }

    /// [`TrigCarrier::advance`] in the rounding `A`.
    #[inline(always)]
    pub fn advance_with<A: Madd>(&mut self, theta_new: &[f64; N], delta: &[f64; N]) {
        self.since_refresh += 1;
        if self.since_refresh >= TRIG_REFRESH {
            self.refresh(theta_new);
        } else {
            self.base = self.base.rotated_with::<A>(delta);
        }
    }

    // Out of line: the library sin/cos calls would otherwise force the whole step's
    // registers onto the stack.
    #[cold]
    #[inline(never)]
    fn refresh(&mut self, theta: &[f64; N]) {
        self.base = T::exact(&LinkTrig::from_angles(theta));
        self.since_refresh = 0;
    }
}

/// Below this the Taylor polynomials of [`small_sin_cos`] are exact to rounding.
pub const SMALL_ANGLE: f64 = 0.0625;

/// Below this (2⁻⁷) the shorter polynomials of [`tiny_sin_cos`] are exact to rounding.
/// An RK4 stage of 1 ms moves a link by h·|θ̇|, a few mrad in the paper's task.
pub const TINY_ANGLE: f64 = 0.0078125;

/// sin and cos of an angle, by Taylor polynomials when |d| < 1/16 (sin to d⁷, cos to d⁸:
/// truncation below 5e-17) and by the library otherwise.
#[inline(always)]
pub fn small_sin_cos(d: f64) -> (f64, f64) {
    if d.abs() < SMALL_ANGLE {
        small_sin_cos_poly(d)
    } else {
        d.sin_cos()
    }
}

/// Below this (2⁻⁸) the polynomials of [`half_sin_cos`] are exact to rounding.
pub const HALF_ANGLE: f64 = 0.00390625;

/// sin and cos of |d| < 2⁻⁸: sin to d⁵ as in [`tiny_sin_cos`], cos to d⁴ (truncated
/// below d⁶/6! < 5e-18, a twentieth of an ulp of 1).
#[inline(always)]
pub fn half_sin_cos(d: f64) -> (f64, f64) {
    half_sin_cos_with::<Plain>(d)
}

/// [`half_sin_cos`] in the rounding `A`.
#[inline(always)]
pub(crate) fn half_sin_cos_with<A: Madd>(d: f64) -> (f64, f64) {
    let z = d * d;
    let s = A::madd(d * z, A::madd(z, TINY_S5, TINY_S3), d);
    let c = A::madd(z * z, TINY_C4, A::madd(TINY_C2, z, 1.0));
    (s, c)
}

/// [`half_sin_cos`] of two angles at once, in lane pairs.
#[inline(always)]
pub(crate) fn half_sin_cos_lanes(d: F2) -> (F2, F2) {
    let k = F2::splat;
    let z = d * d;
    let s = d + d * z * (k(TINY_S3) + z * k(TINY_S5));
    let c = (k(1.0) + k(TINY_C2) * z) + (z * z) * k(TINY_C4);
    (s, c)
}

/// sin and cos of |d| < 2⁻⁷ by Taylor polynomials, sin to d⁵ and cos to d⁶: the
/// truncation errors d⁷/7! < 4e-19 and d⁸/8! < 4e-22 are below half an ulp.
#[inline(always)]
pub fn tiny_sin_cos(d: f64) -> (f64, f64) {
    tiny_sin_cos_with::<Plain>(d)
}

/// [`tiny_sin_cos`] in the rounding `A`.
#[inline(always)]
pub(crate) fn tiny_sin_cos_with<A: Madd>(d: f64) -> (f64, f64) {
    // cos in Estrin's form, (1 + C2 z) + z² (C4 + C6 z): in RK4 the angle waits for the
    // previous stage, and this is a shorter chain than Horner's.
    let z = d * d;
    let s = A::madd(d * z, A::madd(z, TINY_S5, TINY_S3), d);
    let c = A::madd(
        z * z,
        A::madd(TINY_C6, z, TINY_C4),
        A::madd(TINY_C2, z, 1.0),
    );
    (s, c)
}

// Taylor coefficients of [`tiny_sin_cos`].
const TINY_S3: f64 = -1.0 / 6.0;
const TINY_S5: f64 = 1.0 / 120.0;
const TINY_C2: f64 = -0.5;
const TINY_C4: f64 = 1.0 / 24.0;
const TINY_C6: f64 = -1.0 / 720.0;

/// [`tiny_sin_cos`] of two angles at once, in lane pairs.
#[inline(always)]
pub(crate) fn tiny_sin_cos_lanes(d: F2) -> (F2, F2) {
    let k = F2::splat;
    let z = d * d;
    let s = d + d * z * (k(TINY_S3) + z * k(TINY_S5));
    let c = (k(1.0) + k(TINY_C2) * z) + (z * z) * (k(TINY_C4) + k(TINY_C6) * z);
    (s, c)
}

#[inline(always)]
fn small_sin_cos_poly(d: f64) -> (f64, f64) {
    // Taylor coefficients 1/k! (multiplications only: a division per term would cost more
    // than the rest of a dynamics evaluation).
    const S3: f64 = -1.0 / 6.0;
    const S5: f64 = 1.0 / 120.0;
    const S7: f64 = -1.0 / 5040.0;
    const C2: f64 = -0.5;
    const C4: f64 = 1.0 / 24.0;
    const C6: f64 = -1.0 / 720.0;
    const C8: f64 = 1.0 / 40_320.0;
    let z = d * d;
    let s = d + d * z * (S3 + z * (S5 + z * S7));
    let c = 1.0 + z * (C2 + z * (C4 + z * (C6 + z * C8)));
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::test_support::random_postures as postures;

    #[test]
    fn advanced_trig_equals_direct_evaluation() {
        // Both sides carry the rounding of θ = Σ q_i (|θ| ≤ 4π, a few ulps of 4π).
        for (q, dq) in postures(200, 21).iter().zip(postures(200, 22)) {
            for scale in [1e-6, 1e-3, 0.01, 0.05, 0.3] {
                let dq = dq * scale;
                let a = LinkTrig::new(q).advanced(&dq);
                let b = LinkTrig::new(&(q + dq));
                for i in 0..4 {
                    assert!(
                        (a.sin[i] - b.sin[i]).abs() < 8e-15,
                        "{scale}: {a:?} vs {b:?}"
                    );
                    assert!(
                        (a.cos[i] - b.cos[i]).abs() < 8e-15,
                        "{scale}: {a:?} vs {b:?}"
                    );
                }
            }
        }
        for d in [-0.0624f64, -0.03, 1e-9, 0.01, 0.0624] {
            let (s, c) = small_sin_cos(d);
            assert!(
                (s - d.sin()).abs() < 1e-16 && (c - d.cos()).abs() < 2e-16,
                "{d}"
            );
        }
        for d in [-0.0039f64, -0.002, -1e-7, 0.0, 3e-4, 0.0031, 0.0039] {
            let (s, c) = half_sin_cos(d);
            assert!(
                (s - d.sin()).abs() <= 3e-16 * d.abs() && (c - d.cos()).abs() < 2e-16,
                "{d}"
            );
        }
        for d in [-0.0078f64, -0.005, -1e-7, 0.0, 3e-4, 0.0031, 0.0078] {
            let (s, c) = tiny_sin_cos(d);
            assert!(
                (s - d.sin()).abs() <= 1e-16 * d.abs() && (c - d.cos()).abs() < 2e-16,
                "{d}"
            );
        }
    }
}
