//! The learning engine on the one runner gives the same results on a thread and inline,
//! never blocks the caller, and keeps earlier trials when a trial fails.

use std::time::{Duration, Instant};

use bernstein::experiments::learning::{Command, Event, LearningEngine, LearningRunner};
use bernstein::sim::{LearningGain, task::presets};

fn collect_until_idle(w: &mut LearningRunner, timeout: Duration) -> Vec<Event> {
    let t0 = Instant::now();
    let mut all = Vec::new();
    loop {
        let evs = w.poll();
        let idle = evs.iter().any(|e| matches!(e, Event::Idle { .. }));
        all.extend(evs);
        if idle {
            return all;
        }
        assert!(
            t0.elapsed() < timeout,
            "worker did not finish in {timeout:?}"
        );
        std::thread::sleep(Duration::from_millis(1));
    }
}

fn trial_errors(events: &[Event]) -> Vec<f64> {
    events
        .iter()
        .filter_map(|e| match e {
            Event::Trial { record, .. } => Some(record.metrics.rms_pos_err),
            _ => None,
        })
        .collect()
}

#[test]
fn threaded_and_inline_workers_agree_with_the_session() {
    let mut direct = bernstein::sim::Session4::new(&presets::paper()).unwrap();
    direct.run(4).unwrap();
    let want: Vec<f64> = direct.metrics().iter().map(|m| m.rms_pos_err).collect();
    for mut w in [LearningEngine::spawn(), LearningEngine::inline(1)] {
        w.send(Command::Load(Box::new(presets::paper())));
        w.send(Command::Run(4));
        let t0 = Instant::now();
        let mut evs = w.poll();
        assert!(
            t0.elapsed() < Duration::from_millis(50) || !w.is_threaded(),
            "poll blocked"
        );
        evs.extend(collect_until_idle(&mut w, Duration::from_secs(60)));
        assert!(matches!(evs[0], Event::Loaded { generation: 1, ref ideal, .. } if ideal.is_ok()));
        assert_eq!(trial_errors(&evs), want);
        assert!(!w.is_busy());
    }
}

#[test]
fn a_new_load_supersedes_queued_trials() {
    let mut w = LearningEngine::spawn();
    w.send(Command::Load(Box::new(presets::paper())));
    w.send(Command::Run(10_000));
    let mut s = presets::paper();
    s.gains.stiffness = 12.0;
    w.send(Command::Load(Box::new(s)));
    w.send(Command::Run(2));
    let t0 = Instant::now();
    let mut gen2_trials = 0;
    loop {
        for e in w.poll() {
            if let Event::Trial { generation: 2, .. } = e {
                gen2_trials += 1;
            }
        }
        if gen2_trials == 2 {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(1));
    }
}

#[test]
fn a_failed_trial_is_reported_and_bad_settings_keep_the_session() {
    let mut w = LearningEngine::inline(5);
    let mut s = presets::paper();
    s.gains.learning_gain = LearningGain::Scalar(1e7);
    w.send(Command::Load(Box::new(s)));
    w.send(Command::Run(5));
    let evs = collect_until_idle(&mut w, Duration::from_secs(60));
    assert_eq!(trial_errors(&evs).len(), 1);
    assert!(
        evs.iter()
            .any(|e| matches!(e, Event::TrialFailed { trial: 2, .. }))
    );
    let mut bad = presets::paper();
    bad.gains.stiffness = f64::NAN;
    w.send(Command::Load(Box::new(bad)));
    let evs = w.poll();
    match &evs[..] {
        [Event::LoadFailed { error, .. }] => assert!(error.to_string().contains("gains.stiffness")),
        other => panic!("{other:?}"),
    }
    w.send(Command::Run(1));
    let evs = collect_until_idle(&mut w, Duration::from_secs(60));
    assert!(
        evs.iter()
            .any(|e| matches!(e, Event::TrialFailed { .. } | Event::Trial { .. })),
        "the previous session still runs"
    );
}
