//! The closed-loop evaluation in two parts, posture then velocity (`Kernel`), and the
//! carrying of the link trigonometry along an RK4 run (`TrigCarrier`): stage postures
//! by angle addition from the step's start, refreshed exactly every [`TRIG_REFRESH`] steps.

use nalgebra::Vector2;

use super::super::trig::LinkTrig;
use super::checks::state_ok;
use super::{ConstrainedPosture, CurvePoint, Plant, Posture, TaskPd};

/// A closed-loop evaluation in its two parts, posture then velocity (see [`Posture`]).
/// [`Plant`] implements it for any number of links, [`Plant4`](super::four_link::Plant4) in lane pairs
/// for four.
pub(crate) trait Kernel<const N: usize> {
    /// The link trigonometry as the kernel holds it.
    type Trig: Copy;
    /// The posture-dependent part of the tracking loop.
    type Posture: Copy;
    /// The posture-dependent part of the constrained motion.
    type Constrained: Copy;

    fn trig(t: &LinkTrig<N>) -> Self::Trig;
    fn link_trig(t: &Self::Trig) -> LinkTrig<N>;
    /// See [`LinkTrig::rotated`].
    fn rotated(t: &Self::Trig, d: &[f64; N]) -> Self::Trig;
    /// See [`LinkTrig::rotated_half`].
    fn rotated_half(t: &Self::Trig, d: &[f64; N]) -> Self::Trig;
    fn posture(&self, t: &Self::Trig) -> Self::Posture;
    /// H(θ) could be factored.
    fn factored(p: &Self::Posture) -> bool;
    /// The endpoint x(θ).
    fn endpoint(p: &Self::Posture) -> Vector2<f64>;
    /// [`state_ok`] at this posture.
    fn state_ok(p: &Self::Posture, q: &[f64; N], qd: &[f64; N]) -> bool;
    /// θ̈ and ẋ of the tracking loop, see [`Plant::tracking`].
    fn tracking(
        &self,
        pd: &TaskPd,
        kd: f64,
        p: &Self::Posture,
        w: &[f64; N],
        target: &CurvePoint,
        v: Vector2<f64>,
    ) -> ([f64; N], Vector2<f64>);

    fn constrained_posture(&self, t: &Self::Trig) -> Self::Constrained;
    fn base(cp: &Self::Constrained) -> &Self::Posture;
    /// H could be factored and J_θ H⁻¹ J_θᵀ is not singular.
    fn solvable(cp: &Self::Constrained) -> bool;
    /// θ̈ and v_d of the constrained motion, see [`Plant::constrained`].
    fn constrained(
        &self,
        cp: &Self::Constrained,
        w: &[f64; N],
        target: &CurvePoint,
    ) -> ([f64; N], Vector2<f64>);
}

impl<const N: usize> Kernel<N> for Plant<N> {
    type Trig = LinkTrig<N>;
    type Posture = Posture<N>;
    type Constrained = ConstrainedPosture<N>;

    #[inline(always)]
    fn trig(t: &LinkTrig<N>) -> LinkTrig<N> {
        *t
    }

    #[inline(always)]
    fn link_trig(t: &LinkTrig<N>) -> LinkTrig<N> {
        *t
    }

    #[inline(always)]
    fn rotated(t: &LinkTrig<N>, d: &[f64; N]) -> LinkTrig<N> {
        t.rotated(d)
    }

    #[inline(always)]
    fn rotated_half(t: &LinkTrig<N>, d: &[f64; N]) -> LinkTrig<N> {
        t.rotated_half(d)
    }

    #[inline(always)]
    fn posture(&self, t: &LinkTrig<N>) -> Posture<N> {
        Plant::posture(self, t)
    }

    #[inline(always)]
    fn factored(p: &Posture<N>) -> bool {
        p.ok
    }

    #[inline(always)]
    fn endpoint(p: &Posture<N>) -> Vector2<f64> {
        p.x
    }

    #[inline(always)]
    fn state_ok(p: &Posture<N>, q: &[f64; N], qd: &[f64; N]) -> bool {
        state_ok(q, qd, &p.jx, &p.jy)
    }

    #[inline(always)]
    fn tracking(
        &self,
        pd: &TaskPd,
        kd: f64,
        p: &Posture<N>,
        w: &[f64; N],
        target: &CurvePoint,
        v: Vector2<f64>,
    ) -> ([f64; N], Vector2<f64>) {
        Plant::tracking(self, pd, kd, p, w, target, v)
    }

    #[inline(always)]
    fn constrained_posture(&self, t: &LinkTrig<N>) -> ConstrainedPosture<N> {
        Plant::constrained_posture(self, t)
    }

    #[inline(always)]
    fn base(cp: &ConstrainedPosture<N>) -> &Posture<N> {
        &cp.p
    }

    #[inline(always)]
    fn solvable(cp: &ConstrainedPosture<N>) -> bool {
        cp.ok
    }

    #[inline(always)]
    fn constrained(
        &self,
        cp: &ConstrainedPosture<N>,
        w: &[f64; N],
        target: &CurvePoint,
    ) -> ([f64; N], Vector2<f64>) {
        let (theta_dd, vd, _) = Plant::constrained(self, cp, w, target);
        (theta_dd, vd)
    }
}

/// Stepping a closed loop with RK4 while carrying the link trigonometry along:
/// stage postures are reached from the step's start by angle addition, and the start
/// of each step from the previous one, refreshed exactly every [`TRIG_REFRESH`] steps.
pub(crate) struct TrigCarrier<const N: usize, K: Kernel<N>> {
    pub base: K::Trig,
    since_refresh: usize,
}

/// Steps between exact re-evaluations of the carried trigonometry.
pub const TRIG_REFRESH: usize = 64;

impl<const N: usize, K: Kernel<N>> TrigCarrier<N, K> {
    /// Starts at absolute link angles θ.
    pub fn new(theta: &[f64; N]) -> Self {
        TrigCarrier {
            base: K::trig(&LinkTrig::from_angles(theta)),
            since_refresh: 0,
        }
    }

    /// The trigonometry at θ_base + d, the posture of RK4 stage `stage`; the middle
    /// stages are half steps (see [`LinkTrig::rotated_half`]).
    #[inline(always)]
    pub fn at(&self, stage: usize, d: &[f64; N]) -> K::Trig {
        if stage < 3 {
            K::rotated_half(&self.base, d)
        } else {
            K::rotated(&self.base, d)
        }
    }

    /// The trigonometry at the base, as a [`LinkTrig`].
    pub fn base_link_trig(&self) -> LinkTrig<N> {
        K::link_trig(&self.base)
    }

    /// Moves the base by the increment `delta` of a step that ended at `theta_new`.
    #[inline(always)]
    pub fn advance(&mut self, theta_new: &[f64; N], delta: &[f64; N]) {
        self.since_refresh += 1;
        if self.since_refresh >= TRIG_REFRESH {
            self.refresh(theta_new);
        } else {
            self.base = K::rotated(&self.base, delta);
        }
    }

    // Out of line: the library sin/cos calls would otherwise force the whole step's
    // registers onto the stack.
    #[cold]
    #[inline(never)]
    fn refresh(&mut self, theta: &[f64; N]) {
        self.base = K::trig(&LinkTrig::from_angles(theta));
        self.since_refresh = 0;
    }
}
