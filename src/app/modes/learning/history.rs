//! What the app remembers of the trials of one session, with bounded memory.
//!
//! * metrics of **every** trial (a few dozen bytes each);
//! * the full [`TrialRecord`] (≈ 270 kB for the paper's 2 s at 1 ms) of the last
//!   [`KEEP_RECENT`] trials and of the *landmark* trials 1, 2, 3, 5, 10, 20, 30, 50, 100, …
//!   (what Figs. 5–7 of the paper compare);
//! * an endpoint path of older trials, decimated by [`PATH_DECIMATION`], thinned to at most
//!   about [`MAX_PATHS`] paths (every 2nd, 4th, … old trial) as the session grows.
//!
//! So 10 000 trials hold ≈ 70 full records and ≤ ~1000 short paths.

use std::collections::BTreeMap;
use std::sync::Arc;

use crate::sim::{PAPER_DOF, TrialMetrics, TrialRecord};
use crate::view::TrialPath;

/// Full records kept for the most recent trials.
pub const KEEP_RECENT: usize = 50;
/// Every n-th sample of an old trial's endpoint path is kept.
pub const PATH_DECIMATION: usize = 10;
/// Soft cap on the number of stored paths.
pub const MAX_PATHS: usize = 1000;
/// Trials up to this number keep their (decimated) path whatever the thinning.
const ALWAYS_PATH: usize = 100;

pub type Record = Arc<TrialRecord<PAPER_DOF>>;

/// Whether trial k is a landmark: m·10^e with m ∈ {1, 2, 3, 5}.
pub fn is_landmark(k: usize) -> bool {
    if k == 0 {
        return false;
    }
    let mut m = k;
    while m >= 10 && m.is_multiple_of(10) {
        m /= 10;
    }
    matches!(m, 1 | 2 | 3 | 5)
}

/// The trials of one session as the app keeps them.
#[derive(Default)]
pub struct TrialHistory {
    metrics: Vec<TrialMetrics>,
    records: BTreeMap<usize, Record>,
    paths: BTreeMap<usize, TrialPath>,
    /// Old non-landmark paths are kept only for trials divisible by this (a power of two).
    path_stride: usize,
}

impl TrialHistory {
    pub fn new() -> Self {
        Self {
            path_stride: 1,
            ..Self::default()
        }
    }

    /// Forget everything (a new session).
    pub fn clear(&mut self) {
        *self = Self::new();
    }

    /// Number of trials so far (k of the latest).
    pub fn len(&self) -> usize {
        self.metrics.len()
    }

    pub fn is_empty(&self) -> bool {
        self.metrics.is_empty()
    }

    /// Metrics of every trial, trial 1 first.
    pub fn metrics(&self) -> &[TrialMetrics] {
        &self.metrics
    }

    /// Metrics of trial k (from 1).
    pub fn metrics_of(&self, k: usize) -> Option<&TrialMetrics> {
        k.checked_sub(1).and_then(|i| self.metrics.get(i))
    }

    /// The full record of trial k, if it is still kept.
    pub fn record(&self, k: usize) -> Option<&Record> {
        self.records.get(&k)
    }

    /// The latest trial's record.
    pub fn latest(&self) -> Option<&Record> {
        self.records.values().next_back()
    }

    /// Number of full records kept.
    pub fn record_count(&self) -> usize {
        self.records.len()
    }

    /// Number of endpoint paths kept.
    pub fn path_count(&self) -> usize {
        self.paths.len()
    }

    /// Samples held in records and paths (a measure of memory use).
    pub fn stored_samples(&self) -> usize {
        self.records.values().map(|r| r.t.len()).sum::<usize>()
            + self.paths.values().map(|p| p.points.len()).sum::<usize>()
    }

    /// Adds the next trial. A record that does not continue the sequence (k ≠ len + 1)
    /// is ignored and `false` returned.
    pub fn push(&mut self, record: Record) -> bool {
        let k = record.trial;
        if k != self.metrics.len() + 1 {
            log::warn!(
                "trial {k} out of sequence after {} (ignored)",
                self.metrics.len()
            );
            return false;
        }
        self.metrics.push(record.metrics);
        self.paths.insert(k, TrialPath::of(&record));
        self.records.insert(k, record);
        // The trial that just left the recent window: keep its record only if it is a
        // landmark, and a decimated path.
        if let Some(old) = k.checked_sub(KEEP_RECENT).filter(|&o| o > 0) {
            if !is_landmark(old) {
                self.records.remove(&old);
            }
            if let Some(p) = self.paths.get_mut(&old) {
                *p = p.decimated(PATH_DECIMATION);
            }
        }
        if self.paths.len() > MAX_PATHS {
            self.thin_paths();
        }
        true
    }

    fn keeps_path(&self, j: usize) -> bool {
        let k = self.metrics.len();
        j <= ALWAYS_PATH
            || j + KEEP_RECENT > k
            || is_landmark(j)
            || j.is_multiple_of(self.path_stride)
    }

    fn thin_paths(&mut self) {
        while self.paths.len() > MAX_PATHS {
            let before = self.paths.len();
            self.path_stride *= 2;
            let keep: Vec<usize> = self
                .paths
                .keys()
                .copied()
                .filter(|&j| self.keeps_path(j))
                .collect();
            self.paths.retain(|j, _| keep.binary_search(j).is_ok());
            if self.paths.len() == before {
                break;
            }
        }
    }

    /// At most `max` kept paths of trials 1..=upto, spread evenly on a log scale of the
    /// trial number (all of them if there are few), oldest first; trial `upto` (or the
    /// nearest kept one below it) is always last.
    pub fn paths_up_to(&self, upto: usize, max: usize) -> Vec<TrialPath> {
        log_spaced(&self.paths, upto, max)
            .into_iter()
            .map(|(_, p)| p.clone())
            .collect()
    }

    /// At most `max` kept full records of trials 1..=upto, log-spaced as
    /// [`Self::paths_up_to`].
    pub fn records_up_to(&self, upto: usize, max: usize) -> Vec<Record> {
        log_spaced(&self.records, upto, max)
            .into_iter()
            .map(|(_, r)| r.clone())
            .collect()
    }

    /// The nearest trial ≤ k whose full record is kept.
    pub fn record_at_or_before(&self, k: usize) -> Option<&Record> {
        self.records.range(..=k).next_back().map(|(_, r)| r)
    }
}

/// Up to `max` entries with keys ≤ `upto`, chosen at log-spaced trial numbers.
fn log_spaced<T>(map: &BTreeMap<usize, T>, upto: usize, max: usize) -> Vec<(usize, &T)> {
    let max = max.max(1);
    let candidates = map.range(1..=upto);
    let count = map.range(1..=upto).count();
    if count <= max {
        return candidates.map(|(k, v)| (*k, v)).collect();
    }
    let last = map.range(..=upto).next_back().map(|(k, _)| *k).unwrap_or(1);
    let mut out: Vec<(usize, &T)> = Vec::with_capacity(max);
    let ln_last = (last as f64).ln();
    for i in 0..max {
        let target = (ln_last * i as f64 / (max - 1).max(1) as f64).exp().round() as usize;
        // The first kept key ≥ target (and after the previous pick).
        let from = out.last().map_or(target, |(k, _)| target.max(k + 1));
        if let Some((k, v)) = map.range(from..=last).next() {
            out.push((*k, v));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::TrialMetrics;

    fn fake(k: usize, n: usize) -> Record {
        Arc::new(TrialRecord {
            trial: k,
            t: vec![0.0; n],
            q: vec![[0.0; PAPER_DOF]; n],
            q_dot: vec![[0.0; PAPER_DOF]; n],
            x: vec![[k as f64, 0.0]; n],
            x_dot: vec![[0.0; 2]; n],
            v: vec![[0.0; 2]; n],
            v_next: vec![[0.0; 2]; n],
            metrics: TrialMetrics {
                trial: k,
                rms_pos_err: 1.0 / k as f64,
                max_pos_err: 2.0 / k as f64,
                rms_pos_err_inked: None,
                rms_pos_err_measured: None,
                rms_vel_err: 0.0,
                rms_v_err: None,
                rms_v_applied_err: None,
                rms_q_err: None,
            },
        })
    }

    #[test]
    fn landmarks() {
        let l: Vec<usize> = (1..=1000).filter(|&k| is_landmark(k)).collect();
        assert_eq!(
            l,
            vec![1, 2, 3, 5, 10, 20, 30, 50, 100, 200, 300, 500, 1000]
        );
    }

    #[test]
    fn memory_stays_bounded_over_10000_trials() {
        let mut h = TrialHistory::new();
        for k in 1..=10_000 {
            assert!(h.push(fake(k, 201)));
        }
        assert_eq!(h.len(), 10_000);
        assert_eq!(h.metrics().len(), 10_000);
        // The last 50 and the landmarks.
        assert!(h.record(10_000).is_some() && h.record(9_951).is_some());
        assert!(h.record(9_950).is_none());
        assert!(h.record(1).is_some() && h.record(3).is_some() && h.record(5_000).is_some());
        assert!(h.record_count() <= KEEP_RECENT + 20, "{}", h.record_count());
        assert!(h.path_count() <= MAX_PATHS + 1, "{}", h.path_count());
        // Recent paths are full resolution, old ones decimated.
        assert_eq!(h.paths[&10_000].points.len(), 201);
        assert_eq!(h.paths[&1].points.len(), 21);
        assert!(h.stored_samples() < 100 * 201 + (MAX_PATHS + 1) * 201);
    }

    #[test]
    fn out_of_sequence_records_are_ignored() {
        let mut h = TrialHistory::new();
        assert!(h.push(fake(1, 3)));
        assert!(!h.push(fake(3, 3)));
        assert_eq!(h.len(), 1);
    }

    #[test]
    fn log_spaced_selection_ends_at_the_selected_trial() {
        let mut h = TrialHistory::new();
        for k in 1..=500 {
            h.push(fake(k, 11));
        }
        let p = h.paths_up_to(400, 12);
        assert_eq!(p.len(), 12);
        assert_eq!(p[0].trial, 1);
        assert_eq!(p.last().unwrap().trial, 400);
        assert!(p.windows(2).all(|w| w[0].trial < w[1].trial));
        let few = h.paths_up_to(5, 40);
        assert_eq!(
            few.iter().map(|p| p.trial).collect::<Vec<_>>(),
            vec![1, 2, 3, 4, 5]
        );
        let r = h.records_up_to(500, 6);
        assert_eq!(r.first().unwrap().trial, 1);
        assert_eq!(r.last().unwrap().trial, 500);
        assert_eq!(h.record_at_or_before(449).unwrap().trial, 300);
    }
}
