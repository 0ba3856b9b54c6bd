//! Offscreen rendering through the public API: a reference screenshot of a synthetic
//! main view, and pixel properties that fail when the renderer is wrong.
//!
//! Run with `WGPU_BACKEND=vulkan` (lavapipe when there is no GPU). Refresh the
//! reference with `UPDATE_SNAPSHOTS=1` and look at it before committing.
#![cfg(feature = "app")]

use std::sync::{Mutex, MutexGuard, OnceLock};

use crate::common::synthetic::synthetic_scene;
use bernstein::render::snapshot::compare_or_update;
use bernstein::render::{
    ArmPose, BaseMarker, Camera2d, OffscreenOptions, OffscreenRenderer, Polyline, RenderError,
    Scene,
};
use glam::{UVec2, Vec2};
use image::RgbaImage;

const WHITE: [f32; 4] = [1.0, 1.0, 1.0, 1.0];
const BLACK: [f32; 4] = [0.0, 0.0, 0.0, 1.0];

/// One device for all tests of this binary (creating one per test is slow on lavapipe).
fn renderer() -> MutexGuard<'static, OffscreenRenderer> {
    static R: OnceLock<Mutex<OffscreenRenderer>> = OnceLock::new();
    R.get_or_init(|| match OffscreenRenderer::new() {
        Ok(r) => Mutex::new(r),
        Err(e) => panic!("offscreen renderer unavailable: {e}"),
    })
    .lock()
    .unwrap_or_else(|p| p.into_inner())
}

fn render(scene: &Scene) -> RgbaImage {
    renderer().render(scene).expect("render")
}

fn snapshot_path(name: &str) -> String {
    format!("{}/tests/snapshots/{name}.png", env!("CARGO_MANIFEST_DIR"))
}

/// A plain white scene without grid.
fn blank(camera: Camera2d) -> Scene {
    let mut s = Scene::new(camera);
    s.background = WHITE;
    s.grid = None;
    s
}

/// Ink in a pixel of a black-on-white image: 0 (white) .. 1 (black).
fn ink(img: &RgbaImage, x: u32, y: u32) -> f32 {
    1.0 - f32::from(img.get_pixel(x, y)[1]) / 255.0
}

#[test]
fn synthetic_scene_matches_reference() {
    let scene = synthetic_scene(UVec2::new(1280, 720), 4, 2001);
    let img = render(&scene);
    if let Err(e) = compare_or_update(snapshot_path("synthetic_scene"), &img) {
        panic!("{e}");
    }
}

#[test]
fn rendering_twice_gives_identical_bytes() {
    let scene = synthetic_scene(UVec2::new(640, 360), 4, 2001);
    let a = render(&scene);
    // Something else in between, so nothing is merely cached.
    render(&blank(Camera2d::new(Vec2::ZERO, 10.0, UVec2::new(64, 48))));
    let b = render(&scene);
    assert!(a.as_raw() == b.as_raw(), "two renders of one scene differ");
}

#[test]
fn line_width_in_pixels_is_the_same_at_two_zoom_levels() {
    for width in [1.0f32, 3.0, 7.5] {
        let mut measured = Vec::new();
        for ppm in [200.0, 1600.0] {
            let mut scene = blank(Camera2d::new(Vec2::ZERO, ppm, UVec2::new(200, 120)));
            let line = vec![Vec2::new(-10.0, 0.013), Vec2::new(10.0, 0.013)];
            scene.polylines.push(Polyline::new(line, BLACK, width));
            let img = render(&scene);
            // Total ink down a column = the line's width in pixels.
            for x in [20, 100, 180] {
                let column: f32 = (0..img.height()).map(|y| ink(&img, x, y)).sum();
                measured.push(column);
            }
        }
        for m in &measured {
            assert!(
                (m - width).abs() < 0.1,
                "width {width} px measured {measured:?}"
            );
        }
    }
}

#[test]
fn camera_fit_puts_the_bounds_inside_the_viewport() {
    let mut seed = 0x2545_f491_u32;
    let mut rand = move || {
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        seed as f32 / u32::MAX as f32
    };
    for _ in 0..500 {
        let min = Vec2::new(rand() * 4.0 - 2.0, rand() * 4.0 - 2.0);
        let max = min + Vec2::new(rand() * 3.0 + 1e-3, rand() * 3.0 + 1e-3);
        let vp = UVec2::new(50 + (rand() * 2000.0) as u32, 50 + (rand() * 2000.0) as u32);
        let margin = rand() * 20.0;
        let cam = Camera2d::fit(min, max, vp, margin);
        let (a, b) = (cam.world_to_screen(min), cam.world_to_screen(max));
        let lo = a.min(b);
        let hi = a.max(b);
        let v = vp.as_vec2();
        let eps = 1e-2;
        assert!(lo.x >= margin - eps && lo.y >= margin - eps, "{lo} {cam:?}");
        assert!(
            hi.x <= v.x - margin + eps && hi.y <= v.y - margin + eps,
            "{hi} {cam:?}"
        );
        // As large as possible: one of the dimensions touches the margins.
        let slack = (lo - margin).min(v - margin - hi);
        assert!(slack.min_element() < 0.05, "{slack} {cam:?}");
    }
}

#[test]
fn fitted_content_is_drawn_inside_the_viewport() {
    let square = vec![
        Vec2::new(0.2, 0.1),
        Vec2::new(0.5, 0.1),
        Vec2::new(0.5, 0.3),
        Vec2::new(0.2, 0.3),
        Vec2::new(0.2, 0.1),
    ];
    let vp = UVec2::new(300, 160);
    let mut scene = blank(Camera2d::fit(
        Vec2::new(0.2, 0.1),
        Vec2::new(0.5, 0.3),
        vp,
        10.0,
    ));
    scene.polylines.push(Polyline::new(square, BLACK, 2.0));
    let img = render(&scene);
    let inked: Vec<(u32, u32)> = img
        .enumerate_pixels()
        .filter(|(_, _, p)| p[1] < 128)
        .map(|(x, y, _)| (x, y))
        .collect();
    let xmin = inked.iter().map(|p| p.0).min().unwrap();
    let xmax = inked.iter().map(|p| p.0).max().unwrap();
    let ymin = inked.iter().map(|p| p.1).min().unwrap();
    let ymax = inked.iter().map(|p| p.1).max().unwrap();
    // The height fits: 160 − 2·10 px = 140 px for 0.2 m; the width is centred.
    assert!(
        (8..=10).contains(&ymin) && (149..=151).contains(&ymax),
        "y {ymin}..{ymax}"
    );
    assert!(
        (xmin as i32 + xmax as i32 - 300).abs() <= 2,
        "x {xmin}..{xmax}"
    );
}

#[test]
fn camera_round_trips_and_zoom_keeps_the_anchor() {
    let cams = [
        Camera2d::new(Vec2::new(0.1, 0.3), 1234.5, UVec2::new(1280, 720)),
        Camera2d::new(Vec2::new(-3.0, 2.0), 7.0, UVec2::new(33, 1001)),
    ];
    for cam in cams {
        for p in [Vec2::ZERO, Vec2::new(0.075, 0.4), Vec2::new(-1.5, 2.25)] {
            let back = cam.screen_to_world(cam.world_to_screen(p));
            assert!(
                (back - p).length() < 1e-5 * (1.0 + p.length()),
                "{p} → {back}"
            );
            let back = cam.clip_to_world(cam.world_to_clip(p));
            assert!(
                (back - p).length() < 1e-5 * (1.0 + p.length()),
                "{p} → {back}"
            );
        }
        // Clip corners are the viewport corners.
        let corner = cam.screen_to_world(Vec2::ZERO);
        assert!((cam.world_to_clip(corner) - Vec2::new(-1.0, 1.0)).length() < 1e-4);
        let mut zoomed = cam;
        let anchor_px = Vec2::new(10.0, 20.0);
        let anchor = cam.screen_to_world(anchor_px);
        zoomed.zoom_about(anchor_px, 2.5);
        assert!((zoomed.world_to_screen(anchor) - anchor_px).length() < 1e-2);
        assert!((zoomed.pixels_per_metre / cam.pixels_per_metre - 2.5).abs() < 1e-5);
    }
}

#[test]
fn dense_translucent_line_has_uniform_opacity() {
    // 2001 points over 100 px: 20 points per pixel. Overlapping segments would darken
    // the line unevenly; the strip covers every pixel once.
    let pts: Vec<Vec2> = (0..2001)
        .map(|k| Vec2::new(-0.5 + k as f32 / 2000.0, 0.0))
        .collect();
    let mut scene = blank(Camera2d::new(Vec2::ZERO, 100.0, UVec2::new(160, 40)));
    scene
        .polylines
        .push(Polyline::new(pts, [0.0, 0.0, 0.0, 0.5], 4.0));
    let img = render(&scene);
    // Centre rows are y = 18, 19, 20, 21 (line centre on the pixel boundary at y = 20).
    let expected = img.get_pixel(80, 19)[1];
    assert!(
        (126..=129).contains(&expected),
        "half-transparent black gave {expected}"
    );
    for x in 35..125 {
        for y in [19, 20] {
            let v = img.get_pixel(x, y)[1];
            assert!(
                v.abs_diff(expected) <= 1,
                "pixel ({x}, {y}) = {v}, expected {expected}"
            );
        }
    }
}

#[test]
fn dashes_cover_their_share_of_the_line() {
    let mut scene = blank(Camera2d::new(Vec2::ZERO, 100.0, UVec2::new(400, 40)));
    let line = vec![Vec2::new(-1.9, 0.005), Vec2::new(1.9, 0.005)];
    scene
        .polylines
        .push(Polyline::new(line, BLACK, 3.0).dashed(6.0, 4.0));
    let img = render(&scene);
    let row: f32 = (20..380).map(|x| ink(&img, x, 19)).sum();
    let share = row / 360.0;
    assert!((share - 0.6).abs() < 0.02, "dash share {share}");
    // Really dashed: some pixels of the centre row are blank.
    assert!((20..380).any(|x| ink(&img, x, 19) < 0.01));
}

#[test]
fn ghost_arm_has_one_opacity_where_links_overlap() {
    let mut arm = ArmPose::new(vec![Vec2::ZERO, Vec2::new(0.3, 0.0), Vec2::new(0.3, 0.3)]);
    arm.joint_radius = 0.0;
    arm.outline_width_px = 0.0;
    arm.base = BaseMarker::None;
    arm.link_width = 0.04;
    arm.link_colour = BLACK;
    let mut scene = blank(Camera2d::new(
        Vec2::new(0.15, 0.15),
        400.0,
        UVec2::new(200, 200),
    ));
    scene.arms.push(arm.ghost(0.4));
    let img = render(&scene);
    let at = |p: Vec2| {
        let s = scene.camera.world_to_screen(p);
        img.get_pixel(s.x as u32, s.y as u32)[1]
    };
    let mid_link = at(Vec2::new(0.15, 0.0));
    let elbow = at(Vec2::new(0.3, 0.0));
    assert!(
        (151..=155).contains(&mid_link),
        "40 % black gave {mid_link}"
    );
    assert_eq!(elbow, mid_link, "overlapping capsules darkened the elbow");
}

#[test]
fn empty_scene_is_the_background_and_bad_sizes_are_errors() {
    let mut scene = blank(Camera2d::new(Vec2::ZERO, 100.0, UVec2::new(37, 23)));
    scene.background = [0.2, 0.4, 0.6, 1.0];
    let img = render(&scene);
    assert_eq!(img.dimensions(), (37, 23));
    assert!(
        img.pixels().all(|p| p.0 == [51, 102, 153, 255]),
        "{:?}",
        img.get_pixel(0, 0)
    );

    scene.camera.viewport = UVec2::new(0, 10);
    let err = renderer().render(&scene).unwrap_err();
    assert!(
        matches!(
            err,
            RenderError::InvalidSize {
                width: 0,
                height: 10,
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("0x10"), "{err}");
}

#[test]
fn msaa_target_renders_the_same_picture() {
    let mut msaa = OffscreenRenderer::with_options(OffscreenOptions {
        sample_count: 4,
        ..OffscreenOptions::default()
    })
    .expect("4x MSAA offscreen renderer");
    let scene = synthetic_scene(UVec2::new(320, 180), 3, 500);
    let a = msaa.render(&scene).expect("render");
    let b = render(&scene);
    let differing = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > 40))
        .count();
    assert!(
        differing < a.pixels().len() / 100,
        "{differing} pixels differ strongly"
    );
}
