//! A learning session: the experiment, its ideal signal, the signal learnt so far by
//! eq. (41) and the history of its trials.

use std::sync::Arc;

use nalgebra::Vector2;

use super::ideal::{IdealSolution, ideal_signal, model_ideal_signal};
use super::ilc::{MAX_TRIALS, TrialMetrics, TrialRecord, check_trial_count, run_trial};
use crate::sim::error::{SimError, grouped};
use crate::sim::task::settings::Settings;
use crate::sim::task::setup::Setup;

/// A learning session: the experiment, its ideal signal, the current learned signal
/// and the history of trials.
#[derive(Debug)]
pub struct Session<const N: usize> {
    exp: Arc<Setup<N>>,
    ideal: Result<Arc<IdealSolution<N>>, SimError>,
    /// The model's ideal signal when the world is not the model's.
    model_ideal: Option<Result<Arc<IdealSolution<N>>, SimError>>,
    v: Vec<Vector2<f64>>,
    records: Vec<Arc<TrialRecord<N>>>,
    metrics: Vec<TrialMetrics>,
    keep_records: usize,
}

impl<const N: usize> Session<N> {
    /// Validates the settings and computes the ideal signal. If the ideal signal cannot
    /// be computed (its own error is kept, see [`Session::ideal`]) learning still works.
    pub fn new(settings: &Settings) -> Result<Self, SimError> {
        Ok(Self::from_setup(Arc::new(Setup::new(settings)?)))
    }

    pub fn from_setup(exp: Arc<Setup<N>>) -> Self {
        let ideal = ideal_signal(&exp).map(Arc::new);
        let model_ideal = model_ideal_signal(&exp).map(|r| r.map(Arc::new));
        let v = vec![exp.initial_feedforward(); exp.steps + 1];
        Session {
            exp,
            ideal,
            model_ideal,
            v,
            records: Vec::new(),
            metrics: Vec::new(),
            keep_records: usize::MAX,
        }
    }

    /// Keep the full time series of at most `n` trials (the first and the latest n − 1);
    /// metrics of every trial are always kept.
    pub fn with_record_limit(mut self, n: usize) -> Self {
        self.keep_records = n.max(2);
        self
    }

    pub fn setup(&self) -> &Arc<Setup<N>> {
        &self.exp
    }

    /// The ideal signal of the arm that moves (the true arm, with the disturbances that
    /// repeat): what learning must find.
    pub fn ideal(&self) -> Result<&Arc<IdealSolution<N>>, &SimError> {
        self.ideal.as_ref()
    }

    /// The ideal signal the model predicts, when the world is not the model's (`None`:
    /// it is [`Session::ideal`]).
    pub fn model_ideal(&self) -> Option<Result<&Arc<IdealSolution<N>>, &SimError>> {
        self.model_ideal.as_ref().map(|r| r.as_ref())
    }

    /// The endpoint path the true arm writes when it is given the model's ideal signal
    /// (what a feedforward computed from the model does), when the world is not the
    /// model's; `None` in the model's world or without the model's ideal signal.
    pub fn model_signal_path(&self) -> Option<Result<Vec<[f64; 2]>, SimError>> {
        let model = self.model_ideal.as_ref()?.as_ref().ok()?;
        let v: Vec<Vector2<f64>> = model.v.iter().map(|p| Vector2::from(*p)).collect();
        Some(run_trial(&self.exp, None, &v, 0).map(|r| r.x))
    }

    /// The number of trials run so far.
    pub fn trial_count(&self) -> usize {
        self.metrics.len()
    }

    /// Records kept (see [`Session::with_record_limit`]), oldest first.
    pub fn records(&self) -> &[Arc<TrialRecord<N>>] {
        &self.records
    }

    pub fn metrics(&self) -> &[TrialMetrics] {
        &self.metrics
    }

    /// The learned signal the next trial will apply.
    pub fn next_signal(&self) -> &[Vector2<f64>] {
        &self.v
    }

    /// Runs the next trial. On error the session is left as it was.
    pub fn step(&mut self) -> Result<Arc<TrialRecord<N>>, SimError> {
        let k = self.metrics.len() + 1;
        if k > MAX_TRIALS {
            return Err(SimError::invalid(
                "trials",
                k as f64,
                format!("a session runs at most {} trials", grouped(MAX_TRIALS)),
            ));
        }
        let ideal = self.ideal.as_ref().ok().map(|a| a.as_ref());
        let rec = Arc::new(run_trial(&self.exp, ideal, &self.v, k)?);
        self.v = rec.v_next.iter().map(|p| Vector2::from(*p)).collect();
        self.metrics.push(rec.metrics);
        if self.records.len() >= self.keep_records {
            self.records.remove(1);
        }
        self.records.push(rec.clone());
        Ok(rec)
    }

    /// Runs `n` trials (validated against [`MAX_TRIALS`]); stops at the first error,
    /// keeping the trials that finished.
    pub fn run(&mut self, n: usize) -> Result<(), SimError> {
        check_trial_count(n)?;
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    /// Forgets all trials and the learned signal (v back to v_0).
    pub fn reset(&mut self) {
        let v0 = self.exp.initial_feedforward();
        self.v.iter_mut().for_each(|v| *v = v0);
        self.records.clear();
        self.metrics.clear();
    }
}
