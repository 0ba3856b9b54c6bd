//! Controllers in the task space, all acting through the Jacobian transpose.
//!
//! * Tracking with a feedforward, eq. (45):
//!   G q̈ + (½Ġ + S + C0) q̇ + Jᵀ (κ Δx + ζ1 √κ Δẋ) = Jᵀ v.
//! * The constrained motion that defines the ideal signal (Section 4): the endpoint
//!   follows x_d exactly and v_d is the force that makes it so.
//!
//! Both are evaluated in absolute link angles θ = L q, split into a posture part (what
//! depends on θ only: H(θ) ready to solve, the velocity-term coefficients, J_θ, x) and a
//! velocity part (what depends on θ̇). `Kernel` (in `control/kernel.rs`) is that split;
//! `Plant` implements it for any number of links and `Plant4` (in `control/four_link.rs`)
//! for the paper's four, two links per SSE2 register. The run loops (`paper::ilc`,
//! `paper::ideal`) are written once for any kernel (`KernelLoop`) and
//! `run_on_best_kernel` (in `control/dispatch.rs`) picks `Plant4` when N = 4 in the
//! horizontal plane, in its AVX2 build when the CPU has one; the tests check that the
//! kernels agree. The divergence tests of a run are in `control/checks.rs`.

// Index loops here spell out the subscripts of the formulas they implement.
#![allow(clippy::needless_range_loop)]

use nalgebra::Vector2;

use super::arm::Arm;
use super::gravity::Gravity;
use super::linalg::Cholesky;
use super::trig::LinkTrig;

// The children build on the types defined here (`Plant`, `Posture`, …); this file uses
// none of theirs but the checks, so the files import one another in one direction only.
pub mod checks;
pub(crate) mod dispatch;
pub(crate) mod four_link;
pub mod kernel;
pub(crate) mod truth;
pub use checks::{MAX_JOINT_SPEED, MIN_SIGMA_J};

/// x_d, ẋ_d and ẍ_d at one instant: the point the task-space controller tracks (the
/// desired trajectories of `task::curve` produce them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    pub x: Vector2<f64>,
    pub xd: Vector2<f64>,
    pub xdd: Vector2<f64>,
}

/// The task-space PD feedback of eq. (41)/(45): a stiffness κ [N/m] and a damping ratio ζ1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskPd {
    /// κ [N/m].
    pub stiffness: f64,
    /// ζ1 [–]; the damping gain is ζ1 √κ [N·s/m].
    pub damping_ratio: f64,
}

impl TaskPd {
    /// The damping gain ζ1 √κ.
    pub fn damping_gain(&self) -> f64 {
        self.damping_ratio * self.stiffness.sqrt()
    }
}

/// The endpoint position and velocity at a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndpointState {
    pub x: Vector2<f64>,
    pub x_dot: Vector2<f64>,
}

/// The precomputed, validated pieces every closed-loop evaluation needs.
#[derive(Debug, Clone)]
pub(crate) struct Plant<const N: usize> {
    pub arm: Arm<N>,
    /// Diagonal of C0 = ζ0 diag(c).
    pub c0: [f64; N],
    /// The vertical plane of Section 6; `None` for the horizontal plane.
    pub gravity: Option<Gravity<N>>,
}

/// What a closed-loop evaluation needs from the posture θ alone: the LDLᵀ factors of
/// H(θ), the velocity-term coefficients, the columns of J_θ and the endpoint.
///
/// Splitting an evaluation into this part and a velocity part lets RK4 overlap work:
/// the posture of stage s depends on the accelerations of stage s − 2 only, so it can be
/// built while stage s − 1 is still being solved.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Posture<const N: usize> {
    /// H(θ) = L D Lᵀ, with H_jk = a_jk cos(θ_j − θ_k).
    pub chol: Cholesky<N>,
    /// b_jk = a_jk sin(θ_j − θ_k) at `[j][k]` for j < k (the rest is unused): the velocity
    /// terms are h_j = Σ_k b_jk θ̇_k² with b_kj = −b_jk.
    pub b: [[f64; N]; N],
    /// The columns of J_θ = ∂x/∂θ: jx_i = −l_i sin θ_i, jy_i = l_i cos θ_i.
    pub jx: [f64; N],
    pub jy: [f64; N],
    /// The endpoint x(θ).
    pub x: Vector2<f64>,
    /// What gravity leaves after its compensation, in absolute angles (zeros without).
    pub gravity: [f64; N],
    /// Every pivot of H was positive and finite.
    pub ok: bool,
}

/// A [`Posture`] with what the constrained motion adds: H⁻¹ J_θᵀ and (J_θ H⁻¹ J_θᵀ)⁻¹.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ConstrainedPosture<const N: usize> {
    pub p: Posture<N>,
    /// The columns of H⁻¹ J_θᵀ.
    pub yx: [f64; N],
    pub yy: [f64; N],
    /// (J_θ H⁻¹ J_θᵀ)⁻¹, rows.
    pub m_inv: [[f64; 2]; 2],
    /// H was positive definite and J_θ H⁻¹ J_θᵀ is not singular.
    pub ok: bool,
}

/// J Y for the rows (jx, jy) of J and the columns (yx, yy) of Y: the 2 × 2 matrix
/// J H⁻¹ J_cᵀ of the constrained motion (rows).
#[inline(always)]
pub(crate) fn j_times_columns<const N: usize>(
    jx: &[f64; N],
    jy: &[f64; N],
    yx: &[f64; N],
    yy: &[f64; N],
) -> [[f64; 2]; 2] {
    let mut m = [[0.0; 2]; 2];
    for i in 0..N {
        m[0][0] += jx[i] * yx[i];
        m[0][1] += jx[i] * yy[i];
        m[1][0] += jy[i] * yx[i];
        m[1][1] += jy[i] * yy[i];
    }
    m
}

/// The inverse of a 2 × 2 matrix (rows) and whether it exists: a determinant that is
/// finite and not below 1e-300 in magnitude.
#[inline(always)]
pub(crate) fn inverse_2x2(m: &[[f64; 2]; 2]) -> ([[f64; 2]; 2], bool) {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let r = 1.0 / det;
    // |det| > 1e-300 rejects NaN and a singular matrix, r ≠ 0 an infinite det.
    let ok = (det.abs() > 1e-300) & (r.abs() > 0.0);
    (
        [[m[1][1] * r, -m[0][1] * r], [-m[1][0] * r, m[0][0] * r]],
        ok,
    )
}

impl<const N: usize> Plant<N> {
    pub fn new(arm: Arm<N>, zeta0: f64) -> Self {
        let c0 = std::array::from_fn(|i| zeta0 * arm.joint_damping[i]);
        Plant {
            arm,
            c0,
            gravity: None,
        }
    }

    /// The same plant in a vertical plane (`None`: horizontal).
    pub fn with_gravity(self, gravity: Option<Gravity<N>>) -> Self {
        Plant { gravity, ..self }
    }

    /// The posture-dependent part of the dynamics at link trigonometry `t`, in one pass
    /// over the link pairs.
    #[inline(always)]
    pub fn posture(&self, t: &LinkTrig<N>) -> Posture<N> {
        let a = &self.arm.a;
        let l = &self.arm.lengths;
        let mut hm = [[0.0; N]; N];
        let mut b = [[0.0; N]; N];
        for j in 0..N {
            hm[j][j] = a[j][j];
            for k in j + 1..N {
                let c = t.cos[j] * t.cos[k] + t.sin[j] * t.sin[k];
                let sn = t.sin[j] * t.cos[k] - t.cos[j] * t.sin[k];
                hm[k][j] = a[j][k] * c;
                b[j][k] = a[j][k] * sn;
            }
        }
        let jx: [f64; N] = std::array::from_fn(|i| -l[i] * t.sin[i]);
        let jy: [f64; N] = std::array::from_fn(|i| l[i] * t.cos[i]);
        let mut x = Vector2::zeros();
        for i in 0..N {
            x.x += jy[i];
            x.y -= jx[i];
        }
        let gravity = match &self.gravity {
            Some(g) => g.residual_force(t, &jx, &jy),
            None => [0.0; N],
        };
        let (chol, ok) = Cholesky::factor(hm);
        Posture {
            chol,
            b,
            jx,
            jy,
            x,
            gravity,
            ok,
        }
    }

    /// The passive generalised force in absolute angles at link velocities θ̇ = `w`:
    /// −h(θ, θ̇) − L⁻ᵀ C0 q̇ with q̇ = L⁻¹ θ̇ (the velocity terms of eq. (1) and the joint
    /// damping of eq. (14)), and what gravity leaves after its compensation (eq. (46)).
    #[inline(always)]
    pub(crate) fn passive_force(&self, p: &Posture<N>, w: &[f64; N]) -> [f64; N] {
        let qd: [f64; N] = std::array::from_fn(|i| if i == 0 { w[0] } else { w[i] - w[i - 1] });
        let w2: [f64; N] = std::array::from_fn(|i| w[i] * w[i]);
        let mut tau: [f64; N] = std::array::from_fn(|j| {
            let dn = if j + 1 < N {
                self.c0[j + 1] * qd[j + 1]
            } else {
                0.0
            };
            dn - self.c0[j] * qd[j] + p.gravity[j]
        });
        for j in 0..N {
            for k in j + 1..N {
                // h_j += b_jk θ̇_k², h_k −= b_jk θ̇_j².
                tau[j] -= p.b[j][k] * w2[k];
                tau[k] += p.b[j][k] * w2[j];
            }
        }
        tau
    }

    /// The endpoint velocity ẋ = J_θ θ̇.
    #[inline(always)]
    pub fn endpoint_velocity(p: &Posture<N>, w: &[f64; N]) -> Vector2<f64> {
        let mut xd = Vector2::zeros();
        for i in 0..N {
            xd.x += p.jx[i] * w[i];
            xd.y += p.jy[i] * w[i];
        }
        xd
    }

    /// Closed loop of eq. (45) with feedforward `v` towards the target point `target`, in
    /// absolute angles: H θ̈ = −h − L⁻ᵀ C0 q̇ + J_θᵀ (v − κ Δx − ζ1 √κ Δẋ).
    /// Returns θ̈ and the endpoint velocity; `p.ok` tells whether H could be factored.
    #[inline(always)]
    pub fn tracking(
        &self,
        pd: &TaskPd,
        kd: f64,
        p: &Posture<N>,
        w: &[f64; N],
        target: &CurvePoint,
        v: Vector2<f64>,
    ) -> ([f64; N], Vector2<f64>) {
        let xd = Self::endpoint_velocity(p, w);
        let mut tau = self.passive_force(p, w);
        let f = v - (p.x - target.x) * pd.stiffness - (xd - target.xd) * kd;
        for j in 0..N {
            tau[j] += p.jx[j] * f.x + p.jy[j] * f.y;
        }
        (p.chol.solve(tau), xd)
    }

    /// The posture-dependent part of the constrained motion: H⁻¹ J_θᵀ and the inverse of
    /// the 2 × 2 matrix J_θ H⁻¹ J_θᵀ.
    #[inline(always)]
    pub fn constrained_posture(&self, t: &LinkTrig<N>) -> ConstrainedPosture<N> {
        let p = self.posture(t);
        let yx = p.chol.solve(p.jx);
        let yy = p.chol.solve(p.jy);
        let (m_inv, invertible) = inverse_2x2(&j_times_columns(&p.jx, &p.jy, &yx, &yy));
        let ok = p.ok & invertible;
        ConstrainedPosture {
            p,
            yx,
            yy,
            m_inv,
            ok,
        }
    }

    /// The motion with the endpoint constrained to the curve, Section 4 in the form
    /// `[G −Jᵀ; J 0] [q̈; v_d] = [−(½Ġ + S) q̇ − C0 q̇; ẍ_d − J̇ q̇]` (eq. (21) with v = v_d,
    /// J q̇ = ẋ_d), in absolute angles. Returns θ̈, v_d and the endpoint velocity;
    /// `cp.ok` tells whether the system could be solved.
    #[inline(always)]
    pub fn constrained(
        &self,
        cp: &ConstrainedPosture<N>,
        w: &[f64; N],
        target: &CurvePoint,
    ) -> ([f64; N], Vector2<f64>, Vector2<f64>) {
        let p = &cp.p;
        let z = p.chol.solve(self.passive_force(p, w));
        // ẍ_d − J̇θ̇ − J_θ H⁻¹ τ, with J̇θ̇ = −Σ l_i θ̇_i² (cos θ_i, sin θ_i) = Σ θ̇_i² (−jy_i, jx_i).
        let mut a = target.xdd;
        let mut xd = Vector2::zeros();
        for i in 0..N {
            let w2 = w[i] * w[i];
            a.x += w2 * p.jy[i] - p.jx[i] * z[i];
            a.y -= w2 * p.jx[i] + p.jy[i] * z[i];
            xd.x += p.jx[i] * w[i];
            xd.y += p.jy[i] * w[i];
        }
        let mi = &cp.m_inv;
        let vd = Vector2::new(
            mi[0][0] * a.x + mi[0][1] * a.y,
            mi[1][0] * a.x + mi[1][1] * a.y,
        );
        let theta_dd: [f64; N] = std::array::from_fn(|i| z[i] + cp.yx[i] * vd.x + cp.yy[i] * vd.y);
        (theta_dd, vd, xd)
    }
}

#[cfg(test)]
mod tests;
