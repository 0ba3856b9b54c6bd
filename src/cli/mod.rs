//! Command-line interface (clap).

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};

use bernstein::sim::task::presets;

#[cfg(feature = "app")]
mod app;
mod bench;
mod curve_args;
#[cfg(feature = "app")]
mod figure;
mod merge;
mod modes;
#[cfg(feature = "app")]
mod record;
mod robot;
mod run;
#[cfg(feature = "app")]
mod screenshot;
mod settings;
mod stdout;

#[derive(Debug, Parser)]
#[command(
    name = "bernstein",
    version,
    about = "A redundant arm learns to write without inverse kinematics (Arimoto, Sekimoto, Tahara 2010)"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Open the window (the default when no command is given).
    #[cfg(feature = "app")]
    App(app::AppArgs),
    /// Run learning trials headless; print a per-trial table, write JSON/CSV.
    Run(run::RunArgs),
    /// Time the paper experiment (ideal signal + 10 trials) in-process.
    Bench(bench::BenchArgs),
    /// List the built-in presets.
    Presets,
    /// A robot description (URDF, MJCF) as read: its chain and its dynamics at a state.
    Robot(robot::RobotArgs),
    /// Join the JSON of the shards of a gain map (`sweep --shard K/N`) into one map.
    SweepMerge(merge::SweepMergeArgs),
    /// Join the JSON of the shards of a comparison (`compare --shard K/N`) into the whole.
    CompareMerge(merge::CompareMergeArgs),
    /// Render the canvas after N learned trials to a PNG, without a window.
    #[cfg(feature = "app")]
    Screenshot(screenshot::ScreenshotArgs),
    /// Write one of the paper's figures (5, 6, 7, the error per trial) or the comparison's as SVG or PNG.
    #[cfg(feature = "app")]
    Figure(figure::FigureArgs),
    /// Record the learning as an animated GIF: the arm writing trial 1, 2, … N.
    #[cfg(feature = "app")]
    Record(record::RecordArgs),
}

/// The command line: the commands above and one per experiment of the registry
/// (`reach`, `geodesic`, …), each with the settings options and `--json`.
pub fn command() -> clap::Command {
    use clap::CommandFactory;
    let mut cmd = Cli::command();
    for sub in modes::subcommands() {
        cmd = cmd.subcommand(sub);
    }
    values_may_start_with_a_hyphen(cmd)
}

/// Every option that takes a value accepts one that starts with `-` (`--fit
/// -0.16,0.25,0.16,0.37`, `--trials -1`, which is then refused for what it is), in every
/// subcommand.
fn values_may_start_with_a_hyphen(cmd: clap::Command) -> clap::Command {
    cmd.mut_args(|a| {
        if a.get_action().takes_values() && !a.is_positional() {
            a.allow_hyphen_values(true)
        } else {
            a
        }
    })
    .mut_subcommands(values_may_start_with_a_hyphen)
}

/// Runs the command line `matches` (of [`command`]); an error of a setting an option gave
/// names the option as it was typed (`--kappa`).
pub fn dispatch(matches: &clap::ArgMatches) -> Result<()> {
    use bernstein::experiments::settings_args::{DURATION_FIELD, OptionNames, Spelling};
    dispatch_command(matches).map_err(|mut e| {
        if let Some((name, sub)) = matches.subcommand() {
            let own = match bernstein::registry::find(name) {
                Some(entry) => entry.option_fields(),
                None if name == "run" => &[DURATION_FIELD],
                None => &[],
            };
            OptionNames::of(sub, own, Spelling::CommandLine).name_in(&mut e);
        }
        e
    })
}

fn dispatch_command(matches: &clap::ArgMatches) -> Result<()> {
    use clap::FromArgMatches;
    if let Some((name, sub)) = matches.subcommand()
        && let Some(mode) = bernstein::registry::find(name)
    {
        return modes::run(mode, sub);
    }
    if let Some(("run", sub)) = matches.subcommand()
        && sub.get_one::<String>("robot").is_some()
    {
        return run_on_a_robot(sub);
    }
    let cli = Cli::from_arg_matches(matches).map_err(|e| anyhow::anyhow!(e.to_string()))?;
    match cli.command {
        #[cfg(feature = "app")]
        Some(Command::App(a)) => app::app(&a),
        #[cfg(feature = "app")]
        None => app::app(&app::AppArgs::default_args()),
        Some(Command::Run(a)) => run::run(&a),
        Some(Command::Bench(a)) => bench::bench(&a),
        Some(Command::SweepMerge(a)) => merge::sweep_merge(&a),
        Some(Command::CompareMerge(a)) => merge::compare_merge(&a),
        Some(Command::Robot(a)) => robot::robot(&a),
        #[cfg(feature = "app")]
        Some(Command::Screenshot(a)) => screenshot::screenshot(&a),
        #[cfg(feature = "app")]
        Some(Command::Figure(a)) => figure::figure(&a),
        #[cfg(feature = "app")]
        Some(Command::Record(a)) => record::record(&a),
        Some(Command::Presets) => {
            for name in presets::names() {
                let s = presets::builtin(name).context("built-in preset")?;
                let first = s.description.split(". ").next().unwrap_or("");
                stdout::println(&format!("{name:16} {first}"))?;
            }
            Ok(())
        }
        #[cfg(not(feature = "app"))]
        None => {
            command().print_help()?;
            Ok(())
        }
    }
}

/// `bernstein run --robot …`: the arm mode's run (its JSON is `run`'s plus `robot`); the
/// options of the paper's arm that have no meaning there are refused.
fn run_on_a_robot(sub: &clap::ArgMatches) -> Result<()> {
    for id in sub.ids() {
        let id = id.as_str();
        let planar = id == "csv" || id == "force" || curve_args::IDS.contains(&id);
        if planar && sub.value_source(id) == Some(clap::parser::ValueSource::CommandLine) {
            anyhow::bail!(
                "--{}: not with --robot (the arm from a file writes its preset's curve; `bernstein arm --help`)",
                id.replace('_', "-")
            );
        }
    }
    let arm = bernstein::registry::find(
        <bernstein::experiments::arm::Arm as bernstein::experiments::JobMode>::KEY,
    )
    .context("the arm mode is registered")?;
    modes::run(arm, sub)
}

#[cfg(test)]
mod tests {
    /// Every subcommand's options are well formed (no two with one name: the settings'
    /// options beside each mode's own).
    #[test]
    fn the_command_line_is_well_formed() {
        super::command().debug_assert();
    }
}
