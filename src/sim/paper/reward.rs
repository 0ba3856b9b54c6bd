//! Learning from a reward, beside the paper's learning without one: the same feedforward
//! ILC learns, v(t) = Σ_b w_b ψ_b(t) per task axis over B normalised Gaussian basis
//! functions, found by policy search that sees only a cost, never the error vector.
//!
//! * [`Basis`]: ψ_b = g_b / Σ_j g_j, g_b(t) = exp(−(t − c_b)² / (2 s²)), centres evenly over
//!   [0, T] and the width s tied to their spacing; the least-squares fit of a signal (the
//!   *basis fit*: the true arm's v_d fitted in the basis in force and rolled out, an error
//!   the basis can reach, not a bound: the *basis optimum*, `compare::optimum`, minimises
//!   the closed-loop error itself and goes lower).
//! * [`PolicySearch`] with [`Reward::PerRollout`], PI^BB: black-box path-integral policy
//!   improvement (Stulp & Sigaud 2012, 2013): K perturbed rollouts θ + ε_k, costs
//!   J_k = Σ_i |x̃(t_i) − x_d(t_i)|² (a sum over the time steps: the weights below are
//!   invariant to its scale, so a sum and a mean weigh alike), weights
//!   P_k ∝ exp(−h (J_k − min J) / (max J − min J)), θ ← θ + Σ P_k ε_k, and the exploration
//!   decayed (σ ← λ σ, λ given or fitted to the budget) or adapted to the weighted ε (with
//!   a floor).
//! * [`PolicySearch`] with [`Reward::PerStep`], PI² (Theodorou, Buchli & Schaal 2010): the same rollouts, but the cost per
//!   time step and its cost-to-go S_k(t) weigh each time step's perturbation, projected on
//!   the basis active then, and each weight's update is the time average of those, weighted
//!   by (N − i) ψ_b(t_i); the adapted exploration weighs each step's P_k(i) the same way.
//!
//! Every rollout goes through the same closed loop as a learning trial (eq. (45): the same
//! arm, PD gains, integrator and world); [`Rollouts`] counts them, the evaluation of the
//! mean policy included. What a rollout runs on is an [`Arena`]: the paper's planar arm
//! ([`Plane`], the basis over its two task axes) or an arm from a file
//! (`paper::chain::rollout`, over the task space's 2 or 3 axes); the learners are the same.

use nalgebra::{DMatrix, DVector, Vector2};

use super::ilc::run_trial_in;
use super::world::TrialWorld;
use crate::sim::error::{SimError, grouped};
use crate::sim::task::setup::Setup;
use crate::sim::tools::parallel;
use crate::sim::tools::random::XorShift;

/// Fewest and most basis functions per axis.
pub const MIN_BASIS: usize = 5;
pub const MAX_BASIS: usize = 100;
/// Fewest and most rollouts per update.
pub const MIN_ROLLOUTS_PER_UPDATE: usize = 2;
pub const MAX_ROLLOUTS_PER_UPDATE: usize = 1000;

/// What a count of basis functions outside [`MIN_BASIS`] ..= [`MAX_BASIS`] is told.
pub fn basis_range() -> String {
    format!("the number of basis functions must be between {MIN_BASIS} and {MAX_BASIS}")
}

/// B normalised Gaussians over [0, T], sampled at the experiment's time steps, added to
/// the feedforward of ILC's first trial (zero in the horizontal plane).
#[derive(Debug, Clone)]
pub struct Basis {
    /// ψ_b(t_i), row i, column b.
    psi: DMatrix<f64>,
    /// v_0, the feedforward at θ = 0 [N].
    offset: Vector2<f64>,
}

impl Basis {
    /// `count` functions (5 ..= 100) sampled at t_i = i dt, i = 0..=steps, over the
    /// first trial's feedforward.
    pub fn new<const N: usize>(exp: &Setup<N>, count: usize) -> Result<Self, SimError> {
        let mut b = Self::over(exp.steps + 1, exp.duration(), count)?;
        b.offset = exp.initial_feedforward();
        Ok(b)
    }

    /// `count` functions (5 ..= 100) over [0, `duration`], at `samples` evenly spaced
    /// times, with no offset.
    pub fn over(samples: usize, duration: f64, count: usize) -> Result<Self, SimError> {
        if !(MIN_BASIS..=MAX_BASIS).contains(&count) {
            return Err(SimError::invalid(
                "basis (--basis)",
                count as f64,
                basis_range(),
            ));
        }
        let spacing = duration / (count - 1) as f64;
        let dt = duration / samples.saturating_sub(1).max(1) as f64;
        // Neighbours overlap at about 0.6 of their peak.
        let s = 0.55 * spacing;
        let mut psi = DMatrix::zeros(samples, count);
        let mut g = vec![0.0; count];
        for i in 0..samples {
            let t = i as f64 * dt;
            for (b, g) in g.iter_mut().enumerate() {
                let d = (t - b as f64 * spacing) / s;
                *g = (-0.5 * d * d).exp();
            }
            let sum: f64 = g.iter().sum();
            for (b, g) in g.iter().enumerate() {
                psi[(i, b)] = g / sum;
            }
        }
        Ok(Basis {
            psi,
            offset: Vector2::zeros(),
        })
    }

    /// B, the functions per axis (2B weights in all).
    pub fn count(&self) -> usize {
        self.psi.ncols()
    }

    /// The number of samples.
    pub fn samples(&self) -> usize {
        self.psi.nrows()
    }

    /// ψ_b(t_i).
    pub fn at(&self, i: usize, b: usize) -> f64 {
        self.psi[(i, b)]
    }

    /// Σ_b w_{a,b} ψ_b(t_i) for each of `dims` task axes a, the weights as [axis 0 B,
    /// axis 1 B, …]: one column of samples per axis, without the offset.
    pub fn coordinates(&self, w: &[f64], dims: usize) -> Vec<DVector<f64>> {
        let b = self.count();
        (0..dims)
            .map(|a| &self.psi * DVector::from_column_slice(&w[a * b..(a + 1) * b]))
            .collect()
    }

    /// v(t_i) = v_0 + Σ_b w_b ψ_b(t_i) per axis of the plane, the weights as [x axis B,
    /// y axis B].
    pub fn signal(&self, w: &[f64]) -> Vec<Vector2<f64>> {
        let c = self.coordinates(w, 2);
        c[0].iter()
            .zip(c[1].iter())
            .map(|(x, y)| Vector2::new(*x, *y) + self.offset)
            .collect()
    }

    /// The weights whose signal is closest to `v` in the least-squares sense.
    pub fn fit(&self, v: &[[f64; 2]]) -> Result<Vec<f64>, SimError> {
        self.fit_coordinates(2, v.len(), |axis, i| v[i][axis] - self.offset[axis])
    }

    /// The weights of `dims` axes whose [`Self::coordinates`] are closest to `target(a, i)`
    /// (axis a, sample i of `samples`) in the least-squares sense.
    pub fn fit_coordinates(
        &self,
        dims: usize,
        samples: usize,
        target: impl Fn(usize, usize) -> f64,
    ) -> Result<Vec<f64>, SimError> {
        let gram = self.psi.transpose() * &self.psi;
        let chol = gram.cholesky().ok_or_else(|| {
            SimError::invalid(
                "basis",
                self.count() as f64,
                "the basis functions are not independent at this time step",
            )
        })?;
        let mut w = Vec::with_capacity(dims * self.count());
        for axis in 0..dims {
            let t = DVector::from_iterator(samples, (0..samples).map(|i| target(axis, i)));
            w.extend(chol.solve(&(self.psi.transpose() * t)).iter());
        }
        Ok(w)
    }
}

/// What the learners' rollouts run on: an arm, its task and its world, and the basis the
/// weights are of. A rollout is the only piece that knows the arm.
pub trait Arena: Sync {
    /// The basis over time.
    fn basis(&self) -> &Basis;
    /// The task's axes, each with B weights: 2 in a plane, 3 in space.
    fn dims(&self) -> usize;
    /// One rollout of the weights `w` (not counted); `index` numbers its world's draws
    /// (noise, random force) as a trial's number does.
    fn rollout(&self, w: &[f64], index: usize) -> Result<Rollout, SimError>;
    /// The true endpoint error of a rollout of `w` (not counted) on each task axis at
    /// every sample, [e_0(t_0), e_1(t_0), …, e_0(t_1), …] [m]: the residuals whose mean
    /// square is the rollout's RMS² (the basis optimum's Gauss–Newton).
    fn errors(&self, w: &[f64], index: usize) -> Result<Vec<f64>, SimError>;
}

/// The paper's planar arm as an [`Arena`]: the signal v_0 + Σ w ψ on its x and y axes.
pub struct Plane<'a, const N: usize> {
    pub exp: &'a Setup<N>,
    pub basis: &'a Basis,
}

impl<const N: usize> Arena for Plane<'_, N> {
    fn basis(&self) -> &Basis {
        self.basis
    }

    fn dims(&self) -> usize {
        2
    }

    fn rollout(&self, w: &[f64], index: usize) -> Result<Rollout, SimError> {
        uncounted_rollout(self.exp, &self.basis.signal(w), index)
    }

    fn errors(&self, w: &[f64], index: usize) -> Result<Vec<f64>, SimError> {
        let exp = self.exp;
        let world = TrialWorld::draw(exp, index);
        let rec = run_trial_in(exp, None, &self.basis.signal(w), index, world)?;
        Ok(rec
            .x
            .iter()
            .enumerate()
            .flat_map(|(i, x)| {
                let e = Vector2::from(*x) - exp.target_at(i).x;
                [e.x, e.y]
            })
            .collect())
    }
}

/// The rollouts executed on the arm so far.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Rollouts(pub usize);

/// What one rollout gives: the reward the learner sees and what the arm really did.
#[derive(Debug, Clone, PartialEq)]
pub struct Rollout {
    /// The cost of each time step as the sensors measured it, |x̃(t_i) − x_d(t_i)|² [m²]
    /// (the true error without noise on x).
    pub costs: Vec<f64>,
    /// The true RMS endpoint error [m].
    pub rms: f64,
    /// The true endpoint path in the plane [m] (empty on an arm from a file: the
    /// comparison keeps the paths of the planar arm only, for its view).
    pub x: Vec<[f64; 2]>,
}

/// One rollout of feedforward `v` through the trial's closed loop, counted in `count`.
/// `index` numbers its world's draws (noise, random force).
pub fn rollout<const N: usize>(
    exp: &Setup<N>,
    v: &[Vector2<f64>],
    index: usize,
    count: &mut Rollouts,
) -> Result<Rollout, SimError> {
    let r = uncounted_rollout(exp, v, index)?;
    count.0 += 1;
    Ok(r)
}

fn uncounted_rollout<const N: usize>(
    exp: &Setup<N>,
    v: &[Vector2<f64>],
    index: usize,
) -> Result<Rollout, SimError> {
    let world = TrialWorld::draw(exp, index);
    let noise = world
        .as_ref()
        .map(|w| w.noise_x.clone())
        .unwrap_or_default();
    let rec = run_trial_in(exp, None, v, index, world)?;
    let costs = rec
        .x
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let n = noise.get(i).copied().unwrap_or_default();
            (Vector2::from(*x) + n - exp.target_at(i).x).norm_squared()
        })
        .collect();
    Ok(Rollout {
        costs,
        rms: rec.metrics.rms_pos_err,
        x: rec.x,
    })
}

/// The RMS endpoint error of per-step costs [m].
pub fn rms_of_costs(costs: &[f64]) -> f64 {
    (costs.iter().sum::<f64>() / costs.len().max(1) as f64).sqrt()
}

/// The default fraction of σ0 that a schedule fitted to the budget reaches at the last
/// update (the best of the tuning grid, README "Without reward").
pub const DEFAULT_FINAL_FRACTION: f64 = 0.1;

/// How the exploration changes from update to update.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Schedule {
    /// σ ← λ σ.
    Decay(f64),
    /// σ ← λ σ with the λ at which σ reaches `fraction` × σ0 at the last update the
    /// budget allows (λ = fraction^(1/U), U updates): a 10 000-rollout study is not run
    /// with the schedule of 1000 rollouts. Resolved by [`SearchSettings::fitted`].
    Fitted { fraction: f64 },
    /// σ² ← Σ_k P_k ε_k² per weight (the diagonal of the weighted covariance), low-passed
    /// with the old one (factor 0.5) and kept at least `floor` × σ0.
    Adapt { floor: f64 },
}

/// The settings both reward-based learners share.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SearchSettings {
    /// K, rollouts per update.
    pub rollouts_per_update: usize,
    /// h, the eliteness of the weighting.
    pub eliteness: f64,
    /// σ0, the initial exploration of every weight [N].
    pub sigma0: f64,
    pub schedule: Schedule,
    pub seed: u64,
    /// The best rollouts of the updates before that join each update's weighting beside
    /// its K new ones (their weights and costs kept, not executed again: the reuse of
    /// elite rollouts of Stulp & Sigaud's PI^BB); 0: none.
    pub reuse: usize,
}

impl Default for SearchSettings {
    fn default() -> Self {
        SearchSettings {
            rollouts_per_update: 10,
            eliteness: 10.0,
            // The best of the tuning grid on the paper's task (README, "Without reward").
            sigma0: 0.5,
            schedule: Schedule::Fitted {
                fraction: DEFAULT_FINAL_FRACTION,
            },
            seed: 1,
            reuse: 0,
        }
    }
}

impl SearchSettings {
    /// The settings for `updates` updates: a [`Schedule::Fitted`] becomes the decay
    /// λ = fraction^(1/updates) (1 without an update); the others are kept.
    pub fn fitted(&self, updates: usize) -> SearchSettings {
        let schedule = match self.schedule {
            Schedule::Fitted { fraction } if updates > 0 => {
                Schedule::Decay(fraction.powf(1.0 / updates as f64))
            }
            Schedule::Fitted { .. } => Schedule::Decay(1.0),
            s => s,
        };
        SearchSettings { schedule, ..*self }
    }

    /// One line naming the first setting out of range.
    pub fn validate(&self) -> Result<(), SimError> {
        let k = self.rollouts_per_update;
        if !(MIN_ROLLOUTS_PER_UPDATE..=MAX_ROLLOUTS_PER_UPDATE).contains(&k) {
            return Err(SimError::invalid(
                "rollouts_per_update (--rollouts-per-update)",
                k as f64,
                format!(
                    "K must be between {MIN_ROLLOUTS_PER_UPDATE} and {}",
                    grouped(MAX_ROLLOUTS_PER_UPDATE)
                ),
            ));
        }
        if self.reuse > MAX_ROLLOUTS_PER_UPDATE {
            return Err(SimError::invalid(
                "reuse (--reuse)",
                self.reuse as f64,
                format!(
                    "at most {} rollouts are reused",
                    grouped(MAX_ROLLOUTS_PER_UPDATE)
                ),
            ));
        }
        for (field, v) in [
            ("sigma0 (--sigma0)", self.sigma0),
            ("eliteness (--eliteness)", self.eliteness),
        ] {
            crate::sim::error::require_positive(field, v)?;
        }
        match self.schedule {
            Schedule::Decay(l) if !(l > 0.0 && l <= 1.0) => Err(SimError::invalid(
                "decay (--decay)",
                l,
                "the decay factor λ must be in (0, 1]",
            )),
            Schedule::Adapt { floor } if !(floor > 0.0 && floor <= 1.0) => Err(SimError::invalid(
                "adapt floor (--decay)",
                floor,
                "the floor of the adapted exploration must be in (0, 1] (times σ0)",
            )),
            Schedule::Fitted { fraction } if !(fraction > 0.0 && fraction <= 1.0) => {
                Err(SimError::invalid(
                    "final fraction (--final-sigma)",
                    fraction,
                    "the fraction of σ0 reached at the last update must be in (0, 1]",
                ))
            }
            _ => Ok(()),
        }
    }
}

/// Which reward a learner sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reward {
    /// One number per rollout (PI^BB).
    PerRollout,
    /// One number per time step (PI²).
    PerStep,
}

/// A reward-based learner of the basis weights: PI^BB or PI².
#[derive(Debug, Clone)]
pub struct PolicySearch {
    pub reward: Reward,
    pub settings: SearchSettings,
    /// θ, the mean weights [N].
    pub theta: Vec<f64>,
    /// The exploration of each weight [N].
    pub sigma: Vec<f64>,
    rng: XorShift,
    /// The best rollouts so far (at most `settings.reuse`): their weights and per-step
    /// costs.
    elite: Vec<(Vec<f64>, Vec<f64>)>,
}

/// exp(−h (c − min) / (max − min)) over `costs`, normalised to sum 1 (equal weights when
/// every cost is the same), written into `out` (no allocation once it has the length).
pub fn path_weights(costs: &[f64], h: f64, out: &mut Vec<f64>) {
    let (lo, hi) = costs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
            (a.min(*c), b.max(*c))
        });
    let range = hi - lo;
    out.clear();
    out.extend(costs.iter().map(|c| {
        if range > 0.0 {
            (-h * (c - lo) / range).exp()
        } else {
            1.0
        }
    }));
    let sum: f64 = out.iter().sum();
    out.iter_mut().for_each(|p| *p /= sum);
}

impl PolicySearch {
    /// A learner starting from θ = 0 (v = v_0, as ILC's first trial) with 2B weights.
    pub fn new(reward: Reward, basis: &Basis, settings: SearchSettings) -> Result<Self, SimError> {
        Self::with_dims(reward, basis, 2, settings)
    }

    /// A learner of `dims` task axes (`dims` × B weights), starting from θ = 0.
    pub fn with_dims(
        reward: Reward,
        basis: &Basis,
        dims: usize,
        settings: SearchSettings,
    ) -> Result<Self, SimError> {
        settings.validate()?;
        let n = dims * basis.count();
        Ok(PolicySearch {
            reward,
            settings,
            theta: vec![0.0; n],
            sigma: vec![settings.sigma0; n],
            rng: XorShift::stream(settings.seed, 5, reward as u64),
            elite: Vec::new(),
        })
    }

    /// The K perturbations ε_k of the next update, drawn from N(0, σ²) per weight.
    pub fn sample(&mut self) -> Vec<Vec<f64>> {
        (0..self.settings.rollouts_per_update)
            .map(|_| self.sigma.iter().map(|s| s * self.rng.normal()).collect())
            .collect()
    }

    /// The weights θ + ε of a perturbation.
    pub fn perturbed(&self, eps: &[f64]) -> Vec<f64> {
        self.theta.iter().zip(eps).map(|(t, e)| t + e).collect()
    }

    /// One update on the planar arm: see [`Self::update_in`].
    pub fn update<const N: usize>(
        &mut self,
        exp: &Setup<N>,
        basis: &Basis,
        count: &mut Rollouts,
    ) -> Result<(), SimError> {
        self.update_in(&Plane { exp, basis }, count)
    }

    /// One update: K perturbed rollouts in `arena` (in parallel natively, counted in
    /// `count`) and the new mean and exploration.
    pub fn update_in(&mut self, arena: &dyn Arena, count: &mut Rollouts) -> Result<(), SimError> {
        let basis = arena.basis();
        let eps = self.sample();
        let first = 1 + count.0;
        let jobs: Vec<(usize, Vec<f64>)> = eps
            .iter()
            .enumerate()
            .map(|(k, e)| (first + k, self.perturbed(e)))
            .collect();
        let runs = parallel::map(&jobs, |(index, w)| arena.rollout(w, *index));
        count.0 += runs.len();
        let mut costs = runs
            .into_iter()
            .map(|r| r.map(|r| r.costs))
            .collect::<Result<Vec<_>, _>>()?;
        if self.settings.reuse == 0 {
            self.improve(basis, &eps, &costs);
            return Ok(());
        }
        // The kept rollouts as perturbations of the current mean, after the new ones.
        let mut all: Vec<(Vec<f64>, Vec<f64>)> = jobs
            .into_iter()
            .map(|(_, w)| w)
            .zip(costs.drain(..))
            .collect();
        all.append(&mut self.elite);
        let eps: Vec<Vec<f64>> = all
            .iter()
            .map(|(w, _)| w.iter().zip(&self.theta).map(|(w, t)| w - t).collect())
            .collect();
        let costs: Vec<Vec<f64>> = all.iter().map(|(_, c)| c.clone()).collect();
        self.improve(basis, &eps, &costs);
        // The best `reuse` of them for the next update, by total cost.
        let total = |c: &[f64]| c.iter().sum::<f64>();
        all.sort_by(|a, b| total(&a.1).total_cmp(&total(&b.1)));
        all.truncate(self.settings.reuse);
        self.elite = all;
        Ok(())
    }

    /// The rollouts kept for reuse (at most `settings.reuse`).
    pub fn elite(&self) -> usize {
        self.elite.len()
    }

    /// The new mean and exploration from the perturbations `eps` and the costs of each
    /// one's time steps (`costs[k][i]`, the reward the learner sees): PI^BB
    /// ([`Self::improve_pibb`]) uses only the sum over the time steps of each rollout, PI²
    /// ([`Self::improve_pi2`]) every step's cost to go; then the exploration follows the
    /// schedule.
    pub fn improve(&mut self, basis: &Basis, eps: &[Vec<f64>], costs: &[Vec<f64>]) {
        let weighted_sq = match self.reward {
            Reward::PerRollout => self.improve_pibb(eps, costs),
            Reward::PerStep => self.improve_pi2(basis, eps, costs),
        };
        self.adapt_exploration(&weighted_sq);
    }

    /// PI^BB's mean: θ ← θ + Σ_k P_k ε_k, P_k the path weights of each rollout's total
    /// cost. Returns Σ_k P_k ε_k² per weight.
    fn improve_pibb(&mut self, eps: &[Vec<f64>], costs: &[Vec<f64>]) -> Vec<f64> {
        let n = self.theta.len();
        let mut weighted_sq = vec![0.0; n];
        let total: Vec<f64> = costs.iter().map(|c| c.iter().sum()).collect();
        let mut p = Vec::with_capacity(eps.len());
        path_weights(&total, self.settings.eliteness, &mut p);
        for (pk, e) in p.iter().zip(eps) {
            for j in 0..n {
                self.theta[j] += pk * e[j];
                weighted_sq[j] += pk * e[j] * e[j];
            }
        }
        weighted_sq
    }

    /// PI²'s mean: at every time step t_i the path weights P_k(i) of the costs to go S_k(i),
    /// each perturbation projected on the basis active at t_i, δθ(i) = Σ_k P_k(i) M_i ε_k;
    /// θ ← θ + the average of the δθ(i) weighted by the steps to go and the activation
    /// ψ(t_i). Returns the weighted ε² per weight, averaged over time with the same
    /// weights (N − i) ψ_b(t_i).
    fn improve_pi2(&mut self, basis: &Basis, eps: &[Vec<f64>], costs: &[Vec<f64>]) -> Vec<f64> {
        let k = eps.len();
        let n = self.theta.len();
        let b = basis.count();
        let h = self.settings.eliteness;
        let steps = costs[0].len();
        // S_k(i) = Σ_{j ≥ i} r_k(j), from the end.
        let mut to_go = costs.to_vec();
        for s in &mut to_go {
            for i in (0..steps.saturating_sub(1)).rev() {
                s[i] += s[i + 1];
            }
        }
        // M_i ε_k per axis: each perturbation projected on the basis active at t_i,
        // ψ(t_i)ᵀ ε_k, for every t_i and k at once (one matrix product an axis).
        let projected: Vec<DMatrix<f64>> = (0..n / b)
            .map(|axis| {
                let e = DMatrix::from_fn(b, k, |j, kk| eps[kk][axis * b + j]);
                &basis.psi * e
            })
            .collect();
        // ψ(t_i) as contiguous columns, and |ψ(t_i)|².
        let psi_t = basis.psi.transpose();
        let mut num = vec![0.0; n];
        let mut den = vec![0.0; n];
        // Σ_i (N − i) ψ_b(t_i) P_k(i), per function b and rollout k: the weights of the
        // ε_k² of the adapted exploration, as the mean's.
        let mut weight_sum = DMatrix::<f64>::zeros(b, k);
        // The buffers of a time step, filled anew at each.
        let (mut sk, mut p) = (vec![0.0; k], Vec::with_capacity(k));
        for i in 0..steps {
            for (kk, s) in to_go.iter().enumerate() {
                sk[kk] = s[i];
            }
            path_weights(&sk, h, &mut p);
            let psi = psi_t.column(i);
            let norm2 = psi.norm_squared();
            let time_weight = (steps - i) as f64;
            for (axis, proj) in projected.iter().enumerate() {
                let delta: f64 = p
                    .iter()
                    .enumerate()
                    .map(|(kk, pk)| pk * proj[(i, kk)])
                    .sum();
                for (j, psi_j) in psi.iter().enumerate() {
                    let g = time_weight * psi_j;
                    num[axis * b + j] += g * delta * psi_j / norm2;
                    den[axis * b + j] += g;
                }
            }
            for (j, psi_j) in psi.iter().enumerate() {
                let g = time_weight * psi_j;
                for (kk, pk) in p.iter().enumerate() {
                    weight_sum[(j, kk)] += g * pk;
                }
            }
        }
        // The weighted ε² averaged over time as the mean's update is:
        // Σ_k (Σ_i (N − i) ψ_b(t_i) P_k(i) / Σ_i (N − i) ψ_b(t_i)) ε_{k,b}².
        let mut weighted_sq = vec![0.0; n];
        for (j, sq) in weighted_sq.iter_mut().enumerate() {
            if den[j] > 0.0 {
                *sq = eps
                    .iter()
                    .enumerate()
                    .map(|(kk, e)| weight_sum[(j % b, kk)] * e[j] * e[j])
                    .sum::<f64>()
                    / den[j];
            }
        }
        for j in 0..n {
            if den[j] > 0.0 {
                self.theta[j] += num[j] / den[j];
            }
        }
        weighted_sq
    }

    /// The exploration of the next update: σ ← λ σ (decay), or the weighted ε² of this
    /// one low-passed with the old σ² and kept at least `floor` × σ0 (adapt).
    fn adapt_exploration(&mut self, weighted_sq: &[f64]) {
        match self.settings.schedule {
            Schedule::Decay(lambda) => self.sigma.iter_mut().for_each(|s| *s *= lambda),
            // Resolved before the learner starts ([`SearchSettings::fitted`]); kept as is
            // if it was not.
            Schedule::Fitted { .. } => {}
            Schedule::Adapt { floor } => {
                let min = floor * self.settings.sigma0;
                for (s, w) in self.sigma.iter_mut().zip(weighted_sq) {
                    *s = (0.5 * *s * *s + 0.5 * w).sqrt().max(min);
                }
            }
        }
    }

    /// The mean policy's rollout on the planar arm (counted).
    pub fn evaluate<const N: usize>(
        &self,
        exp: &Setup<N>,
        basis: &Basis,
        count: &mut Rollouts,
    ) -> Result<Rollout, SimError> {
        self.evaluate_in(&Plane { exp, basis }, count)
    }

    /// The mean policy's rollout in `arena` (counted).
    pub fn evaluate_in(
        &self,
        arena: &dyn Arena,
        count: &mut Rollouts,
    ) -> Result<Rollout, SimError> {
        let r = arena.rollout(&self.theta, 1 + count.0)?;
        count.0 += 1;
        Ok(r)
    }
}

/// The basis fit: the true arm's ideal signal v_d fitted in the basis by least squares
/// in force and rolled out (not counted: no learner executes it). An error the basis can
/// reach, not a bound (the basis optimum goes lower).
pub fn basis_fit<const N: usize>(
    exp: &Setup<N>,
    ideal_v: &[[f64; 2]],
    basis: &Basis,
) -> Result<Rollout, SimError> {
    let w = basis.fit(ideal_v)?;
    uncounted_rollout(exp, &basis.signal(&w), 0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::paper::ideal::ideal_signal;
    use crate::sim::paper::ilc::run_trial;
    use crate::sim::task::presets;

    fn paper() -> Setup<4> {
        Setup::<4>::new(&presets::paper()).unwrap()
    }

    #[test]
    fn the_basis_is_a_partition_of_unity_and_fits_its_own_signals() {
        let exp = paper();
        let basis = Basis::new(&exp, 20).unwrap();
        for i in (0..=exp.steps).step_by(97) {
            let s: f64 = (0..20).map(|b| basis.at(i, b)).sum();
            assert!((s - 1.0).abs() < 1e-12);
        }
        let w0: Vec<f64> = (0..40).map(|j| ((j * 7) % 11) as f64 * 0.1 - 0.5).collect();
        let v: Vec<[f64; 2]> = basis.signal(&w0).iter().map(|p| [p.x, p.y]).collect();
        let w = basis.fit(&v).unwrap();
        for (a, b) in w.iter().zip(&w0) {
            assert!((a - b).abs() < 1e-8, "{a} {b}");
        }
        assert!(Basis::new(&exp, 4).is_err() && Basis::new(&exp, 101).is_err());
    }

    #[test]
    fn the_path_weights_are_exponentials_of_the_normalised_cost_and_sum_to_one() {
        let costs = [3.0, 1.0, 2.0, 5.0];
        let mut p = Vec::new();
        path_weights(&costs, 10.0, &mut p);
        let raw: Vec<f64> = costs
            .iter()
            .map(|c| (-10.0 * (c - 1.0) / 4.0).exp())
            .collect();
        let sum: f64 = raw.iter().sum();
        for (a, b) in p.iter().zip(&raw) {
            assert!((a - b / sum).abs() < 1e-15);
        }
        assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        // The cheapest rollout weighs most; equal costs weigh equally.
        assert!(p[1] > p[2] && p[2] > p[0] && p[0] > p[3]);
        path_weights(&[2.0; 5], 10.0, &mut p);
        assert!(p.iter().all(|v| (v - 0.2).abs() < 1e-15));
    }

    /// The linear-Gaussian toy: the cost of time step i is |v(t_i) − y(t_i)|², with y a
    /// signal of the basis (weights `w_star`); its optimum is θ = w_star.
    fn toy_costs(basis: &Basis, w: &[f64], y: &[Vector2<f64>]) -> Vec<f64> {
        basis
            .signal(w)
            .iter()
            .zip(y)
            .map(|(v, y)| (v - y).norm_squared())
            .collect()
    }

    #[test]
    fn both_learners_converge_to_the_optimum_of_a_quadratic_cost() {
        let basis = Basis::over(60, 1.0, 6).unwrap();
        let w_star: Vec<f64> = (0..12).map(|j| ((j * 5) % 7) as f64 * 0.3 - 0.9).collect();
        let y = basis.signal(&w_star);
        let dist = |t: &[f64]| {
            t.iter()
                .zip(&w_star)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
        };
        let start = dist(&[0.0; 12]);
        for reward in [Reward::PerRollout, Reward::PerStep] {
            let settings = SearchSettings {
                sigma0: 0.5,
                schedule: Schedule::Decay(0.97),
                ..SearchSettings::default()
            };
            let mut l = PolicySearch::new(reward, &basis, settings).unwrap();
            for _ in 0..300 {
                let eps = l.sample();
                let costs: Vec<Vec<f64>> = eps
                    .iter()
                    .map(|e| toy_costs(&basis, &l.perturbed(e), &y))
                    .collect();
                l.improve(&basis, &eps, &costs);
            }
            let end = dist(&l.theta);
            assert!(end < 0.02 * start, "{reward:?}: {start} → {end}");
        }
    }

    #[test]
    fn the_basis_fit_is_the_least_squares_projection_rolled_out_and_falls_as_the_basis_grows() {
        let exp = paper();
        let id = ideal_signal(&exp).unwrap();
        let basis = Basis::new(&exp, 20).unwrap();
        // The fit's residual is orthogonal to every basis function.
        let w = basis.fit(&id.v).unwrap();
        let v = basis.signal(&w);
        for axis in 0..2 {
            for b in 0..20 {
                let dot: f64 = (0..v.len())
                    .map(|i| basis.at(i, b) * (id.v[i][axis] - v[i][axis]))
                    .sum();
                assert!(dot.abs() < 1e-9, "axis {axis}, ψ_{b}: {dot}");
            }
        }
        // The basis fit is that signal on the arm, not counted.
        let f = basis_fit(&exp, &id.v, &basis).unwrap();
        assert_eq!(
            f.rms,
            run_trial(&exp, None, &v, 0).unwrap().metrics.rms_pos_err
        );
        let f: Vec<f64> = [10, 20, 50]
            .iter()
            .map(|&b| {
                basis_fit(&exp, &id.v, &Basis::new(&exp, b).unwrap())
                    .unwrap()
                    .rms
            })
            .collect();
        assert!(f[0] > f[1] && f[1] > f[2], "{f:?}");
        // And stays above what ILC reaches: the exact v_d has all frequencies.
        assert!(f[2] > 1e-7, "{f:?}");
    }

    #[test]
    fn both_learners_lower_the_cost_from_rewards_alone_and_count_every_rollout() {
        let exp = paper();
        let basis = Basis::new(&exp, 10).unwrap();
        for reward in [Reward::PerRollout, Reward::PerStep] {
            let mut count = Rollouts::default();
            // The default schedule fitted to the 8 updates.
            let settings = SearchSettings::default().fitted(8);
            let mut l = PolicySearch::new(reward, &basis, settings).unwrap();
            let start = l.evaluate(&exp, &basis, &mut count).unwrap().rms;
            for _ in 0..8 {
                l.update(&exp, &basis, &mut count).unwrap();
            }
            let end = l.evaluate(&exp, &basis, &mut count).unwrap().rms;
            assert_eq!(count.0, 2 + 8 * 10);
            assert!(end < 0.7 * start, "{reward:?}: {start} → {end}");
        }
    }

    #[test]
    fn reused_rollouts_join_the_weighting_but_are_not_run_again() {
        let exp = paper();
        let basis = Basis::new(&exp, 5).unwrap();
        let settings = SearchSettings {
            rollouts_per_update: 4,
            reuse: 3,
            ..SearchSettings::default().fitted(3)
        };
        let mut with = PolicySearch::new(Reward::PerRollout, &basis, settings).unwrap();
        let plain = SearchSettings {
            reuse: 0,
            ..settings
        };
        let mut without = PolicySearch::new(Reward::PerRollout, &basis, plain).unwrap();
        let (mut a, mut b) = (Rollouts::default(), Rollouts::default());
        with.update(&exp, &basis, &mut a).unwrap();
        without.update(&exp, &basis, &mut b).unwrap();
        // The first update has nothing to reuse: the same step; then three are kept.
        assert_eq!(with.theta, without.theta);
        assert_eq!(with.elite(), 3);
        with.update(&exp, &basis, &mut a).unwrap();
        without.update(&exp, &basis, &mut b).unwrap();
        // K rollouts an update either way; the reused ones move the mean differently.
        assert_eq!((a.0, b.0), (8, 8));
        assert_ne!(with.theta, without.theta);
        assert_eq!(with.elite(), 3);
    }

    #[test]
    fn a_schedule_fitted_to_the_updates_reaches_its_fraction_at_the_last() {
        let basis = Basis::over(20, 1.0, 5).unwrap();
        let s = SearchSettings {
            schedule: Schedule::Fitted { fraction: 0.01 },
            ..SearchSettings::default()
        };
        let Schedule::Decay(lambda) = s.fitted(900).schedule else {
            panic!("a fitted schedule is a decay");
        };
        assert!(lambda > 0.99 && lambda < 1.0, "{lambda}");
        let mut l = PolicySearch::new(Reward::PerRollout, &basis, s.fitted(900)).unwrap();
        for _ in 0..900 {
            l.adapt_exploration(&[]);
        }
        let want = 0.01 * s.sigma0;
        assert!(l.sigma.iter().all(|v| (v - want).abs() < 1e-9 * want));
        // Without an update the schedule keeps σ0; the others are kept as given.
        assert_eq!(s.fitted(0).schedule, Schedule::Decay(1.0));
        let d = SearchSettings::default();
        let given = SearchSettings {
            schedule: Schedule::Decay(0.9),
            ..d
        };
        assert_eq!(given.fitted(5), given);
    }

    #[test]
    fn settings_out_of_range_are_refused_by_name() {
        let basis = Basis::over(20, 1.0, 5).unwrap();
        for (s, field) in [
            (
                SearchSettings {
                    rollouts_per_update: 1,
                    ..SearchSettings::default()
                },
                "rollouts_per_update",
            ),
            (
                SearchSettings {
                    sigma0: f64::NAN,
                    ..SearchSettings::default()
                },
                "sigma0",
            ),
            (
                SearchSettings {
                    schedule: Schedule::Decay(1.5),
                    ..SearchSettings::default()
                },
                "decay",
            ),
        ] {
            let e = PolicySearch::new(Reward::PerStep, &basis, s).unwrap_err();
            assert!(e.to_string().contains(field), "{e}");
        }
    }
}
