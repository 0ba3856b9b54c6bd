//! Criterion benchmarks of the renderer offscreen (lavapipe without a GPU): render +
//! readback of the 2-D canvas (a synthetic scene like the app's main view, 10 trial
//! paths × 2001 points at 1280 × 720) and of the 3-D canvas of handwriting on the table
//! after 10 trials, each whole and built up part by part, and the 3-D tessellation.
//! `cargo bench --bench render`.

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{UVec2, Vec3};
use std::hint::black_box;

use bernstein::app::modes::handwriting::space::{fitted_camera, space_scene};
use bernstein::experiments::handwriting::HandwritingOutcome;
use bernstein::render::space::{Mesh, OrbitCamera, tessellate};
use bernstein::render::{OffscreenOptions, OffscreenRenderer};
use bernstein::sim::paper::handwriting::HandwritingRun;
use bernstein::sim::task::handwriting_presets as hw;

#[path = "../tests/common/synthetic.rs"]
#[allow(dead_code)]
mod synthetic;

fn renderer(options: OffscreenOptions) -> OffscreenRenderer {
    OffscreenRenderer::with_options(options).unwrap_or_else(|e| {
        panic!("offscreen renderer unavailable (install mesa-vulkan-drivers): {e}")
    })
}

fn flat(c: &mut Criterion) {
    let full = synthetic::synthetic_scene(UVec2::new(1280, 720), 10, 2001);
    let mut r = renderer(OffscreenOptions::default());
    let mut g = c.benchmark_group("render 2-D 1280x720");
    g.sample_size(20);
    let mut s = full.clone();
    s.grid = None;
    s.polylines.clear();
    s.arms.clear();
    s.markers.clear();
    let mut parts = vec![("background only", s.clone())];
    s.grid = full.grid.clone();
    parts.push(("+ grid", s.clone()));
    s.polylines = full.polylines.clone();
    parts.push(("+ 11 polylines", s.clone()));
    parts.push(("full scene", full.clone()));
    for (name, scene) in &parts {
        g.bench_function(*name, |b| {
            b.iter(|| black_box(r.render(scene).expect("render")))
        });
    }
    g.finish();
}

fn space(c: &mut Criterion) {
    let viewport = UVec2::new(1280, 720);
    let mut run = HandwritingRun::new(&hw::builtin("table").expect("preset")).expect("run");
    run.run(10).expect("10 trials");
    let o = HandwritingOutcome { run, error: None };
    let mut full = space_scene(&o, 10, OrbitCamera::new(Vec3::ZERO, 1.0, viewport));
    full.camera = fitted_camera(&full, viewport);
    let mut g = c.benchmark_group("render 3-D 1280x720, table after 10 trials");
    g.sample_size(20);
    let mut one = renderer(OffscreenOptions {
        space_sample_count: 1,
        ..OffscreenOptions::default()
    });
    g.bench_function("without MSAA, all", |b| {
        b.iter(|| black_box(one.render_space(&full).expect("render")))
    });
    let mut r = renderer(OffscreenOptions::default());
    let mut s = full.clone();
    s.sheets.clear();
    s.capsules.clear();
    s.balls.clear();
    s.ribbons.clear();
    s.arrows.clear();
    let mut parts = vec![("4x MSAA: background only", s.clone())];
    s.sheets = full.sheets.clone();
    parts.push(("4x MSAA: + paper", s.clone()));
    s.capsules = full.capsules.clone();
    s.balls = full.balls.clone();
    s.arrows = full.arrows.clone();
    parts.push(("4x MSAA: + arm and force", s.clone()));
    parts.push(("4x MSAA: + target and 10 inks (all)", full.clone()));
    for (name, scene) in &parts {
        g.bench_function(*name, |b| {
            b.iter(|| black_box(r.render_space(scene).expect("render")))
        });
    }
    let mut mesh = Mesh::default();
    g.bench_function("tessellation", |b| {
        b.iter(|| {
            tessellate(black_box(&full), &mut mesh);
            black_box(mesh.vertices.len())
        })
    });
    g.finish();
}

criterion_group!(benches, flat, space);
criterion_main!(benches);
