//! The registry's experiments as commands (`bernstein reach | geodesic | variability |
//! contrast | sweep | …`): each mode's own options (see its folder under
//! `bernstein::experiments`), plus where the settings come from and `--json PATH|-`. The
//! summary goes to standard output (standard error when the JSON takes it); the JSON is in
//! SI units, its fields documented in each experiment's module. On a terminal a progress
//! bar runs on standard error; Ctrl-C stops the run between slices, and a mode with
//! partial results (the gain map) still writes what had finished.

use std::io::IsTerminal as _;
use std::path::Path;

use anyhow::{Context, Result};
use clap::{Arg, ArgMatches, Args, FromArgMatches};

use bernstein::experiments::{self, Cancel};
use bernstein::registry::Entry;

use super::SettingsArgs;

/// One subcommand per registered mode that has one.
pub fn subcommands() -> Vec<clap::Command> {
    experiments::cli::subcommands(|c| {
        // The settings' options, keeping the mode's own `about` (clap would take the
        // doc comment of `SettingsArgs` for it).
        let about = c.get_about().cloned();
        let c = SettingsArgs::augment_args(c);
        let c = match about {
            Some(a) => c.about(a),
            None => c,
        };
        c.arg(
            Arg::new("json")
                .long("json")
                .value_name("PATH")
                .help("Write the numbers as JSON to a file, or `-` for standard output."),
        )
    })
}

/// A progress bar on standard error when it is a terminal (nothing otherwise).
fn progress_bar(label: &str) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = indicatif::ProgressBar::new(1000);
    let style = indicatif::ProgressStyle::with_template(
        "{prefix} [{bar:40}] {percent:>3} % {elapsed_precise} (eta {eta})",
    )
    .map(|s| s.progress_chars("=> "));
    if let Ok(style) = style {
        bar.set_style(style);
    }
    bar.set_prefix(label.to_string());
    Some(bar)
}

/// Ctrl-C cancels `cancel` (the run stops between slices); a second Ctrl-C ends at once.
fn cancel_on_ctrl_c(cancel: &Cancel) {
    let cancel = cancel.clone();
    let result = ctrlc::set_handler(move || {
        if cancel.is_cancelled() {
            std::process::exit(130);
        }
        eprintln!("\ninterrupted: finishing the slice in flight (Ctrl-C again to quit at once)");
        cancel.cancel();
    });
    if let Err(e) = result {
        log::warn!("Ctrl-C handler not installed: {e}");
    }
}

/// Writes `bytes` to `path` whole or not at all: a temporary file beside it, renamed.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write as _;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir)
        .with_context(|| format!("cannot write {}", path.display()))?;
    tmp.write_all(bytes)
        .with_context(|| format!("cannot write {}", path.display()))?;
    tmp.persist(path)
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// Runs the mode of `entry` on the command line `m`.
pub fn run(entry: &'static Entry, m: &ArgMatches) -> Result<()> {
    let base = SettingsArgs::from_arg_matches(m)?.load()?;
    let json = m.get_one::<String>("json").cloned();
    let cancel = Cancel::new();
    cancel_on_ctrl_c(&cancel);
    let bar = progress_bar(entry.mode.key());
    let run = entry.mode.run_cli(
        &base,
        m,
        &mut |f| {
            if let Some(b) = &bar {
                b.set_position((f.clamp(0.0, 1.0) * 1000.0) as u64);
            }
        },
        &cancel,
    );
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let run = run?;
    let report = &run.report;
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
            write_file(Path::new(&dest), (text + "\n").as_bytes())?;
        }
    }
    for f in &run.files {
        write_file(&f.path, &f.bytes)?;
    }
    if run.interrupted {
        // Ctrl-C: what finished is written, and the exit status says it was cut short.
        std::process::exit(130);
    }
    Ok(())
}
