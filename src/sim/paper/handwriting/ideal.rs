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

use serde::Serialize;

use super::contact::{Loop, OnSurface, Stepper, on_surface, tangent_projector};
use crate::sim::error::SimError;
use crate::sim::mechanics::fused::Madd;
use crate::sim::mechanics::spatial::abs_to_relative;
use crate::sim::task::handwriting::HandwritingTask;
use crate::sim::tools::surface::Surface;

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

/// Integrates the ideal motion (RK4 at the task's dt).
pub fn ideal_signal(task: &HandwritingTask) -> Result<HandwritingIdeal, SimError> {
    on_surface(task, IdealLoop)
}

/// The time loop of the ideal motion, compiled for the task's surface (see [`on_surface`]).
struct IdealLoop;

impl OnSurface for IdealLoop {
    type Output = Result<HandwritingIdeal, SimError>;

    #[inline(always)]
    fn run<S: Surface + ?Sized, A: Madd>(
        self,
        l: &Loop<'_, S, A>,
    ) -> Result<HandwritingIdeal, SimError> {
        let task = l.task;
        let (n, dt) = (task.steps, task.dt);
        let mut out = HandwritingIdeal {
            sigma_d_range: [f64::INFINITY, f64::NEG_INFINITY],
            ..HandwritingIdeal::default()
        };
        let mut st = Stepper::at_rest(&task.q0);
        for i in 0..=n {
            let t = i as f64 * dt;
            let p = st.posture(l);
            let (acc, force) = l
                .ideal(&p, &st.w, &task.target[2 * i])
                .map_err(|f| f.at(t))?;
            let nrm = l.surface.gradient(&p.x);
            let v = tangent_projector(&nrm) * force;
            let sigma = task.pressing_force[i] - nrm.dot(&force);
            out.q.push(abs_to_relative(&st.a));
            out.q_dot.push(abs_to_relative(&st.w));
            out.q_ddot.push(abs_to_relative(&acc));
            out.x.push(p.x.into());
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
            st.step(
                l,
                i,
                &acc,
                #[inline(always)]
                |_, p, ws, j| l.ideal(p, ws, &task.target[j]).map(|r| r.0),
            )
            .map_err(|e| e.at(t, "the ideal motion"))?;
        }
        Ok(out)
    }
}
