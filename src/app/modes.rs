//! The app's side of the other experiments: the mode picked, each mode's settings, its
//! last result and error, the runs in flight, and a frame of a mode (parameters and
//! summary on the left, its scene on the canvas, its plots below).
//!
//! A mode runs again whenever the job it would submit differs from the last one it
//! submitted (a parameter of the mode, or the arm and gains of the learning settings,
//! changed), at most every [`super::LOAD_THROTTLE`] seconds while a slider is dragged.

use std::collections::HashMap;
use std::sync::Arc;

use egui::{Align2, Color32, FontId, Pos2, Rect, Sense, Stroke, Vec2};

use super::canvas::{navigate, world_at};
use super::experiments::{Job, Mode, ModeSettings, ModeSlot, Outcome};
use super::runner::JobRunner;
use crate::render::colour::{PAPER, TARGET};
use crate::render::{Camera2d, CanvasCallback, Rgba, viewport_for_rect};
use crate::sim::Settings;
use crate::ui::{self, colour32, modes::ModesUi};
use crate::view::modes::{
    GEODESIC_PATH, IK_MOTION, LEARNT_MOTION, ModeSceneOptions, REACH_PATH, case_colour, fit_camera,
    mode_scene,
};

/// Sends at most every `interval` seconds while the pointer is down, at once otherwise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Throttle {
    pub interval: f64,
    last: f64,
}

impl Throttle {
    pub fn new(interval: f64) -> Self {
        Throttle {
            interval,
            last: f64::NEG_INFINITY,
        }
    }

    /// Whether a change made now may be sent.
    pub fn due(&self, now: f64, pointer_down: bool) -> bool {
        !pointer_down || now - self.last >= self.interval
    }

    pub fn sent(&mut self, now: f64) {
        self.last = now;
    }
}

/// Everything the app keeps for the modes other than Learning.
pub struct ModesState {
    pub mode: Mode,
    pub settings: ModeSettings,
    slots: HashMap<Mode, ModeSlot>,
    /// The last job submitted per mode, and its number.
    submitted: HashMap<Mode, (u64, Job)>,
    /// The number of the last job answered per mode.
    answered: HashMap<Mode, u64>,
    runner: JobRunner,
    throttle: Throttle,
    ui: ModesUi,
    cameras: HashMap<Mode, Option<Camera2d>>,
}

impl ModesState {
    pub fn new(settings: &Settings, runner: JobRunner) -> Self {
        ModesState {
            mode: Mode::Learning,
            settings: ModeSettings::new(settings),
            slots: HashMap::new(),
            submitted: HashMap::new(),
            answered: HashMap::new(),
            runner,
            throttle: Throttle::new(super::LOAD_THROTTLE),
            ui: ModesUi::default(),
            cameras: HashMap::new(),
        }
    }

    pub fn slot(&self, mode: Mode) -> Option<&ModeSlot> {
        self.slots.get(&mode)
    }

    /// Whether a run of `mode` is waiting or running.
    pub fn is_running(&self, mode: Mode) -> bool {
        match self.submitted.get(&mode) {
            Some((id, _)) => self.answered.get(&mode).is_none_or(|a| a < id),
            None => false,
        }
    }

    /// The canvas camera of `mode` set by panning, zooming or clicking (`None`: fitted).
    pub fn camera(&self, mode: Mode) -> Option<Camera2d> {
        self.cameras.get(&mode).copied().flatten()
    }

    /// Takes the finished runs.
    pub fn poll(&mut self) {
        for f in self.runner.poll() {
            self.answered.insert(f.mode, f.id);
            if let Some(result) = f.result {
                self.slots.entry(f.mode).or_default().accept(result);
            }
        }
    }

    /// Submits the current mode's job if it changed since the last one (throttled).
    pub fn update(&mut self, learning: &Settings, now: f64, pointer_down: bool) {
        let Some(job) = self.settings.job(self.mode, learning) else {
            return;
        };
        let changed = self
            .submitted
            .get(&self.mode)
            .is_none_or(|(_, last)| *last != job);
        if changed && self.throttle.due(now, pointer_down) {
            let id = self.runner.submit(job.clone());
            self.submitted.insert(self.mode, (id, job));
            self.throttle.sent(now);
        }
    }

    /// Whether the app should keep repainting for the modes.
    pub fn wants_repaint(&self) -> bool {
        self.runner.is_busy()
    }

    fn outcome(&self) -> Option<&Outcome> {
        self.slots.get(&self.mode).and_then(|s| s.outcome.as_ref())
    }

    fn error(&self) -> Option<&str> {
        self.slots.get(&self.mode).and_then(|s| s.error.as_deref())
    }

    /// The mode's panel; `learning` are the learning settings the modes start from.
    pub(super) fn left_panel(&mut self, ui: &mut egui::Ui, learning: &Settings) {
        let g = learning.gravity.acceleration;
        egui::ScrollArea::vertical()
            .auto_shrink([false, false])
            .show(ui, |ui| {
                ui.heading(format!("Bernstein: {}", self.mode.label()));
                ui.label(egui::RichText::new(self.mode.blurb()).small());
                ui.separator();
                egui::CollapsingHeader::new("Parameters")
                    .id_salt(("mode_params", self.mode))
                    .default_open(true)
                    .show(ui, |ui| {
                        ui::modes::params(ui, self.mode, &mut self.settings, &mut self.ui);
                    });
                egui::CollapsingHeader::new("Results")
                    .id_salt(("mode_results", self.mode))
                    .default_open(true)
                    .show(ui, |ui| {
                        let busy = self.is_running(self.mode);
                        ui::modes::summary(ui, self.outcome(), busy, self.error());
                    });
                ui.add_space(6.0);
                if g > 0.0 && self.mode != Mode::Variability {
                    ui.label(
                        egui::RichText::new(format!(
                            "The learning settings put the arm in a vertical plane (g = {} m/s²); \
                             this experiment is the paper's horizontal-plane one and leaves \
                             gravity out.",
                            ui::fmt_num(g)
                        ))
                        .small()
                        .color(ui::WARN),
                    );
                }
                ui.label(
                    egui::RichText::new(
                        "Arm, q(0), κ and ζ0 defaults come from the learning settings \
                         (Learning (α), Arm and task).",
                    )
                    .small()
                    .weak(),
                );
            });
    }

    pub(super) fn plots_panel(&mut self, ui: &mut egui::Ui) {
        // The panel keeps the size of its contents: fill it, also before the first result.
        ui.set_min_size(ui.available_size());
        ui::mode_plots::show(ui, self.outcome());
    }

    pub(super) fn status_bar(&self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.label(self.mode.label());
            ui.separator();
            if self.is_running(self.mode) {
                ui.label("running…");
            } else if self.outcome().is_some() {
                ui.label("done");
            } else {
                ui.weak("no result yet");
            }
            if let Some(e) = self.error() {
                ui.separator();
                ui.colored_label(ui::ERROR, e);
            }
        });
    }

    /// The canvas of the mode: its scene, pan/zoom/fit, and in Reaching and Geodesic a
    /// click that moves the target.
    pub(super) fn canvas_panel(&mut self, ui: &mut egui::Ui) {
        let (rect, resp) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
        let ppp = ui.ctx().pixels_per_point();
        ui::probe::record(ui.ctx(), ui::probe::MODE_CANVAS, rect);
        let mode = self.mode;
        let Some(outcome) = self.outcome().cloned() else {
            ui.painter().rect_filled(rect, 0.0, colour32(PAPER));
            let text = match self.error() {
                Some(_) => "no result (see the note on the left)",
                None => "running the experiment…",
            };
            ui.painter().text(
                rect.center(),
                Align2::CENTER_CENTER,
                text,
                FontId::proportional(16.0),
                Color32::from_gray(90),
            );
            return;
        };
        let targets = matches!(mode, Mode::Reach | Mode::Geodesic);
        let opts = ModeSceneOptions {
            refused_target: (targets && self.error().is_some())
                .then_some(self.settings.reach.target),
        };
        let mut scene = mode_scene(&outcome, &opts);
        let camera_slot = self.cameras.entry(mode).or_default();
        let camera = navigate(ui, &resp, rect, camera_slot, |vp| fit_camera(&scene, vp));
        if targets
            && resp.clicked()
            && !resp.double_clicked()
            && let Some(pos) = resp.interact_pointer_pos()
        {
            let p = world_at(&camera, rect, ppp, pos);
            self.settings.reach.target = [f64::from(p.x), f64::from(p.y)];
            self.ui.note = None;
            // Keep the view where it is while the new result comes in.
            *camera_slot = Some(camera);
        }
        scene.camera = camera.with_viewport(viewport_for_rect(rect, ppp));
        ui.painter()
            .add(CanvasCallback::paint_callback(rect, ppp, Arc::new(scene)));
        legend(ui, rect, &outcome);
        let hint = if targets {
            "click: move the target · drag: pan · wheel: zoom · double-click: fit"
        } else {
            "drag: pan · wheel: zoom · double-click: fit"
        };
        ui.painter_at(rect).text(
            Pos2::new(rect.min.x + 10.0, rect.max.y - 8.0),
            Align2::LEFT_BOTTOM,
            hint,
            FontId::proportional(11.0),
            Color32::from_gray(110),
        );
    }
}

/// The line styles of the mode's canvas, top left.
fn legend(ui: &egui::Ui, rect: Rect, outcome: &Outcome) {
    let rows: Vec<(String, Rgba, bool)> = match outcome {
        Outcome::Reach(_) => vec![
            ("endpoint path x(q(t))".into(), REACH_PATH, false),
            (
                "straight line from x(q⁰) to x_d".into(),
                [0.35, 0.35, 0.38, 0.8],
                true,
            ),
            ("target x_d (ring)".into(), TARGET, false),
        ],
        Outcome::Geodesic(_) => vec![
            ("reaching path (eq. 13)".into(), REACH_PATH, false),
            ("geodesic to N_P' (eq. 18)".into(), GEODESIC_PATH, true),
            ("target x_d (ring)".into(), TARGET, false),
        ],
        Outcome::Variability(v) => {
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
        Outcome::Contrast(_) => vec![
            ("learnt motion q_d (no index)".into(), LEARNT_MOTION, false),
            ("IK + computed torque".into(), IK_MOTION, false),
            ("target x_d(t)".into(), TARGET, true),
        ],
    };
    let painter = ui.painter_at(rect);
    let font = FontId::proportional(12.0);
    let origin = rect.min + Vec2::new(10.0, 10.0);
    let bg = Rect::from_min_size(origin, Vec2::new(250.0, 10.0 + 16.0 * rows.len() as f32));
    super::canvas::legend_box(&painter, bg);
    for (k, (label, colour, dashed)) in rows.iter().enumerate() {
        let y = origin.y + 5.0 + 16.0 * k as f32 + 6.0;
        let x0 = origin.x + 8.0;
        let c = colour32(*colour);
        if *dashed {
            let mut x = x0;
            while x < x0 + 24.0 {
                painter.line_segment(
                    [Pos2::new(x, y), Pos2::new((x + 5.0).min(x0 + 24.0), y)],
                    Stroke::new(2.0, c),
                );
                x += 8.0;
            }
        } else {
            painter.line_segment(
                [Pos2::new(x0, y), Pos2::new(x0 + 24.0, y)],
                Stroke::new(2.5, c),
            );
        }
        painter.text(
            Pos2::new(x0 + 32.0, y),
            Align2::LEFT_CENTER,
            label,
            font.clone(),
            Color32::from_gray(40),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::presets;

    #[test]
    fn throttle_sends_at_once_when_released_and_at_most_every_interval_while_dragging() {
        let mut t = Throttle::new(0.25);
        assert!(t.due(0.0, true), "the first change goes out at once");
        t.sent(0.0);
        assert!(!t.due(0.1, true));
        assert!(t.due(0.1, false), "releasing the slider sends at once");
        assert!(t.due(0.25, true));
        t.sent(0.25);
        assert!(!t.due(0.4, true));
    }

    #[test]
    fn a_mode_runs_once_per_change_and_a_bad_target_keeps_the_result() {
        let s = presets::paper();
        let mut m = ModesState::new(&s, JobRunner::inline());
        m.mode = Mode::Reach;
        m.update(&s, 0.0, false);
        assert!(m.is_running(Mode::Reach));
        m.poll();
        assert!(!m.is_running(Mode::Reach));
        let first = m.runner.submitted();
        // Nothing changed: no new run.
        m.update(&s, 1.0, false);
        assert_eq!(m.runner.submitted(), first);
        // An unreachable target: the error is noted, the result stays.
        m.settings.reach.target = [0.0, 5.0];
        m.update(&s, 2.0, false);
        m.poll();
        let slot = m.slot(Mode::Reach).unwrap();
        assert!(slot.outcome.is_some());
        assert!(
            slot.error
                .as_deref()
                .is_some_and(|e| e.contains("reach.target")),
            "{:?}",
            slot.error
        );
        // While dragging, changes within the throttle interval wait.
        m.settings.reach.target = [0.0, 0.3];
        m.update(&s, 2.1, true);
        assert_eq!(m.runner.submitted(), first + 1);
        m.update(&s, 2.3, true);
        assert_eq!(m.runner.submitted(), first + 2);
        m.poll();
        assert!(m.slot(Mode::Reach).unwrap().error.is_none());
        // The learning settings feed the modes too.
        let mut s2 = s.clone();
        s2.task.initial_posture_deg[0] += 2.0;
        m.update(&s2, 3.0, false);
        assert_eq!(m.runner.submitted(), first + 3);
    }
}
