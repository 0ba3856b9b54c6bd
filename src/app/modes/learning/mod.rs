//! The app side of Learning (α): the trials panel (step, run, reset, the trial shown and
//! its animation), the gains and the arm, the canvas of every trial's endpoint path and
//! the animated arm, the error-per-trial and v_k vs v_d plots, and the status bar.
//!
//! The view never runs the simulation itself: every setting change and trial request
//! becomes a [`Command`] to the learning engine on the one runner, and the view draws
//! whatever results have arrived. Each `Load` starts a new engine generation; events of
//! older generations are dropped, so a result of replaced settings never shows.

pub mod arm;
pub mod canvas;
pub mod gains;
pub mod history;
pub mod open_file;
pub mod plots;
pub mod status;
pub mod trials;
pub mod write;

use std::sync::Arc;

use egui::{Key, Modifiers};
use glam::UVec2;

use crate::app::mode_view::{CsvText, FigureExport, ModeView};
use crate::app::throttle::{LOAD_THROTTLE, Throttle};
use crate::experiments::DynMode;
use crate::experiments::learning::Learning;
use crate::experiments::learning::csv::{IDEAL_FILE, trial_file};
use crate::experiments::learning::engine::{Command, Event, LearningEngine, LearningRunner};
use crate::experiments::learning::tour::{Tour, TourStep};
use crate::figures::{self, Figure, FigureData};
use crate::render::Scene;
use crate::sim::{IdealSolution, PAPER_DOF, Session4, Settings, Setup, SimError};
use crate::view::{CanvasInput, TrialPath, ViewOptions, canvas_scene, fit_camera};
use arm::ArmUi;
use canvas::{CanvasContent, CanvasState};
use gains::GainsUi;
use history::TrialHistory;
use plots::PlotsUi;
use status::RunnerState;
use trials::{TrialsAction, TrialsInfo, TrialsUi};

/// The session the shown trials belong to.
struct Loaded {
    setup: Arc<Setup<PAPER_DOF>>,
    ideal: Result<Arc<IdealSolution<PAPER_DOF>>, SimError>,
}

/// The app's state of the learning experiment.
pub struct LearningView {
    runner: LearningRunner,
    /// Loads sent = the generation of the newest session.
    loads_sent: u64,
    loaded: Option<Loaded>,
    history: TrialHistory,
    /// Trials asked of the engine and not yet received.
    queued: usize,
    load_pending: bool,
    /// Trials to queue when the pending Load is answered.
    run_after_load: usize,
    /// How many trials re-learning aims at: kept when a re-learnt trial fails, so the
    /// next setting change tries again (and shows its error) instead of running none.
    relearn_goal: usize,
    /// Settings edited since the last Load.
    dirty: bool,
    /// Loads go out at most every [`LOAD_THROTTLE`] s while a slider is dragged.
    throttle: Throttle,
    /// T of the settings as edited (shown before a session is loaded) [s].
    edited_duration: f64,
    error: Option<String>,
    /// Notes for the status bar (e.g. about settings that could not be read).
    pub notes: Vec<String>,
    gains_ui: GainsUi,
    arm_ui: ArmUi,
    trials_ui: TrialsUi,
    plots_ui: PlotsUi,
    canvas: CanvasState,
    /// The greeting of a first open, while it plays.
    tour: Option<Tour>,
    /// Write your own: the Draw tool, a word, a file.
    pub write: write::WriteUi,
    /// A written curve was applied: learn at once when it is loaded.
    learn_written: bool,
    /// The canvas scene drawn last (for the Export menu).
    shown: Option<Arc<Scene>>,
}

/// The hint shown while the greeting plays.
pub const TOUR_HINT: &str = "The paper's first 10 trials play in turn, each closer to α. \
     Try next: drag κ or Φ on the left (it re-learns at once), or step back through the \
     trials with Shift and the left or right arrow key.";

/// Trials learned at once on a curve just drawn, typed or dropped.
pub const WRITTEN_TRIALS: usize = 10;

/// Most endpoint paths drawn on the canvas (log-spaced over the trials).
pub const MAX_CANVAS_PATHS: usize = 40;
/// Most trials in the Fig. 7 plot.
pub const MAX_PLOT_TRIALS: usize = 8;

/// The view of Learning (α) (a [`crate::app::mode_view::MakeView`]).
pub fn new_view(base: &Settings, threaded: bool) -> Box<dyn ModeView> {
    Box::new(LearningView::new(base, threaded))
}

impl LearningView {
    /// The view of `settings`, loading them at once (on a thread of its own when
    /// `threaded`, else time-sliced in the frames, one trial a frame).
    pub fn new(settings: &Settings, threaded: bool) -> Self {
        let runner = if threaded {
            LearningEngine::spawn()
        } else {
            LearningEngine::inline(1)
        };
        let advanced = matches!(
            settings.gains.learning_gain,
            crate::sim::LearningGain::Matrix(_)
        );
        let mut v = LearningView {
            runner,
            loads_sent: 0,
            loaded: None,
            history: TrialHistory::new(),
            queued: 0,
            load_pending: false,
            run_after_load: 0,
            relearn_goal: 0,
            dirty: false,
            throttle: Throttle::new(LOAD_THROTTLE),
            edited_duration: settings.task.duration,
            error: None,
            notes: Vec::new(),
            gains_ui: GainsUi {
                advanced,
                note: None,
            },
            arm_ui: ArmUi::default(),
            trials_ui: TrialsUi::default(),
            plots_ui: PlotsUi::default(),
            canvas: CanvasState::default(),
            tour: None,
            write: write::WriteUi::default(),
            learn_written: false,
            shown: None,
        };
        v.send_load(settings, 0.0);
        v
    }

    /// Learns `n` trials as soon as the settings are loaded.
    pub fn learn(&mut self, n: usize) {
        if self.load_pending {
            self.run_after_load = self.run_after_load.max(n);
        } else {
            self.run(n);
        }
    }

    /// Greets a first visit: learns `trials` trials in the background and plays them one
    /// after another from trial 1, with a hint of what to try next.
    pub fn greet(&mut self, trials: usize) {
        self.learn(trials);
        self.tour = Some(Tour::new(trials));
        self.trials_ui.playing = true;
        self.notes.push(TOUR_HINT.into());
    }

    /// The trial shown (0: none yet).
    pub fn selected(&self) -> usize {
        self.trials_ui.selected
    }

    /// Whether the greeting plays.
    pub fn is_touring(&self) -> bool {
        self.tour.is_some()
    }

    /// Ends the greeting (the user took over).
    fn end_tour(&mut self) {
        if self.tour.take().is_some() {
            self.notes.retain(|n| n != TOUR_HINT);
            self.trials_ui.follow_latest = self.trials_ui.selected == self.history.len();
        }
    }

    /// One step of the greeting, after the animation advanced.
    fn tour_step(&mut self) {
        let Some(tour) = &mut self.tour else { return };
        match tour.step(
            self.history.len(),
            self.trials_ui.time,
            self.trials_ui.selected,
        ) {
            TourStep::Wait => {}
            TourStep::Show(k) => {
                if self.trials_ui.selected != k {
                    self.trials_ui.selected = k;
                    if k == 1 {
                        self.trials_ui.time = 0.0;
                    }
                }
                self.trials_ui.follow_latest = false;
            }
            TourStep::Done => self.end_tour(),
        }
    }

    /// Trials received in the current session.
    pub fn trial_count(&self) -> usize {
        self.history.len()
    }

    /// `Load` commands sent so far (the engine generation of the newest session).
    pub fn loads_sent(&self) -> u64 {
        self.loads_sent
    }

    /// The trials kept.
    pub fn history(&self) -> &TrialHistory {
        &self.history
    }

    /// Whether trials are queued or settings are loading.
    pub fn is_learning(&self) -> bool {
        self.queued > 0 || self.load_pending || self.run_after_load > 0
    }

    /// Whether trials are queued (the engine is learning).
    pub fn has_queued(&self) -> bool {
        self.queued > 0
    }

    /// The last simulation error shown, if any.
    pub fn last_error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// The canvas camera set by panning or zooming (`None`: fitted to the experiment).
    pub fn canvas_camera(&self) -> Option<crate::render::Camera2d> {
        self.canvas.camera
    }

    /// Stops the animation at time `t` (for screenshots and tests).
    pub fn pause_at(&mut self, t: f64) {
        self.trials_ui.playing = false;
        self.trials_ui.time = t.max(0.0);
    }

    /// The trials panel state (selection, animation).
    pub fn trials_ui_mut(&mut self) -> &mut TrialsUi {
        &mut self.trials_ui
    }

    /// Whether the animation plays.
    pub fn is_playing(&self) -> bool {
        self.trials_ui.playing
    }

    pub(crate) fn send(&mut self, cmd: Command) {
        self.runner.send(cmd);
    }

    /// Starts a new session with the edited settings.
    pub(crate) fn send_load(&mut self, settings: &Settings, now: f64) {
        if self.loads_sent > 0 {
            self.end_tour();
        }
        let relearn = if self.trials_ui.relearn {
            (self.history.len() + self.queued).max(self.relearn_goal)
        } else {
            0
        };
        self.relearn_goal = relearn;
        self.run_after_load = if self.load_pending {
            self.run_after_load.max(relearn)
        } else {
            relearn
        };
        self.loads_sent += 1;
        self.send(Command::Load(Box::new(settings.clone())));
        self.load_pending = true;
        self.queued = 0;
        self.dirty = false;
        self.throttle.sent(now);
    }

    pub(crate) fn run(&mut self, n: usize) {
        if n == 0 {
            return;
        }
        self.send(Command::Run(n));
        self.queued += n;
    }

    /// Handles the runner's events; those of replaced sessions are dropped.
    pub fn poll_runner(&mut self) {
        for ev in self.runner.poll() {
            let generation = match &ev {
                Event::Loaded { generation, .. }
                | Event::LoadFailed { generation, .. }
                | Event::Trial { generation, .. }
                | Event::TrialFailed { generation, .. }
                | Event::Reset { generation }
                | Event::Idle { generation } => *generation,
            };
            if generation < self.loads_sent {
                continue;
            }
            match ev {
                Event::Loaded { setup, ideal, .. } => {
                    self.load_pending = false;
                    self.history.clear();
                    self.trials_ui.on_clear();
                    self.error = None;
                    self.notes.retain(|n| !n.starts_with("no ideal signal"));
                    if let Err(e) = &ideal {
                        self.notes.push(format!("no ideal signal: {e}"));
                    }
                    self.loaded = Some(Loaded { setup, ideal });
                    let n = std::mem::take(&mut self.run_after_load);
                    self.run(n);
                }
                Event::LoadFailed { error, .. } => {
                    self.load_pending = false;
                    self.run_after_load = 0;
                    self.error = Some(format!(
                        "settings not applied: {error}{}",
                        if self.loaded.is_some() {
                            " (the previous session is kept)"
                        } else {
                            ""
                        }
                    ));
                }
                Event::Trial { record, .. } => {
                    if self.history.push(record) {
                        self.trials_ui.on_trial(self.history.len());
                        self.error = None;
                    }
                    self.queued = self.queued.saturating_sub(1);
                }
                Event::TrialFailed { trial, error, .. } => {
                    self.queued = 0;
                    self.error = Some(format!(
                        "trial {trial} failed: {error}; the {} trial{} before it are kept",
                        self.history.len(),
                        if self.history.len() == 1 { "" } else { "s" }
                    ));
                }
                Event::Reset { .. } => {
                    self.queued = 0;
                    self.relearn_goal = 0;
                    self.history.clear();
                    self.trials_ui.on_clear();
                    self.error = None;
                }
                Event::Idle { .. } => self.queued = 0,
            }
        }
    }

    pub(crate) fn runner_state(&self) -> RunnerState {
        if self.load_pending {
            RunnerState::Loading
        } else if self.queued > 0 {
            RunnerState::Learning(self.queued)
        } else {
            RunnerState::Idle
        }
    }

    pub(crate) fn apply(&mut self, action: TrialsAction) {
        self.end_tour();
        match action {
            TrialsAction::Run(n) => self.run(n),
            TrialsAction::Reset => {
                self.send(Command::Reset);
                self.queued = 0;
            }
            TrialsAction::Cancel => self.send(Command::Cancel),
        }
    }

    /// Keyboard shortcuts, when no widget has the keyboard focus.
    pub(crate) fn shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let (prev, next, step, reset, play) = ctx.input_mut(|i| {
            let prev = i.consume_key(Modifiers::SHIFT, Key::ArrowLeft)
                | i.consume_key(Modifiers::COMMAND, Key::ArrowLeft);
            let next = i.consume_key(Modifiers::SHIFT, Key::ArrowRight)
                | i.consume_key(Modifiers::COMMAND, Key::ArrowRight);
            let step = i.consume_key(Modifiers::NONE, Key::Space)
                | i.consume_key(Modifiers::NONE, Key::ArrowRight);
            let reset = i.consume_key(Modifiers::NONE, Key::R);
            let play = i.consume_key(Modifiers::NONE, Key::P);
            (prev, next, step, reset, play)
        });
        let n = self.history.len();
        if prev {
            let k = self.trials_ui.selected.saturating_sub(1);
            self.trials_ui.select(k, n);
        }
        if next {
            let k = self.trials_ui.selected + 1;
            self.trials_ui.select(k, n);
        }
        let can_run = self.loaded.is_some();
        if step && can_run {
            self.apply(TrialsAction::Run(1));
        }
        if reset && can_run {
            self.apply(TrialsAction::Reset);
        }
        if play {
            self.trials_ui.playing = !self.trials_ui.playing;
        }
    }

    pub(crate) fn left_panel(&mut self, ui: &mut egui::Ui, settings: &mut Settings) {
        if self.tour.is_some() {
            let mut stop = false;
            ui.horizontal_wrapped(|ui| {
                ui.label(
                    egui::RichText::new("Playing the paper's trials in turn")
                        .small()
                        .strong(),
                );
                stop = ui.small_button("stop").clicked();
                #[cfg(target_arch = "wasm32")]
                if ui
                    .small_button("don't play on open")
                    .on_hover_text("Open on a still arm next time (kept in this browser)")
                    .clicked()
                {
                    crate::app::page::set_tour_on_open(false);
                    stop = true;
                }
            });
            if stop {
                self.end_tour();
            }
        }
        let info = TrialsInfo {
            trials: self.history.len(),
            queued: self.queued,
            duration: self.duration(),
            can_run: self.loaded.is_some(),
        };
        let actions = egui::CollapsingHeader::new("Trials")
            .id_salt("trials_panel")
            .default_open(true)
            .show(ui, |ui| trials::show(ui, &mut self.trials_ui, &info))
            .body_returned
            .unwrap_or_default();
        for a in actions {
            self.apply(a);
        }
        let mut changed = false;
        egui::CollapsingHeader::new("Gains")
            .id_salt("gains_panel")
            .default_open(true)
            .show(ui, |ui| {
                changed |= gains::show(ui, settings, &mut self.gains_ui);
            });
        egui::CollapsingHeader::new("Arm and task")
            .id_salt("arm_panel")
            .default_open(true)
            .show(ui, |ui| {
                changed |= arm::show(ui, settings, &mut self.arm_ui);
            });
        // Last, below the fold of the paper's layout.
        egui::CollapsingHeader::new("Write your own")
            .id_salt("write_panel")
            .default_open(true)
            .show(ui, |ui| {
                if write::panel(ui, &mut self.write, settings) {
                    changed = true;
                    self.learn_written = true;
                }
            });
        if changed {
            self.dirty = true;
        }
    }

    pub(crate) fn duration(&self) -> f64 {
        self.loaded
            .as_ref()
            .map_or(self.edited_duration, |l| l.setup.duration())
    }

    pub(crate) fn plots_panel(&mut self, ui: &mut egui::Ui) {
        let sel = self.trials_ui.selected;
        let record = self.history.record_at_or_before(sel.max(1)).cloned();
        let record = record.filter(|_| sel > 0);
        let over = self.history.records_up_to(sel, MAX_PLOT_TRIALS);
        let ideal = self.loaded.as_ref().and_then(|l| l.ideal.as_ref().ok());
        let data = plots::PlotData {
            metrics: self.history.metrics(),
            selected: sel,
            record: record.as_deref(),
            over_trials: &over,
            ideal: ideal.map(|a| a.as_ref()),
            time: self.trials_ui.time,
        };
        plots::show(ui, &mut self.plots_ui, &data);
    }

    pub(crate) fn canvas_panel(&mut self, ui: &mut egui::Ui) {
        let sel = self.trials_ui.selected;
        let Some(loaded) = &self.loaded else {
            canvas::show(ui, &mut self.canvas, None);
            self.shown = None;
            return;
        };
        let paths = self.history.paths_up_to(sel, MAX_CANVAS_PATHS);
        let animated = self.history.record(sel).cloned();
        let content = CanvasContent {
            input: CanvasInput {
                setup: &loaded.setup,
                ideal: loaded.ideal.as_ref().ok().map(|a| a.as_ref()),
                paths: &paths,
                animated: animated.as_deref(),
                time: self.trials_ui.time,
            },
            trials: self.history.len(),
        };
        self.canvas.drawing = self.write.drawing;
        let shown = canvas::show(ui, &mut self.canvas, Some(content));
        // The canvas has a Draw toggle of its own.
        self.write.drawing = self.canvas.drawing;
        self.shown = shown.as_ref().map(|s| Arc::clone(&s.scene));
        if let Some(shown) = shown {
            self.write.canvas_input(ui, &shown);
            self.write.overlay(ui, &shown);
        }
    }

    pub(crate) fn status_bar(&self, ui: &mut egui::Ui) {
        let latest = self.history.metrics().last();
        status::show(
            ui,
            &status::StatusInfo {
                trials: self.history.len(),
                latest,
                runner: self.runner_state(),
                error: self.error.as_deref(),
                notes: &self.notes,
            },
        );
    }
}

impl ModeView for LearningView {
    fn mode(&self) -> &'static dyn DynMode {
        &Learning
    }

    fn heading(&self) -> String {
        "Bernstein".into()
    }

    fn poll(&mut self) {
        self.poll_runner();
    }

    fn begin_frame(&mut self, ctx: &egui::Context, dt: f64) {
        self.shortcuts(ctx);
        if self.animating() {
            self.trials_ui.advance(dt, self.duration());
        }
        self.tour_step();
    }

    fn panel(&mut self, ui: &mut egui::Ui, base: &mut Settings) {
        self.left_panel(ui, base);
    }

    fn plots(&mut self, ui: &mut egui::Ui) {
        self.plots_panel(ui);
    }

    fn canvas(&mut self, ui: &mut egui::Ui) {
        self.canvas_panel(ui);
    }

    fn status(&self, ui: &mut egui::Ui) {
        self.status_bar(ui);
    }

    fn update(&mut self, base: &Settings, now: f64, pointer_down: bool) {
        self.edited_duration = base.task.duration;
        if self.dirty && self.throttle.due(now, pointer_down) {
            self.send_load(base, now);
            if std::mem::take(&mut self.learn_written) {
                self.run_after_load = self.run_after_load.max(WRITTEN_TRIALS);
            }
        }
    }

    fn is_busy(&self) -> bool {
        self.is_learning()
    }

    fn wants_repaint(&self) -> bool {
        self.animating() || self.is_learning() || self.dirty || self.tour.is_some()
    }

    fn has_result(&self) -> bool {
        !self.history.is_empty()
    }

    fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// The canvas after the paper's 10 trials (or the preset's), the arm at T.
    fn default_scene(&self, base: &Settings, viewport: UVec2) -> Result<Scene, String> {
        let mut session = Session4::new(base).map_err(|e| e.to_string())?;
        session.run(10).map_err(|e| e.to_string())?;
        let setup = session.setup().clone();
        let paths: Vec<TrialPath> = session.records().iter().map(|r| TrialPath::of(r)).collect();
        let ideal = session.ideal().ok().cloned();
        let last = session.records().last().cloned();
        let input = CanvasInput {
            setup: &setup,
            ideal: ideal.as_deref(),
            paths: &paths,
            animated: last.as_deref(),
            time: setup.duration(),
        };
        let camera = fit_camera(&setup, viewport);
        Ok(canvas_scene(&input, camera, &ViewOptions::default()))
    }

    fn export_scene(&self) -> Option<Arc<Scene>> {
        self.shown.clone()
    }

    /// The per-trial metrics of the session (one row per trial).
    fn export_csv(&self) -> Option<(String, CsvText<'_>)> {
        (!self.history.is_empty()).then(|| {
            let text: CsvText<'_> =
                Box::new(|| crate::experiments::learning::csv::metrics_csv(self.history.metrics()));
            ("bernstein-trials.csv".to_string(), text)
        })
    }

    /// The time series of the trial shown and of the ideal solution (the files of
    /// `bernstein run --csv`).
    fn export_tables(&self) -> Vec<FigureExport> {
        let mut out = Vec::new();
        let sel = self.trials_ui.selected;
        if self.history.record(sel).is_some() {
            out.push(FigureExport {
                label: format!("Trial {sel} time series CSV"),
                file: trial_file(sel),
            });
        }
        if self.loaded.as_ref().is_some_and(|l| l.ideal.is_ok()) {
            out.push(FigureExport {
                label: "Ideal solution CSV".into(),
                file: IDEAL_FILE.into(),
            });
        }
        out
    }

    fn export_table(&self, file: &str) -> Option<String> {
        use crate::experiments::learning::csv::{trial_of_file, write_ideal_csv, write_trial_csv};
        let loaded = self.loaded.as_ref()?;
        let mut out = Vec::new();
        if file == IDEAL_FILE {
            let ideal = loaded.ideal.as_ref().ok()?;
            write_ideal_csv(&mut out, &loaded.setup, ideal).ok()?;
        } else {
            let k = trial_of_file(file)?;
            let record = self.history.record(k)?;
            write_trial_csv(&mut out, &loaded.setup, record).ok()?;
        }
        String::from_utf8(out).ok()
    }

    fn export_figures(&self) -> Vec<FigureExport> {
        if self.history.is_empty() || self.loaded.is_none() {
            return Vec::new();
        }
        FIGURES
            .iter()
            .map(|(label, file, _)| FigureExport {
                label: (*label).to_string(),
                file: (*file).to_string(),
            })
            .collect()
    }

    /// The paper's figures of the session: the trials the plots show (up to the trial
    /// selected, at most [`MAX_PLOT_TRIALS`]), the error of every trial up to it.
    fn export_figure(&self, file: &str) -> Option<String> {
        let (_, _, fig) = FIGURES.iter().find(|(_, f, _)| *f == file)?;
        let loaded = self.loaded.as_ref()?;
        let sel = match self.trials_ui.selected {
            0 => self.history.len(),
            k => k,
        };
        let records = self.history.records_up_to(sel, MAX_PLOT_TRIALS);
        if records.is_empty() {
            return None;
        }
        let metrics = &self.history.metrics()[..sel.min(self.history.len())];
        let data = FigureData {
            setup: &loaded.setup,
            ideal: loaded.ideal.as_ref().ok().map(|a| a.as_ref()),
            records: &records,
            metrics,
        };
        Some(figures::svg(*fig, &data))
    }
}

/// The figures of the Export menu: label, file, which.
const FIGURES: [(&str, &str, Figure); 4] = [
    (
        "Fig. 5: endpoint paths",
        "bernstein-fig5.svg",
        Figure::Paths,
    ),
    ("Fig. 6: v_k vs v_d", "bernstein-fig6.svg", Figure::Signal),
    (
        "Fig. 7: v_x over the trials",
        "bernstein-fig7.svg",
        Figure::SignalOverTrials,
    ),
    (
        "Endpoint error per trial",
        "bernstein-error.svg",
        Figure::Error,
    ),
];

impl LearningView {
    fn animating(&self) -> bool {
        self.trials_ui.playing && self.history.record(self.trials_ui.selected).is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::task::presets;

    #[test]
    fn the_paper_preset_loads_and_learns_inline() {
        let s = presets::paper();
        let mut v = LearningView::new(&s, false);
        v.learn(2);
        for _ in 0..10 {
            v.poll();
        }
        assert_eq!(v.trial_count(), 2);
        assert!(!v.is_learning());
        assert!(v.default_scene(&s, UVec2::new(320, 200)).is_ok());
    }

    #[test]
    fn the_greeting_plays_trial_1_then_2_and_a_choice_ends_it() {
        let s = presets::paper();
        let mut v = LearningView::new(&s, false);
        v.greet(3);
        let ctx = egui::Context::default();
        let frame = |v: &mut LearningView| {
            v.poll();
            v.begin_frame(&ctx, 0.05);
        };
        for _ in 0..5 {
            frame(&mut v);
        }
        assert_eq!(v.trial_count(), 3);
        assert!(v.is_touring() && v.notes.iter().any(|n| n == TOUR_HINT));
        assert_eq!(
            v.trials_ui.selected, 1,
            "trial 1 first, though 3 have arrived"
        );
        // T = 2 s at 0.05 s a frame (clamped to 0.1 s by the animation): trial 2 next.
        for _ in 0..40 {
            frame(&mut v);
        }
        assert_eq!(v.trials_ui.selected, 2);
        // The user picks a trial: the tour ends, the hint goes.
        v.trials_ui.select(1, 3);
        frame(&mut v);
        assert!(!v.is_touring() && !v.notes.iter().any(|n| n == TOUR_HINT));
        assert_eq!(v.trials_ui.selected, 1);
    }
}
