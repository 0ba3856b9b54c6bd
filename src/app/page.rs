//! In the browser only: what the app asks of the page around it, with nothing of the app
//! itself: the clock, start-up marks for the page (`window.bernsteinTimes`), smoothing of
//! frame times (and what the app keeps of them, [`PageState`]), and the visitor's choices
//! kept in the browser's storage.

use wasm_bindgen::JsValue;

/// `performance.now()` [ms].
pub fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

/// An exponential moving average (the first value taken as it is).
pub fn ema(old: f64, new: f64) -> f64 {
    if old == 0.0 {
        new
    } else {
        0.9 * old + 0.1 * new
    }
}

/// Notes `performance.now()` under `name` in the page's `window.bernsteinTimes` (what the
/// start-up's time goes to: the wasm fetched and compiled, the graphics set up, the first
/// frame painted), once per name.
pub fn mark(name: &str) {
    let Some(w) = web_sys::window() else { return };
    let times = match js_sys::Reflect::get(&w, &"bernsteinTimes".into()) {
        Ok(t) if t.is_object() => t,
        _ => {
            let t: JsValue = js_sys::Object::new().into();
            let _ = js_sys::Reflect::set(&w, &"bernsteinTimes".into(), &t);
            t
        }
    };
    if js_sys::Reflect::has(&times, &name.into()).unwrap_or(true) {
        return;
    }
    let _ = js_sys::Reflect::set(&times, &name.into(), &now_ms().into());
}

/// The browser's storage key of the "play the trials on open" choice.
const TOUR_KEY: &str = "bernstein.tour-on-open";

/// Whether a first open plays the trials (unless the visitor chose not to, in this browser).
pub fn tour_on_open() -> bool {
    web_sys::window()
        .and_then(|w| w.local_storage().ok().flatten())
        .and_then(|s| s.get_item(TOUR_KEY).ok().flatten())
        .is_none_or(|v| v != "off")
}

/// Keeps the visitor's choice in the browser's storage.
pub fn set_tour_on_open(on: bool) {
    if let Some(s) = web_sys::window().and_then(|w| w.local_storage().ok().flatten()) {
        let _ = s.set_item(TOUR_KEY, if on { "on" } else { "off" });
    }
}

/// The page's address with `frag` as its fragment.
pub fn share_link(frag: &str) -> String {
    let base = web_sys::window()
        .and_then(|w| {
            let l = w.location();
            Some(format!(
                "{}{}{}",
                l.origin().ok()?,
                l.pathname().ok()?,
                l.search().ok()?
            ))
        })
        .unwrap_or_default();
    format!("{base}#{frag}")
}

/// What the app keeps of the page between frames (a field of the app): the URL fragment
/// last written and the frame times.
#[derive(Default)]
pub struct PageState {
    pub fragment: String,
    /// Smoothed interval between frames while the app repaints continuously [ms].
    pub frame_ms: f64,
    /// Smoothed time spent in our frame code [ms].
    pub cpu_ms: f64,
    /// When this frame's code started [ms].
    pub started: f64,
}
