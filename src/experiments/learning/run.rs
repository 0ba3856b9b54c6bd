//! A learning run headless: the trials of one setup, one after another, for the command
//! line (`bernstein run`) and the Python package alike.
//!
//! The run streams: every trial's metrics are kept, its time series only as long as the
//! caller's `each` takes with it (the command line writes a CSV; Python keeps the trials
//! it was asked for), so memory does not grow with the trial count. Before the work,
//! settings that would need more memory than [`MEMORY_LIMIT`] are refused.

use std::fmt::Display;
use std::sync::Arc;

use anyhow::{Result, bail};

use crate::experiments::Cancel;
use crate::experiments::learning::doc::run_json;
use crate::sim::paper::gravity_report::{self, GravityReport};
use crate::sim::{PAPER_DOF, Session4, Settings, Setup, SimError, TrialRecord};

/// Most memory a run may need; settings that need more are refused before the work.
pub const MEMORY_LIMIT: u64 = 1 << 30;

/// Memory a streamed run of `steps` time steps needs at its peak [bytes], from the sizes of
/// what is alive at once, per sample: the target at whole and half steps (2 × 48 B), the
/// ideal solution (152 B), three trial records (the first, the latest and the one being
/// computed, 3 × 136 B) and two copies of the learned signal (2 × 16 B); 10 % more for
/// the allocator, and 16 MiB for the program.
pub fn memory_needed(steps: usize) -> u64 {
    let per_sample = 2 * 48 + 152 + 3 * 136 + 2 * 16;
    (16 << 20) + (steps as u64 + 1) * per_sample * 11 / 10
}

/// The experiment of `settings`, refused when a run of it would need more than
/// [`MEMORY_LIMIT`]: [`memory_needed`] and, on top, `extra.0` bytes and `extra.1` bytes
/// per time sample (what the caller keeps besides, e.g. a recording's frames).
pub fn setup_within_memory(settings: &Settings, extra: (u64, u64)) -> Result<Setup<PAPER_DOF>> {
    let exp = Setup::<PAPER_DOF>::new(settings)?;
    let need = memory_needed(exp.steps) + extra.0 + (exp.steps as u64 + 1) * extra.1;
    if need > MEMORY_LIMIT {
        bail!(
            "`task.dt` = {}: {} steps over {} s need about {:.1} GB of memory, more than the \
             {} GB allowed; choose a larger dt (--dt) or a shorter task.duration",
            settings.task.dt,
            exp.steps,
            exp.duration(),
            need as f64 / 1e9,
            MEMORY_LIMIT >> 30
        );
    }
    Ok(exp)
}

/// Why the trials stopped before the last one; `E` is what the caller's `each` can fail
/// with (the command line's output error).
#[derive(Debug)]
pub enum Stop<E> {
    /// A trial failed (it diverged, the Jacobian became singular, …).
    Failed(SimError),
    /// The run was cancelled (Ctrl-C, SIGTERM) between trials.
    Interrupted,
    /// The caller's `each` failed (writing a trial's file).
    Output(E),
}

/// What a learning run leaves: the session (its setup, metrics of every trial, the first
/// and the latest record, the ideal signal) and why it stopped early, if it did.
pub struct LearningRun<E> {
    pub session: Session4,
    pub stop: Option<Stop<E>>,
}

/// Runs `trials` learning trials of `setup`, each checked for `cancel` before it starts.
/// After every trial `each(setup, record)` gets the trial's record (to write or keep it);
/// its error stops the run. The session keeps only the first and the latest record.
pub fn learn<E>(
    setup: Setup<PAPER_DOF>,
    trials: usize,
    cancel: &Cancel,
    mut each: impl FnMut(&Setup<PAPER_DOF>, &Arc<TrialRecord<PAPER_DOF>>) -> Result<(), E>,
) -> LearningRun<E> {
    let mut session = Session4::from_setup(Arc::new(setup)).with_record_limit(2);
    let mut stop = None;
    for _ in 0..trials {
        if cancel.is_cancelled() {
            stop = Some(Stop::Interrupted);
            break;
        }
        let rec = match session.step() {
            Ok(rec) => rec,
            Err(e) => {
                stop = Some(Stop::Failed(e));
                break;
            }
        };
        if let Err(e) = each(session.setup(), &rec) {
            stop = Some(Stop::Output(e));
            break;
        }
    }
    LearningRun { session, stop }
}

impl<E> LearningRun<E> {
    /// How many trials finished.
    pub fn done(&self) -> usize {
        self.session.trial_count()
    }

    /// What gravity does to the ideal motion (Section 6), when there is gravity and an
    /// ideal signal.
    pub fn gravity(&self) -> Result<Option<GravityReport>, SimError> {
        match self.session.ideal() {
            Ok(id) => gravity_report::report(self.session.setup(), id),
            Err(_) => Ok(None),
        }
    }
}

impl<E: Display> LearningRun<E> {
    /// Why the run stopped early, as the JSON's `error` says it.
    pub fn stop_text(&self) -> Option<String> {
        self.stop.as_ref().map(|s| match s {
            Stop::Failed(e) => e.to_string(),
            Stop::Interrupted => format!("interrupted at trial {}", self.done() + 1),
            Stop::Output(e) => e.to_string(),
        })
    }

    /// The document of `bernstein run --json`.
    pub fn json(&self, gravity: Option<&GravityReport>) -> serde_json::Value {
        run_json(&self.session, gravity, self.stop_text().as_deref())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::task::presets;

    #[test]
    fn the_memory_estimate_allows_the_presets_and_refuses_the_finest_steps() {
        assert!(memory_needed(2_000) < 20 << 20);
        assert!(memory_needed(1_000_000) < MEMORY_LIMIT);
        assert!(memory_needed(2_000_000) > MEMORY_LIMIT);
    }

    #[test]
    fn a_run_does_its_trials_keeps_two_records_and_stops_when_cancelled() {
        let setup = || setup_within_memory(&presets::paper(), (0, 0)).expect("the paper's setup");
        let mut seen = Vec::new();
        let run = learn::<String>(setup(), 3, &Cancel::new(), |_, r| {
            seen.push(r.trial);
            Ok(())
        });
        assert!(run.stop.is_none());
        assert_eq!(seen, [1, 2, 3]);
        assert_eq!(run.done(), 3);
        assert_eq!(run.session.metrics().len(), 3);
        assert!(run.session.records().len() <= 2);
        assert_eq!(run.json(None)["trials"].as_array().map(Vec::len), Some(3));

        let cancel = Cancel::new();
        let run = learn::<String>(setup(), 5, &cancel, |_, r| {
            if r.trial == 2 {
                cancel.cancel();
            }
            Ok(())
        });
        assert_eq!(run.done(), 2);
        assert!(matches!(run.stop, Some(Stop::Interrupted)));
        assert_eq!(run.stop_text().as_deref(), Some("interrupted at trial 3"));

        let run = learn(setup(), 5, &Cancel::new(), |_, r| {
            if r.trial == 1 {
                Err("disk full")
            } else {
                Ok(())
            }
        });
        assert_eq!(run.done(), 1);
        assert_eq!(run.stop_text().as_deref(), Some("disk full"));
    }
}
