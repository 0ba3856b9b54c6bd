//! The Section 6 report: what gravity does to the ideal motion of an experiment, against
//! the same experiment in a horizontal plane (Section 5).
//!
//! With the split of eq. (47), g = g1 + g2, g1 = Jᵀ w: the ideal signal of eq. (53) takes
//! over w (with compensation `none` or `null-space`), and g2, if left uncompensated,
//! moves the ideal posture along the self-motion manifold (eq. (55)). The report gives
//! the RMS sizes of g, g2 and w along q_d, how far v_d − v_d⁽⁵⁾ is from w, and how far
//! q_d moved from q_d⁽⁵⁾. The model itself is [`crate::sim::mechanics::gravity`].

use nalgebra::{SVector, Vector2};
use serde::Serialize;

use super::ideal::{IdealSolution, ideal_signal};
use crate::sim::error::SimError;
use crate::sim::mechanics::gravity::{Compensation, GravitySettings};
use crate::sim::task::setup::Setup;

/// What gravity does to the ideal motion, against the same experiment in a horizontal
/// plane (superscript (5): Section 5). RMS values over the samples t_i.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GravityReport {
    /// g [m/s²].
    pub acceleration: f64,
    pub compensation: Compensation,
    /// v_0, the feedforward of trial 1 [N].
    pub initial_feedforward: [f64; 2],
    /// RMS ‖g(q_d)‖ [N·m].
    pub rms_g: f64,
    /// RMS ‖g2(q_d)‖ [N·m]: what no task-space signal can produce.
    pub rms_g2: f64,
    /// RMS ‖w_r(q_d)‖ [N], w_r = (J⁺)ᵀ of the uncompensated torque: the part of gravity
    /// the learned v takes over.
    pub rms_task_force: f64,
    /// RMS ‖(v_d − v_d⁽⁵⁾) − w_r(q_d)‖ [N]: zero when the ideal joint motion is that of
    /// Section 5 (compensation `null-space` or `full`).
    pub rms_v_shift_residual: f64,
    /// RMS ‖q_d − q_d⁽⁵⁾‖ [rad]: how far the uncompensated g2 moves the ideal posture.
    pub rms_q_shift: f64,
}

/// Compares the ideal motion of a vertical-plane experiment with that of the same
/// experiment in a horizontal plane. `None` without gravity.
pub fn report<const N: usize>(
    exp: &Setup<N>,
    ideal: &IdealSolution<N>,
) -> Result<Option<GravityReport>, SimError> {
    let Some(grav) = exp.gravity() else {
        return Ok(None);
    };
    let mut flat = exp.settings.clone();
    flat.gravity = GravitySettings::default();
    let flat = ideal_signal(&Setup::<N>::new(&flat)?)?;
    let arm = exp.arm();
    let n = ideal.q.len() as f64;
    let (mut g, mut g2, mut w, mut dv, mut dq) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in 0..ideal.q.len() {
        let q = SVector::<f64, N>::from(ideal.q[i]);
        let s = grav.split(arm, &q);
        // (J⁺)ᵀ g1 = (J⁺)ᵀ g = w: both `none` and `null-space` leave w to v.
        let wr = Vector2::from(ideal.gravity_force[i]);
        g += s.g.norm_squared();
        g2 += s.g2.norm_squared();
        w += wr.norm_squared();
        let shift = Vector2::from(ideal.v[i]) - Vector2::from(flat.v[i]);
        dv += (shift - wr).norm_squared();
        dq += (q - SVector::<f64, N>::from(flat.q[i])).norm_squared();
    }
    let rms = |s: f64| (s / n).sqrt();
    Ok(Some(GravityReport {
        acceleration: exp.settings.gravity.acceleration,
        compensation: grav.compensation,
        initial_feedforward: exp.initial_feedforward().into(),
        rms_g: rms(g),
        rms_g2: rms(g2),
        rms_task_force: rms(w),
        rms_v_shift_residual: rms(dv),
        rms_q_shift: rms(dq),
    }))
}
