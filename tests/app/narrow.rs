//! The narrow layout (a phone, a portrait tablet, a landscape phone) driven in egui_kittest:
//! for every mode the canvas lies inside the window and covers at least a third of it,
//! the compact bar's "Step one trial" (or the mode's main action) lies inside it, no widget
//! reaches past the window's edges and no text is under the narrow layout's least size; a
//! tap on "Step one trial" learns a trial; a two-finger pinch zooms the canvas; the drawer
//! opens from the top bar and a drag of its κ slider changes κ. And the wide layout's top
//! bar: a recording's progress and its Cancel stay inside a 1100-point window (the modes
//! become a menu) and the wide layout has no drawer button.
#![cfg(feature = "app")]

use bernstein::app::job_mode_view::JobModeView;
use bernstein::app::job_view::JobView;
use bernstein::app::modes::arm::ArmView;
use bernstein::app::modes::compare::CompareView;
use bernstein::app::modes::handwriting::HandwritingView;
use bernstein::app::modes::variability::VariabilityView;
use bernstein::app::{AppInit, BernsteinApp};
use bernstein::experiments::registry;
use bernstein::sim::task::presets;
use bernstein::ui::{layout, probe};
use egui::{Pos2, Rect, Shape, Vec2};
use egui_kittest::Harness;
use egui_kittest::kittest::{By, NodeT, Queryable};

use crate::common::app::{render_state, settle, settle_mode};

/// A phone, a portrait tablet and a landscape phone [points].
const SIZES: [[f32; 2]; 3] = [[390.0, 844.0], [820.0, 1180.0], [844.0, 390.0]];

fn harness(size: [f32; 2]) -> Harness<'static, BernsteinApp> {
    let app = BernsteinApp::from_init(AppInit::new(presets::paper(), false)).with_trials(2);
    let mut h = crate::common::app::harness(size, render_state(), app);
    small_modes(&mut h);
    h
}

/// The slower modes with the parameters of their snapshots (seconds in a test build) and
/// the gain map small.
fn small_modes(h: &mut Harness<'_, BernsteinApp>) {
    fn small<V: JobModeView>(h: &mut Harness<'_, BernsteinApp>) {
        let s = h.state().settings().clone();
        let v = h.state_mut().view_as_mut::<JobView<V>>().expect("the mode");
        v.params = v.view.snapshot_params(&s);
    }
    small::<CompareView>(h);
    small::<HandwritingView>(h);
    small::<ArmView>(h);
    small::<VariabilityView>(h);
    crate::snapshot::small_gain_map(h);
}

/// What is wrong with the frame drawn last: a widget past the window's left or right edge,
/// text smaller than [`layout::MIN_TEXT`].
fn problems(h: &Harness<'_, BernsteinApp>, what: &str) -> Vec<String> {
    let screen = h.ctx.content_rect();
    let mut found = Vec::new();
    for n in h.query_all(By::new()) {
        let Some(b) = n.accesskit_node().bounding_box() else {
            continue;
        };
        let r = Rect::from_min_max(
            Pos2::new(b.x0 as f32, b.y0 as f32),
            Pos2::new(b.x1 as f32, b.y1 as f32),
        );
        let cut = r.max.x > screen.max.x + 0.5 || r.min.x < screen.min.x - 0.5;
        if r.width() > 0.0 && r.height() > 0.0 && cut {
            found.push(format!(
                "{what}: {:?} at {r:?} is cut by the window's edge",
                n.accesskit_node().label()
            ));
        }
    }
    let mut small = Vec::new();
    for c in &h.output().shapes {
        text_sizes(&c.shape, &mut small);
    }
    // The checks saw the frame: its widgets and its text.
    assert!(
        h.query_all(By::new()).count() > 10,
        "{what}: hardly any widgets"
    );
    assert!(small.len() > 10, "{what}: hardly any text");
    for (size, text) in small {
        if size < layout::MIN_TEXT {
            found.push(format!("{what}: {text:?} is {size} points high"));
        }
    }
    found
}

fn text_sizes(shape: &Shape, out: &mut Vec<(f32, String)>) {
    match shape {
        Shape::Vec(v) => v.iter().for_each(|s| text_sizes(s, out)),
        Shape::Text(t) if !t.galley.text().trim().is_empty() => {
            for s in &t.galley.job.sections {
                out.push((s.format.font_id.size, t.galley.text().to_string()));
            }
        }
        _ => {}
    }
}

/// `r` lies inside `screen`.
fn inside(r: Rect, screen: Rect) -> bool {
    screen.expand(0.5).contains_rect(r)
}

/// The probe `name` as recorded this frame, inside the window.
fn probed_inside(h: &Harness<'_, BernsteinApp>, name: &str, what: &str) -> Rect {
    let r = probe::get(&h.ctx, name).unwrap_or_else(|| panic!("{what}: no {name} recorded"));
    let screen = h.ctx.content_rect();
    assert!(
        inside(r, screen),
        "{what}: {name} at {r:?} is not inside {screen:?}"
    );
    r
}

/// Two fingers on `at`, moved apart by `spread` each, over a few frames.
fn pinch(h: &mut Harness<'_, BernsteinApp>, at: Pos2, spread: f32) {
    let touch = |id: u64, phase, pos| egui::Event::Touch {
        device_id: egui::TouchDeviceId(1),
        id: egui::TouchId(id),
        phase,
        pos,
        force: None,
    };
    let d = Vec2::new(20.0, 0.0);
    h.event(touch(0, egui::TouchPhase::Start, at - d));
    h.event(touch(1, egui::TouchPhase::Start, at + d));
    h.step();
    for k in 1..=5 {
        let e = d + Vec2::new(spread * k as f32 / 5.0, 0.0);
        h.event(touch(0, egui::TouchPhase::Move, at - e));
        h.event(touch(1, egui::TouchPhase::Move, at + e));
        h.step();
    }
    let e = d + Vec2::new(spread, 0.0);
    h.event(touch(0, egui::TouchPhase::End, at - e));
    h.event(touch(1, egui::TouchPhase::End, at + e));
    h.run_steps(2);
}

/// The zoom of the mode's canvas as drawn last (pixels per metre).
fn zoom(h: &Harness<'_, BernsteinApp>) -> f32 {
    h.state()
        .current_view()
        .export_scene()
        .map_or(f32::NAN, |s| s.camera.pixels_per_metre)
}

#[test]
fn every_mode_fits_a_phone_and_a_tablet() {
    let mut found = Vec::new();
    for size in SIZES {
        let mut h = harness(size);
        settle(&mut h, 60);
        let screen = h.ctx.content_rect();
        for entry in registry::modes() {
            let what = format!("{} at {}×{}", entry.key(), size[0], size[1]);
            assert!(h.state_mut().set_mode(entry.key()));
            settle_mode(&mut h, 600);
            h.run_steps(2);
            assert!(layout::is_narrow(&h.ctx), "{what}: not the narrow layout");
            let canvas = if entry.key() == registry::default_key() {
                probe::LEARNING_CANVAS
            } else {
                probe::MODE_CANVAS
            };
            let c = probed_inside(&h, canvas, &what);
            let share = c.area() / screen.area();
            assert!(
                share >= 1.0 / 3.0,
                "{what}: the canvas covers {share:.2} of the window"
            );
            let action = if entry.key() == registry::default_key() {
                Some(probe::STEP_BUTTON)
            } else {
                h.query_by_label("Step one trial")
                    .map(|_| probe::MAIN_ACTION)
            };
            if let Some(a) = action {
                let r = probed_inside(&h, a, &what);
                assert!(
                    r.height() >= layout::TOUCH_TARGET - 0.5,
                    "{what}: {a} {r:?}"
                );
            }
            probed_inside(&h, probe::DRAWER_BUTTON, &what);
            found.extend(problems(&h, &what));
        }
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

#[test]
fn on_a_phone_a_tap_steps_a_pinch_zooms_and_the_drawer_changes_kappa() {
    let mut h = harness(SIZES[0]);
    settle(&mut h, 60);
    assert_eq!(h.state().trial_count(), 2);
    h.get_by_label("Step one trial").click();
    settle(&mut h, 60);
    assert_eq!(h.state().trial_count(), 3);

    let canvas = probe::get(&h.ctx, probe::LEARNING_CANVAS).expect("the canvas");
    let before = zoom(&h);
    pinch(&mut h, canvas.center(), 40.0);
    let after = zoom(&h);
    assert!(
        after > 1.2 * before,
        "a pinch apart zooms in: {before} → {after}"
    );

    // The full panel is in the drawer, closed at first.
    assert!(h.query_by_label("Gains").is_none());
    h.get_by_label("Settings").click();
    h.run_steps(3);
    h.get_by_label("Gains");
    let found = problems(&h, "the drawer");
    assert!(found.is_empty(), "{}", found.join("\n"));
    let rail = probed_inside(&h, &probe::slider_name("κ stiffness"), "the drawer");
    let kappa = h.state().settings().gains.stiffness;
    let y = rail.center().y;
    h.drag_at(Pos2::new(rail.min.x + 0.5 * rail.width(), y));
    h.step();
    for k in 1..=5 {
        h.hover_at(Pos2::new(
            rail.min.x + rail.width() * (0.5 + 0.04 * k as f32),
            y,
        ));
        h.step();
    }
    h.drop_at(Pos2::new(rail.min.x + 0.7 * rail.width(), y));
    h.run_steps(2);
    let changed = h.state().settings().gains.stiffness;
    assert!(changed > kappa, "κ {kappa} → {changed}");
    // A tap beside the drawer closes it.
    let beside = Pos2::new(SIZES[0][0] - 12.0, 0.5 * SIZES[0][1]);
    h.drag_at(beside);
    h.step();
    h.drop_at(beside);
    h.run_steps(3);
    assert!(
        h.query_by_label("Gains").is_none(),
        "a tap beside the drawer closes it"
    );
    h.get_by_label("Settings").click();
    h.run_steps(3);
    h.get_by_label("Close").click();
    h.run_steps(2);
    assert!(
        h.query_by_label("Gains").is_none(),
        "Close closes the drawer"
    );
}

#[test]
fn the_wide_top_bar_keeps_a_recording_inside_the_window() {
    let app = BernsteinApp::from_init(AppInit::new(presets::paper(), false)).with_trials(1);
    let mut h = crate::common::app::harness([1100.0, 720.0], render_state(), app);
    settle(&mut h, 60);
    assert!(!layout::is_narrow(&h.ctx));
    assert!(h.query_by_label("Settings").is_none());
    // The modes as a row of tabs while they fit.
    h.get_by_label("Experiment:");
    h.get_by_label("Export").click();
    h.run_steps(2);
    h.get_by_label("Record GIF").click();
    h.run_steps(3);
    assert!(h.state().export_ui().recording().is_some());
    // The modes became a menu, and the bar fits.
    assert!(h.query_by_label("Experiment:").is_none());
    let found = problems(&h, "recording at 1100");
    let cut: Vec<_> = found.iter().filter(|p| p.contains("cut")).collect();
    assert!(cut.is_empty(), "{cut:?}");
    h.get_by_label("Cancel recording").click();
    h.run_steps(2);
}

#[test]
fn the_menu_of_modes_picks_a_mode_after_the_drawer_closed() {
    let mut h = harness(SIZES[0]);
    settle(&mut h, 60);
    let beside = Pos2::new(SIZES[0][0] - 12.0, 0.5 * SIZES[0][1]);
    for key in ["reach", "geodesic"] {
        h.get_by_label("Settings").click();
        h.run_steps(3);
        h.drag_at(beside);
        h.step();
        h.drop_at(beside);
        h.run_steps(3);
        assert!(h.query_by_label("Gains").is_none() && h.query_by_label("Parameters").is_none());
        let menu = probe::get(&h.ctx, probe::MODE_MENU).expect("the menu of modes");
        h.drag_at(menu.center());
        h.step();
        h.drop_at(menu.center());
        h.run_steps(3);
        let item = probe::get(&h.ctx, &probe::mode_item(key)).expect("the menu's item");
        h.drag_at(item.center());
        h.step();
        h.drop_at(item.center());
        h.run_steps(3);
        assert_eq!(h.state().mode(), key);
    }
}
