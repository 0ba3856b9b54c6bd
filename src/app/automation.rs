//! Native only: what `bernstein app` does unattended — close after N frames, save a
//! screenshot of the whole window first, report frame rates and memory.
//!
//! Frames are counted once the app is *ready*: the settings are loaded and the trials
//! asked for with `--trials` have arrived (or failed). The screenshot is requested on
//! frame N; eframe hands the pixels to a callback after the next frame is painted, the
//! PNG is written there, and the window is closed on the frame after that.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use egui::ViewportCommand;

/// What the CLI asked for.
#[derive(Debug, Clone, Default)]
pub struct AutomationOptions {
    /// Close the window after this many frames once ready.
    pub exit_after_frames: Option<u64>,
    /// Save the window to this PNG before closing.
    pub screenshot: Option<PathBuf>,
    /// Print frame rates (every second and a summary) and the resident memory at exit.
    pub report: bool,
    /// Trials to queue only once this many frames have been drawn (`delayed_trials`),
    /// so that the frame rate while learning is measured on a warmed-up window.
    pub learn_after_frames: u64,
    pub delayed_trials: usize,
}

/// How the unattended run ended, read by the CLI after the window closed.
#[derive(Debug, Clone, Default)]
pub struct Outcome {
    /// Lines to print (the report, the screenshot written).
    pub messages: Vec<String>,
    /// Why the run failed (screenshot not written, …).
    pub error: Option<String>,
}

/// Per-frame facts from the app.
pub struct FrameInfo<'a> {
    /// Settings loaded and no trial queued.
    pub ready: bool,
    pub learning: bool,
    pub trials: usize,
    pub error: Option<&'a str>,
}

/// Frame-rate bookkeeping: all frames, and frames while the runner learns.
#[derive(Debug, Default)]
struct FpsMeter {
    start: Option<Instant>,
    frames: u64,
    learning_frames: u64,
    learning_time: Duration,
    /// Longest frame interval while learning.
    learning_worst: Duration,
    last: Option<Instant>,
    window_start: Option<Instant>,
    window_frames: u64,
}

/// Where the screenshot callback leaves its result (a message, or why it failed).
type ScreenshotSlot = Arc<Mutex<Option<Result<String, String>>>>;

/// The automation state.
pub struct Automation {
    opts: AutomationOptions,
    outcome: Arc<Mutex<Outcome>>,
    ready_frames: u64,
    screenshot: Option<ScreenshotSlot>,
    closing: bool,
    fps: FpsMeter,
    trials_at_last_report: usize,
}

impl Automation {
    /// The automation and the handle the CLI reads the outcome from.
    pub fn new(opts: AutomationOptions) -> (Self, Arc<Mutex<Outcome>>) {
        let outcome = Arc::new(Mutex::new(Outcome::default()));
        (
            Self {
                opts,
                outcome: outcome.clone(),
                ready_frames: 0,
                screenshot: None,
                closing: false,
                fps: FpsMeter::default(),
                trials_at_last_report: 0,
            },
            outcome,
        )
    }

    fn push_message(&self, m: String) {
        if let Ok(mut o) = self.outcome.lock() {
            o.messages.push(m);
        }
    }

    fn fail(&self, e: String) {
        if let Ok(mut o) = self.outcome.lock() {
            o.error.get_or_insert(e);
        }
    }

    fn measure(&mut self, info: &FrameInfo<'_>) {
        let now = Instant::now();
        let f = &mut self.fps;
        f.start.get_or_insert(now);
        f.frames += 1;
        if let Some(last) = f.last
            && info.learning
        {
            f.learning_frames += 1;
            f.learning_time += now - last;
            f.learning_worst = f.learning_worst.max(now - last);
        }
        f.last = Some(now);
        if !self.opts.report {
            return;
        }
        let ws = *f.window_start.get_or_insert(now);
        f.window_frames += 1;
        let elapsed = now - ws;
        if elapsed >= Duration::from_secs(1) {
            let fps = f.window_frames as f64 / elapsed.as_secs_f64();
            let new_trials = info.trials.saturating_sub(self.trials_at_last_report);
            eprintln!(
                "fps {fps:.1} ({}; trial {}, +{new_trials})",
                if info.learning { "learning" } else { "idle" },
                info.trials
            );
            self.trials_at_last_report = info.trials;
            f.window_start = Some(now);
            f.window_frames = 0;
        }
    }

    fn summary(&self, info: &FrameInfo<'_>) {
        if !self.opts.report {
            return;
        }
        let f = &self.fps;
        let total = f.start.map_or(0.0, |s| s.elapsed().as_secs_f64());
        self.push_message(format!(
            "frames: {} in {total:.1} s ({:.1} fps overall)",
            f.frames,
            f.frames as f64 / total.max(1e-9)
        ));
        if f.learning_frames > 0 {
            let t = f.learning_time.as_secs_f64();
            self.push_message(format!(
                "while learning: {} frames in {t:.2} s = {:.1} fps (longest frame {:.0} ms)",
                f.learning_frames,
                f.learning_frames as f64 / t.max(1e-9),
                f.learning_worst.as_secs_f64() * 1e3
            ));
        }
        self.push_message(format!(
            "trials: {}; resident memory (VmRSS): {}",
            info.trials,
            vm_rss().unwrap_or_else(|| "unknown".into())
        ));
        if let Some(e) = info.error {
            self.push_message(format!("last error: {e}"));
        }
    }

    /// Called at the end of every frame; returns trials the app should queue now.
    pub fn on_frame(&mut self, ctx: &egui::Context, info: FrameInfo<'_>) -> Option<usize> {
        self.measure(&info);
        let mut learn = None;
        if self.opts.delayed_trials > 0 && self.fps.frames >= self.opts.learn_after_frames {
            learn = Some(std::mem::take(&mut self.opts.delayed_trials));
        }
        if self.closing {
            return learn;
        }
        let Some(limit) = self.opts.exit_after_frames else {
            return learn;
        };
        if !info.ready || learn.is_some() || self.opts.delayed_trials > 0 {
            // Keep frames coming while waiting for the trials.
            ctx.request_repaint_after(Duration::from_millis(16));
            return learn;
        }
        self.ready_frames += 1;
        ctx.request_repaint();
        if self.ready_frames < limit {
            return None;
        }
        match (&self.opts.screenshot, &self.screenshot) {
            (None, _) => self.close(ctx, &info),
            (Some(path), None) => {
                let slot = Arc::new(Mutex::new(None));
                self.screenshot = Some(slot.clone());
                let path = path.clone();
                let repaint = ctx.clone();
                ctx.request_screenshot(move |image| {
                    let result = save_png(&path, &image);
                    if let Ok(mut s) = slot.lock() {
                        *s = Some(result);
                    }
                    repaint.request_repaint();
                });
            }
            (Some(_), Some(slot)) => {
                let done = slot.lock().ok().and_then(|mut s| s.take());
                match done {
                    Some(Ok(m)) => {
                        self.push_message(m);
                        self.close(ctx, &info);
                    }
                    Some(Err(e)) => {
                        self.fail(e);
                        self.close(ctx, &info);
                    }
                    None if self.ready_frames > limit + 600 => {
                        self.fail("the screenshot never arrived (600 frames)".into());
                        self.close(ctx, &info);
                    }
                    None => {}
                }
            }
        }
        None
    }

    fn close(&mut self, ctx: &egui::Context, info: &FrameInfo<'_>) {
        self.summary(info);
        self.closing = true;
        ctx.send_viewport_cmd(ViewportCommand::Close);
    }
}

/// Writes an egui screenshot as PNG.
fn save_png(path: &std::path::Path, image: &egui::ColorImage) -> Result<String, String> {
    let [w, h] = image.size;
    let mut rgba = Vec::with_capacity(w * h * 4);
    for p in &image.pixels {
        rgba.extend_from_slice(&p.to_srgba_unmultiplied());
    }
    let img = image::RgbaImage::from_raw(w as u32, h as u32, rgba)
        .ok_or_else(|| format!("screenshot of {w}×{h} has the wrong number of pixels"))?;
    crate::output::write_file("--screenshot", path, |w| {
        use image::ImageEncoder as _;
        image::codecs::png::PngEncoder::new(w)
            .write_image(
                img.as_raw(),
                img.width(),
                img.height(),
                image::ExtendedColorType::Rgba8,
            )
            .map_err(std::io::Error::other)
    })
    .map_err(|e| e.to_string())?;
    Ok(format!("wrote {} ({w}×{h})", path.display()))
}

/// The resident set size of this process, from /proc (Linux), e.g. "61234 kB".
pub fn vm_rss() -> Option<String> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    s.lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .map(|v| v.trim().to_string())
}
