//! The app side of handwriting: the surface and the gains in the panel, the numbers of the
//! last trial, the plots (`plots`: f_k against f_d, σ_k against σ_d, the per-trial errors
//! on a log scale with the (1 − ψ)^k line, P_t v_k against v_d, q_k against q_d) and the
//! canvas.
//!
//! The canvas shows two views side by side: on the left the **3-D canvas** ([`space`]:
//! our depth pass, an orbit camera, the arm at 0 and T, the surface, the ink, the
//! pressing force), on the right the **unrolled paper** (2-D renderer): the target and
//! the ink mapped back through the surface's chart (u to the writer's right, v away from
//! the writer). The ink is coloured per trial, its width follows the pressing force and
//! it has gaps where f < 0 (the pen would lift).

mod plots;
pub mod space;

use glam::Vec2;

use crate::app::job_mode_view::{JobModeView, LegendRow, TableCsv};
use crate::experiments::handwriting::{
    Handwriting, HandwritingOutcome, HandwritingParams, with_surface,
};
use crate::render::colour::TARGET;
use crate::render::{Marker, Polyline, Scene};
use crate::sim::task::handwriting::{LearningGain3, PressingForce};
use crate::sim::tools::surface::SURFACE_NAMES;
use crate::ui::modes::{compensation_row, grid, row, trial_steps};
use crate::ui::{Param, param_slider};
use crate::view::modes::{case_colour, empty_scene};

const STIFFNESS: Param = Param {
    label: "κ stiffness",
    unit: " N/m",
    slider: 1.0..=100.0,
    accepted: 1e-3..=1e5,
    logarithmic: true,
    hover: "κ of the task-space PD of eq. (76).",
};
const DAMPING: Param = Param {
    label: "ζ damping",
    unit: "",
    slider: 0.5..=4.0,
    accepted: 1e-3..=1e3,
    logarithmic: false,
    hover: "ζ of eq. (76): the damping ζ√κ (the paper: in [0.5, 2]).",
};
const PHI: Param = Param {
    label: "Φ learning gain",
    unit: " N·s/m",
    slider: 0.0..=30.0,
    accepted: 0.0..=1e4,
    logarithmic: false,
    hover: "Φ of eq. (77), a multiple of the 3 × 3 identity: v_{k+1} = v_k − Φ (dΔx/dt)_k.",
};
const PSI: Param = Param {
    label: "ψ force gain",
    unit: "",
    slider: 0.05..=0.95,
    accepted: 0.001..=0.999,
    logarithmic: false,
    hover: "ψ of eq. (77), in (0, 1): σ_{k+1} = σ_k + ψ (f_d − f_k).",
};
const FORCE: Param = Param {
    label: "f_d pressing force",
    unit: " N",
    slider: 0.1..=5.0,
    accepted: 0.001..=100.0,
    logarithmic: false,
    hover: "The desired pressing force f_d (constant).",
};
const TRIALS: Param = Param {
    label: "trials",
    unit: "",
    slider: 1.0..=40.0,
    accepted: 1.0..=500.0,
    logarithmic: false,
    hover: "How many trials to learn.",
};

/// The surface of the current settings, by its built-in name (if it is one).
fn surface_name(p: &HandwritingParams) -> &'static str {
    SURFACE_NAMES
        .iter()
        .copied()
        .find(|n| {
            crate::sim::tools::surface::SurfaceSpec::named(n).as_ref() == Some(&p.settings.surface)
        })
        .unwrap_or("custom")
}

fn params_panel(ui: &mut egui::Ui, p: &mut HandwritingParams, note: &mut Option<String>) -> bool {
    let mut changed = false;
    let current = surface_name(p);
    ui.horizontal(|ui| {
        ui.label("surface");
        for name in SURFACE_NAMES {
            if ui.selectable_label(current == name, name).clicked() && current != name {
                changed |= with_surface(&mut p.settings, name).is_ok();
            }
        }
    });
    let g = &mut p.settings.gains;
    changed |= param_slider(ui, &STIFFNESS, &mut g.stiffness, note);
    changed |= param_slider(ui, &DAMPING, &mut g.damping_ratio, note);
    let mut phi = match g.learning_gain {
        LearningGain3::Scalar(s) => s,
        LearningGain3::Matrix(m) => (m[0][0] + m[1][1] + m[2][2]) / 3.0,
    };
    if param_slider(ui, &PHI, &mut phi, note) {
        g.learning_gain = LearningGain3::Scalar(phi);
        changed = true;
    }
    changed |= param_slider(ui, &PSI, &mut g.force_gain, note);
    let mut f = match &p.settings.task.pressing_force {
        PressingForce::Constant(f) => *f,
        PressingForce::Profile { values, .. } => values.first().copied().unwrap_or(1.0),
    };
    if param_slider(ui, &FORCE, &mut f, note) {
        p.settings.task.pressing_force = PressingForce::Constant(f);
        changed = true;
    }
    let mut trials = p.trials as f64;
    if param_slider(ui, &TRIALS, &mut trials, note) {
        p.trials = trials.round().clamp(1.0, 500.0) as usize;
        changed = true;
    }
    changed |= trial_steps(ui, &mut p.trials, *TRIALS.accepted.end() as usize);
    changed |= compensation_row(ui, &mut p.settings.gravity.compensation);
    changed
}

fn summary(ui: &mut egui::Ui, o: &HandwritingOutcome) {
    let id = &o.run.ideal;
    grid(ui, "handwriting_summary", |ui| {
        row(
            ui,
            "ideal σ_d",
            format!("{:.3} … {:.3} N", id.sigma_d_range[0], id.sigma_d_range[1]),
        );
        if let Some(m) = o.run.trials.last().map(|t| t.metrics) {
            row(ui, "trial", m.trial.to_string());
            row(
                ui,
                "RMS tangential error",
                format!("{:.4} mm", m.rms_tangential_err * 1e3),
            );
            row(ui, "max |f − f_d|", format!("{:.4} N", m.max_force_err));
            row(
                ui,
                "min f (lift)",
                format!("{:.3} N ({:.1} %)", m.min_force, m.lift_fraction * 100.0),
            );
            row(ui, "max |φ|", format!("{:.2e} m", m.max_phi));
            row(ui, "|P_t v − v_d| RMS", format!("{:.4} N", m.rms_v_err));
        }
        if let Some(e) = &o.error {
            row(ui, "stopped", e.clone());
        }
    });
}

fn v2(p: [f64; 2]) -> Vec2 {
    Vec2::new(p[0] as f32, p[1] as f32)
}

/// Ink as polylines of chunks of 40 samples, each as wide as its mean force; none where
/// f < 0.
fn ink(
    scene: &mut Scene,
    pts: &[Vec2],
    force: &[f64],
    f_ref: f64,
    colour: crate::render::colour::Rgba,
) {
    let chunk = 40;
    let mut i = 0;
    while i + 1 < pts.len() {
        let end = (i + chunk).min(pts.len() - 1);
        let f: f64 = force[i..=end].iter().sum::<f64>() / (end - i + 1) as f64;
        if force[i..=end].iter().all(|f| *f >= 0.0) {
            let w = (0.6 + 1.8 * (f / f_ref)).clamp(0.5, 5.0) as f32;
            scene
                .polylines
                .push(Polyline::new(pts[i..=end].to_vec(), colour, w));
        }
        i = end;
    }
}

/// The unrolled paper: the target and the ink of every trial mapped back through the
/// surface's chart (u to the writer's right, v away from the writer), in metres.
/// Only the first `shown` trials are drawn (all when larger).
pub fn paper_scene(o: &HandwritingOutcome, shown: usize) -> Scene {
    let mut scene = empty_scene();
    let run = &o.run;
    let task = &run.task;
    let surf = &task.surface;
    let f_ref = space::force_scale(task);
    let k = run.trials.len();
    let unrolled = |x: &nalgebra::Vector3<f64>| v2(surf.unchart(x));
    let target: Vec<Vec2> = (0..=task.steps)
        .map(|i| unrolled(&task.target[2 * i].x))
        .collect();
    scene
        .polylines
        .push(Polyline::new(target.clone(), TARGET, 1.2).dashed(5.0, 4.0));
    for (j, tr) in run.trials.iter().take(shown).enumerate() {
        let pts: Vec<Vec2> =
            tr.x.iter()
                .map(|x| unrolled(&nalgebra::Vector3::from(*x)))
                .collect();
        ink(&mut scene, &pts, &tr.force, f_ref, case_colour(j, k));
    }
    if let Some(p) = target.first() {
        scene.markers.push(Marker::disc(*p, 3.5, TARGET));
    }
    scene
}

/// The app side of handwriting: what it keeps between frames.
#[derive(Debug, Default)]
pub struct HandwritingView {
    /// The 3-D canvas's camera and the scene built for it.
    orbit: space::Orbit,
    /// The 3-D view is above the paper (a tall canvas) rather than beside it.
    stacked: bool,
}

impl JobModeView for HandwritingView {
    type Mode = Handwriting;
    const MODE: &'static Handwriting = &Handwriting;

    fn params_ui(
        &mut self,
        ui: &mut egui::Ui,
        p: &mut HandwritingParams,
        note: &mut Option<String>,
    ) -> bool {
        params_panel(ui, p, note)
    }

    fn compact_ui(
        &mut self,
        ui: &mut egui::Ui,
        p: &mut HandwritingParams,
        _note: &mut Option<String>,
    ) -> bool {
        trial_steps(ui, &mut p.trials, *TRIALS.accepted.end() as usize)
    }

    fn summary_ui(&mut self, ui: &mut egui::Ui, o: &HandwritingOutcome) {
        summary(ui, o);
    }

    fn plots_ui(&mut self, ui: &mut egui::Ui, o: &HandwritingOutcome) {
        plots::plots(ui, o);
    }

    fn scene(&self, o: &HandwritingOutcome, _p: &HandwritingParams, _refused: bool) -> Scene {
        paper_scene(o, usize::MAX)
    }

    fn table_csv(&self) -> Option<TableCsv<Self>> {
        Some(|_, o| crate::experiments::handwriting::csv::metrics(&o.run))
    }

    fn own_canvas(
        &mut self,
        ui: &mut egui::Ui,
        rect: egui::Rect,
        o: &std::sync::Arc<HandwritingOutcome>,
        _p: &HandwritingParams,
    ) -> (
        egui::Rect,
        Option<std::sync::Arc<crate::render::space::SpaceScene>>,
    ) {
        let (space_rect, plane, stacked) = crate::ui::layout::split_canvas(ui, rect);
        self.stacked = stacked;
        let drawn = space::canvas(&mut self.orbit, ui, space_rect, o, usize::MAX);
        (plane, Some(drawn))
    }

    fn legend(&self, o: &HandwritingOutcome) -> Vec<LegendRow> {
        let k = o.run.trials.len();
        let mut rows = vec![
            (
                if self.stacked {
                    "top: in 3-D, the arm at 0 (pale) and T · below: the unrolled paper"
                } else {
                    "left: in 3-D, the arm at 0 (pale) and T · right: the unrolled paper"
                }
                .into(),
                [0.35, 0.35, 0.38, 0.8],
                false,
            ),
            ("target x_d (dashed)".into(), TARGET, true),
        ];
        if k > 0 {
            rows.push((
                "ink of trial 1 (width ~ f, gaps: f < 0)".into(),
                case_colour(0, k),
                false,
            ));
            rows.push((format!("ink of trial {k}"), case_colour(k - 1, k), false));
        }
        rows
    }

    fn canvas_hint(&self) -> &'static str {
        "3-D: drag orbits, right- or shift-drag pans, wheel zooms, double-click resets · paper: drag pans, wheel zooms"
    }
}
