//! `bernstein app` (the default command): the window, on the paper's preset unless told
//! otherwise; unattended with `--exit-after-frames`, `--screenshot`, `--report`.

use super::stdout;
use std::path::PathBuf;

use anyhow::{Context, Result, anyhow, bail};
use clap::Args;

use bernstein::app::automation::{Automation, AutomationOptions};
use bernstein::app::{AppInit, BernsteinApp};
use bernstein::registry;
use bernstein::sim::MAX_TRIALS;

use super::settings::SettingsArgs;

#[derive(Debug, Args)]
pub struct AppArgs {
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Trials to learn right away (the screenshot waits for them).
    #[arg(long, default_value_t = 0)]
    pub trials: usize,
    /// Window width [logical px].
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Window height [logical px].
    #[arg(long, default_value_t = 800)]
    pub height: u32,
    /// Close the window after this many frames (counted once the trials have arrived).
    #[arg(long)]
    pub exit_after_frames: Option<u64>,
    /// Save a PNG of the whole window before closing (needs --exit-after-frames).
    #[arg(long, requires = "exit_after_frames")]
    pub screenshot: Option<PathBuf>,
    /// Print frames per second (every second, and while learning) and the resident
    /// memory at exit.
    #[arg(long, alias = "fps-report")]
    pub report: bool,
    /// Queue the --trials only after this many frames (to measure the frame rate while
    /// learning on a window that has warmed up).
    #[arg(long, default_value_t = 0)]
    pub learn_after_frames: u64,
    /// The experiment shown first (the modes of the registry).
    #[arg(
        long,
        default_value = registry::default_key(),
        value_parser = clap::builder::PossibleValuesParser::new(registry::keys())
    )]
    pub mode: String,
    /// Open on a still arm: do not learn and play the paper's trials on open (the
    /// greeting of a plain `bernstein`).
    #[arg(long)]
    pub no_tour: bool,
}

impl AppArgs {
    /// The arguments of a plain `bernstein` (no command): clap's defaults.
    pub fn default_args() -> Self {
        #[derive(clap::Parser)]
        struct Wrapper {
            #[command(flatten)]
            args: AppArgs,
        }
        <Wrapper as clap::Parser>::parse_from(["bernstein"]).args
    }
}

pub fn app(a: &AppArgs) -> Result<()> {
    if !(200..=8192).contains(&a.width) || !(200..=8192).contains(&a.height) {
        bail!(
            "--width/--height must be 200..=8192, got {}×{}",
            a.width,
            a.height
        );
    }
    if a.trials > MAX_TRIALS {
        bail!("--trials must be at most {MAX_TRIALS}, got {}", a.trials);
    }
    if a.exit_after_frames == Some(0) {
        bail!("--exit-after-frames must be at least 1");
    }
    if let Some(p) = &a.screenshot {
        // Fails early (before a window opens) when the PNG cannot be written.
        bernstein::output::check_file("--screenshot", p, &["png"])
            .context("cannot write the screenshot")?;
    }
    let Some(mode) = registry::find(&a.mode).map(|m| m.key()) else {
        bail!(
            "--mode: no mode `{}` (known: {})",
            a.mode,
            registry::keys().join(", ")
        );
    };
    let settings = a.settings.load()?;
    // Refuse bad settings here, in words, rather than in a window nobody watches.
    bernstein::sim::Setup::<{ bernstein::sim::PAPER_DOF }>::new(&settings)
        .context("the settings cannot be simulated")?;
    #[cfg(target_os = "linux")]
    if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
        bail!(
            "cannot open the window: no display (neither DISPLAY nor WAYLAND_DISPLAY is set); \
             run it on a desktop or under `xvfb-run -a -s \"-screen 0 1280x800x24\"`, or use \
             `bernstein screenshot` for a headless picture"
        );
    }

    let (automation, outcome) = Automation::new(AutomationOptions {
        exit_after_frames: a.exit_after_frames,
        screenshot: a.screenshot.clone(),
        report: a.report,
        learn_after_frames: a.learn_after_frames,
        delayed_trials: if a.learn_after_frames > 0 {
            a.trials
        } else {
            0
        },
    });
    let mut init = AppInit::new(settings, true);
    // A plain open is greeted by the learning itself; a scripted or asked-for one is not.
    init.greet = !a.no_tour
        && a.trials == 0
        && a.exit_after_frames.is_none()
        && mode == registry::default_key();
    let trials = if a.learn_after_frames > 0 {
        0
    } else {
        a.trials
    };
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([a.width as f32, a.height as f32])
            .with_min_inner_size([640.0, 400.0])
            .with_title("Bernstein — a redundant arm learns to write α"),
        ..Default::default()
    };
    let mut init = Some(init);
    let mut automation = Some(automation);
    eframe::run_native(
        "bernstein",
        options,
        Box::new(move |cc| {
            if cc.wgpu_render_state.is_none() {
                return Err("no wgpu graphics adapter for the window".into());
            }
            let init = init.take().ok_or("the app was created twice")?;
            let mut app = BernsteinApp::new(cc, init).with_trials(trials);
            app.set_mode(mode);
            if let Some(a) = automation.take() {
                app = app.with_automation(a);
            }
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| anyhow!("cannot run the window: {e}"))?;

    let outcome = outcome
        .lock()
        .map_err(|_| anyhow!("the app panicked"))?
        .clone();
    for m in &outcome.messages {
        stdout::println(m)?;
    }
    if let Some(e) = outcome.error {
        bail!(e);
    }
    Ok(())
}
