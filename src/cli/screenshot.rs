//! `bernstein screenshot`: the canvas after N trials, rendered offscreen to a PNG.
//!
//! Only PNG is written (lossless, with the canvas's alpha; other encoders would add crates
//! for no use here): any other extension is refused before the work, and the file is
//! written atomically. The trials stream: only the paths the canvas draws are kept.

use super::stdout;
use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{Context, Result, anyhow, bail};
use clap::Args;
use glam::UVec2;
use image::ImageEncoder as _;
use image::codecs::png::PngEncoder;

use bernstein::output::{self, short_numbers};
use bernstein::render::OffscreenRenderer;
use bernstein::sim::Session4;
use bernstein::view::{CanvasInput, TrialPath, ViewOptions, canvas_scene, fit_camera};

use super::run::note_settings;
use super::settings::SettingsArgs;
use bernstein::experiments::learning::run::setup_within_memory;

#[derive(Debug, Args)]
pub struct ScreenshotArgs {
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Learning trials to run before rendering (0 shows the arm at rest).
    #[arg(long, default_value_t = 10)]
    pub trials: usize,
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Time of the drawn posture within the last trial [s] (default: the end, T).
    #[arg(long)]
    pub time: Option<f64>,
    /// Also draw the ideal endpoint path x(q_d).
    #[arg(long)]
    pub ideal: bool,
    /// The PNG to write (.png).
    #[arg(long)]
    pub out: PathBuf,
}

pub fn screenshot(a: &ScreenshotArgs) -> Result<()> {
    screenshot_checked(a).map_err(|e| anyhow!(short_numbers(&format!("{e:#}"))))
}

/// Memory drawing takes on top of the run, measured with the software Vulkan driver:
/// ≈ 150 MB for the renderer, and per time sample 24 B for each of the
/// [`ViewOptions::max_paths`] paths kept and drawn (8 B kept, its copy in the scene and its
/// triangles) and 256 B for the target, the ideal path and the animated trial.
fn drawing_memory(opts: &ViewOptions) -> (u64, u64) {
    (160 << 20, 24 * opts.max_paths as u64 + 256)
}

fn screenshot_checked(a: &ScreenshotArgs) -> Result<()> {
    if a.width == 0 || a.height == 0 || a.width > 8192 || a.height > 8192 {
        bail!(
            "--width/--height must be 1..=8192, got {}×{}",
            a.width,
            a.height
        );
    }
    if let Some(t) = a.time.filter(|t| !t.is_finite() || *t < 0.0) {
        bail!("--time must be a finite time ≥ 0 s, got {t}");
    }
    let settings = a.settings.load()?;
    if a.trials > 0 {
        bernstein::sim::paper::ilc::check_trial_count(a.trials)?;
    }
    output::check_file("--out", &a.out, &["png"])?;
    note_settings(&a.settings, &settings);
    let opts = ViewOptions {
        show_ideal: a.ideal,
        ..ViewOptions::default()
    };
    let exp = setup_within_memory(&settings, drawing_memory(&opts))?;
    if let Some(t) = a.time.filter(|t| *t > exp.duration()) {
        bail!(
            "--time {t} s is after the end of a trial (T = {} s)",
            exp.duration()
        );
    }
    let mut session = Session4::from_setup(Arc::new(exp)).with_record_limit(2);
    // The canvas draws the latest `max_paths` trials: keep those paths, not the records.
    let keep = opts.max_paths.max(1);
    let mut paths: VecDeque<TrialPath> = VecDeque::with_capacity(keep + 1);
    for _ in 0..a.trials {
        let rec = session.step()?;
        if paths.len() == keep {
            paths.pop_front();
        }
        paths.push_back(TrialPath::of(&rec));
    }
    let exp = session.setup().clone();
    let last = session.records().last().cloned();
    let model_path = session.model_signal_path().and_then(Result::ok);
    let input = CanvasInput {
        setup: &exp,
        ideal: session.ideal().ok().map(|a| a.as_ref()),
        model_path: model_path.as_deref(),
        paths: paths.make_contiguous(),
        animated: last.as_deref(),
        time: a.time.unwrap_or(exp.duration()),
    };
    let viewport = UVec2::new(a.width, a.height);
    let scene = canvas_scene(&input, fit_camera(&exp, viewport), &opts);
    let mut renderer =
        OffscreenRenderer::new().context("cannot render without a graphics adapter")?;
    let image = renderer.render(&scene)?;
    output::write_file("--out", &a.out, |w| {
        PngEncoder::new(w)
            .write_image(
                image.as_raw(),
                image.width(),
                image.height(),
                image::ExtendedColorType::Rgba8,
            )
            .map_err(std::io::Error::other)
    })?;
    stdout::println(&format!(
        "wrote {} ({}×{}, {} trials)",
        a.out.display(),
        a.width,
        a.height,
        session.trial_count()
    ))?;
    Ok(())
}
