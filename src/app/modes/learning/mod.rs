//! The app side of Learning (α): the trials panel (step, run, reset, the trial shown and
//! its animation), the gains and the arm, the canvas of every trial's endpoint path and
//! the animated arm, the error-per-trial and v_k vs v_d plots, and the status bar.
//!
//! | file | what |
//! |---|---|
//! | this | [`LearningView`]: its state, what the frame and the tests read of it |
//! | `session` | the learning session through the engine: load, learn, the events |
//! | `tour` | the greeting of a first open: the paper's trials played in turn |
//! | `panels` | the left panel, the plots, the canvas, the status bar, the shortcuts |
//! | `view` | [`LearningView`] as a [`ModeView`]: the frame's calls and the exports |
//! | [`canvas`], [`history`], [`gains`], [`arm`], [`trials`], [`write`], [`open_file`], [`plots`], [`status`] | its canvas, trial history and panels (the Reality panel, which other modes show too, is `crate::ui::reality`) |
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
mod panels;
pub mod plots;
mod session;
pub mod status;
mod tour;
pub mod trials;
mod view;
pub mod write;

#[cfg(test)]
mod tests;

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
use crate::ui::reality::RealityUi;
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
    /// The path the true arm writes with the model's ideal signal (outside the model's world).
    model_path: Option<Arc<Vec<[f64; 2]>>>,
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
    reality_ui: RealityUi,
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
            crate::app::frame_work::inline_runner(LearningEngine::default())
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
            reality_ui: RealityUi::default(),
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

    /// The trial shown (0: none yet).
    pub fn selected(&self) -> usize {
        self.trials_ui.selected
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
}
