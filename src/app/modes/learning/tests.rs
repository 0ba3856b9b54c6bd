//! Tests of Learning's view: loading and learning inline, the greeting.

use super::*;
use crate::sim::task::presets;

#[test]
fn the_paper_preset_loads_and_learns_inline() {
    let s = presets::paper();
    let mut v = LearningView::new(&s, false);
    v.learn(2);
    for _ in 0..10 {
        v.poll();
    }
    assert_eq!(v.trial_count(), 2);
    assert!(!v.is_learning());
    assert!(v.default_scene(&s, UVec2::new(320, 200)).is_ok());
}

#[test]
fn the_greeting_plays_trial_1_then_2_and_a_choice_ends_it() {
    let s = presets::paper();
    let mut v = LearningView::new(&s, false);
    v.greet(3);
    let ctx = egui::Context::default();
    let frame = |v: &mut LearningView| {
        v.poll();
        v.begin_frame(&ctx, 0.05);
    };
    for _ in 0..5 {
        frame(&mut v);
    }
    assert_eq!(v.trial_count(), 3);
    assert!(v.is_touring() && v.notes.iter().any(|n| n == TOUR_HINT));
    assert_eq!(
        v.trials_ui.selected, 1,
        "trial 1 first, though 3 have arrived"
    );
    // T = 2 s at 0.05 s a frame (clamped to 0.1 s by the animation): trial 2 next.
    for _ in 0..40 {
        frame(&mut v);
    }
    assert_eq!(v.trials_ui.selected, 2);
    // The user picks a trial: the tour ends, the hint goes.
    v.trials_ui.select(1, 3);
    frame(&mut v);
    assert!(!v.is_touring() && !v.notes.iter().any(|n| n == TOUR_HINT));
    assert_eq!(v.trials_ui.selected, 1);
}
