//! The largest sizes of the world's settings, and the check of a standard deviation.

use crate::sim::error::{SimError, require_finite};

/// Largest disturbance force [N].
pub const MAX_FORCE: f64 = 100.0;
/// Largest curl-field gain [N·s/m].
pub const MAX_CURL: f64 = 1000.0;
/// Largest noise on the measured position [m] and velocity [m/s].
pub const MAX_NOISE_X: f64 = 0.1;
pub const MAX_NOISE_X_DOT: f64 = 10.0;

/// Checks a standard deviation `v` of `field`: finite, not negative, at most `max`
/// (`reason` otherwise).
pub fn check_sigma(field: &str, v: f64, max: f64, reason: &'static str) -> Result<f64, SimError> {
    let v = require_finite(field, v)?;
    if v < 0.0 {
        return Err(SimError::invalid(
            field,
            v,
            "a standard deviation must not be negative",
        ));
    }
    if v > max {
        return Err(SimError::invalid(field, v, reason));
    }
    Ok(v)
}
