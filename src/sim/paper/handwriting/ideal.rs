//! The ideal signal of eqs. (74)–(75) in constrained form (as for the planar ideal of
//! Section 4): from q(0) = q⁰ at rest, impose ẍ = ẍ_d and let F ∈ R³, the whole endpoint
//! force, be the multiplier:
//!
//! ```text
//! [G −Jᵀ; J 0] [q̈; F] = [−h − C0 q̇ − (g − g_c); ẍ_d − J̇q̇ − (2/T_s)(ẋ − ẋ_d) − (x − x_d)/T_s²]
//! ```
//!
//! (the last two terms only hold the rounding drift). Then v_d = (I − n nᵀ) F is the
//! tangential signal v_k should learn and σ_d = f_d − nᵀF the pressing term (eq. (75)):
//! with u = g_c + Jᵀ(v_d − σ_d n) the arm follows q_d with f = f_d. v and σ are unique only
//! up to (v + c n, σ + c), so learning is compared through P_t v_k and σ_k − nᵀv_k. The
//! paper's frame b = −ẋ/‖ẋ‖ is not used: it is undefined where ẋ_d = 0 (t = 0, T); only
//! the projector matters.

use nalgebra::{Vector3, Vector4};
use serde::Serialize;

use super::contact::{InertiaSolve, compensation_torque, tangent_projector};
use crate::sim::error::SimError;
use crate::sim::mechanics::integrate::{State, half_step_index, rk4_step};
use crate::sim::task::handwriting::HandwritingTask;

/// The ideal motion sampled at t_i = i dt.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct HandwritingIdeal {
    /// q_d(t_i) [rad].
    pub q: Vec<[f64; 4]>,
    /// q̇_d(t_i) [rad/s].
    pub q_dot: Vec<[f64; 4]>,
    /// q̈_d(t_i) [rad/s²].
    pub q_ddot: Vec<[f64; 4]>,
    /// x(q_d(t_i)) [m].
    pub x: Vec<[f64; 3]>,
    /// The endpoint force F(t_i) [N].
    pub force: Vec<[f64; 3]>,
    /// n(x(q_d(t_i))).
    pub normal: Vec<[f64; 3]>,
    /// v_d = P_t F [N].
    pub v: Vec<[f64; 3]>,
    /// σ_d = f_d − nᵀF [N].
    pub sigma: Vec<f64>,
    /// [min, max] of σ_d [N].
    pub sigma_d_range: [f64; 2],
    /// max ‖v_d‖ [N].
    pub v_max: f64,
}

/// q̈ and F of the constrained ideal motion at one stage.
fn ideal_stage(
    task: &HandwritingTask,
    q: &Vector4<f64>,
    qd: &Vector4<f64>,
    j: usize,
    t: f64,
) -> Result<(Vector4<f64>, Vector3<f64>), SimError> {
    let ev = task.arm.eval(q, qd);
    let g = ev.gravity_torque(&task.gravity);
    let r = ev.velocity + task.arm.damping_torque(task.zeta0, qd) + g
        - compensation_torque(task, &ev, &g);
    let inv = InertiaSolve::new(&ev, t)?;
    let ginv_r = inv.solve(&r);
    let ginv_jt = inv.solve_jt(&ev.jac);
    let m = ev.jac * ginv_jt;
    let target = &task.target[j];
    let x_dot = ev.jac * qd;
    let t_s = task.stabilisation_time;
    let a_star = target.xdd - (x_dot - target.xd) * (2.0 / t_s) - (ev.x - target.x) / (t_s * t_s);
    let rhs = a_star - ev.jdot_qdot + ev.jac * ginv_r;
    let chol = m.cholesky().ok_or(SimError::SingularJacobian {
        t,
        sigma_min: 0.0,
        limit: 1e-6,
    })?;
    let force = chol.solve(&rhs);
    Ok((ginv_jt * force - ginv_r, force))
}

/// Integrates the ideal motion (RK4 at the task's dt).
pub fn ideal_signal(task: &HandwritingTask) -> Result<HandwritingIdeal, SimError> {
    let n = task.steps;
    let dt = task.dt;
    let mut out = HandwritingIdeal {
        sigma_d_range: [f64::INFINITY, f64::NEG_INFINITY],
        ..HandwritingIdeal::default()
    };
    let mut s = State::at_rest(task.q0);
    for i in 0..=n {
        let t = i as f64 * dt;
        let (qdd, force) = ideal_stage(task, &s.q, &s.qd, 2 * i, t)?;
        let x = task.arm.tip(&s.q);
        let nrm = task.surface.gradient(&x);
        let v = tangent_projector(&nrm) * force;
        let sigma = task.pressing_force[i] - nrm.dot(&force);
        out.q.push(s.q.into());
        out.q_dot.push(s.qd.into());
        out.q_ddot.push(qdd.into());
        out.x.push(x.into());
        out.force.push(force.into());
        out.normal.push(nrm.into());
        out.v.push(v.into());
        out.sigma.push(sigma);
        out.sigma_d_range = [
            out.sigma_d_range[0].min(sigma),
            out.sigma_d_range[1].max(sigma),
        ];
        out.v_max = out.v_max.max(v.norm());
        if i == n {
            break;
        }
        s = rk4_step(&s, dt, |stage, q, qd| {
            let j = half_step_index(i, stage);
            ideal_stage(task, q, qd, j, t + 0.5 * dt * (j - 2 * i) as f64).map(|r| r.0)
        })?;
        if !s.is_finite() {
            return Err(SimError::Diverged {
                t,
                what: "the ideal motion is not finite".into(),
            });
        }
    }
    Ok(out)
}
