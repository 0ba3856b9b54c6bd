//! Wall-clock time of a run: `Instant` natively; in the browser (whose std has no clock)
//! the page's clock, given at start by the layer that knows the page ([`install`]).

#[cfg(target_arch = "wasm32")]
static PAGE_CLOCK: std::sync::OnceLock<fn() -> f64> = std::sync::OnceLock::new();

/// Gives the runs the page's clock [ms] (the first call counts); without it a run in the
/// browser measures no time.
pub fn install(now_ms: fn() -> f64) {
    #[cfg(target_arch = "wasm32")]
    let _ = PAGE_CLOCK.set(now_ms);
    #[cfg(not(target_arch = "wasm32"))]
    let _ = now_ms;
}

/// The time since a start.
pub(crate) struct Clock {
    #[cfg(not(target_arch = "wasm32"))]
    start: std::time::Instant,
    #[cfg(target_arch = "wasm32")]
    start_ms: f64,
}

impl Clock {
    pub(crate) fn start() -> Self {
        Clock {
            #[cfg(not(target_arch = "wasm32"))]
            start: std::time::Instant::now(),
            #[cfg(target_arch = "wasm32")]
            start_ms: page_ms(),
        }
    }

    /// Seconds since the start.
    pub(crate) fn seconds(&self) -> f64 {
        #[cfg(not(target_arch = "wasm32"))]
        {
            self.start.elapsed().as_secs_f64()
        }
        #[cfg(target_arch = "wasm32")]
        {
            (page_ms() - self.start_ms) * 1e-3
        }
    }
}

#[cfg(target_arch = "wasm32")]
fn page_ms() -> f64 {
    PAGE_CLOCK.get().map_or(0.0, |f| f())
}
