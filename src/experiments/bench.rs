//! The experiments `bernstein bench` and the browser's `?bench` time, written once.

use crate::sim::paper::handwriting::HandwritingRun;
use crate::sim::task::handwriting_presets;
use crate::sim::task::reality::{ErrorKind, PlantError};
use crate::sim::task::spec::CurveSpec;
use crate::sim::task::written;
use crate::sim::{Session4, Settings, SimError, task::presets};

/// Median, min and max wall time [ms] of some runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    pub median: f64,
    pub min: f64,
    pub max: f64,
}

/// Times `repeat` (at least 1) runs of `f` after one warm-up run, reading the time in ms
/// from `now_ms` (a monotonic clock: `Instant` natively, `performance.now()` in a browser).
pub fn time_runs<T, E>(
    repeat: usize,
    now_ms: impl Fn() -> f64,
    mut f: impl FnMut() -> Result<T, E>,
) -> Result<Timing, E> {
    f()?;
    let mut times = Vec::with_capacity(repeat.max(1));
    for _ in 0..repeat.max(1) {
        let t0 = now_ms();
        std::hint::black_box(f()?);
        times.push(now_ms() - t0);
    }
    times.sort_by(f64::total_cmp);
    Ok(Timing {
        median: times[times.len() / 2],
        min: times[0],
        max: times[times.len() - 1],
    })
}

/// Ideal signal + `trials` trials of the paper preset; returns the final RMS error [m].
pub fn paper_experiment(trials: usize) -> Result<f64, SimError> {
    let mut s = Session4::new(&presets::paper())?;
    s.run(trials)?;
    Ok(s.metrics().last().map_or(f64::NAN, |m| m.rms_pos_err))
}

/// What a world of [`WORLDS`] changes in the paper's settings.
pub type World = fn(&mut Settings);

/// The worlds `bench` times the paper experiment in besides the paper's: what noise,
/// disturbances and a true arm that is not the model cost. Each is its label and what it
/// changes in the paper's settings.
pub const WORLDS: [(&str, World); 5] = [
    ("noise σ_x = 0.1 mm, σ_v = 1 mm/s", |s| {
        s.noise.x = 1e-4;
        s.noise.x_dot = 1e-3;
    }),
    ("constant force 1 N", |s| {
        s.disturbance.constant = [1.0, 0.0]
    }),
    ("true arm mass +20 %", |s| {
        s.plant.error = PlantError::of(ErrorKind::Mass, 0.2)
    }),
    ("true arm lengths +1 % (the true arm's kernel)", |s| {
        s.plant.error = PlantError::of(ErrorKind::Length, 0.01)
    }),
    ("curl field 10 N·s/m (the true arm's kernel)", |s| {
        s.disturbance.curl = 10.0
    }),
];

/// The paper experiment ([`paper_experiment`]) in a world of [`WORLDS`].
pub fn world_experiment(world: World, trials: usize) -> Result<f64, SimError> {
    let mut settings = presets::paper();
    world(&mut settings);
    let mut s = Session4::new(&settings)?;
    s.run(trials)?;
    Ok(s.metrics().last().map_or(f64::NAN, |m| m.rms_pos_err))
}

/// PI² on the paper's task with the comparison's defaults (1000 rollouts × 5 seeds, B =
/// 20, K = 10), without the basis optimum; returns the median final RMS error [m].
pub fn reward_experiment() -> Result<f64, SimError> {
    use crate::sim::paper::compare::{self, CompareSettings, Learner};
    let settings = CompareSettings {
        learners: vec![Learner::Pi2],
        basis_optimum: false,
        ..CompareSettings::default()
    };
    let r = compare::run(&presets::paper(), &settings)?;
    Ok(r.learners.first().map_or(f64::NAN, |l| l.final_rms))
}

/// How many times `bench` runs [`reward_experiment`] (about a second each).
pub const REWARD_REPEAT: usize = 3;

/// Ideal signal + `trials` trials of the handwriting table preset; returns the final RMS
/// tangential error [m].
pub fn handwriting_experiment(trials: usize) -> Result<f64, SimError> {
    let mut r = HandwritingRun::new(&handwriting_presets::default_settings())?;
    r.run(trials)?;
    Ok(r.metrics()
        .last()
        .map_or(f64::NAN, |m| m.rms_tangential_err))
}

/// Ideal signal + `trials` trials of the built-in arm preset `preset` (`arm-panda`, …);
/// returns the last trial's RMS error [m].
pub fn arm_experiment(preset: &str, trials: usize) -> Result<f64, SimError> {
    let settings = crate::sim::task::chain::presets::builtin(preset)?;
    let mut s = crate::sim::paper::chain::ChainSession::new(&settings)?;
    s.run(trials)?;
    Ok(s.metrics().last().map_or(f64::NAN, |m| m.rms_pos_err))
}

/// What the app does between the release of a drawn stroke and its first learnt trial:
/// the stroke (a loop of 25 points near the α, as the browser test draws it) becomes the
/// curve with its suggested duration, is validated, and the ideal signal and trial 1 are
/// computed. Returns trial 1's RMS error [m].
pub fn stroke_to_first_trial() -> Result<f64, SimError> {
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
