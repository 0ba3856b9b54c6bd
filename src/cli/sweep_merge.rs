//! `bernstein sweep-merge`: joins the JSON of the shards of one gain map
//! (`bernstein sweep --shard K/N --json …`) into the whole map.

use super::stdout;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;

use bernstein::experiments::sweep::{doc, png, summary};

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

pub fn sweep_merge(a: &SweepMergeArgs) -> Result<()> {
    // Every output is checked before any is written: its directory, its extension, and
    // that no two name the same file.
    let json = a.json.as_deref().filter(|d| *d != "-").map(Path::new);
    let files: Vec<(&str, &Path)> = [
        ("--json", json, "json"),
        ("--csv", a.csv.as_deref(), "csv"),
        ("--png", a.png.as_deref(), "png"),
    ]
    .into_iter()
    .filter_map(|(option, path, ext)| Some((option, path?, ext)))
    .map(|(option, path, ext)| output::check_file(option, path, &[ext]).map(|()| (option, path)))
    .collect::<Result<_, _>>()?;
    output::check_distinct(&files, &[])?;
    let docs = a
        .shards
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p)
                .with_context(|| format!("cannot read {}", p.display()))?;
            let de = &mut serde_json::Deserializer::from_str(&text);
            serde_path_to_error::deserialize::<_, doc::SweepDoc>(de).map_err(|e| {
                anyhow::anyhow!(
                    "{} is not the JSON of a gain map: at `{}`: {}",
                    p.display(),
                    e.path(),
                    e.inner()
                )
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let merged = match doc::merge(&docs) {
        Ok(m) => m,
        Err(e) => bail!("cannot merge: {e}"),
    };
    let outcome = merged.outcome().map_err(|e| anyhow::anyhow!(e))?;
    let to_stdout = a.json.as_deref() == Some("-");
    let text = summary(&outcome);
    if to_stdout {
        eprint!("{text}");
    } else {
        stdout::print(&text)?;
    }
    if !merged.complete {
        eprintln!(
            "note: {} of {} cells are missing (a shard not given?)",
            merged.cells_total - merged.cells.len(),
            merged.cells_total
        );
    }
    if let Some(dest) = &a.json {
        let json = serde_json::to_string_pretty(&merged)? + "\n";
        if to_stdout {
            stdout::print(&json)?;
        } else {
            output::write_text("--json", dest.as_ref(), &json)?;
        }
    }
    if let Some(p) = &a.csv {
        output::write_text("--csv", p, &doc::csv(&merged))?;
    }
    if let Some(p) = &a.png {
        let bytes = png::render(&outcome)?;
        output::write_file("--png", p, |w| w.write_all(&bytes))?;
    }
    Ok(())
}
