//! The registry's experiments as commands (`bernstein reach | geodesic | variability |
//! contrast | …`): each mode's own options (see its folder under
//! `bernstein::experiments`), plus where the settings come from and `--json PATH|-`. The
//! summary goes to standard output (standard error when the JSON takes it); the JSON is in
//! SI units, its fields documented in each experiment's module.

use std::path::Path;

use anyhow::Result;
use clap::{Arg, ArgMatches, Args, FromArgMatches};

use bernstein::experiments::{self, Cancel};
use bernstein::output;
use bernstein::registry::Entry;

use super::SettingsArgs;

/// One subcommand per registered mode that has one.
pub fn subcommands() -> Vec<clap::Command> {
    experiments::cli::subcommands(|c| {
        SettingsArgs::augment_args(c).arg(
            Arg::new("json")
                .long("json")
                .value_name("PATH")
                .help("Write the numbers as JSON to a file, or `-` for standard output."),
        )
    })
}

/// Runs the mode of `entry` on the command line `m`.
pub fn run(entry: &'static Entry, m: &ArgMatches) -> Result<()> {
    let json = m.get_one::<String>("json").cloned();
    // The output path is checked before the work.
    if let Some(dest) = json.as_deref().filter(|d| *d != "-") {
        output::check_file("--json", Path::new(dest), &["json"])?;
    }
    // A mode with settings of its own (handwriting) reads `--preset` / `--config` itself.
    let base = if entry.mode.own_settings() {
        bernstein::sim::presets::paper()
    } else {
        SettingsArgs::from_arg_matches(m)?.load()?
    };
    // Ctrl-C or SIGTERM stops the run between slices (a variability case, …).
    let cancel = Cancel::from_flag(super::run::interrupt_flag());
    let bar = progress_bar(100);
    let report = entry.mode.run_cli(
        &base,
        m,
        &mut |f| bar.set_position((100.0 * f).round() as u64),
        &cancel,
    );
    bar.finish_and_clear();
    let report = match report {
        Err(experiments::CliError::Run(experiments::RunError::Cancelled)) => {
            anyhow::bail!("{}: interrupted; nothing was written", entry.mode.key())
        }
        r => r?,
    };
    for n in &report.notes {
        eprintln!("note: {n}");
    }
    let to_stdout = json.as_deref() == Some("-");
    if to_stdout {
        eprint!("{}", report.summary);
    } else {
        print!("{}", report.summary);
    }
    if let Some(dest) = json {
        let text = serde_json::to_string_pretty(&report.json)?;
        if to_stdout {
            println!("{text}");
        } else {
            output::write_text("--json", Path::new(&dest), &(text + "\n"))?;
        }
    }
    Ok(())
}

/// A bar of `len` steps on stderr when it is a terminal, hidden otherwise.
pub fn progress_bar(len: u64) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template("{bar:20} {pos}/{len}  eta {eta}") {
        bar.set_style(style);
    }
    bar
}
