//! The app side of an experiment: what the shared frame asks of every mode
//! ([`ModeView`]), and the view of a [`JobMode`] ([`JobView`]) built from the few things
//! each such mode says about itself ([`JobModeView`]: its panel, summary, plots, scene,
//! legend and what a canvas click means — every one with a default).
//!
//! A job mode runs again whenever what it would run (the learning settings it reads and
//! its own parameters) differs from what it ran last, at most every
//! [`super::LOAD_THROTTLE`] seconds while a slider is dragged.

use std::any::Any;
use std::sync::Arc;

use egui::{Align2, Color32, FontId, Pos2, Rect, Sense, Stroke, Vec2};
use glam::UVec2;

use super::canvas::{legend_box, navigate, world_at};
use crate::experiments::runner::{JobCommand, JobEngine, JobEvent, JobRunner, Runner};
use crate::experiments::{DynMode, JobMode, gravity_note};
use crate::render::colour::PAPER;
use crate::render::space::SpaceScene;
use crate::render::{Camera2d, CanvasCallback, Rgba, Scene, viewport_for_rect};
use crate::sim::Settings;
use crate::ui::{self, colour32};
use crate::view::modes::{fit_camera, with_camera};

/// What makes a CSV text when it is written (see [`ModeView::export_csv`]).
pub type CsvText<'a> = Box<dyn FnOnce() -> String + 'a>;

/// A mode's per-trial table as CSV from its parameters and outcome (see
/// [`JobModeView::table_csv`]).
pub type TableCsv<M> = fn(&<M as JobMode>::Params, &<M as JobMode>::Outcome) -> String;

/// What the frame asks of the mode shown (and, for [`ModeView::poll`], of every mode).
pub trait ModeView: Any {
    /// The experiment (key, label, blurb).
    fn mode(&self) -> &'static dyn DynMode;

    /// The heading of the left panel.
    fn heading(&self) -> String {
        format!("Bernstein: {}", self.mode().label())
    }

    /// Takes what the runner has finished (every frame, also while another mode shows).
    fn poll(&mut self);

    /// Before the panels: keyboard shortcuts, animation. `dt` is the frame time [s].
    fn begin_frame(&mut self, _ctx: &egui::Context, _dt: f64) {}

    /// The left panel below the heading, the blurb and "Copy link"; `base` are the
    /// learning settings, which only Learning edits.
    fn panel(&mut self, ui: &mut egui::Ui, base: &mut Settings);

    /// The plots below the canvas.
    fn plots(&mut self, ui: &mut egui::Ui);

    /// The canvas, in all of `ui`'s remaining space.
    fn canvas(&mut self, ui: &mut egui::Ui);

    /// The status bar's contents.
    fn status(&self, ui: &mut egui::Ui);

    /// After the panels: sends work if what the mode would run changed.
    fn update(&mut self, base: &Settings, now: f64, pointer_down: bool);

    /// Whether work is queued or running.
    fn is_busy(&self) -> bool;

    /// Whether to keep repainting (busy, animating, a change waiting).
    fn wants_repaint(&self) -> bool {
        self.is_busy()
    }

    /// Whether there is a result to show.
    fn has_result(&self) -> bool;

    /// The error of the last run, if any.
    fn error(&self) -> Option<&str>;

    /// The canvas of the mode's defaults, computed here and now, with the camera fitted
    /// to `viewport` (the per-mode snapshot test).
    fn default_scene(&self, base: &Settings, viewport: UVec2) -> Result<Scene, String>;

    /// What the mode asks of the frame since the last call (e.g. a click on a gain
    /// map's cell: learn with its gains); `None` by default.
    fn take_request(&mut self) -> Option<ModeRequest> {
        None
    }

    /// The mode's own parameters for the link (`&p=…`), if it shares them.
    fn link_params(&self) -> Option<String> {
        None
    }

    /// Takes the parameters of a link; returns whether they were understood.
    fn set_link_params(&mut self, _link: &str) -> bool {
        false
    }

    /// The canvas as last drawn (its camera and viewport as shown), for the Export menu;
    /// `None` before the first frame.
    fn export_scene(&self) -> Option<Arc<Scene>> {
        None
    }

    /// The 3-D view as last drawn (camera and viewport as shown), for the Export menu;
    /// `None` for a mode without one (the default).
    fn export_space_scene(&self) -> Option<Arc<SpaceScene>> {
        None
    }

    /// The current result's per-trial table as CSV: its file name and what makes its
    /// text (called only when it is written: the menu asks every frame it is open);
    /// `None` for a mode without one (the default).
    fn export_csv(&self) -> Option<(String, CsvText<'_>)> {
        None
    }

    /// More tables the mode can write as CSV besides [`ModeView::export_csv`] (e.g. a
    /// trial's time series): one [`FigureExport`] (label, file) each; none by default.
    fn export_tables(&self) -> Vec<FigureExport> {
        Vec::new()
    }

    /// The CSV of the table `file` named by [`ModeView::export_tables`].
    fn export_table(&self, _file: &str) -> Option<String> {
        None
    }

    /// The plots the mode can write as SVG figures ([`crate::figures`]): one
    /// [`FigureExport`] each; none by default.
    fn export_figures(&self) -> Vec<FigureExport> {
        Vec::new()
    }

    /// The SVG of the figure `file` named by [`ModeView::export_figures`].
    fn export_figure(&self, _file: &str) -> Option<String> {
        None
    }

    /// Settings as preset TOML (what "Save as preset" writes): its file name and text.
    /// The default, which every mode uses: the learning settings `base` (what
    /// `bernstein run --config` reads), named after the mode.
    fn export_settings(&self, base: &Settings) -> Result<(String, String), String> {
        crate::sim::presets::to_toml(base)
            .map(|t| (format!("bernstein-{}.toml", self.mode().key()), t))
            .map_err(|e| e.to_string())
    }

    fn as_any(&self) -> &dyn Any;
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

/// What a mode asks the frame to do.
#[derive(Debug, Clone, PartialEq)]
pub enum ModeRequest {
    /// Put `settings` into the learning panels, show Learning (α) and learn `trials`
    /// trials with them.
    Learn {
        settings: Box<Settings>,
        trials: usize,
    },
}

/// A figure (or a table) of a mode in the Export menu.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FigureExport {
    /// The menu's label (e.g. "Fig. 6: v_k vs v_d").
    pub label: String,
    /// The file name (e.g. `fig6.svg`).
    pub file: String,
}

/// How a mode's view is made (see [`crate::registry::Entry`]).
pub trait NewView {
    /// The view from the learning settings; `threaded`: its runner on a thread.
    fn new_view(base: &Settings, threaded: bool) -> Box<dyn ModeView>;
}

impl<M: JobModeView> NewView for M {
    fn new_view(base: &Settings, threaded: bool) -> Box<dyn ModeView> {
        Box::new(JobView::<M>::new(M::instance(), base, threaded))
    }
}

/// One row of a canvas legend: label, colour, dashed.
pub type LegendRow = (String, Rgba, bool);

/// What a [`JobMode`] shows in the app. Every method has a default, so a new mode can
/// start with nothing but `impl JobModeView for MyMode { fn instance() ... }`.
pub trait JobModeView: JobMode + Sized {
    /// The mode's static value (its views refer to it).
    fn instance() -> &'static Self;

    /// The parameters the app opens with (default: the paper's, as the CLI).
    fn initial_params(&self, base: &Settings) -> Self::Params {
        self.default_params(base)
    }

    /// The parameter widgets; returns whether one changed. `note` shows a clamped input.
    fn params_ui(
        &self,
        _ui: &mut egui::Ui,
        _params: &mut Self::Params,
        _note: &mut Option<String>,
    ) -> bool {
        false
    }

    /// The numbers of an outcome.
    fn summary_ui(&self, ui: &mut egui::Ui, _outcome: &Self::Outcome) {
        ui.label("done");
    }

    /// The plots of an outcome.
    fn plots_ui(&self, _ui: &mut egui::Ui, _outcome: &Self::Outcome) {}

    /// The canvas scene of an outcome (camera fitted later). `refused`: the last run with
    /// `params` failed (e.g. a target out of reach, drawn in red).
    fn scene(&self, _outcome: &Self::Outcome, _params: &Self::Params, _refused: bool) -> Scene {
        Scene::new(Camera2d::new(
            glam::Vec2::ZERO,
            1000.0,
            UVec2::new(800, 600),
        ))
    }

    /// The canvas legend, top left.
    fn legend(&self, _outcome: &Self::Outcome) -> Vec<LegendRow> {
        Vec::new()
    }

    /// A click on the canvas at world point `p` [m]: returns whether it changed `params`
    /// (the default: a click means nothing).
    fn on_click(&self, _params: &mut Self::Params, _p: [f64; 2]) -> bool {
        false
    }

    /// A click on the canvas at world point `p` [m] that means "learn with these
    /// settings": the settings and the trials to learn (the default: none). Asked after
    /// [`JobModeView::on_click`].
    fn learn_at(
        &self,
        _outcome: &Self::Outcome,
        _params: &Self::Params,
        _p: [f64; 2],
    ) -> Option<(Settings, usize)> {
        None
    }

    /// Whether the pointer over world point `p` [m] has something to show
    /// ([`JobModeView::hover_ui`], in a tooltip); the default: nothing.
    fn hovers(&self, _outcome: &Self::Outcome, _p: [f64; 2]) -> bool {
        false
    }

    /// The tooltip of the pointer over world point `p` [m].
    fn hover_ui(&self, _ui: &mut egui::Ui, _outcome: &Self::Outcome, _p: [f64; 2]) {}

    /// Text and marks over the canvas (axis labels, a colour bar's numbers), with
    /// `to_screen` from world points [m] to the painter's coordinates; nothing by default.
    fn overlay(
        &self,
        _painter: &egui::Painter,
        _to_screen: &dyn Fn([f64; 2]) -> Pos2,
        _outcome: &Self::Outcome,
        _params: &Self::Params,
    ) {
    }

    /// The parameters in the link (`&p=…`, without `&`, `=`, `#`, `%` or spaces), for a
    /// mode whose parameters are worth sharing (the default: none).
    fn params_link(&self, _params: &Self::Params) -> Option<String> {
        None
    }

    /// The parameters of a link written by [`JobModeView::params_link`].
    fn params_from_link(&self, _link: &str) -> Option<Self::Params> {
        None
    }

    /// What writes the outcome's per-trial (or per-cell) table as CSV, for the Export
    /// menu; none by default.
    fn table_csv(&self) -> Option<TableCsv<Self>> {
        None
    }

    /// A canvas of the mode's own beside the 2-D scene (e.g. a 3-D view): draw into
    /// (part of) `rect`, handle its input, and return the part left for the 2-D scene and
    /// the 3-D scene drawn, if any (for the Export menu). Default: all of `rect`, no
    /// canvas of its own.
    fn own_canvas(
        &self,
        _ui: &mut egui::Ui,
        rect: Rect,
        _outcome: &Arc<Self::Outcome>,
        _params: &Self::Params,
    ) -> (Rect, Option<Arc<SpaceScene>>) {
        (rect, None)
    }

    /// The hint at the bottom of the canvas.
    fn canvas_hint(&self) -> &'static str {
        "drag: pan · wheel: zoom · double-click: fit"
    }
}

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

/// The app's state of a [`JobMode`]: its parameters, the last result and error, the run
/// in flight and the canvas camera.
pub struct JobView<M: JobModeView> {
    mode: &'static M,
    pub params: M::Params,
    outcome: Option<Arc<M::Outcome>>,
    error: Option<String>,
    runner: JobRunner<M>,
    /// The last job submitted (its number, the settings and parameters it ran with).
    submitted: Option<(u64, Box<Settings>, M::Params)>,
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
}

impl<M: JobModeView> JobView<M> {
    pub fn new(mode: &'static M, base: &Settings, threaded: bool) -> Self {
        let engine = JobEngine::new(mode);
        let runner = if threaded {
            Runner::spawn(engine, &format!("bernstein-{}", M::KEY))
        } else {
            Runner::inline(engine, 1)
        };
        JobView {
            mode,
            params: mode.initial_params(base),
            outcome: None,
            error: None,
            runner,
            submitted: None,
            answered: 0,
            progress: 0.0,
            throttle: Throttle::new(super::LOAD_THROTTLE),
            camera: None,
            note: None,
            request: None,
            shown: None,
            shown_space: None,
        }
    }

    /// The last result.
    pub fn outcome(&self) -> Option<&Arc<M::Outcome>> {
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
        let changed = self.mode.on_click(&mut self.params, p);
        if changed {
            self.note = None;
        }
        if let Some(o) = &self.outcome
            && let Some((settings, trials)) = self.mode.learn_at(o, &self.params, p)
        {
            self.request = Some(ModeRequest::Learn {
                settings: Box::new(settings),
                trials,
            });
        }
        changed
    }

    /// Jobs submitted so far.
    pub fn submitted(&self) -> u64 {
        self.submitted.as_ref().map_or(0, |s| s.0)
    }

    /// Takes the result of a run: a success replaces the outcome and clears the error, a
    /// failure keeps the outcome and sets the error.
    fn accept(&mut self, result: Result<Arc<M::Outcome>, crate::sim::SimError>) {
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

    fn legend(&self, ui: &egui::Ui, rect: Rect, outcome: &M::Outcome) {
        let rows = self.mode.legend(outcome);
        if rows.is_empty() {
            return;
        }
        let painter = ui.painter_at(rect);
        let font = FontId::proportional(12.0);
        let origin = rect.min + Vec2::new(10.0, 10.0);
        let bg = Rect::from_min_size(origin, Vec2::new(250.0, 10.0 + 16.0 * rows.len() as f32));
        legend_box(&painter, bg);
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
}

impl<M: JobModeView> ModeView for JobView<M> {
    fn mode(&self) -> &'static dyn DynMode {
        self.mode
    }

    fn poll(&mut self) {
        for ev in self.runner.poll() {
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
        let key = M::KEY;
        egui::CollapsingHeader::new("Parameters")
            .id_salt(("mode_params", key))
            .default_open(true)
            .show(ui, |ui| {
                if self.mode.params_ui(ui, &mut self.params, &mut self.note) {
                    // A typed change: show the result where the user is looking.
                    ui.ctx().request_repaint();
                }
                ui::show_note(ui, &self.note);
            });
        egui::CollapsingHeader::new("Results")
            .id_salt(("mode_results", key))
            .default_open(true)
            .show(ui, |ui| {
                if self.is_running() {
                    ui.horizontal(|ui| {
                        ui.spinner();
                        if self.progress > 0.0 {
                            ui.label(format!("running… {:.0} %", 100.0 * self.progress));
                        } else {
                            ui.label("running…");
                        }
                    });
                }
                if let Some(e) = &self.error {
                    ui.colored_label(ui::ERROR, e);
                }
                match &self.outcome {
                    None if !self.is_running() && self.error.is_none() => {
                        ui.weak("no result yet");
                    }
                    None => {}
                    Some(o) => self.mode.summary_ui(ui, o),
                }
            });
        ui.add_space(6.0);
        if let Some(note) = gravity_note(M::LEAVES_GRAVITY_OUT, base) {
            ui.label(
                egui::RichText::new(format!(
                    "The learning settings put the arm in a vertical plane; {note}."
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
    }

    fn plots(&mut self, ui: &mut egui::Ui) {
        // The panel keeps the size of its contents: fill it, also before the first result.
        ui.set_min_size(ui.available_size());
        match &self.outcome {
            None => {
                ui.weak("The plots appear when the run has finished.");
            }
            Some(o) => self.mode.plots_ui(ui, o),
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
        let (rect, space) = self.mode.own_canvas(ui, full, &outcome, &self.params);
        self.shown_space = space;
        let resp = ui.interact(
            rect,
            egui::Id::unique(("mode_canvas", M::KEY)),
            Sense::click_and_drag(),
        );
        let mut scene = self
            .mode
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
            if self.mode.hovers(&outcome, p) {
                resp.clone()
                    .on_hover_ui_at_pointer(|ui| self.mode.hover_ui(ui, &outcome, p));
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
        self.mode
            .overlay(&ui.painter_at(rect), &to_screen, &outcome, &self.params);
        self.legend(ui, full, &outcome);
        ui.painter_at(full).text(
            Pos2::new(full.min.x + 10.0, full.max.y - 8.0),
            Align2::LEFT_BOTTOM,
            self.mode.canvas_hint(),
            FontId::proportional(11.0),
            Color32::from_gray(110),
        );
    }

    fn status(&self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.label(M::LABEL);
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

    fn update(&mut self, base: &Settings, now: f64, pointer_down: bool) {
        let changed = self
            .submitted
            .as_ref()
            .is_none_or(|(_, b, p)| **b != *base || *p != self.params);
        if changed && self.throttle.due(now, pointer_down) {
            let id = self.submitted() + 1;
            self.runner.send(JobCommand::Submit {
                id,
                base: Box::new(base.clone()),
                params: self.params.clone(),
            });
            self.submitted = Some((id, Box::new(base.clone()), self.params.clone()));
            self.throttle.sent(now);
        }
    }

    fn is_busy(&self) -> bool {
        self.runner.is_busy() || self.is_running()
    }

    fn has_result(&self) -> bool {
        self.outcome.is_some()
    }

    fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    fn default_scene(&self, base: &Settings, viewport: UVec2) -> Result<Scene, String> {
        let params = self.mode.initial_params(base);
        let outcome = self
            .mode
            .compute(base, &params)
            .map_err(|e| e.to_string())?;
        Ok(with_camera(
            self.mode.scene(&outcome, &params, false),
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
        let table = self.mode.table_csv()?;
        Some((
            format!("bernstein-{}.csv", M::KEY),
            Box::new(move || table(&self.params, o)),
        ))
    }

    fn link_params(&self) -> Option<String> {
        self.mode.params_link(&self.params)
    }

    fn set_link_params(&mut self, link: &str) -> bool {
        match self.mode.params_from_link(link) {
            Some(p) => {
                self.params = p;
                true
            }
            None => false,
        }
    }

    fn as_any(&self) -> &dyn Any {
        self
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::dummy::Dummy;
    use crate::experiments::reach::Reach;
    use crate::sim::presets;

    impl JobModeView for Dummy {
        fn instance() -> &'static Self {
            &Dummy
        }
    }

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
        let mut m = JobView::new(&Reach, &s, false);
        m.update(&s, 0.0, false);
        assert!(m.is_running());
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

    #[test]
    fn a_mode_with_nothing_but_defaults_has_a_view() {
        let s = presets::paper();
        let mut v = <Dummy as NewView>::new_view(&s, false);
        assert_eq!(v.mode().key(), Dummy::KEY_STR);
        v.update(&s, 0.0, false);
        v.poll();
        assert!(v.has_result() && v.error().is_none());
        assert!(v.default_scene(&s, UVec2::new(100, 100)).is_ok());
        // Its exports: the settings, no table, no figures (nothing faked).
        assert!(v.export_csv().is_none() && v.export_figures().is_empty());
        let (file, text) = v.export_settings(&s).unwrap();
        assert_eq!(file, format!("bernstein-{}.toml", Dummy::KEY_STR));
        assert_eq!(presets::parse("x", &text).unwrap(), s);
    }
}
