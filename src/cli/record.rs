//! `bernstein record`: an animated GIF of the learning — the arm writing trial 1, 2, … N,
//! each trial's path drawn as the pen moves and the earlier trials' paths accumulating —
//! rendered offscreen frame by frame ([`bernstein::view::record::Recording`], which the
//! app's "Record GIF" shares) and encoded with the `gif` crate. The same input gives the
//! same bytes; the path is checked before the work and the file written atomically; a
//! progress bar shows on a terminal. Ctrl-C or SIGTERM stops after the frame in progress
//! and writes the frames so far (the line printed says so; exit status 130).

use super::stdout;
use std::path::PathBuf;
use std::sync::atomic::Ordering;

use anyhow::{Context, Result};
use clap::Args;
use glam::UVec2;

use bernstein::output;
use bernstein::render::OffscreenRenderer;
use bernstein::view::record::{RecordSpec, Recording};

use super::settings::SettingsArgs;

#[derive(Debug, Args)]
pub struct RecordArgs {
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Trials to learn and show (1 ..= 200).
    #[arg(long, default_value_t = 10)]
    pub trials: usize,
    /// Frames per second of the recording (1 ..= 60).
    #[arg(long, default_value_t = 30)]
    pub fps: u32,
    /// How much faster than real time each trial plays (1 = real time).
    #[arg(long, default_value_t = 2.0)]
    pub speed: f64,
    #[arg(long, default_value_t = 640)]
    pub width: u32,
    #[arg(long, default_value_t = 400)]
    pub height: u32,
    /// The GIF to write (.gif).
    #[arg(long)]
    pub out: PathBuf,
}

pub fn record(a: &RecordArgs) -> Result<()> {
    output::check_file("--out", &a.out, &["gif"])?;
    let spec = RecordSpec {
        trials: a.trials,
        fps: a.fps,
        speed: a.speed,
        size: UVec2::new(a.width, a.height),
    };
    // Checked here as well as in `Recording::new`: a bad size or rate is named before a
    // bad preset is.
    spec.check()?;
    let settings = a.settings.load()?;
    let mut rec = Recording::new(&settings, spec)?;
    let frames = rec.frames();
    let mut renderer =
        OffscreenRenderer::new().context("cannot render without a graphics adapter")?;
    let interrupted = super::run::interrupt_flag();
    let bar = super::run::progress_bar(frames, "{bar:20} {pos}/{len} frames  eta {eta}");
    let mut stopped = false;
    while let Some(scene) = rec.next_scene()? {
        let image = renderer.render(&scene)?;
        rec.add_frame(image)?;
        bar.inc(1);
        if interrupted.load(Ordering::SeqCst) {
            stopped = true;
            break;
        }
    }
    bar.finish_and_clear();
    let encoded = rec.encoded();
    let gif_bytes = rec.finish()?;
    output::write_file("--out", &a.out, |w| w.write_all(&gif_bytes))?;
    if stopped {
        // Cut short: the frames that finished are written, and the status says so.
        stdout::println(&format!(
            "wrote {} ({}×{}, interrupted after {encoded} of {frames} frames at {} fps)",
            a.out.display(),
            a.width,
            a.height,
            a.fps
        ))?;
        std::process::exit(130);
    }
    stdout::println(&format!(
        "wrote {} ({}×{}, {} trials, {frames} frames at {} fps)",
        a.out.display(),
        a.width,
        a.height,
        a.trials,
        a.fps
    ))?;
    Ok(())
}
