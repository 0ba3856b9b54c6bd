//! The app side of the gain map: the axes, counts, trials, threshold and metric; the map
//! on the canvas, drawn by our renderer (a band per cell, failed cells hatched, a dot
//! where the error grew before it fell, the threshold contour, the paper's setting as a
//! ring, a colour bar), its numbers over it; hovering a cell shows its numbers and its
//! error per trial, a click learns with its gains in Learning (α).

use egui::{Align2, Color32, FontId, Pos2};
use egui_plot::{Line, Plot, PlotPoints};
use glam::Vec2;

use super::cell::{Cell, Verdict};
use super::colour::{self, FAILED, INK, Range, cell_colour, contour};
use super::grid::{Axis, MAX_COUNT, Param, Scale};
use super::png::{number as tick_label, tick_fractions};
use super::{GainMap, Metric, SweepOutcome, SweepParams, default_params, verdicts};
use crate::app::mode_view::{JobModeView, LegendRow};
use crate::render::{Marker, Polyline, Rgba, Scene};
use crate::sim::{Settings, presets};
use crate::ui::modes::{grid, row};
use crate::ui::status::mm;
use crate::ui::{Param as UiParam, count_slider, param_slider};
use crate::view::modes::empty_scene;

/// The map's size on the canvas [m of the canvas's world]: W × H.
const W: f64 = 0.4;
const H: f64 = 0.3;
/// The colour bar: its left edge and width.
const BAR_X: f64 = W + 0.025;
const BAR_W: f64 = 0.018;

/// The app opens with a 12 × 12 map of 10 trials: a few seconds natively, well under a
/// minute in the browser (one cell a frame).
pub const APP_COUNT: usize = 12;

const COUNT: UiParam = UiParam {
    label: "cells",
    unit: "",
    slider: 2.0..=64.0,
    accepted: 1.0..=MAX_COUNT as f64,
    logarithmic: false,
    hover: "Values on this axis (each cell is a whole learning experiment).",
};
const TRIALS: UiParam = UiParam {
    label: "trials N",
    unit: "",
    slider: 1.0..=40.0,
    accepted: 1.0..=10_000.0,
    logarithmic: false,
    hover: "Learning trials of every cell.",
};
const THRESHOLD: UiParam = UiParam {
    label: "threshold",
    unit: " mm",
    slider: 0.001..=10.0,
    accepted: 1e-6..=1e3,
    logarithmic: true,
    hover: "The RMS error counted as learnt; its contour is drawn on the map.",
};

fn rgba(c: [f32; 3]) -> Rgba {
    [c[0], c[1], c[2], 1.0]
}

/// The world point of grid point (gx, gy) (grid units: cell (ix, iy) is [ix, ix+1] × [iy, iy+1]).
fn world(p: &SweepParams, gx: f64, gy: f64) -> Vec2 {
    Vec2::new(
        (gx / p.x.count as f64 * W) as f32,
        (gy / p.y.count as f64 * H) as f32,
    )
}

/// The cell under world point `p`, if any.
pub fn cell_at(params: &SweepParams, p: [f64; 2]) -> Option<(usize, usize)> {
    let (fx, fy) = (p[0] / W, p[1] / H);
    if !((0.0..1.0).contains(&fx) && (0.0..1.0).contains(&fy)) {
        return None;
    }
    Some((
        (fx * params.x.count as f64) as usize,
        (fy * params.y.count as f64) as usize,
    ))
}

/// The centre of cell (ix, iy) in world coordinates.
pub fn cell_centre(params: &SweepParams, ix: usize, iy: usize) -> [f64; 2] {
    let c = world(params, ix as f64 + 0.5, iy as f64 + 0.5);
    [f64::from(c.x), f64::from(c.y)]
}

/// The map: a band per cell, failed cells hatched, the threshold contour, ticks, the
/// paper's setting and the colour bar.
pub fn map_scene(o: &SweepOutcome, metric: Metric) -> Scene {
    let p = &o.params;
    let mut scene = empty_scene();
    scene.grid = None;
    let range = Range::of(o, metric);
    let (nx, ny) = (p.x.count, p.y.count);
    let cell_h = (H / ny as f64) as f32;
    for iy in 0..ny {
        for ix in 0..nx {
            let c = o.cell(ix, iy);
            let colour = cell_colour(metric, &range, c);
            let y = iy as f64 + 0.5;
            scene.polylines.push(Polyline::band(
                world(p, ix as f64, y),
                world(p, (ix + 1) as f64, y),
                rgba(colour),
                cell_h,
            ));
            if colour == FAILED {
                let (a, b) = (
                    world(p, ix as f64, iy as f64),
                    world(p, (ix + 1) as f64, (iy + 1) as f64),
                );
                scene
                    .polylines
                    .push(Polyline::new(vec![a, b], [0.25, 0.0, 0.0, 0.8], 1.2));
            }
        }
    }
    // A white dot where the error grew before it fell (transient growth).
    for c in o.cells.iter().flatten() {
        if c.verdict() == Verdict::TransientGrowth {
            let at = world(p, c.ix as f64 + 0.5, c.iy as f64 + 0.5);
            scene.markers.push(Marker::disc(at, 2.5, [1.0; 4]));
        }
    }
    for [a, b] in contour(o) {
        scene.polylines.push(Polyline::new(
            vec![world(p, a[0], a[1]), world(p, b[0], b[1])],
            rgba(INK),
            2.5,
        ));
    }
    // A frame and the ticks.
    let frame = [(0.0, 0.0), (W, 0.0), (W, H), (0.0, H), (0.0, 0.0)];
    scene.polylines.push(Polyline::new(
        frame
            .iter()
            .map(|&(x, y)| Vec2::new(x as f32, y as f32))
            .collect(),
        [0.3, 0.3, 0.3, 1.0],
        1.0,
    ));
    for f in tick_fractions(&p.x) {
        let x = (f * W) as f32;
        scene.polylines.push(Polyline::new(
            vec![Vec2::new(x, 0.0), Vec2::new(x, -0.008)],
            rgba(INK),
            1.2,
        ));
    }
    for f in tick_fractions(&p.y) {
        let y = (f * H) as f32;
        scene.polylines.push(Polyline::new(
            vec![Vec2::new(0.0, y), Vec2::new(-0.008, y)],
            rgba(INK),
            1.2,
        ));
    }
    // The colour bar, low at the bottom.
    let steps = 64;
    let band_h = (H / f64::from(steps)) as f32;
    for i in 0..steps {
        let f = (f64::from(i) + 0.5) / f64::from(steps);
        let y = (f * H) as f32;
        scene.polylines.push(Polyline::band(
            Vec2::new(BAR_X as f32, y),
            Vec2::new((BAR_X + BAR_W) as f32, y),
            rgba(colour::scale(f)),
            band_h * 1.02,
        ));
    }
    for t in range.ticks() {
        let y = (range.fraction(t) * H) as f32;
        let x = (BAR_X + BAR_W) as f32;
        scene.polylines.push(Polyline::new(
            vec![Vec2::new(x, y), Vec2::new(x + 0.006, y)],
            rgba(INK),
            1.2,
        ));
    }
    // The paper's setting (κ = 10, Φ = 10, ζ1 = 2.5 …) where it is on the map.
    let paper = presets::paper();
    let (fx, fy) = (
        p.x.fraction(p.x.param.get(&paper)),
        p.y.fraction(p.y.param.get(&paper)),
    );
    if (0.0..=1.0).contains(&fx) && (0.0..=1.0).contains(&fy) {
        let at = Vec2::new((fx * W) as f32, (fy * H) as f32);
        scene.markers.push(Marker::ring(at, 9.0, [1.0; 4], 2.5));
        scene.markers.push(Marker::ring(at, 11.5, rgba(INK), 1.2));
    }
    // Room for the numbers of the overlay.
    for corner in [
        Vec2::new(-0.07, -0.06),
        Vec2::new((BAR_X + 0.09) as f32, (H + 0.03) as f32),
    ] {
        scene.markers.push(Marker::ring(corner, 1.0, [0.0; 4], 0.0));
    }
    scene
}

/// The values at the ticks of an axis.
fn tick_values(a: &Axis) -> Vec<(f64, f64)> {
    tick_fractions(a)
        .into_iter()
        .map(|f| (f, a.at_fraction(f)))
        .collect()
}

fn axis_ui(ui: &mut egui::Ui, name: &str, a: &mut Axis, note: &mut Option<String>) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        ui.label(name);
        egui::ComboBox::from_id_salt(("sweep_axis", name))
            .selected_text(a.param.label())
            .show_ui(ui, |ui| {
                for p in Param::ALL {
                    if ui.selectable_value(&mut a.param, p, p.label()).changed() {
                        // A new parameter: its paper value ÷ 10 … × 10 (T and dt narrower).
                        let v = p.get(&presets::paper());
                        (a.min, a.max) = match p {
                            Param::Duration => (0.5 * v, 2.0 * v),
                            Param::Dt => (0.5 * v, 10.0 * v),
                            _ => (0.1 * v, 10.0 * v),
                        };
                        a.scale = Scale::Log;
                        changed = true;
                    }
                }
            });
        let mut log = a.scale == Scale::Log;
        if ui.checkbox(&mut log, "log").changed() {
            a.scale = if log { Scale::Log } else { Scale::Linear };
            changed = true;
        }
    });
    ui.horizontal(|ui| {
        ui.label("from");
        let speed = (a.max - a.min).abs() * 0.005;
        changed |= ui
            .add(
                egui::DragValue::new(&mut a.min)
                    .speed(speed)
                    .update_while_editing(false),
            )
            .changed();
        ui.label("to");
        changed |= ui
            .add(
                egui::DragValue::new(&mut a.max)
                    .speed(speed)
                    .update_while_editing(false),
            )
            .changed();
        ui.label(a.param.unit());
    });
    changed |= count_slider(ui, &COUNT, &mut a.count, note);
    if let Err(e) = a.validate(name) {
        ui.colored_label(crate::ui::ERROR, e);
    }
    changed
}

fn summary_ui(ui: &mut egui::Ui, o: &SweepOutcome) {
    let p = &o.params;
    let [reached, learning, growth, diverging, failed] = verdicts(o);
    grid(ui, "sweep_summary", |ui| {
        row(ui, "cells", format!("{} / {}", o.done, o.total));
        row(
            ui,
            &format!("reached {} in {} trials", mm(p.threshold), p.trials),
            reached.to_string(),
        );
        row(ui, "still learning", learning.to_string());
        row(ui, "transient growth", growth.to_string());
        row(ui, "diverging (error grew)", diverging.to_string());
        row(ui, "failed (diverged, singular …)", failed.to_string());
        if o.seconds > 0.0 && o.done > 0 {
            row(
                ui,
                "time",
                format!(
                    "{:.2} s, {:.0} experiments/s",
                    o.seconds,
                    o.done as f64 / o.seconds
                ),
            );
        }
    });
}

fn verdict_text(c: &Cell) -> &'static str {
    match c.verdict() {
        Verdict::Reached => "reached the threshold, error fell every trial",
        Verdict::Learning => "error fell every trial, threshold not reached",
        Verdict::TransientGrowth => "transient growth: the error grew, then fell",
        Verdict::Diverging => "diverging: the error ended above trial 1's",
        Verdict::Failed => "failed",
    }
}

/// A plot of RMS error [mm] (log) against trial k.
fn error_plot(id: &str) -> Plot<'static> {
    Plot::new(id.to_string())
        .x_axis_label("trial k")
        .y_axis_label("RMS error [mm]")
        .y_axis_formatter(|m, _| tick_label(10f64.powf(m.value)))
}

/// A cell's error per trial: (k, log10 of the RMS error in mm).
fn log_curve(c: &Cell) -> PlotPoints<'static> {
    c.rms_per_trial
        .iter()
        .enumerate()
        .map(|(k, e)| [(k + 1) as f64, (e * 1e3).log10()])
        .collect()
}

fn cell_ui(ui: &mut egui::Ui, o: &SweepOutcome, c: &Cell) {
    let p = &o.params;
    ui.strong(format!(
        "{} = {:.4} {}, {} = {:.4} {}",
        p.x.param.symbol(),
        c.x,
        p.x.param.unit(),
        p.y.param.symbol(),
        c.y,
        p.y.param.unit()
    ));
    ui.label(verdict_text(c));
    if let Some(e) = &c.error {
        ui.colored_label(
            crate::ui::ERROR,
            format!("{} at trial {}: {}", e.kind, e.trial, e.message),
        );
    }
    if let Some(f) = c.final_rms {
        ui.label(format!("final RMS error {}", mm(f)));
    }
    ui.label(match c.trials_to {
        Some(k) => format!("below {} at trial {k}", mm(p.threshold)),
        None => format!("never below {}", mm(p.threshold)),
    });
    if let Some(v) = c.v_err {
        ui.label(format!("RMS |v_N − v_d| {v:.4} N"));
    }
    if !c.rms_per_trial.is_empty() {
        error_plot("sweep_cell_curve")
            .width(260.0)
            .height(120.0)
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
            .show(ui, |plot| {
                plot.line(Line::new("RMS error", log_curve(c)).width(2.0));
                let t = (p.threshold * 1e3).log10();
                plot.line(
                    Line::new("threshold", vec![[1.0, t], [p.trials.max(2) as f64, t]])
                        .color(Color32::from_gray(90))
                        .style(egui_plot::LineStyle::dashed_dense()),
                );
            });
    }
    ui.weak("click: learn with these gains in Learning (α)");
}

impl JobModeView for GainMap {
    fn instance() -> &'static Self {
        &GainMap
    }

    fn initial_params(&self, _base: &Settings) -> SweepParams {
        let mut p = default_params();
        p.x.count = APP_COUNT;
        p.y.count = APP_COUNT;
        p
    }

    fn params_ui(&self, ui: &mut egui::Ui, p: &mut SweepParams, note: &mut Option<String>) -> bool {
        let mut changed = axis_ui(ui, "x", &mut p.x, note);
        ui.separator();
        changed |= axis_ui(ui, "y", &mut p.y, note);
        ui.separator();
        changed |= count_slider(ui, &TRIALS, &mut p.trials, note);
        let mut t = p.threshold * 1e3;
        if param_slider(ui, &THRESHOLD, &mut t, note) {
            p.threshold = t * 1e-3;
            changed = true;
        }
        ui.horizontal_wrapped(|ui| {
            ui.label("colour by");
            for m in Metric::ALL {
                changed |= ui.radio_value(&mut p.metric, m, m.name()).changed();
            }
        });
        changed
    }

    fn summary_ui(&self, ui: &mut egui::Ui, o: &SweepOutcome) {
        summary_ui(ui, o);
    }

    fn plots_ui(&self, ui: &mut egui::Ui, o: &SweepOutcome) {
        // Every finished cell's learning curve, coloured by how it learnt.
        // Green: reached the threshold; blue: still learning; orange: transient growth;
        // red: diverging or failed.
        error_plot("sweep_curves")
            .y_axis_min_width(48.0)
            .show(ui, |plot| {
                for c in o.cells.iter().flatten() {
                    if c.rms_per_trial.is_empty() {
                        continue;
                    }
                    let colour = match c.verdict() {
                        Verdict::Reached => Color32::from_rgb(30, 140, 80),
                        Verdict::Learning => Color32::from_rgb(60, 90, 160),
                        Verdict::TransientGrowth => Color32::from_rgb(220, 140, 20),
                        Verdict::Diverging | Verdict::Failed => Color32::from_rgb(170, 30, 30),
                    };
                    plot.line(
                        Line::new(format!("{:.3}, {:.3}", c.x, c.y), log_curve(c))
                            .color(colour.gamma_multiply(0.6))
                            .width(1.0),
                    );
                }
            });
    }

    fn scene(&self, o: &SweepOutcome, p: &SweepParams, _refused: bool) -> Scene {
        map_scene(o, p.metric)
    }

    fn legend(&self, o: &SweepOutcome) -> Vec<LegendRow> {
        vec![
            (
                format!(
                    "contour: reached {} in {} trials",
                    mm(o.params.threshold),
                    o.params.trials
                ),
                rgba(INK),
                false,
            ),
            (
                "failed (hatched): diverged, singular J".into(),
                rgba(FAILED),
                false,
            ),
            (
                "white dot: transient growth".into(),
                [0.85, 0.85, 0.85, 1.0],
                false,
            ),
            (
                "ring: the paper's setting".into(),
                [0.5, 0.5, 0.5, 1.0],
                false,
            ),
        ]
    }

    fn learn_at(
        &self,
        o: &SweepOutcome,
        p: &SweepParams,
        at: [f64; 2],
    ) -> Option<(Settings, usize)> {
        let (ix, iy) = cell_at(&o.params, at)?;
        o.cell(ix, iy)?;
        Some((o.settings_of(ix, iy), p.trials))
    }

    fn hovers(&self, o: &SweepOutcome, at: [f64; 2]) -> bool {
        cell_at(&o.params, at).is_some_and(|(ix, iy)| o.cell(ix, iy).is_some())
    }

    fn hover_ui(&self, ui: &mut egui::Ui, o: &SweepOutcome, at: [f64; 2]) {
        if let Some(c) = cell_at(&o.params, at).and_then(|(ix, iy)| o.cell(ix, iy)) {
            cell_ui(ui, o, c);
        }
    }

    fn overlay(
        &self,
        painter: &egui::Painter,
        to_screen: &dyn Fn([f64; 2]) -> Pos2,
        o: &SweepOutcome,
        params: &SweepParams,
    ) {
        let p = &o.params;
        let font = FontId::proportional(12.0);
        let ink = Color32::from_gray(30);
        for (f, v) in tick_values(&p.x) {
            painter.text(
                to_screen([f * W, -0.012]),
                Align2::CENTER_TOP,
                tick_label(v),
                font.clone(),
                ink,
            );
        }
        for (f, v) in tick_values(&p.y) {
            painter.text(
                to_screen([-0.012, f * H]),
                Align2::RIGHT_CENTER,
                tick_label(v),
                font.clone(),
                ink,
            );
        }
        painter.text(
            to_screen([0.5 * W, -0.035]),
            Align2::CENTER_TOP,
            format!("{} ({})", p.x.param.label(), p.x.scale.name()),
            FontId::proportional(14.0),
            ink,
        );
        // The y axis's title, upright along the axis.
        let galley = painter.layout_no_wrap(
            format!("{} ({})", p.y.param.label(), p.y.scale.name()),
            FontId::proportional(14.0),
            ink,
        );
        let corner = to_screen([-0.06, 0.5 * H]) - 0.5 * galley.size();
        painter.add(
            egui::epaint::TextShape::new(corner, galley, ink)
                .with_angle_and_anchor(-std::f32::consts::FRAC_PI_2, Align2::CENTER_CENTER),
        );
        // The colour bar's numbers and title.
        let metric = params.metric;
        let range = Range::of(o, metric);
        for t in range.ticks() {
            painter.text(
                to_screen([BAR_X + BAR_W + 0.009, range.fraction(t) * H]),
                Align2::LEFT_CENTER,
                tick_label(t),
                font.clone(),
                ink,
            );
        }
        painter.text(
            to_screen([BAR_X, H + 0.012]),
            Align2::LEFT_BOTTOM,
            metric.title(),
            font,
            ink,
        );
    }

    /// `kappa:1:100:log:12,phi:0.5:50:log:12,10,0.0001,final`: the axes, trials,
    /// threshold [m] and metric (the shard is the command line's business).
    fn params_link(&self, p: &SweepParams) -> Option<String> {
        let axis = |a: &Axis| a.spec().replacen('=', ":", 1);
        Some(format!(
            "{},{},{},{},{}",
            axis(&p.x),
            axis(&p.y),
            p.trials,
            p.threshold,
            p.metric.name()
        ))
    }

    fn params_from_link(&self, link: &str) -> Option<SweepParams> {
        let parts: Vec<&str> = link.split(',').collect();
        let [x, y, trials, threshold, metric] = parts.as_slice() else {
            return None;
        };
        let axis = |s: &str| super::grid::parse_axis(&s.replacen(':', "=", 1)).ok();
        let p = SweepParams {
            x: axis(x)?,
            y: axis(y)?,
            trials: trials.parse().ok()?,
            threshold: threshold.parse().ok()?,
            metric: metric.parse().ok()?,
            ..default_params()
        };
        p.validate().is_ok().then_some(p)
    }

    fn canvas_hint(&self) -> &'static str {
        "hover: a cell's numbers · click: learn with its gains · drag: pan · wheel: zoom · \
         double-click: fit"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::mode_view::{JobView, ModeRequest, ModeView};

    fn small() -> SweepParams {
        SweepParams {
            x: Axis::new(Param::Kappa, 5.0, 20.0, Scale::Log, 3),
            y: Axis::new(Param::Phi, 5.0, 20.0, Scale::Log, 2),
            trials: 2,
            ..default_params()
        }
    }

    /// The app's view of the small map, run to the end (inline).
    fn finished_view(s: &Settings) -> JobView<GainMap> {
        let mut v = JobView::new(&GainMap, s, false);
        v.params = small();
        v.update(s, 0.0, false);
        for _ in 0..20 {
            v.poll();
        }
        v
    }

    #[test]
    fn a_click_on_a_cell_asks_to_learn_with_its_gains() {
        let s = presets::paper();
        let mut v = finished_view(&s);
        let o = v.outcome().cloned().unwrap();
        assert!(o.is_complete());
        // Outside the map: nothing.
        assert!(!v.click([-0.1, 0.1]));
        assert_eq!(v.take_request(), None);
        v.click(cell_centre(&o.params, 2, 1));
        let Some(ModeRequest::Learn { settings, trials }) = v.take_request() else {
            panic!("no request");
        };
        assert_eq!(trials, 2);
        assert_eq!(settings.gains.stiffness, 20.0);
        assert_eq!(*settings, o.settings_of(2, 1));
        assert_eq!(v.take_request(), None, "taken once");
        // Hover: the cell's numbers.
        assert!(GainMap.hovers(&o, cell_centre(&o.params, 0, 0)));
        assert!(!GainMap.hovers(&o, [W + 0.01, 0.1]));
    }

    #[test]
    fn changing_the_metric_recolours_without_running_again() {
        let s = presets::paper();
        let mut v = finished_view(&s);
        let jobs = v.submitted();
        v.params.metric = Metric::VErr;
        v.update(&s, 1.0, false);
        assert_eq!(v.submitted(), jobs);
        let o = v.outcome().cloned().unwrap();
        let a = GainMap.scene(&o, &small(), false);
        let b = GainMap.scene(&o, &v.params, false);
        assert_ne!(a.polylines, b.polylines);
    }

    #[test]
    fn the_grid_goes_into_the_link_and_back() {
        let mut p = small();
        p.metric = Metric::TrialsTo;
        p.threshold = 2.5e-5;
        let link = GainMap.params_link(&p).unwrap();
        assert!(!link.contains(['&', '=', '#', '%', ' ']), "{link}");
        let back = GainMap.params_from_link(&link).unwrap();
        assert_eq!(back, p);
        assert_eq!(back.metric, Metric::TrialsTo);
        for bad in [
            "",
            "kappa:1:2:log:3",
            "kappa:2:1:log:3,phi:1:2:log:3,10,0.0001,final",
        ] {
            assert!(GainMap.params_from_link(bad).is_none(), "{bad}");
        }
        // Through the app's link: the fragment carries it, a view takes it.
        let s = presets::paper();
        let frag = crate::app::fragment(&s, "sweep", Some(&link));
        assert_eq!(
            crate::urlstate::mode_params(&frag).as_deref(),
            Some(link.as_str())
        );
        let (settings, notes) = crate::urlstate::from_fragment(&frag);
        assert_eq!(settings, s);
        assert!(notes.is_empty(), "{notes:?}");
        let mut v = JobView::new(&GainMap, &s, false);
        assert!(v.set_link_params(&link));
        assert_eq!(v.params, p);
        assert_eq!(v.link_params(), Some(link));
    }

    #[test]
    fn the_map_has_a_band_per_cell_the_bar_and_the_paper_ring() {
        let s = presets::paper();
        let o = super::super::sweep(&s, &small()).unwrap();
        let scene = map_scene(&o, Metric::Final);
        let bands = scene
            .polylines
            .iter()
            .filter(|l| l.width_m.is_some())
            .count();
        assert_eq!(bands, 6 + 64);
        // κ = 10 and Φ = 10 lie on this map.
        assert!(scene.markers.iter().any(|m| m.outline_width_px > 2.0));
        assert_eq!(
            cell_at(&o.params, cell_centre(&o.params, 1, 1)),
            Some((1, 1))
        );
        assert_eq!(tick_label(0.5), "0.5");
        assert_eq!(tick_label(100.0), "100");
        assert_eq!(tick_label(1e-5), "1e-5");
    }
}
