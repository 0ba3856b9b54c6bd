//! The basis optimum: the weights of the reward learners' basis that minimise the true
//! closed-loop RMS endpoint error, found by Levenberg–Marquardt on rollouts (Nocedal &
//! Wright, "Numerical Optimization", 2nd ed., §10.3): from the basis fit (v_d fitted in
//! force), each iteration a Jacobian of the endpoint errors by central differences
//! (2n rollouts for n weights) and damped Gauss–Newton steps (one rollout each) until the
//! error stops falling. What no learner of the basis can beat near it (a local optimum of
//! the same rollouts, the same world, the same cost), where the fit of v_d is only an
//! error the basis can reach.
//!
//! It runs a slice at a time ([`Optimum::step`]: natively a whole Jacobian on all cores,
//! in the browser [`COLUMNS_PER_SLICE`] of its columns), so that the comparison's run
//! stays time-sliced. Its rollouts are not counted: no learner executes them.

use nalgebra::{DMatrix, DVector};

use crate::sim::error::SimError;
use crate::sim::paper::reward::{Arena, Rollout};
use crate::sim::tools::parallel;

/// The columns of the Jacobian a slice computes in the browser (two rollouts each).
pub const COLUMNS_PER_SLICE: usize = 4;
/// Most Gauss–Newton iterations (each a Jacobian).
pub const MAX_ITERATIONS: usize = 12;
/// The iterations stop when one lowers the RMS error by less than this fraction.
pub const TOLERANCE: f64 = 1e-4;
/// The finite-difference step of a weight [N].
const STEP: f64 = 1e-3;
/// Most damped steps tried from one Jacobian.
const MAX_TRIES: usize = 8;

/// The world's draws of every rollout of the optimum (as the basis fit's).
const INDEX: usize = 0;

/// Where the search is.
enum Phase {
    /// The Jacobian, column by column.
    Jacobian {
        columns: Vec<Vec<f64>>,
    },
    Done,
}

/// The search for the basis optimum, a slice at a time.
pub struct Optimum {
    arena: Box<dyn Arena + Send>,
    /// The weights so far, their errors and RMS error.
    w: Vec<f64>,
    r: Vec<f64>,
    rms: f64,
    /// The RMS error of the start (the basis fit).
    start: f64,
    /// λ, the damping of Levenberg–Marquardt (relative to diag JᵀJ).
    damping: f64,
    iterations: usize,
    /// Rollouts executed (not counted against any learner).
    rollouts: usize,
    phase: Phase,
}

/// The RMS of errors over `samples` samples (the sum of squares over the samples).
fn rms(r: &[f64], samples: usize) -> f64 {
    (r.iter().map(|v| v * v).sum::<f64>() / samples.max(1) as f64).sqrt()
}

impl Optimum {
    /// The search from the weights `w0` (the basis fit) in `arena`.
    pub fn new(arena: Box<dyn Arena + Send>, w0: Vec<f64>) -> Result<Self, SimError> {
        let r = arena.errors(&w0, INDEX)?;
        let samples = arena.basis().samples();
        let e = rms(&r, samples);
        Ok(Optimum {
            arena,
            w: w0,
            r,
            rms: e,
            start: e,
            damping: 1e-3,
            iterations: 0,
            rollouts: 1,
            phase: Phase::Jacobian {
                columns: Vec::new(),
            },
        })
    }

    pub fn is_done(&self) -> bool {
        matches!(self.phase, Phase::Done)
    }

    /// The RMS error of the weights so far [m] (the optimum's once done).
    pub fn rms(&self) -> f64 {
        self.rms
    }

    /// The RMS error of the start, the basis fit [m].
    pub fn start_rms(&self) -> f64 {
        self.start
    }

    /// The weights so far.
    pub fn weights(&self) -> &[f64] {
        &self.w
    }

    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// Rollouts executed so far.
    pub fn rollouts(&self) -> usize {
        self.rollouts
    }

    /// The rollout of the weights so far (its path for the canvas).
    pub fn rollout(&self) -> Result<Rollout, SimError> {
        self.arena.rollout(&self.w, INDEX)
    }

    /// How far the search is, in [0, 1] (by iterations, the most it may take).
    pub fn progress(&self) -> f64 {
        if self.is_done() {
            1.0
        } else {
            self.iterations as f64 / MAX_ITERATIONS as f64
        }
    }

    /// One slice: columns of the Jacobian, and once it is whole the damped steps from it.
    pub fn step(&mut self) -> Result<(), SimError> {
        let n = self.w.len();
        let Phase::Jacobian { columns } = &mut self.phase else {
            return Ok(());
        };
        let at_once = if parallel::ON_ALL_CORES {
            n
        } else {
            COLUMNS_PER_SLICE
        };
        let first = columns.len();
        let todo: Vec<usize> = (first..n.min(first + at_once)).collect();
        let arena = &self.arena;
        let w = &self.w;
        let jobs: Vec<(usize, f64)> = todo.iter().flat_map(|&j| [(j, STEP), (j, -STEP)]).collect();
        let runs = parallel::map(&jobs, |&(j, h)| {
            let mut x = w.clone();
            x[j] += h;
            arena.errors(&x, INDEX)
        });
        self.rollouts += runs.len();
        let runs = runs.into_iter().collect::<Result<Vec<_>, _>>()?;
        for pair in runs.chunks(2) {
            let col = pair[0]
                .iter()
                .zip(&pair[1])
                .map(|(p, m)| (p - m) / (2.0 * STEP))
                .collect();
            columns.push(col);
        }
        if columns.len() == n {
            let columns = std::mem::take(columns);
            self.improve(&columns)?;
        }
        Ok(())
    }

    /// Damped Gauss–Newton steps from the Jacobian's `columns` until one lowers the
    /// error; then the next iteration, or done.
    fn improve(&mut self, columns: &[Vec<f64>]) -> Result<(), SimError> {
        let n = self.w.len();
        let samples = self.arena.basis().samples();
        let j = DMatrix::from_fn(self.r.len(), n, |i, c| columns[c][i]);
        let jt = j.transpose();
        let a = &jt * &j;
        let g = &jt * DVector::from_column_slice(&self.r);
        let before = self.rms;
        let mut accepted = false;
        for _ in 0..MAX_TRIES {
            let mut damped = a.clone();
            for i in 0..n {
                damped[(i, i)] += self.damping * a[(i, i)].max(f64::MIN_POSITIVE);
            }
            let Some(chol) = damped.cholesky() else {
                self.damping *= 10.0;
                continue;
            };
            let delta = chol.solve(&(-&g));
            let w: Vec<f64> = self
                .w
                .iter()
                .zip(delta.iter())
                .map(|(a, d)| a + d)
                .collect();
            let r = self.arena.errors(&w, INDEX)?;
            self.rollouts += 1;
            let e = rms(&r, samples);
            if e < self.rms {
                (self.w, self.r, self.rms) = (w, r, e);
                self.damping = (self.damping / 3.0).max(1e-12);
                accepted = true;
                break;
            }
            self.damping *= 4.0;
        }
        self.iterations += 1;
        let converged = !accepted || before - self.rms < TOLERANCE * before;
        self.phase = if converged || self.iterations >= MAX_ITERATIONS {
            Phase::Done
        } else {
            Phase::Jacobian {
                columns: Vec::new(),
            }
        };
        Ok(())
    }

    /// The whole search at once.
    pub fn run(mut self) -> Result<Self, SimError> {
        while !self.is_done() {
            self.step()?;
        }
        Ok(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::paper::compare::arms::{PlanarSubject, Subject};
    use crate::sim::task::presets;
    use crate::sim::tools::random::XorShift;
    use std::sync::Arc;

    /// ~1 s in a debug build: two Jacobians of 16 weights and 20 random rollouts.
    #[test]
    fn the_optimum_is_below_the_fit_and_no_random_perturbation_beats_it() {
        // The paper's arm and task, B = 8 (16 weights).
        let arm = PlanarSubject::new(&presets::paper()).unwrap();
        let basis = Arc::new(arm.basis(8).unwrap());
        let (w0, fit) = arm.basis_fit(&basis).unwrap().unwrap();
        let fit = fit.rms;
        let arena = arm.arena(0, basis.clone()).unwrap();
        let o = Optimum::new(arm.arena(0, basis).unwrap(), w0)
            .unwrap()
            .run()
            .unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b;
        // The errors' RMS is the rollout's (to rounding).
        assert!(close(o.start_rms(), fit), "{} {fit}", o.start_rms());
        assert!(o.rms() < fit, "optimum {} fit {fit}", o.rms());
        eprintln!(
            "B = 8: fit {fit}, optimum {} after {} iterations, {} rollouts",
            o.rms(),
            o.iterations(),
            o.rollouts()
        );
        // Its rollout is the error it reports.
        assert!(close(arena.rollout(o.weights(), 0).unwrap().rms, o.rms()));
        // Local optimality: random perturbations of its weights, small and large, never
        // lower the error.
        let mut rng = XorShift::new(11);
        for k in 0..20 {
            let scale = [1e-3, 1e-2, 1e-1][k % 3];
            let w: Vec<f64> = o
                .weights()
                .iter()
                .map(|v| v + scale * rng.normal())
                .collect();
            let e = arena.rollout(&w, 0).unwrap().rms;
            assert!(e >= o.rms(), "draw {k} (σ {scale} N): {e} < {}", o.rms());
        }
    }
}
