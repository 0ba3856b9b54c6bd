//! The contrast of eqs. (9)–(10): resolved-rate IK with a performance index (the
//! null-space term ν) plus computed torque, against the motion learnt without any index
//! (the ideal q_d of Section 4). Both indices are run: the one chosen and the other.
//!
//! JSON (`bernstein contrast --json`): `{"primary": ContrastSummary, "alternative":
//! ContrastSummary, "ik_paths_rms_difference" [rad], "ik_paths_max_difference" [rad],
//! "ik_paths_endpoint_difference_max" [m]}` — ContrastSummary has
//! `ik_endpoint_error_max`, `arm_endpoint_error_rms`, `arm_endpoint_error_max` [m],
//! `arm_joint_error_max` [rad], `ik_null_speed_rms` [rad/s], `torque_rms`, `torque_max`
//! [N·m], `final_posture` [rad], `ideal_joint_diff_rms`, `ideal_joint_diff_max`,
//! `ideal_joint_diff_final` [rad], `ideal_null_speed_rms` [rad/s], `ideal_torque_rms`
//! [N·m].

use std::fmt::Write as _;
use std::sync::Arc;

use clap::{Args, ValueEnum};
use nalgebra::{SVector, Vector2};
use serde_json::json;

use super::cli::{NumberList, parse_number_list};
use super::{JobMode, Report, Series, deg};
use crate::sim::paper::contrast::{self, ContrastResult, ContrastSettings, NullSpaceTerm};
use crate::sim::{IdealSolution, PAPER_DOF, Settings, Setup, SimError, ideal_signal};

type Q = SVector<f64, PAPER_DOF>;

/// The contrast experiment.
pub struct Contrast;

/// The null-space term ν of eq. (9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum NullSpace {
    /// ν = 0: minimum-norm joint velocity.
    #[default]
    None,
    /// ν = k (q_c − q): stay near a centre posture.
    Centre,
}

/// The parameters of the contrast.
#[derive(Debug, Clone, PartialEq)]
pub struct ContrastParams {
    /// The index of the primary IK run (the other is run too, for comparison).
    pub null_space: NullSpace,
    /// k of ν = k (q_c − q) [1/s].
    pub centre_gain: f64,
    /// q_c [deg]; empty: q(0).
    pub centre_deg: Vec<f64>,
    /// ω of the computed-torque loop [rad/s].
    pub bandwidth: f64,
}

impl Default for ContrastParams {
    fn default() -> Self {
        ContrastParams {
            null_space: NullSpace::None,
            centre_gain: contrast::DEFAULT_CENTRE_GAIN,
            centre_deg: Vec::new(),
            bandwidth: contrast::DEFAULT_BANDWIDTH,
        }
    }
}

impl ContrastParams {
    fn term(&self, kind: NullSpace) -> NullSpaceTerm {
        match kind {
            NullSpace::None => NullSpaceTerm::None,
            NullSpace::Centre => NullSpaceTerm::Centre {
                gain: self.centre_gain,
                centre: self.centre_deg.iter().map(|d| d.to_radians()).collect(),
            },
        }
    }

    /// The other index.
    fn alternative(&self) -> NullSpace {
        match self.null_space {
            NullSpace::None => NullSpace::Centre,
            NullSpace::Centre => NullSpace::None,
        }
    }
}

/// The IK + computed-torque motions (with both indices) and the learnt (ideal) one.
#[derive(Debug, Clone)]
pub struct ContrastOutcome {
    pub setup: Arc<Setup<PAPER_DOF>>,
    /// The run with the chosen index.
    pub result: ContrastResult<PAPER_DOF>,
    /// The run with the other index.
    pub alternative: ContrastResult<PAPER_DOF>,
    pub ideal: Option<Arc<IdealSolution<PAPER_DOF>>>,
    /// Jᵀ v_d(t) along q_d: the torque of the learnt motion's feedforward [N·m].
    pub ideal_torque: Vec<[f64; PAPER_DOF]>,
    /// Why there is no ideal motion, if there is none.
    pub ideal_error: Option<String>,
}

/// Runs the ideal motion and the IK contrast with both indices.
pub fn contrast_runs(settings: &Settings, p: &ContrastParams) -> Result<ContrastOutcome, SimError> {
    for (i, d) in p.centre_deg.iter().enumerate() {
        if !(d.is_finite() && d.abs() <= 720.0) {
            return Err(SimError::invalid(
                format!("contrast.centre_deg[{i}] (--centre-deg)"),
                *d,
                "a joint angle must be finite, within ±720°",
            ));
        }
    }
    let setup = Arc::new(Setup::<PAPER_DOF>::new(settings)?);
    let (ideal, ideal_error) = match ideal_signal(&setup) {
        Ok(id) => (Some(Arc::new(id)), None),
        Err(e) => (None, Some(e.to_string())),
    };
    let run = |kind| {
        contrast::run(
            &setup,
            ideal.as_deref(),
            &ContrastSettings {
                null_space: p.term(kind),
                bandwidth: p.bandwidth,
            },
        )
    };
    let result = run(p.null_space)?;
    let alternative = run(p.alternative())?;
    let arm = setup.arm();
    let ideal_torque = ideal.as_ref().map_or_else(Vec::new, |id| {
        id.q.iter()
            .zip(&id.v)
            .map(|(q, v)| (arm.jacobian(&Q::from(*q)).transpose() * Vector2::from(*v)).into())
            .collect()
    });
    Ok(ContrastOutcome {
        setup,
        result,
        alternative,
        ideal,
        ideal_torque,
        ideal_error,
    })
}

/// Options of `bernstein contrast`.
#[derive(Debug, Args, Clone)]
pub struct ContrastCli {
    /// The index of the primary IK run (the other is run too, for comparison).
    #[arg(long, value_enum, default_value_t = NullSpace::None)]
    pub null_space: NullSpace,
    /// Gain k of the centring term [1/s].
    #[arg(long, default_value_t = contrast::DEFAULT_CENTRE_GAIN)]
    pub centre_gain: f64,
    /// Centre posture q_c as a comma-separated list [deg] (default: q(0)).
    #[arg(long, value_parser = parse_number_list)]
    pub centre_deg: Option<NumberList>,
    /// Bandwidth ω of the computed-torque loop, K_p = ω², K_d = 2ω [rad/s].
    #[arg(long, default_value_t = contrast::DEFAULT_BANDWIDTH)]
    pub bandwidth: f64,
}

impl JobMode for Contrast {
    type Params = ContrastParams;
    type Outcome = ContrastOutcome;
    type Cli = ContrastCli;

    const KEY: &'static str = "contrast";
    const RUNS_THE_WORLD: bool = true;
    const LABEL: &'static str = "Contrast";
    const BLURB: &'static str = "Eqs. (9)–(10): pseudo-inverse IK with a performance index + computed \
         torque, against the motion learnt without any index (q_d).";
    const ABOUT: &'static str =
        "Eqs. (9)-(10): pseudo-inverse IK + computed torque, against the learnt motion.";
    const OPTION_FIELDS: &'static [super::OptionFields] = &[&[
        ("centre_gain", "contrast.null_space.gain"),
        ("bandwidth", "contrast.bandwidth"),
    ]];

    fn default_params(&self, _base: &Settings) -> ContrastParams {
        ContrastParams::default()
    }

    fn cli_params(&self, _base: &Settings, cli: &ContrastCli) -> ContrastParams {
        ContrastParams {
            null_space: cli.null_space,
            centre_gain: cli.centre_gain,
            centre_deg: cli.centre_deg.clone().map(|l| l.0).unwrap_or_default(),
            bandwidth: cli.bandwidth,
        }
    }

    fn compute(&self, base: &Settings, p: &ContrastParams) -> Result<ContrastOutcome, SimError> {
        contrast_runs(base, p)
    }

    fn series(&self, o: &ContrastOutcome) -> Vec<Series> {
        let r = &o.result;
        vec![
            Series::scalar("t", "s", &r.t),
            Series::rows("q_ik", "rad", &r.q_ik),
            Series::rows("x_ik", "m", &r.x_ik),
            Series::rows("q_arm", "rad", &r.q_arm),
            Series::rows("x_arm", "m", &r.x_arm),
            Series::rows("torque", "N·m", &r.torque),
            Series::rows("x_d", "m", &r.x_d),
        ]
    }

    fn report(&self, p: &ContrastParams, o: &ContrastOutcome) -> Report {
        let (pr, q) = (&o.result, &o.alternative);
        let diff_max = pr
            .q_ik
            .iter()
            .zip(&q.q_ik)
            .map(|(x, y)| (Q::from(*x) - Q::from(*y)).norm())
            .fold(0.0, f64::max);
        let x_diff_max = pr
            .x_ik
            .iter()
            .zip(&q.x_ik)
            .map(|(x, y)| (Vector2::from(*x) - Vector2::from(*y)).norm())
            .fold(0.0, f64::max);
        let rms_diff = contrast::joint_path_distance(&pr.q_ik, &q.q_ik);
        let mut out = String::new();
        let _ = writeln!(
            out,
            "contrast: resolved-rate IK (eq. 9) + computed torque (ω = {} rad/s) on the preset's curve",
            p.bandwidth
        );
        for r in [pr, q] {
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
        if let Some(ns) = pr.summary.ideal_null_speed_rms {
            let _ = writeln!(
                out,
                "  ideal q_d: null-space speed {ns:.4} rad/s, torque Jᵀv_d RMS [{}] N·m",
                pr.summary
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
        let json = json!({
            "primary": pr.summary,
            "alternative": q.summary,
            "ik_paths_rms_difference": rms_diff,
            "ik_paths_max_difference": diff_max,
            "ik_paths_endpoint_difference_max": x_diff_max,
        });
        Report {
            notes: o
                .ideal_error
                .iter()
                .map(|e| format!("no ideal signal: {e}"))
                .collect(),
            summary: out,
            json,
        }
    }
}
