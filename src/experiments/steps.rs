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

/// Runs `steps` slice by slice to its end: before each slice `go_on` may stop it with its
/// error, after each `progress` hears how far it is (1 at the end). The loop of a run
/// driven to its end: the command line's ([`super::drive`]) and [`to_end`]'s; the app's
/// runner steps a run itself, between its commands (`runner::JobEngine`).
pub fn run_slices<O, E: From<SimError>>(
    steps: &mut (impl Steps<O> + ?Sized),
    progress: &mut dyn FnMut(f64),
    mut go_on: impl FnMut() -> Result<(), E>,
) -> Result<O, E> {
    loop {
        go_on()?;
        if let Some(r) = steps.step() {
            progress(1.0);
            return r.map_err(E::from);
        }
        progress(steps.progress());
    }
}

/// The whole run at once: [`super::JobMode::compute`] of a mode that runs in slices.
pub fn to_end<O>(mut steps: impl Steps<O>) -> Result<O, SimError> {
    run_slices(&mut steps, &mut |_| {}, || Ok::<(), SimError>(()))
}

/// A run in three stages, as every sliced experiment is: prepared in its first slice (the
/// settings checked, the ideal signal or the postures made), then advanced a bounded piece
/// a slice until it is done, then finished into its outcome. [`Staged`] runs it as
/// [`Steps`].
pub trait Stages: Send + Sized {
    type Outcome;

    /// Every piece of the work is done.
    fn is_done(&self) -> bool;

    /// One bounded piece of the work.
    fn advance(&mut self) -> Result<(), SimError>;

    /// How far the run is, in [0, 1].
    fn progress(&self) -> f64;

    /// See [`Steps::so_far`]; `None` by default.
    fn so_far(&self) -> Option<Self::Outcome> {
        None
    }

    /// See [`Steps::partial`]; `None` by default.
    fn partial(&self) -> Option<Self::Outcome> {
        None
    }

    /// The outcome of the finished work.
    fn finish(self) -> Result<Self::Outcome, SimError>;
}

/// What prepares a run in [`Stages`].
type Prepare<R> = Box<dyn FnOnce() -> Result<R, SimError> + Send>;

/// Where a run in [`Stages`] is.
enum Stage<R> {
    /// To be prepared by the next slice.
    Prepare(Prepare<R>),
    /// Refused before it began: the next slice says why.
    Refused(SimError),
    Running(R),
    /// The outcome (or the error) is given.
    Over,
}

/// [`Steps`] of a run in [`Stages`]: the first slice prepares it ([`Staged::new`]; or it
/// is prepared already, [`Staged::ready`]), each later one advances it by a piece, the one
/// after its last piece finishes it. Progress is 0 until it runs.
pub struct Staged<R> {
    stage: Stage<R>,
}

impl<R: Stages> Staged<R> {
    /// A run that `prepare` makes in the first slice.
    pub fn new(prepare: impl FnOnce() -> Result<R, SimError> + Send + 'static) -> Self {
        Staged {
            stage: Stage::Prepare(Box::new(prepare)),
        }
    }

    /// A run made already (cheaply), whose first slice is a piece of its work; refused,
    /// the first slice says why.
    pub fn ready(run: Result<R, SimError>) -> Self {
        Staged {
            stage: match run {
                Ok(r) => Stage::Running(r),
                Err(e) => Stage::Refused(e),
            },
        }
    }
}

impl<R: Stages> Steps<R::Outcome> for Staged<R> {
    fn step(&mut self) -> Option<Result<R::Outcome, SimError>> {
        match std::mem::replace(&mut self.stage, Stage::Over) {
            Stage::Prepare(prepare) => match prepare() {
                Ok(run) => {
                    self.stage = Stage::Running(run);
                    None
                }
                Err(e) => Some(Err(e)),
            },
            Stage::Refused(e) => Some(Err(e)),
            Stage::Running(run) if run.is_done() => Some(run.finish()),
            Stage::Running(mut run) => match run.advance() {
                Ok(()) => {
                    self.stage = Stage::Running(run);
                    None
                }
                Err(e) => Some(Err(e)),
            },
            // Called again after the end: the run has nothing more to give.
            Stage::Over => None,
        }
    }

    fn progress(&self) -> f64 {
        match &self.stage {
            Stage::Running(run) => run.progress(),
            _ => 0.0,
        }
    }

    fn so_far(&self) -> Option<R::Outcome> {
        match &self.stage {
            Stage::Running(run) => run.so_far(),
            _ => None,
        }
    }

    fn partial(&self) -> Option<R::Outcome> {
        match &self.stage {
            Stage::Running(run) => run.partial(),
            _ => None,
        }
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
