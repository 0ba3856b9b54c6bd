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

/// Most notes the status bar shows; the rest are counted.
pub const MAX_NOTES: usize = 3;
/// Longest note shown [characters]; a longer one is cut with "…".
pub const MAX_NOTE_CHARS: usize = 120;

/// The notes to show, each once, one line and cut to [`MAX_NOTE_CHARS`], at most
/// [`MAX_NOTES`], and how many more there are.
pub fn few_notes(notes: &[String]) -> (Vec<String>, usize) {
    let mut seen: Vec<String> = Vec::new();
    for n in notes {
        let line: String = n.split_whitespace().collect::<Vec<_>>().join(" ");
        let line = if line.chars().count() > MAX_NOTE_CHARS {
            line.chars()
                .take(MAX_NOTE_CHARS - 1)
                .chain("…".chars())
                .collect()
        } else {
            line
        };
        if !seen.contains(&line) {
            seen.push(line);
        }
    }
    let more = seen.len().saturating_sub(MAX_NOTES);
    seen.truncate(MAX_NOTES);
    (seen, more)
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
        let (shown, more) = few_notes(s.notes);
        for n in shown {
            ui.separator();
            ui.colored_label(WARN, n);
        }
        if more > 0 {
            ui.separator();
            ui.colored_label(WARN, format!("and {more} more"));
        }
        if let Some(e) = s.error {
            ui.separator();
            ui.colored_label(ERROR, e);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn notes_are_shown_once_each_cut_and_counted() {
        let mut notes: Vec<String> = (0..300)
            .map(|i| format!("ignored unknown link setting `k{i}`"))
            .collect();
        notes.push("x".repeat(100_000));
        notes.push(notes[0].clone());
        let (shown, more) = few_notes(&notes);
        assert_eq!(shown.len(), MAX_NOTES);
        assert_eq!(more, 301 - MAX_NOTES);
        let (long, _) = few_notes(&notes[300..301]);
        assert_eq!(long[0].chars().count(), MAX_NOTE_CHARS);
        assert!(long[0].ends_with('…'));
        let (twice, more) = few_notes(&[notes[0].clone(), notes[0].clone()]);
        assert_eq!((twice.len(), more), (1, 0));
    }
}
