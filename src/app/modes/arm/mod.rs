//! The app side of "Your arm": the paper's controller and learning on an arm from a
//! robot description (`crate::experiments::arm`).
//!
//! The canvas shows two views side by side: on the left the **3-D canvas** ([`space`]:
//! the task plane with the target curve and every trial's tip path, the arm posed along
//! the latest trial, playing or at the time chosen, an orbit camera that first frames the
//! curve), on the right the **task plane** seen flat (2-D renderer: the curve and the
//! paths in the plane's coordinates, u to the right, w up). The panel ([`panel`]) picks a
//! shipped arm or opens a URDF/MJCF file (dropped on the window too), sets the gains and
//! the trials; the plots ([`plots`]) show the error and the learned signal per trial and
//! the latest trial's joints. The link carries a shipped arm, the trials and the gains
//! ([`link`]).
//!
//! | file | what |
//! |---|---|
//! | [`space`] | the 3-D scene and its canvas |
//! | [`camera`] | its first view |
//! | [`shapes`] | the description's boxes, cylinders, spheres, capsules and ellipsoids |
//! | [`panel`] | the panel, opening and dropping files |
//! | [`reality`] | the world: the true arm, noise, a force on the tip, robust learning |
//! | [`plots`] | the plots |
//! | [`link`] | the parameters in the link |

pub mod camera;
pub mod link;
pub mod panel;
mod plots;
mod reality;
pub mod shapes;
pub mod space;

use std::sync::Arc;

use glam::Vec2;

use crate::app::job_mode_view::{JobModeView, LegendRow};
use crate::experiments::arm::{Arm, ArmOutcome, ArmParams, doc};
use crate::render::colour::{ENDPOINT, TARGET};
use crate::render::space::SpaceScene;
use crate::render::{Marker, Polyline, Scene, trial_colour};
use crate::sim::Settings;
use crate::ui::modes::{grid, row};
use crate::view::modes::empty_scene;

/// Trials of the mode's reference image (`tests/snapshots/mode_arm.png`).
const SNAPSHOT_TRIALS: usize = 3;

/// The task plane seen flat: the target (dashed, broken where the pen is up), every
/// trial's tip path (older trials fainter, the latest bold), the start of the curve and
/// the tip at time `t` of the latest trial, in the plane's coordinates (u, w) [m].
pub fn plane_scene(o: &ArmOutcome, t: f64) -> Scene {
    let mut scene = empty_scene();
    let s = o.session.setup();
    let paths = o.session.paths();
    let k = paths.len();
    for (j, path) in paths.iter().enumerate() {
        let pts = path.iter().map(|x| space::in_plane(s, x)).collect();
        let width = if j + 1 == k { 2.6 } else { 1.5 };
        scene
            .polylines
            .push(Polyline::new(pts, trial_colour(j, k), width));
    }
    let target: Vec<Vec2> = s
        .target
        .iter()
        .step_by(2)
        .map(|p| space::in_plane(s, &p.x.into()))
        .collect();
    let inked = |i: usize| {
        s.inked
            .as_ref()
            .is_none_or(|v| v.get(i).copied().unwrap_or(true))
    };
    let mut stroke = Vec::new();
    for (i, p) in target.iter().enumerate() {
        if inked(i) {
            stroke.push(*p);
        } else if !stroke.is_empty() {
            let done = std::mem::take(&mut stroke);
            scene
                .polylines
                .push(Polyline::new(done, TARGET, 1.2).dashed(5.0, 4.0));
        }
    }
    if !stroke.is_empty() {
        scene
            .polylines
            .push(Polyline::new(stroke, TARGET, 1.2).dashed(5.0, 4.0));
    }
    if let Some(p) = target.first() {
        scene.markers.push(Marker::disc(*p, 3.5, TARGET));
    }
    if let Some(p) = space::tip_in_plane(o, t) {
        scene.markers.push(Marker::disc(p, 4.0, ENDPOINT));
    }
    scene
}

/// The joints' count and names, the first and last of a long chain (the panel keeps
/// the width of its widest row).
fn joints_line(names: &[&str]) -> String {
    match names {
        [] => "0".into(),
        [first, .., last] if names.len() > 3 => format!("{}: {first} … {last}", names.len()),
        _ => format!("{}: {}", names.len(), names.join(", ")),
    }
}

fn summary(ui: &mut egui::Ui, o: &ArmOutcome) {
    let session = &o.session;
    let s = session.setup();
    let m = &s.model;
    grid(ui, "arm_summary", |ui| {
        row(
            ui,
            "arm",
            format!("{} ({:?}), {:.2} kg", m.name, m.format, m.total_mass()),
        );
        row(ui, "joints", joints_line(&m.joint_names()));
        row(
            ui,
            "tip",
            format!("{}, writing in {}-D", s.tip_name, s.space.dims),
        );
        if let Some(last) = session.metrics().last() {
            row(ui, "trial", last.trial.to_string());
            row(ui, "RMS |x − x_d|", crate::ui::mm(last.rms_pos_err));
            row(ui, "max |x − x_d|", crate::ui::mm(last.max_pos_err));
            if let Some(v) = last.rms_v_err {
                row(ui, "RMS |v_k − v_d|", format!("{v:.4} N"));
            }
        }
    });
    // Below the grid, where long lines wrap.
    if let Err(e) = session.ideal() {
        ui.colored_label(crate::ui::WARN, format!("no ideal signal: {e}"));
    }
    if let Some(e) = &o.error {
        ui.colored_label(crate::ui::ERROR, format!("stopped: {e}"));
    }
    if let Some(w) = doc::limits_warning(session) {
        ui.colored_label(crate::ui::WARN, w);
    }
}

/// The app side of the arm mode: what it keeps between frames.
#[derive(Debug, Default)]
pub struct ArmView {
    /// The 3-D canvas's camera and the scene built for it.
    orbit: space::Orbit,
    /// The time the arm is shown at.
    anim: panel::Anim,
    /// The robot file being opened.
    files: panel::Files,
    /// The 3-D view is above the task plane (a tall canvas) rather than beside it.
    stacked: bool,
}

impl JobModeView for ArmView {
    type Mode = Arm;
    const MODE: &'static Arm = &Arm;

    fn snapshot_params(&self, base: &Settings) -> ArmParams {
        ArmParams {
            trials: SNAPSHOT_TRIALS,
            ..self.initial_params(base)
        }
    }

    fn params_ui(
        &mut self,
        ui: &mut egui::Ui,
        p: &mut ArmParams,
        note: &mut Option<String>,
    ) -> bool {
        let duration = Some(p.settings.task.duration).filter(|d| d.is_finite() && *d > 0.0);
        panel::show(ui, p, note, &mut self.files, &mut self.anim, duration)
    }

    fn compact_ui(
        &mut self,
        ui: &mut egui::Ui,
        p: &mut ArmParams,
        _note: &mut Option<String>,
    ) -> bool {
        crate::ui::modes::trial_steps(ui, &mut p.trials, crate::sim::paper::ilc::MAX_TRIALS)
    }

    fn summary_ui(&mut self, ui: &mut egui::Ui, o: &ArmOutcome) {
        summary(ui, o);
    }

    fn plots_ui(&mut self, ui: &mut egui::Ui, o: &ArmOutcome) {
        plots::plots(ui, o);
    }

    fn scene(&self, o: &ArmOutcome, _p: &ArmParams, _refused: bool) -> Scene {
        plane_scene(o, self.anim.t)
    }

    fn own_canvas(
        &mut self,
        ui: &mut egui::Ui,
        rect: egui::Rect,
        o: &Arc<ArmOutcome>,
        _p: &ArmParams,
    ) -> (egui::Rect, Option<Arc<SpaceScene>>) {
        let duration = o.session.setup().duration();
        self.anim
            .advance(f64::from(ui.input(|i| i.stable_dt)), duration);
        if self.anim.playing {
            ui.ctx().request_repaint();
        }
        let (space_rect, plane, stacked) = crate::ui::layout::split_canvas(ui, rect);
        self.stacked = stacked;
        let drawn = space::canvas(&mut self.orbit, ui, space_rect, o, self.anim.t);
        (plane, Some(drawn))
    }

    fn legend(&self, o: &ArmOutcome) -> Vec<LegendRow> {
        let k = o.session.paths().len();
        let mut rows = vec![
            (
                if self.stacked {
                    "top: the arm in 3-D · below: the task plane"
                } else {
                    "left: the arm in 3-D · right: the task plane"
                }
                .into(),
                [0.35, 0.35, 0.38, 0.8],
                false,
            ),
            ("target x_d (dashed)".into(), TARGET, true),
        ];
        if k > 0 {
            rows.push(("tip path of trial 1".into(), trial_colour(0, k), false));
            rows.push((
                format!("tip path of trial {k}"),
                trial_colour(k - 1, k),
                false,
            ));
        }
        rows
    }

    fn params_link(&self, p: &ArmParams) -> Option<String> {
        link::link(p)
    }

    fn params_from_link(&self, text: &str) -> Option<ArmParams> {
        link::from_link(text)
    }

    fn canvas_hint(&self) -> &'static str {
        "3-D: drag orbits, right- or shift-drag pans, wheel zooms, double-click resets · plane: drag pans, wheel zooms"
    }
}
