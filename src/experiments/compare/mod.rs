//! Without reward: the paper's ILC beside three learners from a reward (CMA-ES, PI²,
//! PI^BB) and the model-based contrast, on the same arm and task, counted in rollouts
//! executed (see [`crate::sim::paper::compare`]).
//!
//! JSON (`bernstein compare --json`): `{"learners": [{"key", "label", "settings", "seeds",
//! "rollouts_to_1mm", "rollouts_to_0_1mm", "rollouts_to_basis_optimum" (the optimum +10 %;
//! null: not within budget), "seeds_rollouts_to_1mm" (each seed's), "final_rms" [m], "basis_fit", "basis_optimum" [m] (reward
//! learners), "failed", "curve": [{"rollouts", "rms_median", "rms_q25", "rms_q75"} [m]]}],
//! "budget", "count" ("all" or "perturbed"), "basis_fit", "basis_optimum" [m],
//! "basis_optimum_failed", "plant", "noise", "disturbance", "seconds"}`;
//! a run stopped before every learner finished (Ctrl-C) has `"partial": true` and the
//! curves so far. On an arm from a robot description (`--robot`, see
//! [`crate::experiments::arm`]) it adds `robot` (as `bernstein arm`'s, without `limits`)
//! and `params` (the arm's settings), and `plant`, `noise`, `disturbance` are the arm's.
//!
//! | file | what |
//! |---|---|
//! | [`run`] | the run a slice at a time, its outcome |
//! | [`csv`] | the curves as CSV |
//! | [`report`] | the summary table and the JSON |
//! | [`shard`] | a share of the comparison as a document (`--shard K/N`), the join of shares |
//! | [`link`] | the settings in a link |
//! | [`cli`] | the command line's options and files (the figure drawn by the layer above) |

pub mod cli;
pub mod csv;
pub mod link;
pub mod report;
pub mod run;
pub mod shard;

use std::sync::Arc;

use super::{CliOutput, JobMode, OutputFile, Report, Steps, to_end};
use crate::sim::paper::compare::CompareSettings;
use crate::sim::{Settings, SimError};
pub use cli::{CompareArgs, CompareCli, CompareFigure, CountKind, LearnerList, ScheduleKind};
pub use link::{from_link, link};
pub use report::{after_columns, count, count_to, error_after, table};
pub use run::CompareOutcome;
use run::Tracks;

/// The comparison.
pub struct Compare;

impl JobMode for Compare {
    type Params = CompareSettings;
    type Outcome = CompareOutcome;
    type Cli = CompareArgs;

    const KEY: &'static str = "compare";
    const LABEL: &'static str = "Without reward";
    const BLURB: &'static str = "ILC (eq. 41, no reward) beside CMA-ES, PI² and PI^BB \
         (learning from a reward) and computed torque (eqs. 9–10): the error against \
         rollouts executed.";
    const ABOUT: &'static str =
        "ILC beside reward-based learners (CMA-ES, PI², PI^BB) and the model-based contrast.";
    const RUNS_THE_WORLD: bool = true;
    /// Every learner starts from ILC's first feedforward, gravity's included.
    const LEAVES_GRAVITY_OUT: bool = false;

    fn failure(&self, o: &CompareOutcome) -> Option<String> {
        o.result.learners.iter().find_map(|l| {
            l.failed
                .as_ref()
                .map(|f| format!("{}: {f}", l.learner.key()))
        })
    }

    fn default_params(&self, _base: &Settings) -> CompareSettings {
        CompareSettings::default()
    }

    fn cli_params(&self, _base: &Settings, cli: &CompareArgs) -> CompareSettings {
        cli.settings()
    }

    fn start(
        &'static self,
        base: Settings,
        params: CompareSettings,
    ) -> Box<dyn Steps<CompareOutcome>> {
        Box::new(Tracks::steps(base, params))
    }

    fn compute(&self, base: &Settings, p: &CompareSettings) -> Result<CompareOutcome, SimError> {
        to_end(Tracks::steps(base.clone(), p.clone()))
    }

    /// The (learner, seed) units, named `pi2 seed 3` (`model` alone).
    fn units(&self, p: &CompareSettings, base: &Settings) -> Option<Result<Vec<String>, SimError>> {
        Some(p.validate().map(|()| {
            p.units(shard::random(p, base))
                .into_iter()
                .map(|(l, s)| match l {
                    crate::sim::paper::compare::Learner::Model => "model".to_string(),
                    _ => format!("{} seed {}", l.key(), s + 1),
                })
                .collect()
        }))
    }

    fn report(&self, p: &CompareSettings, o: &CompareOutcome) -> Report {
        report::report(p, o)
    }

    fn cli_outputs(&self, cli: &CompareArgs) -> Vec<CliOutput> {
        let cli = &cli.cli;
        [
            CliOutput::file("--csv", cli.csv.as_deref(), &["csv"]),
            CliOutput::file("--png", cli.png.as_deref(), &["png"]),
            CliOutput::file("--svg", cli.svg.as_deref(), &["svg"]),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    fn cli_files(
        &self,
        cli: &CompareArgs,
        _params: &CompareSettings,
        o: &Arc<CompareOutcome>,
    ) -> Result<Vec<OutputFile>, String> {
        cli.cli.files(o)
    }
}

#[cfg(test)]
mod tests;
