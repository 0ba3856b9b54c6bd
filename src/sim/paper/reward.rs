//! Learning from a reward, beside the paper's learning without one: the same feedforward
//! ILC learns, v(t) = Σ_b w_b ψ_b(t) per task axis over B normalised Gaussian basis
//! functions, found by policy search that sees only a cost, never the error vector.
//!
//! * [`Basis`]: ψ_b = g_b / Σ_j g_j, g_b(t) = exp(−(t − c_b)² / (2 s²)), centres evenly over
//!   [0, T] and the width s tied to their spacing; the least-squares fit of a signal (the
//!   *floor*: the true arm's v_d in the basis, the best any learner of this form can reach).
//! * [`PolicySearch`] with [`Reward::PerRollout`], PI^BB: black-box path-integral policy improvement (Stulp & Sigaud 2012, 2013): K
//!   perturbed rollouts θ + ε_k, costs J_k = mean |x − x_d|², weights
//!   P_k ∝ exp(−h (J_k − min J) / (max J − min J)), θ ← θ + Σ P_k ε_k, and the exploration
//!   decayed (σ ← λ σ) or adapted to the weighted ε (with a floor).
//! * [`PolicySearch`] with [`Reward::PerStep`], PI² (Theodorou, Buchli & Schaal 2010): the same rollouts, but the cost per
//!   time step and its cost-to-go S_k(t) weigh each time step's perturbation, projected on
//!   the basis active then, and each weight's update is the time average of those, weighted
//!   by (N − i) ψ_b(t_i).
//!
//! Every rollout goes through the same closed loop as a learning trial (eq. (45): the same
//! arm, PD gains, integrator and world); [`Rollouts`] counts them, the evaluation of the
//! mean policy included.

use nalgebra::{DMatrix, DVector, Vector2};

use super::ilc::run_trial;
use crate::sim::error::SimError;
use crate::sim::task::setup::Setup;
use crate::sim::tools::random::XorShift;

/// Fewest and most basis functions per axis.
pub const MIN_BASIS: usize = 5;
pub const MAX_BASIS: usize = 100;

/// B normalised Gaussians over [0, T], sampled at the experiment's time steps.
#[derive(Debug, Clone)]
pub struct Basis {
    /// ψ_b(t_i), row i, column b.
    psi: DMatrix<f64>,
}

impl Basis {
    /// `count` functions (5 ..= 100) sampled at t_i = i dt, i = 0..=steps.
    pub fn new<const N: usize>(exp: &Setup<N>, count: usize) -> Result<Self, SimError> {
        if !(MIN_BASIS..=MAX_BASIS).contains(&count) {
            return Err(SimError::invalid(
                "basis",
                count as f64,
                "the number of basis functions must be between 5 and 100",
            ));
        }
        let t_end = exp.duration();
        let spacing = t_end / (count - 1) as f64;
        // Neighbours overlap at about 0.6 of their peak.
        let s = 0.55 * spacing;
        let n = exp.steps + 1;
        let mut psi = DMatrix::zeros(n, count);
        for i in 0..n {
            let t = i as f64 * exp.dt;
            let g: Vec<f64> = (0..count)
                .map(|b| {
                    let d = (t - b as f64 * spacing) / s;
                    (-0.5 * d * d).exp()
                })
                .collect();
            let sum: f64 = g.iter().sum();
            for (b, g) in g.iter().enumerate() {
                psi[(i, b)] = g / sum;
            }
        }
        Ok(Basis { psi })
    }

    /// B, the functions per axis (2B weights in all).
    pub fn count(&self) -> usize {
        self.psi.ncols()
    }

    /// ψ_b(t_i).
    pub fn at(&self, i: usize, b: usize) -> f64 {
        self.psi[(i, b)]
    }

    /// v(t_i) = Σ_b w_b ψ_b(t_i) per axis, the weights as [x axis B, y axis B].
    pub fn signal(&self, w: &[f64]) -> Vec<Vector2<f64>> {
        let b = self.count();
        let wx = DVector::from_column_slice(&w[..b]);
        let wy = DVector::from_column_slice(&w[b..2 * b]);
        let (vx, vy) = (&self.psi * wx, &self.psi * wy);
        vx.iter()
            .zip(vy.iter())
            .map(|(x, y)| Vector2::new(*x, *y))
            .collect()
    }

    /// The weights whose signal is closest to `v` in the least-squares sense.
    pub fn fit(&self, v: &[[f64; 2]]) -> Result<Vec<f64>, SimError> {
        let gram = self.psi.transpose() * &self.psi;
        let chol = gram.cholesky().ok_or_else(|| {
            SimError::invalid(
                "basis",
                self.count() as f64,
                "the basis functions are not independent at this time step",
            )
        })?;
        let mut w = Vec::with_capacity(2 * self.count());
        for axis in 0..2 {
            let target = DVector::from_iterator(v.len(), v.iter().map(|p| p[axis]));
            w.extend(chol.solve(&(self.psi.transpose() * target)).iter());
        }
        Ok(w)
    }
}

/// The rollouts executed on the arm so far.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Rollouts(pub usize);

/// One rollout of feedforward `v`: the cost of each time step, |x(t_i) − x_d(t_i)|² [m²]
/// (the true error of the arm). `index` numbers its world's draws (noise, random force).
pub fn rollout<const N: usize>(
    exp: &Setup<N>,
    v: &[Vector2<f64>],
    index: usize,
    count: &mut Rollouts,
) -> Result<Vec<f64>, SimError> {
    let rec = run_trial(exp, None, v, index)?;
    count.0 += 1;
    Ok(rec
        .x
        .iter()
        .enumerate()
        .map(|(i, x)| (Vector2::from(*x) - exp.target_at(i).x).norm_squared())
        .collect())
}

/// The RMS endpoint error of per-step costs [m].
pub fn rms_of_costs(costs: &[f64]) -> f64 {
    (costs.iter().sum::<f64>() / costs.len().max(1) as f64).sqrt()
}

/// How the exploration changes from update to update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Schedule {
    /// σ ← λ σ.
    Decay(f64),
    /// σ² ← Σ_k P_k ε_k² per weight (the diagonal of the weighted covariance), low-passed
    /// with the old one (factor 0.5) and kept at least `floor` × σ0.
    Adapt { floor: f64 },
}

/// The settings both reward-based learners share.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchSettings {
    /// K, rollouts per update.
    pub rollouts_per_update: usize,
    /// h, the eliteness of the weighting.
    pub eliteness: f64,
    /// σ0, the initial exploration of every weight [N].
    pub sigma0: f64,
    pub schedule: Schedule,
    pub seed: u64,
}

impl Default for SearchSettings {
    fn default() -> Self {
        SearchSettings {
            rollouts_per_update: 10,
            eliteness: 10.0,
            sigma0: 0.5,
            schedule: Schedule::Decay(0.95),
            seed: 1,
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
}

/// exp(−h (c − min) / (max − min)) over `costs`, normalised to sum 1 (equal weights when
/// every cost is the same), written into `out` (no allocation once it has the length).
fn path_weights(costs: &[f64], h: f64, out: &mut Vec<f64>) {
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
    /// A learner starting from θ = 0 (v = 0, as ILC's first trial) with 2B weights.
    pub fn new(reward: Reward, basis: &Basis, settings: SearchSettings) -> Result<Self, SimError> {
        if settings.rollouts_per_update < 2 || settings.rollouts_per_update > 1000 {
            return Err(SimError::invalid(
                "rollouts_per_update",
                settings.rollouts_per_update as f64,
                "K must be between 2 and 1000",
            ));
        }
        for (field, v) in [
            ("sigma0", settings.sigma0),
            ("eliteness", settings.eliteness),
        ] {
            crate::sim::error::require_positive(field, v)?;
        }
        let n = 2 * basis.count();
        Ok(PolicySearch {
            reward,
            settings,
            theta: vec![0.0; n],
            sigma: vec![settings.sigma0; n],
            rng: XorShift::stream(settings.seed, 5, reward as u64),
        })
    }

    /// One update: K perturbed rollouts (counted in `count`) and the new mean and
    /// exploration.
    pub fn update<const N: usize>(
        &mut self,
        exp: &Setup<N>,
        basis: &Basis,
        count: &mut Rollouts,
    ) -> Result<(), SimError> {
        let k = self.settings.rollouts_per_update;
        let n = self.theta.len();
        let b = basis.count();
        let mut eps = Vec::with_capacity(k);
        let mut costs = Vec::with_capacity(k);
        for _ in 0..k {
            let e: Vec<f64> = self.sigma.iter().map(|s| s * self.rng.normal()).collect();
            let w: Vec<f64> = self.theta.iter().zip(&e).map(|(t, e)| t + e).collect();
            let index = 1 + count.0;
            costs.push(rollout(exp, &basis.signal(&w), index, count)?);
            eps.push(e);
        }
        let h = self.settings.eliteness;
        let mut weighted_sq = vec![0.0; n];
        match self.reward {
            Reward::PerRollout => {
                let total: Vec<f64> = costs.iter().map(|c| c.iter().sum()).collect();
                let mut p = Vec::with_capacity(k);
                path_weights(&total, h, &mut p);
                for (pk, e) in p.iter().zip(&eps) {
                    for j in 0..n {
                        self.theta[j] += pk * e[j];
                        weighted_sq[j] += pk * e[j] * e[j];
                    }
                }
            }
            Reward::PerStep => {
                let steps = costs[0].len();
                // S_k(i) = Σ_{j ≥ i} r_k(j), from the end.
                let mut to_go = costs;
                for s in &mut to_go {
                    for i in (0..steps.saturating_sub(1)).rev() {
                        s[i] += s[i + 1];
                    }
                }
                let mut num = vec![0.0; n];
                let mut den = vec![0.0; n];
                // The buffers of a time step, filled anew at each.
                let (mut sk, mut p, mut psi) = (vec![0.0; k], Vec::with_capacity(k), vec![0.0; b]);
                for i in 0..steps {
                    for (kk, s) in to_go.iter().enumerate() {
                        sk[kk] = s[i];
                    }
                    path_weights(&sk, h, &mut p);
                    // M_i ε: the perturbation projected on the basis active at t_i.
                    for (j, v) in psi.iter_mut().enumerate() {
                        *v = basis.at(i, j);
                    }
                    let norm2: f64 = psi.iter().map(|v| v * v).sum();
                    let time_weight = (steps - i) as f64;
                    for axis in 0..2 {
                        let mut delta = 0.0;
                        for (pk, e) in p.iter().zip(&eps) {
                            let dot: f64 = (0..b).map(|j| psi[j] * e[axis * b + j]).sum();
                            delta += pk * dot;
                        }
                        for j in 0..b {
                            let g = time_weight * psi[j];
                            num[axis * b + j] += g * delta * psi[j] / norm2;
                            den[axis * b + j] += g;
                        }
                    }
                    for (pk, e) in p.iter().zip(&eps) {
                        for j in 0..n {
                            weighted_sq[j] += pk * e[j] * e[j] / steps as f64;
                        }
                    }
                }
                for j in 0..n {
                    if den[j] > 0.0 {
                        self.theta[j] += num[j] / den[j];
                    }
                }
            }
        }
        match self.settings.schedule {
            Schedule::Decay(lambda) => self.sigma.iter_mut().for_each(|s| *s *= lambda),
            Schedule::Adapt { floor } => {
                let min = floor * self.settings.sigma0;
                for (s, w) in self.sigma.iter_mut().zip(&weighted_sq) {
                    *s = (0.5 * *s * *s + 0.5 * w).sqrt().max(min);
                }
            }
        }
        Ok(())
    }

    /// The mean policy's rollout (counted): its RMS endpoint error [m].
    pub fn evaluate<const N: usize>(
        &self,
        exp: &Setup<N>,
        basis: &Basis,
        count: &mut Rollouts,
    ) -> Result<f64, SimError> {
        let index = 1 + count.0;
        Ok(rms_of_costs(&rollout(
            exp,
            &basis.signal(&self.theta),
            index,
            count,
        )?))
    }
}

/// The floor of a basis: the true arm's ideal signal fitted in it and rolled out (not
/// counted: no learner executes it). Its RMS endpoint error [m].
pub fn floor<const N: usize>(
    exp: &Setup<N>,
    ideal_v: &[[f64; 2]],
    basis: &Basis,
) -> Result<f64, SimError> {
    let w = basis.fit(ideal_v)?;
    let mut uncounted = Rollouts::default();
    Ok(rms_of_costs(&rollout(
        exp,
        &basis.signal(&w),
        0,
        &mut uncounted,
    )?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::paper::ideal::ideal_signal;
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
    fn the_floor_falls_as_the_basis_grows() {
        let exp = paper();
        let id = ideal_signal(&exp).unwrap();
        let f: Vec<f64> = [10, 20, 50]
            .iter()
            .map(|&b| floor(&exp, &id.v, &Basis::new(&exp, b).unwrap()).unwrap())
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
            let mut l = PolicySearch::new(reward, &basis, SearchSettings::default()).unwrap();
            let start = l.evaluate(&exp, &basis, &mut count).unwrap();
            for _ in 0..8 {
                l.update(&exp, &basis, &mut count).unwrap();
            }
            let end = l.evaluate(&exp, &basis, &mut count).unwrap();
            assert_eq!(count.0, 2 + 8 * 10);
            assert!(end < 0.7 * start, "{reward:?}: {start} → {end}");
        }
    }
}
