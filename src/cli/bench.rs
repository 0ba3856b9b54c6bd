//! `bernstein bench`: wall time of the handwriting and the paper experiment and of a drawn
//! stroke's first trial ([`bernstein::experiments::bench`]).

use super::stdout;
use std::time::Instant;

use anyhow::Result;
use clap::Args;

use bernstein::experiments::bench::{
    Timing, WORLDS, handwriting_experiment, paper_experiment, stroke_to_first_trial, time_runs,
    world_experiment,
};
use bernstein::sim::SimError;
use bernstein::sim::paper::ilc::check_trial_count;

/// Most runs `bench` times (a thousand paper experiments take a few seconds).
const MAX_REPEAT: usize = 1000;

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// How many times to run the experiment (after one warm-up run).
    #[arg(long, default_value_t = 30)]
    pub repeat: usize,
    /// Trials per experiment.
    #[arg(long, default_value_t = 10)]
    pub trials: usize,
}

/// [`time_runs`] on this process's monotonic clock.
fn time(repeat: usize, f: impl FnMut() -> Result<f64, SimError>) -> Result<Timing, SimError> {
    let start = Instant::now();
    time_runs(repeat, || start.elapsed().as_secs_f64() * 1e3, f)
}

pub fn bench(a: &BenchArgs) -> Result<()> {
    if !(1..=MAX_REPEAT).contains(&a.repeat) {
        anyhow::bail!(
            "invalid option `--repeat` = {}: must be between 1 and {MAX_REPEAT}",
            a.repeat
        );
    }
    let (repeat, trials) = (a.repeat, check_trial_count(a.trials)?);
    // The handwriting experiment first: the paper's median stays the last line.
    let hw = time(repeat, || handwriting_experiment(trials))?;
    stdout::println(&format!(
        "handwriting experiment (table, ideal signal + {trials} trials, dt = 1 ms, RK4 with the contact force every stage), {repeat} runs: min {:.3} ms, max {:.3} ms",
        hw.min, hw.max
    ))?;
    stdout::println(&format!(
        "median {:.3} ms per handwriting experiment",
        hw.median
    ))?;
    let st = time(repeat, stroke_to_first_trial)?;
    stdout::println(&format!(
        "a drawn stroke to its first learnt trial (curve, validation, ideal signal, trial 1; the app adds at most a frame), {repeat} runs: median {:.3} ms, min {:.3} ms, max {:.3} ms",
        st.median, st.min, st.max
    ))?;
    // What the worlds outside the paper's cost, before the paper's own line.
    for (label, key) in WORLDS {
        let w = time(repeat, || world_experiment(key, trials))?;
        stdout::println(&format!(
            "paper experiment, {label}: median {:.3} ms, min {:.3} ms",
            w.median, w.min
        ))?;
    }
    let paper = time(repeat, || paper_experiment(trials))?;
    stdout::println(&format!(
        "paper experiment (ideal signal + {trials} trials, dt = 1 ms, RK4), {repeat} runs: min {:.3} ms, max {:.3} ms",
        paper.min, paper.max
    ))?;
    stdout::println(&format!("median {:.3} ms per experiment", paper.median))?;
    Ok(())
}
