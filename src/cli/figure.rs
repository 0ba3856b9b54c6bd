//! `bernstein figure`: one of the paper's figures from a learning run, as SVG (vector,
//! for papers) or PNG (at `--dpi`), chosen by the extension of `--out`. The output path
//! and the figure are checked before the work; the file is written atomically. Only the
//! records of the chosen trials are kept.

use super::stdout;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Result, bail};
use clap::Args;

use bernstein::experiments::JobMode;
use bernstein::experiments::cli::{NumberList, parse_number_list};
use bernstein::experiments::compare::Compare;
use bernstein::figures::{self, Figure, FigureData};
use bernstein::output;
use bernstein::sim::{MAX_TRIALS, Session4};

use super::settings::SettingsArgs;

#[derive(Debug, Args)]
pub struct FigureArgs {
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Which figure: 5 (endpoint paths and postures), 6 (v_k vs v_d), 7 (v_x over the
    /// trials), error (the endpoint error per trial) or compare (the error against
    /// rollouts of ILC, CMA-ES, PI², PI^BB and computed torque, with `bernstein compare`'s
    /// defaults; that command draws it with any of its options: `--png`, `--svg`).
    #[arg(long, value_enum)]
    pub fig: FigureArg,
    /// The trials shown, comma-separated (the last one is also the one of Fig. 6 and of
    /// the postures; the error figure shows every trial up to it).
    #[arg(long, value_parser = parse_number_list, default_value = "1,3,5,10")]
    pub trials: NumberList,
    /// Resolution of a PNG [dots per inch]; the figure is 160 × 110 mm.
    #[arg(long, default_value_t = 300.0)]
    pub dpi: f64,
    /// The file to write: FILE.svg or FILE.png.
    #[arg(long)]
    pub out: PathBuf,
}

/// The figures of `--fig`: a learning run's, or the comparison's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FigureArg {
    #[value(name = "5")]
    Paths,
    #[value(name = "6")]
    Signal,
    #[value(name = "7")]
    SignalOverTrials,
    #[value(name = "error")]
    Error,
    #[value(name = "compare")]
    Compare,
}

impl FigureArg {
    /// The learning run's figure; `None` for the comparison.
    fn of_session(self) -> Option<Figure> {
        match self {
            FigureArg::Paths => Some(Figure::Paths),
            FigureArg::Signal => Some(Figure::Signal),
            FigureArg::SignalOverTrials => Some(Figure::SignalOverTrials),
            FigureArg::Error => Some(Figure::Error),
            FigureArg::Compare => None,
        }
    }
}

/// The chosen trials, sorted, each a whole number in 1 ..= MAX_TRIALS.
fn trials(list: &NumberList) -> Result<Vec<usize>> {
    let mut out = Vec::new();
    for &v in &list.0 {
        if !(v.is_finite() && v.fract() == 0.0 && v >= 1.0 && v <= MAX_TRIALS as f64) {
            bail!("--trials: `{v}` is not a trial number (1 ..= {MAX_TRIALS})");
        }
        out.push(v as usize);
    }
    out.sort_unstable();
    out.dedup();
    if out.is_empty() {
        bail!("--trials: no trial given");
    }
    Ok(out)
}

pub fn figure(a: &FigureArgs) -> Result<()> {
    output::check_file("--out", &a.out, &["svg", "png"])?;
    let png = a
        .out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if png && !(a.dpi.is_finite() && (10.0..=2400.0).contains(&a.dpi)) {
        bail!("--dpi: {} is outside 10 ..= 2400", a.dpi);
    }
    let settings = a.settings.load()?;
    let Some(fig) = a.fig.of_session() else {
        let o = Compare
            .compute(&settings, &Compare.default_params(&settings))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
        return write_figure(a, png, &figures::compare_svg(&o));
    };
    let chosen = trials(&a.trials)?;
    let last = *chosen.last().unwrap_or(&1);
    let mut session = Session4::new(&settings)?.with_record_limit(2);
    let mut records = Vec::with_capacity(chosen.len());
    for k in 1..=last {
        let record = session.step()?;
        if chosen.contains(&k) {
            records.push(Arc::clone(&record));
        }
    }
    let data = FigureData {
        setup: session.setup(),
        ideal: session.ideal().ok().map(|a| a.as_ref()),
        records: &records,
        metrics: session.metrics(),
    };
    write_figure(a, png, &figures::svg(fig, &data))
}

/// Writes the figure `svg` to `--out`, rasterised when it is a PNG.
fn write_figure(a: &FigureArgs, png: bool, svg: &str) -> Result<()> {
    if png {
        let bytes = figures::png(svg, a.dpi)?;
        output::write_file("--out", &a.out, |w| w.write_all(&bytes))?;
    } else {
        output::write_text("--out", Path::new(&a.out), svg)?;
    }
    stdout::println(&format!("wrote {}", a.out.display()))?;
    Ok(())
}
