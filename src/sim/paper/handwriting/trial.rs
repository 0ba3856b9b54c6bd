//! One trial of eq. (76) and the learning of eq. (77), with the signs of the parent module:
//! v_{k+1}(t_i) = v_k(t_i) − Φ Δẋ_k(t_i),  σ_{k+1}(t_i) = σ_k(t_i) + ψ (f_d(t_i) − f_k(t_i)).
//! Between samples the signals are interpolated linearly (RK4's midpoint stages use the
//! mean of the neighbouring samples), as in the planar learning.

use nalgebra::{Vector3, Vector4};
use serde::{Deserialize, Serialize};

use super::contact::{Contact, closed_loop, tangent_projector};
use super::ideal::HandwritingIdeal;
use crate::sim::error::SimError;
use crate::sim::mechanics::integrate::{State, half_step_index, rk4_step};
use crate::sim::task::handwriting::HandwritingTask;

/// The per-trial numbers of the issue (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct HandwritingMetrics {
    /// Trial k, from 1.
    pub trial: usize,
    /// RMS and max over time of ‖P_t (x_k − x_d)‖ [m].
    pub rms_tangential_err: f64,
    pub max_tangential_err: f64,
    /// RMS and max over time of |f_k − f_d| [N].
    pub rms_force_err: f64,
    pub max_force_err: f64,
    /// min over time of f_k [N].
    pub min_force: f64,
    /// Fraction of samples with f_k < 0 ("the pen would lift").
    pub lift_fraction: f64,
    /// max over time of |φ(x_k)| [m] (contact drift).
    pub max_phi: f64,
    /// RMS over time of ‖P_t v_{k+1} − v_d‖ for the signal learned from this trial [N].
    pub rms_v_err: f64,
    /// RMS over time of |σ_{k+1} − nᵀv_{k+1} − σ_d| [N].
    pub rms_sigma_err: f64,
    /// RMS over time of ‖q_k − q_d‖ [rad].
    pub rms_q_err: f64,
}

/// The time series of one trial at t_i = i dt.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HandwritingTrial {
    pub q: Vec<[f64; 4]>,
    pub x: Vec<[f64; 3]>,
    pub x_dot: Vec<[f64; 3]>,
    /// f_k(t_i) [N].
    pub force: Vec<f64>,
    /// φ(x_k(t_i)) [m].
    pub phi: Vec<f64>,
    /// The signals applied, v_k and σ_k.
    pub v: Vec<[f64; 3]>,
    pub sigma: Vec<f64>,
    /// The signals learned for the next trial.
    pub v_next: Vec<[f64; 3]>,
    pub sigma_next: Vec<f64>,
    pub metrics: HandwritingMetrics,
}

#[inline]
fn at_stage<T: Copy + std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T>>(
    a: T,
    b: T,
    stage: usize,
) -> T {
    match stage {
        0 => a,
        3 => b,
        _ => (a + b) * 0.5,
    }
}

/// Runs one trial with the signals `v`, `sigma` (one sample per time step) and learns the
/// next ones.
pub fn run_trial(
    task: &HandwritingTask,
    ideal: Option<&HandwritingIdeal>,
    v: &[Vector3<f64>],
    sigma: &[f64],
    trial: usize,
) -> Result<HandwritingTrial, SimError> {
    let n = task.steps;
    assert!(
        v.len() == n + 1 && sigma.len() == n + 1,
        "one sample per step"
    );
    let dt = task.dt;
    let mut rec = HandwritingTrial {
        q: Vec::with_capacity(n + 1),
        x: Vec::with_capacity(n + 1),
        x_dot: Vec::with_capacity(n + 1),
        force: Vec::with_capacity(n + 1),
        phi: Vec::with_capacity(n + 1),
        v_next: Vec::with_capacity(n + 1),
        sigma_next: Vec::with_capacity(n + 1),
        ..HandwritingTrial::default()
    };
    let mut s = State::at_rest(task.q0);
    let record = |c: &Contact, s: &State<4>, rec: &mut HandwritingTrial| {
        rec.q.push(s.q.into());
        rec.x.push(c.x.into());
        rec.x_dot.push(c.x_dot.into());
        rec.force.push(c.force);
        rec.phi.push(c.local.phi);
    };
    for i in 0..=n {
        let t = i as f64 * dt;
        let c0 = closed_loop(task, &s.q, &s.qd, &task.target[2 * i], &v[i], sigma[i], t)?;
        // φ at the state the step reached (evaluated with it, not again).
        if c0.local.phi.abs() > 0.01 {
            return Err(SimError::Diverged {
                t,
                what: format!("the pen left the surface by φ = {:.3e} m", c0.local.phi),
            });
        }
        record(&c0, &s, &mut rec);
        if i == n {
            break;
        }
        let (v0, v1, s0, s1) = (v[i], v[i + 1], sigma[i], sigma[i + 1]);
        let mut first = Some(c0.qdd);
        s = rk4_step(&s, dt, |stage, q, qd| {
            if stage == 0
                && let Some(a) = first.take()
            {
                return Ok(a);
            }
            let j = half_step_index(i, stage);
            let tj = 0.5 * dt * j as f64;
            closed_loop(
                task,
                q,
                qd,
                &task.target[j],
                &at_stage(v0, v1, stage),
                at_stage(s0, s1, stage),
                tj,
            )
            .map(|c| c.qdd)
        })?;
        if !s.is_finite() {
            return Err(SimError::Diverged {
                t: t + dt,
                what: "the state is not finite".into(),
            });
        }
    }
    // Learning, eq. (77).
    let phi_gain = task.learning_gain;
    let psi = task.force_gain;
    for i in 0..=n {
        let xd = Vector3::from(rec.x_dot[i]) - task.target[2 * i].xd;
        rec.v_next.push((v[i] - phi_gain * xd).into());
        rec.sigma_next
            .push(sigma[i] + psi * (task.pressing_force[i] - rec.force[i]));
    }
    rec.v = v.iter().map(|p| (*p).into()).collect();
    rec.sigma = sigma.to_vec();
    rec.metrics = metrics(task, ideal, &rec, trial);
    Ok(rec)
}

fn rms(sum_sq: f64, n: usize) -> f64 {
    (sum_sq / n.max(1) as f64).sqrt()
}

/// The numbers of a trial.
fn metrics(
    task: &HandwritingTask,
    ideal: Option<&HandwritingIdeal>,
    rec: &HandwritingTrial,
    trial: usize,
) -> HandwritingMetrics {
    let count = rec.x.len();
    let mut m = HandwritingMetrics {
        trial,
        min_force: f64::INFINITY,
        ..Default::default()
    };
    let (mut et, mut ef, mut ev, mut es, mut eq) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut lifts = 0usize;
    for i in 0..count {
        let n_d = task.target_normal[i];
        let e = Vector3::from(rec.x[i]) - task.target[2 * i].x;
        let tang = (e - n_d * n_d.dot(&e)).norm();
        et += tang * tang;
        m.max_tangential_err = m.max_tangential_err.max(tang);
        let fe = rec.force[i] - task.pressing_force[i];
        ef += fe * fe;
        m.max_force_err = m.max_force_err.max(fe.abs());
        m.min_force = m.min_force.min(rec.force[i]);
        lifts += usize::from(rec.force[i] < 0.0);
        m.max_phi = m.max_phi.max(rec.phi[i].abs());
        if let Some(id) = ideal {
            let n = Vector3::from(id.normal[i]);
            let v = Vector3::from(rec.v_next[i]);
            let dv = (tangent_projector(&n) * v - Vector3::from(id.v[i])).norm();
            ev += dv * dv;
            let ds = rec.sigma_next[i] - n.dot(&v) - id.sigma[i];
            es += ds * ds;
            let dq = (Vector4::from(rec.q[i]) - Vector4::from(id.q[i])).norm();
            eq += dq * dq;
        }
    }
    m.rms_tangential_err = rms(et, count);
    m.rms_force_err = rms(ef, count);
    m.lift_fraction = lifts as f64 / count.max(1) as f64;
    if ideal.is_some() {
        m.rms_v_err = rms(ev, count);
        m.rms_sigma_err = rms(es, count);
        m.rms_q_err = rms(eq, count);
    } else {
        m.rms_v_err = f64::NAN;
        m.rms_sigma_err = f64::NAN;
        m.rms_q_err = f64::NAN;
    }
    m
}
