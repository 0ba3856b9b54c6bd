//! Where the settings of a command come from: a built-in preset or a preset file, and
//! the overrides every command shares.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use bernstein::sim::mechanics::gravity::Compensation;
use bernstein::sim::{Settings, task::presets};

/// Where the settings come from.
#[derive(Debug, Args, Clone, Default)]
pub struct SettingsArgs {
    /// A built-in preset (see `bernstein presets`).
    #[arg(long, conflicts_with = "config")]
    pub preset: Option<String>,
    /// A preset file (TOML).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Override the integration step [s].
    #[arg(long)]
    pub dt: Option<f64>,
    /// Put the arm in a vertical plane with this g [m/s²] (Section 6; 0 = horizontal).
    #[arg(long, value_name = "G")]
    pub gravity: Option<f64>,
    /// What the joints feed forward against gravity: none, null-space (g2) or full.
    #[arg(long, value_enum)]
    pub compensation: Option<CompensationArg>,
}

/// [`Compensation`] on the command line.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum CompensationArg {
    None,
    NullSpace,
    Full,
}

impl From<CompensationArg> for Compensation {
    fn from(c: CompensationArg) -> Self {
        match c {
            CompensationArg::None => Compensation::None,
            CompensationArg::NullSpace => Compensation::NullSpace,
            CompensationArg::Full => Compensation::Full,
        }
    }
}

impl SettingsArgs {
    pub fn load(&self) -> Result<Settings> {
        let mut s = match (&self.preset, &self.config) {
            (_, Some(path)) => presets::from_file(path)?,
            (Some(name), None) => presets::builtin(name)?,
            (None, None) => presets::builtin(presets::DEFAULT_PRESET)?,
        };
        if let Some(dt) = self.dt {
            s.task.dt = dt;
        }
        if let Some(g) = self.gravity {
            s.gravity.acceleration = g;
        }
        if let Some(c) = self.compensation {
            s.gravity.compensation = c.into();
        }
        Ok(s)
    }
}
