//! The app side of the variability experiment: the perturbation and the cases, the
//! spreads, σ_q(t) against σ_x(t), and the canvas: every case's endpoint path and final
//! posture over the faint initial postures.

use egui_plot::{Line, LineStyle};

use crate::app::job_mode_view::{JobModeView, LegendRow, TableCsv};
use crate::experiments::variability::{Variability, VariabilityOutcome};
use crate::render::{Marker, Polyline, Scene};
use crate::sim::Settings;
use crate::sim::paper::variability::{MAX_CASES, MAX_SPREAD_DEG, PerturbMode, VariabilitySettings};
use crate::ui::mm;
use crate::ui::modes::{grid, row};
use crate::ui::plot::series;
use crate::ui::plot::{Chart, INK, side_by_side};
use crate::ui::{Param, colour32, count_slider, param_slider};
use crate::view::modes::{
    GEODESIC_PATH, REACH_PATH, case_colour, empty_scene, fixed, joints, path, tinted,
};
use crate::view::to_vec2;

/// The app's default perturbation of q(0) in the variability mode [deg]: larger than the
/// command line's, so that the different final postures can be told apart on the canvas.
pub const APP_SPREAD_DEG: f64 = 10.0;

const CASES: Param = Param {
    label: "N cases",
    unit: "",
    slider: 2.0..=32.0,
    accepted: 2.0..=MAX_CASES as f64,
    logarithmic: false,
    hover: "Number of perturbed initial postures, each learnt on its own.",
};
const SPREAD: Param = Param {
    label: "spread",
    unit: "°",
    slider: 0.1..=MAX_SPREAD_DEG,
    accepted: 1e-3..=MAX_SPREAD_DEG,
    logarithmic: true,
    hover: "Size |δq| of each perturbation of q(0).",
};
const TRIALS: Param = Param {
    label: "trial k",
    unit: "",
    slider: 1.0..=40.0,
    accepted: 1.0..=10_000.0,
    logarithmic: false,
    hover: "The trial whose joint and endpoint paths are compared.",
};

fn variability_summary(ui: &mut egui::Ui, v: &VariabilityOutcome) {
    let r = &v.result;
    let k = r.settings.trials;
    grid(ui, "variability_summary", |ui| {
        row(
            ui,
            "joint spread σ_q (RMS)",
            format!("{:.5} rad", r.trial.joint),
        );
        row(ui, "endpoint spread σ_x (RMS)", mm(r.trial.endpoint));
        row(
            ui,
            "joint motion q − q(0)",
            format!("{:.5} rad", r.trial.joint_motion),
        );
        row(ui, "endpoint path x − x(0)", mm(r.trial.endpoint_path));
        row(
            ui,
            "joints seen at the endpoint",
            mm(r.trial.joint_at_endpoint),
        );
        row(
            ui,
            "UCM along / across ker J",
            format!(
                "{:.5} / {:.5} rad",
                r.trial.ucm_parallel, r.trial.ucm_orthogonal
            ),
        );
        row(
            ui,
            &format!("tracking error, trial {k}"),
            mm(r.tracking_error),
        );
        row(
            ui,
            "ideal q_d: σ_q / σ_x path",
            format!("{:.5} rad / {}", r.ideal.joint, mm(r.ideal.endpoint_path)),
        );
    });
}

fn variability(ui: &mut egui::Ui, v: &VariabilityOutcome) {
    let r = &v.result;
    let k = r.settings.trials;
    let n = r.trial_series.joint_motion.len();
    let t: Vec<f64> = (0..n).map(|i| i as f64 * v.dt).collect();
    side_by_side(ui, 2, |ui, i| {
        if i == 0 {
            let m = r.ideal_series.joint_motion.len().min(n);
            let name = format!("joints q − q(0), trial {k}");
            let caption = [
                (colour32(REACH_PATH), name.as_str(), false),
                (INK, "ideal q_d − q_d(0)", true),
            ];
            let chart = Chart::new("variability_joint", "t [s]", "σ_q [deg]").caption(&caption);
            chart.show(ui, |p| {
                p.line(
                    Line::new(
                        format!("joints q − q(0), trial {k}"),
                        series(p, &t, n, |i| r.trial_series.joint_motion[i].to_degrees()),
                    )
                    .color(colour32(REACH_PATH))
                    .width(2.0),
                );
                p.line(
                    Line::new(
                        "ideal q_d − q_d(0)",
                        series(p, &t, m, |i| r.ideal_series.joint_motion[i].to_degrees()),
                    )
                    .color(INK)
                    .style(LineStyle::dashed_dense())
                    .width(1.4),
                );
            });
        } else {
            let name = format!("endpoint x − x(0), trial {k}");
            let caption = [
                (colour32(GEODESIC_PATH), name.as_str(), false),
                (
                    colour32(REACH_PATH),
                    "joint motion seen at the endpoint, σ_max(J) σ_q",
                    true,
                ),
            ];
            Chart::new("variability_endpoint", "t [s]", "σ_x [mm]")
                .caption(&caption)
                .with(|p| p.include_y(0.0))
                .show(ui, |p| {
                    p.line(
                        Line::new(
                            format!("endpoint x − x(0), trial {k}"),
                            series(p, &t, n, |i| r.trial_series.endpoint_path[i] * 1e3),
                        )
                        .color(colour32(GEODESIC_PATH))
                        .width(2.0),
                    );
                    p.line(
                        Line::new(
                            "joint motion seen at the endpoint, σ_max(J) σ_q",
                            series(p, &t, n, |i| r.trial_series.motion_at_endpoint[i] * 1e3),
                        )
                        .color(colour32(REACH_PATH))
                        .style(LineStyle::dashed_dense())
                        .width(1.4),
                    );
                });
        }
    });
}

/// Variability: each case's endpoint path (one colour per case) and final posture (links
/// in the case's colour, translucent), the initial postures as faint ghosts.
pub fn variability_scene(v: &VariabilityOutcome) -> Scene {
    let mut scene = empty_scene();
    let n = v.endpoint_paths.len();
    for q in &v.result.initial_postures {
        scene.arms.push(tinted(
            joints(&v.arm, &fixed(q)),
            [0.6, 0.6, 0.62, 1.0],
            0.18,
        ));
    }
    for (i, case) in v.result.trial_q.iter().enumerate() {
        if let Some(q) = case.last() {
            scene
                .arms
                .push(tinted(joints(&v.arm, &fixed(q)), case_colour(i, n), 0.45));
        }
    }
    for (i, p) in v.endpoint_paths.iter().enumerate() {
        scene
            .polylines
            .push(Polyline::new(path(p), case_colour(i, n), 1.8));
    }
    for (i, p) in v.endpoint_paths.iter().enumerate() {
        if let Some(end) = p.last() {
            scene
                .markers
                .push(Marker::disc(to_vec2(*end), 3.0, case_colour(i, n)));
        }
    }
    scene
}

/// The app side of variability (it keeps nothing between frames).
#[derive(Debug, Default)]
pub struct VariabilityView;

impl JobModeView for VariabilityView {
    type Mode = Variability;
    const MODE: &'static Variability = &Variability;

    fn table_csv(&self) -> Option<TableCsv<Self>> {
        Some(|_, o| o.cases_csv())
    }

    /// Moves of [`APP_SPREAD_DEG`] along N_P (every case at the same start point), where
    /// the picture is clearest.
    fn initial_params(&self, _base: &Settings) -> VariabilitySettings {
        VariabilitySettings {
            mode: PerturbMode::Null,
            spread_deg: APP_SPREAD_DEG,
            ..VariabilitySettings::default()
        }
    }

    fn params_ui(
        &mut self,
        ui: &mut egui::Ui,
        v: &mut VariabilitySettings,
        note: &mut Option<String>,
    ) -> bool {
        let mut changed = false;
        ui.horizontal(|ui| {
            ui.label("perturbation");
            changed |= ui
                .radio_value(&mut v.mode, PerturbMode::Null, "along N_P (same endpoint)")
                .changed();
            changed |= ui
                .radio_value(&mut v.mode, PerturbMode::Dq, "random δq")
                .changed();
        });
        changed |= param_slider(ui, &SPREAD, &mut v.spread_deg, note);
        changed |= count_slider(ui, &CASES, &mut v.cases, note);
        changed |= count_slider(ui, &TRIALS, &mut v.trials, note);
        ui.horizontal(|ui| {
            ui.label("seed");
            changed |= ui
                .add(egui::DragValue::new(&mut v.seed).update_while_editing(false))
                .changed();
        });
        changed
    }

    /// New random cases: the next seed.
    fn compact_ui(
        &mut self,
        ui: &mut egui::Ui,
        v: &mut VariabilitySettings,
        _note: &mut Option<String>,
    ) -> bool {
        let b = ui
            .button("New cases")
            .on_hover_text("Draw other perturbations (the next seed)");
        crate::ui::probe::record(ui.ctx(), crate::ui::probe::MAIN_ACTION, b.rect);
        if b.clicked() {
            v.seed = v.seed.wrapping_add(1);
        }
        ui.label(format!("seed {}", v.seed));
        b.clicked()
    }

    fn summary_ui(&mut self, ui: &mut egui::Ui, o: &VariabilityOutcome) {
        variability_summary(ui, o);
    }

    fn plots_ui(&mut self, ui: &mut egui::Ui, o: &VariabilityOutcome) {
        variability(ui, o);
    }

    fn scene(&self, o: &VariabilityOutcome, _p: &VariabilitySettings, _refused: bool) -> Scene {
        variability_scene(o)
    }

    fn legend(&self, v: &VariabilityOutcome) -> Vec<LegendRow> {
        let n = v.endpoint_paths.len();
        vec![
            (
                format!("{n} cases: endpoint paths and final postures"),
                case_colour(n / 2, n),
                false,
            ),
            (
                "initial postures (faint)".into(),
                [0.6, 0.6, 0.62, 1.0],
                false,
            ),
        ]
    }
}
