//! Learning without a reward beside learning from one, on the same arm and the same task:
//! the paper's ILC (eq. (41)), PI² and PI^BB (see [`super::reward`]) and the model-based
//! contrast (eqs. (9)–(10)), each counted in rollouts executed on the arm.
//!
//! * ILC: trial k is rollout k; its error is the true RMS endpoint error of that trial
//!   (exactly what `run` reports).
//! * PI², PI^BB: rollout 1 is the mean policy θ = 0 (the feedforward of ILC's first
//!   trial); then each update executes K perturbed rollouts and one rollout of the new mean
//!   policy, whose true RMS endpoint error is the curve's next point. Every rollout counts.
//! * The floor of the basis: the true arm's ideal signal v_d fitted by least squares and
//!   rolled out, the best a learner of the basis can reach.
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
use crate::sim::tools::parallel;
use crate::sim::tools::paths::every_nth;
use crate::sim::tools::shard::Shard;
use arms::{ChainSubject, ForceNote, IlcTrials, PlanarSubject, Subject};

pub mod arms;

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
    Pi2,
    Pibb,
    Model,
}

impl Learner {
    pub const ALL: [Learner; 4] = [Learner::Ilc, Learner::Pi2, Learner::Pibb, Learner::Model];

    /// The key of the command line and the JSON.
    pub fn key(self) -> &'static str {
        match self {
            Learner::Ilc => "ilc",
            Learner::Pi2 => "pi2",
            Learner::Pibb => "pibb",
            Learner::Model => "model",
        }
    }

    pub fn label(self) -> &'static str {
        match self {
            Learner::Ilc => "ILC, no reward (eq. 41)",
            Learner::Pi2 => "PI², reward per time step",
            Learner::Pibb => "PI^BB, reward per rollout",
            Learner::Model => "model-based (eqs. 9–10)",
        }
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
            shard: None,
        }
    }
}

impl CompareSettings {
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
    /// rollouts and the new mean (K + 2 rollouts).
    pub fn least_budget(&self) -> usize {
        self.search.rollouts_per_update + 2
    }

    /// One line naming the first setting out of range.
    pub fn validate(&self) -> Result<(), SimError> {
        if self.learners.is_empty() {
            return Err(SimError::invalid(
                "learners (--learners)",
                0.0,
                "name at least one of ilc, pi2, pibb, model",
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
        if self.learners.iter().any(|l| l.reward().is_some()) {
            self.search.validate()?;
            if self.budget < self.least_budget() {
                return Err(SimError::invalid(
                    "budget (--budget)",
                    self.budget as f64,
                    "smaller than one update of the reward learners (the mean policy, K \
                     rollouts and the new mean: K + 2 rollouts)",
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
    /// The median error at the end [m].
    pub final_rms: f64,
    /// The floor of the basis [m] (reward learners).
    pub floor: Option<f64>,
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
            final_rms: rms,
            floor: None,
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

/// The comparison's result.
#[derive(Debug, Clone, PartialEq)]
pub struct CompareResult {
    pub settings: CompareSettings,
    pub learners: Vec<LearnerResult>,
    /// The floor of the basis, its path [m] (`None` without an ideal signal).
    pub floor: Option<(f64, Vec<[f64; 2]>)>,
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
    /// went), with the model's line, the floor and the target: what one run of all the
    /// units gives when they are all there.
    pub fn assemble(
        settings: &CompareSettings,
        model: Option<LearnerResult>,
        floor: Option<(f64, Vec<[f64; 2]>)>,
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
            learners.push(LearnerResult {
                learner: l,
                seeds: runs.len(),
                rollouts_to: THRESHOLDS.map(|th| rollouts_to(&curve, th)),
                final_rms: curve.last().map_or(f64::NAN, |p| p.rms_median),
                floor: l.reward().and(floor.as_ref().map(|f| f.0)),
                paths: first.map(|t| t.paths.clone()).unwrap_or_default(),
                failed: mine.iter().find_map(|t| t.failed.clone()),
                curve,
                runs,
            });
        }
        CompareResult {
            settings: settings.clone(),
            learners,
            floor,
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

enum Engine {
    Ilc(Box<dyn IlcTrials>),
    Search {
        search: PolicySearch,
        arena: Box<dyn Arena + Send>,
        count: Rollouts,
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
                let k = search.settings.rollouts_per_update;
                if count.0 > 0 {
                    if count.0 + k + 1 > budget {
                        self.done = true;
                        return Ok(());
                    }
                    search.update_in(arena.as_ref(), count)?;
                }
                let r = search.evaluate_in(arena.as_ref(), count)?;
                let n = count.0;
                log.record(n, r.rms, &r.x, budget, n + k + 1 > budget);
                Ok(())
            }
        }
    }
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
    floor: Option<(f64, Vec<[f64; 2]>)>,
    target: Vec<[f64; 2]>,
    /// Rollouts of all tracks, for the progress.
    total: usize,
}

/// The names of the reward learners of `settings`, joined.
fn rewarded(settings: &CompareSettings) -> String {
    let keys: Vec<&str> = settings
        .learners
        .iter()
        .filter(|l| l.reward().is_some())
        .map(|l| l.key())
        .collect();
    keys.join(", ")
}

/// What every arm's comparison has once prepared: the tracks and the floor.
struct Prepared {
    tracks: Vec<(Learner, Track)>,
    floor: Option<(f64, Vec<[f64; 2]>)>,
    random: bool,
}

/// The floor and one track per unit of the shard (the model's aside) on `arm`.
fn prepare(arm: &mut dyn Subject, settings: &CompareSettings) -> Result<Prepared, SimError> {
    let wants_basis = settings.learners.iter().any(|l| l.reward().is_some());
    let basis = if wants_basis {
        Some(Arc::new(arm.basis(settings.basis)?))
    } else {
        None
    };
    let floor = match basis.as_ref().and_then(|b| arm.floor(b)) {
        Some(f) => {
            let f = f.map_err(|e| {
                let who = format!("{} (the floor of the basis), seed 1", rewarded(settings));
                within(who, e, &arm.force(0))
            })?;
            Some((f.rms, thin(&f.x)))
        }
        None => None,
    };
    let random = arm.random();
    let mut tracks = Vec::new();
    let checkpoints = checkpoints(settings.budget);
    for (learner, seed) in settings.shard_units(random) {
        if learner == Learner::Model {
            continue;
        }
        {
            let engine = match (learner.reward(), &basis) {
                (Some(reward), Some(basis)) => {
                    let search = SearchSettings {
                        seed: settings.search.seed.wrapping_add(seed as u64),
                        ..settings.search
                    };
                    Engine::Search {
                        search: PolicySearch::with_dims(reward, basis, arm.dims(), search)?,
                        arena: arm.arena(seed, basis.clone())?,
                        count: Rollouts::default(),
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
        floor,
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
    /// signal, the floor and the model-based run are computed here).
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
    /// description (the ideal signal and the floor are computed here). Computed torque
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
            floor: p.floor,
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
        self.current >= self.tracks.len()
    }

    /// One slice: ILC's next trials or one update of a reward learner; natively every
    /// seed of the current learner at once, on all cores. A learner the simulation stops
    /// is kept with its failure; the others go on.
    pub fn step(&mut self) {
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

    /// How far the run is, in [0, 1].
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
            self.floor.clone(),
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
