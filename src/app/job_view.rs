//! The view of a [`JobMode`] ([`JobView`]), built from the few things each such mode says
//! about itself ([`JobModeView`]).
//!
//! A job mode runs again whenever what it would run (the learning settings it reads and
//! its own parameters) differs from what it ran last, at most every
//! [`LOAD_THROTTLE`] seconds while a slider is dragged. Its runner starts when
//! the mode first has work.

use std::sync::Arc;

use egui::{Align2, Color32, FontId, Pos2, Sense, Vec2};
use glam::UVec2;

use crate::app::job_mode_view::{JobModeView, Outcome, Params};
use crate::app::legend::paint_rows;
use crate::app::mode_view::{CsvText, ModeRequest, ModeView};
use crate::app::navigate::{navigate, world_at};
use crate::app::throttle::{LOAD_THROTTLE, Throttle};
use crate::experiments::runner::{JobCommand, JobEngine, JobEvent, JobRunner, Runner};
use crate::experiments::{DynMode, JobMode, gravity_note, world_note};
use crate::render::colour::PAPER;
use crate::render::space::SpaceScene;
use crate::render::{Camera2d, CanvasCallback, Scene, viewport_for_rect};
use crate::sim::Settings;
use crate::ui::{self, colour32};
use crate::view::modes::{fit_camera, with_camera};

/// The view `V` of a job mode (a [`crate::app::mode_view::MakeView`]).
pub fn new_view<V: JobModeView>(base: &Settings, threaded: bool) -> Box<dyn ModeView> {
    Box::new(JobView::<V>::new(base, threaded))
}

/// The app's state of a [`JobMode`]: the mode's own view `V` (what it keeps between
/// frames), its parameters, the last result and error, the run in flight and the canvas
/// camera.
pub struct JobView<V: JobModeView> {
    /// The mode's app side and its state.
    pub view: V,
    pub params: Params<V>,
    outcome: Option<Arc<Outcome<V>>>,
    error: Option<String>,
    /// Started when the mode first has work (see [`JobView::runner`]).
    runner: Option<JobRunner<V::Mode>>,
    /// Its work on a thread of its own (natively) rather than inside the frames.
    threaded: bool,
    /// The last job submitted (its number, the settings and parameters it ran with).
    submitted: Option<(u64, Box<Settings>, Params<V>)>,
    /// The number of the last job answered.
    answered: u64,
    progress: f64,
    throttle: Throttle,
    /// `None`: fitted to the scene every frame (until the user pans, zooms or clicks).
    pub camera: Option<Camera2d>,
    note: Option<String>,
    /// What a click asked of the frame, until it takes it.
    request: Option<ModeRequest>,
    /// The scene drawn last (for the Export menu).
    shown: Option<Arc<Scene>>,
    /// The 3-D scene of the mode's own canvas as last drawn, if it has one.
    shown_space: Option<Arc<SpaceScene>>,
    /// The Reality panel's state (modes that show it, [`JobModeView::shows_reality`]).
    reality: ui::reality::RealityUi,
}

impl<V: JobModeView> JobView<V> {
    pub fn new(base: &Settings, threaded: bool) -> Self {
        let view = V::default();
        JobView {
            params: view.initial_params(base),
            view,
            outcome: None,
            error: None,
            runner: None,
            threaded,
            submitted: None,
            answered: 0,
            progress: 0.0,
            throttle: Throttle::new(LOAD_THROTTLE),
            camera: None,
            note: None,
            request: None,
            shown: None,
            shown_space: None,
            reality: Default::default(),
        }
    }

    /// The mode's runner, started on first use.
    fn runner(&mut self) -> &mut JobRunner<V::Mode> {
        let threaded = self.threaded;
        self.runner.get_or_insert_with(|| {
            let engine = JobEngine::new(V::MODE);
            if threaded {
                Runner::spawn(engine, &format!("bernstein-{}", V::Mode::KEY))
            } else {
                crate::app::frame_work::inline_runner(engine)
            }
        })
    }

    /// Whether the mode's runner has been started (it is, once the mode has had work).
    pub fn has_runner(&self) -> bool {
        self.runner.is_some()
    }

    /// The last result.
    pub fn outcome(&self) -> Option<&Arc<Outcome<V>>> {
        self.outcome.as_ref()
    }

    /// Whether the last job submitted has not been answered.
    pub fn is_running(&self) -> bool {
        self.submitted
            .as_ref()
            .is_some_and(|(id, _, _)| self.answered < *id)
    }

    /// A click on the canvas at world point `p` [m]: the mode's parameters, or a
    /// request to learn (see [`JobModeView::learn_at`]).
    pub fn click(&mut self, p: [f64; 2]) -> bool {
        let changed = self.view.on_click(&mut self.params, p);
        if changed {
            self.note = None;
        }
        if let Some(o) = &self.outcome
            && let Some((settings, trials)) = self.view.learn_at(o, &self.params, p)
        {
            self.request = Some(ModeRequest::Learn {
                settings: Box::new(settings),
                trials,
            });
        }
        changed
    }

    /// A spinner and "running…", with the progress when the run gives it.
    fn running_ui(&self, ui: &mut egui::Ui) {
        ui.spinner();
        if self.progress > 0.0 {
            ui.label(format!("running… {:.0} %", 100.0 * self.progress));
        } else {
            ui.label("running…");
        }
    }

    /// Jobs submitted so far.
    pub fn submitted(&self) -> u64 {
        self.submitted.as_ref().map_or(0, |s| s.0)
    }

    /// Takes the result of a run: a success replaces the outcome and clears the error, a
    /// failure keeps the outcome and sets the error.
    fn accept(&mut self, result: Result<Arc<Outcome<V>>, crate::sim::SimError>) {
        match result {
            Ok(o) => {
                self.outcome = Some(o);
                self.error = None;
            }
            Err(e) => {
                self.error = Some(if self.outcome.is_some() {
                    format!("{e} (the previous result is shown)")
                } else {
                    e.to_string()
                });
            }
        }
    }
}

impl<V: JobModeView> ModeView for JobView<V> {
    fn mode(&self) -> &'static dyn DynMode {
        V::MODE
    }

    fn poll(&mut self) {
        let Some(runner) = &mut self.runner else {
            return;
        };
        for ev in runner.poll() {
            match ev {
                JobEvent::Progress { fraction, .. } => self.progress = fraction,
                // The newest job's outcome so far (a map filling in).
                JobEvent::Partial { id, outcome } => {
                    if id == self.submitted() {
                        self.outcome = Some(outcome);
                    }
                }
                JobEvent::Finished { id, result } => {
                    self.answered = self.answered.max(id);
                    self.progress = 0.0;
                    if let Some(r) = result {
                        self.accept(r);
                    }
                }
            }
        }
    }

    fn panel(&mut self, ui: &mut egui::Ui, base: &mut Settings) {
        let key = V::Mode::KEY;
        egui::CollapsingHeader::new("Parameters")
            .id_salt(("mode_params", key))
            .default_open(true)
            .show(ui, |ui| {
                if self.view.params_ui(ui, &mut self.params, &mut self.note) {
                    // A typed change: show the result where the user is looking.
                    ui.ctx().request_repaint();
                }
                ui::show_note(ui, &self.note);
            });
        if self.view.shows_reality() {
            egui::CollapsingHeader::new("Reality: the true arm, noise, disturbances")
                .id_salt(("mode_reality", key))
                .show(ui, |ui| {
                    ui::reality::show(ui, base, &mut self.reality);
                });
        }
        egui::CollapsingHeader::new("Results")
            .id_salt(("mode_results", key))
            .default_open(true)
            .show(ui, |ui| {
                if self.is_running() {
                    ui.horizontal(|ui| self.running_ui(ui));
                }
                if let Some(e) = &self.error {
                    ui.colored_label(ui::ERROR, e);
                }
                match &self.outcome {
                    None if !self.is_running() && self.error.is_none() => {
                        ui.weak("no result yet");
                    }
                    None => {}
                    Some(o) => self.view.summary_ui(ui, o),
                }
            });
        ui.add_space(6.0);
        // What the learning settings hold that this experiment leaves out (a mode with
        // settings of its own, world included, reads none of them).
        let notes = [
            world_note(V::Mode::RUNS_THE_WORLD || V::Mode::OWN_SETTINGS, base)
                .map(|n| format!("The learning settings' world is not the model; {n}.")),
            gravity_note(V::Mode::LEAVES_GRAVITY_OUT, base)
                .map(|n| format!("The learning settings put the arm in a vertical plane; {n}.")),
        ];
        for note in notes.into_iter().flatten() {
            ui.label(egui::RichText::new(note).small().color(ui::WARN));
        }
        // A mode with settings of its own (handwriting) reads none of the learning ones.
        if !V::Mode::OWN_SETTINGS {
            ui.label(
                egui::RichText::new(
                    "Arm, q(0), κ and ζ0 defaults come from the learning settings \
                     (Learning (α), Arm and task).",
                )
                .small()
                .weak(),
            );
        }
    }

    fn plots(&mut self, ui: &mut egui::Ui) {
        // The panel keeps the size of its contents: fill it, also before the first result.
        ui.set_min_size(ui.available_size());
        match &self.outcome {
            None => {
                ui.weak("The plots appear when the run has finished.");
            }
            Some(o) => self.view.plots_ui(ui, o),
        }
    }

    fn canvas(&mut self, ui: &mut egui::Ui) {
        let (full, _) = ui.allocate_exact_size(ui.available_size(), Sense::hover());
        let ppp = ui.ctx().pixels_per_point();
        ui::probe::record(ui.ctx(), ui::probe::MODE_CANVAS, full);
        let Some(outcome) = self.outcome.clone() else {
            let rect = full;
            ui.painter().rect_filled(rect, 0.0, colour32(PAPER));
            let text = match self.error {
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
        let (rect, space) = self.view.own_canvas(ui, full, &outcome, &self.params);
        self.shown_space = space;
        let resp = ui.interact(
            rect,
            egui::Id::unique(("mode_canvas", V::Mode::KEY)),
            Sense::click_and_drag(),
        );
        let mut scene = self
            .view
            .scene(&outcome, &self.params, self.error.is_some());
        let camera = navigate(ui, &resp, rect, &mut self.camera, |vp| {
            fit_camera(&scene, vp)
        });
        if resp.clicked()
            && !resp.double_clicked()
            && let Some(pos) = resp.interact_pointer_pos()
        {
            let p = world_at(&camera, rect, ppp, pos);
            if self.click([f64::from(p.x), f64::from(p.y)]) {
                // Keep the view where it is while the new result comes in.
                self.camera = Some(camera);
            }
        }
        if let Some(pos) = resp.hover_pos() {
            let p = world_at(&camera, rect, ppp, pos);
            let p = [f64::from(p.x), f64::from(p.y)];
            if self.view.hovers(&outcome, p) {
                resp.clone()
                    .on_hover_ui_at_pointer(|ui| self.view.hover_ui(ui, &outcome, p));
            }
        }
        scene.camera = camera.with_viewport(viewport_for_rect(rect, ppp));
        let scene = Arc::new(scene);
        self.shown = Some(Arc::clone(&scene));
        ui.painter()
            .add(CanvasCallback::paint_callback(rect, ppp, scene));
        let shown = camera.with_viewport(viewport_for_rect(rect, ppp));
        let to_screen = |p: [f64; 2]| {
            let px = shown.world_to_screen(glam::Vec2::new(p[0] as f32, p[1] as f32));
            rect.min + Vec2::new(px.x, px.y) / ppp
        };
        self.view
            .overlay(&ui.painter_at(rect), &to_screen, &outcome, &self.params);
        // The narrow layout's canvas is small: its legend is in the column below it.
        if !ui::layout::is_narrow(ui.ctx()) {
            paint_rows(ui, full, &self.view.legend(&outcome));
        }
        // The hint on a pale ground, so that no part of the scene (the 3-D arm's post)
        // hides it.
        let painter = ui.painter_at(full);
        let hint = self.view.canvas_hint();
        let hint = if ui::layout::is_narrow(ui.ctx()) {
            touch_hint(hint)
        } else {
            hint.to_string()
        };
        let galley = painter.layout(
            hint,
            FontId::proportional(11.0),
            Color32::from_gray(110),
            full.width() - 20.0,
        );
        let at = Pos2::new(full.min.x + 10.0, full.max.y - 8.0 - galley.size().y);
        painter.rect_filled(
            egui::Rect::from_min_size(at, galley.size()).expand(2.0),
            2.0,
            Color32::from_rgba_unmultiplied(255, 255, 255, 200),
        );
        painter.galley(at, galley, Color32::from_gray(110));
    }

    fn status(&self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.label(V::Mode::LABEL);
            ui.separator();
            if self.is_running() {
                ui.label("running…");
            } else if self.outcome.is_some() {
                ui.label("done");
            } else {
                ui.weak("no result yet");
            }
            if let Some(e) = &self.error {
                ui.separator();
                ui.colored_label(ui::ERROR, e);
            }
        });
    }

    fn compact(&mut self, ui: &mut egui::Ui) {
        if self.view.compact_ui(ui, &mut self.params, &mut self.note) {
            ui.ctx().request_repaint();
        }
        if self.is_running() {
            self.running_ui(ui);
        }
        if let Some(e) = &self.error {
            ui.colored_label(ui::ERROR, egui::RichText::new(e).small());
        }
        ui::show_note(ui, &self.note);
    }

    fn summary(&mut self, ui: &mut egui::Ui) {
        if let Some(o) = &self.outcome {
            ui.scope(|ui| crate::app::legend::rows_ui(ui, &self.view.legend(o)));
            egui::CollapsingHeader::new("Results")
                .id_salt(("mode_results_narrow", V::Mode::KEY))
                .default_open(false)
                .show(ui, |ui| self.view.summary_ui(ui, o));
        }
    }

    fn runs(&self) -> u64 {
        self.submitted()
    }

    fn update(&mut self, base: &Settings, now: f64, pointer_down: bool) {
        let changed = self
            .submitted
            .as_ref()
            .is_none_or(|(_, b, p)| **b != *base || V::MODE.needs_rerun(&self.params, p));
        if changed && self.throttle.due(now, pointer_down) {
            let id = self.submitted() + 1;
            let params = self.params.clone();
            self.runner().send(JobCommand::Submit {
                id,
                base: Box::new(base.clone()),
                params,
            });
            self.submitted = Some((id, Box::new(base.clone()), self.params.clone()));
            self.throttle.sent(now);
        }
    }

    fn is_busy(&self) -> bool {
        self.runner.as_ref().is_some_and(|r| r.is_busy()) || self.is_running()
    }

    fn has_result(&self) -> bool {
        self.outcome.is_some()
    }

    fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    fn timing(&self) -> Option<[f64; 2]> {
        self.outcome.as_ref().and_then(|o| self.view.timing(o))
    }

    fn default_scene(&self, base: &Settings, viewport: UVec2) -> Result<Scene, String> {
        // The picture of the defaults: a fresh view's, whatever this one shows.
        let view = V::default();
        let params = view.snapshot_params(base);
        let outcome = V::MODE.compute(base, &params).map_err(|e| e.to_string())?;
        Ok(with_camera(
            view.scene(&outcome, &params, false),
            None,
            viewport,
        ))
    }

    fn take_request(&mut self) -> Option<ModeRequest> {
        self.request.take()
    }

    fn export_scene(&self) -> Option<Arc<Scene>> {
        self.shown.clone()
    }

    fn export_space_scene(&self) -> Option<Arc<SpaceScene>> {
        self.shown_space.clone()
    }

    fn export_csv(&self) -> Option<(String, CsvText<'_>)> {
        let o = self.outcome.as_ref()?;
        let table = self.view.table_csv()?;
        Some((
            format!("bernstein-{}.csv", V::Mode::KEY),
            Box::new(move || table(&self.params, o)),
        ))
    }

    fn link_params(&self) -> Option<String> {
        self.view.params_link(&self.params)
    }

    fn set_link_params(&mut self, link: &str) -> bool {
        match self.view.params_from_link(link) {
            Some(p) => {
                self.params = p;
                true
            }
            None => {
                // Said where it shows: in the mode the link opened.
                let cut: String = if link.chars().count() > 40 {
                    link.chars().take(40).chain("…".chars()).collect()
                } else {
                    link.to_string()
                };
                self.note = Some(format!(
                    "the link's parameters `{cut}` for this mode were not understood; \
                     its defaults are shown"
                ));
                false
            }
        }
    }
}

/// A canvas hint as a touch screen's user does it: a tap for a click, a pinch for the
/// wheel, a long press for a hover.
pub fn touch_hint(hint: &str) -> String {
    hint.replace("double-click", "double-tap")
        .replace("click", "tap")
        .replace("wheel", "pinch")
        .replace("hover", "long press")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::modes::reach::ReachView;

    #[test]
    fn a_touch_hint_says_tap_and_pinch() {
        assert_eq!(
            touch_hint("click: move the target · drag: pan · wheel: zoom · double-click: fit"),
            "tap: move the target · drag: pan · pinch: zoom · double-tap: fit"
        );
    }
    use crate::sim::task::presets;

    #[test]
    fn a_link_the_mode_cannot_read_is_noted_in_the_mode() {
        let s = presets::paper();
        let mut m = JobView::<ReachView>::new(&s, false);
        let before = m.params.clone();
        assert!(!ModeView::set_link_params(&mut m, "nonsense,1,2"));
        assert_eq!(m.params, before);
        assert!(
            m.note
                .as_deref()
                .is_some_and(|n| n.contains("not understood"))
        );
    }

    #[test]
    fn a_mode_runs_once_per_change_and_a_bad_target_keeps_the_result() {
        let s = presets::paper();
        let mut m = JobView::<ReachView>::new(&s, false);
        // No runner until the mode has work: a mode never opened costs no thread.
        m.poll();
        assert!(!m.has_runner() && !m.is_busy());
        m.update(&s, 0.0, false);
        assert!(m.has_runner() && m.is_running());
        m.poll();
        assert!(!m.is_running());
        let first = m.submitted();
        // Nothing changed: no new run.
        m.update(&s, 1.0, false);
        assert_eq!(m.submitted(), first);
        // An unreachable target: the error is noted, the result stays.
        m.params.target = [0.0, 5.0];
        m.update(&s, 2.0, false);
        m.poll();
        assert!(m.outcome().is_some());
        assert!(
            m.error().is_some_and(|e| e.contains("reach.target")),
            "{:?}",
            m.error()
        );
        // While dragging, changes within the throttle interval wait.
        m.params.target = [0.0, 0.3];
        m.update(&s, 2.1, true);
        assert_eq!(m.submitted(), first + 1);
        m.update(&s, 2.3, true);
        assert_eq!(m.submitted(), first + 2);
        m.poll();
        assert!(m.error().is_none());
        // The learning settings feed the modes too.
        let mut s2 = s.clone();
        s2.task.initial_posture_deg[0] += 2.0;
        m.update(&s2, 3.0, false);
        assert_eq!(m.submitted(), first + 3);
    }
}
