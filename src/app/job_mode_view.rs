//! What a [`JobMode`] shows in the app ([`JobModeView`]): its panel, summary, plots,
//! scene, legend and what a canvas click means, every one with a default. The generic
//! view that runs it is [`crate::app::job_view::JobView`].
//!
//! The app side of a mode is a view struct: what it keeps between frames are its fields
//! (the comparison's slider of rollouts shown, handwriting's orbit camera), and the
//! methods that draw widgets take `&mut self`; a mode that keeps nothing is a unit
//! struct. The experiment itself is `MODE`.

use std::sync::Arc;

use egui::{Pos2, Rect};
use glam::UVec2;

use crate::experiments::JobMode;
use crate::render::space::SpaceScene;
use crate::render::{Camera2d, Rgba, Scene};
use crate::sim::Settings;

/// The parameters of the experiment of view `V`.
pub type Params<V> = <<V as JobModeView>::Mode as JobMode>::Params;
/// The outcome of the experiment of view `V`.
pub type Outcome<V> = <<V as JobModeView>::Mode as JobMode>::Outcome;

/// A mode's per-trial table as CSV from its parameters and outcome (see
/// [`JobModeView::table_csv`]).
pub type TableCsv<V> = fn(&Params<V>, &Outcome<V>) -> String;

/// One row of a canvas legend: label, colour, dashed.
pub type LegendRow = (String, Rgba, bool);

/// What a [`JobMode`] shows in the app, and what its view keeps between frames (the
/// struct's fields; [`Default`] is the view a fresh app opens with). Every method has a
/// default, so a new mode can start with nothing but
/// `#[derive(Default)] struct MyView;` and
/// `impl JobModeView for MyView { type Mode = MyMode; const MODE: &'static MyMode = &MyMode; }`.
pub trait JobModeView: Default + 'static {
    /// The experiment shown.
    type Mode: JobMode;
    /// The experiment's value (its runner and the view refer to it).
    const MODE: &'static Self::Mode;

    /// The parameters the app opens with (default: the paper's, as the CLI).
    fn initial_params(&self, base: &Settings) -> Params<Self> {
        Self::MODE.default_params(base)
    }

    /// The parameters of the mode's reference image (`tests/snapshots/mode_<key>.png`):
    /// a run an unoptimised test build finishes in seconds (default: the app's).
    fn snapshot_params(&self, base: &Settings) -> Params<Self> {
        self.initial_params(base)
    }

    /// Whether the panel shows the learning settings' Reality panel (the true arm, noise,
    /// disturbances), for a mode whose point is the world (default: no).
    fn shows_reality(&self) -> bool {
        false
    }

    /// The parameter widgets; returns whether one changed. `note` shows a clamped input.
    fn params_ui(
        &mut self,
        _ui: &mut egui::Ui,
        _params: &mut Params<Self>,
        _note: &mut Option<String>,
    ) -> bool {
        false
    }

    /// The narrow layout's compact bar: the mode's main action (a button or two that
    /// start a run, e.g. one more trial); returns whether it changed `params`. Record
    /// the main button with `crate::ui::probe::MAIN_ACTION`. Nothing by default (a mode
    /// whose main action is a tap on the canvas says so in its [`JobModeView::canvas_hint`]).
    fn compact_ui(
        &mut self,
        _ui: &mut egui::Ui,
        _params: &mut Params<Self>,
        _note: &mut Option<String>,
    ) -> bool {
        false
    }

    /// The numbers of an outcome.
    fn summary_ui(&mut self, ui: &mut egui::Ui, _outcome: &Outcome<Self>) {
        ui.label("done");
    }

    /// The plots of an outcome.
    fn plots_ui(&mut self, _ui: &mut egui::Ui, _outcome: &Outcome<Self>) {}

    /// The canvas scene of an outcome (camera fitted later). `refused`: the last run with
    /// `params` failed (e.g. a target out of reach, drawn in red).
    fn scene(&self, _outcome: &Outcome<Self>, _params: &Params<Self>, _refused: bool) -> Scene {
        Scene::new(Camera2d::new(
            glam::Vec2::ZERO,
            1000.0,
            UVec2::new(800, 600),
        ))
    }

    /// The canvas legend, top left.
    fn legend(&self, _outcome: &Outcome<Self>) -> Vec<LegendRow> {
        Vec::new()
    }

    /// A click on the canvas at world point `p` [m]: returns whether it changed `params`
    /// (the default: a click means nothing).
    fn on_click(&mut self, _params: &mut Params<Self>, _p: [f64; 2]) -> bool {
        false
    }

    /// A click on the canvas at world point `p` [m] that means "learn with these
    /// settings": the settings and the trials to learn (the default: none). Asked after
    /// [`JobModeView::on_click`].
    fn learn_at(
        &self,
        _outcome: &Outcome<Self>,
        _params: &Params<Self>,
        _p: [f64; 2],
    ) -> Option<(Settings, usize)> {
        None
    }

    /// Whether the pointer over world point `p` [m] has something to show
    /// ([`JobModeView::hover_ui`], in a tooltip); the default: nothing.
    fn hovers(&self, _outcome: &Outcome<Self>, _p: [f64; 2]) -> bool {
        false
    }

    /// The tooltip of the pointer over world point `p` [m].
    fn hover_ui(&mut self, _ui: &mut egui::Ui, _outcome: &Outcome<Self>, _p: [f64; 2]) {}

    /// Text and marks over the canvas (axis labels, a colour bar's numbers), with
    /// `to_screen` from world points [m] to the painter's coordinates; nothing by default.
    fn overlay(
        &self,
        _painter: &egui::Painter,
        _to_screen: &dyn Fn([f64; 2]) -> Pos2,
        _outcome: &Outcome<Self>,
        _params: &Params<Self>,
    ) {
    }

    /// The parameters in the link (`&p=…`, without `&`, `=`, `#`, `%` or spaces), for a
    /// mode whose parameters are worth sharing (the default: none).
    fn params_link(&self, _params: &Params<Self>) -> Option<String> {
        None
    }

    /// The parameters of a link written by [`JobModeView::params_link`].
    fn params_from_link(&self, _link: &str) -> Option<Params<Self>> {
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
        &mut self,
        _ui: &mut egui::Ui,
        rect: Rect,
        _outcome: &Arc<Outcome<Self>>,
        _params: &Params<Self>,
    ) -> (Rect, Option<Arc<SpaceScene>>) {
        (rect, None)
    }

    /// An outcome's wall-clock time and the part of it spent computing [s] (see
    /// `ModeView::timing`); `None` by default.
    fn timing(&self, _outcome: &Outcome<Self>) -> Option<[f64; 2]> {
        None
    }

    /// The hint at the bottom of the canvas.
    fn canvas_hint(&self) -> &'static str {
        "drag: pan · wheel: zoom · double-click: fit"
    }
}
