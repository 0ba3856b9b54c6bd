//! The divergence tests of a run: finite state, bounded joint speeds, J not singular
//! (σ_min(J) ≥ [`MIN_SIGMA_J`]), as a cheap flag for every sample (`state_ok`) and as
//! the error that names what failed (`check_state`).

use super::super::arm::Arm;
use super::super::trig::LinkTrig;
use crate::sim::error::SimError;

/// Largest joint speed accepted before a run is declared diverged [rad/s].
pub const MAX_JOINT_SPEED: f64 = 1.0e3;

/// Smallest singular value of J accepted during a run [m/rad].
pub const MIN_SIGMA_J: f64 = 1.0e-3;

/// The test of [`check_state`] without its messages, from the posture's J_θ columns:
/// cheap enough for every sample. `false` means [`check_state`] reports the error.
#[inline(always)]
pub(crate) fn state_ok<const N: usize, const M: usize>(
    q: &[f64; N],
    qd: &[f64; N],
    jx: &[f64; M],
    jy: &[f64; M],
) -> bool {
    // x · 0 is 0 for finite x and NaN otherwise; |q̇_i| ≤ limit also rejects NaN.
    let mut zero = 0.0;
    let mut slow = true;
    for i in 0..N {
        zero += q[i] * 0.0;
        slow &= qd[i].abs() <= MAX_JOINT_SPEED;
    }
    slow & (zero == 0.0) & sigma_min_at_least(jx, jy, MIN_SIGMA_J)
}

/// σ_min(J) ≥ limit for J with columns Σ_{i ≥ m} (jx_i, jy_i) (J in relative angles from
/// the columns of J_θ); see [`Arm::sigma_min_at_least`], whose arithmetic this repeats.
#[inline(always)]
fn sigma_min_at_least<const N: usize>(jx: &[f64; N], jy: &[f64; N], limit: f64) -> bool {
    let (mut sx, mut sy) = (0.0, 0.0);
    let (mut a, mut b, mut d) = (0.0, 0.0, 0.0);
    for m in (0..N).rev() {
        sx += jx[m];
        sy += jy[m];
        a += sx * sx;
        b += sx * sy;
        d += sy * sy;
    }
    let l2 = limit * limit;
    let tr = a + d;
    (a * d - b * b >= l2 * (tr - l2)) & (tr >= 2.0 * l2)
}

/// The advice of a diverging learning run.
pub(crate) const SMALLER_STEP: &str =
    "a smaller time step (`task.dt`, --dt) or smaller gains may keep it stable";

/// Checks a state at a sample time: finite, joint speeds bounded, J not singular.
/// The hot loops call it only when [`state_ok`] failed, to build the error.
#[cold]
#[inline(never)]
pub(crate) fn check_state<const N: usize>(
    arm: &Arm<N>,
    t: f64,
    trig: &LinkTrig<N>,
    q: &[f64; N],
    qd: &[f64; N],
) -> Result<(), SimError> {
    if !q.iter().chain(qd.iter()).all(|v| v.is_finite()) {
        return Err(SimError::Diverged {
            t,
            what: format!("joint angles or speeds are not finite; {SMALLER_STEP}"),
        });
    }
    let vmax = qd.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if vmax > MAX_JOINT_SPEED {
        return Err(SimError::Diverged {
            t,
            what: format!(
                "a joint speed reached {vmax:.3e} rad/s (limit {MAX_JOINT_SPEED:.0e} rad/s); {SMALLER_STEP}"
            ),
        });
    }
    if !arm.sigma_min_at_least(trig, MIN_SIGMA_J) {
        let sigma_min = arm.jacobian_sigma_min_from(trig);
        return Err(SimError::SingularJacobian {
            t,
            sigma_min,
            limit: MIN_SIGMA_J,
        });
    }
    Ok(())
}
