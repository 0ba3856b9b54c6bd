//! The experiment layer: one [`JobMode`] (or, for learning, one [`DynMode`]) per
//! experiment of the paper, each in its own folder, all listed once in
//! [`registry`]. No egui, wgpu or web crate is used here (a test guards it): the
//! CLI, the app, the link and the tests all read the same definitions.
//!
//! An experiment has a key (`reach`, used in links, `--mode` and as its CLI command), a
//! label, a blurb citing the paper's equations, parameters with defaults taken from the
//! learning [`Settings`] and validated by the simulation, and a run that turns them into
//! an outcome in bounded slices ([`Steps`]), so that the [`runner`] can run it on a thread
//! natively and time-sliced in the browser, with progress and cancellation. An outcome is
//! written as JSON and summarised as text ([`Report`]).
//!
//! | folder | what |
//! |---|---|
//! | [`learning`] | Learning (α): the trial-by-trial session (eq. 41); its command is `run` |
//! | [`reach`] | reaching by the virtual spring-damper, eqs. (13)–(15) |
//! | [`geodesic`] | the geodesic from q(0) to N_P', eqs. (6), (18), (19) |
//! | [`variability`] | perturbed initial postures, Section 8 |
//! | [`compare`] | without reward: ILC beside CMA-ES, PI², PI^BB and computed torque, in rollouts |
//! | [`contrast`] | pseudo-inverse IK + computed torque, eqs. (9)–(10) |
//! | [`handwriting`] | handwriting on a 3-D surface with pressing-force learning, Sections 7–8 |
//! | [`sweep`] | the gain map: a grid of whole learning experiments over two gains |
//! | [`runner`] | the one runner: a thread natively, time-sliced inline on the web |
//! | [`cli`] | the registry's CLI subcommands (clap) |
//! | [`settings_args`] | where a command's settings come from, and the overrides every command shares |
//! | [`bench`] | the experiments `bernstein bench` and the browser's `?bench` time |
//!
//! Each experiment's app side (panel, summary, plots, scene, legend, what a canvas click
//! means) belongs to the app layer, which builds on this one; nothing here refers to it.

pub mod bench;
pub mod cli;
pub mod clock;
pub mod registry;
pub mod runner;
pub mod settings_args;
pub mod shards;
mod steps;

// The modes' folders, each registered in `registry::MODES`.
pub mod arm;
pub mod compare;
pub mod contrast;
#[cfg(test)]
pub mod dummy;
pub mod geodesic;
pub mod handwriting;
pub mod learning;
pub mod reach;
pub mod sweep;
pub mod variability;

use std::fmt::Debug;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::sim::{Settings, SimError};

pub use steps::{Once, Staged, Stages, Steps, run_slices, to_end};

/// What a run reports besides its outcome: a summary for people and a JSON document
/// (SI units), and notes (e.g. what the experiment leaves out).
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    pub notes: Vec<String>,
    pub summary: String,
    pub json: serde_json::Value,
}

/// A named array of an outcome (the Python package's numpy arrays): its values in
/// row-major order, its shape and its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub name: &'static str,
    pub unit: &'static str,
    pub shape: Vec<usize>,
    pub values: Vec<f64>,
}

impl Series {
    /// Samples of one number: shape (n,).
    pub fn scalar(name: &'static str, unit: &'static str, v: &[f64]) -> Self {
        Series {
            name,
            unit,
            shape: vec![v.len()],
            values: v.to_vec(),
        }
    }

    /// Samples of N numbers: shape (n, N).
    pub fn rows<const N: usize>(name: &'static str, unit: &'static str, rows: &[[f64; N]]) -> Self {
        Series {
            name,
            unit,
            shape: vec![rows.len(), N],
            values: rows.iter().flatten().copied().collect(),
        }
    }

    /// Several runs of samples of N numbers, all as long as the shortest: shape (runs, n,
    /// N).
    pub fn runs<const N: usize>(
        name: &'static str,
        unit: &'static str,
        runs: &[Vec<[f64; N]>],
    ) -> Self {
        let n = runs.iter().map(Vec::len).min().unwrap_or(0);
        Series {
            name,
            unit,
            shape: vec![runs.len(), n, N],
            values: runs
                .iter()
                .flat_map(|r| r[..n].iter().flatten().copied())
                .collect(),
        }
    }
}

/// A cancellation flag shared between whoever runs and whoever may stop the run.
#[derive(Debug, Clone, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    pub fn new() -> Self {
        Self::default()
    }

    /// A flag set elsewhere (e.g. by a signal handler) cancels the run.
    pub fn from_flag(flag: Arc<AtomicBool>) -> Self {
        Cancel(flag)
    }

    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// `Err(Cancelled)` once the flag is set.
    pub fn check(&self) -> Result<(), RunError> {
        if self.is_cancelled() {
            Err(RunError::Cancelled)
        } else {
            Ok(())
        }
    }
}

/// Options that write a field of the settings: (clap id, the field's dotted path).
pub type OptionFields = &'static [(&'static str, &'static str)];

/// Why a run has no outcome.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("cancelled")]
    Cancelled,
}

/// An experiment that turns its parameters into one outcome (every experiment of the
/// paper but the trial-by-trial learning session).
///
/// The parameters are one type, edited by the app's panel and filled from the command
/// line by [`JobMode::cli_params`]; the outcome is what the app draws and the CLI writes.
pub trait JobMode: Send + Sync + 'static {
    /// The mode's own parameters (the arm, q(0) and gains come from the learning
    /// [`Settings`]).
    type Params: Clone + PartialEq + Debug + Send + Sync + 'static;
    type Outcome: Send + Sync + 'static;
    /// The command-line options of the mode (clap).
    type Cli: clap::Args + clap::FromArgMatches + 'static;

    /// The name in links (`mode=reach`), in `app --mode` and of the CLI command.
    const KEY: &'static str;
    /// The name on the mode picker.
    const LABEL: &'static str;
    /// What the mode shows, with the paper's equations.
    const BLURB: &'static str;
    /// One line for `--help`.
    const ABOUT: &'static str;
    /// The paper's experiment is in the horizontal plane: gravity of the learning
    /// settings is left out (with a note). `false` for experiments that use it.
    const LEAVES_GRAVITY_OUT: bool = true;
    /// The mode reads settings of its own (handwriting): the CLI's common `--preset` /
    /// `--config` name its presets, not the planar learning settings, which are then the
    /// default ones.
    const OWN_SETTINGS: bool = false;
    /// The experiment runs the world of the learning settings (the true arm, sensor
    /// noise, disturbances, the learning law's options); `false`: it runs the model's arm
    /// and leaves them out (with a note).
    const RUNS_THE_WORLD: bool = false;
    /// The mode's own options that write a field of the settings (lists of clap id and
    /// field path), besides the common ones ([`settings_args::OPTION_FIELDS`]): an error of
    /// the field names the option.
    const OPTION_FIELDS: &'static [OptionFields] = &[];

    /// Whether the command line `m` has the mode read its own settings (see
    /// [`JobMode::OWN_SETTINGS`]); the gain map does with `--robot`.
    fn own_settings_in(&self, m: &clap::ArgMatches) -> bool {
        // A mode run on an arm from a robot description (`--robot`) reads the arm's
        // settings, its `--preset` an arm preset.
        Self::OWN_SETTINGS || cli::common::<String>(m, "robot").is_some()
    }

    /// The field paths of the mode's own settings (a mode with [`JobMode::OWN_SETTINGS`]) as
    /// `--preset` / `--config` name them, for `--set` by a field's name; none by default.
    fn own_field_paths(
        &self,
        _preset: Option<&str>,
        _config: Option<&std::path::Path>,
    ) -> Result<Vec<String>, SimError> {
        Ok(Vec::new())
    }

    /// Why a finished outcome is a failed run (the simulation stopped it), for the
    /// command line's exit status; `None`: it succeeded.
    fn failure(&self, _outcome: &Self::Outcome) -> Option<String> {
        None
    }

    /// The paper's defaults for the learning settings `base`.
    fn default_params(&self, base: &Settings) -> Self::Params;

    /// The parameters of a command line: the defaults overridden by the options given.
    fn cli_params(&self, base: &Settings, cli: &Self::Cli) -> Self::Params;

    /// Starts a run; the work happens in [`Steps::step`] (bounded slices). The default
    /// runs [`JobMode::compute`] in one slice.
    fn start(&'static self, base: Settings, params: Self::Params) -> Box<dyn Steps<Self::Outcome>> {
        Box::new(Once::new(move || self.compute(&base, &params)))
    }

    /// Whether parameters `new` must be run again after a run of `last` (the app runs a
    /// new job when they differ): by default whenever they differ; the gain map's not when
    /// only what colours the map does ([`sweep::SweepParams::needs_rerun`]).
    fn needs_rerun(&self, new: &Self::Params, last: &Self::Params) -> bool {
        new != last
    }

    /// The whole run at once.
    fn compute(&self, base: &Settings, params: &Self::Params) -> Result<Self::Outcome, SimError>;

    /// The summary and JSON of an outcome.
    fn report(&self, params: &Self::Params, outcome: &Self::Outcome) -> Report;

    /// The outcome's series as arrays (the Python package's); none by default.
    fn series(&self, _outcome: &Self::Outcome) -> Vec<Series> {
        Vec::new()
    }

    /// The units of work of `params` that `--shard K/N` shares out, by name (unit i
    /// belongs to shard K/N when i mod N = K − 1), after the parameters are checked;
    /// `None`: the mode's work is not shared out ([`shards`]).
    fn units(
        &self,
        _params: &Self::Params,
        _base: &Settings,
    ) -> Option<Result<Vec<String>, SimError>> {
        None
    }

    /// The files and folders the command line's options name besides `--json` (`--csv
    /// FILE`, `--png FILE`, `--csv DIR`), checked before the work starts; none by default.
    /// [`JobMode::cli_files`] writes into them.
    fn cli_outputs(&self, _cli: &Self::Cli) -> Vec<CliOutput> {
        Vec::new()
    }

    /// The files a command line asks for besides the JSON (e.g. `--csv`, `--png`), at the
    /// places [`JobMode::cli_outputs`] declared; none by default.
    fn cli_files(
        &self,
        _cli: &Self::Cli,
        _params: &Self::Params,
        _outcome: &Arc<Self::Outcome>,
    ) -> Result<Vec<OutputFile>, String> {
        Ok(Vec::new())
    }

    /// Runs to the end, reporting progress in [0, 1] and stopping when `cancel` is set
    /// (between slices).
    fn run(
        &'static self,
        base: &Settings,
        params: &Self::Params,
        progress: &mut dyn FnMut(f64),
        cancel: &Cancel,
    ) -> Result<Self::Outcome, RunError> {
        let steps = self.start(base.clone(), params.clone());
        drive(steps, progress, cancel, false).map(|(o, _)| o)
    }
}

/// Runs `steps` to the end (progress in [0, 1], stopping between slices when `cancel` is
/// set). Cancelled with `keep_partial`, the outcome so far if the run has one
/// ([`Steps::so_far`]); the flag says whether the outcome is partial.
pub(crate) fn drive<O>(
    mut steps: Box<dyn Steps<O>>,
    progress: &mut dyn FnMut(f64),
    cancel: &Cancel,
    keep_partial: bool,
) -> Result<(O, bool), RunError> {
    match run_slices(steps.as_mut(), progress, || cancel.check()) {
        Ok(o) => Ok((o, false)),
        Err(RunError::Cancelled) => match steps.so_far().filter(|_| keep_partial) {
            Some(o) => Ok((o, true)),
            None => Err(RunError::Cancelled),
        },
        Err(e) => Err(e),
    }
}

/// A file or folder an option of a mode's command line names ([`JobMode::cli_outputs`]).
#[derive(Debug, Clone)]
pub struct CliOutput {
    /// The option, as the user typed it (`--png`).
    pub option: &'static str,
    pub path: PathBuf,
    pub kind: CliOutputKind,
}

/// What an option's path is.
#[derive(Debug, Clone)]
pub enum CliOutputKind {
    /// A file, with one of these extensions.
    File { extensions: &'static [&'static str] },
    /// A directory of CSV files (`--csv DIR`), whose files of an earlier run
    /// (`is_ours`) are replaced only with `force`.
    CsvDir {
        force: bool,
        is_ours: fn(&str) -> bool,
    },
}

impl CliOutput {
    /// `option` names the file `path`, of one of `extensions`, when it was given.
    pub fn file(
        option: &'static str,
        path: Option<&Path>,
        extensions: &'static [&'static str],
    ) -> Option<Self> {
        path.map(|p| CliOutput {
            option,
            path: p.to_path_buf(),
            kind: CliOutputKind::File { extensions },
        })
    }
}

/// Where a file of a command line goes.
#[derive(Debug, Clone, PartialEq)]
pub enum OutputPath {
    /// A file option's path (`--csv FILE`, `--png FILE`).
    File(PathBuf),
    /// A file of the `--csv DIR` directory, by name.
    InCsvDir(String),
}

/// What writes a file's bytes.
pub type WriteBytes = Box<dyn Fn(&mut dyn std::io::Write) -> std::io::Result<()>>;

/// A file a command line writes: where, and how its bytes are made, called when the
/// file is written (so that the files of many trials are never in memory at once).
pub struct OutputFile {
    pub path: OutputPath,
    pub write: WriteBytes,
}

impl OutputFile {
    /// A file whose bytes are made already.
    pub fn bytes(path: OutputPath, bytes: Vec<u8>) -> Self {
        OutputFile {
            path,
            write: Box::new(move |w| w.write_all(&bytes)),
        }
    }
}

impl std::fmt::Debug for OutputFile {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("OutputFile")
            .field("path", &self.path)
            .finish()
    }
}

/// What a mode's command line produced: the report and the files its options ask for.
#[derive(Debug)]
pub struct CliRun {
    pub report: Report,
    pub files: Vec<OutputFile>,
    /// Cancelled (Ctrl-C) with the results that had finished kept.
    pub interrupted: bool,
    /// The run failed after some work (its outputs are still written): the exit status
    /// is not zero, with this line.
    pub failure: Option<String>,
    /// The outcome's series ([`JobMode::series`]).
    pub series: Vec<Series>,
}

/// The note of an experiment that leaves gravity out, when the learning settings have it.
pub fn gravity_note(leaves_gravity_out: bool, base: &Settings) -> Option<String> {
    let g = base.gravity.acceleration;
    (leaves_gravity_out && g > 0.0).then(|| {
        format!(
            "this experiment is in the horizontal plane, as in the paper; gravity (g = {g} m/s²) \
             is left out"
        )
    })
}

/// The note of an experiment that runs the model's arm when the learning settings
/// describe another world.
pub fn world_note(runs_the_world: bool, base: &Settings) -> Option<String> {
    (!runs_the_world && !base.is_paper_world()).then(|| {
        "this experiment runs the model's arm, as in the paper; the true arm, sensor noise, \
         disturbances and learning options of the learning settings are left out"
            .to_string()
    })
}

/// What the registry knows of every experiment, whatever its kind (object safe).
pub trait DynMode: Send + Sync + 'static {
    fn key(&self) -> &'static str;
    fn label(&self) -> &'static str;
    fn blurb(&self) -> &'static str;
    fn leaves_gravity_out(&self) -> bool;
    /// See [`JobMode::OWN_SETTINGS`].
    fn own_settings(&self) -> bool {
        false
    }
    /// See [`JobMode::own_settings_in`].
    fn own_settings_in(&self, _m: &clap::ArgMatches) -> bool {
        self.own_settings()
    }
    /// See [`JobMode::OPTION_FIELDS`].
    fn option_fields(&self) -> &'static [OptionFields] {
        &[]
    }
    /// See [`JobMode::own_field_paths`].
    fn own_field_paths(
        &self,
        _preset: Option<&str>,
        _config: Option<&std::path::Path>,
    ) -> Result<Vec<String>, SimError> {
        Ok(Vec::new())
    }
    /// Its CLI command, or `None` when the mode has a command of its own (learning:
    /// `run`).
    fn cli_command(&self) -> Option<clap::Command>;
    /// The command line `matches` (of [`DynMode::cli_command`]) read once: the files it
    /// names, to check before the work, and its run.
    fn parse_cli(&'static self, matches: &clap::ArgMatches)
    -> Result<Box<dyn ParsedCli>, CliError>;
}

/// A command line a mode could not run.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error(transparent)]
    Args(#[from] clap::Error),
    #[error(transparent)]
    Run(#[from] RunError),
    #[error("`{0}` has no command of its own")]
    NoCommand(&'static str),
    #[error("{0}")]
    Output(String),
}

impl<M: JobMode> DynMode for M {
    fn key(&self) -> &'static str {
        M::KEY
    }

    fn label(&self) -> &'static str {
        M::LABEL
    }

    fn blurb(&self) -> &'static str {
        M::BLURB
    }

    fn leaves_gravity_out(&self) -> bool {
        M::LEAVES_GRAVITY_OUT
    }

    fn own_settings(&self) -> bool {
        M::OWN_SETTINGS
    }

    fn own_settings_in(&self, m: &clap::ArgMatches) -> bool {
        JobMode::own_settings_in(self, m)
    }

    fn option_fields(&self) -> &'static [OptionFields] {
        M::OPTION_FIELDS
    }

    fn own_field_paths(
        &self,
        preset: Option<&str>,
        config: Option<&std::path::Path>,
    ) -> Result<Vec<String>, SimError> {
        JobMode::own_field_paths(self, preset, config)
    }

    fn cli_command(&self) -> Option<clap::Command> {
        // `about` after the options: clap's derive would put the doc comment of the
        // options' struct there.
        Some(<M::Cli as clap::Args>::augment_args(clap::Command::new(M::KEY)).about(M::ABOUT))
    }

    fn parse_cli(
        &'static self,
        matches: &clap::ArgMatches,
    ) -> Result<Box<dyn ParsedCli>, CliError> {
        let cli = <M::Cli as clap::FromArgMatches>::from_arg_matches(matches)?;
        Ok(Box::new(Parsed { mode: self, cli }))
    }
}

/// A mode's command line, read: what [`DynMode::parse_cli`] gives.
pub trait ParsedCli {
    /// The files and folders its options name besides `--json` ([`JobMode::cli_outputs`]).
    fn outputs(&self) -> Vec<CliOutput>;

    /// The units of its work on `base` that `--shard K/N` shares out ([`JobMode::units`]).
    fn units(&self, base: &Settings) -> Option<Result<Vec<String>, SimError>>;

    /// Runs it on `base`.
    fn run(
        self: Box<Self>,
        base: &Settings,
        progress: &mut dyn FnMut(f64),
        cancel: &Cancel,
    ) -> Result<CliRun, CliError>;
}

/// The options of a [`JobMode`]'s command line, read.
struct Parsed<M: JobMode> {
    mode: &'static M,
    cli: M::Cli,
}

impl<M: JobMode> ParsedCli for Parsed<M> {
    fn outputs(&self) -> Vec<CliOutput> {
        self.mode.cli_outputs(&self.cli)
    }

    fn units(&self, base: &Settings) -> Option<Result<Vec<String>, SimError>> {
        self.mode
            .units(&self.mode.cli_params(base, &self.cli), base)
    }

    fn run(
        self: Box<Self>,
        base: &Settings,
        progress: &mut dyn FnMut(f64),
        cancel: &Cancel,
    ) -> Result<CliRun, CliError> {
        let Parsed { mode, cli } = *self;
        let params = mode.cli_params(base, &cli);
        let steps = mode.start(base.clone(), params.clone());
        let (outcome, interrupted) = drive(steps, progress, cancel, true)?;
        let (report, failure, series) = report_of(mode, &params, &outcome, base, interrupted);
        let files = mode
            .cli_files(&cli, &params, &Arc::new(outcome))
            .map_err(CliError::Output)?;
        Ok(CliRun {
            report,
            files,
            interrupted,
            failure,
            series,
        })
    }
}

/// The report of `outcome` of `mode` on `params` and `base` with its notes, the failure and
/// the series: what the command line and the Python package give of a run (and of the
/// join of shares of one, [`shards`]).
pub fn report_of<M: JobMode>(
    mode: &M,
    params: &M::Params,
    outcome: &M::Outcome,
    base: &Settings,
    interrupted: bool,
) -> (Report, Option<String>, Vec<Series>) {
    let mut report = mode.report(params, outcome);
    let failure = mode.failure(outcome);
    if let Some(n) = gravity_note(M::LEAVES_GRAVITY_OUT, base) {
        report.notes.insert(0, n);
    }
    if let Some(n) = world_note(M::RUNS_THE_WORLD, base) {
        report.notes.insert(0, n);
    }
    if interrupted {
        report
            .notes
            .push("interrupted: the results that had finished are kept".into());
    }
    (report, failure, mode.series(outcome))
}

/// Joint angles in degrees, for summaries.
pub(crate) fn deg(q: &[f64]) -> String {
    q.iter()
        .map(|v| format!("{:.2}", v.to_degrees()))
        .collect::<Vec<_>>()
        .join(", ")
}
