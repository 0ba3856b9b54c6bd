//! Learning's session through the engine on the one runner: loads, trials asked and received, the events of the newest generation.

use super::*;

impl LearningView {
    /// Learns `n` trials as soon as the settings are loaded.
    pub fn learn(&mut self, n: usize) {
        if self.load_pending {
            self.run_after_load = self.run_after_load.max(n);
        } else {
            self.run(n);
        }
    }

    pub(crate) fn send(&mut self, cmd: Command) {
        self.runner.send(cmd);
    }

    /// Starts a new session with the edited settings.
    pub(crate) fn send_load(&mut self, settings: &Settings, now: f64) {
        if self.loads_sent > 0 {
            self.end_tour();
        }
        let relearn = if self.trials_ui.relearn {
            (self.history.len() + self.queued).max(self.relearn_goal)
        } else {
            0
        };
        self.relearn_goal = relearn;
        self.run_after_load = if self.load_pending {
            self.run_after_load.max(relearn)
        } else {
            relearn
        };
        self.loads_sent += 1;
        self.send(Command::Load(Box::new(settings.clone())));
        self.load_pending = true;
        self.queued = 0;
        self.dirty = false;
        self.throttle.sent(now);
    }

    pub(crate) fn run(&mut self, n: usize) {
        if n == 0 {
            return;
        }
        self.send(Command::Run(n));
        self.queued += n;
    }

    /// Handles the runner's events; those of replaced sessions are dropped.
    pub fn poll_runner(&mut self) {
        for ev in self.runner.poll() {
            let generation = match &ev {
                Event::Loaded { generation, .. }
                | Event::LoadFailed { generation, .. }
                | Event::Trial { generation, .. }
                | Event::TrialFailed { generation, .. }
                | Event::Reset { generation }
                | Event::Idle { generation } => *generation,
            };
            if generation < self.loads_sent {
                continue;
            }
            match ev {
                Event::Loaded {
                    setup,
                    ideal,
                    model_path,
                    ..
                } => {
                    self.load_pending = false;
                    self.history.clear();
                    self.trials_ui.on_clear();
                    self.error = None;
                    self.notes.retain(|n| !n.starts_with("no ideal signal"));
                    if let Err(e) = &ideal {
                        self.notes.push(format!("no ideal signal: {e}"));
                    }
                    self.loaded = Some(Loaded {
                        setup,
                        ideal,
                        model_path,
                    });
                    let n = std::mem::take(&mut self.run_after_load);
                    self.run(n);
                }
                Event::LoadFailed { error, .. } => {
                    self.load_pending = false;
                    self.run_after_load = 0;
                    self.error = Some(format!(
                        "settings not applied: {error}{}",
                        if self.loaded.is_some() {
                            " (the previous session is kept)"
                        } else {
                            ""
                        }
                    ));
                }
                Event::Trial { record, .. } => {
                    if self.history.push(record) {
                        self.trials_ui.on_trial(self.history.len());
                        self.error = None;
                    }
                    self.queued = self.queued.saturating_sub(1);
                }
                Event::TrialFailed { trial, error, .. } => {
                    self.queued = 0;
                    self.error = Some(format!(
                        "trial {trial} failed: {error}; the {} trial{} before it are kept",
                        self.history.len(),
                        if self.history.len() == 1 { "" } else { "s" }
                    ));
                }
                Event::Reset { .. } => {
                    self.queued = 0;
                    self.relearn_goal = 0;
                    self.history.clear();
                    self.trials_ui.on_clear();
                    self.error = None;
                }
                Event::Idle { .. } => self.queued = 0,
            }
        }
    }

    pub(crate) fn runner_state(&self) -> RunnerState {
        if self.load_pending {
            RunnerState::Loading
        } else if self.queued > 0 {
            RunnerState::Learning(self.queued)
        } else {
            RunnerState::Idle
        }
    }

    pub(crate) fn apply(&mut self, action: TrialsAction) {
        self.end_tour();
        match action {
            TrialsAction::Run(n) => self.run(n),
            TrialsAction::Reset => {
                self.send(Command::Reset);
                self.queued = 0;
            }
            TrialsAction::Cancel => self.send(Command::Cancel),
        }
    }
}
