//! The mode picker and the panels of the other experiments: their parameters (validated
//! like every slider, see [`super::Param`]) and their summary numbers.

use egui::RichText;

use crate::app::experiments::{
    ContrastOutcome, GeodesicOutcome, Mode, ModeSettings, NullSpaceChoice, Outcome, ReachOutcome,
    VariabilityOutcome, straightness,
};
use crate::sim::variability::{MAX_CASES, MAX_SPREAD_DEG, PerturbMode};

use super::status::mm;
use super::{ERROR, Param, count_slider, fmt_num, param_slider, show_note};

/// The row of mode buttons; returns the mode picked this frame, if it changed.
pub fn picker(ui: &mut egui::Ui, mode: &mut Mode) -> bool {
    let before = *mode;
    ui.horizontal(|ui| {
        ui.label(RichText::new("Experiment:").strong());
        for m in Mode::ALL {
            ui.selectable_value(mode, m, m.label())
                .on_hover_text(m.blurb());
        }
    });
    *mode != before
}

/// View state of the mode panels.
#[derive(Debug, Default)]
pub struct ModesUi {
    pub note: Option<String>,
}

const TARGET_X: Param = Param {
    label: "target x",
    unit: " m",
    slider: -0.6..=0.6,
    accepted: -10.0..=10.0,
    logarithmic: false,
    hover: "x_d, the point to reach (or click the canvas). It must lie inside the arm's reach.",
};
const TARGET_Y: Param = Param {
    label: "target y",
    unit: " m",
    slider: -0.6..=0.6,
    accepted: -10.0..=10.0,
    logarithmic: false,
    hover: "x_d, the point to reach (or click the canvas). It must lie inside the arm's reach.",
};
const REACH_STIFFNESS: Param = Param {
    label: "κ spring",
    unit: " N/m",
    slider: 0.5..=200.0,
    accepted: 1e-3..=1e5,
    logarithmic: true,
    hover: "Stiffness κ of the virtual spring of eq. (13). Paper: 10 N/m.",
};
const REACH_DAMPING: Param = Param {
    label: "ζ damper",
    unit: "",
    slider: 0.05..=10.0,
    accepted: 0.0..=1e3,
    logarithmic: true,
    hover: "The virtual damper ζ√κ of eq. (13).",
};
const REACH_JOINT_DAMPING: Param = Param {
    label: "ζ0 joint damping",
    unit: "",
    slider: 0.0..=5.0,
    accepted: 0.0..=1e3,
    logarithmic: false,
    hover: "C0 = ζ0 diag(c), eq. (14). Paper: 0.5.",
};
const REACH_DURATION: Param = Param {
    label: "T duration",
    unit: " s",
    slider: 0.5..=10.0,
    accepted: 0.05..=60.0,
    logarithmic: false,
    hover: "Simulated time.",
};
const REACH_RISE: Param = Param {
    label: "τ spring onset",
    unit: " s",
    slider: 0.0..=2.0,
    accepted: 0.0..=60.0,
    logarithmic: false,
    hover: "κ rises smoothly over τ (not in the paper; 0 is eq. (13) as written). Must not exceed T.",
};
const GEODESIC_STEPS: Param = Param {
    label: "RK4 steps",
    unit: "",
    slider: 20.0..=5000.0,
    accepted: 10.0..=100_000.0,
    logarithmic: true,
    hover: "Integration steps along the geodesic.",
};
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
const CENTRE_GAIN: Param = Param {
    label: "k centring gain",
    unit: " 1/s",
    slider: 0.0..=50.0,
    accepted: 0.0..=1e4,
    logarithmic: false,
    hover: "ν = k (q(0) − q): the gradient of a joint-centring index.",
};
const BANDWIDTH: Param = Param {
    label: "ω bandwidth",
    unit: " rad/s",
    slider: 1.0..=400.0,
    accepted: 1e-3..=1e5,
    logarithmic: true,
    hover: "Computed torque K_p = ω², K_d = 2ω. ω·dt must stay at most 0.5.",
};

/// A slider for a whole number (shown and validated as a [`Param`]).
fn reach_params(ui: &mut egui::Ui, ms: &mut ModeSettings, note: &mut Option<String>) -> bool {
    let r = &mut ms.reach;
    let mut changed = false;
    changed |= param_slider(ui, &TARGET_X, &mut r.target[0], note);
    changed |= param_slider(ui, &TARGET_Y, &mut r.target[1], note);
    changed |= param_slider(ui, &REACH_STIFFNESS, &mut r.stiffness, note);
    changed |= param_slider(ui, &REACH_DAMPING, &mut r.damping_ratio, note);
    changed |= param_slider(ui, &REACH_JOINT_DAMPING, &mut r.joint_damping_scale, note);
    changed |= param_slider(ui, &REACH_DURATION, &mut r.duration, note);
    changed |= param_slider(ui, &REACH_RISE, &mut r.stiffness_rise, note);
    ui.horizontal(|ui| {
        if ui
            .small_button("eq. (13) as written")
            .on_hover_text("κ = 10 N/m, ζ = 1, τ = 0: the full spring from t = 0")
            .clicked()
        {
            r.stiffness = 10.0;
            r.damping_ratio = crate::sim::reach::DEFAULT_DAMPING_RATIO;
            r.stiffness_rise = 0.0;
            changed = true;
        }
        if ui
            .small_button("smooth onset")
            .on_hover_text("κ = 20 N/m, τ = 0.4 s: a double-peaked acceleration")
            .clicked()
        {
            r.stiffness = crate::app::experiments::APP_REACH_STIFFNESS;
            r.stiffness_rise = crate::app::experiments::APP_REACH_RISE;
            changed = true;
        }
    });
    changed
}

/// The parameters of `mode`; returns whether one changed.
pub fn params(ui: &mut egui::Ui, mode: Mode, ms: &mut ModeSettings, st: &mut ModesUi) -> bool {
    let note = &mut st.note;
    let mut changed = false;
    match mode {
        Mode::Learning => {}
        Mode::Reach => changed |= reach_params(ui, ms, note),
        Mode::Geodesic => {
            changed |= reach_params(ui, ms, note);
            changed |= count_slider(ui, &GEODESIC_STEPS, &mut ms.geodesic_steps, note);
        }
        Mode::Variability => {
            let v = &mut ms.variability;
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
        }
        Mode::Contrast => {
            let c = &mut ms.contrast;
            ui.label("null-space term ν of eq. (9)");
            ui.horizontal(|ui| {
                changed |= ui
                    .radio_value(
                        &mut c.null_space,
                        NullSpaceChoice::None,
                        "ν = 0 (minimum norm)",
                    )
                    .changed();
                changed |= ui
                    .radio_value(
                        &mut c.null_space,
                        NullSpaceChoice::Centre,
                        "ν = k (q(0) − q)",
                    )
                    .changed();
            });
            if c.null_space == NullSpaceChoice::Centre {
                changed |= param_slider(ui, &CENTRE_GAIN, &mut c.centre_gain, note);
            }
            changed |= param_slider(ui, &BANDWIDTH, &mut c.bandwidth, note);
        }
    }
    show_note(ui, note);
    changed
}

/// A "name value" row of the summary grid.
fn row(ui: &mut egui::Ui, name: &str, value: String) {
    ui.label(name);
    ui.label(RichText::new(value).monospace());
    ui.end_row();
}

fn grid(ui: &mut egui::Ui, id: &str, body: impl FnOnce(&mut egui::Ui)) {
    egui::Grid::new(id)
        .num_columns(2)
        .spacing([12.0, 2.0])
        .striped(true)
        .show(ui, body);
}

fn list(v: &[f64], digits: usize) -> String {
    v.iter()
        .map(|x| format!("{x:.digits$}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn reach_summary(ui: &mut egui::Ui, r: &ReachOutcome) {
    let s = &r.summary;
    grid(ui, "reach_summary", |ui| {
        row(ui, "distance", mm(s.distance));
        row(ui, "final error", mm(s.final_error));
        row(
            ui,
            "energy residual",
            format!("{:.2e} J", s.energy_residual),
        );
        row(ui, "E(0)", format!("{:.5} J", s.energy_initial));
        row(
            ui,
            "peak speed",
            format!("{:.4} m/s at {:.3} s", s.peak_speed, s.peak_speed_time),
        );
        row(
            ui,
            "speed / accel. peaks",
            format!("{} / {}", s.speed_peaks, s.accel_peaks),
        );
        row(ui, "straightness", format!("{:.4}", s.straightness));
        row(
            ui,
            "settling (2 %)",
            s.settling_time
                .map_or("never".into(), |t| format!("{t:.3} s")),
        );
        row(
            ui,
            "Riemannian length",
            format!("{:.5} √kg·m", s.riemannian_length),
        );
    });
}

fn geodesic_summary(ui: &mut egui::Ui, g: &GeodesicOutcome) {
    let geo = &g.geodesic;
    grid(ui, "geodesic_summary", |ui| {
        row(ui, "d(q(0), N_P')", format!("{:.6} √kg·m", geo.length));
        row(
            ui,
            "reaching motion length",
            format!("{:.6} √kg·m", g.reach_summary.riemannian_length),
        );
        row(ui, "shooting iterations", format!("{}", geo.iterations));
        row(ui, "end residual", format!("{:.1e} m", geo.residual));
        row(ui, "transversality", format!("{:.1e}", geo.transversality));
        row(
            ui,
            "paths apart (mean / max)",
            format!(
                "{} / {}",
                mm(g.comparison.mean_distance),
                mm(g.comparison.max_distance)
            ),
        );
        row(
            ui,
            "straightness geodesic / reach",
            format!(
                "{:.4} / {:.4}",
                straightness(&geo.x),
                g.reach_summary.straightness
            ),
        );
        row(ui, "energy drift", format!("{:.1e}", geo.energy_drift));
    });
}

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

fn contrast_summary(ui: &mut egui::Ui, c: &ContrastOutcome) {
    let s = &c.result.summary;
    grid(ui, "contrast_summary", |ui| {
        row(
            ui,
            "IK endpoint error (max)",
            format!("{:.1e} m", s.ik_endpoint_error_max),
        );
        row(
            ui,
            "arm endpoint error (max)",
            format!("{:.1e} m", s.arm_endpoint_error_max),
        );
        row(
            ui,
            "IK null-space speed (RMS)",
            format!("{:.4} rad/s", s.ik_null_speed_rms),
        );
        if let Some(v) = s.ideal_null_speed_rms {
            row(ui, "learnt null-space speed (RMS)", format!("{v:.4} rad/s"));
        }
        if let (Some(rms), Some(max)) = (s.ideal_joint_diff_rms, s.ideal_joint_diff_max) {
            row(
                ui,
                "IK vs learnt joints (RMS / max)",
                format!("{rms:.4} / {max:.4} rad"),
            );
        }
        row(
            ui,
            "IK torque RMS",
            format!("[{}] N·m", list(&s.torque_rms, 3)),
        );
        if let Some(t) = &s.ideal_torque_rms {
            row(ui, "learnt J^T v_d RMS", format!("[{}] N·m", list(t, 3)));
        }
    });
    if let Some(e) = &c.ideal_error {
        ui.colored_label(super::WARN, format!("no learnt motion to compare: {e}"));
    }
}

/// The summary of an outcome, the run state and the last error.
pub fn summary(ui: &mut egui::Ui, outcome: Option<&Outcome>, busy: bool, error: Option<&str>) {
    if busy {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label("running…");
        });
    }
    if let Some(e) = error {
        ui.colored_label(ERROR, e);
    }
    match outcome {
        None if !busy && error.is_none() => {
            ui.weak("no result yet");
        }
        None => {}
        Some(Outcome::Reach(r)) => reach_summary(ui, r),
        Some(Outcome::Geodesic(g)) => geodesic_summary(ui, g),
        Some(Outcome::Variability(v)) => variability_summary(ui, v),
        Some(Outcome::Contrast(c)) => contrast_summary(ui, c),
    }
}

/// "x = …, y = … m" for notes.
pub fn point(p: [f64; 2]) -> String {
    format!("({}, {}) m", fmt_num(p[0]), fmt_num(p[1]))
}
