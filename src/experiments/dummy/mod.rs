//! A test-only mode: registered under `#[cfg(test)]` (`crate::experiments::registry`) to show that a new mode shows
//! up in the picker, the link parser and the CLI without any of them being touched.

use clap::Args;
use serde_json::json;

use crate::experiments::{JobMode, Report};
use crate::sim::{Settings, SimError};

/// Doubles a number.
pub struct Dummy;

impl Dummy {
    pub const KEY_STR: &'static str = "dummy";
}

#[derive(Debug, Args, Clone)]
pub struct DummyCli {
    /// The number to double.
    #[arg(long, default_value_t = 1.0)]
    pub x: f64,
}

impl JobMode for Dummy {
    type Params = f64;
    type Outcome = f64;
    type Cli = DummyCli;

    const KEY: &'static str = Dummy::KEY_STR;
    const LABEL: &'static str = "Dummy";
    const BLURB: &'static str = "A test-only mode.";
    const ABOUT: &'static str = "A test-only mode.";

    fn default_params(&self, _base: &Settings) -> f64 {
        1.0
    }

    fn cli_params(&self, _base: &Settings, cli: &DummyCli) -> f64 {
        cli.x
    }

    fn compute(&self, _base: &Settings, x: &f64) -> Result<f64, SimError> {
        Ok(2.0 * x)
    }

    fn report(&self, _x: &f64, y: &f64) -> Report {
        Report {
            notes: Vec::new(),
            summary: format!("{y}\n"),
            json: json!({ "y": y }),
        }
    }
}
