//! The learning session as an [`Engine`] of the one runner: the app sends [`Command`]s
//! and polls [`Event`]s. Commands are handled between trials, so a new setting takes
//! effect within one trial (a trial of the paper's experiment costs a few milliseconds,
//! so one trial is also the slice of the browser's time-sliced runner).
//!
//! Every `Load` starts a new *generation*; events carry the generation they belong to,
//! and the app drops events of older ones (results of settings that were replaced).

use std::sync::Arc;

use crate::experiments::runner::{Engine, Runner};
use crate::sim::{IdealSolution, PAPER_DOF, Session4, Settings, Setup, SimError, TrialRecord};

/// The runner of the learning session.
pub type LearningRunner = Runner<LearningEngine>;

impl LearningEngine {
    /// The engine on its own thread (inline where threads cannot be spawned).
    pub fn spawn() -> LearningRunner {
        Runner::spawn(LearningEngine::default(), "bernstein-learning")
    }

    /// The engine inside the runner's poll, at most `trials_per_poll` trials a call.
    pub fn inline(trials_per_poll: usize) -> LearningRunner {
        Runner::inline(LearningEngine::default(), trials_per_poll)
    }
}

/// What the app asks of the learning engine.
#[derive(Debug, Clone)]
pub enum Command {
    /// Start over with these settings: a new experiment and ideal signal, no trials.
    Load(Box<Settings>),
    /// Queue `n` more trials.
    Run(usize),
    /// Forget all trials (v back to 0), keep the settings.
    Reset,
    /// Drop the trials still queued.
    Cancel,
}

/// What the learning engine reports.
#[derive(Debug, Clone)]
pub enum Event {
    /// Settings accepted: the experiment and its ideal signal (or why there is none).
    Loaded {
        generation: u64,
        setup: Arc<Setup<PAPER_DOF>>,
        ideal: Result<Arc<IdealSolution<PAPER_DOF>>, SimError>,
        /// Outside the model's world: the path the true arm writes with the model's
        /// ideal signal ([`crate::sim::Session::model_signal_path`]).
        model_path: Option<Arc<Vec<[f64; 2]>>>,
    },
    /// Settings refused; the previous session is kept.
    LoadFailed { generation: u64, error: SimError },
    /// A trial finished.
    Trial {
        generation: u64,
        record: Arc<TrialRecord<PAPER_DOF>>,
    },
    /// A trial failed; the queue is dropped, earlier trials stay valid.
    TrialFailed {
        generation: u64,
        trial: usize,
        error: SimError,
    },
    /// The session was reset.
    Reset { generation: u64 },
    /// Nothing is queued any more.
    Idle { generation: u64 },
}

/// The session and its queue: the learning experiment's [`Engine`].
#[derive(Default)]
pub struct LearningEngine {
    session: Option<Session4>,
    queued: usize,
    generation: u64,
}

impl Engine for LearningEngine {
    type Command = Command;
    type Event = Event;

    fn handle(&mut self, cmd: Command, out: &mut dyn FnMut(Event)) {
        match cmd {
            Command::Load(settings) => {
                self.generation += 1;
                self.queued = 0;
                match Session4::new(&settings) {
                    Ok(s) => {
                        // The UI keeps the records it wants; the engine needs none.
                        let s = s.with_record_limit(2);
                        out(Event::Loaded {
                            generation: self.generation,
                            setup: s.setup().clone(),
                            ideal: s.ideal().cloned().map_err(Clone::clone),
                            model_path: s.model_signal_path().and_then(Result::ok).map(Arc::new),
                        });
                        self.session = Some(s);
                    }
                    Err(error) => out(Event::LoadFailed {
                        generation: self.generation,
                        error,
                    }),
                }
            }
            Command::Run(n) => {
                self.queued = self.queued.saturating_add(n).min(crate::sim::MAX_TRIALS);
            }
            Command::Reset => {
                self.queued = 0;
                if let Some(s) = &mut self.session {
                    s.reset();
                }
                out(Event::Reset {
                    generation: self.generation,
                });
            }
            Command::Cancel => {
                if self.queued > 0 {
                    self.queued = 0;
                    out(Event::Idle {
                        generation: self.generation,
                    });
                }
            }
        }
    }

    /// Runs one queued trial, if any. Returns whether work remains.
    fn work(&mut self, out: &mut dyn FnMut(Event)) -> bool {
        if self.queued == 0 {
            return false;
        }
        let generation = self.generation;
        let Some(s) = &mut self.session else {
            self.queued = 0;
            out(Event::Idle { generation });
            return false;
        };
        self.queued -= 1;
        let trial = s.trial_count() + 1;
        match s.step() {
            Ok(record) => out(Event::Trial { generation, record }),
            Err(error) => {
                self.queued = 0;
                out(Event::TrialFailed {
                    generation,
                    trial,
                    error,
                });
            }
        }
        if self.queued == 0 {
            out(Event::Idle { generation });
        }
        self.queued > 0
    }
}
