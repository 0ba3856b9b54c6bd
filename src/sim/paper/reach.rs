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
//! The path tools (path length, straightness, resampling by arclength, peak counting)
//! are in `tools::paths`, the checks of postures, targets and states in `tools::checks`;
//! the recorded run and its summary numbers ([`ReachResult`], [`ReachSummary`]) in
//! `reach/result.rs`.

use nalgebra::{SVector, Vector2};
use serde::{Deserialize, Serialize};

use crate::sim::error::{SimError, require_finite, require_positive};
use crate::sim::mechanics::arm::Arm;
use crate::sim::mechanics::integrate::{STAGE_TIME, State, rk4_step};
use crate::sim::task::curve::min_jerk;
use crate::sim::task::settings::{Settings, step_count};
use crate::sim::task::setup::arm_and_start;
use crate::sim::tools::checks::{at_time, check_state, check_target};

mod result;
pub use result::{PEAK_PROMINENCE, ReachResult, ReachSummary, SETTLE_FRACTION};

/// The default target: 0.15 m below and 0.10 m to the left of the paper's start point
/// x(q⁰) ≈ (0.075, 0.400) m, a middle-range reach of 0.18 m across the workspace [m].
pub const DEFAULT_TARGET: [f64; 2] = [-0.025, 0.25];
/// Default simulated time [s]: long enough for the endpoint to settle.
pub const DEFAULT_DURATION: f64 = 3.0;
/// Default ζ of eq. (13): the endpoint damping gain is ζ √κ [N·s/m].
pub const DEFAULT_DAMPING_RATIO: f64 = 1.0;
/// Default onset time of the spring [s] (0: eq. (13) as written).
pub const DEFAULT_STIFFNESS_RISE: f64 = 0.0;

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
        let (arm, q0) = arm_and_start::<N>(settings)?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::mechanics::arm::paper_arm_params;
    use crate::sim::task::presets;
    use crate::sim::tools::checks::posture_from_deg;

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
