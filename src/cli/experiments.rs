//! `bernstein reach | geodesic | variability | contrast`: the paper's other planar
//! experiments, each with a short human summary and `--json PATH|-` (SI units).
//!
//! JSON documents (field names as in the library's summary types):
//! * `reach`: `{"settings": ReachSettings, "summary": ReachSummary}` — `summary` has
//!   `start`, `target`, `distance` [m], `final_error` [m], `final_joint_speed` [rad/s],
//!   `final_posture` [rad], `peak_speed` [m/s], `peak_speed_time` [s], `speed_peaks`,
//!   `accel_peaks`, `accel_peak_times` [s], `straightness` [–], `path_length` [m],
//!   `settling_time` [s], `riemannian_length` [√kg·m], `energy_initial`, `energy_final`,
//!   `spring_work`, `energy_residual` [J].
//! * `geodesic`: `{"target", "distance" (= transversal.length), "transversal",
//!   "range_jt"` (each: `length` [√kg·m], `iterations`, `residual` [m], `transversality`,
//!   `start_range_deviation`, `end_range_deviation`, `energy_drift` [–], `straightness`
//!   [–], `end_posture` [rad], `vs_reach` (`mean_distance`, `max_distance` [m],
//!   `straightness_a` = geodesic, `straightness_b` = reaching)), `"reach"` (ReachSummary),
//!   `"other_paths"` (Riemannian lengths [√kg·m] of curves from q⁰ to N_P': `reach_closed`
//!   = the reaching motion plus the joint segment from its last posture to N_P', and
//!   `line_to_*` = straight joint-space lines to the reaching posture, the geodesic's end,
//!   the minimum-norm IK posture), `"shortest_other"`}.
//! * `variability`: VariabilityResult — `settings`, `initial_postures` [rad],
//!   `start_offsets` [m], `trial` and `ideal` (Spread: `joint`, `joint_motion` [rad],
//!   `endpoint`, `endpoint_path`, `joint_at_endpoint` [m], `ratio`, `path_ratio` [–],
//!   `ucm_parallel`, `ucm_orthogonal`, `joint_start`, `joint_end` [rad]),
//!   `tracking_error` [m].
//! * `contrast`: `{"primary": ContrastSummary, "alternative": ContrastSummary,
//!   "ik_paths_rms_difference" [rad], "ik_paths_max_difference" [rad],
//!   "ik_paths_endpoint_difference_max" [m]}` — ContrastSummary has
//!   `ik_endpoint_error_max`, `arm_endpoint_error_rms`, `arm_endpoint_error_max` [m],
//!   `arm_joint_error_max` [rad], `ik_null_speed_rms` [rad/s], `torque_rms`,
//!   `torque_max` [N·m], `final_posture` [rad], `ideal_joint_diff_rms`,
//!   `ideal_joint_diff_max`, `ideal_joint_diff_final` [rad], `ideal_null_speed_rms`
//!   [rad/s], `ideal_torque_rms` [N·m].

use std::fmt::Write as _;

use anyhow::{Context, Result};
use clap::{Args, Subcommand, ValueEnum};
use nalgebra::{SVector, Vector2};
use serde_json::json;

use bernstein::sim::contrast::{self, ContrastSettings, NullSpaceTerm};
use bernstein::sim::geodesic::{self, GeodesicSettings, GeodesicStart};
use bernstein::sim::reach::{self, ReachProblem, ReachSettings, arm_and_start};
use bernstein::sim::variability::{self, PerturbMode, VariabilitySettings};
use bernstein::sim::{Experiment, PAPER_DOF, Settings, ideal_signal};

use super::SettingsArgs;

/// The paper's other planar experiments.
#[derive(Debug, Subcommand)]
pub enum ExperimentCommand {
    /// Reach a point by the virtual spring-damper, eqs. (13)-(15): speed and acceleration
    /// profiles, straightness, the energy law.
    Reach(ReachArgs),
    /// The geodesic from q(0) to N_P' = {q | x(q) = x_d}, eqs. (6), (18), (19): the
    /// Riemannian distance, compared with the reaching motion.
    Geodesic(GeodesicArgs),
    /// Section 8: perturbed initial postures, joint spread against endpoint spread.
    Variability(VariabilityArgs),
    /// Eqs. (9)-(10): pseudo-inverse IK + computed torque, against the learnt motion.
    Contrast(ContrastArgs),
}

/// Parses "X,Y" [m].
fn parse_pair(s: &str) -> std::result::Result<[f64; 2], String> {
    let v = parse_list(s)?;
    <[f64; 2]>::try_from(v.as_slice()).map_err(|_| format!("expected X,Y (two numbers), got `{s}`"))
}

/// A comma-separated list of numbers (a newtype: clap reads `Vec<T>` as repeated values).
#[derive(Debug, Clone, PartialEq)]
pub struct NumberList(pub Vec<f64>);

fn parse_number_list(s: &str) -> std::result::Result<NumberList, String> {
    parse_list(s).map(NumberList)
}

/// Parses a comma-separated list of numbers.
fn parse_list(s: &str) -> std::result::Result<Vec<f64>, String> {
    s.split(',')
        .map(|p| {
            p.trim()
                .parse::<f64>()
                .map_err(|e| format!("`{}` is not a number: {e}", p.trim()))
        })
        .collect()
}

/// Options of the reaching movement (shared by `reach` and `geodesic`).
#[derive(Debug, Args, Clone)]
pub struct ReachOptions {
    /// Target point x_d as X,Y [m] (default -0.025,0.25: 0.18 m down-left of x(q0)).
    #[arg(long, value_parser = parse_pair, allow_hyphen_values = true)]
    pub target: Option<[f64; 2]>,
    /// κ [N/m] (default: the preset's stiffness, Table 2: 10).
    #[arg(long, allow_negative_numbers = true)]
    pub stiffness: Option<f64>,
    /// ζ of eq. (13), damper ζ√κ [-] (default 1).
    #[arg(long, allow_negative_numbers = true)]
    pub damping_ratio: Option<f64>,
    /// ζ0 of eq. (14), C0 = ζ0 diag(c) [-] (default: the preset's, 0.5).
    #[arg(long, allow_negative_numbers = true)]
    pub joint_damping_scale: Option<f64>,
    /// Simulated time [s] (default 3).
    #[arg(long, allow_negative_numbers = true)]
    pub duration: Option<f64>,
    /// Onset time of the spring [s]: κ rises smoothly over this time (not in the paper;
    /// 0, the default, is eq. (13) as written).
    #[arg(long, allow_negative_numbers = true)]
    pub rise: Option<f64>,
}

impl ReachOptions {
    fn settings(&self, s: &Settings) -> ReachSettings {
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

#[derive(Debug, Args)]
pub struct ReachArgs {
    #[command(flatten)]
    pub settings: SettingsArgs,
    #[command(flatten)]
    pub reach: ReachOptions,
    /// Write the numbers as JSON to a file, or `-` for standard output.
    #[arg(long)]
    pub json: Option<String>,
}

#[derive(Debug, Args)]
pub struct GeodesicArgs {
    #[command(flatten)]
    pub settings: SettingsArgs,
    #[command(flatten)]
    pub reach: ReachOptions,
    /// RK4 steps along the geodesic.
    #[arg(long, default_value_t = geodesic::DEFAULT_STEPS)]
    pub steps: usize,
    /// Shooting tolerance on ‖x(q(s*)) − x_d‖ [m].
    #[arg(long, default_value_t = geodesic::DEFAULT_TOLERANCE, allow_negative_numbers = true)]
    pub tolerance: f64,
    /// Shooting iterations at most.
    #[arg(long, default_value_t = geodesic::DEFAULT_MAX_ITERATIONS)]
    pub max_iterations: usize,
    /// Write the numbers as JSON to a file, or `-` for standard output.
    #[arg(long)]
    pub json: Option<String>,
}

/// How the initial posture is perturbed.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ModeArg {
    /// q0 + δq, random direction, ‖δq‖ = spread; the curve follows the endpoint.
    Dq,
    /// A move of size spread along N_P: the same endpoint, the same curve.
    Null,
}

#[derive(Debug, Args)]
pub struct VariabilityArgs {
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Number of perturbed cases (2 ..= 256).
    #[arg(long, default_value_t = variability::DEFAULT_CASES)]
    pub cases: usize,
    /// Seed of the perturbations.
    #[arg(long, default_value_t = variability::DEFAULT_SEED)]
    pub seed: u64,
    /// Size of each perturbation [deg].
    #[arg(long, default_value_t = variability::DEFAULT_SPREAD_DEG, allow_negative_numbers = true)]
    pub spread: f64,
    #[arg(long, value_enum, default_value_t = ModeArg::Dq)]
    pub mode: ModeArg,
    /// The trial k whose joint and endpoint paths are compared.
    #[arg(long, default_value_t = 10)]
    pub trials: usize,
    /// Write the numbers as JSON to a file, or `-` for standard output.
    #[arg(long)]
    pub json: Option<String>,
}

/// The null-space term ν of eq. (9).
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum NullSpaceArg {
    /// ν = 0: minimum-norm joint velocity.
    None,
    /// ν = k (q_c − q): stay near a centre posture.
    Centre,
}

#[derive(Debug, Args)]
pub struct ContrastArgs {
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// The index of the primary IK run (the other is run too, for comparison).
    #[arg(long, value_enum, default_value_t = NullSpaceArg::None)]
    pub null_space: NullSpaceArg,
    /// Gain k of the centring term [1/s].
    #[arg(long, default_value_t = contrast::DEFAULT_CENTRE_GAIN, allow_negative_numbers = true)]
    pub centre_gain: f64,
    /// Centre posture q_c as a comma-separated list [deg] (default: q(0)).
    #[arg(long, value_parser = parse_number_list, allow_hyphen_values = true)]
    pub centre_deg: Option<NumberList>,
    /// Bandwidth ω of the computed-torque loop, K_p = ω², K_d = 2ω [rad/s].
    #[arg(long, default_value_t = contrast::DEFAULT_BANDWIDTH, allow_negative_numbers = true)]
    pub bandwidth: f64,
    /// Write the numbers as JSON to a file, or `-` for standard output.
    #[arg(long)]
    pub json: Option<String>,
}

/// Runs one of the experiment commands.
pub fn dispatch(cmd: ExperimentCommand) -> Result<()> {
    match cmd {
        ExperimentCommand::Reach(a) => reach_cmd(&a),
        ExperimentCommand::Geodesic(a) => geodesic_cmd(&a),
        ExperimentCommand::Variability(a) => variability_cmd(&a),
        ExperimentCommand::Contrast(a) => contrast_cmd(&a),
    }
}

/// Prints the summary (to stderr when the JSON takes stdout) and writes the JSON.
fn emit(summary: &str, json: Option<&str>, doc: serde_json::Value) -> Result<()> {
    let to_stdout = json == Some("-");
    if to_stdout {
        eprint!("{summary}");
    } else {
        print!("{summary}");
    }
    if let Some(dest) = json {
        let text = serde_json::to_string_pretty(&doc)?;
        if to_stdout {
            println!("{text}");
        } else {
            std::fs::write(dest, text + "\n").with_context(|| format!("cannot write {dest}"))?;
        }
    }
    Ok(())
}

type Q = SVector<f64, PAPER_DOF>;

fn deg(q: &[f64]) -> String {
    q.iter()
        .map(|v| format!("{:.2}", v.to_degrees()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Horizontal-plane experiments (as in the paper) leave gravity out: says so when the
/// settings have it.
fn note_gravity_left_out(settings: &Settings) {
    if settings.gravity.acceleration > 0.0 {
        eprintln!(
            "note: this experiment is in the horizontal plane, as in the paper; \
             gravity (g = {} m/s²) is left out",
            settings.gravity.acceleration
        );
    }
}

fn reach_cmd(a: &ReachArgs) -> Result<()> {
    let settings = a.settings.load()?;
    note_gravity_left_out(&settings);
    let rs = a.reach.settings(&settings);
    let (arm, q0) = arm_and_start::<PAPER_DOF>(&settings)?;
    let sum = ReachProblem::new(&arm, &q0, &rs)?.run()?.summary();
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
    emit(
        &out,
        a.json.as_deref(),
        json!({ "settings": rs, "summary": sum }),
    )
}

fn geodesic_json(g: &geodesic::Geodesic<PAPER_DOF>, reach_path: &[[f64; 2]]) -> serde_json::Value {
    let (a, b) = (g.x[0], g.x[g.x.len() - 1]);
    json!({
        "length": g.length,
        "iterations": g.iterations,
        "residual": g.residual,
        "transversality": g.transversality,
        "start_range_deviation": g.start_range_deviation,
        "end_range_deviation": g.end_range_deviation,
        "energy_drift": g.energy_drift,
        "straightness": reach::straightness(&g.x, a, b),
        "end_posture": g.q[g.q.len() - 1],
        "vs_reach": geodesic::compare_paths(&g.x, reach_path, 201),
    })
}

fn geodesic_cmd(a: &GeodesicArgs) -> Result<()> {
    let settings = a.settings.load()?;
    note_gravity_left_out(&settings);
    let rs = a.reach.settings(&settings);
    let (arm, q0) = arm_and_start::<PAPER_DOF>(&settings)?;
    let problem = ReachProblem::new(&arm, &q0, &rs)?;
    let run = problem.run()?;
    let rsum = run.summary();
    let mut gs = GeodesicSettings::new(rs.target);
    gs.steps = a.steps;
    gs.tolerance = a.tolerance;
    gs.max_iterations = a.max_iterations;
    let transversal = geodesic::shoot(&arm, &q0, &gs)?;
    gs.start = GeodesicStart::RangeJt;
    let range_jt = geodesic::shoot(&arm, &q0, &gs)?;
    // Other curves from q⁰ to N_P'.
    let target = Vector2::from(rs.target);
    let q_reach = Q::from(run.q[run.q.len() - 1]);
    let q_reach_on = geodesic::project_to_fibre(&arm, &q_reach, target, 1e-12, 50)?;
    let q_geo = Q::from(transversal.q[transversal.q.len() - 1]);
    let q_ik = geodesic::project_to_fibre(&arm, &q0, target, 1e-12, 50)?;
    let line = |q: &Q| geodesic::straight_line_length(&arm, &q0, q, 400);
    let reach_closed =
        rsum.riemannian_length + geodesic::straight_line_length(&arm, &q_reach, &q_reach_on, 40);
    let others = [
        ("reach_closed", reach_closed),
        ("line_to_reach_posture", line(&q_reach_on)),
        ("line_to_geodesic_end", line(&q_geo)),
        ("line_to_min_norm_ik", line(&q_ik)),
    ];
    let shortest = others.iter().map(|(_, v)| *v).fold(f64::INFINITY, f64::min);
    let tj = geodesic_json(&transversal, &run.x);
    let rj = geodesic_json(&range_jt, &run.x);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "geodesics from q(0) to N_P' (x(q) = ({:.4}, {:.4}) m), Riemannian lengths in √kg·m",
        rs.target[0], rs.target[1]
    );
    for (name, g, j) in [
        ("transversal (shortest)", &transversal, &tj),
        ("q̇(0) = Jᵀλ (eq. 19 at t = 0)", &range_jt, &rj),
    ] {
        let _ = writeln!(
            out,
            "  {name}: length {:.6}, {} iterations, residual {:.1e} m, transversality {:.1e}, \
             q̇ ∉ range Jᵀ: {:.3} at start / {:.3} at end, energy drift {:.1e}",
            g.length,
            g.iterations,
            g.residual,
            g.transversality,
            g.start_range_deviation,
            g.end_range_deviation,
            g.energy_drift
        );
        let c = &j["vs_reach"];
        let _ = writeln!(
            out,
            "    endpoint path vs reaching: mean {:.2} mm, max {:.2} mm apart; straightness {:.4} (reaching {:.4})",
            c["mean_distance"].as_f64().unwrap_or(f64::NAN) * 1e3,
            c["max_distance"].as_f64().unwrap_or(f64::NAN) * 1e3,
            c["straightness_a"].as_f64().unwrap_or(f64::NAN),
            c["straightness_b"].as_f64().unwrap_or(f64::NAN)
        );
    }
    let _ = writeln!(out, "  other curves from q(0) to N_P':");
    for (name, v) in &others {
        let _ = writeln!(out, "    {name:24} {v:.6}");
    }
    let _ = writeln!(
        out,
        "  d(q(0), N_P') = {:.6} ≤ shortest other {:.6}: {}",
        transversal.length,
        shortest,
        transversal.length <= shortest
    );
    let doc = json!({
        "target": rs.target,
        "distance": transversal.length,
        "transversal": tj,
        "range_jt": rj,
        "reach": rsum,
        "other_paths": others.iter().map(|(k, v)| (k.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
        "shortest_other": shortest,
    });
    emit(&out, a.json.as_deref(), doc)
}

fn variability_cmd(a: &VariabilityArgs) -> Result<()> {
    let settings = a.settings.load()?;
    let s = VariabilitySettings {
        cases: a.cases,
        seed: a.seed,
        spread_deg: a.spread,
        mode: match a.mode {
            ModeArg::Dq => PerturbMode::Dq,
            ModeArg::Null => PerturbMode::Null,
        },
        trials: a.trials,
    };
    let r = variability::run::<PAPER_DOF>(&settings, &s)?;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "variability: {} cases, seed {}, spread {}° ({:?}), trial {}; RMS tracking error {:.4} mm",
        s.cases,
        s.seed,
        s.spread_deg,
        s.mode,
        s.trials,
        r.tracking_error * 1e3
    );
    for (name, sp) in [
        (format!("trial {}", s.trials), &r.trial),
        ("ideal q_d".to_string(), &r.ideal),
    ] {
        let _ = writeln!(
            out,
            "  {name:10} joints {:.5} rad (motion {:.5}), endpoint {:.4} mm (path {:.4} mm); \
             joints seen at the endpoint {:.3} mm, ratio {:.2e} (paths {:.2e}); UCM ∥ {:.5} ⊥ {:.5} rad",
            sp.joint,
            sp.joint_motion,
            sp.endpoint * 1e3,
            sp.endpoint_path * 1e3,
            sp.joint_at_endpoint * 1e3,
            sp.ratio,
            sp.path_ratio,
            sp.ucm_parallel,
            sp.ucm_orthogonal
        );
    }
    emit(&out, a.json.as_deref(), serde_json::to_value(&r)?)
}

fn contrast_cmd(a: &ContrastArgs) -> Result<()> {
    let settings = a.settings.load()?;
    note_gravity_left_out(&settings);
    let exp = Experiment::<PAPER_DOF>::new(&settings)?;
    let ideal = ideal_signal(&exp);
    if let Err(e) = &ideal {
        eprintln!("note: no ideal signal: {e}");
    }
    let centre = NullSpaceTerm::Centre {
        gain: a.centre_gain,
        centre: a
            .centre_deg
            .as_ref()
            .map(|v| v.0.iter().map(|d| d.to_radians()).collect())
            .unwrap_or_default(),
    };
    let (primary, alternative) = match a.null_space {
        NullSpaceArg::None => (NullSpaceTerm::None, centre),
        NullSpaceArg::Centre => (centre, NullSpaceTerm::None),
    };
    let run = |ns: NullSpaceTerm| {
        contrast::run(
            &exp,
            ideal.as_ref().ok(),
            &ContrastSettings {
                null_space: ns,
                bandwidth: a.bandwidth,
            },
        )
    };
    let p = run(primary)?;
    let q = run(alternative)?;
    let diff_max = p
        .q_ik
        .iter()
        .zip(&q.q_ik)
        .map(|(x, y)| (Q::from(*x) - Q::from(*y)).norm())
        .fold(0.0, f64::max);
    let x_diff_max = p
        .x_ik
        .iter()
        .zip(&q.x_ik)
        .map(|(x, y)| (Vector2::from(*x) - Vector2::from(*y)).norm())
        .fold(0.0, f64::max);
    let rms_diff = contrast::joint_path_distance(&p.q_ik, &q.q_ik);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "contrast: resolved-rate IK (eq. 9) + computed torque (ω = {} rad/s) on the preset's curve",
        a.bandwidth
    );
    for r in [&p, &q] {
        let m = &r.summary;
        let name = match &m.null_space {
            NullSpaceTerm::None => "ν = 0".to_string(),
            NullSpaceTerm::Centre { gain, .. } => format!("ν = {gain}(q_c − q)"),
        };
        let _ = writeln!(
            out,
            "  {name}: IK endpoint error {:.1e} m; arm error {:.1e} m (joints {:.1e} rad); \
             null-space speed {:.4} rad/s; torque RMS [{}] N·m",
            m.ik_endpoint_error_max,
            m.arm_endpoint_error_max,
            m.arm_joint_error_max,
            m.ik_null_speed_rms,
            m.torque_rms
                .iter()
                .map(|v| format!("{v:.4}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        if let (Some(rms), Some(max)) = (m.ideal_joint_diff_rms, m.ideal_joint_diff_max) {
            let _ = writeln!(
                out,
                "    vs the learnt/ideal q_d: RMS {rms:.4} rad, max {max:.4} rad; final posture ({}) deg",
                deg(&m.final_posture)
            );
        }
    }
    if let Some(ns) = p.summary.ideal_null_speed_rms {
        let _ = writeln!(
            out,
            "  ideal q_d: null-space speed {ns:.4} rad/s, torque Jᵀv_d RMS [{}] N·m",
            p.summary
                .ideal_torque_rms
                .as_ref()
                .map(|v| v
                    .iter()
                    .map(|x| format!("{x:.4}"))
                    .collect::<Vec<_>>()
                    .join(", "))
                .unwrap_or_default()
        );
    }
    let _ = writeln!(
        out,
        "  the two indices: joint paths {rms_diff:.4} rad RMS ({diff_max:.4} max) apart, endpoint paths {x_diff_max:.1e} m apart"
    );
    let doc = json!({
        "primary": p.summary,
        "alternative": q.summary,
        "ik_paths_rms_difference": rms_diff,
        "ik_paths_max_difference": diff_max,
        "ik_paths_endpoint_difference_max": x_diff_max,
    });
    emit(&out, a.json.as_deref(), doc)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_and_lists_parse() {
        assert_eq!(parse_pair("-0.025, 0.25"), Ok([-0.025, 0.25]));
        assert!(parse_pair("1").is_err());
        assert!(parse_pair("1,2,3").is_err());
        assert!(parse_pair("a,2").unwrap_err().contains("`a`"));
        assert_eq!(parse_list("10,20,30,40"), Ok(vec![10.0, 20.0, 30.0, 40.0]));
    }
}
