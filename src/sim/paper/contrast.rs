//! The classical contrast, eqs. (9)–(10): inverse kinematics with a performance index,
//! then computed torque.
//!
//! The same curve x_d(t) of the experiment (the α of eqs. (43)–(44)) is resolved into a
//! joint path by the resolved-rate pseudo-inverse of eq. (9),
//! `q̇_ik = J⁺(q) ẋ_d + (I − J⁺J) ν(q)`, J⁺ = Jᵀ (J Jᵀ)⁻¹,
//! integrated by RK4 from q⁰. The null-space term ν is the "artificial index" the paper
//! speaks of ([`NullSpaceTerm`]): none (ν = 0, the minimum-norm velocity, q̇_ik ∈ range
//! Jᵀ), or the gradient of a joint-centring index ½ k ‖q_c − q‖², ν = k (q_c − q).
//! q̈_ik is the derivative of the right-hand side along the flow (central differences).
//!
//! The arm is then driven along q_ik by computed torque,
//! `u = G(q) (q̈_ik + K_d ė + K_p e) + (½Ġ + S) q̇ + C0 q̇`, e = q_ik − q,
//! through the dynamics of eq. (21), G q̈ + (½Ġ + S) q̇ + C0 q̇ = u, so that the error obeys
//! ë + K_d ė + K_p e = 0 (K_p = ω², K_d = 2ω: critically damped at bandwidth ω).
//!
//! The paper's point, checked here: each index gives a different joint motion for the
//! same endpoint path, while the motion of Section 4 — learnt without any index — is
//! unique. The ideal q_d(t) has a null-space velocity η̇ ≠ 0 (eq. (22)); the minimum-norm
//! IK has none.

use nalgebra::{SVector, Vector2};
use serde::{Deserialize, Serialize};

use super::ideal::IdealSolution;
use super::world::force_of;
use crate::sim::error::{SimError, require_positive};
use crate::sim::mechanics::arm::Arm;
use crate::sim::mechanics::integrate::{State, half_step_index, rk4_step};
use crate::sim::task::setup::Setup;
use crate::sim::tools::checks::{at_time, check_state};
use crate::sim::tools::manifold::pseudo_inverse;

mod ik;
pub use ik::{DEFAULT_CENTRE_GAIN, IkPath, NullSpaceTerm, resolved_rate_ik};

/// Default bandwidth ω of the computed-torque loop [rad/s].
pub const DEFAULT_BANDWIDTH: f64 = 20.0;

/// Settings of the contrast experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContrastSettings {
    pub null_space: NullSpaceTerm,
    /// ω of the computed-torque loop, K_p = ω², K_d = 2ω [rad/s].
    pub bandwidth: f64,
}

impl Default for ContrastSettings {
    fn default() -> Self {
        ContrastSettings {
            null_space: NullSpaceTerm::None,
            bandwidth: DEFAULT_BANDWIDTH,
        }
    }
}

/// The result of the contrast experiment, sampled at t_i = i·dt.
#[derive(Debug, Clone, PartialEq)]
pub struct ContrastResult<const N: usize> {
    pub t: Vec<f64>,
    /// The IK joint path q_ik(t_i) and its velocity [rad], [rad/s].
    pub q_ik: Vec<[f64; N]>,
    pub q_dot_ik: Vec<[f64; N]>,
    /// x(q_ik(t_i)) [m].
    pub x_ik: Vec<[f64; 2]>,
    /// The computed-torque arm q(t_i) and its endpoint [rad], [m].
    pub q_arm: Vec<[f64; N]>,
    pub x_arm: Vec<[f64; 2]>,
    /// The computed torque u(t_i) [N·m].
    pub torque: Vec<[f64; N]>,
    /// x_d(t_i) [m].
    pub x_d: Vec<[f64; 2]>,
    pub summary: ContrastSummary,
}

/// The numbers of the contrast experiment (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContrastSummary {
    pub null_space: NullSpaceTerm,
    /// max_t ‖x(q_ik(t)) − x_d(t)‖: how well eq. (9) keeps the endpoint on the curve [m].
    pub ik_endpoint_error_max: f64,
    /// RMS and max over time of ‖x(q(t)) − x_d(t)‖ for the computed-torque arm [m].
    pub arm_endpoint_error_rms: f64,
    pub arm_endpoint_error_max: f64,
    /// max_t ‖q(t) − q_ik(t)‖ of the computed-torque arm [rad].
    pub arm_joint_error_max: f64,
    /// RMS over time of ‖(I − J⁺J) q̇_ik‖: the null-space part of the IK velocity [rad/s]
    /// (0 for ν = 0).
    pub ik_null_speed_rms: f64,
    /// Per joint, RMS and max over time of |u_i| [N·m].
    pub torque_rms: Vec<f64>,
    pub torque_max: Vec<f64>,
    /// q_ik(T) [rad].
    pub final_posture: Vec<f64>,
    /// Against the ideal motion q_d of Section 4 (when it exists): RMS and max over time
    /// of ‖q_ik − q_d‖ and ‖q_ik(T) − q_d(T)‖ [rad].
    pub ideal_joint_diff_rms: Option<f64>,
    pub ideal_joint_diff_max: Option<f64>,
    pub ideal_joint_diff_final: Option<f64>,
    /// RMS over time of ‖(I − J⁺J) q̇_d‖ of the ideal motion: its null-space velocity,
    /// W η̇ of eq. (22) [rad/s].
    pub ideal_null_speed_rms: Option<f64>,
    /// Per joint, RMS over time of |(Jᵀ v_d)_i|, the ideal torque of eq. (20) [N·m].
    pub ideal_torque_rms: Option<Vec<f64>>,
}

fn rms_of(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    if n == 0 { 0.0 } else { (s / n as f64).sqrt() }
}

/// The largest ω·dt the computed-torque loop runs at.
const MAX_OMEGA_DT: f64 = 0.5;

/// Runs the contrast: IK with `s.null_space`, then the arm under computed torque; compares
/// with the ideal motion when given.
pub fn run<const N: usize>(
    exp: &Setup<N>,
    ideal: Option<&IdealSolution<N>>,
    s: &ContrastSettings,
) -> Result<ContrastResult<N>, SimError> {
    let omega = require_positive("contrast.bandwidth", s.bandwidth)?;
    if omega * exp.dt > MAX_OMEGA_DT {
        return Err(SimError::invalid(
            "contrast.bandwidth",
            omega,
            format!("too high for the time step (ω·dt must be at most {MAX_OMEGA_DT})"),
        ));
    }
    let ik = resolved_rate_ik(exp, &s.null_space)?;
    let mut r = track(exp, &ik, omega, s)?;
    r.summary = ContrastSummary::of(exp.arm(), &r, s, ideal);
    Ok(r)
}

/// The arm driven along the IK path `ik` by computed torque at bandwidth `omega`
/// (K_p = ω², K_d = 2ω), sampled at every step; its summary not yet made
/// ([`ContrastSummary::of`]).
fn track<const N: usize>(
    exp: &Setup<N>,
    ik: &IkPath<N>,
    omega: f64,
    s: &ContrastSettings,
) -> Result<ContrastResult<N>, SimError> {
    let (kp, kd) = (omega * omega, 2.0 * omega);
    let arm = exp.arm();
    let zeta0 = exp.settings.gains.joint_damping_scale;
    let n = exp.steps;
    let h = exp.dt;
    let torque_at = |j: usize, q: &SVector<f64, N>, qd: &SVector<f64, N>| {
        let e = ik.q[j] - q;
        let ed = ik.q_dot[j] - qd;
        arm.mass_matrix(q) * (ik.q_ddot[j] + ed * kd + e * kp)
            + arm.velocity_terms(q, qd)
            + arm.damping_torque(zeta0, qd)
    };
    let mut r = ContrastResult {
        t: Vec::with_capacity(n + 1),
        q_ik: Vec::with_capacity(n + 1),
        q_dot_ik: Vec::with_capacity(n + 1),
        x_ik: Vec::with_capacity(n + 1),
        q_arm: Vec::with_capacity(n + 1),
        x_arm: Vec::with_capacity(n + 1),
        torque: Vec::with_capacity(n + 1),
        x_d: Vec::with_capacity(n + 1),
        summary: ContrastSummary::empty(s),
    };
    // The torque is computed with the model; the arm that moves is the true one, with the
    // force from outside on its endpoint (the first trial's draw of a random one). The
    // joint angles it measures carry no noise: the sensor noise is on x and ẋ.
    let real = exp.true_arm();
    let outside =
        (!exp.settings.is_paper_world()).then(|| (force_of(exp, 1), exp.settings.disturbance.curl));
    let outside_torque = |q: &SVector<f64, N>, qd: &SVector<f64, N>| match outside {
        Some((f0, curl)) => {
            let j = real.jacobian(q);
            let xd = j * qd;
            Some(j.transpose() * (f0 + Vector2::new(xd.y, -xd.x) * curl))
        }
        None => None,
    };
    let mut st = State::at_rest(exp.q0);
    for i in 0..=n {
        let t = i as f64 * h;
        check_state(real, t, &st.q, &st.qd)?;
        let u = torque_at(2 * i, &st.q, &st.qd);
        r.t.push(t);
        r.q_ik.push(ik.q[2 * i].into());
        r.q_dot_ik.push(ik.q_dot[2 * i].into());
        r.x_ik.push(arm.endpoint(&ik.q[2 * i]).into());
        r.q_arm.push(st.q.into());
        r.x_arm.push(real.endpoint(&st.q).into());
        r.torque.push(u.into());
        r.x_d.push(ik.x_d[2 * i].into());
        if i == n {
            break;
        }
        // G q̈ + (½Ġ + S) q̇ + C0 q̇ = u: forward dynamics takes every torque but the
        // velocity terms, so the damping is subtracted from u.
        st = rk4_step(&st, h, |stage, q, qd| {
            let u = torque_at(half_step_index(i, stage), q, qd);
            let tau = u - real.damping_torque(zeta0, qd);
            match outside_torque(q, qd) {
                Some(f) => real.forward_dynamics(q, qd, &(tau + f)),
                None => real.forward_dynamics(q, qd, &tau),
            }
        })
        .map_err(|e| at_time(e, t))?;
    }
    Ok(r)
}

impl ContrastSummary {
    /// The summary of the run `r` of `s` on `arm`, against the ideal motion when given.
    fn of<const N: usize>(
        arm: &Arm<N>,
        r: &ContrastResult<N>,
        s: &ContrastSettings,
        ideal: Option<&IdealSolution<N>>,
    ) -> Self {
        let mut m = ContrastSummary {
            final_posture: r.q_ik.last().map(|q| q.to_vec()).unwrap_or_default(),
            ..ContrastSummary::empty(s)
        };
        m.tracking(arm, r);
        if let Some(id) = ideal {
            m.against_ideal(arm, &r.q_ik, id);
        }
        m
    }

    /// The summary of a run of `s` before its numbers are filled in.
    fn empty(s: &ContrastSettings) -> Self {
        ContrastSummary {
            null_space: s.null_space.clone(),
            ik_endpoint_error_max: 0.0,
            arm_endpoint_error_rms: 0.0,
            arm_endpoint_error_max: 0.0,
            arm_joint_error_max: 0.0,
            ik_null_speed_rms: 0.0,
            torque_rms: Vec::new(),
            torque_max: Vec::new(),
            final_posture: Vec::new(),
            ideal_joint_diff_rms: None,
            ideal_joint_diff_max: None,
            ideal_joint_diff_final: None,
            ideal_null_speed_rms: None,
            ideal_torque_rms: None,
        }
    }

    /// The IK's and the computed-torque arm's errors, the IK's null-space speed and the
    /// torques of the run `r`.
    fn tracking<const N: usize>(&mut self, arm: &Arm<N>, r: &ContrastResult<N>) {
        let dist = |a: &[f64; 2], b: &[f64; 2]| (Vector2::from(*a) - Vector2::from(*b)).norm();
        let max_dist = |x: &[[f64; 2]]| {
            x.iter()
                .zip(&r.x_d)
                .map(|(a, b)| dist(a, b))
                .fold(0.0, f64::max)
        };
        self.ik_endpoint_error_max = max_dist(&r.x_ik);
        self.arm_endpoint_error_rms = rms_of(r.x_arm.iter().zip(&r.x_d).map(|(a, b)| dist(a, b)));
        self.arm_endpoint_error_max = max_dist(&r.x_arm);
        self.arm_joint_error_max = r
            .q_arm
            .iter()
            .zip(&r.q_ik)
            .map(|(a, b)| (SVector::<f64, N>::from(*a) - SVector::from(*b)).norm())
            .fold(0.0, f64::max);
        self.ik_null_speed_rms = rms_of(
            r.q_ik
                .iter()
                .zip(&r.q_dot_ik)
                .map(|(q, v)| null_part(arm, &SVector::from(*q), &SVector::from(*v))),
        );
        self.torque_rms = (0..N)
            .map(|k| rms_of(r.torque.iter().map(|u| u[k])))
            .collect();
        self.torque_max = (0..N)
            .map(|k| r.torque.iter().map(|u| u[k].abs()).fold(0.0, f64::max))
            .collect();
    }

    /// The IK path `q_ik` against the ideal motion `id` of Section 4: the joint
    /// difference, the ideal's null-space speed and its torque Jᵀ v_d (eq. (20)).
    fn against_ideal<const N: usize>(
        &mut self,
        arm: &Arm<N>,
        q_ik: &[[f64; N]],
        id: &IdealSolution<N>,
    ) {
        let count = id.q.len().min(q_ik.len());
        let diffs: Vec<f64> = (0..count)
            .map(|i| (SVector::<f64, N>::from(q_ik[i]) - SVector::from(id.q[i])).norm())
            .collect();
        self.ideal_joint_diff_rms = Some(rms_of(diffs.iter().copied()));
        self.ideal_joint_diff_max = Some(diffs.iter().copied().fold(0.0, f64::max));
        self.ideal_joint_diff_final = diffs.last().copied();
        self.ideal_null_speed_rms =
            Some(rms_of(id.q.iter().zip(&id.q_dot).map(|(q, v)| {
                null_part(arm, &SVector::from(*q), &SVector::from(*v))
            })));
        let ideal_torque: Vec<SVector<f64, N>> =
            id.q.iter()
                .zip(&id.v)
                .map(|(q, v)| arm.jacobian(&SVector::from(*q)).transpose() * Vector2::from(*v))
                .collect();
        self.ideal_torque_rms = Some(
            (0..N)
                .map(|k| rms_of(ideal_torque.iter().map(|u| u[k])))
                .collect(),
        );
    }
}

/// ‖(I − J⁺J) v‖ at q (0 where J⁺ does not exist).
fn null_part<const N: usize>(arm: &Arm<N>, q: &SVector<f64, N>, v: &SVector<f64, N>) -> f64 {
    let j = arm.jacobian(q);
    match pseudo_inverse(&j) {
        Some(jp) => (v - jp * (j * v)).norm(),
        None => 0.0,
    }
}

/// RMS over time of the distance between two joint paths [rad].
pub fn joint_path_distance<const N: usize>(a: &[[f64; N]], b: &[[f64; N]]) -> f64 {
    rms_of(
        a.iter()
            .zip(b)
            .map(|(p, q)| (SVector::<f64, N>::from(*p) - SVector::from(*q)).norm()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::task::presets;

    fn exp() -> Setup<4> {
        let mut s = presets::paper();
        s.task.dt = 0.004;
        Setup::new(&s).unwrap()
    }

    #[test]
    fn ik_acceleration_is_the_derivative_of_the_ik_velocity() {
        let exp = exp();
        let ik = resolved_rate_ik(&exp, &NullSpaceTerm::centre()).unwrap();
        let h = 0.5 * exp.dt;
        for j in (1..ik.t.len() - 1).step_by(37) {
            let fd = (ik.q_dot[j + 1] - ik.q_dot[j - 1]) / (2.0 * h);
            let scale = 1.0 + ik.q_ddot[j].norm();
            assert!(
                (fd - ik.q_ddot[j]).norm() < 1e-3 * scale,
                "{j}: {fd:?} vs {:?}",
                ik.q_ddot[j]
            );
        }
    }

    #[test]
    fn bad_settings_name_the_field() {
        let exp = exp();
        let s = ContrastSettings {
            bandwidth: -1.0,
            ..Default::default()
        };
        assert!(
            run(&exp, None, &s)
                .unwrap_err()
                .to_string()
                .contains("contrast.bandwidth")
        );
        let s = ContrastSettings {
            bandwidth: 1e4,
            ..Default::default()
        };
        assert!(
            run(&exp, None, &s)
                .unwrap_err()
                .to_string()
                .contains("contrast.bandwidth")
        );
        let s = ContrastSettings {
            null_space: NullSpaceTerm::Centre {
                gain: f64::NAN,
                centre: vec![],
            },
            ..Default::default()
        };
        let e = run(&exp, None, &s).unwrap_err().to_string();
        assert!(
            e.contains("contrast.null_space.gain") && e.contains("NaN"),
            "{e}"
        );
        let s = ContrastSettings {
            null_space: NullSpaceTerm::Centre {
                gain: 1.0,
                centre: vec![0.0; 3],
            },
            ..Default::default()
        };
        let e = run(&exp, None, &s).unwrap_err().to_string();
        assert!(
            e.contains("contrast.null_space.centre") && e.contains("3 entries"),
            "{e}"
        );
    }
}
