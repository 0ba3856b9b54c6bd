//! What the shared frame asks of every mode's view ([`ModeView`]): its panel, canvas,
//! plots, status and exports, and how a view is made ([`MakeView`], one per line of
//! `crate::app::modes::VIEWS`). The view of a job mode is [`crate::app::job_view::JobView`].

use std::any::Any;
use std::sync::Arc;

use glam::UVec2;

use crate::experiments::DynMode;
use crate::render::Scene;
use crate::render::space::SpaceScene;
use crate::sim::Settings;

/// What makes a CSV text when it is written (see [`ModeView::export_csv`]).
pub type CsvText<'a> = Box<dyn FnOnce() -> String + 'a>;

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

    /// The narrow layout's compact bar under the canvas, in a row that wraps: the
    /// controls a visitor needs (Learning: step, run 10, the trial shown, play/pause; a
    /// job mode: its main action and its progress). Nothing by default.
    fn compact(&mut self, _ui: &mut egui::Ui) {}

    /// The narrow layout's legend and numbers above the plots (the wide layout has the
    /// legend on the canvas and the numbers in the panel). Nothing by default.
    fn summary(&mut self, _ui: &mut egui::Ui) {}

    /// The runs asked of the mode's runner so far (Learning: the sessions loaded; a job
    /// mode: the jobs submitted), for the browser test to see that a control started one.
    fn runs(&self) -> u64 {
        0
    }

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

    /// The last result's wall-clock time and the part of it spent computing [s], for a
    /// mode that keeps them (the browser test compares the two); `None` by default.
    fn timing(&self) -> Option<[f64; 2]> {
        None
    }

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
        crate::sim::task::presets::to_toml(base)
            .map(|t| (format!("bernstein-{}.toml", self.mode().key()), t))
            .map_err(|e| e.to_string())
    }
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

/// How a mode's view is made (see `crate::app::modes::VIEWS`): from the learning
/// settings; `threaded`: its runner on a thread.
pub type MakeView = fn(&Settings, bool) -> Box<dyn ModeView>;
