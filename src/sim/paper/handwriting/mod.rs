//! Handwriting on a surface with pressing-force learning, Sections 7–8 (eqs. (58)–(77)).
//!
//! A 4-DOF arm ([`crate::sim::mechanics::spatial`], a proposed geometry) holds a pen on a
//! surface φ(x) = 0 ([`crate::sim::tools::surface`]) and learns to write a curve laid out
//! on it ([`crate::sim::task::handwriting`]) with a task-space PD loop in E³, a learned
//! tangential signal v_k and a learned pressing term σ_k.
//!
//! **Signs (a documented deviation from the printed equations).** As printed, (63)
//! `−f Jᵀn`, (76) `−Jᵀ(v_k + σ_k n)` and (77) do not fit together: they give f = −σ at
//! rest and make the v-update positive feedback (Section 5's eq. (41) uses +Jᵀv). We use,
//! with f ≥ 0 the surface's push on the pen:
//!
//! ```text
//! G q̈ + (½Ġ + S) q̇ + C0 q̇ + g(q) = u + f Jᵀ n,     φ(x(q)) = 0            (63)
//! u_k = g_c + Jᵀ[ −κ Δx − ζ √κ Δẋ + v_k − σ_k n ]                          (76)
//! v_{k+1} = v_k − Φ Δẋ_k,      σ_{k+1} = σ_k + ψ (f_d − f_k)                  (77)
//! ```
//!
//! Other misprints noted, not copied: the lost dots in (74); "(I4 − J⁺)g" in (66) reads as
//! (I − J⁺J)g. g_c is the gravity compensation (none, null-space (I − J⁺J)g, or full g).
//!
//! | file | what |
//! |---|---|
//! | [`contact`] | the constrained dynamics, f from a 1 × 1 Schur complement every RK4 stage (Baumgarte) |
//! | [`ideal`] | the ideal signal (74)–(75): v_d tangential, σ_d = f_d − nᵀF |
//! | [`trial`] | one trial of (76), the learning (77), the per-trial numbers |
//!
//! Trial 1 applies v_0 = P_t w0 and σ_0 = f_d − nᵀw0, where w0 = (J⁺(q⁰))ᵀ(g − g_c)(q⁰) is
//! the force that holds the arm still at q⁰ (zero with full compensation: v_0 = 0,
//! σ_0 = f_d), or v_0 = 0, σ_0 = f_d with `initial_feedforward = "zero"`.
//!
//! With rigid contact σ does not change the motion: shifting σ by δ shifts f by exactly δ,
//! so with Φ = 0 the force error contracts by (1 − ψ) per trial.

pub mod contact;
pub mod ideal;
pub mod trial;

use std::sync::Arc;

use nalgebra::Vector3;

use crate::sim::error::SimError;
use crate::sim::mechanics::gravity::InitialFeedforward;
use crate::sim::task::handwriting::{HandwritingSettings, HandwritingTask};
pub use contact::{Contact, closed_loop, constrained_motion, tangent_projector};
pub use ideal::{HandwritingIdeal, ideal_signal};
pub use trial::{HandwritingMetrics, HandwritingTrial, run_trial};

/// Most trials a run accepts.
pub const MAX_HANDWRITING_TRIALS: usize = 500;

/// A learning run: the task, its ideal signal, the signals for the next trial and the
/// trials so far.
#[derive(Debug, Clone)]
pub struct HandwritingRun {
    pub task: Arc<HandwritingTask>,
    pub ideal: Arc<HandwritingIdeal>,
    v: Vec<Vector3<f64>>,
    sigma: Vec<f64>,
    pub trials: Vec<HandwritingTrial>,
}

impl HandwritingRun {
    /// Validates the settings and computes the ideal signal.
    pub fn new(settings: &HandwritingSettings) -> Result<Self, SimError> {
        Self::from_task(Arc::new(HandwritingTask::new(settings)?))
    }

    /// A run of a validated task.
    pub fn from_task(task: Arc<HandwritingTask>) -> Result<Self, SimError> {
        let ideal = Arc::new(ideal_signal(&task)?);
        let (v, sigma) = initial_signals(&task);
        Ok(HandwritingRun {
            task,
            ideal,
            v,
            sigma,
            trials: Vec::new(),
        })
    }

    /// Runs the next trial and learns from it.
    pub fn step(&mut self) -> Result<&HandwritingTrial, SimError> {
        let k = self.trials.len() + 1;
        let rec = run_trial(&self.task, Some(&self.ideal), &self.v, &self.sigma, k)?;
        self.v = rec.v_next.iter().map(|p| Vector3::from(*p)).collect();
        self.sigma.clone_from(&rec.sigma_next);
        self.trials.push(rec);
        Ok(self.trials.last().expect("just pushed"))
    }

    /// Runs `n` more trials.
    pub fn run(&mut self, n: usize) -> Result<(), SimError> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    /// The metrics of every trial so far.
    pub fn metrics(&self) -> Vec<HandwritingMetrics> {
        self.trials.iter().map(|t| t.metrics).collect()
    }
}

/// v_0, σ_0 (see the module doc).
pub fn initial_signals(task: &HandwritingTask) -> (Vec<Vector3<f64>>, Vec<f64>) {
    let n = task.steps + 1;
    let hold = match task.initial_feedforward {
        InitialFeedforward::Zero => Vector3::zeros(),
        InitialFeedforward::Hold => {
            let ev = task.arm.eval(&task.q0, &nalgebra::Vector4::zeros());
            let g = task.arm.gravity_torque(&task.gravity, &task.q0);
            let r = g - contact::compensation_torque(task, &ev, &g);
            let j = &ev.jac;
            (j * j.transpose())
                .cholesky()
                .map_or(Vector3::zeros(), |c| c.solve(&(j * r)))
        }
    };
    let n0 = task.target_normal[0];
    let v0 = tangent_projector(&n0) * hold;
    let sigma = (0..n)
        .map(|i| task.pressing_force[i] - n0.dot(&hold))
        .collect();
    (vec![v0; n], sigma)
}

#[cfg(test)]
mod tests;
