//! Errors of the simulation layer. Every message names the field, value or time.

use thiserror::Error;

/// Everything that can go wrong while building or running a simulation.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// A parameter is non-finite or outside its allowed range.
    #[error("invalid parameter `{field}` = {value}: {reason}")]
    InvalidParameter {
        field: String,
        value: f64,
        reason: &'static str,
    },
    /// A parameter given by an option (`--kappa` on the command line, `kappa` in Python),
    /// non-finite or outside its allowed range: named as the user wrote it, with its field.
    #[error("`{option}` ({field}) = {value}: {reason}")]
    InvalidOption {
        option: String,
        field: String,
        value: f64,
        reason: &'static str,
    },
    /// A run of a comparison stopped: which learner and seed (`who`), and what drove the
    /// arm there (`note`: the disturbance, or nothing).
    #[error("{who}: {error}{note}")]
    Within {
        who: String,
        error: Box<SimError>,
        note: String,
    },
    /// A list parameter has the wrong number of entries.
    #[error("parameter `{field}` has {got} entries, expected {expected}")]
    WrongLength {
        field: String,
        got: usize,
        expected: usize,
    },
    /// The curve does not start where the arm's endpoint is.
    #[error(
        "the curve starts at ({x0:.4}, {y0:.4}) m but the arm's endpoint at q(0) is at ({ax:.4}, {ay:.4}) m, \
         {distance_mm:.3} mm away (more than the {tolerance_mm} mm allowed); set `task.anchor = \"arm\"` to shift \
         the curve onto the endpoint or change `arm.initial_posture_deg`"
    )]
    CurveStart {
        x0: f64,
        y0: f64,
        ax: f64,
        ay: f64,
        distance_mm: f64,
        tolerance_mm: f64,
    },
    /// A point of the curve lies outside the arm's reach.
    #[error(
        "the curve leaves the workspace at t = {t:.3} s: point ({x:.4}, {y:.4}) m is {radius:.4} m from the base, \
         the arm reaches {reach:.4} m"
    )]
    OutsideWorkspace {
        t: f64,
        x: f64,
        y: f64,
        radius: f64,
        reach: f64,
    },
    /// The Jacobian lost rank (J Jᵀ near-singular) during a run.
    #[error(
        "the Jacobian became singular at t = {t:.4} s (smallest singular value of J = {sigma_min:.3e} m/rad, \
         limit {limit:.1e}); the arm is stretched out or folded"
    )]
    SingularJacobian { t: f64, sigma_min: f64, limit: f64 },
    /// The integration produced non-finite or absurd values.
    #[error("the run diverged at t = {t:.4} s: {what}")]
    Diverged { t: f64, what: String },
    /// A curve definition is unusable.
    #[error("invalid curve: {0}")]
    InvalidCurve(String),
    /// An axis of a gain map on which the settings cannot be built.
    #[error("{option}: {message}")]
    InvalidAxis { option: String, message: String },
    /// A preset or configuration file could not be read or parsed.
    #[error("preset `{name}`: {message}")]
    Preset { name: String, message: String },
    /// A field set by its path (`--set FIELD=VALUE`) that the settings cannot take.
    #[error("--set {assignment}: {message}")]
    Field { assignment: String, message: String },
    /// A target point (reaching, eq. (13); the manifold N_P' of eq. (16)) lies outside the
    /// arm's reach.
    #[error(
        "the target `{field}` = ({x:.4}, {y:.4}) m is {radius:.4} m from the base, outside the arm's reach \
         ({reach:.4} m)"
    )]
    TargetOutsideWorkspace {
        field: String,
        x: f64,
        y: f64,
        radius: f64,
        reach: f64,
    },
    /// An iterative solver (shooting, projection onto N_P) stopped without converging.
    #[error(
        "{what} did not converge in {iterations} iterations (residual {residual:.3e}, tolerance {tolerance:.1e})"
    )]
    NoConvergence {
        what: String,
        iterations: usize,
        residual: f64,
        tolerance: f64,
    },
}

impl SimError {
    /// Shorthand for [`SimError::InvalidParameter`].
    pub fn invalid(field: impl Into<String>, value: f64, reason: &'static str) -> Self {
        SimError::InvalidParameter {
            field: field.into(),
            value,
            reason,
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn require_positive(field: &str, value: f64) -> Result<f64, SimError> {
    if !value.is_finite() {
        Err(SimError::invalid(field, value, "must be a finite number"))
    } else if value <= 0.0 {
        Err(SimError::invalid(field, value, "must be greater than zero"))
    } else {
        Ok(value)
    }
}

/// Checks that `value` is finite.
pub fn require_finite(field: &str, value: f64) -> Result<f64, SimError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SimError::invalid(field, value, "must be a finite number"))
    }
}
