//! The one runner for all work off the UI thread: the learning session and every other
//! experiment go through it, so that the UI never waits on the simulation.
//!
//! The work itself is an [`Engine`]: it takes commands and does its work in bounded
//! slices (a trial, an experiment's [`super::Steps::step`]), emitting events. Natively
//! the engine lives on its own thread ([`Runner::spawn`]) and commands are handled between
//! slices, so a new command takes effect within one slice; in the browser, where a thread
//! is not at hand, the same engine runs inside [`Runner::poll`], at most a fixed number
//! of slices a call ([`Runner::inline`]), so no frame is blocked for long.
//!
//! [`JobEngine`] is the engine of a [`JobMode`]: it runs the newest submitted job (an
//! older one still waiting or running is answered without a result) and reports its
//! progress.

use std::collections::VecDeque;
use std::sync::Arc;
#[cfg(not(target_arch = "wasm32"))]
use std::sync::mpsc::{Receiver, Sender, TryRecvError};

use super::{JobMode, Steps};
use crate::sim::{Settings, SimError};

/// Work that the [`Runner`] does: commands in, events out, in bounded slices.
pub trait Engine: Send + 'static {
    type Command: Send + 'static;
    type Event: Send + 'static;

    /// Takes a command (between slices of work).
    fn handle(&mut self, cmd: Self::Command, out: &mut dyn FnMut(Self::Event));

    /// Does one bounded slice of work, if any; returns whether work remains.
    fn work(&mut self, out: &mut dyn FnMut(Self::Event)) -> bool;
}

/// What the engine's side sends back: an event, or "idle after command n".
#[cfg(not(target_arch = "wasm32"))]
enum Message<Ev> {
    Event(Ev),
    Idle(u64),
}

/// A timed poll works at least this many times as long as the frame spends elsewhere.
const PAINT_FACTOR: f64 = 3.0;
/// The most a timed poll works [ms] (the page still answers about once a second).
const MAX_BUDGET_MS: f64 = 1000.0;

enum Place<E: Engine> {
    #[cfg(not(target_arch = "wasm32"))]
    Thread {
        commands: Sender<(u64, E::Command)>,
        messages: Receiver<Message<E::Event>>,
    },
    Inline {
        engine: Box<E>,
        pending: VecDeque<E::Command>,
        slices_per_poll: usize,
        /// Slices go on, past `slices_per_poll`, while this much time has not passed since
        /// the poll began: (budget [ms], the clock [ms]).
        budget: Option<(f64, fn() -> f64)>,
        /// When the last poll that left work to do ended [ms]: the time from then to the
        /// next poll is the frame's (its painting).
        paced: Option<f64>,
        more: bool,
    },
}

/// The UI's handle on an [`Engine`].
pub struct Runner<E: Engine> {
    place: Place<E>,
    /// Commands sent so far.
    sent: u64,
    /// The last command after which the engine reported being idle.
    idle_after: u64,
    stopped: bool,
}

impl<E: Engine> Runner<E> {
    /// The engine on its own thread named `name`; inline (one slice a poll) where threads
    /// cannot be spawned.
    pub fn spawn(engine: E, name: &str) -> Self {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let (ctx, crx) = std::sync::mpsc::channel::<(u64, E::Command)>();
            let (mtx, mrx) = std::sync::mpsc::channel::<Message<E::Event>>();
            let engine = Box::new(engine);
            // The engine comes back if the thread cannot start.
            let slot = Arc::new(std::sync::Mutex::new(Some(engine)));
            let for_thread = Arc::clone(&slot);
            let started = std::thread::Builder::new()
                .name(name.to_string())
                .spawn(move || {
                    let engine = for_thread.lock().ok().and_then(|mut e| e.take());
                    if let Some(engine) = engine {
                        thread_main(*engine, crx, mtx);
                    }
                });
            match started {
                Ok(_) => Runner {
                    place: Place::Thread {
                        commands: ctx,
                        messages: mrx,
                    },
                    sent: 0,
                    idle_after: 0,
                    stopped: false,
                },
                Err(e) => {
                    log::warn!("cannot start the thread `{name}` ({e}); running it inline");
                    // The thread never ran, so the engine is still in its slot.
                    let engine = match slot.lock() {
                        Ok(mut g) => g.take(),
                        Err(poisoned) => poisoned.into_inner().take(),
                    };
                    #[allow(clippy::expect_used)]
                    let engine = engine.expect("a thread that did not start left its engine");
                    Self::inline_boxed(engine, 1)
                }
            }
        }
        #[cfg(target_arch = "wasm32")]
        {
            let _ = name;
            Self::inline(engine, 1)
        }
    }

    /// The engine inside [`Runner::poll`], at most `slices_per_poll` slices a call.
    pub fn inline(engine: E, slices_per_poll: usize) -> Self {
        Self::inline_boxed(Box::new(engine), slices_per_poll)
    }

    /// The engine inside [`Runner::poll`], as many slices a call as fit in `budget_ms` of
    /// `clock` (at least one): a frame does as much work as it can afford, then paints.
    pub fn inline_timed(engine: E, budget_ms: f64, clock: fn() -> f64) -> Self {
        Self::inline_with(Box::new(engine), 1, Some((budget_ms, clock)))
    }

    fn inline_boxed(engine: Box<E>, slices_per_poll: usize) -> Self {
        Self::inline_with(engine, slices_per_poll, None)
    }

    fn inline_with(
        engine: Box<E>,
        slices_per_poll: usize,
        budget: Option<(f64, fn() -> f64)>,
    ) -> Self {
        Runner {
            place: Place::Inline {
                engine,
                pending: VecDeque::new(),
                slices_per_poll: slices_per_poll.max(1),
                budget,
                paced: None,
                more: false,
            },
            sent: 0,
            idle_after: 0,
            stopped: false,
        }
    }

    /// Whether the engine runs on its own thread.
    pub fn is_threaded(&self) -> bool {
        match self.place {
            #[cfg(not(target_arch = "wasm32"))]
            Place::Thread { .. } => true,
            Place::Inline { .. } => false,
        }
    }

    /// Sends a command; never blocks.
    pub fn send(&mut self, cmd: E::Command) {
        self.sent += 1;
        match &mut self.place {
            #[cfg(not(target_arch = "wasm32"))]
            Place::Thread { commands, .. } => {
                if commands.send((self.sent, cmd)).is_err() {
                    log::error!("a simulation thread has stopped");
                    self.stopped = true;
                }
            }
            Place::Inline { pending, .. } => pending.push_back(cmd),
        }
    }

    /// Events since the last call, oldest first. Inline, this is where the work happens.
    pub fn poll(&mut self) -> Vec<E::Event> {
        let mut out = Vec::new();
        match &mut self.place {
            #[cfg(not(target_arch = "wasm32"))]
            Place::Thread { messages, .. } => loop {
                match messages.try_recv() {
                    Ok(Message::Event(e)) => out.push(e),
                    Ok(Message::Idle(n)) => self.idle_after = self.idle_after.max(n),
                    Err(TryRecvError::Empty) => break,
                    Err(TryRecvError::Disconnected) => {
                        self.stopped = true;
                        break;
                    }
                }
            },
            Place::Inline {
                engine,
                pending,
                slices_per_poll,
                budget,
                paced,
                more,
            } => {
                let start = budget.map(|(_, clock)| clock());
                // The work of a poll lasts its budget, or PAINT_FACTOR times what the
                // frame spends elsewhere when that is longer (a slow, software-rendered
                // page): the work keeps at least three quarters of the time.
                let budget_ms = match (*budget, start) {
                    (Some((ms, _)), Some(t0)) => {
                        let paint = paced.map_or(0.0, |end| t0 - end);
                        ms.max((PAINT_FACTOR * paint).min(MAX_BUDGET_MS))
                    }
                    _ => 0.0,
                };
                let mut push = |e| out.push(e);
                while let Some(cmd) = pending.pop_front() {
                    engine.handle(cmd, &mut push);
                    *more = true;
                }
                let mut slices = 0;
                loop {
                    *more = engine.work(&mut push);
                    slices += 1;
                    let time_left = match (*budget, start) {
                        (Some((_, clock)), Some(t0)) => clock() - t0 < budget_ms,
                        _ => false,
                    };
                    if !*more || (slices >= *slices_per_poll && !time_left) {
                        break;
                    }
                }
                if !*more {
                    self.idle_after = self.sent;
                }
                // Only the gap between two polls with work between them is a frame's.
                *paced = match (*budget, *more) {
                    (Some((_, clock)), true) => Some(clock()),
                    _ => None,
                };
            }
        }
        out
    }

    /// Whether a command is still being worked on (as far as the messages received tell).
    pub fn is_busy(&self) -> bool {
        !self.stopped && self.idle_after < self.sent
    }

    /// Commands sent so far.
    pub fn sent(&self) -> u64 {
        self.sent
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn thread_main<E: Engine>(
    mut engine: E,
    commands: Receiver<(u64, E::Command)>,
    messages: Sender<Message<E::Event>>,
) {
    let mut send = |e| {
        let _ = messages.send(Message::Event(e));
    };
    let mut last = 0;
    let mut more = false;
    loop {
        // Every command that has arrived; wait for one only when idle.
        loop {
            let next = if more {
                match commands.try_recv() {
                    Ok(c) => Some(c),
                    Err(TryRecvError::Empty) => None,
                    Err(TryRecvError::Disconnected) => return,
                }
            } else {
                let _ = messages.send(Message::Idle(last));
                match commands.recv() {
                    Ok(c) => Some(c),
                    Err(_) => return,
                }
            };
            let Some((n, cmd)) = next else { break };
            engine.handle(cmd, &mut send);
            last = n;
            more = true;
        }
        more = engine.work(&mut send);
    }
}

/// What the app asks of a [`JobEngine`].
#[derive(Debug)]
pub enum JobCommand<P> {
    /// Run the mode with these settings and parameters (replacing any older job).
    Submit {
        id: u64,
        base: Box<Settings>,
        params: P,
    },
    /// Drop the job in flight (answered without a result).
    Cancel,
}

/// What a [`JobEngine`] reports.
#[derive(Debug)]
pub enum JobEvent<O> {
    /// How far job `id` is, in [0, 1].
    Progress { id: u64, fraction: f64 },
    /// Job `id`'s outcome as far as it has come (after each slice of a run that has
    /// partial results, [`Steps::partial`]).
    Partial { id: u64, outcome: Arc<O> },
    /// Job `id` is over; `None`: replaced or cancelled before it finished.
    Finished {
        id: u64,
        result: Option<Result<Arc<O>, SimError>>,
    },
}

/// A job in flight: its number and its run.
type Job<O> = (u64, Box<dyn Steps<O>>);

/// The engine of a [`JobMode`]: the newest job runs, slice by slice.
pub struct JobEngine<M: JobMode> {
    mode: &'static M,
    current: Option<Job<M::Outcome>>,
}

impl<M: JobMode> JobEngine<M> {
    pub fn new(mode: &'static M) -> Self {
        JobEngine {
            mode,
            current: None,
        }
    }

    fn drop_current(&mut self, out: &mut dyn FnMut(JobEvent<M::Outcome>)) {
        if let Some((id, _)) = self.current.take() {
            out(JobEvent::Finished { id, result: None });
        }
    }
}

impl<M: JobMode> Engine for JobEngine<M> {
    type Command = JobCommand<M::Params>;
    type Event = JobEvent<M::Outcome>;

    fn handle(&mut self, cmd: Self::Command, out: &mut dyn FnMut(Self::Event)) {
        self.drop_current(out);
        if let JobCommand::Submit { id, base, params } = cmd {
            self.current = Some((id, self.mode.start(*base, params)));
        }
    }

    fn work(&mut self, out: &mut dyn FnMut(Self::Event)) -> bool {
        let Some((id, steps)) = &mut self.current else {
            return false;
        };
        let id = *id;
        match steps.step() {
            None => {
                out(JobEvent::Progress {
                    id,
                    fraction: steps.progress(),
                });
                if let Some(o) = steps.partial() {
                    out(JobEvent::Partial {
                        id,
                        outcome: Arc::new(o),
                    });
                }
                true
            }
            Some(result) => {
                self.current = None;
                out(JobEvent::Finished {
                    id,
                    result: Some(result.map(Arc::new)),
                });
                false
            }
        }
    }
}

/// The runner of a [`JobMode`].
pub type JobRunner<M> = Runner<JobEngine<M>>;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::reach::Reach;
    use crate::sim::task::presets;

    /// An engine that does `n` slices of nothing for the command `n`, one event each.
    #[derive(Default)]
    struct Counter {
        left: usize,
    }

    impl Engine for Counter {
        type Command = usize;
        type Event = usize;

        fn handle(&mut self, n: usize, _out: &mut dyn FnMut(usize)) {
            self.left = n;
        }

        fn work(&mut self, out: &mut dyn FnMut(usize)) -> bool {
            if self.left == 0 {
                return false;
            }
            self.left -= 1;
            out(self.left);
            self.left > 0
        }
    }

    fn wait<E: Engine>(r: &mut Runner<E>) -> Vec<E::Event> {
        let mut out = Vec::new();
        for _ in 0..4000 {
            out.extend(r.poll());
            if !r.is_busy() {
                return out;
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        panic!("the runner did not finish");
    }

    fn finished<O>(events: &[JobEvent<O>]) -> Vec<(u64, bool)> {
        events
            .iter()
            .filter_map(|e| match e {
                JobEvent::Finished { id, result } => Some((*id, result.is_some())),
                JobEvent::Progress { .. } | JobEvent::Partial { .. } => None,
            })
            .collect()
    }

    #[test]
    fn the_newest_job_runs_and_every_job_is_answered_in_order() {
        use crate::experiments::JobMode;
        let s = presets::paper();
        let inline = Runner::inline(JobEngine::new(&Reach), 1);
        let threaded = Runner::spawn(JobEngine::new(&Reach), "test-reach");
        for mut r in [inline, threaded] {
            for (id, x) in [(1, 0.0), (2, -0.01), (3, -0.02)] {
                let mut params = Reach.default_params(&s);
                params.target = [x, 0.25];
                r.send(JobCommand::Submit {
                    id,
                    base: Box::new(s.clone()),
                    params,
                });
            }
            assert!(r.is_busy());
            let events = wait(&mut r);
            let done = finished(&events);
            assert_eq!(done.iter().map(|d| d.0).collect::<Vec<_>>(), [1, 2, 3]);
            assert!(done[2].1, "the newest job has a result");
            let Some(JobEvent::Finished {
                result: Some(Ok(o)),
                ..
            }) = events.last()
            else {
                panic!("no reach result last");
            };
            assert_eq!(o.settings.target, [-0.02, 0.25]);
        }
    }

    #[test]
    fn a_run_with_partial_results_sends_them_after_each_slice() {
        use crate::experiments::sweep::{Sweep, default_params, run::default_batch};
        let s = presets::paper();
        let mut params = default_params();
        params.x.count = default_batch() + 1;
        params.y.count = 1;
        params.trials = 1;
        let mut r = Runner::inline(JobEngine::new(&Sweep), 1);
        r.send(JobCommand::Submit {
            id: 1,
            base: Box::new(s.clone()),
            params: params.clone(),
        });
        let first = r.poll();
        let partial: Vec<usize> = first
            .iter()
            .filter_map(|e| match e {
                JobEvent::Partial { id: 1, outcome } => Some(outcome.done),
                _ => None,
            })
            .collect();
        assert_eq!(partial, [default_batch()]);
        let rest = wait(&mut r);
        assert_eq!(finished(&rest), [(1, true)]);
        // Modes without partial results send none (reach: a single slice).
        let mut r = Runner::inline(JobEngine::new(&Reach), 1);
        use crate::experiments::JobMode;
        r.send(JobCommand::Submit {
            id: 1,
            base: Box::new(s.clone()),
            params: Reach.default_params(&s),
        });
        let events = wait(&mut r);
        assert!(!events.iter().any(|e| matches!(e, JobEvent::Partial { .. })));
    }

    #[test]
    fn a_timed_inline_runner_works_until_its_budget_is_spent() {
        use std::sync::atomic::{AtomicU64, Ordering};
        // A clock that advances 1 ms each time it is read.
        static NOW: AtomicU64 = AtomicU64::new(0);
        fn clock() -> f64 {
            NOW.fetch_add(1, Ordering::SeqCst) as f64
        }
        let mut r = Runner::inline_timed(Counter::default(), 5.0, clock);
        r.send(100);
        let n = r.poll().len();
        // Read once at the start and once per slice: five slices fit in 5 ms.
        assert!((4..=6).contains(&n), "{n} slices");
        // A frame that spends 10 ms elsewhere: the next poll works three times that.
        NOW.fetch_add(10, Ordering::SeqCst);
        let n = r.poll().len();
        assert!((30..=36).contains(&n), "{n} slices after a 10 ms paint");
        // Work that ends early stops at once.
        let mut r = Runner::inline_timed(Counter::default(), 1e9, clock);
        r.send(3);
        assert_eq!(r.poll().len(), 3);
        assert!(!r.is_busy());
    }

    #[test]
    fn inline_work_happens_in_poll_and_cancel_answers_without_a_result() {
        use crate::experiments::JobMode;
        let s = presets::paper();
        let mut r = Runner::inline(JobEngine::new(&Reach), 1);
        r.send(JobCommand::Submit {
            id: 7,
            base: Box::new(s.clone()),
            params: Reach.default_params(&s),
        });
        r.send(JobCommand::Cancel);
        assert!(r.is_busy(), "nothing runs before the poll");
        let events = r.poll();
        assert!(!r.is_busy());
        assert_eq!(finished(&events), [(7, false)]);
    }
}
