//! Reaching a point by the virtual spring-damper, eqs. (13)–(15): a quasi-straight
//! endpoint path, a bell-shaped speed, a double-peaked acceleration, and the energy law
//! E(t) = E(0) − ∫ dissipation (+ the work of a rising spring).
//!
//! JSON (`bernstein reach --json`): `{"settings": ReachSettings, "summary": ReachSummary}`
//! — `summary` has `start`, `target`, `distance` [m], `final_error` [m],
//! `final_joint_speed` [rad/s], `final_posture` [rad], `peak_speed` [m/s],
//! `peak_speed_time` [s], `speed_peaks`, `accel_peaks`, `accel_peak_times` [s],
//! `straightness` [–], `path_length` [m], `settling_time` [s], `riemannian_length`
//! [√kg·m], `energy_initial`, `energy_final`, `spring_work`, `energy_residual` [J].

use std::fmt::Write as _;

use clap::Args;
use serde_json::json;

use super::cli::parse_pair;
use super::{JobMode, Report, Series, deg};
use crate::sim::mechanics::arm::Arm;
use crate::sim::paper::reach::{
    DEFAULT_DAMPING_RATIO, DEFAULT_DURATION, DEFAULT_STIFFNESS_RISE, DEFAULT_TARGET, ReachProblem,
    ReachResult, ReachSettings, ReachSummary,
};
use crate::sim::task::setup::arm_and_start;
use crate::sim::{PAPER_DOF, Settings, SimError};

/// The reaching experiment.
pub struct Reach;

/// A reaching movement and its numbers.
#[derive(Debug, Clone)]
pub struct ReachOutcome {
    pub arm: Arm<PAPER_DOF>,
    pub settings: ReachSettings,
    pub run: ReachResult<PAPER_DOF>,
    pub summary: ReachSummary,
}

impl ReachOutcome {
    /// E(0) − D(t) + W(t): what the energy law (15) says E(t) must be [J].
    pub fn energy_balance(&self) -> Vec<f64> {
        let e0 = self.run.energy.first().copied().unwrap_or(f64::NAN);
        self.run
            .dissipated
            .iter()
            .zip(&self.run.spring_work)
            .map(|(d, w)| e0 - d + w)
            .collect()
    }
}

/// Runs one reaching movement from the learning settings' arm and q(0).
pub fn reach(settings: &Settings, rs: &ReachSettings) -> Result<ReachOutcome, SimError> {
    let (arm, q0) = arm_and_start::<PAPER_DOF>(settings)?;
    let run = ReachProblem::new(&arm, &q0, rs)?.run()?;
    let summary = run.summary();
    Ok(ReachOutcome {
        arm,
        settings: rs.clone(),
        run,
        summary,
    })
}

/// The options of the reaching movement with the field each writes (`--kappa` and `--zeta0`
/// give κ and ζ0 when `--stiffness` and `--joint-damping-scale` do not): an error of the
/// field names the option ([`JobMode::OPTION_FIELDS`]).
pub const REACH_FIELDS: super::OptionFields = &[
    ("stiffness", "reach.stiffness"),
    ("kappa", "reach.stiffness"),
    ("damping_ratio", "reach.damping_ratio"),
    ("joint_damping_scale", "reach.joint_damping_scale"),
    ("zeta0", "reach.joint_damping_scale"),
    ("duration", "reach.duration"),
    ("dt", "reach.dt"),
    ("rise", "reach.stiffness_rise"),
];

/// Options of the reaching movement (shared by `reach` and `geodesic`).
#[derive(Debug, Args, Clone, Default)]
pub struct ReachCli {
    // The defaults in the help are the constants the run uses.
    #[arg(
        long,
        value_parser = parse_pair,
        help = format!(
            "Target point x_d as X,Y [m] (default {},{}: 0.18 m down-left of x(q0))",
            DEFAULT_TARGET[0], DEFAULT_TARGET[1]
        )
    )]
    pub target: Option<[f64; 2]>,
    /// κ [N/m] (default: the preset's stiffness, Table 2: 10).
    #[arg(long)]
    pub stiffness: Option<f64>,
    #[arg(
        long,
        help = format!("ζ of eq. (13), damper ζ√κ [-] (default {DEFAULT_DAMPING_RATIO})")
    )]
    pub damping_ratio: Option<f64>,
    /// ζ0 of eq. (14), C0 = ζ0 diag(c) [-] (default: the preset's, 0.5).
    #[arg(long)]
    pub joint_damping_scale: Option<f64>,
    #[arg(
        long,
        help = format!("Simulated time [s] (default {DEFAULT_DURATION})")
    )]
    pub duration: Option<f64>,
    #[arg(
        long,
        help = format!(
            "Onset time of the spring [s]: κ rises smoothly over this time (not in the paper; \
             {DEFAULT_STIFFNESS_RISE}, the default, is eq. (13) as written)"
        )
    )]
    pub rise: Option<f64>,
}

impl ReachCli {
    /// The preset's reaching settings with the options given.
    pub fn settings(&self, s: &Settings) -> ReachSettings {
        let mut r = ReachSettings::from_settings(s);
        if let Some(t) = self.target {
            r.target = t;
        }
        if let Some(v) = self.stiffness {
            r.stiffness = v;
        }
        if let Some(v) = self.damping_ratio {
            r.damping_ratio = v;
        }
        if let Some(v) = self.joint_damping_scale {
            r.joint_damping_scale = v;
        }
        if let Some(v) = self.duration {
            r.duration = v;
        }
        if let Some(v) = self.rise {
            r.stiffness_rise = v;
        }
        r
    }
}

/// The summary lines of a reaching movement.
pub fn summary_text(rs: &ReachSettings, sum: &ReachSummary) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "reach from ({:.4}, {:.4}) to ({:.4}, {:.4}) m, {:.1} mm; κ = {} N/m, ζ = {}, ζ0 = {}, rise {} s",
        sum.start[0],
        sum.start[1],
        sum.target[0],
        sum.target[1],
        sum.distance * 1e3,
        rs.stiffness,
        rs.damping_ratio,
        rs.joint_damping_scale,
        rs.stiffness_rise
    );
    let _ = writeln!(
        out,
        "  final error {:.4} mm, joint speed {:.2e} rad/s at T = {} s; settled (2 %) at {}",
        sum.final_error * 1e3,
        sum.final_joint_speed,
        rs.duration,
        sum.settling_time
            .map_or("never".into(), |t| format!("{t:.3} s"))
    );
    let _ = writeln!(
        out,
        "  peak speed {:.4} m/s at {:.3} s; speed peaks {}, acceleration peaks {} at [{}] s",
        sum.peak_speed,
        sum.peak_speed_time,
        sum.speed_peaks,
        sum.accel_peaks,
        sum.accel_peak_times
            .iter()
            .map(|t| format!("{t:.3}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        out,
        "  straightness {:.4} (max deviation / distance), path {:.1} mm, Riemannian length {:.5}",
        sum.straightness,
        sum.path_length * 1e3,
        sum.riemannian_length
    );
    let _ = writeln!(
        out,
        "  energy law (15): E(0) = {:.5} J, residual max|E(t) − E(0) + D(t) − W(t)| = {:.3e} J",
        sum.energy_initial, sum.energy_residual
    );
    let _ = writeln!(out, "  final posture [deg] ({})", deg(&sum.final_posture));
    out
}

impl JobMode for Reach {
    type Params = ReachSettings;
    type Outcome = ReachOutcome;
    type Cli = ReachCli;

    const KEY: &'static str = "reach";
    const LABEL: &'static str = "Reaching";
    const BLURB: &'static str = "Reaching a point by a virtual spring-damper, eqs. (13)–(15): a \
         quasi-straight path, a bell-shaped speed, the energy law. Click the \
         canvas to move the target.";
    const ABOUT: &'static str = "Reach a point by the virtual spring-damper, eqs. (13)-(15): speed and \
         acceleration profiles, straightness, the energy law.";
    const OPTION_FIELDS: &'static [super::OptionFields] = &[REACH_FIELDS];

    fn default_params(&self, base: &Settings) -> ReachSettings {
        ReachSettings::from_settings(base)
    }

    fn cli_params(&self, base: &Settings, cli: &ReachCli) -> ReachSettings {
        cli.settings(base)
    }

    fn compute(&self, base: &Settings, params: &ReachSettings) -> Result<ReachOutcome, SimError> {
        reach(base, params)
    }

    fn series(&self, o: &ReachOutcome) -> Vec<Series> {
        let r = &o.run;
        vec![
            Series::scalar("t", "s", &r.t),
            Series::rows("q", "rad", &r.q),
            Series::rows("q_dot", "rad/s", &r.q_dot),
            Series::rows("x", "m", &r.x),
            Series::rows("x_dot", "m/s", &r.x_dot),
            Series::scalar("speed", "m/s", &r.speed),
            Series::scalar("energy", "J", &r.energy),
        ]
    }

    fn report(&self, params: &ReachSettings, o: &ReachOutcome) -> Report {
        Report {
            notes: Vec::new(),
            summary: summary_text(params, &o.summary),
            json: json!({ "settings": params, "summary": o.summary }),
        }
    }
}
