//! The arm with its pen on the surface: index-1 constrained dynamics, Baumgarte-stabilised,
//! the contact force solved in every RK4 stage by a 1 × 1 Schur complement:
//!
//! ```text
//! G q̈ + (½Ġ + S) q̇ + C0 q̇ + g(q) = u + f Jᵀ n,        φ(x(q)) = 0
//! a0 = G⁻¹(u − h − C0 q̇ − g),   b = G⁻¹ Jᵀ n
//! γ  = −ẋᵀ H ẋ − nᵀ J̇q̇ − (2/T_s) nᵀẋ − φ/T_s²
//! f  = (γ − nᵀ J a0) / (nᵀ J b),   q̈ = a0 + f b
//! ```
//!
//! so that φ̈ + (2/T_s) φ̇ + φ/T_s² = 0 (critically damped drift). f ≥ 0 is the surface
//! pushing on the pen; the contact is bilateral, as in the paper: a negative f ("the pen
//! would lift") is reported, not switched to another model.

use nalgebra::{Cholesky, Matrix3, Matrix3x4, U3, Vector3, Vector4};

use crate::sim::error::SimError;
use crate::sim::mechanics::gravity::Compensation;
use crate::sim::mechanics::spatial::SpatialEval;
use crate::sim::task::handwriting::{HandwritingTask, SpacePoint};
use crate::sim::tools::surface::SurfaceLocal;

/// One evaluation of the constrained arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// q̈ [rad/s²].
    pub qdd: Vector4<f64>,
    /// The contact force f [N] (≥ 0: the surface pushes on the pen).
    pub force: f64,
    /// The pen tip x(q) [m] and its velocity ẋ = J q̇ [m/s].
    pub x: Vector3<f64>,
    pub x_dot: Vector3<f64>,
    /// φ, n, H at x.
    pub local: SurfaceLocal,
}

/// G factored: G11 and the Cholesky factor of the pitch block.
pub(crate) struct InertiaSolve {
    g11: f64,
    pitch: Cholesky<f64, U3>,
}

impl InertiaSolve {
    pub fn new(ev: &SpatialEval, t: f64) -> Result<Self, SimError> {
        let pitch = ev.g_pitch.cholesky().ok_or_else(|| SimError::Diverged {
            t,
            what: "the inertia matrix is not positive definite (non-finite state)".into(),
        })?;
        if ev.g11.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return Err(SimError::Diverged {
                t,
                what: "the yaw inertia G11 is not positive".into(),
            });
        }
        Ok(InertiaSolve { g11: ev.g11, pitch })
    }

    /// G⁻¹ r.
    pub fn solve(&self, r: &Vector4<f64>) -> Vector4<f64> {
        let p = self.pitch.solve(&Vector3::new(r[1], r[2], r[3]));
        Vector4::new(r[0] / self.g11, p[0], p[1], p[2])
    }

    /// G⁻¹ Jᵀ (4 × 3).
    pub fn solve_jt(&self, j: &Matrix3x4<f64>) -> nalgebra::Matrix4x3<f64> {
        let jt = j.transpose();
        let mut out = nalgebra::Matrix4x3::zeros();
        for c in 0..3 {
            out.set_column(c, &self.solve(&jt.column(c).into_owned()));
        }
        out
    }
}

/// The joint torque the controller feeds forward against gravity, g_c.
pub(crate) fn compensation_torque(
    task: &HandwritingTask,
    ev: &SpatialEval,
    g: &Vector4<f64>,
) -> Vector4<f64> {
    match task.compensation {
        Compensation::None => Vector4::zeros(),
        Compensation::Full => *g,
        Compensation::NullSpace => {
            // (I − J⁺J) g with J⁺ = Jᵀ(JJᵀ)⁻¹.
            let j = &ev.jac;
            match (j * j.transpose()).cholesky() {
                Some(c) => g - j.transpose() * c.solve(&(j * g)),
                None => *g,
            }
        }
    }
}

/// The constrained acceleration and the contact force for a joint torque `u` (every
/// torque but gravity, damping and the contact), with `ev` = the arm at (q, q̇) and `g`
/// the gravity torque there.
pub(crate) fn contact_with(
    task: &HandwritingTask,
    ev: &SpatialEval,
    qd: &Vector4<f64>,
    u: &Vector4<f64>,
    g: &Vector4<f64>,
    local: SurfaceLocal,
    t: f64,
) -> Result<Contact, SimError> {
    let x_dot = ev.jac * qd;
    let n = local.normal;
    let inertia = InertiaSolve::new(ev, t)?;
    let damping = task.arm.damping_torque(task.zeta0, qd);
    let a0 = inertia.solve(&(u - ev.velocity - damping - g));
    let jtn = ev.jac.transpose() * n;
    let b = inertia.solve(&jtn);
    let t_s = task.stabilisation_time;
    let gamma = -x_dot.dot(&(local.hessian * x_dot))
        - n.dot(&ev.jdot_qdot)
        - 2.0 / t_s * n.dot(&x_dot)
        - local.phi / (t_s * t_s);
    let schur = jtn.dot(&b);
    if schur.is_nan() || schur <= 1e-12 {
        return Err(SimError::SingularJacobian {
            t,
            sigma_min: schur.max(0.0).sqrt(),
            limit: 1e-6,
        });
    }
    let force = (gamma - jtn.dot(&a0)) / schur;
    Ok(Contact {
        qdd: a0 + b * force,
        force,
        x: ev.x,
        x_dot,
        local,
    })
}

/// The constrained arm under a joint torque `u` (gravity and damping are the arm's own).
pub fn constrained_motion(
    task: &HandwritingTask,
    q: &Vector4<f64>,
    qd: &Vector4<f64>,
    u: &Vector4<f64>,
    t: f64,
) -> Result<Contact, SimError> {
    let ev = task.arm.eval(q, qd);
    let g = ev.gravity_torque(&task.gravity);
    let local = task.surface.local(&ev.x);
    contact_with(task, &ev, qd, u, &g, local, t)
}

/// The closed loop of eq. (76) with the signs of this module's parent:
/// u = g_c + Jᵀ[−κ Δx − ζ√κ Δẋ + v − σ n].
pub fn closed_loop(
    task: &HandwritingTask,
    q: &Vector4<f64>,
    qd: &Vector4<f64>,
    target: &SpacePoint,
    v: &Vector3<f64>,
    sigma: f64,
    t: f64,
) -> Result<Contact, SimError> {
    let ev = task.arm.eval(q, qd);
    let g = ev.gravity_torque(&task.gravity);
    let x_dot = ev.jac * qd;
    let local = task.surface.local(&ev.x);
    let n = local.normal;
    let kappa = task.stiffness;
    let force =
        -(ev.x - target.x) * kappa - (x_dot - target.xd) * (task.damping_ratio * kappa.sqrt()) + v
            - n * sigma;
    let u = compensation_torque(task, &ev, &g) + ev.jac.transpose() * force;
    contact_with(task, &ev, qd, &u, &g, local, t)
}

/// P_t = I − n nᵀ.
pub fn tangent_projector(n: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::identity() - n * n.transpose()
}
