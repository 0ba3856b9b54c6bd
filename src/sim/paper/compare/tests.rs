//! The comparison's pieces (quantiles, checkpoints, thinning) and its run on an arm from a
//! file: ILC is the arm's session, the weights span the task's axes, computed torque is
//! refused.

use super::*;
use crate::sim::task::presets;

#[test]
fn quantiles_interpolate_between_order_statistics() {
    let v = [1.0, 2.0, 3.0, 4.0, 5.0];
    assert_eq!(quantile(&v, 0.5), 3.0);
    assert_eq!(quantile(&v, 0.25), 2.0);
    assert_eq!(quantile(&[1.0, 2.0], 0.5), 1.5);
    assert_eq!(quantile(&[7.0], 0.75), 7.0);
}

#[test]
fn checkpoints_are_log_spaced_from_one_to_the_budget() {
    let c = checkpoints(1000);
    assert_eq!(c.first(), Some(&1));
    assert_eq!(c.last(), Some(&1000));
    assert!(c.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(checkpoints(1), [1]);
}

/// arm-planar3 (a planar arm from a file, its task 2-D), shortened for a test build,
/// or arm-writing4 (3-D).
fn chain(preset: &str) -> ChainSettings {
    let mut s = crate::sim::task::chain::presets::builtin(preset).unwrap();
    s.task.duration = 0.6;
    s.task.dt = 0.002;
    s
}

fn on(arm: ChainSettings, learners: &[Learner], budget: usize, seeds: usize) -> CompareSettings {
    CompareSettings {
        learners: learners.to_vec(),
        budget,
        seeds,
        basis: 8,
        search: SearchSettings {
            rollouts_per_update: 4,
            ..SearchSettings::default()
        },
        arm: Some(arm),
        count: Count::All,
        basis_optimum: false,
        shard: None,
    }
}

#[test]
fn on_an_arm_from_a_file_the_ilc_curve_is_the_arm_session_and_every_rollout_counts() {
    use crate::sim::paper::chain::ChainSession;
    let arm = chain("arm-planar3");
    let r = run(
        &presets::paper(),
        &on(arm.clone(), &[Learner::Ilc, Learner::Pibb], 16, 2),
    )
    .unwrap();
    let ilc = r.learner(Learner::Ilc).unwrap();
    // Nothing random in the preset's world: ILC runs once.
    assert_eq!(ilc.seeds, 1);
    let mut session = ChainSession::new(&arm).unwrap();
    assert_eq!(session.setup().space.dims, 2);
    session.run(16).unwrap();
    let rms: Vec<f64> = session.metrics().iter().map(|m| m.rms_pos_err).collect();
    let curve: Vec<f64> = ilc.curve.iter().map(|p| p.rms_median).collect();
    assert_eq!(curve, rms);
    assert!(
        ilc.curve
            .iter()
            .enumerate()
            .all(|(i, p)| p.rollouts == i + 1)
    );
    // PI^BB: the mean at 1, then K + 1 rollouts an update, within the budget; both
    // seeds, starting where ILC starts (θ = 0 is v_0).
    let pibb = r.learner(Learner::Pibb).unwrap();
    assert_eq!(pibb.seeds, 2);
    let counts: Vec<usize> = pibb.curve.iter().map(|p| p.rollouts).collect();
    assert_eq!(counts, [1, 6, 11, 16]);
    assert_eq!(pibb.curve[0].rms_median, rms[0]);
    assert!(pibb.failed.is_none() && ilc.failed.is_none());
    // The basis fit is the ideal signal's in the basis, on the arm.
    let fit = pibb.basis_fit.unwrap();
    assert!(fit > 0.0 && fit < rms[0], "{fit} {}", rms[0]);
    assert!(r.target.is_empty() && pibb.paths.is_empty());
}

#[test]
fn in_space_the_weights_are_three_axes_and_the_reward_learners_run() {
    let arm = chain("arm-writing4");
    let setup = Arc::new(ChainSetup::new(&arm).unwrap());
    assert_eq!(setup.space.dims, 3);
    let s = on(arm, &[Learner::Pi2], 6, 1);
    let mut run = CompareRun::on_chain(setup, &s).unwrap();
    let Engine::Search { search, .. } = &run.tracks[0].1.engine else {
        panic!("PI² searches the basis weights");
    };
    assert_eq!(search.theta.len(), 3 * s.basis);
    while !run.is_done() {
        run.step();
    }
    let r = run.result();
    let pi2 = r.learner(Learner::Pi2).unwrap();
    assert!(pi2.failed.is_none(), "{:?}", pi2.failed);
    let counts: Vec<usize> = pi2.curve.iter().map(|p| p.rollouts).collect();
    assert_eq!(counts, [1, 6]);
}

#[test]
fn computed_torque_is_refused_on_an_arm_from_a_file() {
    let s = on(chain("arm-planar3"), &[Learner::Ilc, Learner::Model], 6, 1);
    let e = run(&presets::paper(), &s).err().unwrap().to_string();
    assert!(e.contains("model") && e.contains("planar arm"), "{e}");
    assert!(!e.contains('\n'), "{e}");
}

#[test]
fn thinning_keeps_the_ends() {
    let x: Vec<[f64; 2]> = (0..1001).map(|i| [i as f64, 0.0]).collect();
    let t = thin(&x);
    assert!(t.len() <= PATH_POINTS + 1);
    assert_eq!(t.first(), x.first());
    assert_eq!(t.last(), x.last());
}

#[test]
fn cmaes_counts_its_population_and_the_mean_and_perturbed_counting_leaves_the_mean_out() {
    let arm = chain("arm-planar3");
    let mut s = on(arm, &[Learner::Cmaes, Learner::Pi2], 60, 1);
    let lambda = cmaes_population(2 * s.basis);
    let r = run(&presets::paper(), &s).unwrap();
    let cmaes = r.learner(Learner::Cmaes).unwrap();
    assert!(cmaes.failed.is_none(), "{:?}", cmaes.failed);
    let counts: Vec<usize> = cmaes.curve.iter().map(|p| p.rollouts).collect();
    let expected: Vec<usize> = (0..)
        .map(|u| 1 + u * (lambda + 1))
        .take_while(|n| *n <= 60)
        .collect();
    assert_eq!(counts, expected);
    // PI² and CMA-ES start where ILC does (θ = 0), from the same first rollout.
    let pi2 = r.learner(Learner::Pi2).unwrap();
    assert_eq!(pi2.curve[0].rms_median, cmaes.curve[0].rms_median);
    // Counting the perturbed rollouts only: K an update (λ for CMA-ES), the first mean at 0.
    s.count = Count::Perturbed;
    let r = run(&presets::paper(), &s).unwrap();
    let k = s.search.rollouts_per_update;
    let pi2: Vec<usize> = r
        .learner(Learner::Pi2)
        .unwrap()
        .curve
        .iter()
        .map(|p| p.rollouts)
        .collect();
    assert_eq!(pi2, (0..=60 / k).map(|u| u * k).collect::<Vec<_>>());
    let cm: Vec<usize> = r
        .learner(Learner::Cmaes)
        .unwrap()
        .curve
        .iter()
        .map(|p| p.rollouts)
        .collect();
    assert_eq!(
        cm,
        (0..=60 / lambda).map(|u| u * lambda).collect::<Vec<_>>()
    );
}

#[test]
fn the_schedule_fitted_to_the_budget_reaches_its_fraction_of_sigma0_at_the_last_update() {
    use crate::sim::paper::reward::Schedule;
    let arm = chain("arm-planar3");
    let mut s = on(arm.clone(), &[Learner::Pibb], 0, 1);
    s.search.schedule = Schedule::Fitted { fraction: 0.05 };
    let k = s.search.rollouts_per_update;
    // 7 updates and a remainder too small for an eighth.
    s.budget = 1 + 7 * (k + 1) + k;
    assert_eq!(s.updates(Learner::Pibb, 2), 7);
    let setup = Arc::new(ChainSetup::new(&arm).unwrap());
    let mut run = CompareRun::on_chain(setup, &s).unwrap();
    while !run.is_done() {
        run.step();
    }
    let Engine::Search { search, count, .. } = &run.tracks[0].1.engine else {
        panic!("PI^BB searches the basis weights");
    };
    assert_eq!(count.evaluations, 8);
    let target = 0.05 * s.search.sigma0;
    for sigma in &search.sigma {
        assert!((sigma - target).abs() < 1e-12 * target, "{sigma} {target}");
    }
}
