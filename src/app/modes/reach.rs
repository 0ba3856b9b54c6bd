//! The app side of reaching: the spring-damper's parameters (a click on the canvas moves
//! the target), the numbers of the movement, its speed, acceleration and energy plots,
//! and the canvas: the straight segment, the endpoint path, the postures.

use egui_plot::{Line, LineStyle};

use crate::app::job_mode_view::{JobModeView, LegendRow};
use crate::experiments::reach::{Reach, ReachOutcome};
use crate::render::colour::{ENDPOINT, TARGET};
use crate::render::{ArmPose, Marker, Polyline, Scene};
use crate::sim::Settings;
use crate::sim::paper::reach::ReachSettings;
use crate::ui::mm;
use crate::ui::modes::{grid, row};
use crate::ui::plot::series;
use crate::ui::plot::{Chart, INK, side_by_side};
use crate::ui::{Param, colour32, param_slider};
use crate::view::modes::{
    GEODESIC_PATH, REACH_PATH, REFERENCE, empty_scene, joints, path, refused_marker, target_marker,
};
use crate::view::to_vec2;

/// The app's reaching defaults: κ [N/m] and a smooth onset τ [s] of the spring, with
/// which the acceleration is double-peaked (speeding up, slowing down) and the speed
/// bell-shaped. τ = 0 is eq. (13) as written (the panel has a button for it).
pub const APP_REACH_STIFFNESS: f64 = 20.0;
pub const APP_REACH_RISE: f64 = 0.4;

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

/// The widgets of the reaching movement (also the geodesic's).
pub(crate) fn reach_params(
    ui: &mut egui::Ui,
    r: &mut ReachSettings,
    note: &mut Option<String>,
) -> bool {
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
            r.damping_ratio = crate::sim::paper::reach::DEFAULT_DAMPING_RATIO;
            r.stiffness_rise = 0.0;
            changed = true;
        }
        if ui
            .small_button("smooth onset")
            .on_hover_text("κ = 20 N/m, τ = 0.4 s: a double-peaked acceleration")
            .clicked()
        {
            r.stiffness = APP_REACH_STIFFNESS;
            r.stiffness_rise = APP_REACH_RISE;
            changed = true;
        }
    });
    changed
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

fn reach(ui: &mut egui::Ui, r: &ReachOutcome) {
    let run = &r.run;
    let t = &run.t;
    let n = t.len();
    let balance = r.energy_balance();
    side_by_side(ui, 3, |ui, i| match i {
        0 => {
            let name = "endpoint speed |dx/dt|";
            let speed = Chart::new("reach_speed", "t [s]", "|dx/dt| [m/s]");
            let c = colour32(REACH_PATH);
            speed.caption(&[(c, name, false)]).show(ui, |p| {
                p.line(
                    Line::new(name, series(p, t, n, |i| run.speed[i]))
                        .color(c)
                        .width(2.0),
                );
            });
        }
        1 => {
            let name = "endpoint acceleration |d²x/dt²|";
            let accel = Chart::new("reach_accel", "t [s]", "|d²x/dt²| [m/s²]");
            let c = colour32(GEODESIC_PATH);
            accel.caption(&[(c, name, false)]).show(ui, |p| {
                p.line(
                    Line::new(name, series(p, t, n, |i| run.accel[i]))
                        .color(c)
                        .width(2.0),
                );
            });
        }
        _ => {
            let caption = [
                (INK, "E(t): kinetic + κ/2 |Δx|²", false),
                (colour32(GEODESIC_PATH), "E(0) − ∫ dissipation (+ W)", true),
            ];
            let energy = Chart::new("reach_energy", "t [s]", "E [J]").caption(&caption);
            energy.show(ui, |p| {
                p.line(
                    Line::new(
                        "E(t): kinetic + κ/2 |Δx|²",
                        series(p, t, n, |i| run.energy[i]),
                    )
                    .color(INK)
                    .width(2.4),
                );
                p.line(
                    Line::new(
                        "E(0) − ∫ dissipation (+ W)",
                        series(p, t, n, |i| balance[i]),
                    )
                    .color(colour32(GEODESIC_PATH))
                    .style(LineStyle::dashed_loose())
                    .width(1.6),
                );
            });
        }
    });
}

/// Reaching: the straight segment start–target (thin, dashed), the endpoint path, the
/// start posture as a ghost, the final posture, start and target markers.
pub fn reach_scene(r: &ReachOutcome, refused: Option<[f64; 2]>) -> Scene {
    let mut scene = empty_scene();
    let run = &r.run;
    let (Some(q_start), Some(q_end)) = (run.q.first(), run.q.last()) else {
        target_marker(&mut scene, r.settings.target);
        return scene;
    };
    let start = to_vec2(run.x[0]);
    scene
        .polylines
        .push(Polyline::new(vec![start, to_vec2(run.target)], REFERENCE, 1.2).dashed(5.0, 4.0));
    scene
        .polylines
        .push(Polyline::new(path(&run.x), REACH_PATH, 2.6));
    scene
        .arms
        .push(ArmPose::new(joints(&r.arm, q_start)).ghost(0.3));
    let end = joints(&r.arm, q_end);
    let tip = end.last().copied().unwrap_or(glam::Vec2::ZERO);
    // A little translucent, so the path shows through the links.
    scene.arms.push(ArmPose::new(end).ghost(0.85));
    scene.markers.push(Marker::disc(start, 3.5, REACH_PATH));
    target_marker(&mut scene, run.target);
    scene.markers.push(Marker::disc(tip, 3.5, ENDPOINT));
    refused_marker(&mut scene, refused);
    scene
}

/// The legend of a reaching canvas (also the geodesic's target row).
pub(crate) fn target_row() -> LegendRow {
    ("target x_d (ring)".into(), TARGET, false)
}

/// The app side of reaching (it keeps nothing between frames).
#[derive(Debug, Default)]
pub struct ReachView;

impl JobModeView for ReachView {
    type Mode = Reach;
    const MODE: &'static Reach = &Reach;

    fn initial_params(&self, base: &Settings) -> ReachSettings {
        ReachSettings {
            stiffness: APP_REACH_STIFFNESS,
            stiffness_rise: APP_REACH_RISE,
            ..ReachSettings::from_settings(base)
        }
    }

    fn params_ui(
        &mut self,
        ui: &mut egui::Ui,
        p: &mut ReachSettings,
        note: &mut Option<String>,
    ) -> bool {
        reach_params(ui, p, note)
    }

    fn summary_ui(&mut self, ui: &mut egui::Ui, o: &ReachOutcome) {
        reach_summary(ui, o);
    }

    fn plots_ui(&mut self, ui: &mut egui::Ui, o: &ReachOutcome) {
        reach(ui, o);
    }

    fn scene(&self, o: &ReachOutcome, p: &ReachSettings, refused: bool) -> Scene {
        reach_scene(o, refused.then_some(p.target))
    }

    fn legend(&self, _o: &ReachOutcome) -> Vec<LegendRow> {
        vec![
            ("endpoint path x(q(t))".into(), REACH_PATH, false),
            (
                "straight line from x(q⁰) to x_d".into(),
                [0.35, 0.35, 0.38, 0.8],
                true,
            ),
            target_row(),
        ]
    }

    fn on_click(&mut self, p: &mut ReachSettings, at: [f64; 2]) -> bool {
        p.target = at;
        true
    }

    fn canvas_hint(&self) -> &'static str {
        "click: move the target · drag: pan · wheel: zoom · double-click: fit"
    }
}
