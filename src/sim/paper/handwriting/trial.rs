//! One trial of eq. (76) and the learning of eq. (77), with the signs of the parent module:
//! v_{k+1}(t_i) = v_k(t_i) − Φ Δẋ_k(t_i),  σ_{k+1}(t_i) = σ_k(t_i) + ψ (f_d(t_i) − f_k(t_i)).
//! Between samples the signals are interpolated linearly (RK4's midpoint stages use the
//! mean of the neighbouring samples), as in the planar learning.

use nalgebra::{Vector3, Vector4};
use serde::{Deserialize, Serialize};

use super::contact::{Loop, OnSurface, Stepper, on_surface};
use super::ideal::HandwritingIdeal;
use crate::sim::error::SimError;
use crate::sim::mechanics::fused::Madd;
use crate::sim::mechanics::spatial::abs_to_relative;
use crate::sim::task::handwriting::HandwritingTask;
use crate::sim::tools::random::XorShift;
use crate::sim::tools::surface::Surface;

/// The numbers of one trial (SI units).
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
    let noise = SensorNoise::draw(task, trial);
    // Noise on the measured x and ẋ enters the PD loop as a change of the feedforward,
    // as in the planar loop (`paper::world`).
    let applied: Vec<Vector3<f64>>;
    let v_loop = match &noise {
        Some(n) => {
            let kd = task.damping_ratio * task.stiffness.sqrt();
            applied = (0..=task.steps)
                .map(|i| v[i] - n.x[i] * task.stiffness - n.x_dot[i] * kd)
                .collect();
            &applied[..]
        }
        None => v,
    };
    on_surface(
        task,
        TrialLoop {
            v: v_loop,
            sigma,
            rec: &mut rec,
        },
    )?;
    // Learning, eq. (77), from what the sensors measured.
    let phi_gain = task.learning_gain;
    let psi = task.force_gain;
    match &noise {
        None => {
            let samples = task.target.iter().step_by(2).zip(&rec.x_dot).zip(v);
            rec.v_next.extend(samples.map(|((p, xd), v)| -> [f64; 3] {
                (v - phi_gain * (Vector3::from(*xd) - p.xd)).into()
            }));
            let forces = task.pressing_force.iter().zip(&rec.force).zip(sigma);
            rec.sigma_next
                .extend(forces.map(|((fd, f), s)| s + psi * (fd - f)));
        }
        Some(n) => {
            for i in 0..=task.steps {
                let dxd = Vector3::from(rec.x_dot[i]) + n.x_dot[i] - task.target[2 * i].xd;
                rec.v_next.push((v[i] - phi_gain * dxd).into());
                let f = rec.force[i] + n.force[i];
                rec.sigma_next
                    .push(sigma[i] + psi * (task.pressing_force[i] - f));
            }
        }
    }
    rec.v = v.iter().map(|p| (*p).into()).collect();
    rec.sigma = sigma.to_vec();
    rec.metrics = metrics(task, ideal, &rec, trial);
    Ok(rec)
}

/// The noise of one trial's sensors at each sample: on x [m], ẋ [m/s] and the pressing
/// force [N], fresh every trial, from the noise seed and the trial's number.
struct SensorNoise {
    x: Vec<Vector3<f64>>,
    x_dot: Vec<Vector3<f64>>,
    force: Vec<f64>,
}

impl SensorNoise {
    /// `None` without noise.
    fn draw(task: &HandwritingTask, trial: usize) -> Option<Self> {
        let s = &task.settings.noise;
        if s.is_off() {
            return None;
        }
        let mut rng = XorShift::stream(s.seed, HANDWRITING_NOISE, trial as u64);
        let n = task.steps + 1;
        let mut out = SensorNoise {
            x: Vec::with_capacity(n),
            x_dot: Vec::with_capacity(n),
            force: Vec::with_capacity(n),
        };
        for _ in 0..n {
            let (a, b) = rng.normal_pair();
            let (c, d) = rng.normal_pair();
            let (e, f) = rng.normal_pair();
            let (g, _) = rng.normal_pair();
            out.x.push(Vector3::new(a, b, c) * s.x);
            out.x_dot.push(Vector3::new(d, e, f) * s.x_dot);
            out.force.push(g * s.force);
        }
        Some(out)
    }
}

/// The stream of [`XorShift::stream`] handwriting's sensor noise is drawn from.
const HANDWRITING_NOISE: u64 = 4;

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
    let targets = task.target.iter().step_by(2).zip(&task.target_normal);
    let forces = task.pressing_force.iter().zip(&rec.force).zip(&rec.phi);
    for (((p, n_d), x), ((fd, f), phi)) in targets.zip(&rec.x).zip(forces) {
        let e = Vector3::from(*x) - p.x;
        let tang = (e - n_d * n_d.dot(&e)).norm();
        et += tang * tang;
        m.max_tangential_err = m.max_tangential_err.max(tang);
        let fe = f - fd;
        ef += fe * fe;
        m.max_force_err = m.max_force_err.max(fe.abs());
        m.min_force = m.min_force.min(*f);
        lifts += usize::from(*f < 0.0);
        m.max_phi = m.max_phi.max(phi.abs());
    }
    if let Some(id) = ideal {
        let learnt = rec.v_next.iter().zip(&rec.sigma_next).zip(&rec.q);
        let wanted = id.normal.iter().zip(&id.v).zip(&id.sigma).zip(&id.q);
        for (((v, s), q), (((n, vd), sd), qd)) in learnt.zip(wanted) {
            let (n, v) = (Vector3::from(*n), Vector3::from(*v));
            // P_t v − v_d with P_t = I − n nᵀ.
            let nv = n.dot(&v);
            let dv = (v - n * nv - Vector3::from(*vd)).norm();
            ev += dv * dv;
            let ds = s - nv - sd;
            es += ds * ds;
            let dq = (Vector4::from(*q) - Vector4::from(*qd)).norm();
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

/// The time loop of a trial, compiled for the task's surface (see [`on_surface`]).
struct TrialLoop<'a> {
    v: &'a [Vector3<f64>],
    sigma: &'a [f64],
    rec: &'a mut HandwritingTrial,
}

impl OnSurface for TrialLoop<'_> {
    type Output = Result<(), SimError>;

    #[inline(always)]
    fn run<S: Surface + ?Sized, A: Madd>(self, l: &Loop<'_, S, A>) -> Result<(), SimError> {
        let TrialLoop { v, sigma, rec } = self;
        let task = l.task;
        let (n, dt) = (task.steps, task.dt);
        let mut st = Stepper::at_rest(&task.q0);
        for i in 0..=n {
            let t = i as f64 * dt;
            let p = st.posture(l);
            let c0 = l
                .closed_loop(&p, &st.w, &task.target[2 * i], &v[i], sigma[i])
                .map_err(|f| f.at(t))?;
            // φ at the state the step reached (evaluated with it, not again).
            if c0.phi.abs() > 0.01 {
                return Err(SimError::Diverged {
                    t,
                    what: format!("the pen left the surface by φ = {:.3e} m", c0.phi),
                });
            }
            rec.q.push(abs_to_relative(&st.a));
            rec.x.push(c0.x.into());
            rec.x_dot.push(c0.x_dot.into());
            rec.force.push(c0.force);
            rec.phi.push(c0.phi);
            if i == n {
                break;
            }
            let (v0, v1, s0, s1) = (v[i], v[i + 1], sigma[i], sigma[i + 1]);
            st.step(
                l,
                i,
                &c0.acc,
                #[inline(always)]
                |stage, p, ws, j| {
                    let (vj, sj) = (at_stage(v0, v1, stage), at_stage(s0, s1, stage));
                    l.closed_loop(p, ws, &task.target[j], &vj, sj)
                        .map(|c| c.acc)
                },
            )
            .map_err(|e| e.at(t + dt, "the state"))?;
        }
        Ok(())
    }
}
