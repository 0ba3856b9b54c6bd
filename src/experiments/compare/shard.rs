//! A share of the comparison (`bernstein compare --shard K/N`) as a document, and the join
//! of the shares into the whole comparison (`bernstein compare-merge`, the Python
//! package's executors).
//!
//! The JSON of a share is `compare --json`'s of the units it ran (a learner's seeds, see
//! [`crate::sim::paper::compare`]) with one more field, `shard`: {`k`, `n`, `units_total`,
//! `compare` (the comparison's settings), `settings` (the learning settings it ran on),
//! `tracks` [{`learner`, `seed` (from 0), `curve` [{`rollouts`, `rms` [m]}], `paths` (the
//! first seed's, [{`rollouts`, `x` [m]}]), `failed`}], `model` {`rms` [m], `path` [m]} or
//! null (the share without the model's unit), `basis` {`fit`, `optimum` ([rms [m], path
//! [m]] or null each), `optimum_failed`} (every share computes them: they are the
//! settings'),
//! `target` [m], `seconds`, `compute_seconds`}. Every unit's result is a function of the
//! settings and its seed only, so the join of the shares is the comparison one run gives,
//! to the last bit (but its times).

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::run::CompareOutcome;
use crate::experiments::sweep::doc::first_difference;
use crate::sim::paper::compare::arms::{chain_world_is_random, world_is_random};
use crate::sim::paper::compare::{
    BasisLines, CompareResult, CompareSettings, Learner, LearnerResult, TrackResult,
};
use crate::sim::task::chain::ChainSetup;
use crate::sim::tools::shard::Shard;
use crate::sim::{PAPER_DOF, Settings, Setup};

/// The model's line in a share: its RMS error and path [m].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelLine {
    pub rms: f64,
    pub path: Vec<[f64; 2]>,
}

/// What a share of the comparison carries for the join (the field `shard` of its JSON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(expecting = "a share of a comparison: an object with k, n, compare, settings, tracks, …")]
pub struct ShardDoc {
    pub k: usize,
    pub n: usize,
    /// The units of the whole comparison.
    pub units_total: usize,
    pub compare: CompareSettings,
    pub settings: Settings,
    pub tracks: Vec<TrackResult>,
    pub model: Option<ModelLine>,
    /// v_d fitted in the basis and the basis optimum.
    pub basis: BasisLines,
    pub target: Vec<[f64; 2]>,
    pub seconds: f64,
    pub compute_seconds: f64,
}

/// The world of the comparison `p` on `base` draws at random in each trial.
pub fn random(p: &CompareSettings, base: &Settings) -> bool {
    match &p.arm {
        Some(arm) => chain_world_is_random(arm),
        None => world_is_random(base),
    }
}

impl ShardDoc {
    /// The share `o` of the comparison `p` (all of it without a share asked for).
    pub fn new(p: &CompareSettings, o: &CompareOutcome) -> Self {
        let r = &o.result;
        let shard = p.shard.unwrap_or(Shard::ALL);
        let model = r.learner(Learner::Model).map(|m| ModelLine {
            rms: m.final_rms,
            path: m.paths.first().map(|p| p.x.clone()).unwrap_or_default(),
        });
        ShardDoc {
            k: shard.k,
            n: shard.n,
            units_total: p.units(random(p, &o.base)).len(),
            compare: p.clone(),
            settings: o.base.clone(),
            tracks: r.tracks.clone(),
            model,
            basis: BasisLines {
                fit: r.basis_fit.clone(),
                optimum: r.basis_optimum.clone(),
                optimum_failed: r.basis_optimum_failed.clone(),
            },
            target: r.target.clone(),
            seconds: o.seconds,
            compute_seconds: o.compute_seconds,
        }
    }

    /// The units this document holds a finished result of (a track that ran to its
    /// budget or stopped, the model's line), on `dims` task axes.
    fn done(&self, dims: usize) -> usize {
        let p = &self.compare;
        let tracks = self
            .tracks
            .iter()
            .filter(|t| t.failed.is_some() || ends(t, p, dims))
            .count();
        tracks + usize::from(self.model.is_some())
    }

    /// Checks what the document says of itself (a damaged or hand-edited share): its
    /// share K/N, the settings, and every track a unit of them. The message names the
    /// field.
    pub fn check(&self) -> Result<(), String> {
        if self.n == 0 || !(1..=self.n).contains(&self.k) {
            return Err(format!(
                "shard.k, shard.n: {}/{} needs 1 ≤ K ≤ N",
                self.k, self.n
            ));
        }
        self.compare
            .validate()
            .map_err(|e| format!("shard.compare: {e}"))?;
        let units = self.compare.units(random(&self.compare, &self.settings));
        if self.units_total != units.len() {
            return Err(format!(
                "shard.units_total: {} is not the {} units of its settings",
                self.units_total,
                units.len()
            ));
        }
        for (i, t) in self.tracks.iter().enumerate() {
            if !units.contains(&(t.learner, t.seed)) || t.learner == Learner::Model {
                return Err(format!(
                    "shard.tracks[{i}]: {} seed {} is not a unit of its settings",
                    t.learner.key(),
                    t.seed + 1
                ));
            }
            if t.curve.len() > self.compare.budget {
                return Err(format!(
                    "shard.tracks[{i}].curve: {} points for a budget of {} rollouts",
                    t.curve.len(),
                    self.compare.budget
                ));
            }
        }
        Ok(())
    }

    /// The comparison again (the units not in the document are missing: a partial one).
    pub fn outcome(&self) -> Result<CompareOutcome, String> {
        let p = &self.compare;
        let planar = Setup::<PAPER_DOF>::new(&self.settings).map_err(|e| e.to_string())?;
        let chain = match &p.arm {
            Some(arm) => Some(Arc::new(ChainSetup::new(arm).map_err(|e| e.to_string())?)),
            None => None,
        };
        let model = self
            .model
            .as_ref()
            .map(|m| LearnerResult::model(m.rms, m.path.clone()));
        let dims = chain.as_ref().map_or(2, |c| c.space.dims);
        let result = CompareResult::assemble(
            p,
            model,
            self.basis.clone(),
            self.target.clone(),
            self.tracks.clone(),
        );
        Ok(CompareOutcome {
            result,
            arm: planar.arm().clone(),
            q0: planar.q0.into(),
            base: planar.settings.clone(),
            chain,
            seconds: self.seconds,
            compute_seconds: self.compute_seconds,
            partial: self.done(dims) < self.units_total,
        })
    }
}

/// `t` ran to the end of `budget`: its last point is the last a learner of its kind can
/// reach within it (on `dims` task axes: CMA-ES's population depends on them).
fn ends(t: &TrackResult, p: &CompareSettings, dims: usize) -> bool {
    let (budget, last) = (p.budget, t.curve.last().map_or(0, |q| q.rollouts));
    if t.learner.searches() {
        last + p.per_update(t.learner, dims) > budget
    } else {
        last >= budget
    }
}

/// Joins the shares of one comparison: the same settings, no unit twice with different
/// results. The result is the whole comparison (`k`/`n` 1/1, the times summed); units no
/// share holds are missing (the outcome is then partial). Each share is checked first.
pub fn merge(docs: &[ShardDoc]) -> Result<ShardDoc, String> {
    let Some(first) = docs.first() else {
        return Err("no shares to merge".into());
    };
    for (i, d) in docs.iter().enumerate() {
        d.check()
            .map_err(|e| format!("comparison {}: {e}", i + 1))?;
    }
    // What makes two documents shares of one comparison, in the order they are named.
    let what = |d: &ShardDoc| {
        let unshared = CompareSettings {
            shard: None,
            ..d.compare.clone()
        };
        [
            ("compare", serde_json::to_value(&unshared)),
            ("settings", serde_json::to_value(&d.settings)),
            ("basis", serde_json::to_value(&d.basis)),
            ("target", serde_json::to_value(&d.target)),
        ]
        .map(|(name, v)| (name, v.unwrap_or(serde_json::Value::Null)))
    };
    let reference = what(first);
    let mut tracks: Vec<TrackResult> = Vec::new();
    let mut model: Option<ModelLine> = None;
    let (mut seconds, mut compute_seconds) = (0.0, 0.0);
    for (i, d) in docs.iter().enumerate() {
        if let Some(field) = first_difference(&reference, &what(d)) {
            return Err(format!(
                "comparison {} is of another comparison than comparison 1: its `{field}` \
                 differs",
                i + 1
            ));
        }
        for t in &d.tracks {
            match tracks
                .iter()
                .find(|o| o.learner == t.learner && o.seed == t.seed)
            {
                Some(o) if o != t => {
                    return Err(format!(
                        "{} seed {} is in two comparisons with different results",
                        t.learner.key(),
                        t.seed + 1
                    ));
                }
                Some(_) => {}
                None => tracks.push(t.clone()),
            }
        }
        match (&model, &d.model) {
            (Some(a), Some(b)) if a != b => {
                return Err("the model's line is in two comparisons with different results".into());
            }
            (None, Some(b)) => model = Some(b.clone()),
            _ => {}
        }
        seconds += d.seconds;
        compute_seconds += d.compute_seconds;
    }
    Ok(ShardDoc {
        k: 1,
        n: 1,
        compare: CompareSettings {
            shard: None,
            ..first.compare.clone()
        },
        tracks,
        model,
        seconds,
        compute_seconds,
        ..first.clone()
    })
}
