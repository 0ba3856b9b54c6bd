//! Screenshot regression of the other experiments' canvases (Reaching, Geodesic,
//! Variability, Contrast), each from its default settings on the paper preset, rendered
//! offscreen against `tests/snapshots/mode_*.png`.
//! Tolerance: see `bernstein::render::snapshot` (channel ±2, ≤ 0.1 % of pixels).
//! Refresh with `UPDATE_SNAPSHOTS=1` and look at the images before committing.
#![cfg(feature = "app")]

use bernstein::app::experiments::{Mode, ModeSettings};
use bernstein::render::OffscreenRenderer;
use bernstein::render::snapshot::compare_or_update;
use bernstein::sim::presets;
use bernstein::view::modes::{ModeSceneOptions, mode_scene, with_camera};
use glam::UVec2;

#[test]
fn each_mode_canvas_from_its_defaults() {
    let mut renderer = match OffscreenRenderer::new() {
        Ok(r) => r,
        Err(e) => panic!("offscreen renderer unavailable (install mesa-vulkan-drivers): {e}"),
    };
    let settings = presets::paper();
    let modes = ModeSettings::new(&settings);
    let viewport = UVec2::new(960, 540);
    let mut failures = Vec::new();
    for (mode, name) in [
        (Mode::Reach, "reach"),
        (Mode::Geodesic, "geodesic"),
        (Mode::Variability, "variability"),
        (Mode::Contrast, "contrast"),
    ] {
        let job = modes
            .job(mode, &settings)
            .expect("a job for every mode but Learning");
        let outcome = job.run().unwrap_or_else(|e| panic!("{name}: {e}"));
        let scene = with_camera(
            mode_scene(&outcome, &ModeSceneOptions::default()),
            None,
            viewport,
        );
        assert!(
            scene.arms.len() >= 2 && scene.polylines.len() >= 2,
            "{name}"
        );
        let image = renderer.render(&scene).unwrap();
        let reference = format!(
            "{}/tests/snapshots/mode_{name}.png",
            env!("CARGO_MANIFEST_DIR")
        );
        if let Err(e) = compare_or_update(&reference, &image) {
            failures.push(e.to_string());
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
