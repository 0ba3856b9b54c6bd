//! The status bar: trial k, the last RMS and maximum endpoint errors, what the runner is
//! doing, and simulation errors in words.

use crate::sim::TrialMetrics;

use crate::ui::{ERROR, WARN, mm};

/// What the runner is doing, as far as the app knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunnerState {
    Idle,
    /// A Load was sent; its answer has not arrived.
    Loading,
    /// Trials are queued (the number still to come).
    Learning(usize),
}

/// Everything the status bar shows.
#[derive(Debug, Clone)]
pub struct StatusInfo<'a> {
    pub trials: usize,
    pub latest: Option<&'a TrialMetrics>,
    pub runner: RunnerState,
    /// The last simulation error (a failed trial or refused settings).
    pub error: Option<&'a str>,
    /// Notes of lesser weight (e.g. "no ideal signal").
    pub notes: &'a [String],
}

pub fn show(ui: &mut egui::Ui, s: &StatusInfo<'_>) {
    ui.horizontal_wrapped(|ui| {
        ui.label(format!("trial k = {}", s.trials));
        ui.separator();
        match s.latest {
            Some(m) => {
                ui.label(format!(
                    "RMS |x − x_d| = {}   max = {}",
                    mm(m.rms_pos_err),
                    mm(m.max_pos_err)
                ));
                if let Some(v) = m.rms_v_err {
                    ui.label(format!("RMS |v_k − v_d| = {v:.3} N"));
                }
            }
            None => {
                ui.weak("no trial yet");
            }
        }
        ui.separator();
        match s.runner {
            RunnerState::Idle => ui.label("idle"),
            RunnerState::Loading => ui.label("loading settings…"),
            RunnerState::Learning(n) => ui.label(format!("learning: {n} queued")),
        };
        for n in s.notes {
            ui.separator();
            ui.colored_label(WARN, n);
        }
        if let Some(e) = s.error {
            ui.separator();
            ui.colored_label(ERROR, e);
        }
    });
}
