//! `bernstein bench`: wall time of the handwriting and the paper experiment and of a drawn
//! stroke's first trial ([`bernstein::experiments::bench`]).

use std::time::Instant;

use anyhow::Result;
use clap::Args;

use bernstein::experiments::bench::{
    handwriting_experiment, paper_experiment, stroke_to_first_trial, time_runs,
};

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// How many times to run the experiment (after one warm-up run).
    #[arg(long, default_value_t = 30, allow_negative_numbers = true)]
    pub repeat: usize,
    /// Trials per experiment.
    #[arg(long, default_value_t = 10, allow_negative_numbers = true)]
    pub trials: usize,
}

/// [`time_runs`] on this process's monotonic clock.
fn time(repeat: usize, f: impl Fn() -> Result<f64>) -> Result<(f64, f64, f64)> {
    let start = Instant::now();
    let t = time_runs(repeat, || start.elapsed().as_secs_f64() * 1e3, f)?;
    Ok((t.median, t.min, t.max))
}

pub fn bench(a: &BenchArgs) -> Result<()> {
    let repeat = a.repeat.clamp(1, 100_000);
    // The handwriting experiment first: the paper's median stays the last line.
    let (hw_median, lo, hi) = time(repeat, || Ok(handwriting_experiment(a.trials)?))?;
    println!(
        "handwriting experiment (table, ideal signal + {} trials, dt = 1 ms, RK4 with the contact force every stage), {repeat} runs: min {lo:.3} ms, max {hi:.3} ms",
        a.trials
    );
    println!("median {hw_median:.3} ms per handwriting experiment");
    let (st_median, lo, hi) = time(repeat, || Ok(stroke_to_first_trial()?))?;
    println!(
        "a drawn stroke to its first learnt trial (curve, validation, ideal signal, trial 1; the app adds at most a frame), {repeat} runs: median {st_median:.3} ms, min {lo:.3} ms, max {hi:.3} ms"
    );
    let (median, lo, hi) = time(repeat, || Ok(paper_experiment(a.trials)?))?;
    println!(
        "paper experiment (ideal signal + {} trials, dt = 1 ms, RK4), {repeat} runs: min {lo:.3} ms, max {hi:.3} ms",
        a.trials
    );
    println!("median {median:.3} ms per experiment");
    Ok(())
}
