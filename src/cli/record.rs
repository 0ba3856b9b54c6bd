//! `bernstein record`: an animated GIF of the learning — the arm writing trial 1, 2, … N,
//! each trial's path drawn as the pen moves and the earlier trials' paths accumulating —
//! rendered offscreen frame by frame and encoded with the `gif` crate. The same input
//! gives the same bytes; the path is checked before the work and the file written
//! atomically; a progress bar shows on a terminal.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{Context, Result, bail};
use clap::Args;
use glam::UVec2;

use bernstein::output;
use bernstein::render::OffscreenRenderer;
use bernstein::sim::Session4;
use bernstein::view::{CanvasInput, TrialPath, ViewOptions, canvas_scene, fit_camera};

use super::SettingsArgs;

#[derive(Debug, Args)]
pub struct RecordArgs {
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Trials to learn and show (1 ..= 200).
    #[arg(long, default_value_t = 10, allow_negative_numbers = true)]
    pub trials: usize,
    /// Frames per second of the recording (1 ..= 60).
    #[arg(long, default_value_t = 30, allow_negative_numbers = true)]
    pub fps: u32,
    /// How much faster than real time each trial plays (1 = real time).
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub speed: f64,
    #[arg(long, default_value_t = 640, allow_negative_numbers = true)]
    pub width: u32,
    #[arg(long, default_value_t = 400, allow_negative_numbers = true)]
    pub height: u32,
    /// The GIF to write (.gif).
    #[arg(long)]
    pub out: PathBuf,
}

/// Most frames of a recording (memory and time stay bounded: frames are encoded as they
/// are rendered, only the paths are kept).
const MAX_FRAMES: u64 = 20_000;

pub fn record(a: &RecordArgs) -> Result<()> {
    output::check_file("--out", &a.out, &["gif"])?;
    if !(1..=200).contains(&a.trials) {
        bail!(
            "--trials must be 1 ..= 200 for a recording, got {}",
            a.trials
        );
    }
    if !(1..=60).contains(&a.fps) {
        bail!("--fps must be 1 ..= 60, got {}", a.fps);
    }
    if !(a.speed.is_finite() && (0.05..=100.0).contains(&a.speed)) {
        bail!("--speed must be 0.05 ..= 100, got {}", a.speed);
    }
    if !(16..=4096).contains(&a.width) || !(16..=4096).contains(&a.height) {
        bail!(
            "--width/--height must be 16 ..= 4096, got {}×{}",
            a.width,
            a.height
        );
    }
    let settings = a.settings.load()?;
    let mut session = Session4::new(&settings)?.with_record_limit(2);
    let exp = session.experiment().clone();
    let duration = exp.duration();
    let per_trial = ((duration / a.speed) * f64::from(a.fps)).ceil().max(1.0) as u64;
    let frames = per_trial * a.trials as u64;
    if frames > MAX_FRAMES {
        bail!(
            "the recording would have {frames} frames (at most {MAX_FRAMES}); lower --trials or --fps, or raise --speed"
        );
    }
    let viewport = UVec2::new(a.width, a.height);
    let camera = fit_camera(&exp, viewport);
    let opts = ViewOptions::default();
    let mut renderer =
        OffscreenRenderer::new().context("cannot render without a graphics adapter")?;
    let bar = super::run::progress_bar(frames, "{bar:20} {pos}/{len} frames  eta {eta}");
    let mut gif_bytes = Vec::new();
    {
        let (w, h) = (
            u16::try_from(a.width).unwrap_or(u16::MAX),
            u16::try_from(a.height).unwrap_or(u16::MAX),
        );
        let mut enc = gif::Encoder::new(&mut gif_bytes, w, h, &[])?;
        enc.set_repeat(gif::Repeat::Infinite)?;
        let delay = (100.0 / f64::from(a.fps)).round() as u16;
        let mut done: Vec<TrialPath> = Vec::new();
        for _ in 0..a.trials {
            let rec = session.step()?;
            let full = TrialPath::of(&rec);
            let samples = full.points.len();
            for f in 0..per_trial {
                let t = (duration * (f + 1) as f64 / per_trial as f64).min(duration);
                // The path so far of the trial being written.
                let upto = ((t / exp.dt).round() as usize + 1).min(samples);
                let mut paths = done.clone();
                paths.push(TrialPath {
                    trial: full.trial,
                    points: Arc::new(full.points[..upto].to_vec()),
                });
                let input = CanvasInput {
                    experiment: &exp,
                    ideal: session.ideal().ok().map(|a| a.as_ref()),
                    paths: &paths,
                    animated: Some(&rec),
                    time: t,
                };
                let image = renderer.render(&canvas_scene(&input, camera, &opts))?;
                let mut rgba = image.into_raw();
                let mut frame = gif::Frame::from_rgba_speed(w, h, &mut rgba, 10);
                frame.delay = delay;
                enc.write_frame(&frame)?;
                bar.inc(1);
            }
            done.push(full);
        }
    }
    bar.finish_and_clear();
    output::write_file("--out", &a.out, |w| w.write_all(&gif_bytes))?;
    println!(
        "wrote {} ({}×{}, {} trials, {frames} frames at {} fps)",
        a.out.display(),
        a.width,
        a.height,
        a.trials,
        a.fps
    );
    Ok(())
}
