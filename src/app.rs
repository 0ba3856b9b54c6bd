//! The eframe application: a mode picker over the modes of [`crate::experiments::registry`], and the
//! shown mode's panels — its controls on the left, its canvas in the middle, its plots
//! below it, its status at the bottom — laid out once for every mode.
//!
//! The app never runs the simulation itself: each mode's view ([`mode_view::ModeView`],
//! in the mode's file or folder under [`modes`]) sends commands to its runner and draws
//! whatever results have arrived.
//!
//! | file | what |
//! |---|---|
//! | `app.rs` | [`BernsteinApp`], [`AppInit`]: the views of the modes, the layout |
//! | [`mode_view`] | what the frame asks of every mode's view |
//! | [`job_mode_view`] | what a job mode says about itself in the app |
//! | [`job_view`] | the generic view of a job mode |
//! | [`modes`] | each mode's app side (Learning's whole view in `modes/learning/`) |
//! | [`layout`] | the wide and the narrow layout (drawer, compact bar), the top bar |
//! | [`navigate`], [`legend`], [`throttle`] | pan/zoom/fit, canvas legends, sending at most every so often |
//! | [`export`] | the Export menu: canvas PNG/SVG, figures, CSV, settings, GIF |
//! | [`automation`] | native only: `--exit-after-frames`, `--screenshot`, fps/RSS report |
//! | `page`, `web_state` | browser only: the page around the app (clock, marks, storage, link); the URL and state probe kept in step |

#[cfg(not(target_arch = "wasm32"))]
pub mod automation;
pub mod export;
pub mod frame_work;
pub mod job_mode_view;
pub mod job_view;
pub mod layout;
pub mod legend;
pub mod mode_view;
pub mod modes;
pub mod navigate;
#[cfg(target_arch = "wasm32")]
pub mod page;
pub mod throttle;
#[cfg(target_arch = "wasm32")]
pub mod web_state;

use std::any::Any;
use std::time::Duration;

use crate::experiments::registry;
use crate::render;
use crate::sim::{Settings, task::presets};
use modes::learning::LearningView;
use modes::learning::history::TrialHistory;
use modes::learning::trials::TrialsUi;

use mode_view::{ModeRequest, ModeView};

/// Trials learnt and played when the app greets a first visit.
pub const GREETING_TRIALS: usize = 10;
/// Frame interval asked for while animating or learning.
const FRAME: Duration = Duration::from_millis(16);

/// How the app starts: the settings, where the work runs, and notes to show (e.g. about
/// settings that could not be read). [`BernsteinApp::with_trials`] learns straight away.
pub struct AppInit {
    pub settings: Settings,
    /// Each mode's work on a thread of its own (natively), or time-sliced inside the
    /// frames (the web, and tests that want every step in order).
    pub threaded: bool,
    pub notes: Vec<String>,
    /// Greet a first visit: learn the paper's 10 trials and play them in turn.
    pub greet: bool,
}

impl AppInit {
    pub fn new(settings: Settings, threaded: bool) -> Self {
        Self {
            settings,
            threaded,
            notes: Vec::new(),
            greet: false,
        }
    }

    /// The paper's preset, the work on threads.
    pub fn paper() -> Self {
        Self::new(presets::paper(), true)
    }
}

/// A link that reproduces `settings`, the mode `key` and its own `params` (see
/// [`ModeView::link_params`]): the page URL with them in its fragment on the web, the
/// fragment alone natively (append it to the web app's address).
pub fn share_link(settings: &Settings, key: &str, params: Option<&str>) -> String {
    let frag = fragment(settings, key, params);
    #[cfg(target_arch = "wasm32")]
    {
        page::share_link(&frag)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        format!("#{frag}")
    }
}

/// The URL fragment (without `#`) of the settings and the mode (left out for the default
/// mode, learning), with the mode's own parameters if it shares them.
pub fn fragment(settings: &Settings, key: &str, params: Option<&str>) -> String {
    crate::urlstate::with_params(
        crate::urlstate::with_mode(
            crate::urlstate::to_fragment(settings),
            (key != registry::default_key()).then_some(key),
        ),
        params,
    )
}

/// The application: the mode picker over the registry's modes, and the shown mode's four
/// panels (left: its controls and numbers; middle: its canvas; below: its plots; bottom:
/// its status), laid out the same way for every mode.
pub struct BernsteinApp {
    /// Settings as edited in the learning panels; every mode starts from them.
    settings: Settings,
    /// One view per registered mode, in registry order (the first is learning).
    views: Vec<Box<dyn ModeView>>,
    current: usize,
    frames: u64,
    /// The Export menu.
    export: export::ExportUi,
    /// The narrow layout's drawer (the full panel) is open.
    drawer_open: bool,
    /// The last press while the drawer was open was beside it.
    drawer_press_beside: bool,
    /// The app's own style while the narrow layout's touch style is in place.
    wide_style: Option<std::sync::Arc<egui::Style>>,
    #[cfg(not(target_arch = "wasm32"))]
    automation: Option<automation::Automation>,
    /// The browser's URL fragment and frame timings as last published.
    #[cfg(target_arch = "wasm32")]
    web: page::PageState,
}

impl BernsteinApp {
    /// Installs our renderer in eframe's wgpu state and loads `init.settings`.
    pub fn new(cc: &eframe::CreationContext<'_>, init: AppInit) -> Self {
        match &cc.wgpu_render_state {
            Some(rs) => render::register(rs),
            None => log::error!("no wgpu render state: the canvas cannot be drawn"),
        }
        #[cfg(target_arch = "wasm32")]
        page::mark("renderer_made");
        cc.egui_ctx.set_theme(egui::Theme::Light);
        let mut app = Self::from_init(init);
        if let Some(rs) = &cc.wgpu_render_state {
            app = app.with_gpu(rs.device.clone(), rs.queue.clone());
        }
        app
    }

    /// Exports render on this device (eframe's, or a test's).
    pub fn with_gpu(mut self, device: wgpu::Device, queue: wgpu::Queue) -> Self {
        self.export.set_gpu(export::Gpu::new(device, queue));
        self
    }

    /// The Export menu's state (where files go, the last note).
    pub fn export_ui(&self) -> &export::ExportUi {
        &self.export
    }

    /// The Export menu's state, to change it.
    pub fn export_ui_mut(&mut self) -> &mut export::ExportUi {
        &mut self.export
    }

    /// The app without any graphics context (the caller registers the renderer).
    pub fn from_init(mut init: AppInit) -> Self {
        // Settings from outside (a link, a preset file) within what the panels accept:
        // a gain of 1e308 would not be learnt and would stretch the panel.
        let clamped = crate::app::modes::learning::gains::accept_all(&mut init.settings);
        init.notes.extend(clamped);
        let views: Vec<Box<dyn ModeView>> = crate::app::modes::views()
            .map(|v| (v.make)(&init.settings, init.threaded))
            .collect();
        let current = views
            .iter()
            .position(|v| v.mode().key() == registry::default_key())
            .unwrap_or(0);
        let mut app = Self {
            settings: init.settings,
            views,
            current,
            frames: 0,
            export: export::ExportUi::default(),
            drawer_open: false,
            drawer_press_beside: false,
            wide_style: None,
            #[cfg(not(target_arch = "wasm32"))]
            automation: None,
            #[cfg(target_arch = "wasm32")]
            web: page::PageState::default(),
        };
        app.learning_mut().notes = init.notes;
        if init.greet {
            app.learning_mut().greet(GREETING_TRIALS);
        }
        app
    }

    /// Learns `n` trials as soon as the settings are loaded.
    pub fn with_trials(mut self, n: usize) -> Self {
        self.learning_mut().learn(n);
        self
    }

    /// Native: exit, screenshot and report as the CLI asked.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn with_automation(mut self, a: automation::Automation) -> Self {
        self.automation = Some(a);
        self
    }

    /// The learning experiment's view.
    pub fn learning(&self) -> &LearningView {
        self.view_as::<LearningView>()
            .unwrap_or_else(|| unreachable!("the registry has Learning (α)"))
    }

    /// The learning experiment's view, to change it.
    pub fn learning_mut(&mut self) -> &mut LearningView {
        self.view_as_mut::<LearningView>()
            .unwrap_or_else(|| unreachable!("the registry has Learning (α)"))
    }

    /// The view of type `V` (e.g. `JobView<ReachView>`), if a mode has it.
    pub fn view_as<V: 'static>(&self) -> Option<&V> {
        self.views.iter().find_map(|v| {
            let any: &dyn Any = v.as_ref();
            any.downcast_ref::<V>()
        })
    }

    /// The view of type `V`, to change it.
    pub fn view_as_mut<V: 'static>(&mut self) -> Option<&mut V> {
        self.views.iter_mut().find_map(|v| {
            let any: &mut dyn Any = v.as_mut();
            any.downcast_mut::<V>()
        })
    }

    /// The view of the mode shown.
    pub fn current_view(&self) -> &dyn ModeView {
        self.views[self.current].as_ref()
    }

    /// The keys of the modes, in picker order.
    pub fn mode_keys(&self) -> Vec<&'static str> {
        self.views.iter().map(|v| v.mode().key()).collect()
    }

    /// Trials received in the current learning session.
    pub fn trial_count(&self) -> usize {
        self.learning().trial_count()
    }

    /// `Load` commands sent so far (the generation of the newest learning session).
    pub fn loads_sent(&self) -> u64 {
        self.learning().loads_sent()
    }

    /// The settings as edited.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The learning trials kept.
    pub fn history(&self) -> &TrialHistory {
        self.learning().history()
    }

    /// Whether learning trials are queued or settings are loading.
    pub fn is_busy(&self) -> bool {
        self.learning().is_learning()
    }

    /// The last learning error shown, if any.
    pub fn error(&self) -> Option<&str> {
        self.learning().last_error()
    }

    /// Frames drawn so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// The learning canvas camera set by panning or zooming (`None`: fitted).
    pub fn canvas_camera(&self) -> Option<render::Camera2d> {
        self.learning().canvas_camera()
    }

    /// The key of the mode shown.
    pub fn mode(&self) -> &'static str {
        self.current_view().mode().key()
    }

    /// Shows the mode `key` (its experiment runs if it has not yet with these settings);
    /// returns whether there is such a mode.
    pub fn set_mode(&mut self, key: &str) -> bool {
        match self.views.iter().position(|v| v.mode().key() == key) {
            Some(i) => {
                self.current = i;
                true
            }
            None => false,
        }
    }

    /// Stops the learning animation at time `t` (for screenshots and tests).
    pub fn pause_at(&mut self, t: f64) {
        self.learning_mut().pause_at(t);
    }

    /// The learning trials panel state (selection, animation).
    pub fn trials_ui_mut(&mut self) -> &mut TrialsUi {
        self.learning_mut().trials_ui_mut()
    }

    /// The link fragment of what is shown: the settings, the mode and its parameters.
    pub fn link_fragment(&self) -> String {
        let view = self.current_view();
        fragment(
            &self.settings,
            view.mode().key(),
            view.link_params().as_deref(),
        )
    }

    /// Gives the shown mode the parameters of a link; returns whether it took them.
    pub fn set_link_params(&mut self, link: &str) -> bool {
        self.views[self.current].set_link_params(link)
    }

    /// Does what a mode asked (see [`ModeRequest`]).
    pub fn handle(&mut self, request: ModeRequest, now: f64) {
        match request {
            ModeRequest::Learn { settings, trials } => {
                self.settings = *settings;
                let settings = self.settings.clone();
                let learning = self.learning_mut();
                learning.send_load(&settings, now);
                learning.learn(trials);
                self.set_mode(registry::default_key());
            }
        }
    }

    /// One frame, everything but the automation, painting the panels' background.
    pub fn frame(&mut self, ui: &mut egui::Ui) {
        self.frame_on(ui, false);
    }

    /// One frame; `cleared` says the window was cleared to the panels' colour
    /// ([`eframe::App::clear_color`] below), so that the panels paint no fill of their
    /// own. On a software rasteriser (the browser without a GPU) every pixel an egui
    /// shape covers is blended through a texture lookup, while the clear is a memset.
    pub fn frame_on(&mut self, ui: &mut egui::Ui, cleared: bool) {
        let panel_frame = egui::Frame::side_top_panel(ui.style());
        let panel_frame = if cleared {
            panel_frame.fill(egui::Color32::TRANSPARENT)
        } else {
            panel_frame
        };
        let ctx = ui.ctx().clone();
        for v in &mut self.views {
            v.poll();
        }
        let (dt, now, pointer_down) =
            ctx.input(|i| (f64::from(i.stable_dt), i.time, i.pointer.any_down()));

        self.export.poll();
        let narrow = self.choose_layout(ui);
        let asked = self.top_bar(ui, panel_frame, narrow);
        if let Some(what) = asked {
            let trials = self.learning().trial_count();
            self.export.apply(
                what,
                self.views[self.current].as_ref(),
                &self.settings,
                trials,
            );
        }
        self.views[self.current].begin_frame(&ctx, dt);
        if narrow {
            self.narrow_panels(ui, panel_frame);
        } else {
            self.wide_panels(ui, panel_frame);
        }
        let view = &mut self.views[self.current];
        view.update(&self.settings, now, pointer_down);
        if let Some(request) = view.take_request() {
            self.handle(request, now);
        }
        if self.export.is_busy() || self.views.iter().any(|v| v.wants_repaint()) {
            ctx.request_repaint_after(FRAME);
        }
        self.frames += 1;
    }
}

impl eframe::App for BernsteinApp {
    /// The panels' colour, opaque: the panels paint no fill of their own (see
    /// [`BernsteinApp::frame_on`]).
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        #[cfg(target_arch = "wasm32")]
        self.web_frame_start();
        self.frame_on(ui, true);
        #[cfg(target_arch = "wasm32")]
        self.web_frame_end(ui.ctx());
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(mut a) = self.automation.take() {
            let l = self.learning();
            let learn = a.on_frame(
                ui.ctx(),
                automation::FrameInfo {
                    ready: !l.is_learning(),
                    learning: l.has_queued(),
                    trials: l.trial_count(),
                    error: l.last_error(),
                },
            );
            self.automation = Some(a);
            if let Some(n) = learn {
                self.learning_mut().learn(n);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::dummy::Dummy;
    use egui_kittest::kittest::Queryable;

    #[test]
    fn a_registered_mode_is_in_the_picker_and_opens_by_its_key() {
        let mut app = BernsteinApp::from_init(AppInit::new(presets::paper(), false));
        assert_eq!(app.mode_keys(), registry::keys());
        assert!(app.mode_keys().contains(&Dummy::KEY_STR));
        assert!(app.set_mode(Dummy::KEY_STR));
        assert!(!app.set_mode("nope"));
        // Its frame lays out through the shared panels; its run goes through the runner.
        // The wide layout (the narrow one has the heading in its drawer).
        let mut h = egui_kittest::Harness::builder()
            .with_size([1280.0, 800.0])
            .build_ui_state(|ui, app: &mut BernsteinApp| app.frame(ui), app);
        h.run_steps(3);
        // In the picker and in the status bar.
        assert_eq!(h.get_all_by_label("Dummy").count(), 2);
        h.get_by_label("Bernstein: Dummy");
        h.get_by_label("Learning (α)");
        let v = h.state().current_view();
        assert!(v.has_result() && v.error().is_none(), "{:?}", v.error());
        assert_eq!(
            fragment(h.state().settings(), Dummy::KEY_STR, None),
            crate::urlstate::with_mode(
                crate::urlstate::to_fragment(&presets::paper()),
                Some("dummy")
            )
        );
    }
}
