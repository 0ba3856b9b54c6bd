//! Reaching by the virtual spring-damper, eqs. (11), (13)–(15).
//!
//! A fixed target point x_d, no planned trajectory: the arm starts at rest at q⁰ and is
//! driven by eq. (13),
//! `u = −C0 q̇ − ζ √κ Jᵀ J q̇ − Jᵀ κ Δx`, Δx = x(q) − x_d, C0 = ζ0 diag(c) (eq. (14)),
//! through the horizontal-plane dynamics G q̈ + (½Ġ + S) q̇ = u (eq. (8)). The closed loop
//! obeys the energy law (15),
//! `d/dt {½ q̇ᵀ G q̇ + κ/2 ‖Δx‖²} = −q̇ᵀ C0 q̇ − ζ √κ ‖ẋ‖²`,
//! which [`ReachResult`] checks along the run: E(t) − E(0) = −∫₀ᵗ dissipation. The
//! dissipated integral is integrated with the same RK4 weights as the state (it is RK4 on
//! the state augmented by D, whose rate does not depend on D), so the residual is of the
//! integrator's order.
//!
//! The arm comes to rest where the potential κ/2 ‖Δx‖² is zero: on the two-dimensional
//! equilibrium-point manifold N_P' = {q | x(q) = x_d} of eq. (16).
//!
//! The small path tools the other experiments share (path length, straightness,
//! resampling by arclength, peak counting) are in [`paths`].

use nalgebra::{SVector, Vector2};
use serde::{Deserialize, Serialize};

use super::arm::{Arm, LinkTrig};
use super::curve::min_jerk;
use super::error::{SimError, require_finite, require_positive};
use super::experiment::{Settings, step_count};
use super::integrate::{STAGE_TIME, State, rk4_step};

pub mod paths;
pub use paths::{
    count_peaks, distance_to_segment, path_length, peak_indices, resample_by_arclength,
    straightness,
};

/// The default target: 0.15 m below and 0.10 m to the left of the paper's start point
/// x(q⁰) ≈ (0.075, 0.400) m, a middle-range reach of 0.18 m across the workspace [m].
pub const DEFAULT_TARGET: [f64; 2] = [-0.025, 0.25];
/// Default simulated time [s]: long enough for the endpoint to settle.
pub const DEFAULT_DURATION: f64 = 3.0;
/// Default ζ of eq. (13): the endpoint damping gain is ζ √κ [N·s/m].
pub const DEFAULT_DAMPING_RATIO: f64 = 1.0;
/// Default onset time of the spring [s] (0: eq. (13) as written).
pub const DEFAULT_STIFFNESS_RISE: f64 = 0.0;
/// A local maximum counts as a peak of a profile when its prominence is at least this
/// fraction of the profile's maximum (see [`count_peaks`]).
pub const PEAK_PROMINENCE: f64 = 0.02;
/// The settling time is when the distance to the target falls, for good, below this
/// fraction of the initial distance.
pub const SETTLE_FRACTION: f64 = 0.02;

/// Settings of a reaching movement (SI units). Built from a preset with
/// [`ReachSettings::from_settings`]: κ, ζ0 and dt come from the preset's gains and task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReachSettings {
    /// x_d, the target point [m].
    pub target: [f64; 2],
    /// κ, the stiffness of the virtual spring [N/m].
    pub stiffness: f64,
    /// ζ of eq. (13): the virtual damper is ζ √κ [N·s/m].
    pub damping_ratio: f64,
    /// ζ0 of eq. (14), C0 = ζ0 diag(c) [–].
    pub joint_damping_scale: f64,
    /// Simulated time [s].
    pub duration: f64,
    /// RK4 step [s]; rounded so that duration/dt is a whole number of steps.
    pub dt: f64,
    /// Onset time τ of the spring [s]. 0 is eq. (13) as written: the full κ acts from
    /// t = 0. τ > 0 lets κ rise smoothly, κ(t) = κ σ(t/τ) with the minimum-jerk profile
    /// σ (C², σ(0) = 0, σ(1) = 1) — not in the paper: a model of force build-up.
    #[serde(default)]
    pub stiffness_rise: f64,
}

impl ReachSettings {
    /// The reaching settings of a preset: its κ (Table 2: 10 N/m), ζ0 (0.5) and dt, with
    /// [`DEFAULT_TARGET`], [`DEFAULT_DAMPING_RATIO`] and [`DEFAULT_DURATION`].
    pub fn from_settings(s: &Settings) -> Self {
        ReachSettings {
            target: DEFAULT_TARGET,
            stiffness: s.gains.stiffness,
            damping_ratio: DEFAULT_DAMPING_RATIO,
            joint_damping_scale: s.gains.joint_damping_scale,
            duration: DEFAULT_DURATION,
            dt: s.task.dt,
            stiffness_rise: DEFAULT_STIFFNESS_RISE,
        }
    }
}

/// q in radians from a list of degrees, checking the length and every value.
pub fn posture_from_deg<const N: usize>(
    field: &str,
    deg: &[f64],
) -> Result<SVector<f64, N>, SimError> {
    if deg.len() != N {
        return Err(SimError::WrongLength {
            field: field.to_string(),
            got: deg.len(),
            expected: N,
        });
    }
    let mut q = SVector::<f64, N>::zeros();
    for (i, d) in deg.iter().enumerate() {
        q[i] = require_finite(&format!("{field}[{i}]"), *d)?.to_radians();
    }
    Ok(q)
}

/// The arm and its start posture q(0) of a preset's settings, validated.
pub fn arm_and_start<const N: usize>(
    settings: &Settings,
) -> Result<(Arm<N>, SVector<f64, N>), SimError> {
    let arm = Arm::<N>::new(&settings.arm)?;
    let q0 = posture_from_deg::<N>(
        "task.initial_posture_deg",
        &settings.task.initial_posture_deg,
    )?;
    Ok((arm, q0))
}

/// Checks a target point: finite, strictly inside the reach Σ l_i.
pub fn check_target<const N: usize>(
    arm: &Arm<N>,
    field: &str,
    target: [f64; 2],
) -> Result<Vector2<f64>, SimError> {
    let x = require_finite(&format!("{field}.x"), target[0])?;
    let y = require_finite(&format!("{field}.y"), target[1])?;
    let p = Vector2::new(x, y);
    let radius = p.norm();
    let reach = arm.reach();
    if radius >= reach {
        return Err(SimError::TargetOutsideWorkspace {
            field: field.to_string(),
            x,
            y,
            radius,
            reach,
        });
    }
    Ok(p)
}

/// Checks a state at time t: finite, joint speeds bounded, J not singular (the same
/// test as the learning trials, [`super::control::check_state`]).
pub fn check_state<const N: usize>(
    arm: &Arm<N>,
    t: f64,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> Result<(), SimError> {
    super::control::check_state(arm, t, &LinkTrig::new(q), &(*q).into(), &(*qd).into())
}

/// A validated reaching problem: the arm, q⁰ and the gains of eq. (13).
#[derive(Debug, Clone)]
pub struct ReachProblem<const N: usize> {
    pub arm: Arm<N>,
    /// q⁰ [rad]; q̇(0) = 0.
    pub q0: SVector<f64, N>,
    /// x_d [m].
    pub target: Vector2<f64>,
    /// κ [N/m].
    pub stiffness: f64,
    /// ζ [–].
    pub damping_ratio: f64,
    /// ζ0 [–].
    pub joint_damping_scale: f64,
    /// Onset time of the spring [s] (0: none).
    pub stiffness_rise: f64,
    pub steps: usize,
    /// The effective step [s].
    pub dt: f64,
}

impl<const N: usize> ReachProblem<N> {
    /// Validates every value: gains finite and positive (ζ0 ≥ 0), q⁰ finite with J(q⁰)
    /// non-singular, the target inside the workspace.
    pub fn new(arm: &Arm<N>, q0: &SVector<f64, N>, s: &ReachSettings) -> Result<Self, SimError> {
        let stiffness = require_positive("reach.stiffness", s.stiffness)?;
        let damping_ratio = require_finite("reach.damping_ratio", s.damping_ratio)?;
        if damping_ratio < 0.0 {
            return Err(SimError::invalid(
                "reach.damping_ratio",
                damping_ratio,
                "must not be negative",
            ));
        }
        let zeta0 = require_finite("reach.joint_damping_scale", s.joint_damping_scale)?;
        if zeta0 < 0.0 {
            return Err(SimError::invalid(
                "reach.joint_damping_scale",
                zeta0,
                "must not be negative",
            ));
        }
        let (steps, dt) = step_count("reach.", s.duration, s.dt)?;
        let stiffness_rise = require_finite("reach.stiffness_rise", s.stiffness_rise)?;
        if !(0.0..=s.duration).contains(&stiffness_rise) {
            return Err(SimError::invalid(
                "reach.stiffness_rise",
                stiffness_rise,
                "must lie between 0 and the duration",
            ));
        }
        let target = check_target(arm, "reach.target", s.target)?;
        for i in 0..N {
            require_finite(&format!("reach.q0[{i}]"), q0[i])?;
        }
        check_state(arm, 0.0, q0, &SVector::zeros())?;
        Ok(ReachProblem {
            arm: arm.clone(),
            q0: *q0,
            target,
            stiffness,
            damping_ratio,
            joint_damping_scale: zeta0,
            stiffness_rise,
            steps,
            dt,
        })
    }

    /// The problem of a preset: its arm and initial posture, with `s`.
    pub fn from_settings(settings: &Settings, s: &ReachSettings) -> Result<Self, SimError> {
        let arm = Arm::<N>::new(&settings.arm)?;
        let q0 = posture_from_deg::<N>(
            "task.initial_posture_deg",
            &settings.task.initial_posture_deg,
        )?;
        Self::new(&arm, &q0, s)
    }

    /// The virtual damper gain ζ √κ [N·s/m] (with the final κ: the damper does not ramp).
    pub fn damper(&self) -> f64 {
        self.damping_ratio * self.stiffness.sqrt()
    }

    /// κ(t) and κ̇(t): the constant κ of eq. (13), or, with an onset time τ > 0, the
    /// smooth rise κ σ(t/τ), σ(s) = 10 s³ − 15 s⁴ + 6 s⁵ (see [`ReachSettings::stiffness_rise`]).
    pub fn stiffness_at(&self, t: f64) -> (f64, f64) {
        if self.stiffness_rise > 0.0 {
            let (s, ds, _) = min_jerk(t / self.stiffness_rise);
            (
                self.stiffness * s,
                self.stiffness * ds / self.stiffness_rise,
            )
        } else {
            (self.stiffness, 0.0)
        }
    }

    /// The control torque of eq. (13) at time t: u = −C0 q̇ − ζ √κ Jᵀ J q̇ − Jᵀ κ(t) Δx.
    pub fn control(&self, t: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        let j = self.arm.jacobian(q);
        let dx = self.arm.endpoint(q) - self.target;
        let f = (j * qd) * self.damper() + dx * self.stiffness_at(t).0;
        -self.arm.damping_torque(self.joint_damping_scale, qd) - j.transpose() * f
    }

    /// q̈ of the closed loop G q̈ + (½Ġ + S) q̇ = u(t, q, q̇).
    pub fn acceleration(
        &self,
        t: f64,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, SimError> {
        self.arm
            .forward_dynamics(q, qd, &self.control(t, q, qd))
            .map_err(|e| at_time(e, t))
    }

    /// E = ½ q̇ᵀ G q̇ + κ(t)/2 ‖Δx‖², the left-hand side of eq. (15) [J].
    pub fn energy(&self, t: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64 {
        let dx = self.arm.endpoint(q) - self.target;
        self.arm.kinetic_energy(q, qd) + 0.5 * self.stiffness_at(t).0 * dx.norm_squared()
    }

    /// The dissipation rate q̇ᵀ C0 q̇ + ζ √κ ‖ẋ‖², minus the right-hand side of eq. (15) [W].
    pub fn dissipation_rate(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64 {
        let xd = self.arm.jacobian(q) * qd;
        qd.dot(&self.arm.damping_torque(self.joint_damping_scale, qd))
            + self.damper() * xd.norm_squared()
    }

    /// The power put into the spring by a rising stiffness, κ̇(t)/2 ‖Δx‖² [W]; zero for
    /// eq. (13) as written. With it the energy law reads dE/dt = −dissipation + this.
    pub fn spring_work_rate(&self, t: f64, q: &SVector<f64, N>) -> f64 {
        let dx = self.arm.endpoint(q) - self.target;
        0.5 * self.stiffness_at(t).1 * dx.norm_squared()
    }

    /// Integrates the closed loop from rest at q⁰ by RK4 and records every sample.
    pub fn run(&self) -> Result<ReachResult<N>, SimError> {
        let n = self.steps;
        let h = self.dt;
        let mut r = ReachResult {
            t: Vec::with_capacity(n + 1),
            q: Vec::with_capacity(n + 1),
            q_dot: Vec::with_capacity(n + 1),
            x: Vec::with_capacity(n + 1),
            x_dot: Vec::with_capacity(n + 1),
            x_ddot: Vec::with_capacity(n + 1),
            speed: Vec::with_capacity(n + 1),
            accel: Vec::with_capacity(n + 1),
            energy: Vec::with_capacity(n + 1),
            dissipated: Vec::with_capacity(n + 1),
            spring_work: Vec::with_capacity(n + 1),
            riemannian_length: Vec::with_capacity(n + 1),
            target: self.target.into(),
        };
        let mut s = State::at_rest(self.q0);
        let (mut dissipated, mut work, mut length) = (0.0, 0.0, 0.0);
        for i in 0..=n {
            let t = i as f64 * h;
            check_state(&self.arm, t, &s.q, &s.qd)?;
            let qdd = self.acceleration(t, &s.q, &s.qd)?;
            let j = self.arm.jacobian(&s.q);
            let xd = j * s.qd;
            let xdd = j * qdd + self.arm.jacobian_dot_qdot(&s.q, &s.qd);
            r.t.push(t);
            r.q.push(s.q.into());
            r.q_dot.push(s.qd.into());
            r.x.push(self.arm.endpoint(&s.q).into());
            r.x_dot.push(xd.into());
            r.x_ddot.push(xdd.into());
            r.speed.push(xd.norm());
            r.accel.push(xdd.norm());
            r.energy.push(self.energy(t, &s.q, &s.qd));
            r.dissipated.push(dissipated);
            r.spring_work.push(work);
            r.riemannian_length.push(length);
            if i == n {
                break;
            }
            // RK4 on (q, q̇, D, W, ℓ): the rates of D, W and ℓ are evaluated at the stage
            // states and combined with the stage weights 1, 2, 2, 1.
            let mut rate = [[0.0; 3]; 4];
            s = rk4_step(&s, h, |stage, q, qd| {
                let ts = t + STAGE_TIME[stage] * h;
                rate[stage] = [
                    self.dissipation_rate(q, qd),
                    self.spring_work_rate(ts, q),
                    (2.0 * self.arm.kinetic_energy(q, qd)).max(0.0).sqrt(),
                ];
                self.acceleration(ts, q, qd)
            })?;
            let step =
                |k: usize| h / 6.0 * (rate[0][k] + 2.0 * (rate[1][k] + rate[2][k]) + rate[3][k]);
            dissipated += step(0);
            work += step(1);
            length += step(2);
        }
        Ok(r)
    }
}

/// Puts the time into an error of the dynamics (which does not know it).
pub(crate) fn at_time(e: SimError, t: f64) -> SimError {
    match e {
        SimError::Diverged { what, .. } => SimError::Diverged { t, what },
        other => other,
    }
}

/// The time series of a reaching movement, sampled at t_i = i·dt.
#[derive(Debug, Clone, PartialEq)]
pub struct ReachResult<const N: usize> {
    pub t: Vec<f64>,
    /// q(t_i) [rad].
    pub q: Vec<[f64; N]>,
    /// q̇(t_i) [rad/s].
    pub q_dot: Vec<[f64; N]>,
    /// x(q(t_i)) [m].
    pub x: Vec<[f64; 2]>,
    /// ẋ = J q̇ [m/s].
    pub x_dot: Vec<[f64; 2]>,
    /// ẍ = J q̈ + J̇ q̇ [m/s²].
    pub x_ddot: Vec<[f64; 2]>,
    /// ‖ẋ‖ [m/s].
    pub speed: Vec<f64>,
    /// ‖ẍ‖ [m/s²].
    pub accel: Vec<f64>,
    /// E = ½ q̇ᵀ G q̇ + κ/2 ‖Δx‖² (eq. (15)) [J].
    pub energy: Vec<f64>,
    /// D(t) = ∫₀ᵗ (q̇ᵀ C0 q̇ + ζ √κ ‖ẋ‖²) dt [J].
    pub dissipated: Vec<f64>,
    /// W(t) = ∫₀ᵗ κ̇/2 ‖Δx‖² dt, the work of a rising stiffness (0 for eq. (13)) [J].
    pub spring_work: Vec<f64>,
    /// ∫₀ᵗ √(q̇ᵀ G q̇) dt, the Riemannian length of eq. (18) travelled so far [√kg·m].
    pub riemannian_length: Vec<f64>,
    /// x_d [m].
    pub target: [f64; 2],
}

/// The numbers of a reaching movement (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReachSummary {
    /// x(q⁰) [m].
    pub start: [f64; 2],
    /// x_d [m].
    pub target: [f64; 2],
    /// ‖x_d − x(q⁰)‖ [m].
    pub distance: f64,
    /// ‖x(q(T)) − x_d‖ [m].
    pub final_error: f64,
    /// ‖q̇(T)‖ [rad/s].
    pub final_joint_speed: f64,
    /// q(T) [rad].
    pub final_posture: Vec<f64>,
    /// max ‖ẋ‖ [m/s] and the time it is reached [s].
    pub peak_speed: f64,
    pub peak_speed_time: f64,
    /// Peaks of ‖ẋ(t)‖ (prominence ≥ 2 % of the maximum; one for a bell-shaped profile).
    pub speed_peaks: usize,
    /// Peaks of ‖ẍ(t)‖, the start included (two for the double-peaked profile).
    pub accel_peaks: usize,
    /// Times of the acceleration peaks [s].
    pub accel_peak_times: Vec<f64>,
    /// max distance of the path from the segment x(q⁰)–x_d, divided by its length [–].
    pub straightness: f64,
    /// Length of the endpoint path [m].
    pub path_length: f64,
    /// First time after which ‖Δx‖ stays below 2 % of the initial distance [s]
    /// (`None` if it never does).
    pub settling_time: Option<f64>,
    /// ∫ √(q̇ᵀ G q̇) dt over the run [√kg·m].
    pub riemannian_length: f64,
    /// E(0) = κ(0)/2 ‖x(q⁰) − x_d‖² [J] (0 with a rising stiffness).
    pub energy_initial: f64,
    /// E(T) [J].
    pub energy_final: f64,
    /// W(T), the work of a rising stiffness [J].
    pub spring_work: f64,
    /// max_t |E(t) − E(0) + D(t) − W(t)|, the residual of the energy law (15) [J].
    pub energy_residual: f64,
}

impl ReachSummary {
    fn empty(target: [f64; 2]) -> Self {
        let nan = f64::NAN;
        ReachSummary {
            start: [nan; 2],
            target,
            distance: nan,
            final_error: nan,
            final_joint_speed: nan,
            final_posture: Vec::new(),
            peak_speed: nan,
            peak_speed_time: nan,
            speed_peaks: 0,
            accel_peaks: 0,
            accel_peak_times: Vec::new(),
            straightness: nan,
            path_length: nan,
            settling_time: None,
            riemannian_length: nan,
            energy_initial: nan,
            energy_final: nan,
            spring_work: nan,
            energy_residual: nan,
        }
    }
}

impl<const N: usize> ReachResult<N> {
    /// The summary numbers. A result without samples (never produced by
    /// [`ReachProblem::run`]) gives NaNs.
    pub fn summary(&self) -> ReachSummary {
        let len = [
            self.t.len(),
            self.q.len(),
            self.q_dot.len(),
            self.x.len(),
            self.speed.len(),
            self.accel.len(),
            self.energy.len(),
            self.dissipated.len(),
            self.spring_work.len(),
            self.riemannian_length.len(),
        ]
        .into_iter()
        .min()
        .unwrap_or(0);
        if len == 0 {
            return ReachSummary::empty(self.target);
        }
        let n = len - 1;
        let (speed, accel) = (&self.speed[..len], &self.accel[..len]);
        let target = Vector2::from(self.target);
        let start = Vector2::from(self.x[0]);
        let distance = (target - start).norm();
        let (ipk, peak_speed) =
            speed
                .iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |(bi, bv), (i, &v)| {
                    if v > bv { (i, v) } else { (bi, bv) }
                });
        let accel_max = accel.iter().cloned().fold(0.0, f64::max);
        let accel_peaks = peak_indices(accel, PEAK_PROMINENCE * accel_max);
        let e0 = self.energy[0];
        let energy_residual = self
            .energy
            .iter()
            .zip(self.dissipated.iter().zip(&self.spring_work))
            .map(|(e, (d, w))| (e - e0 + d - w).abs())
            .fold(0.0, f64::max);
        let settle = SETTLE_FRACTION * distance;
        let last_out = self.x[..len]
            .iter()
            .rposition(|x| (Vector2::from(*x) - target).norm() > settle);
        let settling_time = match last_out {
            None => Some(0.0),
            Some(i) if i < n => Some(self.t[i + 1]),
            Some(_) => None,
        };
        ReachSummary {
            start: self.x[0],
            target: self.target,
            distance,
            final_error: (Vector2::from(self.x[n]) - target).norm(),
            final_joint_speed: SVector::<f64, N>::from(self.q_dot[n]).norm(),
            final_posture: self.q[n].to_vec(),
            peak_speed,
            peak_speed_time: self.t[ipk],
            speed_peaks: count_peaks(speed, PEAK_PROMINENCE * peak_speed),
            accel_peaks: accel_peaks.len(),
            accel_peak_times: accel_peaks.iter().map(|&i| self.t[i]).collect(),
            straightness: straightness(&self.x[..len], self.x[0], self.target),
            path_length: path_length(&self.x[..len]),
            settling_time,
            riemannian_length: self.riemannian_length[n],
            energy_initial: e0,
            energy_final: self.energy[n],
            spring_work: self.spring_work[n],
            energy_residual,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::arm::paper_arm_params;
    use crate::sim::presets;

    fn problem(target: [f64; 2]) -> ReachProblem<4> {
        let settings = presets::paper();
        let mut rs = ReachSettings::from_settings(&settings);
        rs.target = target;
        ReachProblem::from_settings(&settings, &rs).unwrap()
    }

    #[test]
    fn control_is_eq_13_through_the_jacobian_transpose() {
        // u + C0 q̇ lies in the range of Jᵀ and equals −Jᵀ(ζ√κ ẋ + κ Δx).
        let p = problem(DEFAULT_TARGET);
        let q = p.q0 + SVector::<f64, 4>::new(0.1, -0.2, 0.05, 0.3);
        let qd = SVector::<f64, 4>::new(0.4, -0.3, 0.9, -1.2);
        let u = p.control(1.0, &q, &qd);
        let j = p.arm.jacobian(&q);
        let f = (j * qd) * p.damping_ratio * p.stiffness.sqrt()
            + (p.arm.endpoint(&q) - p.target) * p.stiffness;
        let want = -p.arm.damping_torque(p.joint_damping_scale, &qd) - j.transpose() * f;
        assert!((u - want).norm() < 1e-14);
        // Power balance: q̇ᵀu = −dissipation − d/dt(κ/2‖Δx‖²).
        let pot_rate = p.stiffness * (p.arm.endpoint(&q) - p.target).dot(&(j * qd));
        assert!((qd.dot(&u) + p.dissipation_rate(&q, &qd) + pot_rate).abs() < 1e-12);
    }

    #[test]
    fn energy_law_residual_falls_at_fourth_order() {
        // Residual of eq. (15) at dt and dt/2: RK4 makes it fall by ≈ 2⁴ once dt is
        // small against the fastest time constant (the finger joint's, a few ms): at
        // 2 ms / 1 ms the ratio is still ≈ 32.
        let residual = |dt: f64| {
            let settings = presets::paper();
            let mut rs = ReachSettings::from_settings(&settings);
            rs.dt = dt;
            rs.duration = 0.3;
            let r = ReachProblem::<4>::from_settings(&settings, &rs)
                .unwrap()
                .run()
                .unwrap();
            r.summary().energy_residual
        };
        let (a, b) = (residual(0.0005), residual(0.00025));
        assert!(a / b > 13.0 && a / b < 22.0, "{a:e} / {b:e}");
    }

    #[test]
    fn a_target_at_the_start_stays_at_rest() {
        let settings = presets::paper();
        let arm = Arm::<4>::new(&paper_arm_params()).unwrap();
        let q0 = posture_from_deg::<4>("q0", &settings.task.initial_posture_deg).unwrap();
        let mut rs = ReachSettings::from_settings(&settings);
        rs.target = arm.endpoint(&q0).into();
        rs.duration = 0.1;
        let r = ReachProblem::new(&arm, &q0, &rs).unwrap().run().unwrap();
        assert!(r.q.iter().all(|q| (SVector::from(*q) - q0).norm() < 1e-15));
        assert!(r.energy.iter().all(|e| e.abs() < 1e-30));
    }

    #[test]
    fn summary_of_an_empty_result_is_nan_not_a_panic() {
        let r = ReachResult::<4> {
            t: vec![],
            q: vec![],
            q_dot: vec![],
            x: vec![],
            x_dot: vec![],
            x_ddot: vec![],
            speed: vec![],
            accel: vec![],
            energy: vec![],
            dissipated: vec![],
            spring_work: vec![],
            riemannian_length: vec![],
            target: [0.0, 0.3],
        };
        assert!(r.summary().final_error.is_nan());
    }

    #[test]
    fn bad_settings_name_the_field() {
        let settings = presets::paper();
        let mut rs = ReachSettings::from_settings(&settings);
        rs.stiffness = -1.0;
        let e = ReachProblem::<4>::from_settings(&settings, &rs)
            .unwrap_err()
            .to_string();
        assert!(e.contains("reach.stiffness") && e.contains("-1"), "{e}");
        let mut rs = ReachSettings::from_settings(&settings);
        rs.dt = 0.0;
        let e = ReachProblem::<4>::from_settings(&settings, &rs)
            .unwrap_err()
            .to_string();
        assert!(e.contains("reach.dt"), "{e}");
        let mut rs = ReachSettings::from_settings(&settings);
        rs.damping_ratio = f64::NAN;
        let e = ReachProblem::<4>::from_settings(&settings, &rs)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("reach.damping_ratio") && e.contains("NaN"),
            "{e}"
        );
    }
}
