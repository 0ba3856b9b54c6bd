//! The 3-D canvas offscreen (lavapipe): the depth test decides what is seen, whatever the
//! order things are drawn in; and snapshots of handwriting on each surface after 1 and
//! 10 trials, in 3-D and on the unrolled paper (`tests/snapshots/space_*.png`).
//! Refresh with `UPDATE_SNAPSHOTS=1` and look at the images before committing.
#![cfg(feature = "app")]

use bernstein::app::modes::handwriting::paper_scene;
use bernstein::app::modes::handwriting::space::{fitted_camera, space_scene};
use bernstein::experiments::handwriting::HandwritingOutcome;
use bernstein::render::OffscreenRenderer;
use bernstein::render::snapshot::compare_or_update;
use bernstein::render::space::{Ball, Capsule, OrbitCamera, Sheet, SpaceScene};
use bernstein::sim::paper::handwriting::HandwritingRun;
use bernstein::sim::task::handwriting_presets as hw;
use bernstein::view::modes::fit_camera;
use glam::{UVec2, Vec2, Vec3};

fn renderer() -> OffscreenRenderer {
    crate::common::offscreen()
}

const PAPER: [f32; 4] = [1.0, 1.0, 1.0, 1.0];
const RED: [f32; 4] = [0.9, 0.1, 0.1, 1.0];
const BLUE: [f32; 4] = [0.1, 0.2, 0.9, 1.0];

/// A white sheet in the plane z = 0, seen from above.
fn table(viewport: UVec2) -> SpaceScene {
    let n = 8;
    let mut positions = Vec::new();
    for r in 0..n {
        for c in 0..n {
            positions.push(Vec3::new(
                -0.2 + 0.4 * c as f32 / (n - 1) as f32,
                -0.2 + 0.4 * r as f32 / (n - 1) as f32,
                0.0,
            ));
        }
    }
    let camera = OrbitCamera::new(Vec3::ZERO, 0.8, viewport).from_above();
    let mut scene = SpaceScene::new(camera);
    scene.background = [0.0, 0.0, 0.0, 1.0];
    scene.sheets.push(Sheet {
        rows: n,
        cols: n,
        chart: positions.iter().map(|p| p.truncate()).collect(),
        positions,
        normals: vec![Vec3::Z; n * n],
        colour: PAPER,
        spacing: 0.0,
    });
    scene
}

fn pixel_at(image: &image::RgbaImage, camera: &OrbitCamera, p: Vec3) -> [u8; 4] {
    let s = camera.project(p).unwrap();
    image.get_pixel(s.x as u32, s.y as u32).0
}

// (Lit solids have a highlight: compare channels rather than thresholds.)
fn reddish(c: [u8; 4]) -> bool {
    c[0] > 120 && c[0] > c[1].saturating_add(50) && c[0] > c[2].saturating_add(50)
}

fn bluish(c: [u8; 4]) -> bool {
    c[2] > 120 && c[2] > c[0].saturating_add(50)
}

fn white(c: [u8; 4]) -> bool {
    c[0] > 150 && c[1] > 150 && c[2] > 150
}

#[test]
fn a_link_in_front_of_the_surface_hides_it_and_one_behind_is_hidden() {
    let mut r = renderer();
    let viewport = UVec2::new(320, 240);
    let mut scene = table(viewport);
    // Above the paper (towards the camera): a link and a ball; under it: a ball. Both are
    // drawn after the sheet, so without a depth test both would show.
    scene.capsules.push(Capsule {
        a: Vec3::new(-0.1, 0.05, 0.03),
        b: Vec3::new(0.1, 0.05, 0.03),
        radius: 0.015,
        colour: RED,
    });
    scene.balls.push(Ball {
        centre: Vec3::new(0.0, -0.08, -0.03),
        radius: 0.03,
        colour: BLUE,
    });
    let image = r.render_space(&scene).unwrap();
    let cam = scene.camera;
    assert!(
        reddish(pixel_at(&image, &cam, Vec3::new(0.0, 0.05, 0.03))),
        "the link in front shows"
    );
    let under = pixel_at(&image, &cam, Vec3::new(0.0, -0.08, -0.03));
    assert!(
        white(under),
        "the ball under the paper is hidden: {under:?}"
    );

    // Seen from below, the same scene shows the ball and hides the link.
    scene.camera.pitch = -scene.camera.pitch;
    let image = r.render_space(&scene).unwrap();
    let cam = scene.camera;
    assert!(bluish(pixel_at(&image, &cam, Vec3::new(0.0, -0.08, -0.03))));
    let link = pixel_at(&image, &cam, Vec3::new(0.0, 0.05, 0.03));
    assert!(white(link), "the link is behind the paper now: {link:?}");
}

#[test]
fn nearer_wins_between_two_solids_whichever_is_listed_first() {
    let mut r = renderer();
    let viewport = UVec2::new(200, 200);
    for near_first in [true, false] {
        let mut scene = table(viewport);
        scene.sheets.clear();
        let near = Ball {
            centre: Vec3::new(0.0, 0.0, 0.05),
            radius: 0.02,
            colour: RED,
        };
        let far = Ball {
            centre: Vec3::new(0.0, 0.0, -0.05),
            radius: 0.06,
            colour: BLUE,
        };
        scene.balls = if near_first {
            vec![near, far]
        } else {
            vec![far, near]
        };
        let image = r.render_space(&scene).unwrap();
        let centre = image.get_pixel(100, 100).0;
        assert!(reddish(centre), "near first: {near_first}: {centre:?}");
        // Beside the small ball, the large one.
        let beside = pixel_at(&image, &scene.camera, Vec3::new(0.045, 0.0, -0.05));
        assert!(bluish(beside), "{beside:?}");
    }
}

fn learned(name: &str, trials: usize) -> HandwritingOutcome {
    let mut run = HandwritingRun::new(&hw::builtin(name).unwrap()).unwrap();
    run.run(trials).unwrap();
    HandwritingOutcome { run, error: None }
}

#[test]
fn handwriting_in_3d_and_on_the_unrolled_paper_for_each_surface() {
    let mut r = renderer();
    let viewport = UVec2::new(640, 400);
    let dir = format!("{}/tests/snapshots", env!("CARGO_MANIFEST_DIR"));
    let mut failures = Vec::new();
    for name in hw::names() {
        let o = learned(name, 10);
        for shown in [1, 10] {
            let mut scene = space_scene(&o, shown, OrbitCamera::new(Vec3::ZERO, 1.0, viewport));
            scene.camera = fitted_camera(&scene, viewport);
            assert_eq!(
                scene.ribbons.len(),
                1 + shown,
                "{name}: target + one ink per trial"
            );
            assert_eq!(scene.sheets.len(), 1);
            // Two postures: a pedestal and three links each.
            assert_eq!(scene.capsules.len(), 8);
            assert_eq!(scene.arrows.len(), 1, "{name}: the pressing force at T");
            let image = r.render_space(&scene).unwrap();
            if let Err(e) = compare_or_update(format!("{dir}/space_{name}_{shown}.png"), &image) {
                failures.push(e.to_string());
            }
        }
        let mut paper = paper_scene(&o, 10);
        paper.camera = fit_camera(&paper, viewport);
        let image = r.render(&paper).unwrap();
        if let Err(e) = compare_or_update(format!("{dir}/space_{name}_paper.png"), &image) {
            failures.push(e.to_string());
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_ink_follows_the_pen_on_the_picture() {
    // The pen tip at T projects onto ink of the last trial (not paper, not background).
    let mut r = renderer();
    let viewport = UVec2::new(480, 320);
    let o = learned("table", 3);
    let mut scene = space_scene(&o, 3, OrbitCamera::new(Vec3::ZERO, 1.0, viewport));
    scene.camera = fitted_camera(&scene, viewport).from_above();
    scene.capsules.clear();
    scene.balls.clear();
    scene.arrows.clear();
    let image = r.render_space(&scene).unwrap();
    let ink = scene.ribbons.last().unwrap();
    let mid = ink.points[ink.points.len() / 3];
    let s: Vec2 = scene.camera.project(mid).unwrap();
    let c = image.get_pixel(s.x as u32, s.y as u32).0;
    let paper = image.get_pixel(2, 2).0;
    assert_ne!(c, paper, "ink at {s}");
}
