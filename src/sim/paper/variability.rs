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

use super::ilc::{check_trial_count, trial_count_range};
use super::session::Session;
use crate::sim::error::{SimError, between, require_finite};
use crate::sim::mechanics::arm::Arm;
use crate::sim::task::settings::{Anchor, Settings};
use crate::sim::task::setup::arm_and_start;
use crate::sim::tools::manifold::{null_basis, project_to_fibre};

use crate::sim::tools::random::XorShift;

mod spread;
pub use spread::{Spread, SpreadSeries, spread, spread_with_series};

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

fn validate(s: &VariabilitySettings) -> Result<(), SimError> {
    if !(2..=MAX_CASES).contains(&s.cases) {
        return Err(SimError::invalid(
            "variability.cases",
            s.cases as f64,
            between(2, MAX_CASES),
        ));
    }
    let spread = require_finite("variability.spread_deg", s.spread_deg)?;
    if !(spread > 0.0 && spread <= MAX_SPREAD_DEG) {
        return Err(SimError::invalid(
            "variability.spread_deg",
            spread,
            format!("must be greater than 0 and at most {MAX_SPREAD_DEG} degrees"),
        ));
    }
    check_trial_count(s.trials).map_err(|_| {
        SimError::invalid("variability.trials", s.trials as f64, trial_count_range())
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

/// Most threads a batch of cases runs on.
const MAX_THREADS: usize = 8;

/// A variability experiment under way: the perturbed cases, learnt a few at a time
/// ([`VariabilityRun::run_next`]), so that a caller can show progress, stop between
/// cases, or run them in slices (the browser). Each case alone is deterministic, so the
/// result does not depend on how the cases are grouped or on the threads.
pub struct VariabilityRun<const N: usize> {
    settings: VariabilitySettings,
    arm: Arm<N>,
    postures: Vec<SVector<f64, N>>,
    x0: nalgebra::Vector2<f64>,
    case_settings: Vec<Settings>,
    done: Vec<CaseOutcome<N>>,
}

impl<const N: usize> VariabilityRun<N> {
    /// Validates `s` and draws the perturbed postures of the preset `settings`.
    pub fn new(settings: &Settings, s: &VariabilitySettings) -> Result<Self, SimError> {
        validate(s)?;
        let (arm, q0) = arm_and_start::<N>(settings)?;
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
        Ok(VariabilityRun {
            settings: s.clone(),
            arm,
            postures,
            x0,
            done: Vec::with_capacity(case_settings.len()),
            case_settings,
        })
    }

    /// The number of cases C.
    pub fn cases(&self) -> usize {
        self.case_settings.len()
    }

    /// The cases learnt so far.
    pub fn cases_done(&self) -> usize {
        self.done.len()
    }

    /// Whether every case is learnt.
    pub fn is_done(&self) -> bool {
        self.done.len() == self.case_settings.len()
    }

    /// Learns the next `count` cases (at least one), on as many threads as there are
    /// cases in the batch, at most `available_parallelism` (one after another where there
    /// is no second thread, e.g. in the browser).
    pub fn run_next(&mut self, count: usize) -> Result<(), SimError> {
        let start = self.done.len();
        let end = (start + count.max(1)).min(self.case_settings.len());
        let batch = &self.case_settings[start..end];
        let trials = self.settings.trials;
        let threads = std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .clamp(1, MAX_THREADS)
            .min(batch.len().max(1));
        let mut results: Vec<Option<Result<CaseOutcome<N>, SimError>>> =
            (0..batch.len()).map(|_| None).collect();
        if threads == 1 {
            for (c, r) in batch.iter().zip(results.iter_mut()) {
                *r = Some(run_case(c, trials));
            }
        } else {
            std::thread::scope(|scope| {
                let chunk = batch.len().div_ceil(threads);
                let handles: Vec<_> = batch
                    .chunks(chunk)
                    .zip(results.chunks_mut(chunk))
                    .map(|(cs, rs)| {
                        scope.spawn(move || {
                            for (c, r) in cs.iter().zip(rs.iter_mut()) {
                                *r = Some(run_case(c, trials));
                            }
                        })
                    })
                    .collect();
                for h in handles {
                    let _ = h.join();
                }
            });
        }
        for r in results {
            let case = r.unwrap_or_else(|| {
                Err(SimError::Diverged {
                    t: 0.0,
                    what: "a case's worker thread stopped".into(),
                })
            })?;
            self.done.push(case);
        }
        Ok(())
    }

    /// The spreads of the cases learnt (all of them, once [`Self::is_done`]).
    pub fn finish(self) -> VariabilityResult {
        let mut trial_q = Vec::with_capacity(self.done.len());
        let mut ideal_q = Vec::with_capacity(self.done.len());
        let mut err2 = 0.0;
        for (tq, iq, e) in self.done {
            trial_q.push(tq);
            ideal_q.push(iq);
            err2 += e * e;
        }
        let (trial, trial_series) = spread_with_series(&self.arm, &trial_q);
        let (ideal, ideal_series) = spread_with_series(&self.arm, &ideal_q);
        let (arm, x0) = (&self.arm, self.x0);
        VariabilityResult {
            settings: self.settings,
            initial_postures: self
                .postures
                .iter()
                .map(|q| q.iter().copied().collect())
                .collect(),
            start_offsets: self
                .postures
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
        }
    }
}

/// Learns one case for `trials` trials: trial k's joint path, the ideal q_d and trial
/// k's RMS endpoint error. Only the records of the first and the last trial are kept.
fn run_case<const N: usize>(c: &Settings, trials: usize) -> Result<CaseOutcome<N>, SimError> {
    let mut session = Session::<N>::new(c)?.with_record_limit(2);
    session.run(trials)?;
    let ideal = session.ideal().map_err(|e| e.clone())?;
    let rec = session
        .records()
        .last()
        .ok_or_else(|| SimError::invalid("variability.trials", 0.0, "no trial was run"))?;
    Ok((rec.q.clone(), ideal.q.clone(), rec.metrics.rms_pos_err))
}

/// Runs the experiment: C cases of the preset `settings` with perturbed q⁰, each learnt
/// for k trials; cases run on up to `available_parallelism` threads (at most 8 at once).
pub fn run<const N: usize>(
    settings: &Settings,
    s: &VariabilitySettings,
) -> Result<VariabilityResult, SimError> {
    let mut r = VariabilityRun::<N>::new(settings, s)?;
    while !r.is_done() {
        r.run_next(r.cases())?;
    }
    Ok(r.finish())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::mechanics::arm::{paper_arm as arm, paper_q0 as q0};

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
