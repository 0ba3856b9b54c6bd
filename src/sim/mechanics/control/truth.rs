//! The kernel of a true arm that is not the model in ways the feedforward cannot stand
//! for: link lengths that differ (the controller maps its force through the Jacobian of
//! the *nominal* lengths, J_c, while the arm moves with its own J), and a force field on
//! the endpoint that depends on its velocity (the curl field). A constant force per
//! trial rides along. Any other difference (masses, centres of mass, inertias, damping)
//! and every other disturbance run on the ordinary kernels with a changed plant and a
//! changed feedforward.
//!
//! Tracking: H θ̈ = −h − L⁻ᵀ C0 q̇ + J_cᵀ (v − κ Δx − ζ1 √κ Δẋ) + Jᵀ F(ẋ),
//! F(ẋ) = F0 + B (ẏ, −ẋ). The constrained motion of the true arm (its ideal signal):
//! J θ̈ = ẍ_d − J̇ θ̇ with v_d entering through J_c, so v_d = (J H⁻¹ J_cᵀ)⁻¹ (ẍ_d − J̇θ̇ − J z),
//! z = H⁻¹ (−h − L⁻ᵀ C0 q̇ + Jᵀ F).

use nalgebra::Vector2;

use super::super::trig::LinkTrig;
use super::checks::state_ok;
use super::kernel::Kernel;
use super::{CurvePoint, Plant, Posture, TaskPd, inverse_2x2, j_times_columns};

/// A true arm with the controller's Jacobian and an endpoint force field, on the generic
/// kernel.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TrueKernel<'a, const N: usize> {
    /// The true arm's dynamics.
    pub plant: &'a Plant<N>,
    /// The link lengths the controller believes (`None`: the true ones).
    pub control_lengths: Option<[f64; N]>,
    /// A constant force on the endpoint [N].
    pub force: Vector2<f64>,
    /// The curl field's gain B [N·s/m].
    pub curl: f64,
}

/// A [`Posture`] with the columns of the controller's Jacobian.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TruePosture<const N: usize> {
    p: Posture<N>,
    cjx: [f64; N],
    cjy: [f64; N],
}

/// A [`TruePosture`] with H⁻¹ J_cᵀ and (J H⁻¹ J_cᵀ)⁻¹.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TrueConstrained<const N: usize> {
    p: TruePosture<N>,
    yx: [f64; N],
    yy: [f64; N],
    m_inv: [[f64; 2]; 2],
    ok: bool,
}

impl<const N: usize> TrueKernel<'_, N> {
    /// The generalised force of the passive terms and of the endpoint force field at
    /// endpoint velocity `xd`.
    #[inline(always)]
    fn world_force(&self, p: &Posture<N>, w: &[f64; N], xd: Vector2<f64>) -> [f64; N] {
        let mut tau = self.plant.passive_force(p, w);
        let f = self.force + Vector2::new(xd.y, -xd.x) * self.curl;
        for j in 0..N {
            tau[j] += p.jx[j] * f.x + p.jy[j] * f.y;
        }
        tau
    }
}

impl<const N: usize> Kernel<N> for TrueKernel<'_, N> {
    type Trig = LinkTrig<N>;
    type Posture = TruePosture<N>;
    type Constrained = TrueConstrained<N>;

    #[inline(always)]
    fn posture(&self, t: &LinkTrig<N>) -> TruePosture<N> {
        let p = self.plant.posture(t);
        let (cjx, cjy) = match &self.control_lengths {
            Some(l) => (
                std::array::from_fn(|i| -l[i] * t.sin[i]),
                std::array::from_fn(|i| l[i] * t.cos[i]),
            ),
            None => (p.jx, p.jy),
        };
        TruePosture { p, cjx, cjy }
    }

    #[inline(always)]
    fn factored(p: &TruePosture<N>) -> bool {
        p.p.ok
    }

    #[inline(always)]
    fn endpoint(p: &TruePosture<N>) -> Vector2<f64> {
        p.p.x
    }

    #[inline(always)]
    fn state_ok(p: &TruePosture<N>, q: &[f64; N], qd: &[f64; N]) -> bool {
        state_ok(q, qd, &p.p.jx, &p.p.jy)
    }

    #[inline(always)]
    fn tracking(
        &self,
        pd: &TaskPd,
        kd: f64,
        tp: &TruePosture<N>,
        w: &[f64; N],
        target: &CurvePoint,
        v: Vector2<f64>,
    ) -> ([f64; N], Vector2<f64>) {
        let p = &tp.p;
        let xd = Plant::endpoint_velocity(p, w);
        let mut tau = self.world_force(p, w, xd);
        let f = v - (p.x - target.x) * pd.stiffness - (xd - target.xd) * kd;
        for j in 0..N {
            tau[j] += tp.cjx[j] * f.x + tp.cjy[j] * f.y;
        }
        (p.chol.solve(tau), xd)
    }

    #[inline(always)]
    fn constrained_posture(&self, t: &LinkTrig<N>) -> TrueConstrained<N> {
        let tp = Kernel::<N>::posture(self, t);
        let p = &tp.p;
        let yx = p.chol.solve(tp.cjx);
        let yy = p.chol.solve(tp.cjy);
        let (m_inv, invertible) = inverse_2x2(&j_times_columns(&p.jx, &p.jy, &yx, &yy));
        TrueConstrained {
            ok: p.ok & invertible,
            p: tp,
            yx,
            yy,
            m_inv,
        }
    }

    #[inline(always)]
    fn base(cp: &TrueConstrained<N>) -> &TruePosture<N> {
        &cp.p
    }

    #[inline(always)]
    fn solvable(cp: &TrueConstrained<N>) -> bool {
        cp.ok
    }

    #[inline(always)]
    fn constrained(
        &self,
        cp: &TrueConstrained<N>,
        w: &[f64; N],
        target: &CurvePoint,
    ) -> ([f64; N], Vector2<f64>) {
        let p = &cp.p.p;
        let xd = Plant::endpoint_velocity(p, w);
        let z = p.chol.solve(self.world_force(p, w, xd));
        // ẍ_d − J̇θ̇ − J H⁻¹ τ, as in Plant::constrained.
        let mut a = target.xdd;
        for i in 0..N {
            let w2 = w[i] * w[i];
            a.x += w2 * p.jy[i] - p.jx[i] * z[i];
            a.y -= w2 * p.jx[i] + p.jy[i] * z[i];
        }
        let mi = &cp.m_inv;
        let vd = Vector2::new(
            mi[0][0] * a.x + mi[0][1] * a.y,
            mi[1][0] * a.x + mi[1][1] * a.y,
        );
        let theta_dd: [f64; N] = std::array::from_fn(|i| z[i] + cp.yx[i] * vd.x + cp.yy[i] * vd.y);
        (theta_dd, vd)
    }
}
