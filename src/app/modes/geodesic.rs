//! The app side of the geodesic: the reaching parameters and the shooting's steps (a
//! click on the canvas moves the target), the distance and its checks, the kinetic
//! energy and the joints along the geodesic, and the canvas: both endpoint paths and the
//! end postures.

use egui_plot::Line;

use crate::app::job_mode_view::{JobModeView, LegendRow};
use crate::app::modes::reach::{APP_REACH_RISE, APP_REACH_STIFFNESS, reach_params, target_row};
use crate::experiments::JobMode;
use crate::experiments::geodesic::{Geodesic, GeodesicOutcome, GeodesicParams};
use crate::render::{ArmPose, Marker, Polyline, Scene};
use crate::sim::PAPER_DOF;
use crate::sim::Settings;
use crate::sim::paper::reach::ReachSettings;
use crate::ui::mm;
use crate::ui::modes::{grid, row, straightness};
use crate::ui::plot::{CaptionItem, Chart, side_by_side};
use crate::ui::plot::{JOINT, series};
use crate::ui::{Param, colour32, count_slider};
use crate::view::modes::{
    GEODESIC_PATH, REACH_PATH, empty_scene, joints, path, refused_marker, target_marker, tinted,
};
use crate::view::to_vec2;

const GEODESIC_STEPS: Param = Param {
    label: "RK4 steps",
    unit: "",
    slider: 20.0..=5000.0,
    accepted: 10.0..=100_000.0,
    logarithmic: true,
    hover: "Integration steps along the geodesic.",
};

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

fn geodesic(ui: &mut egui::Ui, g: &GeodesicOutcome) {
    let geo = &g.geodesic;
    let s = &geo.s;
    let n = s.len();
    side_by_side(ui, 2, |ui, i| {
        if i == 0 {
            let name = "½ (dq/ds)^T G (dq/ds) along the geodesic";
            let c = colour32(GEODESIC_PATH);
            Chart::new("geodesic_energy", "s [√kg·m]", "kinetic energy [–]")
                .caption(&[(c, name, false)])
                .with(|p| p.include_y(0.0).include_y(0.6))
                .show(ui, |p| {
                    p.line(
                        Line::new(name, series(p, s, n, |i| g.kinetic_energy[i]))
                            .color(c)
                            .width(2.0),
                    );
                });
        } else {
            let names = ["q1", "q2", "q3", "q4"];
            let caption: Vec<CaptionItem<'_>> = JOINT
                .iter()
                .zip(names)
                .take(PAPER_DOF)
                .map(|(&c, name)| (c, name, false))
                .collect();
            let chart = Chart::new("geodesic_joints", "s [√kg·m]", "q [deg]").caption(&caption);
            chart.show(ui, |p| {
                for (j, &c) in JOINT.iter().enumerate().take(PAPER_DOF) {
                    p.line(
                        Line::new(names[j], series(p, s, n, |i| geo.q[i][j].to_degrees()))
                            .color(c)
                            .width(1.8),
                    );
                }
            });
        }
    });
}

/// Geodesic: the reaching path and the geodesic's endpoint path from the same q(0); the
/// start posture (ghost), the geodesic's end posture (solid, orange links) and the
/// reaching motion's (ghost).
pub fn geodesic_scene(g: &GeodesicOutcome, refused: Option<[f64; 2]>) -> Scene {
    let mut scene = empty_scene();
    scene
        .polylines
        .push(Polyline::new(path(&g.reach.x), REACH_PATH, 2.4));
    scene
        .polylines
        .push(Polyline::new(path(&g.geodesic.x), GEODESIC_PATH, 2.4).dashed(8.0, 4.0));
    scene
        .arms
        .push(ArmPose::new(joints(&g.arm, &g.q0)).ghost(0.3));
    if let Some(q) = g.reach.q.last() {
        scene.arms.push(tinted(joints(&g.arm, q), REACH_PATH, 0.45));
    }
    if let Some(q) = g.geodesic.q.last() {
        scene
            .arms
            .push(tinted(joints(&g.arm, q), GEODESIC_PATH, 1.0));
    }
    if let Some(p) = g.reach.x.first() {
        scene
            .markers
            .push(Marker::disc(to_vec2(*p), 3.5, REACH_PATH));
    }
    target_marker(&mut scene, g.target);
    refused_marker(&mut scene, refused);
    scene
}

/// The app side of the geodesic (it keeps nothing between frames).
#[derive(Debug, Default)]
pub struct GeodesicView;

impl JobModeView for GeodesicView {
    type Mode = Geodesic;
    const MODE: &'static Geodesic = &Geodesic;

    fn initial_params(&self, base: &Settings) -> GeodesicParams {
        GeodesicParams {
            reach: ReachSettings {
                stiffness: APP_REACH_STIFFNESS,
                stiffness_rise: APP_REACH_RISE,
                ..ReachSettings::from_settings(base)
            },
            ..Self::MODE.default_params(base)
        }
    }

    fn params_ui(
        &mut self,
        ui: &mut egui::Ui,
        p: &mut GeodesicParams,
        note: &mut Option<String>,
    ) -> bool {
        let mut changed = reach_params(ui, &mut p.reach, note);
        changed |= count_slider(ui, &GEODESIC_STEPS, &mut p.steps, note);
        changed
    }

    fn summary_ui(&mut self, ui: &mut egui::Ui, o: &GeodesicOutcome) {
        geodesic_summary(ui, o);
    }

    fn plots_ui(&mut self, ui: &mut egui::Ui, o: &GeodesicOutcome) {
        geodesic(ui, o);
    }

    fn scene(&self, o: &GeodesicOutcome, p: &GeodesicParams, refused: bool) -> Scene {
        geodesic_scene(o, refused.then_some(p.reach.target))
    }

    fn legend(&self, _o: &GeodesicOutcome) -> Vec<LegendRow> {
        vec![
            ("reaching path (eq. 13)".into(), REACH_PATH, false),
            ("geodesic to N_P' (eq. 18)".into(), GEODESIC_PATH, true),
            target_row(),
        ]
    }

    fn on_click(&mut self, p: &mut GeodesicParams, at: [f64; 2]) -> bool {
        p.reach.target = at;
        true
    }

    fn canvas_hint(&self) -> &'static str {
        "click: move the target · drag: pan · wheel: zoom · double-click: fit"
    }
}
