//! The app side of "Without reward": the learners and their settings, the table of
//! rollouts to 1 mm and 0.1 mm, the error against rollouts (log–log, the seeds'
//! interquartile range as a band, the model-based line, v_d fitted in the basis and the
//! basis optimum as dotted lines), and on the canvas every learner's endpoint path after
//! the same number of rollouts (a slider).

use egui::Color32;
use egui_plot::{HLine, Line, LineStyle, PlotPoints, Polygon, VLine};

use crate::app::job_mode_view::{JobModeView, LegendRow, TableCsv};
use crate::experiments::compare::{self, Compare, CompareOutcome, count, count_to};
use crate::figures::learner_colour;
use crate::palette::{FLOOR_COLOUR, OPTIMUM_COLOUR};
use crate::render::colour::TARGET;
use crate::render::{ArmPose, Marker, Polyline, Scene};
use crate::sim::Settings;
use crate::sim::paper::compare::{CompareSettings, Count, Learner, MAX_SEEDS, THRESHOLDS};
use crate::sim::paper::reward::{MAX_BASIS, MIN_BASIS, Schedule};
use crate::ui::plot::{CaptionItem, Chart};
use crate::ui::{Param, colour32, count_slider, mm, param_slider};
use crate::view::modes::{empty_scene, joints, path};
use crate::view::to_vec2;

const BUDGET: Param = Param {
    label: "budget",
    unit: " rollouts",
    slider: 20.0..=3000.0,
    accepted: 1.0..=10_000.0,
    logarithmic: true,
    hover: "Rollouts each learner may execute on the arm, per seed.",
};
const SEEDS: Param = Param {
    label: "seeds",
    unit: "",
    slider: 1.0..=16.0,
    accepted: 1.0..=MAX_SEEDS as f64,
    logarithmic: false,
    hover: "The curves are the median over the seeds, the bands their interquartile range.",
};
const BASIS: Param = Param {
    label: "B basis functions",
    unit: "",
    slider: MIN_BASIS as f64..=60.0,
    accepted: MIN_BASIS as f64..=MAX_BASIS as f64,
    logarithmic: false,
    hover: "Normalised Gaussians per task axis: the reward learners' feedforward is Σ w_b ψ_b(t).",
};
const K: Param = Param {
    label: "K rollouts per update",
    unit: "",
    slider: 2.0..=50.0,
    accepted: 2.0..=1000.0,
    logarithmic: false,
    hover: "Perturbed rollouts of each update of PI² and PI^BB (plus one of the new mean); \
            CMA-ES's population is Hansen's default, 4 + floor(3 ln n).",
};
const SIGMA0: Param = Param {
    label: "σ0 exploration",
    unit: " N",
    slider: 0.01..=10.0,
    accepted: 1e-6..=1e3,
    logarithmic: true,
    hover: "The initial spread of every basis weight's perturbation (CMA-ES's initial step size).",
};
const DECAY: Param = Param {
    label: "λ",
    unit: "",
    slider: 0.8..=1.0,
    accepted: 1e-3..=1.0,
    logarithmic: false,
    hover: "Decay: σ is multiplied by λ after each update. Adapt: the adapted σ stays above λ σ0.",
};
const FINAL: Param = Param {
    label: "σ at the last update",
    unit: " σ0",
    slider: 1e-3..=1.0,
    accepted: 1e-6..=1.0,
    logarithmic: true,
    hover: "Fitted to the budget: σ decays by the λ at which it reaches this fraction of σ0 at \
            the last update the budget allows.",
};

/// The basis fit's and the basis optimum's rows: (label, error, colour).
fn basis_lines(o: &CompareOutcome) -> Vec<(String, f64, [f32; 4])> {
    let r = &o.result;
    let b = r.settings.basis;
    [
        (
            format!("v_d fitted in the basis (B = {b})"),
            &r.basis_fit,
            FLOOR_COLOUR,
        ),
        (
            format!("the basis optimum (B = {b})"),
            &r.basis_optimum,
            OPTIMUM_COLOUR,
        ),
    ]
    .into_iter()
    .filter_map(|(label, line, c)| line.as_ref().map(|(f, _)| (label, *f, c)))
    .collect()
}

/// The app side of the comparison: what it keeps between frames.
#[derive(Debug, Default)]
pub struct CompareView {
    /// The rollouts after which the canvas shows each learner's path; 0: after the last.
    shown: usize,
}

impl CompareView {
    /// The rollouts shown on the canvas for an outcome.
    fn shown(&self, o: &CompareOutcome) -> usize {
        let budget = o.result.settings.budget;
        match self.shown {
            0 => budget,
            n => n.min(budget),
        }
    }
}

/// The learners' checkboxes; returns whether one changed.
fn learners_ui(ui: &mut egui::Ui, p: &mut CompareSettings) -> bool {
    let mut changed = false;
    ui.horizontal_wrapped(|ui| {
        for l in Learner::ALL {
            let mut on = p.learners.contains(&l);
            let name = match l {
                Learner::Ilc => "ILC",
                Learner::Cmaes => "CMA-ES",
                Learner::Pi2 => "PI²",
                Learner::Pibb => "PI^BB",
                Learner::Model => "model-based",
            };
            let r = ui
                .checkbox(
                    &mut on,
                    egui::RichText::new(name).color(colour32(learner_colour(l))),
                )
                .on_hover_text(l.label());
            // At least one learner stays.
            if r.changed() && (on || p.learners.len() > 1) {
                if on {
                    p.learners.push(l);
                    p.learners
                        .sort_by_key(|k| Learner::ALL.iter().position(|a| a == k));
                } else {
                    p.learners.retain(|k| *k != l);
                }
                changed = true;
            }
        }
    });
    changed
}

/// An error in mm, tiny ones (computed torque on its own model) in powers of ten.
fn error_text(metres: f64) -> String {
    if metres > 0.0 && metres < 1e-8 {
        format!("{:.1e} mm", metres * 1e3)
    } else {
        mm(metres)
    }
}

/// The table, the timing and the slider of the rollouts `view` shows.
fn summary(ui: &mut egui::Ui, o: &CompareOutcome, view: &mut CompareView) {
    let r = &o.result;
    let budget = r.settings.budget;
    egui::Grid::new("compare_table")
        .striped(true)
        .num_columns(5)
        .show(ui, |ui| {
            for h in ["learner", "to 1 mm", "to 0.1 mm", "final", "seeds"] {
                ui.strong(h);
            }
            ui.end_row();
            for l in &r.learners {
                ui.label(
                    egui::RichText::new(l.learner.label())
                        .color(colour32(learner_colour(l.learner))),
                );
                ui.label(count(l.rollouts_to[0], budget));
                ui.label(count_to(l, 1, budget));
                ui.label(error_text(l.final_rms));
                ui.label(l.seeds.to_string());
                ui.end_row();
                if let Some(f) = &l.failed {
                    ui.colored_label(crate::ui::ERROR, format!("stopped: {f}"));
                    ui.end_row();
                }
            }
            for (label, f, c) in basis_lines(o) {
                ui.label(egui::RichText::new(label).color(colour32(c)));
                ui.label("");
                ui.label("");
                ui.label(mm(f));
                ui.end_row();
            }
        });
    if let Some(e) = &r.basis_optimum_failed {
        ui.colored_label(crate::ui::ERROR, format!("the basis optimum: {e}"));
    }
    ui.weak("rollouts to a threshold: the first point of the median curve at or below it");
    if o.partial {
        ui.weak("still learning: the curves grow as rollouts finish");
    } else if o.seconds > 0.0 {
        ui.weak(format!(
            "{:.2} s ({:.2} s of it computing)",
            o.seconds, o.compute_seconds
        ));
    }
    ui.add_space(4.0);
    let mut n = view.shown(o);
    let r = ui.add(
        egui::Slider::new(&mut n, 1..=budget.max(1))
            .logarithmic(true)
            .text("paths after rollouts"),
    );
    if r.changed() {
        view.shown = if n >= budget { 0 } else { n };
    }
}

/// log10 of an error in mm (tiny errors at 1e-9 mm).
fn log_mm(v: f64) -> f64 {
    (v * 1e3).max(1e-9).log10()
}

/// The error against rollouts, with a mark at the `shown` rollouts.
fn plots(ui: &mut egui::Ui, o: &CompareOutcome, shown: usize) {
    let r = &o.result;
    let budget = r.settings.budget.max(2) as f64;
    let mut items: Vec<CaptionItem<'_>> = r
        .learners
        .iter()
        .map(|l| {
            (
                colour32(learner_colour(l.learner)),
                l.learner.label(),
                l.learner == Learner::Model,
            )
        })
        .collect();
    let lines = basis_lines(o);
    for (label, _, c) in &lines {
        items.push((colour32(*c), label.as_str(), true));
    }
    let grey = Color32::from_gray(150);
    Chart::new("compare_curves", "rollouts executed", "RMS endpoint error")
        .x_log_count()
        .y_log_mm()
        .caption(&items)
        .with(|p| {
            p.include_x(0.0)
                .include_x(budget.log10())
                .label_formatter(|pos| {
                    let (name, p) = crate::ui::plot::hovered(pos);
                    Some(format!(
                        "{name}\n{:.0} rollouts: {}",
                        10f64.powf(p.x),
                        error_text(10f64.powf(p.y) * 1e-3)
                    ))
                })
        })
        .show(ui, |p| {
            for (th, name) in THRESHOLDS.iter().zip(["1 mm", "0.1 mm"]) {
                p.hline(
                    HLine::new(name, log_mm(*th))
                        .color(grey)
                        .style(LineStyle::dashed_loose())
                        .width(0.8),
                );
            }
            for l in &r.learners {
                let c = colour32(learner_colour(l.learner));
                if l.learner == Learner::Model {
                    p.hline(
                        HLine::new(l.learner.label(), log_mm(l.final_rms))
                            .color(c)
                            .style(LineStyle::dashed_dense())
                            .width(1.6),
                    );
                    continue;
                }
                // The first mean sits at 1 when it is not counted (`--count perturbed`).
                let x = |n: usize| (n.max(1) as f64).log10();
                if l.seeds > 1 && l.curve.len() > 1 {
                    let band: Vec<[f64; 2]> = l
                        .curve
                        .iter()
                        .map(|q| [x(q.rollouts), log_mm(q.rms_q25)])
                        .chain(
                            l.curve
                                .iter()
                                .rev()
                                .map(|q| [x(q.rollouts), log_mm(q.rms_q75)]),
                        )
                        .collect();
                    p.polygon(
                        Polygon::new(format!("{} IQR", l.learner.label()), PlotPoints::from(band))
                            .fill_color(c.gamma_multiply(0.18))
                            .stroke(egui::Stroke::NONE),
                    );
                }
                let median: PlotPoints = l
                    .curve
                    .iter()
                    .map(|q| [x(q.rollouts), log_mm(q.rms_median)])
                    .collect();
                p.line(Line::new(l.learner.label(), median).color(c).width(2.0));
            }
            for (label, f, c) in &lines {
                p.hline(
                    HLine::new(label.as_str(), log_mm(*f))
                        .color(colour32(*c))
                        .style(LineStyle::dotted_dense())
                        .width(1.4),
                );
            }
            p.vline(VLine::new("", (shown as f64).log10()).color(Color32::from_gray(120)));
        });
}

/// The canvas: the target, the floor's path, every learner's path after `shown` rollouts
/// and the arm at q(0).
pub fn compare_scene(o: &CompareOutcome, shown: usize) -> Scene {
    let mut scene = empty_scene();
    let r = &o.result;
    scene
        .polylines
        .push(Polyline::new(path(&r.target), TARGET, 1.4).dashed(7.0, 4.0));
    for (line, colour) in [
        (&r.basis_fit, FLOOR_COLOUR),
        (&r.basis_optimum, OPTIMUM_COLOUR),
    ] {
        if let Some((_, x)) = line {
            let mut c = colour;
            c[3] = 0.6;
            scene
                .polylines
                .push(Polyline::new(path(x), c, 1.2).dashed(3.0, 3.0));
        }
    }
    scene
        .arms
        .push(ArmPose::new(joints(&o.arm, &o.q0)).ghost(0.3));
    for l in &r.learners {
        if let Some(p) = l.path_at(shown) {
            let c = learner_colour(l.learner);
            let width = if l.learner == Learner::Ilc { 2.4 } else { 1.6 };
            scene.polylines.push(Polyline::new(path(&p.x), c, width));
            if let Some(end) = p.x.last() {
                scene.markers.push(Marker::disc(to_vec2(*end), 3.0, c));
            }
        }
    }
    scene
}

impl JobModeView for CompareView {
    type Mode = Compare;
    const MODE: &'static Compare = &Compare;

    fn table_csv(&self) -> Option<TableCsv<Self>> {
        Some(|_, o| o.csv())
    }

    /// Two seeds and 60 rollouts: the test build is unoptimised.
    fn snapshot_params(&self, base: &Settings) -> CompareSettings {
        CompareSettings {
            budget: 60,
            seeds: 2,
            ..self.initial_params(base)
        }
    }

    fn shows_reality(&self) -> bool {
        true
    }

    fn timing(&self, o: &CompareOutcome) -> Option<[f64; 2]> {
        (!o.partial).then_some([o.seconds, o.compute_seconds])
    }

    fn params_ui(
        &mut self,
        ui: &mut egui::Ui,
        p: &mut CompareSettings,
        note: &mut Option<String>,
    ) -> bool {
        let mut changed = learners_ui(ui, p);
        changed |= count_slider(ui, &BUDGET, &mut p.budget, note);
        changed |= count_slider(ui, &SEEDS, &mut p.seeds, note);
        ui.label("CMA-ES, PI² and PI^BB");
        changed |= count_slider(ui, &BASIS, &mut p.basis, note);
        changed |= count_slider(ui, &K, &mut p.search.rollouts_per_update, note);
        changed |= param_slider(ui, &SIGMA0, &mut p.search.sigma0, note);
        // 0: decays as fitted to the budget, 1: decays by λ, 2: adapts.
        let (mut kind, mut value) = match p.search.schedule {
            Schedule::Fitted { fraction } => (0, fraction),
            Schedule::Decay(l) => (1, l),
            Schedule::Adapt { floor } => (2, floor),
        };
        let mut schedule_changed = false;
        ui.horizontal_wrapped(|ui| {
            ui.label("PI², PI^BB exploration");
            for (k, name) in [(0, "fits the budget"), (1, "decays by λ"), (2, "adapts")] {
                if ui.radio_value(&mut kind, k, name).changed() {
                    schedule_changed = true;
                    value = match k {
                        0 => crate::sim::paper::reward::DEFAULT_FINAL_FRACTION,
                        1 => 0.98,
                        _ => compare::cli::DEFAULT_ADAPT_FLOOR,
                    };
                }
            }
        });
        let slider = if kind == 0 { &FINAL } else { &DECAY };
        schedule_changed |= param_slider(ui, slider, &mut value, note);
        if schedule_changed {
            p.search.schedule = match kind {
                0 => Schedule::Fitted { fraction: value },
                1 => Schedule::Decay(value),
                _ => Schedule::Adapt { floor: value },
            };
            changed = true;
        }
        let mut perturbed = p.count == Count::Perturbed;
        if ui
            .checkbox(&mut perturbed, "count the perturbed rollouts only")
            .on_hover_text(
                "As PI² papers count: the mean policy's evaluations are executed but not \
                 counted (ILC's trials all count).",
            )
            .changed()
        {
            p.count = if perturbed {
                Count::Perturbed
            } else {
                Count::All
            };
            changed = true;
        }
        changed |= ui
            .checkbox(&mut p.basis_optimum, "the basis optimum")
            .on_hover_text(
                "The weights minimising the closed-loop error, by Gauss–Newton on rollouts \
                 (not counted): what no learner of the basis beats near it.",
            )
            .changed();
        // A budget smaller than one update of the reward learners: the smallest that is.
        let least = p.least_budget();
        if p.learners.iter().any(|l| l.searches()) && p.budget < least {
            p.budget = least;
            *note = Some(format!(
                "budget raised to {least}: one update of the reward learners is K + 2 rollouts (CMA-ES λ + 2)"
            ));
        }
        changed
    }

    fn summary_ui(&mut self, ui: &mut egui::Ui, o: &CompareOutcome) {
        summary(ui, o, self);
    }

    fn plots_ui(&mut self, ui: &mut egui::Ui, o: &CompareOutcome) {
        plots(ui, o, self.shown(o));
    }

    fn scene(&self, o: &CompareOutcome, _p: &CompareSettings, _refused: bool) -> Scene {
        compare_scene(o, self.shown(o))
    }

    fn legend(&self, o: &CompareOutcome) -> Vec<LegendRow> {
        let n = self.shown(o);
        let mut rows: Vec<LegendRow> = o
            .result
            .learners
            .iter()
            .map(|l| {
                let at = if l.learner == Learner::Model {
                    "no trials".to_string()
                } else {
                    format!("after {n} rollouts")
                };
                (
                    format!("{}, {at}", l.learner.label()),
                    learner_colour(l.learner),
                    false,
                )
            })
            .collect();
        rows.push(("target x_d".into(), TARGET, true));
        for (label, _, c) in basis_lines(o) {
            rows.push((label, c, true));
        }
        rows
    }

    fn params_link(&self, p: &CompareSettings) -> Option<String> {
        Some(compare::link(p))
    }

    fn params_from_link(&self, link: &str) -> Option<CompareSettings> {
        compare::from_link(link)
    }
}
