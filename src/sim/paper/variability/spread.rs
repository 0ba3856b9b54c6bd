//! The spreads of Section 8: across-case standard deviations of joint trajectories and of
//! their endpoint paths, the joint spread mapped to the endpoint by σ_max(J), and the UCM
//! split along ker J(q̄) and across it (see the documentation of the parent module).

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::sim::mechanics::arm::Arm;
use crate::sim::tools::manifold::null_projector;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::mechanics::arm::{paper_arm as arm, paper_q0 as q0};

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
}
