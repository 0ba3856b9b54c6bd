//! `bernstein bench`: wall time of the whole paper experiment.

use std::time::Instant;

use anyhow::Result;
use clap::Args;

use bernstein::sim::{Session4, presets};

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// How many times to run the experiment (after one warm-up run).
    #[arg(long, default_value_t = 30, allow_negative_numbers = true)]
    pub repeat: usize,
    /// Trials per experiment.
    #[arg(long, default_value_t = 10, allow_negative_numbers = true)]
    pub trials: usize,
}

/// Ideal signal + `trials` trials of the paper preset; returns the final RMS error [m].
pub fn paper_experiment(trials: usize) -> Result<f64> {
    let mut s = Session4::new(&presets::paper())?;
    s.run(trials)?;
    Ok(s.metrics().last().map_or(f64::NAN, |m| m.rms_pos_err))
}

pub fn bench(a: &BenchArgs) -> Result<()> {
    let repeat = a.repeat.clamp(1, 100_000);
    paper_experiment(a.trials)?;
    let mut times = Vec::with_capacity(repeat);
    for _ in 0..repeat {
        let t0 = Instant::now();
        std::hint::black_box(paper_experiment(a.trials)?);
        times.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    println!(
        "paper experiment (ideal signal + {} trials, dt = 1 ms, RK4), {repeat} runs: min {:.3} ms, max {:.3} ms",
        a.trials,
        times[0],
        times[times.len() - 1]
    );
    println!("median {median:.3} ms per experiment");
    Ok(())
}
