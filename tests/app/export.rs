//! The Export menu, driven through the widgets in egui_kittest (the app's wgpu device
//! is the harness's): the trial CSV (one row per trial), the settings TOML (reads back to
//! the same settings), the canvas PNG (read back from the app's device across frames,
//! equal to an offscreen render of the same scene and compared with
//! `tests/snapshots/export_canvas_1x.png`), the canvas SVG (one path per polyline, one
//! group per arm), a figure, a refused folder (one line, no panic) and a recording
//! cancelled. Refresh the reference with `UPDATE_SNAPSHOTS=1` and look at it.
#![cfg(feature = "app")]

use std::path::Path;

use bernstein::app::export::{GifJob, GifPoll};
use bernstein::app::{AppInit, BernsteinApp};
use bernstein::experiments::learning::csv::METRICS_HEADER;
use bernstein::render::snapshot::compare_or_update;
use bernstein::sim::{Settings, task::presets};
use bernstein::view::record::RecordSpec;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

const SIZE: [f32; 2] = [1100.0, 720.0];

fn harness(settings: Settings, trials: usize, dir: &Path) -> Harness<'static, BernsteinApp> {
    harness_of(SIZE, settings, trials, dir)
}

/// [`harness`] in a window of `size`.
fn harness_of(
    size: [f32; 2],
    settings: Settings,
    trials: usize,
    dir: &Path,
) -> Harness<'static, BernsteinApp> {
    let render_state = crate::common::app::render_state();
    let mut app = BernsteinApp::from_init(AppInit::new(settings, false))
        .with_trials(trials)
        .with_gpu(render_state.device.clone(), render_state.queue.clone());
    app.export_ui_mut().destination.dir = dir.display().to_string();
    crate::common::app::harness(size, render_state, app)
}

fn settle(h: &mut Harness<'_, BernsteinApp>) {
    crate::common::app::settle(h, 100);
}

/// Opens the Export menu and clicks the item whose label contains `item`; steps until
/// the export has answered (a note).
fn export(h: &mut Harness<'_, BernsteinApp>, item: &str) -> Result<String, String> {
    h.state_mut().export_ui_mut().note = None;
    h.get_by_label("Export").click();
    h.run_steps(2);
    h.get_by_label_contains(item).click();
    for _ in 0..50 {
        h.step();
        if h.state().export_ui().note.is_some() {
            break;
        }
    }
    h.run_steps(1);
    h.state()
        .export_ui()
        .note
        .clone()
        .unwrap_or_else(|| Err(format!("{item}: no answer")))
}

#[test]
fn the_trial_csv_and_the_settings_toml_through_the_menu() {
    let tmp = tempfile::tempdir().unwrap();
    let mut settings = presets::paper();
    settings.gains.stiffness = 7.5;
    let mut h = harness(settings.clone(), 3, tmp.path());
    settle(&mut h);
    assert_eq!(h.state().trial_count(), 3);

    let note = export(&mut h, "Trial CSV").unwrap();
    let path = tmp.path().join("bernstein-trials.csv");
    assert_eq!(note, format!("wrote {}", path.display()));
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], METRICS_HEADER);
    assert_eq!(lines.len() - 1, 3, "one row per trial");
    let columns = METRICS_HEADER.split(',').count();
    for (k, l) in lines[1..].iter().enumerate() {
        let f: Vec<&str> = l.split(',').collect();
        assert_eq!(f.len(), columns, "{l}");
        assert_eq!(f[0].parse::<usize>().unwrap(), k + 1);
        assert!(f[1].parse::<f64>().unwrap() > 0.0, "{l}");
    }

    // The trial shown as `run --csv` writes it: a row per sample.
    export(&mut h, "Trial 3 time series CSV").unwrap();
    let series = std::fs::read_to_string(tmp.path().join("trial-003.csv")).unwrap();
    assert!(
        series.starts_with("t,q1,q2,q3,q4,qdot1"),
        "{}",
        &series[..40]
    );
    let steps = (h.state().settings().task.duration / h.state().settings().task.dt).round();
    assert_eq!(
        series.lines().count(),
        steps as usize + 2,
        "header and t = 0 ..= T"
    );

    export(&mut h, "Settings TOML").unwrap();
    let path = tmp.path().join("bernstein-learning.toml");
    let back = presets::parse("export", &std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(&back, h.state().settings());
    assert_eq!(back.gains.stiffness, 7.5);

    // A folder that does not exist: one line beside the menu, nothing written.
    h.state_mut().export_ui_mut().destination.dir = "/no/such/folder".into();
    let e = export(&mut h, "Trial CSV").unwrap_err();
    assert!(e.contains("/no/such/folder") && !e.contains('\n'), "{e}");
    h.get_by_label_contains("does not exist");
}

#[test]
fn the_canvas_png_is_read_back_from_the_app_device_and_matches_the_reference() {
    let tmp = tempfile::tempdir().unwrap();
    let mut h = harness(presets::paper(), 5, tmp.path());
    settle(&mut h);
    h.state_mut().pause_at(1.0);
    h.run_steps(3);
    let scene = h.state().current_view().export_scene().expect("a canvas");
    let size = scene.camera.viewport;

    let note = export(&mut h, "Canvas PNG 1×").unwrap();
    let path = tmp.path().join("bernstein-learning-canvas-1x.png");
    assert!(note.ends_with("canvas-1x.png"), "{note}");
    let png = image::open(&path).unwrap().into_rgba8();
    assert_eq!((png.width(), png.height()), (size.x, size.y));
    // The same pixels as an offscreen render of the scene shown.
    let mut offscreen = crate::common::offscreen();
    let shown = h.state().current_view().export_scene().unwrap();
    assert_eq!(offscreen.render(&shown).unwrap(), png);
    let reference = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/snapshots/export_canvas_1x.png"
    );
    if let Err(e) = compare_or_update(reference, &png) {
        panic!("{e}");
    }

    // 2×: twice the pixels of the same view.
    export(&mut h, "Canvas PNG 2×").unwrap();
    let png2 = image::open(tmp.path().join("bernstein-learning-canvas-2x.png"))
        .unwrap()
        .into_rgba8();
    assert_eq!((png2.width(), png2.height()), (2 * size.x, 2 * size.y));
}

/// The menu's frames since it opened, as the browser test reads them (0: closed).
fn menu_frames(h: &Harness<'_, BernsteinApp>) -> u64 {
    // The harness's context counts the frames completed; the last one is one less.
    let last = h.ctx.cumulative_frame_nr() - 1;
    h.state().export_ui().menu_frames(last)
}

#[test]
fn the_menu_counts_its_frames_open_and_the_items_acted_on() {
    let tmp = tempfile::tempdir().unwrap();
    let mut h = harness(presets::paper(), 1, tmp.path());
    settle(&mut h);
    assert_eq!(menu_frames(&h), 0, "closed at first");
    let asked = h.state().export_ui().asked();
    h.get_by_label("Export").click();
    h.step();
    assert_eq!(menu_frames(&h), 1, "open since the click's frame");
    for n in 2..=4 {
        h.step();
        assert_eq!(menu_frames(&h), n, "open without a break");
    }
    assert_eq!(h.state().export_ui().asked(), asked, "nothing acted on yet");
    h.get_by_label_contains("Settings TOML").click();
    h.run_steps(2);
    assert_eq!(
        h.state().export_ui().asked(),
        asked + 1,
        "one item acted on"
    );
    assert_eq!(menu_frames(&h), 0, "an item closes the menu");
    // Opened again: counted from its new first frame.
    h.get_by_label("Export").click();
    h.step();
    assert_eq!(menu_frames(&h), 1);
}

#[test]
fn the_canvas_svg_holds_a_path_per_polyline_and_a_group_per_arm() {
    let tmp = tempfile::tempdir().unwrap();
    let mut h = harness(presets::paper(), 3, tmp.path());
    settle(&mut h);
    h.state_mut().pause_at(1.0);
    h.run_steps(2);
    export(&mut h, "Canvas SVG").unwrap();
    let scene = h.state().current_view().export_scene().unwrap();
    let text = std::fs::read_to_string(tmp.path().join("bernstein-learning-canvas.svg")).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let count = |class: &str| {
        doc.descendants()
            .filter(|n| n.attribute("class") == Some(class))
            .count()
    };
    let drawn = scene
        .polylines
        .iter()
        .filter(|l| l.points.iter().filter(|p| p.is_finite()).count() >= 2)
        .count();
    assert!(drawn >= 4, "the target and 3 trials at least");
    assert_eq!(count("polyline"), drawn);
    assert_eq!(
        doc.descendants()
            .filter(|n| n.has_tag_name("path") && n.attribute("class") == Some("polyline"))
            .count(),
        drawn
    );
    assert_eq!(count("arm"), scene.arms.len());
    assert_eq!(count("marker"), scene.markers.len());
    let root = doc.root_element();
    assert_eq!(
        root.attribute("width"),
        Some(scene.camera.viewport.x.to_string().as_str())
    );

    // The paper's Fig. 6 of this session.
    export(&mut h, "Fig. 6: v_k").unwrap();
    let fig = std::fs::read_to_string(tmp.path().join("bernstein-fig6.svg")).unwrap();
    let doc = roxmltree::Document::parse(&fig).unwrap();
    assert!(doc.descendants().any(|n| n.has_tag_name("polyline")));
}

#[test]
fn a_recording_shows_its_progress_and_cancels() {
    let tmp = tempfile::tempdir().unwrap();
    // The window of the other tests: the top bar makes room for the progress and its
    // Cancel (the modes become a menu).
    let mut h = harness(presets::paper(), 1, tmp.path());
    settle(&mut h);
    h.get_by_label("Export").click();
    h.run_steps(2);
    h.get_by_label("Record GIF").click();
    h.run_steps(2);
    assert!(h.state().export_ui().recording().is_some());
    h.get_by_label_contains("GIF");
    h.get_by_label("Cancel recording").click();
    for _ in 0..200 {
        h.step();
        if h.state().export_ui().recording().is_none() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let note = h.state().export_ui().note.clone().unwrap();
    assert_eq!(note, Err("recording cancelled".into()));
    assert!(!tmp.path().join("bernstein-learning.gif").exists());
}

#[test]
fn a_small_recording_off_the_ui_thread_has_a_frame_per_step() {
    let spec = RecordSpec {
        trials: 2,
        fps: 5,
        speed: 2.0,
        size: glam::UVec2::new(64, 40),
    };
    let mut job = GifJob::start(&presets::paper(), spec, "x.gif".into()).unwrap();
    let bytes = loop {
        if let GifPoll::Done(r) = job.poll() {
            break r.unwrap();
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    };
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut d = opts.read_info(bytes.as_slice()).unwrap();
    let mut frames = 0;
    while d.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    // T = 2 s at twice real time and 5 fps: 5 frames a trial.
    assert_eq!(frames, 10);
    assert_eq!((d.width(), d.height()), (64, 40));
}

#[test]
fn a_job_mode_exports_its_own_table() {
    use bernstein::app::job_view::JobView;
    use bernstein::app::modes::variability::VariabilityView;
    let tmp = tempfile::tempdir().unwrap();
    let mut h = harness(presets::paper(), 0, tmp.path());
    settle(&mut h);
    assert!(h.state_mut().set_mode("variability"));
    crate::common::app::settle_mode(&mut h, 400);
    let cases = h
        .state()
        .view_as::<JobView<VariabilityView>>()
        .and_then(|v| v.outcome().map(|o| o.result.initial_postures.len()))
        .expect("a result");
    export(&mut h, "Trial CSV").unwrap();
    let text = std::fs::read_to_string(tmp.path().join("bernstein-variability.csv")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("case,q0_1_rad"), "{}", lines[0]);
    assert_eq!(lines.len() - 1, cases, "one row per case");
    // No figures of this mode in src/figures: no figure items.
    h.get_by_label("Export").click();
    h.run_steps(2);
    assert!(h.query_by_label_contains("(SVG)").is_none());
    h.get_by_label_contains("Canvas SVG");
}

#[test]
fn a_readback_too_large_for_the_device_is_an_error_not_a_panic() {
    use bernstein::render::readback::readback_config;
    use bernstein::render::{Camera2d, PendingImage, Renderer, Scene};
    let offscreen = crate::common::offscreen();
    let (device, queue) = (offscreen.device(), offscreen.queue());
    let mut renderer = Renderer::new(device, readback_config());
    let max = device.limits().max_texture_dimension_2d;
    let scene = Scene::new(Camera2d::new(
        glam::Vec2::ZERO,
        1000.0,
        glam::UVec2::new(max + 1, 10),
    ));
    let e = PendingImage::start(device, queue, &mut renderer, &scene)
        .err()
        .expect("refused");
    assert!(e.to_string().contains("cannot be rendered"), "{e}");
    // A small one comes back, waited for.
    let scene = Scene::new(Camera2d::new(
        glam::Vec2::ZERO,
        1000.0,
        glam::UVec2::new(32, 16),
    ));
    let image = PendingImage::start(device, queue, &mut renderer, &scene)
        .unwrap()
        .wait()
        .unwrap();
    assert_eq!((image.width(), image.height()), (32, 16));
}

#[test]
fn the_3d_view_of_handwriting_as_png_is_the_offscreen_depth_pass() {
    let tmp = tempfile::tempdir().unwrap();
    let mut h = harness(presets::paper(), 0, tmp.path());
    settle(&mut h);
    h.state_mut().set_mode("handwriting");
    crate::common::app::settle_mode(&mut h, 100);
    h.run_steps(1);
    let space = h
        .state()
        .current_view()
        .export_space_scene()
        .expect("handwriting's 3-D view");
    let size = space.camera.viewport;
    let note = export(&mut h, "3-D view PNG 1×").unwrap();
    assert!(note.ends_with("bernstein-handwriting-3d-1x.png"), "{note}");
    let png = image::open(tmp.path().join("bernstein-handwriting-3d-1x.png"))
        .unwrap()
        .into_rgba8();
    assert_eq!((png.width(), png.height()), (size.x, size.y));
    // The same picture as the offscreen depth pass of the scene shown.
    let mut offscreen = crate::common::offscreen();
    let shown = h.state().current_view().export_space_scene().unwrap();
    let reference = offscreen.render_space(&shown).unwrap();
    let differing = png
        .pixels()
        .zip(reference.pixels())
        .filter(|(a, b)| a.0.iter().zip(b.0).any(|(u, v)| u.abs_diff(v) > 2))
        .count();
    assert!(
        differing * 1000 <= png.len() / 4,
        "{differing} pixels differ"
    );
    // Not blank: the arm's links are darker than the background.
    let dark = png.pixels().filter(|p| p.0[0] < 180).count();
    assert!(dark * 50 > png.len() / 4, "{dark} dark pixels");
    // 2×: twice the pixels of the same view.
    export(&mut h, "3-D view PNG 2×").unwrap();
    let png2 = image::open(tmp.path().join("bernstein-handwriting-3d-2x.png"))
        .unwrap()
        .into_rgba8();
    assert_eq!((png2.width(), png2.height()), (2 * size.x, 2 * size.y));
}
