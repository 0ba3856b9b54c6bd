//! An arm from a file as the arena of the reward learners (`paper::reward`): the basis
//! over time on each axis e_k of the task space (2 for a planar arm, 3 in space),
//! v(t_i) = v_0 + Σ_k e_k Σ_b w_{k,b} ψ_b(t_i), each rollout one trial of eq. (45)
//! ([`run_trial`]) whose per-step cost is |P (x̃ − x_d)|², the sensors' error as the
//! planar arm's rollouts see it, and whose score is the trial's true RMS ‖Δx‖.

use std::sync::Arc;

use nalgebra::Vector3;

use super::eval::Eval;
use super::ideal::ChainIdeal;
use super::trial::{ChainWorld, run_trial};
use crate::sim::error::SimError;
use crate::sim::paper::reward::{Arena, Basis, Rollout};
use crate::sim::task::chain::ChainSetup;

/// A chain setup, the basis and the first trial's feedforward v_0.
pub struct ChainArena {
    pub setup: Arc<ChainSetup>,
    pub basis: Arc<Basis>,
    /// v_0 [N], the feedforward at θ = 0 (ILC's first trial's).
    pub v0: Vector3<f64>,
}

impl ChainArena {
    /// The arena of `setup` and `basis` (sampled at its t_i), v_0 the setup's.
    pub fn new(setup: Arc<ChainSetup>, basis: Arc<Basis>) -> Self {
        let v0 = Eval::new(&setup).initial_feedforward();
        ChainArena { setup, basis, v0 }
    }

    /// The basis of `count` functions at the setup's samples t_i = i dt, i = 0..=steps.
    pub fn basis_of(setup: &ChainSetup, count: usize) -> Result<Basis, SimError> {
        Basis::over(setup.steps + 1, setup.duration(), count)
    }

    /// v(t_i) of the weights `w`.
    pub fn signal(&self, w: &[f64]) -> Vec<Vector3<f64>> {
        let dims = self.dims();
        let c = self.basis.coordinates(w, dims);
        let axes = &self.setup.space.axes;
        (0..self.basis.samples())
            .map(|i| {
                let mut v = self.v0;
                for (k, ck) in c.iter().enumerate() {
                    v += axes.column(k) * ck[i];
                }
                v
            })
            .collect()
    }

    /// The weights closest to the ideal signal v_d in the least-squares sense, axis by
    /// axis of the task space (the basis fit's).
    pub fn fit(&self, ideal: &ChainIdeal) -> Result<Vec<f64>, SimError> {
        let axes = &self.setup.space.axes;
        self.basis
            .fit_coordinates(self.dims(), ideal.v.len(), |k, i| {
                axes.column(k).dot(&(ideal.v[i] - self.v0))
            })
    }
}

impl Arena for ChainArena {
    fn basis(&self) -> &Basis {
        &self.basis
    }

    fn dims(&self) -> usize {
        self.setup.space.dims
    }

    fn rollout(&self, w: &[f64], index: usize) -> Result<Rollout, SimError> {
        let setup = &*self.setup;
        let rec = run_trial(setup, None, &self.signal(w), index)?;
        let noise = ChainWorld::draw(setup, index)
            .map(|w| w.noise_x)
            .unwrap_or_default();
        let p = setup.space.projector();
        let costs = rec
            .x
            .iter()
            .enumerate()
            .map(|(i, x)| {
                let n = noise.get(i).copied().unwrap_or_else(Vector3::zeros);
                (p * (Vector3::from(*x) + n - setup.target[2 * i].x)).norm_squared()
            })
            .collect();
        Ok(Rollout {
            costs,
            rms: rec.metrics.rms_pos_err,
            x: Vec::new(),
        })
    }

    fn errors(&self, w: &[f64], index: usize) -> Result<Vec<f64>, SimError> {
        let setup = &*self.setup;
        let rec = run_trial(setup, None, &self.signal(w), index)?;
        let axes = &setup.space.axes;
        let dims = self.dims();
        Ok(rec
            .x
            .iter()
            .enumerate()
            .flat_map(|(i, x)| {
                let e = Vector3::from(*x) - setup.target[2 * i].x;
                (0..dims).map(move |k| axes.column(k).dot(&e))
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::paper::chain::ideal::ideal_signal;
    use crate::sim::task::chain::presets;

    #[test]
    fn the_signal_of_the_fitted_ideal_is_its_projection_and_a_rollout_is_a_trial() {
        let setup = Arc::new(ChainSetup::new(&presets::builtin("arm-planar3").unwrap()).unwrap());
        let basis = Arc::new(ChainArena::basis_of(&setup, 12).unwrap());
        let arena = ChainArena::new(setup.clone(), basis.clone());
        assert_eq!(arena.dims(), setup.space.dims);
        // θ = 0 is v_0 at every sample.
        let zero = vec![0.0; arena.dims() * basis.count()];
        assert!(arena.signal(&zero).iter().all(|v| *v == arena.v0));
        // The residual of the fit is orthogonal to every basis function on every axis.
        let id = ideal_signal(&setup).unwrap();
        let w = arena.fit(&id).unwrap();
        let v = arena.signal(&w);
        for k in 0..arena.dims() {
            let e = setup.space.axes.column(k);
            for b in 0..basis.count() {
                let dot: f64 = (0..v.len())
                    .map(|i| basis.at(i, b) * e.dot(&(id.v[i] - v[i])))
                    .sum();
                assert!(dot.abs() < 1e-8, "axis {k}, ψ_{b}: {dot}");
            }
        }
        // A rollout is the trial of that signal; its costs give its error.
        let r = arena.rollout(&w, 3).unwrap();
        let rec = run_trial(&setup, None, &v, 3).unwrap();
        assert_eq!(r.rms, rec.metrics.rms_pos_err);
        let rms = crate::sim::paper::reward::rms_of_costs(&r.costs);
        assert!((rms - r.rms).abs() <= 1e-12 * r.rms, "{rms} {}", r.rms);
        // Its errors on the task's axes are the costs' components.
        let e = arena.errors(&w, 3).unwrap();
        assert_eq!(e.len(), arena.dims() * r.costs.len());
        for (c, e) in r.costs.iter().zip(e.chunks(arena.dims())) {
            let sq: f64 = e.iter().map(|v| v * v).sum();
            assert!((sq - c).abs() <= 1e-12 * c.max(1e-12), "{sq} {c}");
        }
    }
}
