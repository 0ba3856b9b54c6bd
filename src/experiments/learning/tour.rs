//! The greeting of a first open: the paper's trials, learnt in the background, played one
//! after another — trial 1's wobbly path first, then each trial closer to α — until the
//! last, or until the user takes over (selects a trial, steps, changes a setting).

/// What the tour shows next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TourStep {
    /// No trial has arrived yet.
    Wait,
    /// Show trial k (from its start when it changed).
    Show(usize),
    /// Over: the last trial was played, or the user chose another.
    Done,
}

/// The tour's state.
#[derive(Debug, Clone, PartialEq)]
pub struct Tour {
    last: usize,
    showing: usize,
    prev_time: f64,
}

impl Tour {
    /// A tour of trials 1 ..= `last`.
    pub fn new(last: usize) -> Self {
        Tour {
            last: last.max(1),
            showing: 0,
            prev_time: 0.0,
        }
    }

    /// The next step, given the trials received so far, the animation time within the
    /// trial shown (it falls back to 0 when the trial has been played to its end) and the
    /// trial the user has selected.
    pub fn step(&mut self, received: usize, time: f64, selected: usize) -> TourStep {
        if self.showing == 0 {
            if received == 0 {
                return TourStep::Wait;
            }
            self.showing = 1;
            self.prev_time = 0.0;
            return TourStep::Show(1);
        }
        if selected != self.showing {
            return TourStep::Done;
        }
        let wrapped = time < self.prev_time;
        self.prev_time = time;
        if wrapped {
            if self.showing >= self.last {
                return TourStep::Done;
            }
            // The next trial, once it has arrived (else the current one again).
            self.showing = (self.showing + 1).min(received.max(1));
        }
        TourStep::Show(self.showing)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trials_play_in_turn_and_the_tour_ends_after_the_last() {
        let mut t = Tour::new(3);
        assert_eq!(t.step(0, 0.0, 0), TourStep::Wait);
        assert_eq!(t.step(1, 0.0, 0), TourStep::Show(1));
        assert_eq!(t.step(2, 1.0, 1), TourStep::Show(1));
        // Trial 1 played to its end: trial 2.
        assert_eq!(t.step(2, 0.1, 1), TourStep::Show(2));
        assert_eq!(t.step(2, 1.5, 2), TourStep::Show(2));
        // Trial 3 has not arrived: trial 2 again.
        assert_eq!(t.step(2, 0.2, 2), TourStep::Show(2));
        assert_eq!(t.step(3, 1.0, 2), TourStep::Show(2));
        assert_eq!(t.step(3, 0.0, 2), TourStep::Show(3));
        assert_eq!(t.step(3, 1.9, 3), TourStep::Show(3));
        assert_eq!(t.step(3, 0.1, 3), TourStep::Done);
    }

    #[test]
    fn choosing_another_trial_ends_the_tour() {
        let mut t = Tour::new(10);
        assert_eq!(t.step(4, 0.0, 0), TourStep::Show(1));
        assert_eq!(t.step(4, 0.5, 3), TourStep::Done);
    }
}
