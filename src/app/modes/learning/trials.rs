//! The trials panel: step one trial, run N, cancel, reset; the trial selector; the
//! animation (play/pause, time scrubber, speed); the re-learn toggle.
//!
//! Keyboard (when no widget has the focus): Space or → steps one trial, R resets,
//! Shift/Ctrl + ← / → selects the previous/next trial, P plays or pauses.

use crate::sim::MAX_TRIALS;

/// View and control state of the trials panel.
#[derive(Debug, Clone)]
pub struct TrialsUi {
    /// N of "Run N trials".
    pub run_n: usize,
    /// The trial shown (animated, plotted); 0 = none yet.
    pub selected: usize,
    /// Move the selection to each new trial.
    pub follow_latest: bool,
    pub playing: bool,
    /// Animation time within the trial [s].
    pub time: f64,
    /// Animation speed, × real time.
    pub speed: f64,
    /// Re-learn from scratch (as many trials as before) when a setting changes.
    pub relearn: bool,
}

impl Default for TrialsUi {
    fn default() -> Self {
        Self {
            run_n: 10,
            selected: 0,
            follow_latest: true,
            playing: true,
            time: 0.0,
            speed: 1.0,
            relearn: true,
        }
    }
}

/// What the panel needs to know.
#[derive(Debug, Clone, Copy)]
pub struct TrialsInfo {
    /// Trials received so far.
    pub trials: usize,
    /// Trials still queued in the runner.
    pub queued: usize,
    /// T of the current experiment [s].
    pub duration: f64,
    /// Whether a session exists to run trials on.
    pub can_run: bool,
}

/// What the user asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrialsAction {
    Run(usize),
    Reset,
    Cancel,
}

impl TrialsUi {
    /// Select trial k (clamped to 1..=trials); following stops unless k is the latest.
    pub fn select(&mut self, k: usize, trials: usize) {
        if trials == 0 {
            self.selected = 0;
            return;
        }
        self.selected = k.clamp(1, trials);
        self.follow_latest = self.selected == trials;
    }

    /// A new trial arrived (trials = the count including it).
    pub fn on_trial(&mut self, trials: usize) {
        if self.follow_latest || self.selected == 0 {
            self.selected = trials;
            self.follow_latest = true;
        }
    }

    /// The session was replaced or reset.
    pub fn on_clear(&mut self) {
        self.selected = 0;
        self.follow_latest = true;
        self.time = 0.0;
    }

    /// Advance the animation by `dt` seconds of real time; loops over 0..=T.
    pub fn advance(&mut self, dt: f64, duration: f64) {
        if !self.playing || duration <= 0.0 {
            return;
        }
        self.time += dt.clamp(0.0, 0.1) * self.speed;
        if self.time > duration {
            self.time = self.time.rem_euclid(duration);
        }
    }
}

/// The trials panel: what to run, the trial shown and its animation.
pub fn show(ui: &mut egui::Ui, st: &mut TrialsUi, info: &TrialsInfo) -> Vec<TrialsAction> {
    let out = run_controls(ui, st, info);
    ui.separator();
    trial_selector(ui, st, info.trials);
    animation_controls(ui, st, info.duration);
    out
}

/// Step, reset, run N, cancel and the re-learn toggle: what the user asked for.
fn run_controls(ui: &mut egui::Ui, st: &mut TrialsUi, info: &TrialsInfo) -> Vec<TrialsAction> {
    let mut out = Vec::new();
    let learning = info.queued > 0;
    ui.horizontal_wrapped(|ui| {
        let step = ui
            .add_enabled(info.can_run, egui::Button::new("Step one trial"))
            .on_hover_text(
                "Run trial k + 1 with the signal learned so far (Space or the right arrow key)",
            );
        crate::ui::probe::record(ui.ctx(), crate::ui::probe::STEP_BUTTON, step.rect);
        if step.clicked() {
            out.push(TrialsAction::Run(1));
        }
        if ui
            .add_enabled(info.can_run, egui::Button::new("Reset"))
            .on_hover_text("Forget all trials: v back to 0 (R)")
            .clicked()
        {
            out.push(TrialsAction::Reset);
        }
    });
    ui.horizontal(|ui| {
        let run = ui
            .add_enabled(info.can_run, egui::Button::new("Run"))
            .on_hover_text("Queue N more trials");
        ui.add(
            egui::DragValue::new(&mut st.run_n)
                .range(1..=MAX_TRIALS)
                .speed(1.0)
                .suffix(" trials")
                .update_while_editing(false),
        );
        if run.clicked() {
            out.push(TrialsAction::Run(st.run_n.max(1)));
        }
        if ui
            .add_enabled(learning, egui::Button::new("Cancel"))
            .on_hover_text("Drop the trials still queued")
            .clicked()
        {
            out.push(TrialsAction::Cancel);
        }
    });
    ui.checkbox(
        &mut st.relearn,
        "Re-learn from scratch when a setting changes",
    )
    .on_hover_text(
        "On: a changed setting starts a new session and runs as many trials as before. \
             Off: it starts a new session and waits for you to step.",
    );
    out
}

/// The trial shown among `n`: previous, a slider, next, and following the latest.
fn trial_selector(ui: &mut egui::Ui, st: &mut TrialsUi, n: usize) {
    ui.horizontal(|ui| {
        ui.add_enabled_ui(n > 0, |ui| {
            if ui
                .small_button("<")
                .on_hover_text("Previous trial (Shift + left arrow)")
                .clicked()
            {
                st.select(st.selected.saturating_sub(1), n);
            }
            let mut k = st.selected.max(1);
            let r = ui.add(
                egui::Slider::new(&mut k, 1..=n.max(1))
                    .text("trial shown")
                    .clamping(egui::SliderClamping::Always),
            );
            if r.changed() {
                st.select(k, n);
            }
            if ui
                .small_button(">")
                .on_hover_text("Next trial (Shift + right arrow)")
                .clicked()
            {
                st.select(st.selected + 1, n);
            }
        });
    });
    ui.checkbox(&mut st.follow_latest, "Follow the latest trial");
}

/// Play or pause, the time scrubber over 0..=`duration` [s] and the speed.
fn animation_controls(ui: &mut egui::Ui, st: &mut TrialsUi, duration: f64) {
    ui.horizontal(|ui| {
        let label = if st.playing { "Pause" } else { "Play" };
        if ui
            .button(label)
            .on_hover_text("Animate the arm along the trial shown (P)")
            .clicked()
        {
            st.playing = !st.playing;
        }
        let t_max = duration.max(1e-3);
        let mut t = st.time.min(t_max);
        if ui
            .add(
                // `Never`: with `Always` the slider rounds the value to its decimals on
                // every frame and reports that as a change (which would pause).
                egui::Slider::new(&mut t, 0.0..=t_max)
                    .clamping(egui::SliderClamping::Never)
                    .text("t")
                    .suffix(" s")
                    .fixed_decimals(2),
            )
            .changed()
        {
            st.time = t.clamp(0.0, t_max);
            st.playing = false;
        }
    });
    ui.add(
        egui::Slider::new(&mut st.speed, 0.05..=4.0)
            .clamping(egui::SliderClamping::Never)
            .logarithmic(true)
            .text("speed")
            .suffix("×")
            .max_decimals(2),
    );
    if !(st.speed.is_finite() && (0.01..=20.0).contains(&st.speed)) {
        st.speed = if st.speed.is_finite() {
            st.speed.clamp(0.01, 20.0)
        } else {
            1.0
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selection_follows_unless_moved_back() {
        let mut st = TrialsUi::default();
        st.on_trial(1);
        st.on_trial(2);
        assert_eq!(st.selected, 2);
        st.select(1, 2);
        assert!(!st.follow_latest);
        st.on_trial(3);
        assert_eq!(st.selected, 1);
        st.select(99, 3);
        assert_eq!(st.selected, 3);
        assert!(st.follow_latest);
    }

    #[test]
    fn animation_loops() {
        let mut st = TrialsUi {
            speed: 2.0,
            ..TrialsUi::default()
        };
        for _ in 0..25 {
            st.advance(0.05, 2.0);
        }
        assert!((st.time - 0.5).abs() < 1e-9, "{}", st.time);
        st.playing = false;
        st.advance(0.05, 2.0);
        assert!((st.time - 0.5).abs() < 1e-9);
    }
}
