//! Variability, Section 8: small changes of the initial posture change the joint motion
//! but not the endpoint path.
//!
//! The paper argues that the ideal joint motion q_d(t) is unique for a given q⁰ and curve
//! x_d(t), but that a slightly different start q⁰ + δq gives the same endpoint orbit with
//! a different q_d(t) and v_d(t): "the main part of variability in joint space is caused
//! by small fluctuations of choice of an initial posture trial by trial". We perturb q⁰
//! in a seeded set of cases, learn each case with the preset's settings (eq. (41), k
//! trials) and compare the spread across cases of the joint trajectories with the spread
//! of the endpoint paths, for trial k and for the ideal solutions q_d of Section 4.
//!
//! Two kinds of perturbation ([`PerturbMode`]):
//! * `Dq` — q⁰ + δq with ‖δq‖ = spread in a seeded random direction. The curve is
//!   anchored to the arm (`anchor = "arm"`), so each case writes the same α, translated
//!   to its own start point: compare the *shapes*, x(t) − x(0), with the joint motions
//!   q(t) − q(0).
//! * `Null` — a move of size `spread` along ker J(q⁰) (a seeded direction in the null
//!   space), projected back onto N_P = {q | x(q) = x(q⁰)} (eq. (17)) by Newton steps:
//!   every case starts at the same endpoint and writes the same curve.
//!
//! Spreads are RMS over time of the across-case standard deviation (sample, C − 1): for
//! joints σ_q(t) = √(Σ_i var_c q_i(t)) [rad], for the endpoint σ_x(t) = √(Σ var_c x(t)) [m].
//! To put them in one unit, the joint spread is also mapped to the endpoint by the
//! largest gain of the arm, σ_max(J(q̄(t))) σ_q(t) [m]: the endpoint spread the joint
//! spread *could* produce. The ratio of the two is 0 when all joint variability lies in
//! ker J (the uncontrolled manifold) and about 1 when none does; the same split is given
//! per degree of freedom (UCM analysis): the across-case variance of q − q̄ along ker J(q̄)
//! per null dimension, and across it per task dimension.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::arm::Arm;
use super::error::{SimError, require_finite};
use super::experiment::{Anchor, Settings};
use super::geodesic::{null_basis, null_projector, project_to_fibre};
use super::ilc::{Session, check_trial_count};
use super::reach::posture_from_deg;

/// Default number of cases.
pub const DEFAULT_CASES: usize = 8;
/// Most cases accepted.
pub const MAX_CASES: usize = 256;
/// Default size of the perturbation [deg].
pub const DEFAULT_SPREAD_DEG: f64 = 3.0;
/// Largest perturbation accepted [deg].
pub const MAX_SPREAD_DEG: f64 = 30.0;
/// Default seed.
pub const DEFAULT_SEED: u64 = 2010;

/// How the initial posture is perturbed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum PerturbMode {
    /// q⁰ + δq, ‖δq‖ = spread, random direction; the curve follows the endpoint.
    #[default]
    Dq,
    /// A move along N_P (same endpoint), of size spread, random direction in ker J.
    Null,
}

/// Settings of a variability experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariabilitySettings {
    /// Number of perturbed cases C (2 ..= 256).
    pub cases: usize,
    pub seed: u64,
    /// Size of each perturbation [deg] (0 < spread ≤ 30).
    pub spread_deg: f64,
    pub mode: PerturbMode,
    /// The trial k whose motions are compared (1 ..= 10 000).
    pub trials: usize,
}

impl Default for VariabilitySettings {
    fn default() -> Self {
        VariabilitySettings {
            cases: DEFAULT_CASES,
            seed: DEFAULT_SEED,
            spread_deg: DEFAULT_SPREAD_DEG,
            mode: PerturbMode::Dq,
            trials: 10,
        }
    }
}

/// xorshift64* (Vigna): a tiny deterministic generator, no extra crate.
#[derive(Debug, Clone)]
pub struct XorShift(u64);

impl XorShift {
    /// A generator from a seed (0 is replaced by a fixed odd constant: the state must not be 0).
    pub fn new(seed: u64) -> Self {
        XorShift(if seed == 0 {
            0x9E37_79B9_7F4A_7C15
        } else {
            seed
        })
    }

    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform(); // (0, 1]
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// A random unit vector in R^n (uniform on the sphere).
    pub fn unit_vector<const N: usize>(&mut self) -> SVector<f64, N> {
        // A draw of norm ≈ 0 has probability ≈ 0; the bound keeps the loop finite anyway.
        for _ in 0..64 {
            let v = SVector::<f64, N>::from_fn(|_, _| self.normal());
            let n = v.norm();
            if n > 1e-12 {
                return v / n;
            }
        }
        SVector::<f64, N>::from_fn(|i, _| if i == 0 { 1.0 } else { 0.0 })
    }
}

fn validate(s: &VariabilitySettings) -> Result<(), SimError> {
    if !(2..=MAX_CASES).contains(&s.cases) {
        return Err(SimError::invalid(
            "variability.cases",
            s.cases as f64,
            "must be between 2 and 256",
        ));
    }
    let spread = require_finite("variability.spread_deg", s.spread_deg)?;
    if !(spread > 0.0 && spread <= MAX_SPREAD_DEG) {
        return Err(SimError::invalid(
            "variability.spread_deg",
            spread,
            "must be greater than 0 and at most 30 degrees",
        ));
    }
    check_trial_count(s.trials).map_err(|_| {
        SimError::invalid(
            "variability.trials",
            s.trials as f64,
            "must be between 1 and 10 000",
        )
    })?;
    Ok(())
}

/// The seeded initial postures of the cases.
pub fn perturbed_postures<const N: usize>(
    arm: &Arm<N>,
    q0: &SVector<f64, N>,
    s: &VariabilitySettings,
) -> Result<Vec<SVector<f64, N>>, SimError> {
    validate(s)?;
    let spread = s.spread_deg.to_radians();
    let mut rng = XorShift::new(s.seed);
    let x0 = arm.endpoint(q0);
    let w = null_basis(arm, q0)?;
    (0..s.cases)
        .map(|_| match s.mode {
            PerturbMode::Dq => Ok(q0 + rng.unit_vector::<N>() * spread),
            PerturbMode::Null => {
                let mut dir = SVector::<f64, N>::zeros();
                for wi in &w {
                    dir += wi * rng.normal();
                }
                let n = dir.norm();
                let dir = if n > 0.0 { dir / n } else { w[0] };
                project_to_fibre(arm, &(q0 + dir * spread), x0, 1e-13, 50)
            }
        })
        .collect()
}

/// Spreads of a set of motions (see the module documentation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// RMS_t σ_q(t) [rad].
    pub joint: f64,
    /// RMS_t σ_x(t) [m].
    pub endpoint: f64,
    /// The same for the motions relative to their start, q(t) − q(0) [rad].
    pub joint_motion: f64,
    /// The same for the paths relative to their start, x(t) − x(0) [m].
    pub endpoint_path: f64,
    /// RMS_t σ_max(J(q̄)) σ_q(t): the endpoint spread the joint spread could produce [m].
    pub joint_at_endpoint: f64,
    /// endpoint / joint_at_endpoint [–]: ≈ 0 when the joint spread is invisible at the
    /// endpoint.
    pub ratio: f64,
    /// endpoint_path / (RMS_t σ_max(J) σ of q(t) − q(0)) [–], the same for shapes.
    pub path_ratio: f64,
    /// UCM split of the raw joint spread: RMS over time of √(across-case variance per
    /// dimension) along ker J(q̄) and across it [rad].
    pub ucm_parallel: f64,
    pub ucm_orthogonal: f64,
    /// σ_q(t) at the first and the last sample [rad].
    pub joint_start: f64,
    pub joint_end: f64,
}

/// σ_q(t) [rad] and σ_x(t) [m] at every sample, for plots; and the same for the motions
/// from each case's start, q(t) − q(0) [rad] and x(t) − x(0) [m] (the shapes compared
/// when the start points differ), with the motion's spread mapped to the endpoint by the
/// largest gain of J, σ_max(J(q̄)) σ_{q−q(0)} [m].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SpreadSeries {
    pub joint: Vec<f64>,
    pub endpoint: Vec<f64>,
    pub joint_motion: Vec<f64>,
    pub endpoint_path: Vec<f64>,
    pub motion_at_endpoint: Vec<f64>,
}

fn sample_var<const D: usize>(vals: &[SVector<f64, D>]) -> (SVector<f64, D>, f64) {
    let c = vals.len() as f64;
    let mean = vals.iter().fold(SVector::<f64, D>::zeros(), |a, v| a + v) / c;
    let var = vals.iter().map(|v| (v - mean).norm_squared()).sum::<f64>() / (c - 1.0);
    (mean, var)
}

/// Spreads across cases of joint trajectories `q[case][sample]` and their endpoint paths.
pub fn spread<const N: usize>(arm: &Arm<N>, q: &[Vec<[f64; N]>]) -> Spread {
    spread_with_series(arm, q).0
}

/// [`spread`] and the spreads at every sample.
pub fn spread_with_series<const N: usize>(
    arm: &Arm<N>,
    q: &[Vec<[f64; N]>],
) -> (Spread, SpreadSeries) {
    let cases = q.len();
    let samples = q.iter().map(|c| c.len()).min().unwrap_or(0);
    let mut acc = [0.0f64; 8];
    let mut out = Spread {
        joint: 0.0,
        endpoint: 0.0,
        joint_motion: 0.0,
        endpoint_path: 0.0,
        joint_at_endpoint: 0.0,
        ratio: 0.0,
        path_ratio: 0.0,
        ucm_parallel: 0.0,
        ucm_orthogonal: 0.0,
        joint_start: 0.0,
        joint_end: 0.0,
    };
    let mut series = SpreadSeries {
        joint: Vec::with_capacity(samples),
        endpoint: Vec::with_capacity(samples),
        joint_motion: Vec::with_capacity(samples),
        endpoint_path: Vec::with_capacity(samples),
        motion_at_endpoint: Vec::with_capacity(samples),
    };
    if cases < 2 || samples == 0 {
        return (out, series);
    }
    let null_dims = (N.saturating_sub(2)).max(1) as f64;
    for i in 0..samples {
        let qs: Vec<SVector<f64, N>> = q.iter().map(|c| SVector::from(c[i])).collect();
        let xs: Vec<SVector<f64, 2>> = qs.iter().map(|v| arm.endpoint(v)).collect();
        let dq: Vec<SVector<f64, N>> = q
            .iter()
            .map(|c| SVector::from(c[i]) - SVector::from(c[0]))
            .collect();
        let dx: Vec<SVector<f64, 2>> = xs
            .iter()
            .zip(q)
            .map(|(x, c)| x - arm.endpoint(&SVector::from(c[0])))
            .collect();
        let (qbar, vq) = sample_var(&qs);
        let (_, vx) = sample_var(&xs);
        let (_, vdq) = sample_var(&dq);
        let (_, vdx) = sample_var(&dx);
        let j = arm.jacobian(&qbar);
        let gain = sigma_max(&j);
        let (mut par, mut orth) = (0.0, 0.0);
        if let Some(p) = null_projector(&j) {
            for v in &qs {
                let d = v - qbar;
                let dp = p * d;
                par += dp.norm_squared();
                orth += (d - dp).norm_squared();
            }
        }
        par /= (cases as f64 - 1.0) * null_dims;
        orth /= (cases as f64 - 1.0) * 2.0;
        acc[0] += vq;
        acc[1] += vx;
        acc[2] += vdq;
        acc[3] += vdx;
        acc[4] += gain * gain * vq;
        acc[5] += gain * gain * vdq;
        acc[6] += par;
        acc[7] += orth;
        series.joint.push(vq.sqrt());
        series.endpoint.push(vx.sqrt());
        series.joint_motion.push(vdq.sqrt());
        series.endpoint_path.push(vdx.sqrt());
        series.motion_at_endpoint.push(gain * vdq.sqrt());
    }
    let rms = |v: f64| (v / samples as f64).sqrt();
    out.joint = rms(acc[0]);
    out.endpoint = rms(acc[1]);
    out.joint_motion = rms(acc[2]);
    out.endpoint_path = rms(acc[3]);
    out.joint_at_endpoint = rms(acc[4]);
    let motion_at_endpoint = rms(acc[5]);
    out.ratio = ratio(out.endpoint, out.joint_at_endpoint);
    out.path_ratio = ratio(out.endpoint_path, motion_at_endpoint);
    out.ucm_parallel = rms(acc[6]);
    out.ucm_orthogonal = rms(acc[7]);
    out.joint_start = series.joint[0];
    out.joint_end = series.joint[samples - 1];
    (out, series)
}

/// Largest singular value of a 2 × N matrix, from the 2 × 2 matrix J Jᵀ.
fn sigma_max<const N: usize>(j: &nalgebra::SMatrix<f64, 2, N>) -> f64 {
    let m = j * j.transpose();
    let mean = 0.5 * (m[(0, 0)] + m[(1, 1)]);
    let det = m.determinant();
    (mean + (mean * mean - det).max(0.0).sqrt()).max(0.0).sqrt()
}

fn ratio(a: f64, b: f64) -> f64 {
    if b > 0.0 { a / b } else { f64::NAN }
}

/// Trial k's joint path, the ideal q_d and trial k's RMS endpoint error of one case.
type CaseOutcome<const N: usize> = (Vec<[f64; N]>, Vec<[f64; N]>, f64);

/// The result of a variability experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariabilityResult {
    pub settings: VariabilitySettings,
    /// The initial posture of each case [rad].
    pub initial_postures: Vec<Vec<f64>>,
    /// ‖x(q⁰_c) − x(q⁰)‖ of each case [m].
    pub start_offsets: Vec<f64>,
    /// Spreads of trial k.
    pub trial: Spread,
    /// Spreads of the ideal solutions q_d (Section 4).
    pub ideal: Spread,
    /// RMS over cases of trial k's RMS endpoint error ‖x_k − x_d‖ [m].
    pub tracking_error: f64,
    /// Joint trajectories of trial k per case, q[case][sample] [rad] (not serialised).
    #[serde(skip)]
    pub trial_q: Vec<Vec<Vec<f64>>>,
    /// The spreads of trial k and of the ideal motions at every sample (not serialised).
    #[serde(skip)]
    pub trial_series: SpreadSeries,
    #[serde(skip)]
    pub ideal_series: SpreadSeries,
}

/// Runs the experiment: C cases of the preset `settings` with perturbed q⁰, each learnt
/// for k trials; cases run on up to `available_parallelism` threads (each case alone is
/// deterministic, so the result does not depend on the threads).
pub fn run<const N: usize>(
    settings: &Settings,
    s: &VariabilitySettings,
) -> Result<VariabilityResult, SimError> {
    validate(s)?;
    let arm = Arm::<N>::new(&settings.arm)?;
    let q0 = posture_from_deg::<N>(
        "task.initial_posture_deg",
        &settings.task.initial_posture_deg,
    )?;
    let postures = perturbed_postures(&arm, &q0, s)?;
    let x0 = arm.endpoint(&q0);
    let case_settings: Vec<Settings> = postures
        .iter()
        .map(|q| {
            let mut c = settings.clone();
            c.task.anchor = Anchor::Arm;
            c.task.initial_posture_deg = q.iter().map(|v| v.to_degrees()).collect();
            c
        })
        .collect();
    let run_case = |c: &Settings| -> Result<CaseOutcome<N>, SimError> {
        let mut session = Session::<N>::new(c)?;
        session.run(s.trials)?;
        let ideal = session.ideal().map_err(|e| e.clone())?;
        let rec = session
            .records()
            .last()
            .ok_or_else(|| SimError::invalid("variability.trials", 0.0, "no trial was run"))?;
        Ok((rec.q.clone(), ideal.q.clone(), rec.metrics.rms_pos_err))
    };
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, 8);
    let mut results: Vec<Option<Result<_, SimError>>> =
        (0..case_settings.len()).map(|_| None).collect();
    if threads == 1 {
        // No second thread to be had (e.g. in the browser): the cases one after another.
        for (c, r) in case_settings.iter().zip(results.iter_mut()) {
            *r = Some(run_case(c));
        }
    } else {
        std::thread::scope(|scope| {
            let chunk = case_settings.len().div_ceil(threads);
            let handles: Vec<_> = case_settings
                .chunks(chunk)
                .zip(results.chunks_mut(chunk))
                .map(|(cs, rs)| {
                    scope.spawn(move || {
                        for (c, r) in cs.iter().zip(rs.iter_mut()) {
                            *r = Some(run_case(c));
                        }
                    })
                })
                .collect();
            for h in handles {
                let _ = h.join();
            }
        });
    }
    let mut trial_q = Vec::with_capacity(postures.len());
    let mut ideal_q = Vec::with_capacity(postures.len());
    let mut err2 = 0.0;
    for r in results {
        let (tq, iq, e) = r.unwrap_or_else(|| {
            Err(SimError::Diverged {
                t: 0.0,
                what: "a case's worker thread stopped".into(),
            })
        })?;
        trial_q.push(tq);
        ideal_q.push(iq);
        err2 += e * e;
    }
    let (trial, trial_series) = spread_with_series(&arm, &trial_q);
    let (ideal, ideal_series) = spread_with_series(&arm, &ideal_q);
    Ok(VariabilityResult {
        settings: s.clone(),
        initial_postures: postures
            .iter()
            .map(|q| q.iter().copied().collect())
            .collect(),
        start_offsets: postures
            .iter()
            .map(|q| (arm.endpoint(q) - x0).norm())
            .collect::<Vec<f64>>(),
        trial,
        ideal,
        tracking_error: (err2 / trial_q.len() as f64).sqrt(),
        trial_q: trial_q
            .iter()
            .map(|c| c.iter().map(|q| q.to_vec()).collect())
            .collect(),
        trial_series,
        ideal_series,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::test_support::{paper_arm as arm, paper_q0 as q0};

    #[test]
    fn xorshift_is_deterministic_and_roughly_normal() {
        let mut a = XorShift::new(7);
        let mut b = XorShift::new(7);
        let va: Vec<f64> = (0..20_000).map(|_| a.normal()).collect();
        let vb: Vec<f64> = (0..20_000).map(|_| b.normal()).collect();
        assert_eq!(va, vb);
        let mean = va.iter().sum::<f64>() / va.len() as f64;
        let var = va.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / va.len() as f64;
        assert!(
            mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
            "{mean} {var}"
        );
        assert_ne!(XorShift::new(0).next_u64(), 0);
    }

    #[test]
    fn perturbations_have_the_requested_size_and_kind() {
        let arm = arm();
        let s = VariabilitySettings {
            cases: 16,
            ..Default::default()
        };
        let spread = s.spread_deg.to_radians();
        for q in perturbed_postures(&arm, &q0(), &s).unwrap() {
            assert!(((q - q0()).norm() - spread).abs() < 1e-12);
        }
        let s = VariabilitySettings {
            cases: 16,
            mode: PerturbMode::Null,
            ..Default::default()
        };
        let x0 = arm.endpoint(&q0());
        for q in perturbed_postures(&arm, &q0(), &s).unwrap() {
            assert!((arm.endpoint(&q) - x0).norm() < 1e-12);
            // A move along N_P: size ≈ spread (the projection corrects it at second order).
            let d = (q - q0()).norm();
            assert!((d - spread).abs() < 0.05 * spread, "{d} vs {spread}");
        }
    }

    #[test]
    fn spread_of_identical_and_translated_cases() {
        let arm = arm();
        let a: Vec<[f64; 4]> = (0..5)
            .map(|i| (q0() * (1.0 + 0.01 * i as f64)).into())
            .collect();
        let s = spread(&arm, &[a.clone(), a.clone(), a.clone()]);
        assert!(s.joint < 1e-15 && s.endpoint < 1e-15 && s.joint_motion < 1e-15);
        // Two cases differing by a constant δ: σ = ‖δ‖/√2 at every sample.
        let d = SVector::<f64, 4>::new(0.01, 0.0, -0.02, 0.0);
        let b: Vec<[f64; 4]> = a.iter().map(|q| (SVector::from(*q) + d).into()).collect();
        let s = spread(&arm, &[a, b]);
        assert!((s.joint - d.norm() / 2f64.sqrt()).abs() < 1e-12);
        assert!(s.joint_motion < 1e-12);
        assert!(
            (s.ucm_parallel.powi(2) * 2.0 + s.ucm_orthogonal.powi(2) * 2.0 - s.joint.powi(2)).abs()
                < 1e-12
        );
    }

    #[test]
    fn motion_series_are_the_per_sample_spreads_of_the_motions() {
        let arm = arm();
        let a: Vec<[f64; 4]> = (0..7)
            .map(|i| (q0() * (1.0 + 0.02 * i as f64)).into())
            .collect();
        // b: a shifted by a constant δ plus a growing extra motion.
        let d = SVector::<f64, 4>::new(0.01, 0.0, -0.02, 0.0);
        let e = SVector::<f64, 4>::new(0.0, 0.003, 0.0, -0.001);
        let b: Vec<[f64; 4]> = a
            .iter()
            .enumerate()
            .map(|(i, q)| (SVector::from(*q) + d + e * i as f64).into())
            .collect();
        let (s, series) = spread_with_series(&arm, &[a, b]);
        assert_eq!(series.joint_motion.len(), 7);
        assert_eq!(series.endpoint_path.len(), 7);
        assert_eq!(series.joint_motion[0], 0.0);
        assert_eq!(series.endpoint_path[0], 0.0);
        // Two cases: σ of the motion at sample i is ‖i e‖/√2.
        for (i, v) in series.joint_motion.iter().enumerate() {
            assert!((v - (e * i as f64).norm() / 2f64.sqrt()).abs() < 1e-12);
        }
        let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        assert!((rms(&series.joint_motion) - s.joint_motion).abs() < 1e-12);
        assert!((rms(&series.endpoint_path) - s.endpoint_path).abs() < 1e-12);
        // The joint motion seen at the endpoint bounds the endpoint motion.
        for (x, q) in series.endpoint_path.iter().zip(&series.motion_at_endpoint) {
            assert!(*x <= q * 1.05 + 1e-12, "{x} > {q}");
        }
    }

    #[test]
    fn bad_settings_name_the_field() {
        let arm = arm();
        for (s, field) in [
            (
                VariabilitySettings {
                    cases: 1,
                    ..Default::default()
                },
                "variability.cases",
            ),
            (
                VariabilitySettings {
                    spread_deg: f64::NAN,
                    ..Default::default()
                },
                "variability.spread_deg",
            ),
            (
                VariabilitySettings {
                    spread_deg: -1.0,
                    ..Default::default()
                },
                "variability.spread_deg",
            ),
            (
                VariabilitySettings {
                    spread_deg: 90.0,
                    ..Default::default()
                },
                "variability.spread_deg",
            ),
            (
                VariabilitySettings {
                    trials: 0,
                    ..Default::default()
                },
                "variability.trials",
            ),
        ] {
            let e = perturbed_postures(&arm, &q0(), &s).unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }
}
