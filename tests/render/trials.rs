//! Screenshot regression of the paper's Fig. 5 view: the canvas rendered offscreen
//! after 1, 3, 5 and 10 trials of the paper preset, and the gravity presets (Section 6),
//! against `tests/snapshots/`.
//! Tolerance: see `bernstein::render::snapshot` (channel ±2, ≤ 0.1 % of pixels).
//! Refresh with `UPDATE_SNAPSHOTS=1` and look at the images before committing.
#![cfg(feature = "app")]

use bernstein::render::snapshot::compare_or_update;
use bernstein::render::{Camera2d, OffscreenRenderer};
use bernstein::sim::{Session4, task::presets};
use bernstein::view::{CanvasInput, TrialPath, ViewOptions, canvas_scene, fit_camera};
use glam::UVec2;

/// The canvas with every trial's path and the last trial's arm at t = 1 s: mid-trial, so
/// the arm, both ghosts and the pen are all visible.
fn render_at_mid_trial(
    renderer: &mut OffscreenRenderer,
    session: &Session4,
    camera: Camera2d,
) -> image::RgbaImage {
    let exp = session.setup();
    let paths: Vec<TrialPath> = session.records().iter().map(|r| TrialPath::of(r)).collect();
    let last = session.records().last().cloned().unwrap();
    let input = CanvasInput {
        setup: exp,
        ideal: session.ideal().ok().map(|a| a.as_ref()),
        model_path: None,
        paths: &paths,
        animated: Some(&last),
        time: 1.0,
    };
    let scene = canvas_scene(&input, camera, &ViewOptions::default());
    renderer.render(&scene).unwrap()
}

#[test]
fn paper_view_after_1_3_5_10_trials() {
    let mut renderer = crate::common::offscreen();
    let mut session = Session4::new(&presets::paper()).unwrap();
    let exp = session.setup().clone();
    let viewport = UVec2::new(960, 540);
    let camera = fit_camera(&exp, viewport);
    let mut failures = Vec::new();
    for k in [1usize, 3, 5, 10] {
        while session.trial_count() < k {
            session.step().unwrap();
        }
        let image = render_at_mid_trial(&mut renderer, &session, camera);
        let reference = format!(
            "{}/tests/snapshots/paper_trials_{k:02}.png",
            env!("CARGO_MANIFEST_DIR")
        );
        if let Err(e) = compare_or_update(&reference, &image) {
            failures.push(e.to_string());
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Section 6 in the same view: the vertical plane with g2 fed forward after 20 trials
/// (the paths close in on α) and without compensation after 10 (they do not).
#[test]
fn gravity_views_with_and_without_the_remedy() {
    let mut renderer = crate::common::offscreen();
    let viewport = UVec2::new(960, 540);
    let mut failures = Vec::new();
    for (preset, trials, file) in [
        ("paper-alpha-gravity", 20, "gravity_null_space_20"),
        (
            "paper-alpha-gravity-uncompensated",
            10,
            "gravity_uncompensated_10",
        ),
    ] {
        let mut session = Session4::new(&presets::builtin(preset).unwrap()).unwrap();
        session.run(trials).unwrap();
        let camera = fit_camera(session.setup(), viewport);
        let image = render_at_mid_trial(&mut renderer, &session, camera);
        let reference = format!("{}/tests/snapshots/{file}.png", env!("CARGO_MANIFEST_DIR"));
        if let Err(e) = compare_or_update(&reference, &image) {
            failures.push(e.to_string());
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The word "Bernstein" (gallery preset `word-bernstein`) after 20 trials: inked parts
/// solid, pen-up moves faint.
#[test]
fn the_word_bernstein_after_20_trials() {
    let mut renderer = crate::common::offscreen();
    let mut session = Session4::new(&presets::builtin("word-bernstein").unwrap()).unwrap();
    session.run(20).unwrap();
    let camera = fit_camera(session.setup(), UVec2::new(960, 540));
    let image = render_at_mid_trial(&mut renderer, &session, camera);
    let reference = format!(
        "{}/tests/snapshots/word_bernstein_20.png",
        env!("CARGO_MANIFEST_DIR")
    );
    compare_or_update(&reference, &image).unwrap();
}
