//! The geodesic from q(0) to N_P' = {q | x(q) = x_d} in the inertia metric, eqs. (6),
//! (18), (19): the Riemannian distance d(q(0), N_P'), compared with the reaching motion
//! of eq. (13) from the same posture and with other curves to N_P'.
//!
//! JSON (`bernstein geodesic --json`): `{"target", "distance" (= transversal.length),
//! "transversal", "range_jt"` (each: `length` [√kg·m], `iterations`, `residual` [m],
//! `transversality`, `start_range_deviation`, `end_range_deviation`, `energy_drift` [–],
//! `straightness` [–], `end_posture` [rad], `vs_reach` (`mean_distance`, `max_distance`
//! [m], `straightness_a` = geodesic, `straightness_b` = reaching)), `"reach"`
//! (ReachSummary), `"other_paths"` (Riemannian lengths [√kg·m] of curves from q⁰ to N_P':
//! `reach_closed` = the reaching motion plus the joint segment from its last posture to
//! N_P', and `line_to_*` = straight joint-space lines to the reaching posture, the
//! geodesic's end, the minimum-norm IK posture), `"shortest_other"`}.

use std::fmt::Write as _;

use clap::Args;
use nalgebra::{SVector, Vector2};
use serde_json::json;

use super::reach::ReachCli;
use super::{JobMode, Report, Series};
use crate::sim::mechanics::arm::Arm;
use crate::sim::paper::geodesic::{self, GeodesicSettings, GeodesicStart};
use crate::sim::paper::reach::{ReachProblem, ReachResult, ReachSettings, ReachSummary};
use crate::sim::task::setup::arm_and_start;
use crate::sim::tools::manifold::{project_to_fibre, straight_line_length};
use crate::sim::tools::paths::{PathComparison, compare_paths, straightness};
use crate::sim::{PAPER_DOF, Settings, SimError};

type Q = SVector<f64, PAPER_DOF>;

/// The geodesic experiment.
pub struct Geodesic;

/// The parameters: the reaching movement it is compared with (its target is x_d) and
/// the shooting of the geodesic.
#[derive(Debug, Clone, PartialEq)]
pub struct GeodesicParams {
    pub reach: ReachSettings,
    /// RK4 steps along the geodesic.
    pub steps: usize,
    /// Shooting tolerance on ‖x(q(s*)) − x_d‖ [m].
    pub tolerance: f64,
    /// Shooting iterations at most.
    pub max_iterations: usize,
}

/// The geodesics to N_P' and the reaching motion from the same q(0).
#[derive(Debug, Clone)]
pub struct GeodesicOutcome {
    pub arm: Arm<PAPER_DOF>,
    pub target: [f64; 2],
    pub q0: [f64; PAPER_DOF],
    /// The transversal (shortest) geodesic.
    pub geodesic: geodesic::Geodesic<PAPER_DOF>,
    /// The geodesic that starts with q̇(0) = Jᵀλ (eq. 19 at t = 0).
    pub range_jt: geodesic::Geodesic<PAPER_DOF>,
    pub reach: ReachResult<PAPER_DOF>,
    pub reach_summary: ReachSummary,
    /// The endpoint path of the geodesic against the reaching path.
    pub comparison: PathComparison,
    /// ½ q̇ᵀ G q̇ along the geodesic (unit speed: ½ everywhere).
    pub kinetic_energy: Vec<f64>,
    /// Riemannian lengths of other curves from q(0) to N_P' (name, length).
    pub other_paths: Vec<(&'static str, f64)>,
}

impl GeodesicOutcome {
    /// The shortest of the other curves.
    pub fn shortest_other(&self) -> f64 {
        self.other_paths
            .iter()
            .map(|(_, v)| *v)
            .fold(f64::INFINITY, f64::min)
    }
}

/// Shoots both geodesics, runs the reaching motion and measures the other curves.
pub fn geodesics(settings: &Settings, p: &GeodesicParams) -> Result<GeodesicOutcome, SimError> {
    let rs = &p.reach;
    let (arm, q0) = arm_and_start::<PAPER_DOF>(settings)?;
    let reach = ReachProblem::new(&arm, &q0, rs)?.run()?;
    let reach_summary = reach.summary();
    let mut gs = GeodesicSettings::new(rs.target);
    gs.steps = p.steps;
    gs.tolerance = p.tolerance;
    gs.max_iterations = p.max_iterations;
    let g = geodesic::shoot(&arm, &q0, &gs)?;
    gs.start = GeodesicStart::RangeJt;
    let range_jt = geodesic::shoot(&arm, &q0, &gs)?;
    let comparison = compare_paths(&g.x, &reach.x, 201);
    let kinetic_energy =
        g.q.iter()
            .zip(&g.q_dot)
            .map(|(q, v)| arm.kinetic_energy(&Q::from(*q), &Q::from(*v)))
            .collect();
    // Other curves from q⁰ to N_P'.
    let target = Vector2::from(rs.target);
    let q_reach = Q::from(reach.q[reach.q.len() - 1]);
    let q_reach_on = project_to_fibre(&arm, &q_reach, target, 1e-12, 50)?;
    let q_geo = Q::from(g.q[g.q.len() - 1]);
    let q_ik = project_to_fibre(&arm, &q0, target, 1e-12, 50)?;
    let line = |q: &Q| straight_line_length(&arm, &q0, q, 400);
    let reach_closed =
        reach_summary.riemannian_length + straight_line_length(&arm, &q_reach, &q_reach_on, 40);
    let other_paths = vec![
        ("reach_closed", reach_closed),
        ("line_to_reach_posture", line(&q_reach_on)),
        ("line_to_geodesic_end", line(&q_geo)),
        ("line_to_min_norm_ik", line(&q_ik)),
    ];
    Ok(GeodesicOutcome {
        arm,
        target: rs.target,
        q0: q0.into(),
        geodesic: g,
        range_jt,
        reach,
        reach_summary,
        comparison,
        kinetic_energy,
        other_paths,
    })
}

/// Options of `bernstein geodesic`.
#[derive(Debug, Args, Clone)]
pub struct GeodesicCli {
    #[command(flatten)]
    pub reach: ReachCli,
    /// RK4 steps along the geodesic.
    #[arg(long, default_value_t = geodesic::DEFAULT_STEPS)]
    pub steps: usize,
    /// Shooting tolerance on ‖x(q(s*)) − x_d‖ [m].
    #[arg(long, default_value_t = geodesic::DEFAULT_TOLERANCE)]
    pub tolerance: f64,
    /// Shooting iterations at most.
    #[arg(long, default_value_t = geodesic::DEFAULT_MAX_ITERATIONS)]
    pub max_iterations: usize,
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
        "straightness": straightness(&g.x, a, b),
        "end_posture": g.q[g.q.len() - 1],
        "vs_reach": compare_paths(&g.x, reach_path, 201),
    })
}

impl JobMode for Geodesic {
    type Params = GeodesicParams;
    type Outcome = GeodesicOutcome;
    type Cli = GeodesicCli;

    const KEY: &'static str = "geodesic";
    const LABEL: &'static str = "Geodesic";
    const BLURB: &'static str = "The shortest curve from q(0) to N_P' = {q | x(q) = x_d} in the inertia \
         metric (eqs. 6, 18), against the reaching motion. Click the canvas to \
         move the target.";
    const ABOUT: &'static str = "The geodesic from q(0) to N_P' = {q | x(q) = x_d}, eqs. (6), (18), (19): \
         the Riemannian distance, compared with the reaching motion.";
    const OPTION_FIELDS: &'static [super::OptionFields] = &[
        &[
            ("steps", "geodesic.steps"),
            ("tolerance", "geodesic.tolerance"),
            ("max_iterations", "geodesic.max_iterations"),
        ],
        super::reach::REACH_FIELDS,
    ];

    fn default_params(&self, base: &Settings) -> GeodesicParams {
        GeodesicParams {
            reach: ReachSettings::from_settings(base),
            steps: geodesic::DEFAULT_STEPS,
            tolerance: geodesic::DEFAULT_TOLERANCE,
            max_iterations: geodesic::DEFAULT_MAX_ITERATIONS,
        }
    }

    fn cli_params(&self, base: &Settings, cli: &GeodesicCli) -> GeodesicParams {
        GeodesicParams {
            reach: cli.reach.settings(base),
            steps: cli.steps,
            tolerance: cli.tolerance,
            max_iterations: cli.max_iterations,
        }
    }

    fn compute(&self, base: &Settings, p: &GeodesicParams) -> Result<GeodesicOutcome, SimError> {
        geodesics(base, p)
    }

    fn series(&self, o: &GeodesicOutcome) -> Vec<Series> {
        let g = &o.geodesic;
        vec![
            Series::scalar("s", "√kg·m", &g.s),
            Series::rows("q", "rad", &g.q),
            Series::rows("x", "m", &g.x),
            Series::rows("reach_x", "m", &o.reach.x),
        ]
    }

    fn report(&self, p: &GeodesicParams, o: &GeodesicOutcome) -> Report {
        let rs = &p.reach;
        let tj = geodesic_json(&o.geodesic, &o.reach.x);
        let rj = geodesic_json(&o.range_jt, &o.reach.x);
        let shortest = o.shortest_other();
        let mut out = String::new();
        let _ = writeln!(
            out,
            "geodesics from q(0) to N_P' (x(q) = ({:.4}, {:.4}) m), Riemannian lengths in √kg·m",
            rs.target[0], rs.target[1]
        );
        for (name, g, j) in [
            ("transversal (shortest)", &o.geodesic, &tj),
            ("q̇(0) = Jᵀλ (eq. 19 at t = 0)", &o.range_jt, &rj),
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
        for (name, v) in &o.other_paths {
            let _ = writeln!(out, "    {name:24} {v:.6}");
        }
        let _ = writeln!(
            out,
            "  d(q(0), N_P') = {:.6} ≤ shortest other {:.6}: {}",
            o.geodesic.length,
            shortest,
            o.geodesic.length <= shortest
        );
        let json = json!({
            "target": rs.target,
            "distance": o.geodesic.length,
            "transversal": tj,
            "range_jt": rj,
            "reach": o.reach_summary,
            "other_paths": o.other_paths.iter().map(|(k, v)| (k.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
            "shortest_other": shortest,
        });
        Report {
            notes: Vec::new(),
            summary: out,
            json,
        }
    }
}
