//! The central canvas: the scene of `crate::view` drawn by our wgpu renderer through an
//! egui paint callback, with pan (drag), zoom (wheel or pinch, about the cursor), fit
//! (button or double-click), and an egui overlay: the trial colour bar and view toggles.

use std::sync::Arc;

use egui::{Align, Align2, Color32, FontId, Layout, Pos2, Rect, Sense, Stroke, UiBuilder, Vec2};

use crate::app::legend::legend_box;
use crate::app::navigate::navigate;
use crate::render::colour::{ENDPOINT, PAPER, TARGET};
use crate::render::{Camera2d, CanvasCallback, trial_colour, viewport_for_rect};
use crate::ui::colour32;
use crate::view::{CanvasInput, TrialPath, ViewOptions, canvas_scene, fit_camera};

/// Pan/zoom and display options of the canvas.
#[derive(Debug, Clone, Default)]
pub struct CanvasState {
    /// `None`: fitted to the experiment every frame (until the user pans or zooms).
    pub camera: Option<Camera2d>,
    pub view: ViewOptions,
    /// A drag draws (the caller reads it from [`Shown`]) instead of panning.
    pub drawing: bool,
}

/// Where the canvas was drawn this frame, for a caller that reads the pointer.
pub struct Shown {
    pub rect: Rect,
    pub response: egui::Response,
    pub camera: Camera2d,
    /// The scene drawn (for the Export menu).
    pub scene: Arc<crate::render::Scene>,
}

/// What the canvas shows this frame: the scene's inputs (paths oldest first, the last
/// one the trial shown) and, for the legend, the number of trials in the session.
pub struct CanvasContent<'a> {
    pub input: CanvasInput<'a>,
    pub trials: usize,
}

/// Draws the canvas into all of `ui`'s remaining space; `None` before anything is loaded.
pub fn show(
    ui: &mut egui::Ui,
    st: &mut CanvasState,
    content: Option<CanvasContent<'_>>,
) -> Option<Shown> {
    let (rect, resp) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
    let ppp = ui.ctx().pixels_per_point();
    let Some(c) = content else {
        ui.painter().rect_filled(rect, 0.0, colour32(PAPER));
        ui.painter().text(
            rect.center(),
            Align2::CENTER_CENTER,
            "loading the experiment…",
            FontId::proportional(16.0),
            Color32::from_gray(90),
        );
        return None;
    };

    let exp = c.input.setup;
    let camera = if st.drawing {
        // The drag is the pen's: no panning, and the view holds still under it.
        let vp = viewport_for_rect(rect, ppp);
        let cam = st
            .camera
            .map_or_else(|| fit_camera(exp, vp), |c| c.with_viewport(vp));
        st.camera = Some(cam);
        cam
    } else {
        navigate(ui, &resp, rect, &mut st.camera, |vp| fit_camera(exp, vp))
    };
    let scene = Arc::new(canvas_scene(&c.input, camera, &st.view));
    ui.painter().add(CanvasCallback::paint_callback(
        rect,
        ppp,
        Arc::clone(&scene),
    ));

    let rows = LegendRows {
        ideal: st.view.show_ideal,
        model_path: c.input.model_path.is_some(),
    };
    legend(ui, rect, c.input.paths, c.trials, rows);
    crate::ui::probe::record(ui.ctx(), crate::ui::probe::LEARNING_CANVAS, rect);
    overlay_controls(ui, rect, st);
    Some(Shown {
        rect,
        response: resp,
        camera,
        scene,
    })
}

/// The optional rows of the legend.
#[derive(Debug, Clone, Copy)]
struct LegendRows {
    /// The ideal path x(q_d(t)).
    ideal: bool,
    /// The path the true arm writes with the model's ideal signal.
    model_path: bool,
}

/// The colour bar "trial 1 … k" and the line styles, top left.
fn legend(ui: &mut egui::Ui, rect: Rect, paths: &[TrialPath], trials: usize, opt: LegendRows) {
    let painter = ui.painter_at(rect);
    let font = FontId::proportional(12.0);
    let ink = Color32::from_gray(40);
    let origin = rect.min + Vec2::new(10.0, 10.0);
    let bar = Rect::from_min_size(origin + Vec2::new(8.0, 22.0), Vec2::new(170.0, 10.0));
    let rows = 2 + usize::from(opt.ideal) + usize::from(opt.model_path);
    let width = if opt.model_path { 226.0 } else { 186.0 };
    legend_box(
        &painter,
        Rect::from_min_size(origin, Vec2::new(width, 48.0 + 16.0 * rows as f32)),
    );
    let n = paths.len();
    let title = match (n, trials) {
        (0, _) => "no trials yet".to_string(),
        (n, k) if n == k => format!("endpoint paths, {n} trial{}", if n == 1 { "" } else { "s" }),
        (n, k) => format!("endpoint paths, {n} of {k} trials"),
    };
    painter.text(
        origin + Vec2::new(8.0, 5.0),
        Align2::LEFT_TOP,
        title,
        font.clone(),
        ink,
    );
    if n > 0 {
        let w = bar.width() / n as f32;
        for j in 0..n {
            let mut c = trial_colour(j, n);
            c[3] = 1.0;
            let seg = Rect::from_min_size(
                Pos2::new(bar.min.x + w * j as f32, bar.min.y),
                Vec2::new(w.max(1.0), bar.height()),
            );
            painter.rect_filled(seg, 0.0, colour32(c));
        }
        let first = paths.first().map_or(1, |p| p.trial);
        let last = paths.last().map_or(1, |p| p.trial);
        let y = bar.max.y + 2.0;
        painter.text(
            Pos2::new(bar.min.x, y),
            Align2::LEFT_TOP,
            format!("trial {first}"),
            font.clone(),
            ink,
        );
        if last != first {
            painter.text(
                Pos2::new(bar.max.x, y),
                Align2::RIGHT_TOP,
                format!("trial {last}"),
                font.clone(),
                ink,
            );
        }
    }
    let mut y = bar.max.y + 22.0;
    let x = bar.min.x;
    let ideal_colour = Color32::from_rgb(217, 84, 26);
    dashed_row(&painter, x, y, "target x_d(t)", colour32(TARGET), 6.0);
    y += 16.0;
    // The pen tip is a disc on the arm.
    painter.circle_filled(Pos2::new(x + 14.0, y + 6.0), 3.5, colour32(ENDPOINT));
    legend_text(&painter, x, y, "pen tip x(q(t))");
    y += 16.0;
    if opt.ideal {
        dashed_row(&painter, x, y, "ideal x(q_d(t))", ideal_colour, 2.0);
        y += 16.0;
    }
    if opt.model_path {
        let c = colour32(crate::view::MODEL_PATH);
        dashed_row(&painter, x, y, "the model's v_d on the true arm", c, 5.0);
    }
}

fn legend_text(painter: &egui::Painter, x: f32, y: f32, label: &str) {
    painter.text(
        Pos2::new(x + 36.0, y),
        Align2::LEFT_TOP,
        label,
        FontId::proportional(12.0),
        Color32::from_gray(40),
    );
}

/// A legend row: a 28 px dashed sample line and its label.
fn dashed_row(painter: &egui::Painter, x0: f32, y: f32, label: &str, colour: Color32, dash: f32) {
    let cy = y + 6.0;
    let mut x = x0;
    while x < x0 + 28.0 {
        let x1 = (x + dash).min(x0 + 28.0);
        painter.line_segment(
            [Pos2::new(x, cy), Pos2::new(x1, cy)],
            Stroke::new(1.6, colour),
        );
        x += dash * 1.6;
    }
    legend_text(painter, x0, y, label);
}

/// Narrower than this [points], the canvas's view toggles are in a menu.
const COMPACT_BELOW: f32 = 640.0;

/// Fit button and view toggles, top right; a hint, bottom left.
fn overlay_controls(ui: &mut egui::Ui, rect: Rect, st: &mut CanvasState) {
    let area = Rect::from_min_max(
        Pos2::new(rect.max.x - 430.0, rect.min.y + 8.0),
        Pos2::new(rect.max.x - 8.0, rect.min.y + 40.0),
    );
    ui.scope_builder(
        UiBuilder::new()
            .max_rect(area)
            .layout(Layout::right_to_left(Align::Min)),
        |ui| {
            if ui
                .button("Fit")
                .on_hover_text("Show the whole experiment (or double-click the canvas)")
                .clicked()
            {
                st.camera = None;
            }
            if rect.width() < COMPACT_BELOW {
                // A narrow canvas: the toggles in a menu, beside the legend.
                ui.menu_button("View", |ui| {
                    ui.checkbox(&mut st.view.show_ghosts, "postures at 0 and T");
                    ui.checkbox(&mut st.view.show_ideal, "ideal path");
                });
            } else {
                ui.checkbox(&mut st.view.show_ghosts, "postures at 0 and T");
                ui.checkbox(&mut st.view.show_ideal, "ideal path");
            }
            let draw = ui.toggle_value(&mut st.drawing, "Draw").on_hover_text(
                "Write your own: press, drag and release on the canvas to draw a stroke \
                 (more strokes make one curve, the pen lifted between them); the arm \
                 learns it at once. Undo, Clear and words: the panel on the left.",
            );
            crate::ui::probe::record(ui.ctx(), crate::ui::probe::DRAW_BUTTON, draw.rect);
        },
    );
    let hint = "drag: pan · wheel: zoom · double-click: fit";
    let hint = if crate::ui::layout::is_narrow(ui.ctx()) {
        crate::app::job_view::touch_hint(hint)
    } else {
        hint.to_string()
    };
    ui.painter_at(rect).text(
        Pos2::new(rect.min.x + 10.0, rect.max.y - 8.0),
        Align2::LEFT_BOTTOM,
        hint,
        FontId::proportional(11.0),
        Color32::from_gray(110),
    );
}
