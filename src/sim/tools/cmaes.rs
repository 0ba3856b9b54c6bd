//! CMA-ES, the covariance matrix adaptation evolution strategy, as in Hansen, "The CMA
//! Evolution Strategy: A Tutorial" (arXiv:1604.00772, 2016/2023), Table 1 and Fig. 6:
//! full covariance, rank-one and rank-μ updates with the default positive and (active)
//! negative recombination weights, cumulative step-size adaptation (CSA), λ = 4 + ⌊3 ln n⌋
//! and μ = ⌊λ/2⌋. An ask/tell interface ([`Cmaes::ask`], [`Cmaes::tell`]) so that the
//! caller runs the evaluations (the comparison's rollouts, in parallel) and
//! [`minimize`] for a function. Seeded with the project's xorshift, deterministic on every
//! platform; checked against `pycma` (the tutorial's reference implementation) on the
//! sphere, the ellipsoid and Rosenbrock's function (python/tests/test_cmaes.py).
//!
//! Written here rather than taken from a crate: the comparison needs ask/tell with its own
//! seeded stream, nalgebra's symmetric eigendecomposition is all it needs, and the test
//! holds it to pycma's behaviour.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::random::XorShift;
use crate::sim::error::SimError;

/// Fewest and most coordinates.
pub const MAX_DIMENSION: usize = 2000;

/// The strategy's constants of the tutorial's Table 1 for n coordinates and λ candidates.
#[derive(Debug, Clone)]
struct Constants {
    lambda: usize,
    mu: usize,
    /// w_1 … w_λ: positive for the μ best (summing to 1), negative for the rest.
    weights: Vec<f64>,
    mueff: f64,
    cc: f64,
    cs: f64,
    c1: f64,
    cmu: f64,
    damps: f64,
    /// E‖N(0, I)‖.
    chi_n: f64,
}

impl Constants {
    fn new(n: usize, lambda: usize) -> Self {
        let nf = n as f64;
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=lambda)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln())
            .collect();
        let pos: f64 = raw[..mu].iter().sum();
        let pos2: f64 = raw[..mu].iter().map(|w| w * w).sum();
        let mueff = pos * pos / pos2;
        let neg: f64 = raw[mu..].iter().map(|w| w.abs()).sum();
        let neg2: f64 = raw[mu..].iter().map(|w| w * w).sum();
        let mueff_neg = if neg2 > 0.0 { neg * neg / neg2 } else { 0.0 };
        let cc = (4.0 + mueff / nf) / (nf + 4.0 + 2.0 * mueff / nf);
        let cs = (mueff + 2.0) / (nf + mueff + 5.0);
        let alpha_cov = 2.0;
        let c1 = alpha_cov / ((nf + 1.3).powi(2) + mueff);
        let cmu = (1.0 - c1).min(
            alpha_cov * (mueff - 2.0 + 1.0 / mueff)
                / ((nf + 2.0).powi(2) + alpha_cov * mueff / 2.0),
        );
        let damps = 1.0 + 2.0 * (((mueff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + cs;
        // The negative weights' scale: the smallest of the tutorial's three bounds.
        let alpha_mu = 1.0 + c1 / cmu;
        let alpha_mueff = 1.0 + 2.0 * mueff_neg / (mueff + 2.0);
        let alpha_posdef = (1.0 - c1 - cmu) / (nf * cmu);
        let scale_neg = alpha_mu.min(alpha_mueff).min(alpha_posdef);
        let weights = raw
            .iter()
            .map(|&w| {
                if w >= 0.0 {
                    w / pos
                } else if neg > 0.0 {
                    scale_neg * w / neg
                } else {
                    0.0
                }
            })
            .collect();
        Constants {
            lambda,
            mu,
            weights,
            mueff,
            cc,
            cs,
            c1,
            cmu,
            damps,
            chi_n: nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf)),
        }
    }
}

/// The state of one run of CMA-ES.
#[derive(Debug, Clone)]
pub struct Cmaes {
    k: Constants,
    /// m, the mean.
    mean: DVector<f64>,
    sigma: f64,
    c: DMatrix<f64>,
    /// B and D of C = B D² Bᵀ.
    b: DMatrix<f64>,
    d: DVector<f64>,
    pc: DVector<f64>,
    ps: DVector<f64>,
    /// The generation, g.
    generation: usize,
    /// The generation of the last eigendecomposition.
    eigen_at: usize,
    rng: XorShift,
    /// The z of the last ask, x = m + σ B D z.
    asked: Vec<DVector<f64>>,
}

impl Cmaes {
    /// A run from `x0` with step size `sigma0` and the default population, its samples
    /// drawn from `seed`.
    pub fn new(x0: &[f64], sigma0: f64, seed: u64) -> Result<Self, SimError> {
        let n = x0.len();
        Self::with_population(
            x0,
            sigma0,
            seed,
            4 + (3.0 * (n.max(1) as f64).ln()) as usize,
        )
    }

    /// A run with `lambda` candidates a generation (at least 4).
    pub fn with_population(
        x0: &[f64],
        sigma0: f64,
        seed: u64,
        lambda: usize,
    ) -> Result<Self, SimError> {
        let n = x0.len();
        if !(1..=MAX_DIMENSION).contains(&n) {
            return Err(SimError::invalid(
                "x0",
                n as f64,
                format!("CMA-ES needs between 1 and {MAX_DIMENSION} coordinates"),
            ));
        }
        crate::sim::error::require_positive("sigma0 (--sigma0)", sigma0)?;
        if lambda < 4 {
            return Err(SimError::invalid(
                "population",
                lambda as f64,
                "CMA-ES needs at least 4 candidates a generation",
            ));
        }
        if x0.iter().any(|v| !v.is_finite()) {
            return Err(SimError::invalid(
                "x0",
                f64::NAN,
                "every coordinate of the start must be finite",
            ));
        }
        Ok(Cmaes {
            k: Constants::new(n, lambda),
            mean: DVector::from_column_slice(x0),
            sigma: sigma0,
            c: DMatrix::identity(n, n),
            b: DMatrix::identity(n, n),
            d: DVector::from_element(n, 1.0),
            pc: DVector::zeros(n),
            ps: DVector::zeros(n),
            generation: 0,
            eigen_at: 0,
            rng: XorShift::stream(seed, 7, 0),
            asked: Vec::new(),
        })
    }

    /// λ, the candidates of a generation.
    pub fn population(&self) -> usize {
        self.k.lambda
    }

    /// μ, the candidates recombined into the mean.
    pub fn parents(&self) -> usize {
        self.k.mu
    }

    /// The current mean m.
    pub fn mean(&self) -> &[f64] {
        self.mean.as_slice()
    }

    /// The current step size σ.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// Generations told so far.
    pub fn generation(&self) -> usize {
        self.generation
    }

    /// The condition number of C (the square of D's largest over smallest).
    pub fn condition(&self) -> f64 {
        let (lo, hi) = self
            .d
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(*v), b.max(*v)));
        (hi / lo).powi(2)
    }

    /// The λ candidates of the next generation, x_k = m + σ B D z_k, z_k ~ N(0, I).
    pub fn ask(&mut self) -> Vec<Vec<f64>> {
        let n = self.mean.len();
        self.asked = (0..self.k.lambda)
            .map(|_| DVector::from_fn(n, |_, _| self.rng.normal()))
            .collect();
        self.asked
            .iter()
            .map(|z| {
                let y = &self.b * z.component_mul(&self.d);
                (&self.mean + self.sigma * y).as_slice().to_vec()
            })
            .collect()
    }

    /// The generation's update from the values `f[k]` of the candidates of the last
    /// [`Self::ask`], in its order (the tutorial's Fig. 6). A value that is not a number
    /// ranks last.
    pub fn tell(&mut self, f: &[f64]) -> Result<(), SimError> {
        let k = &self.k;
        if f.len() != self.asked.len() || self.asked.is_empty() {
            return Err(SimError::invalid(
                "tell",
                f.len() as f64,
                format!(
                    "CMA-ES was told {} values for {} candidates",
                    f.len(),
                    self.asked.len()
                ),
            ));
        }
        let n = self.mean.len();
        let nf = n as f64;
        let mut order: Vec<usize> = (0..f.len()).collect();
        let key = |v: f64| if v.is_nan() { f64::INFINITY } else { v };
        order.sort_by(|a, b| key(f[*a]).total_cmp(&key(f[*b])));
        // y_k = B D z_k, and C^(−1/2) y_k = B z_k.
        let bd = &self.b * DMatrix::from_diagonal(&self.d);
        let ys: Vec<DVector<f64>> = order.iter().map(|&i| &bd * &self.asked[i]).collect();
        let zs: Vec<DVector<f64>> = order.iter().map(|&i| &self.b * &self.asked[i]).collect();
        let mut yw = DVector::zeros(n);
        let mut zw = DVector::zeros(n);
        for i in 0..k.mu {
            yw += k.weights[i] * &ys[i];
            zw += k.weights[i] * &zs[i];
        }
        self.mean += self.sigma * &yw;
        self.ps = (1.0 - k.cs) * &self.ps + (k.cs * (2.0 - k.cs) * k.mueff).sqrt() * &zw;
        let g = self.generation + 1;
        let ps_norm = self.ps.norm();
        let hsig = ps_norm / (1.0 - (1.0 - k.cs).powi(2 * g as i32)).sqrt() / k.chi_n
            < 1.4 + 2.0 / (nf + 1.0);
        let h = if hsig { 1.0 } else { 0.0 };
        self.pc = (1.0 - k.cc) * &self.pc + h * (k.cc * (2.0 - k.cc) * k.mueff).sqrt() * &yw;
        let delta = (1.0 - h) * k.cc * (2.0 - k.cc);
        let wsum: f64 = k.weights.iter().sum();
        let mut c = (1.0 + k.c1 * delta - k.c1 - k.cmu * wsum) * &self.c;
        c.ger(k.c1, &self.pc, &self.pc, 1.0);
        for (i, (y, z)) in ys.iter().zip(&zs).enumerate() {
            let w = k.weights[i];
            // The negative weights scaled by n / ‖C^(−1/2) y‖² (the tutorial's w°).
            let w = if w >= 0.0 {
                w
            } else {
                w * nf / z.norm_squared().max(f64::MIN_POSITIVE)
            };
            c.ger(k.cmu * w, y, y, 1.0);
        }
        self.c = c;
        self.sigma *= ((k.cs / k.damps) * (ps_norm / k.chi_n - 1.0))
            .min(1.0)
            .exp();
        self.generation = g;
        self.asked.clear();
        // B and D anew once C has moved enough (every about 1/(10 n (c1 + cμ)) generations).
        if (g - self.eigen_at) as f64 > 1.0 / ((k.c1 + k.cmu) * nf * 10.0) {
            self.decompose();
        }
        Ok(())
    }

    /// C = B D² Bᵀ (C symmetrised first; eigenvalues kept positive).
    fn decompose(&mut self) {
        self.eigen_at = self.generation;
        let sym = 0.5 * (&self.c + self.c.transpose());
        let e = SymmetricEigen::new(sym.clone());
        self.c = sym;
        self.b = e.eigenvectors;
        self.d = e.eigenvalues.map(|v| v.max(1e-300).sqrt());
    }
}

/// What [`minimize`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct Minimum {
    /// The best point evaluated and its value.
    pub x: Vec<f64>,
    pub f: f64,
    /// Evaluations of f, up to the one that reached the target (when one was reached).
    pub evaluations: usize,
    pub generations: usize,
    /// f reached `target`.
    pub reached: bool,
    /// The last mean and step size.
    pub mean: Vec<f64>,
    pub sigma: f64,
}

/// Minimises `f` from `x0` with step size `sigma0` (default population, seeded): until
/// a value at or below `target` or `max_evals` evaluations. `f` may stop the run by an
/// error, which is returned.
pub fn minimize<E>(
    mut f: impl FnMut(&[f64]) -> Result<f64, E>,
    x0: &[f64],
    sigma0: f64,
    seed: u64,
    target: f64,
    max_evals: usize,
) -> Result<Result<Minimum, E>, SimError> {
    let mut es = Cmaes::new(x0, sigma0, seed)?;
    let mut best = (x0.to_vec(), f64::INFINITY);
    let mut evaluations = 0;
    while evaluations < max_evals {
        let xs = es.ask();
        let mut values = Vec::with_capacity(xs.len());
        for x in &xs {
            let v = match f(x) {
                Ok(v) => v,
                Err(e) => return Ok(Err(e)),
            };
            evaluations += 1;
            if v < best.1 {
                best = (x.clone(), v);
            }
            values.push(v);
            if v <= target || evaluations >= max_evals {
                break;
            }
        }
        if best.1 <= target || values.len() < xs.len() {
            break;
        }
        es.tell(&values)?;
    }
    Ok(Ok(Minimum {
        reached: best.1 <= target,
        x: best.0,
        f: best.1,
        evaluations,
        generations: es.generation(),
        mean: es.mean().to_vec(),
        sigma: es.sigma(),
    }))
}

/// The test functions of the tutorial's comparisons, by name: `sphere` Σ x², `ellipsoid`
/// Σ 10^(6 (i−1)/(n−1)) x_i², `rosenbrock` Σ 100 (x_i² − x_{i+1})² + (x_i − 1)².
pub fn test_function(name: &str) -> Option<fn(&[f64]) -> f64> {
    fn sphere(x: &[f64]) -> f64 {
        x.iter().map(|v| v * v).sum()
    }
    fn ellipsoid(x: &[f64]) -> f64 {
        let n = x.len();
        x.iter()
            .enumerate()
            .map(|(i, v)| {
                let e = if n > 1 {
                    6.0 * i as f64 / (n - 1) as f64
                } else {
                    0.0
                };
                10f64.powf(e) * v * v
            })
            .sum()
    }
    fn rosenbrock(x: &[f64]) -> f64 {
        x.windows(2)
            .map(|w| 100.0 * (w[0] * w[0] - w[1]).powi(2) + (w[0] - 1.0).powi(2))
            .sum()
    }
    match name {
        "sphere" => Some(sphere),
        "ellipsoid" => Some(ellipsoid),
        "rosenbrock" => Some(rosenbrock),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_weights_are_the_tutorial_s() {
        let k = Constants::new(10, 10);
        assert_eq!((k.lambda, k.mu), (10, 5));
        let pos: f64 = k.weights[..5].iter().sum();
        assert!((pos - 1.0).abs() < 1e-12);
        assert!(k.weights[..5].windows(2).all(|w| w[0] > w[1]));
        assert!(k.weights[5..].iter().all(|w| *w <= 0.0));
        // μ_eff of log weights lies between 1 and μ; the learning rates sum below 1.
        assert!(k.mueff > 1.0 && k.mueff < 5.0);
        assert!(k.c1 + k.cmu < 1.0 && k.cs < 1.0 && k.cc < 1.0 && k.damps >= 1.0);
        assert_eq!(Cmaes::new(&[0.0; 40], 1.0, 1).unwrap().population(), 15);
    }

    #[test]
    fn it_minimises_the_sphere_and_rosenbrock_and_is_deterministic_for_a_seed() {
        let sphere = test_function("sphere").unwrap();
        let m = minimize(|x| Ok::<_, ()>(sphere(x)), &[1.0; 8], 0.5, 3, 1e-10, 20_000)
            .unwrap()
            .unwrap();
        assert!(m.reached, "{m:?}");
        let again = minimize(|x| Ok::<_, ()>(sphere(x)), &[1.0; 8], 0.5, 3, 1e-10, 20_000)
            .unwrap()
            .unwrap();
        assert_eq!(m, again);
        let rosen = test_function("rosenbrock").unwrap();
        let r = minimize(|x| Ok::<_, ()>(rosen(x)), &[0.0; 5], 0.5, 1, 1e-8, 50_000)
            .unwrap()
            .unwrap();
        assert!(r.reached, "{r:?}");
        assert!(r.x.iter().all(|v| (v - 1.0).abs() < 1e-3), "{:?}", r.x);
    }

    #[test]
    fn it_learns_the_scaling_of_an_ellipsoid() {
        let elli = test_function("ellipsoid").unwrap();
        let m = minimize(|x| Ok::<_, ()>(elli(x)), &[1.0; 6], 1.0, 2, 1e-10, 30_000)
            .unwrap()
            .unwrap();
        assert!(m.reached, "{m:?}");
    }

    #[test]
    fn a_mistake_is_refused_by_name() {
        assert!(Cmaes::new(&[], 1.0, 1).is_err());
        let e = Cmaes::new(&[0.0; 3], -1.0, 1).unwrap_err().to_string();
        assert!(e.contains("sigma0"), "{e}");
        let mut es = Cmaes::new(&[0.0; 3], 1.0, 1).unwrap();
        let _ = es.ask();
        assert!(es.tell(&[1.0]).is_err());
    }
}
