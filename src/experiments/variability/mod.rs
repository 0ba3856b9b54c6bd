//! Variability, Section 8: perturbed initial postures, each learnt by eq. (41): the
//! joint motions differ, the endpoint paths do not (the spread lies in ker J).
//!
//! JSON (`bernstein variability --json`): VariabilityResult — `settings`,
//! `initial_postures` [rad], `start_offsets` [m], `trial` and `ideal` (Spread: `joint`,
//! `joint_motion` [rad], `endpoint`, `endpoint_path`, `joint_at_endpoint` [m], `ratio`,
//! `path_ratio` [–], `ucm_parallel`, `ucm_orthogonal`, `joint_start`, `joint_end` [rad]),
//! `tracking_error` [m].

use std::fmt::Write as _;

use clap::Args;
use nalgebra::SVector;

use super::{JobMode, Report, Series, Staged, Stages, Steps};
use crate::sim::error::grouped;
use crate::sim::mechanics::arm::Arm;
use crate::sim::paper::variability::{
    self, PerturbMode, VariabilityResult, VariabilityRun, VariabilitySettings,
};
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

impl VariabilityOutcome {
    /// One row per case as CSV: its initial posture q⁰ [rad] and how far its start point
    /// lies from x(q(0)) [m].
    pub fn cases_csv(&self) -> String {
        let r = &self.result;
        let joints = r.initial_postures.first().map_or(0, Vec::len);
        let mut s = String::from("case");
        for i in 1..=joints {
            s.push_str(&format!(",q0_{i}_rad"));
        }
        s.push_str(",start_offset_m\n");
        for (c, q) in r.initial_postures.iter().enumerate() {
            s.push_str(&(c + 1).to_string());
            for v in q {
                s.push_str(&format!(",{v}"));
            }
            let offset = r.start_offsets.get(c).copied().unwrap_or(f64::NAN);
            s.push_str(&format!(",{offset}\n"));
        }
        s
    }
}

/// Learns every case and keeps each one's endpoint path.
pub fn cases(
    settings: &Settings,
    vs: &VariabilitySettings,
) -> Result<VariabilityOutcome, SimError> {
    let result = variability::run::<PAPER_DOF>(settings, vs)?;
    outcome(settings, result)
}

/// The outcome of a finished run: each case's endpoint path.
fn outcome(settings: &Settings, result: VariabilityResult) -> Result<VariabilityOutcome, SimError> {
    let arm = Arm::<PAPER_DOF>::new(&settings.arm)?;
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

/// The cases learnt a batch per slice: as many as there are cores natively (one slice
/// keeps them all busy), one in the browser (a case of the paper's 10 trials costs a few
/// tens of milliseconds there). Drawing the postures is the first slice.
struct Cases {
    base: Settings,
    run: VariabilityRun<PAPER_DOF>,
    batch: usize,
}

impl Cases {
    /// The run of `params` on `base`, `batch` cases a slice.
    fn steps(base: Settings, params: VariabilitySettings, batch: usize) -> Staged<Cases> {
        Staged::new(move || {
            Ok(Cases {
                run: VariabilityRun::new(&base, &params)?,
                base,
                batch,
            })
        })
    }
}

impl Stages for Cases {
    type Outcome = VariabilityOutcome;

    fn is_done(&self) -> bool {
        self.run.is_done()
    }

    fn advance(&mut self) -> Result<(), SimError> {
        self.run.run_next(self.batch)
    }

    fn progress(&self) -> f64 {
        self.run.cases_done() as f64 / self.run.cases().max(1) as f64
    }

    fn finish(self) -> Result<VariabilityOutcome, SimError> {
        outcome(&self.base, self.run.finish())
    }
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
    /// Number of perturbed cases (2 ..= [`variability::MAX_CASES`]).
    #[arg(long, default_value_t = variability::DEFAULT_CASES,
          help = format!("Number of perturbed cases (2 ..= {})", grouped(variability::MAX_CASES)))]
    pub cases: usize,
    /// Seed of the perturbations.
    #[arg(long, default_value_t = variability::DEFAULT_SEED)]
    pub seed: u64,
    /// Size of each perturbation [deg].
    #[arg(long, default_value_t = variability::DEFAULT_SPREAD_DEG)]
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
    const RUNS_THE_WORLD: bool = true;
    const LABEL: &'static str = "Variability";
    const BLURB: &'static str = "Section 8: perturbed initial postures, each learnt: the joint motions \
         differ, the endpoint paths do not.";
    const ABOUT: &'static str =
        "Section 8: perturbed initial postures, joint spread against endpoint spread.";
    /// Each case is a learning session with the learning settings, gravity included.
    const LEAVES_GRAVITY_OUT: bool = false;
    const OPTION_FIELDS: &'static [super::OptionFields] = &[&[
        ("cases", "variability.cases"),
        ("spread", "variability.spread_deg"),
        ("trials", "variability.trials"),
    ]];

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

    fn start(
        &'static self,
        base: Settings,
        params: VariabilitySettings,
    ) -> Box<dyn Steps<VariabilityOutcome>> {
        let batch = if cfg!(target_arch = "wasm32") {
            1
        } else {
            std::thread::available_parallelism().map_or(1, |n| n.get())
        };
        Box::new(Cases::steps(base, params, batch))
    }

    fn compute(
        &self,
        base: &Settings,
        p: &VariabilitySettings,
    ) -> Result<VariabilityOutcome, SimError> {
        cases(base, p)
    }

    fn series(&self, o: &VariabilityOutcome) -> Vec<Series> {
        vec![Series::runs("endpoint_paths", "m", &o.endpoint_paths)]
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::Cancel;
    use crate::sim::task::presets;

    #[test]
    fn the_sliced_run_equals_the_whole_run_and_reports_progress() {
        let s = presets::paper();
        let p = VariabilitySettings {
            cases: 3,
            trials: 2,
            ..VariabilitySettings::default()
        };
        let whole = cases(&s, &p).unwrap();
        let mut steps = Cases::steps(s.clone(), p.clone(), 1);
        let mut seen = Vec::new();
        let sliced = loop {
            if let Some(r) = steps.step() {
                break r.unwrap();
            }
            seen.push(steps.progress());
        };
        assert_eq!(sliced.result, whole.result);
        assert_eq!(sliced.endpoint_paths, whole.endpoint_paths);
        // Postures drawn, then one case a slice.
        assert_eq!(seen, [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0]);
    }

    #[test]
    fn a_cancelled_run_stops_between_cases() {
        let s = presets::paper();
        let p = VariabilitySettings {
            cases: 4,
            trials: 1,
            ..VariabilitySettings::default()
        };
        let cancel = Cancel::new();
        let mut calls = 0;
        let r = Variability.run(
            &s,
            &p,
            &mut |_| {
                calls += 1;
                if calls == 2 {
                    cancel.cancel();
                }
            },
            &cancel,
        );
        assert_eq!(r.err(), Some(crate::experiments::RunError::Cancelled));
    }
}
