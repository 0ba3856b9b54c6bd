//! The layout of a frame's panels: keyboard shortcuts, the left panel (trials, gains,
//! arm), the plots, the canvas and the status bar.

use egui::{Key, Modifiers};

use super::canvas::{self, CanvasContent};
use super::{BernsteinApp, MAX_CANVAS_PATHS, MAX_PLOT_TRIALS};
use crate::ui::{self, trials::TrialsAction, trials::TrialsInfo};
use crate::view::CanvasInput;

impl BernsteinApp {
    /// Keyboard shortcuts, when no widget has the keyboard focus.
    pub(super) fn shortcuts(&mut self, ctx: &egui::Context) {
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

    pub(super) fn left_panel(&mut self, ui: &mut egui::Ui) {
        egui::ScrollArea::vertical()
            .auto_shrink([false, false])
            .show(ui, |ui| {
                ui.heading("Bernstein");
                ui.label(
                    egui::RichText::new(
                        "A 4-joint arm learns to write α by task-space iterative learning \
                         (Arimoto, Sekimoto, Tahara 2010).",
                    )
                    .small(),
                );
                let copy = ui
                    .small_button("Copy link")
                    .on_hover_text("Copy a link that reopens the app with these settings (web: the page URL; native: its # part)");
                if copy.clicked() {
                    ui.ctx().copy_text(super::share_link(&self.settings, self.modes.mode));
                }
                ui.separator();
                let info = TrialsInfo {
                    trials: self.history.len(),
                    queued: self.queued,
                    duration: self.duration(),
                    can_run: self.loaded.is_some(),
                };
                let actions = egui::CollapsingHeader::new("Trials")
                    .id_salt("trials_panel")
                    .default_open(true)
                    .show(ui, |ui| ui::trials::show(ui, &mut self.trials_ui, &info))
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
                        changed |= ui::gains::show(ui, &mut self.settings, &mut self.gains_ui);
                    });
                egui::CollapsingHeader::new("Arm and task")
                    .id_salt("arm_panel")
                    .default_open(true)
                    .show(ui, |ui| {
                        changed |= ui::arm::show(ui, &mut self.settings, &mut self.arm_ui);
                    });
                if changed {
                    self.dirty = true;
                }
            });
    }

    pub(super) fn duration(&self) -> f64 {
        self.loaded
            .as_ref()
            .map_or(self.settings.task.duration, |l| l.experiment.duration())
    }

    pub(super) fn plots_panel(&mut self, ui: &mut egui::Ui) {
        let sel = self.trials_ui.selected;
        let record = self.history.record_at_or_before(sel.max(1)).cloned();
        let record = record.filter(|_| sel > 0);
        let over = self.history.records_up_to(sel, MAX_PLOT_TRIALS);
        let ideal = self.loaded.as_ref().and_then(|l| l.ideal.as_ref().ok());
        let data = ui::plots::PlotData {
            metrics: self.history.metrics(),
            selected: sel,
            record: record.as_deref(),
            over_trials: &over,
            ideal: ideal.map(|a| a.as_ref()),
            time: self.trials_ui.time,
        };
        ui::plots::show(ui, &mut self.plots_ui, &data);
    }

    pub(super) fn canvas_panel(&mut self, ui: &mut egui::Ui) {
        let sel = self.trials_ui.selected;
        let Some(loaded) = &self.loaded else {
            canvas::show(ui, &mut self.canvas, None);
            return;
        };
        let paths = self.history.paths_up_to(sel, MAX_CANVAS_PATHS);
        let animated = self.history.record(sel).cloned();
        let content = CanvasContent {
            input: CanvasInput {
                experiment: &loaded.experiment,
                ideal: loaded.ideal.as_ref().ok().map(|a| a.as_ref()),
                paths: &paths,
                animated: animated.as_deref(),
                time: self.trials_ui.time,
            },
            trials: self.history.len(),
        };
        canvas::show(ui, &mut self.canvas, Some(content));
    }

    pub(super) fn status_bar(&self, ui: &mut egui::Ui) {
        let latest = self.history.metrics().last();
        ui::status::show(
            ui,
            &ui::status::StatusInfo {
                trials: self.history.len(),
                latest,
                worker: self.worker_state(),
                error: self.error.as_deref(),
                notes: &self.notes,
            },
        );
    }
}
