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
    // The floor is the ideal signal's in the basis, on the arm.
    let floor = pibb.floor.unwrap();
    assert!(floor > 0.0 && floor < rms[0], "{floor} {}", rms[0]);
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
