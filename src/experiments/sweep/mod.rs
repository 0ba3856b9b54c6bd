//! The gain map: for which gains does the learning of eq. (41), v_{k+1} = v_k − Φ Δẋ_k,
//! converge, how fast, and where does it fail? A grid over two of κ, ζ1, ζ0, Φ, T and dt
//! (the rest from the learning settings); every cell is a whole learning experiment (the
//! ideal signal and N trials, as `bernstein run --trials N` with those gains), reduced to
//! its metrics: the RMS error of every trial, trials to a threshold, whether the error
//! fell every trial, ‖v_N − v_d‖, or why it failed. A failed cell never stops the map.
//!
//! Natively a slice is a batch of cells run in parallel on all cores (rayon); in the
//! browser, one cell. The map does not depend on the thread count or order: each cell is
//! computed on its own from its settings. JSON and CSV: see [`doc`].
//!
//! With `--robot NAME|FILE` (and `--tip`, `--tip-offset`, `--lock`, `--q0`, an arm preset
//! by `--preset arm-…` / `--config`) every cell is `bernstein arm` on that arm instead: a
//! `ChainSession` of the arm's settings with the two parameters set.

pub mod cell;
pub mod colour;
pub mod doc;
pub mod grid;
pub mod link;
pub mod png;
pub mod run;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::Arc;

use clap::{ArgMatches, Args, FromArgMatches};

use super::arm::RobotOptions;
use super::cli::{given, usage};
use super::{CliOutput, JobMode, OutputFile, OutputPath, Report, Steps};
use crate::sim::error::grouped;
use crate::sim::paper::ilc::MAX_TRIALS;
use crate::sim::task::chain::ChainSettings;
use crate::sim::{Settings, SimError};
use cell::Verdict;
use grid::{Axis, Param, Scale, Shard, parse_axis, parse_shard};
pub use run::{DEFAULT_THRESHOLD, Metric, SweepOutcome, SweepParams, SweepRun, sweep};

/// The gain map.
pub struct Sweep;

/// The command line's default x axis: κ from 1 to 100 N/m, log, 16 values.
pub const DEFAULT_X: &str = "kappa=1:100:log:16";
/// The command line's default y axis: Φ from 0.5 to 50 N·s/m, log, 16 values.
pub const DEFAULT_Y: &str = "phi=0.5:50:log:16";

/// Options of `bernstein sweep`.
#[derive(Debug, Args, Clone)]
pub struct SweepOptions {
    /// The x axis: NAME=MIN:MAX:lin|log:COUNT, NAME one of kappa (κ, N/m), zeta1 (ζ1),
    /// zeta0 (ζ0), phi (Φ, N·s/m), T (s), dt (s), mass_error (the true arm's, 0.2 = +20 %),
    /// noise_x (σ on x, m), noise_xdot (σ on dx/dt, m/s), forget (γ); COUNT 1 ..=
    /// [`grid::MAX_COUNT`].
    #[arg(long, value_parser = parse_axis, default_value = DEFAULT_X, help = x_help())]
    pub x: Axis,
    /// The y axis, as --x.
    #[arg(long, value_parser = parse_axis, default_value = DEFAULT_Y)]
    pub y: Axis,
    /// Learning trials of every cell (1 ..= [`MAX_TRIALS`]).
    #[arg(long, default_value_t = 10,
          help = format!("Learning trials of every cell (1 ..= {})", grouped(MAX_TRIALS)))]
    pub trials: usize,
    /// What the map is coloured by: final (RMS error of the last trial), trials-to
    /// (trials to the threshold), monotone (error growth max e_k/e_1) or v-err (‖v_N − v_d‖).
    #[arg(long, default_value = "final")]
    pub metric: Metric,
    /// The RMS error counted as learnt [m].
    #[arg(long, default_value_t = DEFAULT_THRESHOLD)]
    pub threshold: f64,
    /// Run every N-th cell, from the K-th (K = 1 ..= N); join the shards' JSON with
    /// `bernstein sweep-merge`.
    #[arg(long, value_parser = parse_shard, value_name = "K/N")]
    pub shard: Option<Shard>,
    /// Write one row per cell as CSV.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Draw the map as a PNG.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
    /// Every cell on an arm from a file (`bernstein arm`'s options; `--preset` /
    /// `--config` then name an arm preset).
    #[command(flatten)]
    pub robot: RobotOptions,
}

/// The command line of `bernstein sweep`: its options, and with `--robot` the arm's
/// settings (the common options applied to them, as `bernstein arm` does).
#[derive(Debug, Clone)]
pub struct SweepCli {
    pub options: SweepOptions,
    /// The arm's settings, with `--robot`.
    pub arm: Option<ChainSettings>,
}

/// The robot's options besides `--robot` (clap ids), which need it.
const WITH_ROBOT: &[&str] = &["tip", "tip_offset", "lock", "q0"];

impl FromArgMatches for SweepCli {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        let options = SweepOptions::from_arg_matches(m)?;
        let arm = match &options.robot.robot {
            Some(_) => Some(super::arm::settings_of(m, &options.robot)?),
            None => {
                if let Some(id) = WITH_ROBOT.iter().find(|id| given(m, id)) {
                    return Err(usage(format!(
                        "--{}: only with --robot NAME|FILE (a map on an arm from a file)",
                        id.replace('_', "-")
                    )));
                }
                None
            }
        };
        Ok(SweepCli { options, arm })
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

impl Args for SweepCli {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        SweepOptions::augment_args(cmd)
    }
    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        SweepOptions::augment_args_for_update(cmd)
    }
}

/// The help of `--x`.
fn x_help() -> String {
    format!(
        "The x axis: NAME=MIN:MAX:lin|log:COUNT, NAME one of kappa (κ, N/m), zeta1 (ζ1), zeta0 \
         (ζ0), phi (Φ, N·s/m), T (s), dt (s), mass_error (the true arm's, 0.2 = +20 %), noise_x \
         (σ on x, m), noise_xdot (σ on dx/dt, m/s), forget (γ); COUNT 1 ..= {}",
        grouped(grid::MAX_COUNT)
    )
}

/// The map's defaults: `DEFAULT_X` × `DEFAULT_Y`, 10 trials, 0.1 mm.
pub fn default_params() -> SweepParams {
    SweepParams {
        x: Axis::new(Param::Kappa, 1.0, 100.0, Scale::Log, 16),
        y: Axis::new(Param::Phi, 0.5, 50.0, Scale::Log, 16),
        trials: 10,
        threshold: DEFAULT_THRESHOLD,
        metric: Metric::Final,
        shard: Shard::ALL,
        arm: None,
    }
}

/// Counts of the cells by verdict: reached, learning, transient growth, diverging, failed.
pub fn verdicts(o: &SweepOutcome) -> [usize; 5] {
    let mut n = [0; 5];
    for c in o.cells.iter().flatten() {
        n[match c.verdict() {
            Verdict::Reached => 0,
            Verdict::Learning => 1,
            Verdict::TransientGrowth => 2,
            Verdict::Diverging => 3,
            Verdict::Failed => 4,
        }] += 1;
    }
    n
}

/// The summary of a map.
pub fn summary(o: &SweepOutcome) -> String {
    let p = &o.params;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "gain map: {} × {} ({} {}) — {} / {} cells of {} trials{}",
        p.x.count,
        p.y.count,
        p.x.param.symbol(),
        p.y.param.symbol(),
        o.done,
        o.total,
        p.trials,
        if p.shard.is_all() {
            String::new()
        } else {
            format!(", shard {}/{}", p.shard.k, p.shard.n)
        }
    );
    let [reached, learning, growth, diverging, failed] = verdicts(o);
    if let Some(r) = &o.robot {
        let _ = writeln!(
            out,
            "  on {} ({}): {} joints, tip {}",
            r["name"].as_str().unwrap_or("?"),
            r["file"].as_str().unwrap_or("?"),
            r["dof"],
            r["tip"]["frame"].as_str().unwrap_or("?")
        );
    }
    let _ = writeln!(
        out,
        "  reached {:.3} mm: {reached}; still learning: {learning}; transient growth: {growth}; \
         diverging: {diverging}; failed: {failed}",
        p.threshold * 1e3
    );
    let best = o
        .cells
        .iter()
        .flatten()
        .filter(|c| c.error.is_none())
        .filter_map(|c| c.final_rms.map(|e| (e, c)))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    if let Some((e, c)) = best {
        let _ = writeln!(
            out,
            "  smallest final error {:.4} mm at {} = {:.4}, {} = {:.4}",
            e * 1e3,
            p.x.param.symbol(),
            c.x,
            p.y.param.symbol(),
            c.y
        );
    }
    if o.seconds > 0.0 && o.done > 0 {
        let _ = writeln!(
            out,
            "  {:.2} s, {:.1} experiments/s",
            o.seconds,
            o.done as f64 / o.seconds
        );
    }
    out
}

impl JobMode for Sweep {
    type Params = SweepParams;
    type Outcome = SweepOutcome;
    type Cli = SweepCli;

    const KEY: &'static str = "sweep";
    const RUNS_THE_WORLD: bool = true;
    const LABEL: &'static str = "Gain map";
    const BLURB: &'static str = "Where does the learning of eq. (41) converge, how fast, and \
         where does it fail? Every cell is a whole learning experiment (ideal signal and N \
         trials) with its gains.";
    const ABOUT: &'static str = "The gain map: a grid of learning experiments over two of κ, ζ1, ζ0, Φ, T, dt, the mass error, the sensor noise and γ.";
    /// Every cell learns with the learning settings, gravity included.
    const LEAVES_GRAVITY_OUT: bool = false;

    fn default_params(&self, _base: &Settings) -> SweepParams {
        default_params()
    }
    fn cli_params(&self, _base: &Settings, cli: &SweepCli) -> SweepParams {
        let o = &cli.options;
        SweepParams {
            x: o.x,
            y: o.y,
            trials: o.trials,
            threshold: o.threshold,
            metric: o.metric,
            shard: o.shard.unwrap_or_default(),
            arm: cli.arm.clone(),
        }
    }

    fn start(&'static self, base: Settings, params: SweepParams) -> Box<dyn Steps<SweepOutcome>> {
        Box::new(SweepRun::start(base, params, run::default_batch()))
    }

    fn compute(&self, base: &Settings, params: &SweepParams) -> Result<SweepOutcome, SimError> {
        sweep(base, params)
    }

    fn needs_rerun(&self, new: &SweepParams, last: &SweepParams) -> bool {
        new.needs_rerun(last)
    }

    /// The cells, row by row, named by their values (`kappa=10, phi=2`).
    fn units(&self, p: &SweepParams, base: &Settings) -> Option<Result<Vec<String>, SimError>> {
        let check = p.validate().and_then(|()| match &p.arm {
            Some(_) => Ok(()),
            None => p.validate_on(base),
        });
        Some(check.map(|()| {
            let (xs, ys) = (p.x.values(), p.y.values());
            let (xn, yn) = (p.x.param.name(), p.y.param.name());
            ys.iter()
                .flat_map(|y| xs.iter().map(move |x| format!("{xn}={x}, {yn}={y}")))
                .collect()
        }))
    }

    fn report(&self, _params: &SweepParams, o: &SweepOutcome) -> Report {
        Report {
            notes: Vec::new(),
            summary: summary(o),
            json: serde_json::to_value(doc::SweepDoc::new(o)).unwrap_or(serde_json::Value::Null),
        }
    }

    fn cli_outputs(&self, cli: &SweepCli) -> Vec<CliOutput> {
        [
            CliOutput::file("--csv", cli.options.csv.as_deref(), &["csv"]),
            CliOutput::file("--png", cli.options.png.as_deref(), &["png"]),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    fn cli_files(
        &self,
        cli: &SweepCli,
        _params: &SweepParams,
        o: &Arc<SweepOutcome>,
    ) -> Result<Vec<OutputFile>, String> {
        let mut files = Vec::new();
        if let Some(path) = &cli.options.csv {
            files.push(OutputFile::bytes(
                OutputPath::File(path.clone()),
                doc::csv(&doc::SweepDoc::new(o)).into_bytes(),
            ));
        }
        if let Some(path) = &cli.options.png {
            let bytes = png::render(o).map_err(|e| format!("cannot draw the map: {e}"))?;
            files.push(OutputFile::bytes(OutputPath::File(path.clone()), bytes));
        }
        Ok(files)
    }
}

#[cfg(test)]
mod tests;
