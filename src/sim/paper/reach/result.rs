//! The record of a reaching movement and its summary numbers: peaks of the speed and
//! acceleration profiles (one bell-shaped speed peak, a double-peaked acceleration),
//! straightness of the endpoint path, settling time, and the residual of the energy law
//! (15).

use nalgebra::{SVector, Vector2};
use serde::{Deserialize, Serialize};

use crate::sim::tools::paths::{count_peaks, path_length, peak_indices, straightness};

/// A local maximum counts as a peak of a profile when its prominence is at least this
/// fraction of the profile's maximum (see [`count_peaks`]).
pub const PEAK_PROMINENCE: f64 = 0.02;
/// The settling time is when the distance to the target falls, for good, below this
/// fraction of the initial distance.
pub const SETTLE_FRACTION: f64 = 0.02;

/// The time series of a reaching movement, sampled at t_i = i·dt.
#[derive(Debug, Clone, PartialEq)]
pub struct ReachResult<const N: usize> {
    pub t: Vec<f64>,
    /// q(t_i) [rad].
    pub q: Vec<[f64; N]>,
    /// q̇(t_i) [rad/s].
    pub q_dot: Vec<[f64; N]>,
    /// x(q(t_i)) [m].
    pub x: Vec<[f64; 2]>,
    /// ẋ = J q̇ [m/s].
    pub x_dot: Vec<[f64; 2]>,
    /// ẍ = J q̈ + J̇ q̇ [m/s²].
    pub x_ddot: Vec<[f64; 2]>,
    /// ‖ẋ‖ [m/s].
    pub speed: Vec<f64>,
    /// ‖ẍ‖ [m/s²].
    pub accel: Vec<f64>,
    /// E = ½ q̇ᵀ G q̇ + κ/2 ‖Δx‖² (eq. (15)) [J].
    pub energy: Vec<f64>,
    /// D(t) = ∫₀ᵗ (q̇ᵀ C0 q̇ + ζ √κ ‖ẋ‖²) dt [J].
    pub dissipated: Vec<f64>,
    /// W(t) = ∫₀ᵗ κ̇/2 ‖Δx‖² dt, the work of a rising stiffness (0 for eq. (13)) [J].
    pub spring_work: Vec<f64>,
    /// ∫₀ᵗ √(q̇ᵀ G q̇) dt, the Riemannian length of eq. (18) travelled so far [√kg·m].
    pub riemannian_length: Vec<f64>,
    /// x_d [m].
    pub target: [f64; 2],
}

/// The numbers of a reaching movement (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReachSummary {
    /// x(q⁰) [m].
    pub start: [f64; 2],
    /// x_d [m].
    pub target: [f64; 2],
    /// ‖x_d − x(q⁰)‖ [m].
    pub distance: f64,
    /// ‖x(q(T)) − x_d‖ [m].
    pub final_error: f64,
    /// ‖q̇(T)‖ [rad/s].
    pub final_joint_speed: f64,
    /// q(T) [rad].
    pub final_posture: Vec<f64>,
    /// max ‖ẋ‖ [m/s] and the time it is reached [s].
    pub peak_speed: f64,
    pub peak_speed_time: f64,
    /// Peaks of ‖ẋ(t)‖ (prominence ≥ 2 % of the maximum; one for a bell-shaped profile).
    pub speed_peaks: usize,
    /// Peaks of ‖ẍ(t)‖, the start included (two for the double-peaked profile).
    pub accel_peaks: usize,
    /// Times of the acceleration peaks [s].
    pub accel_peak_times: Vec<f64>,
    /// max distance of the path from the segment x(q⁰)–x_d, divided by its length [–].
    pub straightness: f64,
    /// Length of the endpoint path [m].
    pub path_length: f64,
    /// First time after which ‖Δx‖ stays below 2 % of the initial distance [s]
    /// (`None` if it never does).
    pub settling_time: Option<f64>,
    /// ∫ √(q̇ᵀ G q̇) dt over the run [√kg·m].
    pub riemannian_length: f64,
    /// E(0) = κ(0)/2 ‖x(q⁰) − x_d‖² [J] (0 with a rising stiffness).
    pub energy_initial: f64,
    /// E(T) [J].
    pub energy_final: f64,
    /// W(T), the work of a rising stiffness [J].
    pub spring_work: f64,
    /// max_t |E(t) − E(0) + D(t) − W(t)|, the residual of the energy law (15) [J].
    pub energy_residual: f64,
}

impl ReachSummary {
    fn empty(target: [f64; 2]) -> Self {
        let nan = f64::NAN;
        ReachSummary {
            start: [nan; 2],
            target,
            distance: nan,
            final_error: nan,
            final_joint_speed: nan,
            final_posture: Vec::new(),
            peak_speed: nan,
            peak_speed_time: nan,
            speed_peaks: 0,
            accel_peaks: 0,
            accel_peak_times: Vec::new(),
            straightness: nan,
            path_length: nan,
            settling_time: None,
            riemannian_length: nan,
            energy_initial: nan,
            energy_final: nan,
            spring_work: nan,
            energy_residual: nan,
        }
    }
}

impl<const N: usize> ReachResult<N> {
    /// The summary numbers. A result without samples (never produced by
    /// [`ReachProblem::run`](super::ReachProblem::run)) gives NaNs.
    pub fn summary(&self) -> ReachSummary {
        let len = [
            self.t.len(),
            self.q.len(),
            self.q_dot.len(),
            self.x.len(),
            self.speed.len(),
            self.accel.len(),
            self.energy.len(),
            self.dissipated.len(),
            self.spring_work.len(),
            self.riemannian_length.len(),
        ]
        .into_iter()
        .min()
        .unwrap_or(0);
        if len == 0 {
            return ReachSummary::empty(self.target);
        }
        let n = len - 1;
        let (speed, accel) = (&self.speed[..len], &self.accel[..len]);
        let target = Vector2::from(self.target);
        let start = Vector2::from(self.x[0]);
        let distance = (target - start).norm();
        let (ipk, peak_speed) =
            speed
                .iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |(bi, bv), (i, &v)| {
                    if v > bv { (i, v) } else { (bi, bv) }
                });
        let accel_max = accel.iter().cloned().fold(0.0, f64::max);
        let accel_peaks = peak_indices(accel, PEAK_PROMINENCE * accel_max);
        let e0 = self.energy[0];
        let energy_residual = self
            .energy
            .iter()
            .zip(self.dissipated.iter().zip(&self.spring_work))
            .map(|(e, (d, w))| (e - e0 + d - w).abs())
            .fold(0.0, f64::max);
        let settle = SETTLE_FRACTION * distance;
        let last_out = self.x[..len]
            .iter()
            .rposition(|x| (Vector2::from(*x) - target).norm() > settle);
        let settling_time = match last_out {
            None => Some(0.0),
            Some(i) if i < n => Some(self.t[i + 1]),
            Some(_) => None,
        };
        ReachSummary {
            start: self.x[0],
            target: self.target,
            distance,
            final_error: (Vector2::from(self.x[n]) - target).norm(),
            final_joint_speed: SVector::<f64, N>::from(self.q_dot[n]).norm(),
            final_posture: self.q[n].to_vec(),
            peak_speed,
            peak_speed_time: self.t[ipk],
            speed_peaks: count_peaks(speed, PEAK_PROMINENCE * peak_speed),
            accel_peaks: accel_peaks.len(),
            accel_peak_times: accel_peaks.iter().map(|&i| self.t[i]).collect(),
            straightness: straightness(&self.x[..len], self.x[0], self.target),
            path_length: path_length(&self.x[..len]),
            settling_time,
            riemannian_length: self.riemannian_length[n],
            energy_initial: e0,
            energy_final: self.energy[n],
            spring_work: self.spring_work[n],
            energy_residual,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_of_an_empty_result_is_nan_not_a_panic() {
        let r = ReachResult::<4> {
            t: vec![],
            q: vec![],
            q_dot: vec![],
            x: vec![],
            x_dot: vec![],
            x_ddot: vec![],
            speed: vec![],
            accel: vec![],
            energy: vec![],
            dissipated: vec![],
            spring_work: vec![],
            riemannian_length: vec![],
            target: [0.0, 0.3],
        };
        assert!(r.summary().final_error.is_nan());
    }
}
