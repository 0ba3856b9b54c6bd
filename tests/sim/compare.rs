//! Without reward: the comparison of ILC, CMA-ES, PI², PI^BB and computed torque, through
//! the public API — its ILC is the session's, rollouts are counted as executed, seeds make
//! runs reproducible, the basis fit and optimum are the basis's, bad settings are refused
//! by name.

use bernstein::sim::Session4;
use bernstein::sim::paper::compare::{self, CompareRun, CompareSettings, Count, Learner};
use bernstein::sim::paper::reward::{Schedule, SearchSettings};
use bernstein::sim::task::presets;

fn settings(learners: &[Learner], budget: usize, seeds: usize) -> CompareSettings {
    CompareSettings {
        learners: learners.to_vec(),
        budget,
        seeds,
        basis: 10,
        search: SearchSettings {
            rollouts_per_update: 4,
            ..SearchSettings::default()
        },
        arm: None,
        count: Count::All,
        basis_optimum: false,
        shard: None,
    }
}

#[test]
fn the_ilc_curve_is_the_learning_session_bit_for_bit() {
    let base = presets::paper();
    let r = compare::run(&base, &settings(&[Learner::Ilc], 12, 5)).unwrap();
    let ilc = r.learner(Learner::Ilc).unwrap();
    // Nothing random in the paper's world: ILC runs once.
    assert_eq!(ilc.seeds, 1);
    let mut session = Session4::new(&base).unwrap();
    session.run(12).unwrap();
    let run: Vec<f64> = session.metrics().iter().map(|m| m.rms_pos_err).collect();
    let curve: Vec<f64> = ilc.curve.iter().map(|p| p.rms_median).collect();
    assert_eq!(curve, run);
    let rollouts: Vec<usize> = ilc.curve.iter().map(|p| p.rollouts).collect();
    assert_eq!(rollouts, (1..=12).collect::<Vec<_>>());
    // Its paths are the trials' (trial 1 first, the last kept).
    assert_eq!(ilc.paths.first().map(|p| p.rollouts), Some(1));
    assert_eq!(ilc.paths.last().map(|p| p.rollouts), Some(12));
}

#[test]
fn every_rollout_is_counted_and_the_budget_holds() {
    let base = presets::paper();
    let s = settings(&[Learner::Pi2, Learner::Pibb], 30, 2);
    let r = compare::run(&base, &s).unwrap();
    for l in &r.learners {
        // The mean policy, then K perturbed rollouts and the new mean per update.
        let counts: Vec<usize> = l.curve.iter().map(|p| p.rollouts).collect();
        assert_eq!(counts, [1, 6, 11, 16, 21, 26], "{:?}", l.learner);
        assert_eq!(l.seeds, 2);
        // The basis fit is reported for both; the final error is the last point's.
        assert_eq!(l.basis_fit, r.basis_fit.as_ref().map(|f| f.0));
        assert!(l.basis_optimum.is_none() && r.basis_optimum.is_none());
        assert_eq!(l.final_rms, l.curve.last().unwrap().rms_median);
    }
}

#[test]
fn seeds_make_runs_reproducible_and_different_seeds_differ() {
    let base = presets::paper();
    let s = settings(&[Learner::Pibb], 16, 1);
    let a = compare::run(&base, &s).unwrap();
    let b = compare::run(&base, &s).unwrap();
    assert_eq!(a.learners, b.learners);
    let mut other = s.clone();
    other.search.seed = 7;
    let c = compare::run(&base, &other).unwrap();
    assert_ne!(
        a.learners[0].curve.last().unwrap().rms_median,
        c.learners[0].curve.last().unwrap().rms_median
    );
    // The first point is the mean policy θ = 0, the same for every seed: ILC's trial 1.
    assert_eq!(a.learners[0].curve[0], c.learners[0].curve[0]);
    let mut session = Session4::new(&base).unwrap();
    session.run(1).unwrap();
    assert_eq!(
        a.learners[0].curve[0].rms_median,
        session.metrics()[0].rms_pos_err
    );
}

#[test]
fn quartiles_bracket_the_median_over_seeds() {
    let base = presets::paper();
    let r = compare::run(&base, &settings(&[Learner::Pi2], 16, 3)).unwrap();
    let l = &r.learners[0];
    assert_eq!(l.runs.len(), 3);
    for (i, p) in l.curve.iter().enumerate() {
        assert!(p.rms_q25 <= p.rms_median && p.rms_median <= p.rms_q75);
        let mut v: Vec<f64> = l.runs.iter().map(|r| r[i].rms).collect();
        v.sort_by(f64::total_cmp);
        assert_eq!(p.rms_median, v[1]);
    }
}

#[test]
fn the_model_based_line_is_the_contrast_with_the_nominal_model() {
    let mut base = presets::paper();
    base.plant.error = "mass=+20%".parse().unwrap();
    let r = compare::run(&base, &settings(&[Learner::Model], 1, 1)).unwrap();
    let m = r.learner(Learner::Model).unwrap();
    assert!(m.curve.is_empty());
    // A wrong mass: computed torque misses by more than a micrometre (the exact model's
    // error is rounding).
    assert!(m.final_rms > 1e-6, "{}", m.final_rms);
    let exact = compare::run(&presets::paper(), &settings(&[Learner::Model], 1, 1)).unwrap();
    assert!(exact.learners[0].final_rms < 1e-9);
    assert_eq!(exact.learners[0].rollouts_to, [Some(0), Some(0)]);
}

#[test]
fn with_noise_ilc_runs_every_seed_in_a_world_of_its_own() {
    let mut base = presets::paper();
    base.noise.x_dot = 1e-3;
    let r = compare::run(&base, &settings(&[Learner::Ilc], 4, 3)).unwrap();
    let l = &r.learners[0];
    assert_eq!(l.seeds, 3);
    assert_ne!(l.runs[0].last(), l.runs[1].last());
    // Seed 0 is the learning settings' own noise seed: the session's trials.
    let mut session = Session4::new(&base).unwrap();
    session.run(4).unwrap();
    let run: Vec<f64> = session.metrics().iter().map(|m| m.rms_pos_err).collect();
    let first: Vec<f64> = l.runs[0].iter().map(|p| p.rms).collect();
    assert_eq!(first, run);
}

#[test]
fn bad_settings_are_refused_naming_the_option() {
    let base = presets::paper();
    for (s, name) in [
        (settings(&[Learner::Pi2], 5, 1), "--budget"),
        (settings(&[Learner::Ilc], 0, 1), "--budget"),
        (settings(&[Learner::Ilc], 10, 0), "--seeds"),
        (settings(&[], 10, 1), "--learners"),
        (
            CompareSettings {
                basis: 3,
                ..settings(&[Learner::Pibb], 100, 1)
            },
            "--basis",
        ),
        (
            CompareSettings {
                search: SearchSettings {
                    schedule: Schedule::Decay(0.0),
                    ..SearchSettings::default()
                },
                ..settings(&[Learner::Pibb], 100, 1)
            },
            "--decay",
        ),
    ] {
        let e = CompareRun::new(&base, &s)
            .err()
            .expect("refused")
            .to_string();
        assert!(e.contains(name), "{name}: {e}");
    }
    // ILC alone needs no update: a budget of 1 is one trial.
    assert!(CompareRun::new(&base, &settings(&[Learner::Ilc], 1, 1)).is_ok());
}

#[test]
fn the_run_in_slices_reports_progress_and_partial_results() {
    let base = presets::paper();
    let mut run = CompareRun::new(&base, &settings(&[Learner::Ilc, Learner::Pibb], 24, 2)).unwrap();
    let mut last = 0.0;
    let mut slices = 0;
    while !run.is_done() {
        run.step();
        slices += 1;
        let p = run.progress();
        assert!(p >= last && p <= 1.0);
        last = p;
        if slices == 3 {
            // ILC has finished (24 trials in two slices), PI^BB has begun.
            let partial = run.result();
            assert_eq!(partial.learners.len(), 2);
        }
    }
    assert_eq!(last, 1.0);
}

/// About 2 s in a debug build: the basis optimum of B = 5 (10 weights) first, then 12
/// rollouts of PI^BB.
#[test]
fn the_basis_optimum_is_searched_first_and_lies_below_the_fit() {
    let base = presets::paper();
    let s = CompareSettings {
        basis: 5,
        basis_optimum: true,
        ..settings(&[Learner::Pibb], 12, 1)
    };
    let mut run = CompareRun::new(&base, &s).unwrap();
    run.step();
    // The first slice is the optimum's: no learner has begun.
    assert!(run.result().learners.is_empty());
    while !run.is_done() {
        run.step();
    }
    let r = run.result();
    let (fit, optimum) = (r.basis_fit.unwrap().0, r.basis_optimum.unwrap().0);
    assert!(optimum < fit, "optimum {optimum}, fit {fit}");
    let l = &r.learners[0];
    assert_eq!(l.basis_optimum, Some(optimum));
    assert!(r.basis_optimum_failed.is_none());
}
