//! Checks shared by the experiments: a posture given in degrees, a target point inside
//! the workspace, a state at time t (finite, joint speeds bounded, J not singular), and
//! the time put into an error of the dynamics.

use nalgebra::{SVector, Vector2};

use crate::sim::error::{SimError, require_finite};
use crate::sim::mechanics::arm::Arm;
use crate::sim::mechanics::control::checks as control;
use crate::sim::mechanics::trig::LinkTrig;

/// q in radians from a list of degrees, checking the length and every value.
pub fn posture_from_deg<const N: usize>(
    field: &str,
    deg: &[f64],
) -> Result<SVector<f64, N>, SimError> {
    if deg.len() != N {
        return Err(SimError::WrongLength {
            field: field.to_string(),
            got: deg.len(),
            expected: N,
        });
    }
    let mut q = SVector::<f64, N>::zeros();
    for (i, d) in deg.iter().enumerate() {
        q[i] = require_finite(&format!("{field}[{i}]"), *d)?.to_radians();
    }
    Ok(q)
}

/// Checks a target point: finite, strictly inside the reach Σ l_i.
pub fn check_target<const N: usize>(
    arm: &Arm<N>,
    field: &str,
    target: [f64; 2],
) -> Result<Vector2<f64>, SimError> {
    let x = require_finite(&format!("{field}.x"), target[0])?;
    let y = require_finite(&format!("{field}.y"), target[1])?;
    let p = Vector2::new(x, y);
    let radius = p.norm();
    let reach = arm.reach();
    if radius >= reach {
        return Err(SimError::TargetOutsideWorkspace {
            field: field.to_string(),
            x,
            y,
            radius,
            reach,
        });
    }
    Ok(p)
}

/// Checks a state at time t: finite, joint speeds bounded, J not singular (the same
/// test as the learning trials, `mechanics::control::checks::check_state`).
pub fn check_state<const N: usize>(
    arm: &Arm<N>,
    t: f64,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> Result<(), SimError> {
    control::check_state(arm, t, &LinkTrig::new(q), &(*q).into(), &(*qd).into())
}

/// Puts the time into an error of the dynamics (which does not know it).
pub(crate) fn at_time(e: SimError, t: f64) -> SimError {
    match e {
        SimError::Diverged { what, .. } => SimError::Diverged { t, what },
        other => other,
    }
}
