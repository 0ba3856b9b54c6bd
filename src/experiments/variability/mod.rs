//! Variability, Section 8: perturbed initial postures, each learnt by eq. (41): the
//! joint motions differ, the endpoint paths do not (the spread lies in ker J).
//!
//! JSON (`bernstein variability --json`): VariabilityResult — `settings`,
//! `initial_postures` [rad], `start_offsets` [m], `trial` and `ideal` (Spread: `joint`,
//! `joint_motion` [rad], `endpoint`, `endpoint_path`, `joint_at_endpoint` [m], `ratio`,
//! `path_ratio` [–], `ucm_parallel`, `ucm_orthogonal`, `joint_start`, `joint_end` [rad]),
//! `tracking_error` [m].

#[cfg(feature = "app")]
pub mod view;

use std::fmt::Write as _;

use clap::Args;
use nalgebra::SVector;

use super::{JobMode, Report};
use crate::sim::arm::Arm;
use crate::sim::variability::{self, PerturbMode, VariabilityResult, VariabilitySettings};
use crate::sim::{PAPER_DOF, Settings, SimError};

type Q = SVector<f64, PAPER_DOF>;

/// The variability experiment.
pub struct Variability;

/// The variability experiment with each case's endpoint path.
#[derive(Debug, Clone)]
pub struct VariabilityOutcome {
    pub arm: Arm<PAPER_DOF>,
    pub result: VariabilityResult,
    /// Trial k's endpoint path of each case [m].
    pub endpoint_paths: Vec<Vec<[f64; 2]>>,
    /// Sample time [s].
    pub dt: f64,
}

/// Learns every case and keeps each one's endpoint path.
pub fn cases(
    settings: &Settings,
    vs: &VariabilitySettings,
) -> Result<VariabilityOutcome, SimError> {
    let arm = Arm::<PAPER_DOF>::new(&settings.arm)?;
    let result = variability::run::<PAPER_DOF>(settings, vs)?;
    let endpoint_paths = result
        .trial_q
        .iter()
        .map(|case| {
            case.iter()
                .map(|q| {
                    let q: [f64; PAPER_DOF] =
                        std::array::from_fn(|k| q.get(k).copied().unwrap_or(0.0));
                    arm.endpoint(&Q::from(q)).into()
                })
                .collect()
        })
        .collect();
    Ok(VariabilityOutcome {
        arm,
        result,
        endpoint_paths,
        dt: settings.task.dt,
    })
}

/// Parses a perturbation kind: `dq` or `null`.
fn parse_perturb(s: &str) -> Result<PerturbMode, String> {
    match s {
        "dq" => Ok(PerturbMode::Dq),
        "null" => Ok(PerturbMode::Null),
        _ => Err(format!(
            "`{s}`: expected `dq` (q0 + δq, random direction; the curve follows the endpoint) \
             or `null` (a move along N_P: the same endpoint, the same curve)"
        )),
    }
}

/// Options of `bernstein variability`.
#[derive(Debug, Args, Clone)]
pub struct VariabilityCli {
    /// Number of perturbed cases (2 ..= 256).
    #[arg(long, default_value_t = variability::DEFAULT_CASES)]
    pub cases: usize,
    /// Seed of the perturbations.
    #[arg(long, default_value_t = variability::DEFAULT_SEED)]
    pub seed: u64,
    /// Size of each perturbation [deg].
    #[arg(long, default_value_t = variability::DEFAULT_SPREAD_DEG, allow_negative_numbers = true)]
    pub spread: f64,
    /// How q0 is perturbed: dq (q0 + δq, random direction; the curve follows the
    /// endpoint) or null (a move along N_P: the same endpoint, the same curve).
    #[arg(long, value_parser = parse_perturb, default_value = "dq")]
    pub mode: PerturbMode,
    /// The trial k whose joint and endpoint paths are compared.
    #[arg(long, default_value_t = 10)]
    pub trials: usize,
}

impl JobMode for Variability {
    type Params = VariabilitySettings;
    type Outcome = VariabilityOutcome;
    type Cli = VariabilityCli;

    const KEY: &'static str = "variability";
    const LABEL: &'static str = "Variability";
    const BLURB: &'static str = "Section 8: perturbed initial postures, each learnt: the joint motions \
         differ, the endpoint paths do not.";
    const ABOUT: &'static str =
        "Section 8: perturbed initial postures, joint spread against endpoint spread.";
    /// Each case is a learning session with the learning settings, gravity included.
    const LEAVES_GRAVITY_OUT: bool = false;

    fn default_params(&self, _base: &Settings) -> VariabilitySettings {
        VariabilitySettings::default()
    }

    fn cli_params(&self, _base: &Settings, cli: &VariabilityCli) -> VariabilitySettings {
        VariabilitySettings {
            cases: cli.cases,
            seed: cli.seed,
            spread_deg: cli.spread,
            mode: cli.mode,
            trials: cli.trials,
        }
    }

    fn compute(
        &self,
        base: &Settings,
        p: &VariabilitySettings,
    ) -> Result<VariabilityOutcome, SimError> {
        cases(base, p)
    }

    fn report(&self, s: &VariabilitySettings, o: &VariabilityOutcome) -> Report {
        let r = &o.result;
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
        Report {
            notes: Vec::new(),
            summary: out,
            json: serde_json::to_value(r).unwrap_or(serde_json::Value::Null),
        }
    }
}
