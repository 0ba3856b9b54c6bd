//! Sending at most every so often while a slider is dragged.

/// While a slider is dragged, settings are sent at most this often [s].
pub const LOAD_THROTTLE: f64 = 0.25;

/// Sends at most every `interval` seconds while the pointer is down, at once otherwise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Throttle {
    pub interval: f64,
    last: f64,
}

impl Throttle {
    pub fn new(interval: f64) -> Self {
        Throttle {
            interval,
            last: f64::NEG_INFINITY,
        }
    }

    /// Whether a change made now may be sent.
    pub fn due(&self, now: f64, pointer_down: bool) -> bool {
        !pointer_down || now - self.last >= self.interval
    }

    pub fn sent(&mut self, now: f64) {
        self.last = now;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn throttle_sends_at_once_when_released_and_at_most_every_interval_while_dragging() {
        let mut t = Throttle::new(0.25);
        assert!(t.due(0.0, true), "the first change goes out at once");
        t.sent(0.0);
        assert!(!t.due(0.1, true));
        assert!(t.due(0.1, false), "releasing the slider sends at once");
        assert!(t.due(0.25, true));
        t.sent(0.25);
        assert!(!t.due(0.4, true));
    }
}
