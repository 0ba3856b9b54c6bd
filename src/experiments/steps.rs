//! A run in bounded slices: what lets the runner time-slice an experiment in the browser
//! (no frame blocked for long) and cancel it between slices.

use crate::sim::SimError;

/// A run of an experiment, advanced one bounded slice at a time.
pub trait Steps<O>: Send {
    /// Does one slice of the work; the outcome when the run is over.
    fn step(&mut self) -> Option<Result<O, SimError>>;

    /// How far the run is, in [0, 1].
    fn progress(&self) -> f64 {
        0.0
    }

    /// The outcome as far as the run has come, for runs whose partial results mean
    /// something (the cells of a map, the curves of a comparison, the trials of a
    /// handwriting run): a cancelled command-line run writes it, marked partial. `None`
    /// (the default): nothing before the end.
    fn so_far(&self) -> Option<O> {
        None
    }

    /// The outcome so far for the runner to send after a slice, for a view that shows a
    /// run filling in (a map cell by cell); runs whose outcome is large to copy give it
    /// now and then only. `None` (the default): nothing to show this slice.
    fn partial(&self) -> Option<O> {
        None
    }
}

/// A run done in a single slice.
pub struct Once<O> {
    work: Option<Box<dyn FnOnce() -> Result<O, SimError> + Send>>,
}

impl<O> Once<O> {
    pub fn new(work: impl FnOnce() -> Result<O, SimError> + Send + 'static) -> Self {
        Once {
            work: Some(Box::new(work)),
        }
    }
}

impl<O: Send> Steps<O> for Once<O> {
    fn step(&mut self) -> Option<Result<O, SimError>> {
        // Called again after the end: the run is over and has nothing more to give.
        let work = self.work.take()?;
        Some(work())
    }
}
