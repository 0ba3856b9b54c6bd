//! `bernstein bench`: wall time of the whole paper experiment.

use std::time::Instant;

use anyhow::Result;
use clap::Args;

use bernstein::sim::paper::handwriting::HandwritingRun;
use bernstein::sim::task::handwriting_presets;
use bernstein::sim::task::spec::CurveSpec;
use bernstein::sim::task::written;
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

/// Ideal signal + `trials` trials of the handwriting table preset; returns the final RMS
/// tangential error [m].
pub fn handwriting_experiment(trials: usize) -> Result<f64> {
    let mut r = HandwritingRun::new(&handwriting_presets::default_settings())?;
    r.run(trials)?;
    Ok(r.metrics()
        .last()
        .map_or(f64::NAN, |m| m.rms_tangential_err))
}

/// What the app does between the release of a drawn stroke and its first learnt trial:
/// the stroke (a loop of 25 points near the α, as the browser test draws it) becomes the
/// curve with its suggested duration, is validated, and the ideal signal and trial 1 are
/// computed. Returns trial 1's RMS error [m].
pub fn stroke_to_first_trial() -> Result<f64> {
    let stroke: Vec<[f64; 2]> = (0..=24)
        .map(|k| {
            let a = k as f64 / 24.0 * std::f64::consts::TAU;
            [-0.02 + 0.03 * a.sin(), 0.33 - 0.02 * (1.0 - a.cos())]
        })
        .collect();
    let strokes = vec![stroke];
    let mut settings = presets::paper();
    settings.task.duration = written::suggested_duration(&strokes)?;
    settings.task.curve = CurveSpec::Strokes { strokes };
    let mut s = Session4::new(&settings)?;
    s.run(1)?;
    Ok(s.metrics().last().map_or(f64::NAN, |m| m.rms_pos_err))
}

/// Median, min and max wall time [ms] of `repeat` runs of `f` after one warm-up run.
fn time(repeat: usize, f: impl Fn() -> Result<f64>) -> Result<(f64, f64, f64)> {
    f()?;
    let mut times = Vec::with_capacity(repeat);
    for _ in 0..repeat {
        let t0 = Instant::now();
        std::hint::black_box(f()?);
        times.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    Ok((times[times.len() / 2], times[0], times[times.len() - 1]))
}

pub fn bench(a: &BenchArgs) -> Result<()> {
    let repeat = a.repeat.clamp(1, 100_000);
    // The handwriting experiment first: the paper's median stays the last line.
    let (hw_median, lo, hi) = time(repeat, || handwriting_experiment(a.trials))?;
    println!(
        "handwriting experiment (table, ideal signal + {} trials, dt = 1 ms, RK4 with the contact force every stage), {repeat} runs: min {lo:.3} ms, max {hi:.3} ms",
        a.trials
    );
    println!("median {hw_median:.3} ms per handwriting experiment");
    let (st_median, lo, hi) = time(repeat, stroke_to_first_trial)?;
    println!(
        "a drawn stroke to its first learnt trial (curve, validation, ideal signal, trial 1; the app adds at most a frame), {repeat} runs: median {st_median:.3} ms, min {lo:.3} ms, max {hi:.3} ms"
    );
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
