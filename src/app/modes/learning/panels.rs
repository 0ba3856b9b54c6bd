//! What Learning draws: the left panel (trials, gains, arm and task, write your own), the plots, the canvas, the status bar, and its keyboard shortcuts.

use super::*;

impl LearningView {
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
            // Every press counts: fast presses within one frame each run a trial.
            let step = i.count_and_consume_key(Modifiers::NONE, Key::Space)
                + i.count_and_consume_key(Modifiers::NONE, Key::ArrowRight);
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
        if step > 0 && can_run {
            self.apply(TrialsAction::Run(step));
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
        egui::CollapsingHeader::new("Reality")
            .id_salt("reality_panel")
            .default_open(!settings.is_paper_world())
            .show(ui, |ui| {
                changed |= crate::ui::reality::show(ui, settings, &mut self.reality_ui);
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

    /// The narrow layout's compact bar: step, run 10, the trial shown (previous, next),
    /// play or pause, and the greeting's stop while it plays.
    pub(crate) fn compact_bar(&mut self, ui: &mut egui::Ui) {
        let can_run = self.loaded.is_some();
        let n = self.history.len();
        let mut actions = Vec::new();
        let step = ui.add_enabled(can_run, egui::Button::new("Step one trial"));
        crate::ui::probe::record(ui.ctx(), crate::ui::probe::STEP_BUTTON, step.rect);
        if step.clicked() {
            actions.push(TrialsAction::Run(1));
        }
        if ui
            .add_enabled(can_run, egui::Button::new("Run 10"))
            .clicked()
        {
            actions.push(TrialsAction::Run(10));
        }
        ui.add_enabled_ui(n > 0, |ui| {
            if ui.button("<").on_hover_text("Previous trial").clicked() {
                let k = self.trials_ui.selected.saturating_sub(1);
                self.trials_ui.select(k, n);
            }
            ui.label(format!("trial {} / {n}", self.trials_ui.selected));
            if ui.button(">").on_hover_text("Next trial").clicked() {
                let k = self.trials_ui.selected + 1;
                self.trials_ui.select(k, n);
            }
        });
        let play = if self.trials_ui.playing {
            "Pause"
        } else {
            "Play"
        };
        if ui
            .button(play)
            .on_hover_text("Animate the arm along the trial shown")
            .clicked()
        {
            self.trials_ui.playing = !self.trials_ui.playing;
        }
        if self.queued > 0 {
            ui.spinner();
        }
        if self.tour.is_some() && ui.button("Stop the tour").clicked() {
            self.end_tour();
        }
        for a in actions {
            self.apply(a);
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
                model_path: loaded.model_path.as_deref().map(|p| p.as_slice()),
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
