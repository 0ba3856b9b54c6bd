//! The eframe application: the panels of [`crate::ui`] on the left, the canvas in the
//! middle, the plots below it, a status bar at the bottom.
//!
//! The app never runs the simulation itself: every setting change and trial request
//! becomes a [`Command`] to the [`Worker`], and the app draws whatever results have
//! arrived. Each `Load` starts a new worker generation; events of older generations are
//! dropped, so a result of replaced settings never shows.
//!
//! | file | what |
//! |---|---|
//! | `app.rs` | [`BernsteinApp`], [`AppInit`]: state, worker events, layout |
//! | [`history`] | the trials kept, with bounded memory |
//! | [`canvas`] | the central canvas (paint callback, pan/zoom, legend) |
//! | `events` | commands to the worker, its events back |
//! | `layout` | the panels of a frame, keyboard shortcuts |
//! | [`automation`] | native only: `--exit-after-frames`, `--screenshot`, fps/RSS report |
//! | [`experiments`] | the other experiments as modes: jobs and their outcomes |
//! | [`runner`] | runs the modes' jobs on a thread (natively) or inline (web) |
//! | [`modes`] | the mode state and a mode's frame (panel, canvas with click, plots) |

#[cfg(not(target_arch = "wasm32"))]
pub mod automation;
pub mod canvas;
mod events;
pub mod experiments;
pub mod history;
mod layout;
pub mod modes;
pub mod runner;
#[cfg(target_arch = "wasm32")]
pub mod web_state;

use std::sync::Arc;
use std::time::Duration;

use crate::render;
use crate::sim::{Experiment, IdealSolution, PAPER_DOF, Settings, SimError, presets};
use crate::ui;
use crate::ui::trials::TrialsUi;
use crate::ui::{arm::ArmUi, gains::GainsUi, plots::PlotsUi};
use crate::worker::Worker;

use canvas::CanvasState;
use experiments::Mode;
use history::TrialHistory;
use modes::ModesState;
use runner::JobRunner;

/// Most endpoint paths drawn on the canvas (log-spaced over the trials).
pub const MAX_CANVAS_PATHS: usize = 40;
/// Most trials in the Fig. 7 plot.
pub const MAX_PLOT_TRIALS: usize = 8;
/// While a slider is dragged, settings are sent at most this often [s].
pub const LOAD_THROTTLE: f64 = 0.25;
/// Frame interval asked for while animating or learning.
const FRAME: Duration = Duration::from_millis(16);

/// How the app starts: the settings, the worker to run them, and notes to show (e.g.
/// about settings that could not be read). [`BernsteinApp::with_trials`] learns straight
/// away.
pub struct AppInit {
    pub settings: Settings,
    /// [`Worker::spawn`] natively, [`Worker::inline`] on the web.
    pub worker: Worker,
    pub notes: Vec<String>,
}

impl AppInit {
    pub fn new(settings: Settings, worker: Worker) -> Self {
        Self {
            settings,
            worker,
            notes: Vec::new(),
        }
    }

    /// The paper's preset on a worker thread.
    pub fn paper() -> Self {
        Self::new(presets::paper(), Worker::spawn())
    }
}

/// A link that reproduces `settings` (and the mode, unless it is Learning): the page URL
/// with the settings in its fragment on the web, the fragment alone natively (append it
/// to the web app's address).
pub fn share_link(settings: &Settings, mode: Mode) -> String {
    let frag = fragment(settings, mode);
    #[cfg(target_arch = "wasm32")]
    {
        web_state::share_link(&frag)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        format!("#{frag}")
    }
}

/// The URL fragment (without `#`) of the settings and the mode.
pub fn fragment(settings: &Settings, mode: Mode) -> String {
    crate::urlstate::with_mode(
        crate::urlstate::to_fragment(settings),
        (mode != Mode::Learning).then(|| mode.key()),
    )
}

/// The session the shown trials belong to.
struct Loaded {
    experiment: Arc<Experiment<PAPER_DOF>>,
    ideal: Result<Arc<IdealSolution<PAPER_DOF>>, SimError>,
}

/// The application.
pub struct BernsteinApp {
    worker: Worker,
    /// Loads sent = the generation of the newest session.
    loads_sent: u64,
    /// Settings as edited in the panels.
    settings: Settings,
    loaded: Option<Loaded>,
    history: TrialHistory,
    /// Trials asked of the worker and not yet received.
    queued: usize,
    load_pending: bool,
    /// Trials to queue when the pending Load is answered.
    run_after_load: usize,
    /// How many trials re-learning aims at: kept when a re-learnt trial fails, so the
    /// next setting change tries again (and shows its error) instead of running none.
    relearn_goal: usize,
    /// Settings edited since the last Load.
    dirty: bool,
    last_load_time: f64,
    error: Option<String>,
    notes: Vec<String>,
    gains_ui: GainsUi,
    arm_ui: ArmUi,
    trials_ui: TrialsUi,
    plots_ui: PlotsUi,
    canvas: CanvasState,
    /// The other experiments (Reaching, Geodesic, Variability, Contrast).
    modes: ModesState,
    frames: u64,
    #[cfg(not(target_arch = "wasm32"))]
    automation: Option<automation::Automation>,
}

impl BernsteinApp {
    /// Installs our renderer in eframe's wgpu state and loads `init.settings`.
    pub fn new(cc: &eframe::CreationContext<'_>, init: AppInit) -> Self {
        match &cc.wgpu_render_state {
            Some(rs) => render::register(rs),
            None => log::error!("no wgpu render state: the canvas cannot be drawn"),
        }
        cc.egui_ctx.set_theme(egui::Theme::Light);
        Self::from_init(init)
    }

    /// The app without any graphics context (the caller registers the renderer).
    pub fn from_init(init: AppInit) -> Self {
        let advanced = matches!(
            init.settings.gains.learning_gain,
            crate::sim::LearningGain::Matrix(_)
        );
        // The modes' runs go where the learning trials go: a thread, or inline.
        let runner = if init.worker.is_threaded() {
            JobRunner::spawn()
        } else {
            JobRunner::inline()
        };
        let modes = ModesState::new(&init.settings, runner);
        let mut app = Self {
            worker: init.worker,
            loads_sent: 0,
            settings: init.settings,
            loaded: None,
            history: TrialHistory::new(),
            queued: 0,
            load_pending: false,
            run_after_load: 0,
            relearn_goal: 0,
            dirty: false,
            last_load_time: f64::NEG_INFINITY,
            error: None,
            notes: init.notes,
            gains_ui: GainsUi {
                advanced,
                note: None,
            },
            arm_ui: ArmUi::default(),
            trials_ui: TrialsUi::default(),
            plots_ui: PlotsUi::default(),
            canvas: CanvasState::default(),
            modes,
            frames: 0,
            #[cfg(not(target_arch = "wasm32"))]
            automation: None,
        };
        app.send_load(0.0);
        app
    }

    /// Learns `n` trials as soon as the settings are loaded.
    pub fn with_trials(mut self, n: usize) -> Self {
        if self.load_pending {
            self.run_after_load = self.run_after_load.max(n);
        } else {
            self.run(n);
        }
        self
    }

    /// Native: exit, screenshot and report as the CLI asked.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn with_automation(mut self, a: automation::Automation) -> Self {
        self.automation = Some(a);
        self
    }

    /// Trials received in the current session.
    pub fn trial_count(&self) -> usize {
        self.history.len()
    }

    /// `Load` commands sent so far (the worker generation of the newest session).
    pub fn loads_sent(&self) -> u64 {
        self.loads_sent
    }

    /// The settings as edited.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The trials kept.
    pub fn history(&self) -> &TrialHistory {
        &self.history
    }

    /// Whether trials are queued or settings are loading.
    pub fn is_busy(&self) -> bool {
        self.queued > 0 || self.load_pending || self.run_after_load > 0
    }

    /// The last simulation error shown, if any.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// Frames drawn so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// The canvas camera set by panning or zooming (`None`: fitted to the experiment).
    pub fn canvas_camera(&self) -> Option<render::Camera2d> {
        self.canvas.camera
    }

    /// The mode shown.
    pub fn mode(&self) -> Mode {
        self.modes.mode
    }

    /// Shows `mode` (its experiment runs if it has not yet with these settings).
    pub fn set_mode(&mut self, mode: Mode) {
        self.modes.mode = mode;
    }

    /// The other experiments: settings, results, errors.
    pub fn modes(&self) -> &ModesState {
        &self.modes
    }

    /// The other experiments, to change their settings.
    pub fn modes_mut(&mut self) -> &mut ModesState {
        &mut self.modes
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

    /// One frame, everything but the automation.
    pub fn frame(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.poll_worker();
        self.modes.poll();
        let (dt, now, pointer_down) =
            ctx.input(|i| (f64::from(i.stable_dt), i.time, i.pointer.any_down()));

        egui::Panel::top("mode_bar")
            .resizable(false)
            .show(ui, |ui| {
                ui::modes::picker(ui, &mut self.modes.mode);
            });
        if self.modes.mode == Mode::Learning {
            self.learning_frame(ui, dt, now, pointer_down);
        } else {
            self.mode_frame(ui, now, pointer_down);
        }
        self.frames += 1;
    }

    /// A frame of the learning experiment.
    fn learning_frame(&mut self, ui: &mut egui::Ui, dt: f64, now: f64, pointer_down: bool) {
        let ctx = ui.ctx().clone();
        self.shortcuts(&ctx);
        let animating =
            self.trials_ui.playing && self.history.record(self.trials_ui.selected).is_some();
        if animating {
            self.trials_ui.advance(dt, self.duration());
        }

        egui::Panel::bottom("status_bar")
            .resizable(false)
            .show(ui, |ui| self.status_bar(ui));
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(340.0)
            .min_size(260.0)
            .show(ui, |ui| self.left_panel(ui));
        egui::Panel::bottom("plots")
            .resizable(true)
            .default_size(260.0)
            .min_size(120.0)
            .show(ui, |ui| self.plots_panel(ui));
        egui::CentralPanel::no_frame().show(ui, |ui| self.canvas_panel(ui));

        if self.dirty && (!pointer_down || now - self.last_load_time >= LOAD_THROTTLE) {
            self.send_load(now);
        }
        if animating || self.is_busy() || self.dirty || self.modes.wants_repaint() {
            ctx.request_repaint_after(FRAME);
        }
    }

    /// A frame of one of the other experiments.
    fn mode_frame(&mut self, ui: &mut egui::Ui, now: f64, pointer_down: bool) {
        let ctx = ui.ctx().clone();
        egui::Panel::bottom("status_bar")
            .resizable(false)
            .show(ui, |ui| self.modes.status_bar(ui));
        egui::Panel::left("controls")
            .resizable(true)
            .default_size(340.0)
            .min_size(260.0)
            .show(ui, |ui| self.modes.left_panel(ui, &self.settings));
        egui::Panel::bottom("plots")
            .resizable(true)
            .default_size(260.0)
            .min_size(120.0)
            .show(ui, |ui| self.modes.plots_panel(ui));
        egui::CentralPanel::no_frame().show(ui, |ui| self.modes.canvas_panel(ui));
        self.modes.update(&self.settings, now, pointer_down);
        if self.modes.wants_repaint() || self.is_busy() {
            ctx.request_repaint_after(FRAME);
        }
    }
}

impl eframe::App for BernsteinApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        #[cfg(target_arch = "wasm32")]
        self.web_frame_start();
        self.frame(ui);
        #[cfg(target_arch = "wasm32")]
        self.web_frame_end(ui.ctx());
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(a) = &mut self.automation {
            let ready = !(self.queued > 0 || self.load_pending || self.run_after_load > 0);
            let learn = a.on_frame(
                ui.ctx(),
                automation::FrameInfo {
                    ready,
                    learning: self.queued > 0,
                    trials: self.history.len(),
                    error: self.error.as_deref(),
                },
            );
            if let Some(n) = learn {
                self.run(n);
            }
        }
    }
}
