//! The registry's experiments as commands (`bernstein reach | geodesic | variability |
//! contrast | …`): each mode's own options (see its folder under
//! `bernstein::experiments`), plus where the settings come from and `--json PATH|-`. The
//! summary goes to standard output (standard error when the JSON takes it); the JSON is in
//! SI units, its fields documented in each experiment's module.

use anyhow::{Context, Result};
use clap::{Arg, ArgMatches, Args, FromArgMatches};

use bernstein::experiments::{self, Cancel};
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
    // A mode with settings of its own (handwriting) reads `--preset` / `--config` itself.
    let base = if entry.mode.own_settings() {
        bernstein::sim::presets::paper()
    } else {
        SettingsArgs::from_arg_matches(m)?.load()?
    };
    let json = m.get_one::<String>("json").cloned();
    let report = entry.mode.run_cli(&base, m, &mut |_| {}, &Cancel::new())?;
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
            std::fs::write(&dest, text + "\n").with_context(|| format!("cannot write {dest}"))?;
        }
    }
    Ok(())
}
