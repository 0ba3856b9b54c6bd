//! Screenshot regression of every registered experiment's canvas, each from its default
//! settings on the paper preset (learning: after its first 10 trials), rendered offscreen
//! against `tests/snapshots/mode_<key>.png`. The list of modes is the registry's: a new
//! mode gets a snapshot here without this file changing.
//! Tolerance: see `bernstein::render::snapshot` (channel ±2, ≤ 0.1 % of pixels).
//! Refresh with `UPDATE_SNAPSHOTS=1` and look at the images before committing.
#![cfg(feature = "app")]

use bernstein::registry;
use bernstein::render::snapshot::compare_or_update;
use bernstein::sim::task::presets;
use glam::UVec2;

#[test]
fn each_registered_mode_canvas_from_its_defaults() {
    let mut renderer = crate::common::offscreen();
    let settings = presets::paper();
    let viewport = UVec2::new(960, 540);
    let mut failures = Vec::new();
    for entry in bernstein::app::modes::views() {
        let key = entry.mode.key();
        let view = (entry.make)(&settings, false);
        let scene = view
            .default_scene(&settings, viewport)
            .unwrap_or_else(|e| panic!("{key}: {e}"));
        // An arm experiment draws arms and paths; a map (the gain map) cells and marks.
        assert!(
            scene.polylines.len() >= 2 && (scene.arms.len() >= 2 || !scene.markers.is_empty()),
            "{key}: arms and paths, or a map"
        );
        let image = renderer.render(&scene).unwrap();
        let reference = format!(
            "{}/tests/snapshots/mode_{key}.png",
            env!("CARGO_MANIFEST_DIR")
        );
        if let Err(e) = compare_or_update(&reference, &image) {
            failures.push(e.to_string());
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every `mode_<key>.png` reference belongs to a registered mode: a mode removed or
/// renamed leaves no stale snapshot behind (the test above asks for each one there is).
#[test]
fn every_mode_snapshot_is_of_a_registered_mode() {
    let dir = format!("{}/tests/snapshots", env!("CARGO_MANIFEST_DIR"));
    let mut found: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            let key = name.strip_prefix("mode_")?.strip_suffix(".png")?;
            (!key.contains('.')).then(|| key.to_string())
        })
        .collect();
    found.sort();
    let mut keys: Vec<String> = registry::modes().map(|m| m.key().to_string()).collect();
    keys.sort();
    assert_eq!(
        found, keys,
        "tests/snapshots/mode_*.png and the registry's keys"
    );
}
