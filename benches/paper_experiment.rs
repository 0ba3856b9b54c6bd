//! Criterion benchmarks of the simulation core: the whole paper experiment (ideal
//! signal + 10 trials, dt = 1 ms, RK4) and its parts, and the reward learners' update.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::sync::Arc;

use bernstein::sim::{Session4, Setup, ideal_signal, task::presets};

/// The allocator of the `bernstein` binary, so that the numbers are the command's.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn paper(c: &mut Criterion) {
    let settings = presets::paper();
    let mut g = c.benchmark_group("paper");
    g.sample_size(30);
    g.bench_function("experiment: ideal + 10 trials", |b| {
        b.iter(|| {
            let mut s = Session4::new(black_box(&settings)).unwrap();
            s.run(10).unwrap();
            black_box(s.metrics().last().copied())
        })
    });
    let exp = Arc::new(Setup::<4>::new(&settings).unwrap());
    g.bench_function("ideal signal", |b| {
        b.iter(|| black_box(ideal_signal(&exp).unwrap()))
    });
    g.bench_function("one trial", |b| {
        let base = Session4::from_setup(exp.clone());
        b.iter_batched(
            || Session4::from_setup(base.setup().clone()),
            |mut s| black_box(s.step().unwrap().metrics),
            criterion::BatchSize::LargeInput,
        )
    });
    g.finish();
}

fn handwriting(c: &mut Criterion) {
    use bernstein::sim::paper::handwriting::HandwritingRun;
    use bernstein::sim::task::handwriting_presets;
    let settings = handwriting_presets::default_settings();
    let mut g = c.benchmark_group("handwriting");
    g.sample_size(20);
    g.bench_function("experiment: ideal + 10 trials (table)", |b| {
        b.iter(|| {
            let mut r = HandwritingRun::new(black_box(&settings)).unwrap();
            r.run(10).unwrap();
            black_box(r.metrics().last().copied())
        })
    });
    g.finish();
}

/// Learning from a reward: one update of PI² and of PI^BB (K = 10 rollouts in parallel,
/// B = 20) and one rollout.
fn reward(c: &mut Criterion) {
    use bernstein::sim::paper::reward::{Basis, PolicySearch, Reward, Rollouts, SearchSettings};
    let exp = Setup::<4>::new(&presets::paper()).unwrap();
    let basis = Basis::new(&exp, 20).unwrap();
    let mut g = c.benchmark_group("reward");
    g.sample_size(20);
    for (name, reward) in [
        ("PI² update (K = 10, B = 20)", Reward::PerStep),
        ("PI^BB update (K = 10, B = 20)", Reward::PerRollout),
    ] {
        let mut l = PolicySearch::new(reward, &basis, SearchSettings::default()).unwrap();
        let mut n = Rollouts::default();
        g.bench_function(name, |b| b.iter(|| l.update(&exp, &basis, &mut n).unwrap()));
    }
    let l = PolicySearch::new(Reward::PerStep, &basis, SearchSettings::default()).unwrap();
    g.bench_function("one rollout", |b| {
        let mut n = Rollouts::default();
        b.iter(|| black_box(l.evaluate(&exp, &basis, &mut n).unwrap().rms))
    });
    g.finish();
}

criterion_group!(benches, paper, handwriting, reward);
criterion_main!(benches);
