//! The app side of the gain map: the axes, counts, trials, threshold and metric; the map
//! on the canvas, drawn by our renderer (a band per cell, failed cells hatched, a dot
//! where the error grew before it fell, the threshold contour, the paper's setting as a
//! ring, a colour bar), its numbers over it; hovering a cell shows its numbers and its
//! error per trial, a click learns with its gains in Learning (α).

mod map;

use egui::{Color32, Pos2};
use egui_plot::{Line, PlotPoints};

use crate::app::job_mode_view::{JobModeView, LegendRow, TableCsv};
use crate::experiments::sweep::cell::{Cell, Verdict};
use crate::experiments::sweep::colour::{FAILED, INK};
use crate::experiments::sweep::grid::{Axis, MAX_COUNT, Param, Scale};
use crate::experiments::sweep::{
    Metric, Sweep, SweepOutcome, SweepParams, default_params, verdicts,
};
use crate::render::Scene;
use crate::sim::{Settings, task::presets};
use crate::ui::mm;
use crate::ui::modes::{grid, row};
use crate::ui::plot::{CaptionItem, Chart};
use crate::ui::{Param as UiParam, count_slider, param_slider};
use map::rgba;
pub use map::{cell_at, cell_centre, map_scene};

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
                        // The world's parameters are zero in the paper: a linear range
                        // from there.
                        (a.min, a.max, a.scale) = match p {
                            Param::Duration => (0.5 * v, 2.0 * v, Scale::Log),
                            Param::Dt => (0.5 * v, 10.0 * v, Scale::Log),
                            Param::MassError => (-0.5, 0.5, Scale::Linear),
                            Param::NoiseX => (0.0, 1e-3, Scale::Linear),
                            Param::NoiseXDot => (0.0, 0.02, Scale::Linear),
                            Param::Forget => (0.0, 0.2, Scale::Linear),
                            _ => (0.1 * v, 10.0 * v, Scale::Log),
                        };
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
                crate::ui::number_drag(&mut a.min)
                    .speed(speed)
                    .update_while_editing(false),
            )
            .changed();
        ui.label("to");
        changed |= ui
            .add(
                crate::ui::number_drag(&mut a.max)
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

/// The colour of a cell's learning curve by how it learnt: green reached the
/// threshold, blue still learning, orange transient growth, red diverging or failed.
fn verdict_colour(v: Verdict) -> Color32 {
    match v {
        Verdict::Reached => Color32::from_rgb(30, 140, 80),
        Verdict::Learning => Color32::from_rgb(60, 90, 160),
        Verdict::TransientGrowth => Color32::from_rgb(220, 140, 20),
        Verdict::Diverging | Verdict::Failed => Color32::from_rgb(170, 30, 30),
    }
}

/// A plot of RMS error [mm] (log) against trial k, with its legend.
fn error_plot(id: &str, caption: &[CaptionItem<'_>]) -> Chart<'static> {
    Chart::new(id, "trial k", "RMS error [mm]")
        .x_count()
        .y_log()
        .caption(caption)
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
        let grey = Color32::from_gray(90);
        let colour = verdict_colour(c.verdict());
        let caption = [(colour, "RMS error", false), (grey, "threshold", true)];
        error_plot("sweep_cell_curve", &caption)
            .with(|p| {
                p.width(260.0)
                    .height(120.0)
                    .allow_drag(false)
                    .allow_zoom(false)
                    .allow_scroll(false)
            })
            .show(ui, |plot| {
                plot.line(
                    Line::new("RMS error", log_curve(c))
                        .color(colour)
                        .width(2.0),
                );
                let t = (p.threshold * 1e3).log10();
                plot.line(
                    Line::new("threshold", vec![[1.0, t], [p.trials.max(2) as f64, t]])
                        .color(grey)
                        .style(egui_plot::LineStyle::dashed_dense()),
                );
            });
    }
    ui.weak("click: learn with these gains in Learning (α)");
}

/// The app side of the gain map (it keeps nothing between frames).
#[derive(Debug, Default)]
pub struct SweepView;

impl JobModeView for SweepView {
    type Mode = Sweep;
    const MODE: &'static Sweep = &Sweep;

    /// One row per cell (the CLI's `--csv`).
    fn table_csv(&self) -> Option<TableCsv<Self>> {
        Some(|_, o| {
            crate::experiments::sweep::doc::csv(&crate::experiments::sweep::doc::SweepDoc::new(o))
        })
    }

    fn initial_params(&self, _base: &Settings) -> SweepParams {
        let mut p = default_params();
        p.x.count = APP_COUNT;
        p.y.count = APP_COUNT;
        p
    }

    fn params_ui(
        &mut self,
        ui: &mut egui::Ui,
        p: &mut SweepParams,
        note: &mut Option<String>,
    ) -> bool {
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

    fn summary_ui(&mut self, ui: &mut egui::Ui, o: &SweepOutcome) {
        summary_ui(ui, o);
    }

    fn plots_ui(&mut self, ui: &mut egui::Ui, o: &SweepOutcome) {
        // Every finished cell's learning curve, coloured by how it learnt.
        let caption = [
            (
                verdict_colour(Verdict::Reached),
                "reached the threshold",
                false,
            ),
            (verdict_colour(Verdict::Learning), "still learning", false),
            (
                verdict_colour(Verdict::TransientGrowth),
                "transient growth",
                false,
            ),
            (
                verdict_colour(Verdict::Diverging),
                "diverging or failed",
                false,
            ),
        ];
        error_plot("sweep_curves", &caption).show(ui, |plot| {
            for c in o.cells.iter().flatten() {
                if c.rms_per_trial.is_empty() {
                    continue;
                }
                let colour = verdict_colour(c.verdict());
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

    fn hover_ui(&mut self, ui: &mut egui::Ui, o: &SweepOutcome, at: [f64; 2]) {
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
        map::overlay(painter, to_screen, o, params.metric);
    }

    /// See [`crate::experiments::sweep::link`].
    fn params_link(&self, p: &SweepParams) -> Option<String> {
        Some(crate::experiments::sweep::link::link(p))
    }

    fn params_from_link(&self, link: &str) -> Option<SweepParams> {
        crate::experiments::sweep::link::from_link(link)
    }

    fn timing(&self, o: &SweepOutcome) -> Option<[f64; 2]> {
        (o.done == o.total).then_some([o.seconds, o.compute_seconds])
    }

    fn canvas_hint(&self) -> &'static str {
        "hover: a cell's numbers · click: learn with its gains · drag: pan · wheel: zoom · \
         double-click: fit"
    }
}

#[cfg(test)]
mod tests;
