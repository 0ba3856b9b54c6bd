//! The settings of a learning experiment (serde, as stored in `assets/presets/*.toml`):
//! the arm, the gains, the task and gravity. [`super::setup::Setup`] validates them into
//! what the simulation runs.

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use super::curve::Curve;
use super::reality::{DisturbanceSettings, LearningSettings, NoiseSettings, PlantSettings};
use super::spec::CurveSpec;
use crate::sim::error::{SimError, require_positive};
use crate::sim::mechanics::arm::ArmParams;
use crate::sim::mechanics::gravity::GravitySettings;

/// Every setting of an experiment. Field names are those of the preset files.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// Short name (the preset's file stem for built-in presets).
    #[serde(default)]
    pub name: String,
    /// One line about what the preset shows and where its numbers come from.
    #[serde(default)]
    pub description: String,
    pub arm: ArmParams,
    pub gains: Gains,
    pub task: TaskSettings,
    /// The vertical plane of Section 6; absent: horizontal (Sections 4–5).
    #[serde(default, skip_serializing_if = "GravitySettings::is_off")]
    pub gravity: GravitySettings,
    /// The true arm, when it is not the model (`arm`); absent: it is.
    #[serde(default, skip_serializing_if = "PlantSettings::is_exact")]
    pub plant: PlantSettings,
    /// Noise on the measured endpoint; absent: perfect sensors.
    #[serde(default, skip_serializing_if = "NoiseSettings::is_off")]
    pub noise: NoiseSettings,
    /// Forces on the endpoint from outside; absent: none.
    #[serde(default, skip_serializing_if = "DisturbanceSettings::is_off")]
    pub disturbance: DisturbanceSettings,
    /// The robust options of the learning law; absent: the paper's eq. (41).
    #[serde(default, skip_serializing_if = "LearningSettings::is_paper")]
    pub learning: LearningSettings,
}

impl Settings {
    /// The arm is the model, the sensors perfect, no force from outside and the paper's
    /// learning law: the paper's world.
    pub fn is_paper_world(&self) -> bool {
        self.plant.is_exact()
            && self.noise.is_off()
            && self.disturbance.is_off()
            && self.learning.is_paper()
    }
}

/// Controller and learning gains (Table 2 (b) of the paper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    /// κ, task-space stiffness [N/m].
    pub stiffness: f64,
    /// ζ1, task-space damping ratio [–] (damping gain ζ1 √κ).
    pub damping_ratio: f64,
    /// ζ0, the scale of the joint damping C0 = ζ0 diag(c) [–].
    pub joint_damping_scale: f64,
    /// Φ, the learning gain of eq. (41): a scalar (Φ = φ I₂) or a 2 × 2 matrix [N·s/m].
    pub learning_gain: LearningGain,
}

/// Φ as a scalar multiple of the identity or a full 2 × 2 matrix (rows).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum LearningGain {
    Scalar(f64),
    Matrix([[f64; 2]; 2]),
}

impl LearningGain {
    pub fn matrix(&self) -> Matrix2<f64> {
        match *self {
            LearningGain::Scalar(s) => Matrix2::identity() * s,
            LearningGain::Matrix(m) => Matrix2::new(m[0][0], m[0][1], m[1][0], m[1][1]),
        }
    }
}

/// Where the curve is placed relative to the arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Anchor {
    /// Translate the curve so that it starts exactly at the arm's endpoint x(q(0)).
    /// With the reconstructed link lengths the paper's α moves by 0.024 mm.
    #[default]
    Arm,
    /// Keep the curve where it is written; x_d(0) − x(q(0)) is an initial error
    /// (at most [`MAX_START_OFFSET`]). The ideal signal still needs x(q_d(0)) = x_d(0),
    /// so it is computed for the curve shifted onto the endpoint.
    Curve,
}

/// The largest start mismatch accepted with `anchor = "curve"` [m].
pub const MAX_START_OFFSET: f64 = 0.005;

/// Longest duration accepted [s].
pub const MAX_DURATION: f64 = 3600.0;

/// Longest simulation accepted, in time steps.
pub const MAX_STEPS: usize = 2_000_000;

/// The task: duration, time step, initial posture and the curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSettings {
    /// T [s].
    pub duration: f64,
    /// Integration step [s]; rounded so that T/dt is a whole number of steps.
    pub dt: f64,
    /// q(0), relative joint angles [deg]; q̇(0) = 0.
    pub initial_posture_deg: Vec<f64>,
    #[serde(default)]
    pub anchor: Anchor,
    pub curve: CurveSpec,
}

/// The number of fixed steps over `duration` and the effective step duration/steps,
/// validating both (fields named `{prefix}duration`, `{prefix}dt`): positive, dt ≤ T, at
/// most [`MAX_STEPS`] steps.
pub fn step_count(prefix: &str, duration: f64, dt: f64) -> Result<(usize, f64), SimError> {
    let duration = require_positive(&format!("{prefix}duration"), duration)?;
    let dt = require_positive(&format!("{prefix}dt"), dt)?;
    if dt > duration {
        return Err(SimError::invalid(
            format!("{prefix}dt"),
            dt,
            "must not exceed the duration",
        ));
    }
    if duration > MAX_DURATION {
        return Err(SimError::invalid(
            format!("{prefix}duration"),
            duration,
            format!("too long: at most {MAX_DURATION} s"),
        ));
    }
    let steps_f = (duration / dt).round();
    if steps_f > MAX_STEPS as f64 {
        return Err(SimError::invalid(
            format!("{prefix}dt"),
            dt,
            "too small for the duration: more than 2 000 000 steps",
        ));
    }
    let steps = (steps_f as usize).max(1);
    Ok((steps, duration / steps as f64))
}

/// The curve as written must be a drawing the arm could make: finite, within a few reaches
/// of the base (far away, anchoring it on the arm would cancel all its digits) and no
/// larger than the workspace.
pub(crate) fn check_curve_geometry(curve: &dyn Curve, reach: f64) -> Result<(), SimError> {
    let n = 256;
    let (mut lo, mut hi) = (
        Vector2::repeat(f64::INFINITY),
        Vector2::repeat(f64::NEG_INFINITY),
    );
    for i in 0..=n {
        let p = curve.eval(curve.duration() * i as f64 / n as f64).x;
        for (k, v) in [p.x, p.y].into_iter().enumerate() {
            if !v.is_finite() || v.abs() > CURVE_PLACE_REACHES * reach {
                return Err(SimError::invalid(
                    format!("task.curve (coordinate {})", ["x", "y"][k]),
                    v,
                    "the curve must lie within 10 arm reaches of the base",
                ));
            }
        }
        lo = lo.inf(&p);
        hi = hi.sup(&p);
    }
    let size = (hi - lo).norm();
    if size > 2.0 * reach {
        return Err(SimError::invalid(
            "task.curve (size)",
            size,
            "the curve is larger than the arm's workspace (its diameter, twice the reach)",
        ));
    }
    Ok(())
}

/// How far from the base a curve may be written, in arm reaches.
const CURVE_PLACE_REACHES: f64 = 10.0;
