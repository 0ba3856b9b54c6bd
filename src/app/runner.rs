//! Runs the experiment [`Job`]s of the modes so that the UI does not wait on them.
//!
//! Natively a job runs on its own thread; when several are waiting only the newest of
//! each mode runs (a slider drag sends many). In the browser, where there is no thread,
//! a job runs inside [`JobRunner::poll`] — the frame after it was submitted, so the panel
//! shows "running…" first; the experiments take tens of milliseconds there.
//!
//! Every job gets a number; results come back with it, in submission order.

use std::collections::VecDeque;
#[cfg(not(target_arch = "wasm32"))]
use std::sync::mpsc::{Receiver, Sender, TryRecvError};

use super::experiments::{Job, Mode, Outcome};
use crate::sim::SimError;

/// A finished job.
#[derive(Debug)]
pub struct Finished {
    pub id: u64,
    pub mode: Mode,
    /// `None`: replaced by a newer job of the same mode before it started.
    pub result: Option<Result<Outcome, SimError>>,
}

enum Engine {
    #[cfg(not(target_arch = "wasm32"))]
    Thread {
        jobs: Sender<(u64, Job)>,
        results: Receiver<Finished>,
    },
    Inline {
        pending: VecDeque<(u64, Job)>,
    },
}

/// The UI's handle on the experiment runs.
pub struct JobRunner {
    engine: Engine,
    submitted: u64,
    /// Jobs submitted whose answer has not come back (every job is answered, a replaced
    /// one without a result).
    outstanding: usize,
}

impl JobRunner {
    /// A runner on its own thread (natively), inline where threads cannot be spawned.
    pub fn spawn() -> Self {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let (jtx, jrx) = std::sync::mpsc::channel::<(u64, Job)>();
            let (rtx, rrx) = std::sync::mpsc::channel::<Finished>();
            let started = std::thread::Builder::new()
                .name("bernstein-experiments".into())
                .spawn(move || thread_main(jrx, rtx));
            if started.is_ok() {
                return JobRunner {
                    engine: Engine::Thread {
                        jobs: jtx,
                        results: rrx,
                    },
                    submitted: 0,
                    outstanding: 0,
                };
            }
            log::warn!("cannot start the experiment thread; running experiments inline");
        }
        Self::inline()
    }

    /// A runner that runs each job inside [`Self::poll`].
    pub fn inline() -> Self {
        JobRunner {
            engine: Engine::Inline {
                pending: VecDeque::new(),
            },
            submitted: 0,
            outstanding: 0,
        }
    }

    /// Queues a job; returns its number. Never blocks.
    pub fn submit(&mut self, job: Job) -> u64 {
        self.submitted += 1;
        let id = self.submitted;
        self.outstanding += 1;
        match &mut self.engine {
            #[cfg(not(target_arch = "wasm32"))]
            Engine::Thread { jobs, .. } => {
                if jobs.send((id, job)).is_err() {
                    log::error!("the experiment thread has stopped");
                    self.outstanding -= 1;
                }
            }
            Engine::Inline { pending } => pending.push_back((id, job)),
        }
        id
    }

    /// Results since the last call, oldest first. Inline, this runs the waiting jobs
    /// (only the newest of each mode).
    pub fn poll(&mut self) -> Vec<Finished> {
        let out = match &mut self.engine {
            #[cfg(not(target_arch = "wasm32"))]
            Engine::Thread { results, .. } => {
                let mut out = Vec::new();
                loop {
                    match results.try_recv() {
                        Ok(f) => out.push(f),
                        Err(TryRecvError::Empty) => break,
                        Err(TryRecvError::Disconnected) => {
                            self.outstanding = 0;
                            break;
                        }
                    }
                }
                out
            }
            Engine::Inline { pending } => {
                let jobs: Vec<(u64, Job)> = pending.drain(..).collect();
                run_newest(jobs)
            }
        };
        self.outstanding = self.outstanding.saturating_sub(out.len());
        out
    }

    /// Whether a job is waiting or running.
    pub fn is_busy(&self) -> bool {
        self.outstanding > 0
    }

    /// Jobs submitted so far.
    pub fn submitted(&self) -> u64 {
        self.submitted
    }
}

/// Runs the newest job of each mode in `jobs`; the older ones of the same mode are
/// answered without a result (they were replaced before they started).
fn run_newest(jobs: Vec<(u64, Job)>) -> Vec<Finished> {
    let newest = |mode: Mode| {
        jobs.iter()
            .filter(|(_, j)| j.mode() == mode)
            .map(|(id, _)| *id)
            .max()
    };
    let ids: Vec<(u64, Mode, bool)> = jobs
        .iter()
        .map(|(id, j)| (*id, j.mode(), newest(j.mode()) == Some(*id)))
        .collect();
    jobs.into_iter()
        .zip(ids)
        .map(|((id, job), (_, mode, run))| Finished {
            id,
            mode,
            result: run.then(|| job.run()),
        })
        .collect()
}

#[cfg(not(target_arch = "wasm32"))]
fn thread_main(jobs: Receiver<(u64, Job)>, results: Sender<Finished>) {
    loop {
        let Ok(first) = jobs.recv() else {
            return;
        };
        let mut batch = vec![first];
        while let Ok(more) = jobs.try_recv() {
            batch.push(more);
        }
        for f in run_newest(batch) {
            if results.send(f).is_err() {
                return;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::experiments::ModeSettings;
    use crate::sim::presets;

    fn wait(r: &mut JobRunner) -> Vec<Finished> {
        let mut out = Vec::new();
        for _ in 0..2000 {
            out.extend(r.poll());
            if !r.is_busy() {
                return out;
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        panic!("the runner did not finish");
    }

    #[test]
    fn only_the_newest_job_of_a_mode_runs() {
        let s = presets::paper();
        let mut ms = ModeSettings::new(&s);
        for mut r in [JobRunner::inline(), JobRunner::spawn()] {
            let mut ids = Vec::new();
            for x in [0.0, -0.01, -0.02] {
                ms.reach.target = [x, 0.25];
                ids.push(r.submit(ms.job(Mode::Reach, &s).unwrap()));
            }
            assert!(r.is_busy());
            let out = wait(&mut r);
            assert_eq!(out.len(), 3);
            assert_eq!(out.iter().map(|f| f.id).collect::<Vec<_>>(), ids);
            // The last is always run; whatever ran, ran in order.
            let last = out.last().unwrap();
            let Some(Ok(Outcome::Reach(o))) = &last.result else {
                panic!("the newest job has no reach result");
            };
            assert_eq!(o.settings.target, [-0.02, 0.25]);
        }
    }

    #[test]
    fn inline_jobs_run_at_the_next_poll() {
        let s = presets::paper();
        let ms = ModeSettings::new(&s);
        let mut r = JobRunner::inline();
        r.submit(ms.job(Mode::Reach, &s).unwrap());
        r.submit(ms.job(Mode::Geodesic, &s).unwrap());
        let out = r.poll();
        assert!(!r.is_busy());
        assert_eq!(out.len(), 2, "one result per mode");
        assert!(out.iter().all(|f| matches!(f.result, Some(Ok(_)))));
        assert_eq!(out[1].mode, Mode::Geodesic);
    }
}
