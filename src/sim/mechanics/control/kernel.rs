//! The closed-loop evaluation in two parts, posture then velocity (`Kernel`); the link
//! trigonometry it holds is carried along an RK4 run by [`TrigCarrier`].

use nalgebra::Vector2;

use super::super::trig::{CarriedTrig, LinkTrig};
use super::checks::state_ok;
use super::{ConstrainedPosture, CurvePoint, Plant, Posture, TaskPd};

/// A closed-loop evaluation in its two parts, posture then velocity (see [`Posture`]).
/// [`Plant`] implements it for any number of links, [`Plant4`](super::four_link::Plant4) in lane pairs
/// for four.
pub(crate) trait Kernel<const N: usize> {
    /// The link trigonometry as the kernel holds it.
    type Trig: CarriedTrig<N>;
    /// The posture-dependent part of the tracking loop.
    type Posture: Copy;
    /// The posture-dependent part of the constrained motion.
    type Constrained: Copy;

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
