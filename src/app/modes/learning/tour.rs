//! The greeting of a first open: the paper's first trials learnt and played in turn, until the visitor does anything.

use super::*;

impl LearningView {
    /// Greets a first visit: learns `trials` trials in the background and plays them one
    /// after another from trial 1, with a hint of what to try next.
    pub fn greet(&mut self, trials: usize) {
        self.learn(trials);
        self.tour = Some(Tour::new(trials));
        self.trials_ui.playing = true;
        self.notes.push(TOUR_HINT.into());
    }

    /// Whether the greeting plays.
    pub fn is_touring(&self) -> bool {
        self.tour.is_some()
    }

    /// Ends the greeting (the user took over).
    pub(super) fn end_tour(&mut self) {
        if self.tour.take().is_some() {
            self.notes.retain(|n| n != TOUR_HINT);
            self.trials_ui.follow_latest = self.trials_ui.selected == self.history.len();
        }
    }

    /// One step of the greeting, after the animation advanced.
    pub(super) fn tour_step(&mut self) {
        let Some(tour) = &mut self.tour else { return };
        match tour.step(
            self.history.len(),
            self.trials_ui.time,
            self.trials_ui.selected,
        ) {
            TourStep::Wait => {}
            TourStep::Show(k) => {
                if self.trials_ui.selected != k {
                    self.trials_ui.selected = k;
                    if k == 1 {
                        self.trials_ui.time = 0.0;
                    }
                }
                self.trials_ui.follow_latest = false;
            }
            TourStep::Done => self.end_tour(),
        }
    }
}
