//! `bernstein sweep-merge` and `bernstein compare-merge`: join the JSON of the shares of
//! one gain map (`sweep --shard K/N --json …`) or one comparison (`compare --shard K/N
//! --json …`) into the whole, written as the one run of it writes it.

use super::stdout;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;

use bernstein::experiments::shards::{self, Outcome};
use bernstein::experiments::sweep::{doc, png};
use bernstein::output;

#[derive(Debug, Args)]
pub struct SweepMergeArgs {
    /// The shards' JSON files.
    #[arg(required = true, value_name = "SHARD.json")]
    pub shards: Vec<PathBuf>,
    /// Write the merged map as JSON to a file, or `-` for standard output.
    #[arg(long, value_name = "PATH")]
    pub json: Option<String>,
    /// Write one row per cell as CSV.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Draw the merged map as a PNG.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct CompareMergeArgs {
    /// The shards' JSON files (`compare --shard K/N --json FILE`).
    #[arg(required = true, value_name = "SHARD.json")]
    pub shards: Vec<PathBuf>,
    /// Write the whole comparison as JSON to a file, or `-` for standard output.
    #[arg(long, value_name = "PATH")]
    pub json: Option<String>,
    /// The curves as CSV: learner, rollouts, median and quartiles [m].
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// The figure (error against rollouts, log–log) as PNG.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
    /// The figure as SVG.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
}

pub fn sweep_merge(a: &SweepMergeArgs) -> Result<()> {
    let files = [
        ("--csv", a.csv.as_deref(), "csv"),
        ("--png", a.png.as_deref(), "png"),
    ];
    merge("sweep", &a.shards, a.json.as_deref(), &files)
}

pub fn compare_merge(a: &CompareMergeArgs) -> Result<()> {
    let files = [
        ("--csv", a.csv.as_deref(), "csv"),
        ("--png", a.png.as_deref(), "png"),
        ("--svg", a.svg.as_deref(), "svg"),
    ];
    merge("compare", &a.shards, a.json.as_deref(), &files)
}

/// Joins the shares `shards` of the command `key`, writes the JSON to `json` (a file or
/// `-`) and the files `(option, path, extension)` asked for.
fn merge(
    key: &str,
    shards: &[PathBuf],
    json: Option<&str>,
    files: &[(&str, Option<&Path>, &str)],
) -> Result<()> {
    // Every output is checked before any is written: its directory, its extension, and
    // that no two name the same file.
    let json_file = json.filter(|d| *d != "-").map(Path::new);
    let checked: Vec<(&str, &Path)> = std::iter::once(("--json", json_file, "json"))
        .chain(files.iter().copied())
        .filter_map(|(option, path, ext)| Some((option, path?, ext)))
        .map(|(option, path, ext)| {
            output::check_file(option, path, &[ext]).map(|()| (option, path))
        })
        .collect::<Result<_, _>>()?;
    output::check_distinct(&checked, &[])?;
    let docs = shards
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p)
                .with_context(|| format!("cannot read {}", p.display()))?;
            Ok((p.display().to_string(), text))
        })
        .collect::<Result<Vec<_>>>()?;
    let merged = match shards::merge(key, &docs) {
        Ok(m) => m,
        Err(e) => bail!("{e}"),
    };
    let report = &merged.report;
    let to_stdout = json == Some("-");
    if to_stdout {
        eprint!("{}", report.summary);
    } else {
        stdout::print(&report.summary)?;
    }
    for n in &report.notes {
        eprintln!("note: {n}");
    }
    if !merged.complete {
        eprintln!("note: {}", missing(&merged.outcome));
    }
    if let Some(dest) = json {
        let text = serde_json::to_string_pretty(&report.json)? + "\n";
        if to_stdout {
            stdout::print(&text)?;
        } else {
            output::write_text("--json", dest.as_ref(), &text)?;
        }
    }
    for (option, path, _) in files {
        if let Some(path) = path {
            let bytes = file_of(&merged.outcome, option)?;
            output::write_file(option, path, |w| w.write_all(&bytes))?;
        }
    }
    Ok(())
}

/// What is missing from an incomplete join.
fn missing(o: &Outcome) -> String {
    match o {
        Outcome::Sweep(o) => {
            let total = o.params.cell_count();
            let have = o.cells.iter().flatten().count();
            format!(
                "{} of {total} cells are missing (a shard not given?)",
                total - have
            )
        }
        Outcome::Compare(_) => {
            "some of the comparison's units are missing (a shard not given?): its curves are \
             those of the seeds given"
                .into()
        }
    }
}

/// The bytes of the file of `option` of the joined outcome.
fn file_of(o: &Outcome, option: &str) -> Result<Vec<u8>> {
    match (o, option) {
        (Outcome::Sweep(o), "--csv") => Ok(doc::csv(&doc::SweepDoc::new(o)).into_bytes()),
        (Outcome::Sweep(o), "--png") => Ok(png::render(o)?),
        (Outcome::Compare(o), "--csv") => Ok(o.csv().into_bytes()),
        (Outcome::Compare(o), _) => compare_figure(o, option),
        _ => bail!("{option}: not a file of this join"),
    }
}

/// The comparison's figure as SVG (`--svg`) or PNG.
#[cfg(feature = "app")]
fn compare_figure(
    o: &bernstein::experiments::compare::CompareOutcome,
    option: &str,
) -> Result<Vec<u8>> {
    use bernstein::experiments::compare::{CompareFigure, CompareOutcome};
    let svg = o.figure_svg();
    if option == "--svg" {
        return Ok(svg.into_bytes());
    }
    CompareOutcome::figure_png(&svg).map_err(|e| anyhow::anyhow!("cannot draw the figure: {e}"))
}

#[cfg(not(feature = "app"))]
fn compare_figure(
    _: &bernstein::experiments::compare::CompareOutcome,
    option: &str,
) -> Result<Vec<u8>> {
    bail!("{option}: this build draws no figures (feature `app`)")
}
