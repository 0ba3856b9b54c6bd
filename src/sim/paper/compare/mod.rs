//! Learning without a reward beside learning from one, on the same arm and the same task:
//! the paper's ILC (eq. (41)), CMA-ES (`tools::cmaes`), PI² and PI^BB (see
//! [`super::reward`]) and the model-based contrast (eqs. (9)–(10)), each counted in
//! rollouts executed on the arm.
//!
//! * ILC: trial k is rollout k; its error is the true RMS endpoint error of that trial
//!   (exactly what `run` reports).
//! * CMA-ES, PI², PI^BB: rollout 1 is the mean policy θ = 0 (the feedforward of ILC's
//!   first trial); then each update executes K perturbed rollouts (CMA-ES: its population
//!   λ) and one rollout of the new mean policy, whose true RMS endpoint error is the
//!   curve's next point. Every rollout counts ([`Count::All`]); [`Count::Perturbed`]
//!   leaves the mean's rollouts out (what PI² papers count).
//! * The basis fit: the true arm's ideal signal v_d fitted by least squares in force and
//!   rolled out, an error the basis can reach; the basis optimum ([`optimum`]): the
//!   weights that minimise the closed-loop error itself, what no learner of the basis
//!   beats near it.
//! * Model-based: computed torque with the nominal model on the true arm, no trials.
//!
//! The arm is the paper's planar one ([`CompareRun::new`]) or one from a robot description
//! ([`CompareRun::on_chain`]: the basis over the task space's 2 or 3 axes, every rollout a
//! trial of `paper::chain`, the cost the same RMS ‖Δx‖; computed torque is the planar arm's
//! contrast only). What differs is in [`arms`].
//!
//! Each learner runs S seeds: the reward learners' exploration, and the world's noise and
//! random force (the true arm is the same for all). A learner with nothing random in it
//! (ILC in a world without noise or random force, the model) runs once. The curve is the
//! median over the seeds with the quartiles; "rollouts to 1 mm" is the first point of the
//! median curve at or below 1 mm.
//!
//! Every (learner, seed) is a unit of its own, its result a function of the settings and
//! its seed only: a share of them (`CompareSettings::shard`) can run on another machine,
//! and [`CompareResult::assemble`] joins the tracks of all shares into the result one run
//! gives.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::contrast::{self, ContrastSettings};
use super::ideal::IdealSolution;
use super::reward::{
    Arena, MAX_BASIS, MIN_BASIS, PolicySearch, Reward, Rollouts, SearchSettings, basis_range,
};
use crate::sim::error::{SimError, between};
use crate::sim::paper::ilc::MAX_TRIALS;
use crate::sim::task::chain::{ChainSettings, ChainSetup};
use crate::sim::task::settings::Settings;
use crate::sim::task::setup::Setup;
use crate::sim::tools::cmaes::Cmaes;
use crate::sim::tools::parallel;
use crate::sim::tools::paths::every_nth;
use crate::sim::tools::shard::Shard;
use arms::{ChainSubject, ForceNote, IlcTrials, PlanarSubject, Subject};

pub mod arms;
pub mod optimum;

pub use arms::world_is_random;

type Setup4 = Setup<4>;

/// The default budget of rollouts per learner and seed.
pub const DEFAULT_BUDGET: usize = 1000;
/// The default number of seeds.
pub const DEFAULT_SEEDS: usize = 5;
/// The default number of basis functions per axis.
pub const DEFAULT_BASIS: usize = 20;
/// Most seeds.
pub const MAX_SEEDS: usize = 64;
/// The thresholds of the table [m].
pub const THRESHOLDS: [f64; 2] = [1e-3, 1e-4];
/// Points of each stored endpoint path.
const PATH_POINTS: usize = 300;
/// Checkpoints (log-spaced over the budget) at which a learner's path is kept.
const CHECKPOINTS: usize = 48;

/// A learner of the comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Learner {
    Ilc,
    Cmaes,
    Pi2,
    Pibb,
    Model,
}

impl Learner {
    pub const ALL: [Learner; 5] = [
        Learner::Ilc,
        Learner::Cmaes,
        Learner::Pi2,
        Learner::Pibb,
        Learner::Model,
    ];

    /// The key of the command line and the JSON.
    pub fn key(self) -> &'static str {
        match self {
            Learner::Ilc => "ilc",
            Learner::Cmaes => "cmaes",
            Learner::Pi2 => "pi2",
            Learner::Pibb => "pibb",
            Learner::Model => "model",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Learner::Ilc => "ILC, no reward (eq. 41)",
            Learner::Cmaes => "CMA-ES, reward per rollout",
            Learner::Pi2 => "PI², reward per time step",
            Learner::Pibb => "PI^BB, reward per rollout",
            Learner::Model => "model-based (eqs. 9–10)",
        }
    }

    /// The learner searches the basis weights from a reward (CMA-ES, PI², PI^BB).
    pub fn searches(self) -> bool {
        matches!(self, Learner::Cmaes | Learner::Pi2 | Learner::Pibb)
    }

    /// The learner of a key.
    pub fn parse(key: &str) -> Option<Learner> {
        Learner::ALL.into_iter().find(|l| l.key() == key)
    }

    /// The reward a policy-search learner sees; `None` for the others.
    pub fn reward(self) -> Option<Reward> {
        match self {
            Learner::Pi2 => Some(Reward::PerStep),
            Learner::Pibb => Some(Reward::PerRollout),
            _ => None,
        }
    }
}

/// What the reward learners' curves count as rollouts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Count {
    /// Every rollout executed on the arm, the mean policy's evaluations included.
    #[default]
    All,
    /// The perturbed rollouts only (K an update, CMA-ES's λ): what PI² papers count.
    Perturbed,
}

impl Count {
    /// Rollouts an evaluation of the mean adds to the count.
    pub fn per_evaluation(self) -> usize {
        match self {
            Count::All => 1,
            Count::Perturbed => 0,
        }
    }
}

/// The settings of the comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CompareSettings {
    pub learners: Vec<Learner>,
    /// Rollouts each learner may execute, per seed.
    pub budget: usize,
    /// S, the seeds (the first is `search.seed`, and the world's seeds as set).
    pub seeds: usize,
    /// B, basis functions per task axis.
    pub basis: usize,
    /// K, h, σ0 and its schedule, the first seed.
    pub search: SearchSettings,
    /// The arm from a robot description to run on (`None`: the paper's planar arm of the
    /// learning settings).
    pub arm: Option<ChainSettings>,
    /// What the reward learners' curves count.
    #[serde(default)]
    pub count: Count,
    /// Search the basis optimum (Gauss–Newton on rollouts, [`optimum`]) beside the fit.
    pub basis_optimum: bool,
    /// The share of the units (learner, seed) this run computes (`None`: all, and no
    /// share asked for).
    #[serde(default)]
    pub shard: Option<Shard>,
}

impl Default for CompareSettings {
    fn default() -> Self {
        CompareSettings {
            learners: Learner::ALL.to_vec(),
            budget: DEFAULT_BUDGET,
            seeds: DEFAULT_SEEDS,
            basis: DEFAULT_BASIS,
            search: SearchSettings::default(),
            arm: None,
            count: Count::All,
            basis_optimum: true,
            shard: None,
        }
    }
}

/// CMA-ES's population for `weights` weights (Hansen's default, 4 + ⌊3 ln n⌋).
pub fn cmaes_population(weights: usize) -> usize {
    4 + (3.0 * (weights.max(1) as f64).ln()) as usize
}

impl CompareSettings {
    /// The rollouts one update counts: K (CMA-ES: its population for `dims` axes of B
    /// weights) and the new mean's evaluation when it counts.
    pub fn per_update(&self, learner: Learner, dims: usize) -> usize {
        let k = match learner {
            Learner::Cmaes => cmaes_population(dims * self.basis),
            _ => self.search.rollouts_per_update,
        };
        k + self.count.per_evaluation()
    }

    /// The updates within the budget: after the first mean's evaluation (when it
    /// counts), whole updates.
    pub fn updates(&self, learner: Learner, dims: usize) -> usize {
        let first = self.count.per_evaluation();
        self.budget.saturating_sub(first) / self.per_update(learner, dims).max(1)
    }

    /// The seeds `learner` runs: one for the model, and for ILC in a world with nothing
    /// random in it (`random` false).
    pub fn seeds_of(&self, learner: Learner, random: bool) -> usize {
        match learner {
            Learner::Model => 1,
            Learner::Ilc if !random => 1,
            _ => self.seeds,
        }
    }

    /// The units of work, (learner, seed), in the order of the learners, then seeds: unit
    /// i belongs to shard K/N when i mod N = K − 1.
    pub fn units(&self, random: bool) -> Vec<(Learner, usize)> {
        self.learners
            .iter()
            .flat_map(|&l| (0..self.seeds_of(l, random)).map(move |s| (l, s)))
            .collect()
    }

    /// The units of this run's shard.
    pub fn shard_units(&self, random: bool) -> Vec<(Learner, usize)> {
        let all = self.units(random);
        all.into_iter()
            .enumerate()
            .filter(|(i, _)| self.shard.is_none_or(|s| s.contains(*i)))
            .map(|(_, u)| u)
            .collect()
    }

    /// The smallest budget of the reward learners: one update, the mean policy, K
    /// rollouts and the new mean (K + 2 rollouts; CMA-ES's λ + 2 on the planar arm's 2B
    /// weights); with [`Count::Perturbed`] K.
    pub fn least_budget(&self) -> usize {
        self.settings_least(2)
    }

    /// [`Self::least_budget`] for `dims` task axes.
    pub fn settings_least(&self, dims: usize) -> usize {
        let first = self.count.per_evaluation();
        self.learners
            .iter()
            .filter(|l| l.searches())
            .map(|&l| first + self.per_update(l, dims))
            .max()
            .unwrap_or(1)
    }

    /// One line naming the first setting out of range.
    pub fn validate(&self) -> Result<(), SimError> {
        if self.learners.is_empty() {
            return Err(SimError::invalid(
                "learners (--learners)",
                0.0,
                "name at least one of ilc, cmaes, pi2, pibb, model",
            ));
        }
        if !(1..=MAX_SEEDS).contains(&self.seeds) {
            return Err(SimError::invalid(
                "seeds (--seeds)",
                self.seeds as f64,
                between(1, MAX_SEEDS),
            ));
        }
        if !(1..=MAX_TRIALS).contains(&self.budget) {
            return Err(SimError::invalid(
                "budget (--budget)",
                self.budget as f64,
                format!("{} rollouts", between(1, MAX_TRIALS)),
            ));
        }
        if let Some(s) = self.shard
            && (s.n == 0 || !(1..=s.n).contains(&s.k))
        {
            return Err(SimError::invalid(
                "shard (--shard)",
                s.k as f64,
                format!("K of K/N with N = {} needs 1 ≤ K ≤ N", s.n),
            ));
        }
        if self.learners.iter().any(|l| l.searches()) {
            self.search.validate()?;
            if self.budget < self.least_budget() {
                return Err(SimError::invalid(
                    "budget (--budget)",
                    self.budget as f64,
                    format!(
                        "smaller than one update of the reward learners (the mean policy, K \
                         rollouts and the new mean: K + 2 rollouts; CMA-ES λ + 2): at least {}",
                        self.least_budget()
                    ),
                ));
            }
            if !(MIN_BASIS..=MAX_BASIS).contains(&self.basis) {
                return Err(SimError::invalid(
                    "basis (--basis)",
                    self.basis as f64,
                    basis_range(),
                ));
            }
        }
        Ok(())
    }
}

/// A point of one seed's curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Rollouts executed so far, this one included.
    pub rollouts: usize,
    /// The true RMS endpoint error of the policy after them [m].
    pub rms: f64,
}

/// A point of a learner's curve over the seeds [m].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CurvePoint {
    pub rollouts: usize,
    pub rms_median: f64,
    pub rms_q25: f64,
    pub rms_q75: f64,
}

/// The endpoint path of a learner's first seed after `rollouts` rollouts [m].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PathAt {
    pub rollouts: usize,
    pub x: Vec<[f64; 2]>,
}

/// What one learner did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LearnerResult {
    pub learner: Learner,
    /// Seeds run (1 for a learner with nothing random in it).
    pub seeds: usize,
    /// Each seed's curve.
    #[serde(skip)]
    pub runs: Vec<Vec<Point>>,
    pub curve: Vec<CurvePoint>,
    /// Rollouts to 1 mm and to 0.1 mm on the median curve (`None`: not within budget; 0
    /// for the model, which needs none, when it is that good).
    pub rollouts_to: [Option<usize>; 2],
    /// Rollouts to the basis optimum + 10 % on the median curve (reward learners, when
    /// the optimum was searched).
    pub rollouts_to_optimum: Option<usize>,
    /// The median error at the end [m].
    pub final_rms: f64,
    /// The basis fit [m] (reward learners): v_d fitted in the basis, rolled out.
    pub basis_fit: Option<f64>,
    /// The basis optimum [m] (reward learners, when searched).
    pub basis_optimum: Option<f64>,
    /// The first seed's paths at log-spaced rollout counts, the last one included.
    #[serde(skip)]
    pub paths: Vec<PathAt>,
    /// Why the learner stopped early (the simulation refused a rollout), if it did.
    pub failed: Option<String>,
}

impl LearnerResult {
    /// The model's line: its RMS error [m] and its path [m], no rollouts.
    pub fn model(rms: f64, path: Vec<[f64; 2]>) -> LearnerResult {
        LearnerResult {
            learner: Learner::Model,
            seeds: 1,
            runs: Vec::new(),
            curve: Vec::new(),
            rollouts_to: THRESHOLDS.map(|th| (rms <= th).then_some(0)),
            rollouts_to_optimum: None,
            final_rms: rms,
            basis_fit: None,
            basis_optimum: None,
            paths: vec![PathAt {
                rollouts: 0,
                x: path,
            }],
            failed: None,
        }
    }

    /// The kept path after at most `rollouts` rollouts (the first one before any).
    pub fn path_at(&self, rollouts: usize) -> Option<&PathAt> {
        self.paths
            .iter()
            .rev()
            .find(|p| p.rollouts <= rollouts)
            .or(self.paths.first())
    }
}

/// What one unit (a learner's seed) did: its curve, its paths (the first seed's), why it
/// stopped early if it did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackResult {
    pub learner: Learner,
    /// From 0.
    pub seed: usize,
    pub curve: Vec<Point>,
    pub paths: Vec<PathAt>,
    pub failed: Option<String>,
}

/// What the basis can reach: v_d fitted in it and the basis optimum, each its RMS error
/// and path [m], and why the optimum's search stopped if the simulation stopped it. A
/// function of the settings alone: every share of a comparison computes the same.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BasisLines {
    pub fit: Option<(f64, Vec<[f64; 2]>)>,
    pub optimum: Option<(f64, Vec<[f64; 2]>)>,
    pub optimum_failed: Option<String>,
}

/// The comparison's result.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareResult {
    pub settings: CompareSettings,
    pub learners: Vec<LearnerResult>,
    /// The basis fit (v_d fitted in the basis), its RMS error and path [m] (`None`
    /// without an ideal signal).
    pub basis_fit: Option<(f64, Vec<[f64; 2]>)>,
    /// The basis optimum, its RMS error and path [m] (`None`: not searched, or not yet
    /// found).
    pub basis_optimum: Option<(f64, Vec<[f64; 2]>)>,
    /// Why the search for the basis optimum stopped, if the simulation stopped it.
    pub basis_optimum_failed: Option<String>,
    /// The target curve [m].
    pub target: Vec<[f64; 2]>,
    /// Every unit's own result (those begun), in the order of the units.
    pub tracks: Vec<TrackResult>,
}

impl CompareResult {
    pub fn learner(&self, l: Learner) -> Option<&LearnerResult> {
        self.learners.iter().find(|r| r.learner == l)
    }

    /// The result of the units' `tracks` (any of them, in any order, each as far as it
    /// went), with the model's line, the basis's lines and the target: what one run of
    /// all the units gives when they are all there.
    pub fn assemble(
        settings: &CompareSettings,
        model: Option<LearnerResult>,
        basis: BasisLines,
        target: Vec<[f64; 2]>,
        mut tracks: Vec<TrackResult>,
    ) -> CompareResult {
        let order = |l: Learner| settings.learners.iter().position(|k| *k == l);
        tracks.sort_by_key(|t| (order(t.learner), t.seed));
        let mut learners = Vec::new();
        for &l in &settings.learners {
            if l == Learner::Model {
                learners.extend(model.clone());
                continue;
            }
            let mine: Vec<&TrackResult> = tracks
                .iter()
                .filter(|t| t.learner == l && !t.curve.is_empty())
                .collect();
            if mine.is_empty() {
                continue;
            }
            let runs: Vec<Vec<Point>> = mine.iter().map(|t| t.curve.clone()).collect();
            let curve = aggregate(&runs);
            let first = mine.iter().find(|t| t.seed == 0);
            let optimum = basis.optimum.as_ref().map(|f| f.0).filter(|_| l.searches());
            learners.push(LearnerResult {
                learner: l,
                seeds: runs.len(),
                rollouts_to: THRESHOLDS.map(|th| rollouts_to(&curve, th)),
                rollouts_to_optimum: optimum.and_then(|o| rollouts_to(&curve, OPTIMUM_MARGIN * o)),
                final_rms: curve.last().map_or(f64::NAN, |p| p.rms_median),
                basis_fit: basis.fit.as_ref().map(|f| f.0).filter(|_| l.searches()),
                basis_optimum: optimum,
                paths: first.map(|t| t.paths.clone()).unwrap_or_default(),
                failed: mine.iter().find_map(|t| t.failed.clone()),
                curve,
                runs,
            });
        }
        CompareResult {
            settings: settings.clone(),
            learners,
            basis_fit: basis.fit,
            basis_optimum: basis.optimum,
            basis_optimum_failed: basis.optimum_failed,
            target,
            tracks,
        }
    }
}

/// The q-quantile of sorted values (linear between order statistics).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let pos = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64)
}

/// The median and quartiles of the seeds' curves, point by point (over the points every
/// seed has).
pub fn aggregate(runs: &[Vec<Point>]) -> Vec<CurvePoint> {
    let n = runs.iter().map(Vec::len).min().unwrap_or(0);
    (0..n)
        .map(|i| {
            let mut v: Vec<f64> = runs.iter().map(|r| r[i].rms).collect();
            v.sort_by(f64::total_cmp);
            CurvePoint {
                rollouts: runs[0][i].rollouts,
                rms_median: quantile(&v, 0.5),
                rms_q25: quantile(&v, 0.25),
                rms_q75: quantile(&v, 0.75),
            }
        })
        .collect()
}

/// The margin over the basis optimum of "rollouts to the basis optimum".
pub const OPTIMUM_MARGIN: f64 = 1.1;

/// The first point of `curve` whose median is at most `threshold`.
pub fn rollouts_to(curve: &[CurvePoint], threshold: f64) -> Option<usize> {
    curve
        .iter()
        .find(|p| p.rms_median <= threshold)
        .map(|p| p.rollouts)
}

/// The rollout counts at which paths are kept: about [`CHECKPOINTS`] log-spaced over
/// 1 ..= budget.
fn checkpoints(budget: usize) -> Vec<usize> {
    let mut c: Vec<usize> = (0..CHECKPOINTS)
        .map(|j| {
            (budget as f64)
                .powf(j as f64 / (CHECKPOINTS - 1) as f64)
                .round() as usize
        })
        .collect();
    c.dedup();
    c
}

/// Every `n`-th point of a path, the last kept, at most about [`PATH_POINTS`].
fn thin(x: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let step = x.len().div_ceil(PATH_POINTS).max(1);
    every_nth(x.len(), step).map(|i| x[i]).collect()
}

/// The trials of ILC per slice.
const ILC_TRIALS_PER_SLICE: usize = 20;

/// A reward learner's rollouts: executed (the world's draws are numbered by them), and
/// the evaluations of the mean among them.
struct Counter {
    executed: Rollouts,
    evaluations: usize,
    count: Count,
}

impl Counter {
    /// The rollouts the curve counts.
    fn counted(&self) -> usize {
        match self.count {
            Count::All => self.executed.0,
            Count::Perturbed => self.executed.0 - self.evaluations,
        }
    }
}

enum Engine {
    Ilc(Box<dyn IlcTrials>),
    Search {
        search: PolicySearch,
        arena: Box<dyn Arena + Send>,
        count: Counter,
    },
    Cmaes {
        es: Box<Cmaes>,
        arena: Box<dyn Arena + Send>,
        count: Counter,
    },
}

/// One seed of one learner, on its way.
struct Track {
    /// The force on its arm, for the note of a failure.
    force: ForceNote,
    engine: Engine,
    log: Log,
    done: bool,
    failed: Option<String>,
}

/// What a track keeps: its curve, and the first seed's paths at the checkpoints.
struct Log {
    seed: usize,
    curve: Vec<Point>,
    paths: Vec<PathAt>,
    checkpoints: Vec<usize>,
    next_checkpoint: usize,
}

impl Log {
    fn rollouts(&self) -> usize {
        self.curve.last().map_or(0, |p| p.rollouts)
    }

    /// Notes a point; the path is kept at the next checkpoint passed (first seed only).
    fn record(&mut self, rollouts: usize, rms: f64, x: &[[f64; 2]], budget: usize, last: bool) {
        self.curve.push(Point { rollouts, rms });
        // An arm from a file gives no path in the plane.
        if self.seed != 0 || x.is_empty() {
            return;
        }
        let due = self
            .checkpoints
            .get(self.next_checkpoint)
            .is_some_and(|c| rollouts >= *c);
        if due || last || rollouts >= budget {
            self.paths.push(PathAt {
                rollouts,
                x: thin(x),
            });
            while self
                .checkpoints
                .get(self.next_checkpoint)
                .is_some_and(|c| rollouts >= *c)
            {
                self.next_checkpoint += 1;
            }
        }
    }
}

impl Track {
    /// One slice of work; `Err` ends the track (kept as its failure).
    fn advance(&mut self, budget: usize) -> Result<(), SimError> {
        let log = &mut self.log;
        match &mut self.engine {
            Engine::Ilc(session) => {
                for _ in 0..ILC_TRIALS_PER_SLICE {
                    let k = session.trial_count() + 1;
                    if k > budget {
                        self.done = true;
                        return Ok(());
                    }
                    let (rms, x) = session.trial()?;
                    log.record(k, rms, x, budget, k == budget);
                }
                Ok(())
            }
            Engine::Search {
                search,
                arena,
                count,
            } => {
                // The mean policy first (rollout 1), then an update and the new mean a slice.
                let per = search.settings.rollouts_per_update + count.count.per_evaluation();
                if count.executed.0 > 0 {
                    if count.counted() + per > budget {
                        self.done = true;
                        return Ok(());
                    }
                    search.update_in(arena.as_ref(), &mut count.executed)?;
                }
                let r = search.evaluate_in(arena.as_ref(), &mut count.executed)?;
                count.evaluations += 1;
                let n = count.counted();
                log.record(n, r.rms, &r.x, budget, n + per > budget);
                Ok(())
            }
            Engine::Cmaes { es, arena, count } => {
                let per = es.population() + count.count.per_evaluation();
                if count.executed.0 > 0 {
                    if count.counted() + per > budget {
                        self.done = true;
                        return Ok(());
                    }
                    cmaes_generation(es, arena.as_ref(), &mut count.executed)?;
                }
                let r = arena.rollout(es.mean(), 1 + count.executed.0)?;
                count.executed.0 += 1;
                count.evaluations += 1;
                let n = count.counted();
                log.record(n, r.rms, &r.x, budget, n + per > budget);
                Ok(())
            }
        }
    }
}

/// One generation of CMA-ES: its λ candidates rolled out (in parallel natively, counted
/// in `count`), each ranked by its rollout's total cost Σ_i |x̃(t_i) − x_d(t_i)|² (the
/// reward PI^BB sees), and the update.
fn cmaes_generation(
    es: &mut Cmaes,
    arena: &dyn Arena,
    count: &mut Rollouts,
) -> Result<(), SimError> {
    let xs = es.ask();
    let first = 1 + count.0;
    let jobs: Vec<(usize, &Vec<f64>)> =
        xs.iter().enumerate().map(|(k, x)| (first + k, x)).collect();
    let runs = parallel::map(&jobs, |(index, w)| arena.rollout(w, *index));
    count.0 += runs.len();
    let costs = runs
        .into_iter()
        .map(|r| r.map(|r| r.costs.iter().sum::<f64>()))
        .collect::<Result<Vec<_>, _>>()?;
    es.tell(&costs)
}

/// `e` of `who` (a learner and its seed) under the force `d`: with the disturbance that
/// drove the arm there when one acts and the arm became singular or diverged.
fn within(who: String, e: SimError, d: &ForceNote) -> SimError {
    let driven = matches!(
        e,
        SimError::SingularJacobian { .. } | SimError::Diverged { .. }
    );
    let t = &d.text;
    let note = match (driven && d.acts, d.random) {
        (false, _) => String::new(),
        (true, false) => format!("; the disturbance drove it there ({t})"),
        (true, true) => format!(
            "; the disturbance drove it there ({t}: this seed's force, from disturbance.seed {})",
            d.seed
        ),
    };
    SimError::Within {
        who,
        error: Box::new(e),
        note,
    }
}

/// Why `track` (one of `seeds` of its learner) stopped.
fn failure(track: &Track, seeds: usize, e: SimError) -> String {
    // `seeds`: the learner's in the whole comparison, whatever the shard.
    let who = format!("seed {} of {seeds}", track.log.seed + 1);
    within(who, e, &track.force).to_string()
}

/// The comparison, run a slice at a time.
pub struct CompareRun {
    settings: CompareSettings,
    /// The first seed's experiment on the planar arm (`None` on an arm from a file).
    exp: Option<Arc<Setup4>>,
    /// The first seed's setup on an arm from a file.
    chain: Option<Arc<ChainSetup>>,
    tracks: Vec<(Learner, Track)>,
    /// The world draws something at random in each trial (the units depend on it).
    random: bool,
    /// The tracks not yet finished, in order.
    current: usize,
    model: Option<LearnerResult>,
    basis_fit: Option<(f64, Vec<[f64; 2]>)>,
    /// The search for the basis optimum (stepped before the tracks), and what it found.
    optimum: Option<optimum::Optimum>,
    basis_optimum: Option<(f64, Vec<[f64; 2]>)>,
    /// Why the search for the basis optimum stopped, if the simulation stopped it.
    optimum_failed: Option<String>,
    target: Vec<[f64; 2]>,
    /// Rollouts of all tracks, for the progress.
    total: usize,
}

/// The names of the reward learners of `settings`, joined.
fn rewarded(settings: &CompareSettings) -> String {
    let keys: Vec<&str> = settings
        .learners
        .iter()
        .filter(|l| l.searches())
        .map(|l| l.key())
        .collect();
    keys.join(", ")
}

/// What every arm's comparison has once prepared: the tracks, the basis fit and the
/// search for the basis optimum.
struct Prepared {
    tracks: Vec<(Learner, Track)>,
    basis_fit: Option<(f64, Vec<[f64; 2]>)>,
    optimum: Option<optimum::Optimum>,
    random: bool,
}

/// The basis fit, the search for the basis optimum (when asked) and one track per unit
/// of the shard (the model's aside) on `arm`.
fn prepare(arm: &mut dyn Subject, settings: &CompareSettings) -> Result<Prepared, SimError> {
    let wants_basis = settings.learners.iter().any(|l| l.searches());
    let basis = if wants_basis {
        Some(Arc::new(arm.basis(settings.basis)?))
    } else {
        None
    };
    let mut optimum = None;
    let basis_fit = match basis.as_ref().and_then(|b| arm.basis_fit(b)) {
        Some(f) => {
            let who = || format!("{} (the basis fit), seed 1", rewarded(settings));
            let (w, f) = f.map_err(|e| within(who(), e, &arm.force(0)))?;
            if settings.basis_optimum
                && let Some(b) = &basis
            {
                let arena = arm.arena(0, b.clone())?;
                optimum = Some(
                    optimum::Optimum::new(arena, w).map_err(|e| within(who(), e, &arm.force(0)))?,
                );
            }
            Some((f.rms, thin(&f.x)))
        }
        None => None,
    };
    let dims = arm.dims();
    let random = arm.random();
    let mut tracks = Vec::new();
    let checkpoints = checkpoints(settings.budget);
    for (learner, seed) in settings.shard_units(random) {
        if learner == Learner::Model {
            continue;
        }
        {
            let counter = || Counter {
                executed: Rollouts::default(),
                evaluations: 0,
                count: settings.count,
            };
            // Each track's seed from the settings and its seed index only.
            let seed_of = settings.search.seed.wrapping_add(seed as u64);
            let engine = match (learner, learner.reward(), &basis) {
                (Learner::Cmaes, _, Some(basis)) => {
                    let n = dims * basis.count();
                    let es = Cmaes::with_population(
                        &vec![0.0; n],
                        settings.search.sigma0,
                        seed_of,
                        cmaes_population(n),
                    )?;
                    Engine::Cmaes {
                        es: Box::new(es),
                        arena: arm.arena(seed, basis.clone())?,
                        count: counter(),
                    }
                }
                (_, Some(reward), Some(basis)) => {
                    let search = SearchSettings {
                        seed: seed_of,
                        ..settings.search.fitted(settings.updates(learner, dims))
                    };
                    Engine::Search {
                        search: PolicySearch::with_dims(reward, basis, dims, search)?,
                        arena: arm.arena(seed, basis.clone())?,
                        count: counter(),
                    }
                }
                _ => Engine::Ilc(arm.ilc(seed)?),
            };
            tracks.push((
                learner,
                Track {
                    force: arm.force(seed),
                    engine,
                    log: Log {
                        seed,
                        curve: Vec::new(),
                        paths: Vec::new(),
                        checkpoints: checkpoints.clone(),
                        next_checkpoint: 0,
                    },
                    done: false,
                    failed: None,
                },
            ));
        }
    }
    Ok(Prepared {
        tracks,
        basis_fit,
        optimum,
        random,
    })
}

impl CompareRun {
    /// The comparison of `settings`: on its arm from a file when it names one
    /// ([`Self::on_chain`]), else on the planar arm of `base` ([`Self::new`]).
    pub fn start(base: &Settings, settings: &CompareSettings) -> Result<Self, SimError> {
        match &settings.arm {
            Some(arm) => Self::on_chain(Arc::new(ChainSetup::new(arm)?), settings),
            None => Self::new(base, settings),
        }
    }

    /// Validates the settings and prepares every track on the planar arm (the ideal
    /// signal, the basis fit and the model-based run are computed here).
    pub fn new(base: &Settings, settings: &CompareSettings) -> Result<Self, SimError> {
        settings.validate()?;
        let mut arm = PlanarSubject::new(base)?;
        let exp = arm.exp.clone();
        let ideal: Option<Arc<IdealSolution<4>>> =
            arm.session0.as_ref().and_then(|s| s.ideal().ok().cloned());
        let target = (0..=exp.steps).map(|i| exp.target_at(i).x.into()).collect();
        let model = if settings
            .shard_units(arm.random())
            .contains(&(Learner::Model, 0))
        {
            Some(
                model_result(&exp, ideal.as_deref())
                    .map_err(|e| within("model, seed 1".into(), e, &arm.force(0)))?,
            )
        } else {
            None
        };
        let p = prepare(&mut arm, settings)?;
        Ok(Self::of(settings, Some(exp), None, p, model, target))
    }

    /// Validates the settings and prepares every track on an arm from a robot
    /// description (the ideal signal and the basis fit are computed here). Computed torque
    /// (`model`) is refused: it is the planar arm's contrast.
    pub fn on_chain(setup: Arc<ChainSetup>, settings: &CompareSettings) -> Result<Self, SimError> {
        settings.validate()?;
        if settings.learners.contains(&Learner::Model) {
            return Err(SimError::Setting {
                field: "learners (--learners)".into(),
                message: "model: computed torque (eqs. 9–10) is the planar arm's contrast, not \
                          run on an arm from a file; leave it out (ilc, pi2, pibb)"
                    .into(),
            });
        }
        let mut arm = ChainSubject::new(setup.clone());
        let p = prepare(&mut arm, settings)?;
        Ok(Self::of(settings, None, Some(setup), p, None, Vec::new()))
    }

    fn of(
        settings: &CompareSettings,
        exp: Option<Arc<Setup4>>,
        chain: Option<Arc<ChainSetup>>,
        p: Prepared,
        model: Option<LearnerResult>,
        target: Vec<[f64; 2]>,
    ) -> Self {
        CompareRun {
            settings: settings.clone(),
            exp,
            chain,
            total: p.tracks.len() * settings.budget,
            tracks: p.tracks,
            random: p.random,
            current: 0,
            model,
            basis_fit: p.basis_fit,
            optimum: p.optimum,
            basis_optimum: None,
            optimum_failed: None,
            target,
        }
    }

    /// The first seed's experiment on the planar arm: the learning settings the
    /// comparison runs on (`None` on an arm from a file).
    pub fn setup(&self) -> Option<&Arc<Setup4>> {
        self.exp.as_ref()
    }

    /// The first seed's setup on an arm from a file.
    pub fn chain(&self) -> Option<&Arc<ChainSetup>> {
        self.chain.as_ref()
    }

    pub fn is_done(&self) -> bool {
        self.optimum.is_none() && self.current >= self.tracks.len()
    }

    /// Why the search for the basis optimum stopped early, if it did.
    pub fn optimum_failed(&self) -> Option<&str> {
        self.optimum_failed.as_deref()
    }

    /// A slice of the search for the basis optimum; once found, its error and path.
    fn step_optimum(&mut self) {
        let Some(o) = &mut self.optimum else {
            return;
        };
        let stepped = o.step().and_then(|()| {
            if o.is_done() {
                o.rollout().map(Some)
            } else {
                Ok(None)
            }
        });
        match stepped {
            Ok(None) => {}
            Ok(Some(r)) => {
                self.basis_optimum = Some((r.rms, thin(&r.x)));
                self.optimum = None;
            }
            Err(e) => {
                let who = format!("{} (the basis optimum), seed 1", rewarded(&self.settings));
                let e = SimError::Within {
                    who,
                    error: Box::new(e),
                    note: String::new(),
                };
                self.optimum_failed = Some(e.to_string());
                self.optimum = None;
            }
        }
    }

    /// One slice: a slice of the search for the basis optimum (first), ILC's next trials
    /// or one update of a reward learner; natively every seed of the current learner at
    /// once, on all cores. A learner the simulation stops is kept with its failure; the
    /// others go on.
    pub fn step(&mut self) {
        if self.optimum.is_some() {
            self.step_optimum();
            return;
        }
        let budget = self.settings.budget;
        let Some(learner) = self.tracks.get(self.current).map(|(l, _)| *l) else {
            return;
        };
        let seeds = self.settings.seeds_of(learner, self.random);
        let advance = |track: &mut Track| {
            if let Err(e) = track.advance(budget) {
                track.failed = Some(failure(track, seeds, e));
                track.done = true;
            }
        };
        // In the browser one track a slice (the current one).
        let at_once = if parallel::ON_ALL_CORES {
            usize::MAX
        } else {
            1
        };
        let mut todo: Vec<&mut Track> = self.tracks[self.current..]
            .iter_mut()
            .filter(|(l, t)| *l == learner && !t.done)
            .map(|(_, t)| t)
            .take(at_once)
            .collect();
        parallel::for_each(&mut todo, |t| advance(t));
        while self.tracks.get(self.current).is_some_and(|(_, t)| t.done) {
            self.current += 1;
        }
    }

    /// How far the run is, in [0, 1] (the tracks' rollouts; the basis optimum's search
    /// comes first and is not counted in them).
    pub fn progress(&self) -> f64 {
        let done: usize = self
            .tracks
            .iter()
            .map(|(_, t)| {
                if t.done {
                    self.settings.budget
                } else {
                    t.log.rollouts()
                }
            })
            .sum();
        done as f64 / self.total.max(1) as f64
    }

    /// The result as far as the run has come (the tracks begun, as far as they went).
    pub fn result(&self) -> CompareResult {
        let tracks = self
            .tracks
            .iter()
            .filter(|(_, t)| !t.log.curve.is_empty())
            .map(|(l, t)| TrackResult {
                learner: *l,
                seed: t.log.seed,
                curve: t.log.curve.clone(),
                paths: t.log.paths.clone(),
                failed: t.failed.clone(),
            })
            .collect();
        CompareResult::assemble(
            &self.settings,
            self.model.clone(),
            BasisLines {
                fit: self.basis_fit.clone(),
                optimum: self.basis_optimum.clone(),
                optimum_failed: self.optimum_failed.clone(),
            },
            self.target.clone(),
            tracks,
        )
    }
}

/// The model-based line: computed torque with the nominal model on the true arm.
fn model_result(exp: &Setup4, ideal: Option<&IdealSolution<4>>) -> Result<LearnerResult, SimError> {
    let r = contrast::run(exp, ideal, &ContrastSettings::default())?;
    Ok(LearnerResult::model(
        r.summary.arm_endpoint_error_rms,
        thin(&r.x_arm),
    ))
}

/// The whole comparison at once.
pub fn run(base: &Settings, settings: &CompareSettings) -> Result<CompareResult, SimError> {
    let mut r = CompareRun::start(base, settings)?;
    while !r.is_done() {
        r.step();
    }
    Ok(r.result())
}

#[cfg(test)]
mod tests;
