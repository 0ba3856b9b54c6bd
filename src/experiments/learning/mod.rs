//! Learning (α), Sections 5–7: a 4-joint arm learns to write α by the task-space update
//! of eq. (41), v_{k+1} = v_k − Φ Δẋ_k, trial after trial. Unlike the other experiments
//! it is a session: the app steps it trial by trial through its [`engine`] on the one
//! runner, and its command line is `bernstein run` (streamed trial by trial, with CSV).

pub mod csv;
pub mod doc;
pub mod engine;
pub mod run;
pub mod tour;
pub use engine::{Command, Event, LearningEngine, LearningRunner};

use super::{CliError, DynMode, ParsedCli};

/// The learning experiment.
pub struct Learning;

impl Learning {
    pub const KEY: &'static str = "learning";
}

impl DynMode for Learning {
    fn key(&self) -> &'static str {
        Self::KEY
    }

    fn label(&self) -> &'static str {
        "Learning (α)"
    }

    fn blurb(&self) -> &'static str {
        "A 4-joint arm learns to write α by task-space iterative learning \
         (Arimoto, Sekimoto, Tahara 2010)."
    }

    fn leaves_gravity_out(&self) -> bool {
        false
    }

    fn cli_command(&self) -> Option<clap::Command> {
        None
    }

    fn parse_cli(
        &'static self,
        _matches: &clap::ArgMatches,
    ) -> Result<Box<dyn ParsedCli>, CliError> {
        Err(CliError::NoCommand(Self::KEY))
    }
}
