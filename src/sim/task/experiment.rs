//! Settings of an experiment (serde, as stored in `assets/presets/*.toml`) and their
//! validation into an [`Experiment`] ready to simulate.

use nalgebra::{Matrix2, SVector, Vector2};
use serde::{Deserialize, Serialize};

use super::curve::{Curve, CurvePoint, Shifted};
use super::spec::CurveSpec;
use crate::sim::error::{SimError, require_finite, require_positive};
use crate::sim::mechanics::arm::{Arm, ArmParams};
use crate::sim::mechanics::control::{Plant, TaskPd};
use crate::sim::mechanics::gravity::{Gravity, GravitySettings};
use crate::sim::mechanics::integrate::half_step_index;
use crate::sim::tools::checks::posture_from_deg;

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
            "too long: at most 3600 s",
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
fn check_curve_geometry(curve: &dyn Curve, reach: f64) -> Result<(), SimError> {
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

/// A validated experiment: the plant, the gains, the target sampled on the half-step grid.
#[derive(Debug)]
pub struct Experiment<const N: usize> {
    pub settings: Settings,
    pub(crate) plant: Plant<N>,
    pub pd: TaskPd,
    pub learning_gain: Matrix2<f64>,
    pub q0: SVector<f64, N>,
    /// Number of integration steps; samples are t_i = i·dt, i = 0..=steps.
    pub steps: usize,
    /// The effective time step T/steps [s].
    pub dt: f64,
    /// The curve the arm is asked to follow (after anchoring).
    pub curve: Box<dyn Curve>,
    /// The curve through the arm's start point, used for the ideal signal.
    pub(crate) ideal_curve_offset: Vector2<f64>,
    /// x_d, ẋ_d, ẍ_d at t = j·dt/2, j = 0..=2·steps.
    pub(crate) target: Vec<CurvePoint>,
    /// Whether the pen writes at t_i, i = 0..=steps; `None` when the curve has no
    /// pen-up moves (every sample inked).
    pub inked: Option<Vec<bool>>,
}

impl<const N: usize> Experiment<N> {
    /// Validates every setting and samples the target.
    pub fn new(settings: &Settings) -> Result<Self, SimError> {
        let arm = Arm::<N>::new(&settings.arm)?;
        let g = &settings.gains;
        let pd = TaskPd {
            stiffness: require_positive("gains.stiffness", g.stiffness)?,
            damping_ratio: require_positive("gains.damping_ratio", g.damping_ratio)?,
        };
        let zeta0 = require_positive("gains.joint_damping_scale", g.joint_damping_scale)?;
        let phi = g.learning_gain.matrix();
        for v in phi.iter() {
            require_finite("gains.learning_gain", *v)?;
        }
        let sym = (phi + phi.transpose()) * 0.5;
        if !(sym[(0, 0)] > 0.0 && sym.determinant() > 0.0) {
            let value = match g.learning_gain {
                LearningGain::Scalar(s) => s,
                LearningGain::Matrix(_) => sym.symmetric_eigenvalues().min(),
            };
            return Err(SimError::invalid(
                "gains.learning_gain",
                value,
                "Φ must be positive definite (a positive scalar, or a matrix whose symmetric part has positive eigenvalues)",
            ));
        }
        let task = &settings.task;
        let (steps, dt) = step_count("task.", task.duration, task.dt)?;
        let duration = task.duration;
        if task.initial_posture_deg.len() != N {
            return Err(SimError::WrongLength {
                field: "task.initial_posture_deg".into(),
                got: task.initial_posture_deg.len(),
                expected: N,
            });
        }
        let mut q0 = SVector::<f64, N>::zeros();
        for (i, d) in task.initial_posture_deg.iter().enumerate() {
            q0[i] = require_finite(&format!("task.initial_posture_deg[{i}]"), *d)?.to_radians();
        }
        let start = arm.endpoint(&q0);
        let raw = task.curve.build(duration)?;
        check_curve_geometry(raw.as_ref(), arm.reach())?;
        let x0 = raw.eval(0.0).x;
        let offset = start - x0;
        let (curve, ideal_offset): (Box<dyn Curve>, _) = match task.anchor {
            Anchor::Arm => (Box::new(Shifted { curve: raw, offset }), Vector2::zeros()),
            Anchor::Curve => {
                if offset.norm() > MAX_START_OFFSET {
                    return Err(SimError::CurveStart {
                        x0: x0.x,
                        y0: x0.y,
                        ax: start.x,
                        ay: start.y,
                        distance_mm: offset.norm() * 1e3,
                        tolerance_mm: MAX_START_OFFSET * 1e3,
                    });
                }
                (raw, offset)
            }
        };
        let reach = arm.reach();
        let mut target = Vec::with_capacity(2 * steps + 1);
        for j in 0..=2 * steps {
            let t = j as f64 * 0.5 * dt;
            let p = curve.eval(t);
            let r = p.x.norm();
            // Also refuses a NaN radius.
            if r.is_nan() || r >= reach {
                return Err(SimError::OutsideWorkspace {
                    t,
                    x: p.x.x,
                    y: p.x.y,
                    radius: r,
                    reach,
                });
            }
            target.push(p);
        }
        let inked = curve
            .has_pen_ups()
            .then(|| (0..=steps).map(|i| curve.inked(i as f64 * dt)).collect());
        let gravity = Gravity::new(&arm, &settings.gravity)?;
        Ok(Experiment {
            settings: settings.clone(),
            plant: Plant::new(arm, zeta0).with_gravity(gravity),
            pd,
            learning_gain: phi,
            q0,
            steps,
            dt,
            curve,
            ideal_curve_offset: ideal_offset,
            target,
            inked,
        })
    }

    pub fn arm(&self) -> &Arm<N> {
        &self.plant.arm
    }

    /// The gravity model, `None` in the horizontal plane.
    pub fn gravity(&self) -> Option<&Gravity<N>> {
        self.plant.gravity.as_ref()
    }

    /// The feedforward of trial 1: zero in the horizontal plane, else what holds the
    /// endpoint still at q(0) (see [`Gravity::hold_force`]).
    pub fn initial_feedforward(&self) -> Vector2<f64> {
        match self.gravity() {
            Some(g) => g.hold_force(self.arm(), &self.q0),
            None => Vector2::zeros(),
        }
    }

    pub fn duration(&self) -> f64 {
        self.dt * self.steps as f64
    }

    /// Sample times t_i = i·dt, i = 0..=steps.
    pub fn times(&self) -> Vec<f64> {
        (0..=self.steps).map(|i| i as f64 * self.dt).collect()
    }

    /// The target at sample i.
    pub fn target_at(&self, i: usize) -> &CurvePoint {
        &self.target[2 * i]
    }

    /// The target at an RK4 stage of the step starting at sample `step`.
    #[inline(always)]
    pub(crate) fn target_at_stage(&self, step: usize, stage: usize) -> &CurvePoint {
        &self.target[half_step_index(step, stage)]
    }

    /// The target sampled at t_i, i = 0..=steps, as points [m].
    pub fn target_path(&self) -> Vec<[f64; 2]> {
        (0..=self.steps)
            .map(|i| self.target_at(i).x.into())
            .collect()
    }
}

/// The arm and its start posture q(0) of a preset's settings, validated.
pub fn arm_and_start<const N: usize>(
    settings: &Settings,
) -> Result<(Arm<N>, SVector<f64, N>), SimError> {
    let arm = Arm::<N>::new(&settings.arm)?;
    let q0 = posture_from_deg::<N>(
        "task.initial_posture_deg",
        &settings.task.initial_posture_deg,
    )?;
    Ok((arm, q0))
}
