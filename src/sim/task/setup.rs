//! The settings validated and compiled into what the simulation runs ([`Setup`]): the
//! arm, the task-space PD loop, the learning gain, q(0) and the sampled target.

use nalgebra::{Matrix2, SVector, Vector2};

use super::curve::{Curve, CurvePoint, Shifted};
use crate::sim::error::{SimError, require_finite, require_positive};
use crate::sim::mechanics::arm::Arm;
use crate::sim::mechanics::control::{Plant, TaskPd};
use crate::sim::mechanics::gravity::Gravity;
use crate::sim::mechanics::integrate::half_step_index;
use crate::sim::tools::checks::posture_from_deg;

use super::settings::{
    Anchor, Gains, LearningGain, MAX_START_OFFSET, Settings, TaskSettings, check_curve_geometry,
    step_count,
};

/// The arm the simulation integrates when it is not the model.
#[derive(Debug, Clone)]
pub(crate) struct Truth<const N: usize> {
    /// The true arm's dynamics (the same ζ0 and gravity settings as the model).
    pub plant: Plant<N>,
    /// The model's link lengths, which the controller's Jacobian uses, when they differ
    /// from the true ones.
    pub control_lengths: Option<[f64; N]>,
}

/// A validated experiment: the plant, the gains, the target sampled on the half-step grid.
#[derive(Debug)]
pub struct Setup<const N: usize> {
    pub settings: Settings,
    /// The model: what the controllers know (and, without [`Setup::truth`], the arm).
    pub(crate) plant: Plant<N>,
    /// The true arm when it is not the model (`None`: it is).
    pub(crate) truth: Option<Truth<N>>,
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

/// The task-space PD loop, ζ0 and Φ of the gains, each checked (Φ positive definite).
fn checked_gains(g: &Gains) -> Result<(TaskPd, f64, Matrix2<f64>), SimError> {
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
    Ok((pd, zeta0, phi))
}

/// The true arm of the settings' plant error, `None` when it is the model.
fn true_arm<const N: usize>(settings: &Settings) -> Result<Option<Arm<N>>, SimError> {
    if settings.plant.is_exact() {
        return Ok(None);
    }
    let p = settings
        .plant
        .error
        .true_params(&settings.arm, settings.plant.seed)?;
    let arm = Arm::<N>::new(&p).map_err(|e| SimError::Preset {
        name: "plant.error".into(),
        message: format!("the true arm is not an arm: {e}"),
    })?;
    Ok(Some(arm))
}

/// The task's curve over its duration, anchored as the task says to the arm's endpoint
/// `start` (shifted onto it, or checked to start there), and the offset of the curve
/// the ideal signal follows.
fn anchored_curve(
    task: &TaskSettings,
    start: Vector2<f64>,
    reach: f64,
) -> Result<(Box<dyn Curve>, Vector2<f64>), SimError> {
    let raw = task.curve.build(task.duration)?;
    check_curve_geometry(raw.as_ref(), reach)?;
    let x0 = raw.eval(0.0).x;
    let offset = start - x0;
    Ok(match task.anchor {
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
    })
}

/// x_d, ẋ_d, ẍ_d of `curve` at t = j·dt/2, j = 0..=2·steps, each inside the reach.
fn sampled_target(
    curve: &dyn Curve,
    steps: usize,
    dt: f64,
    reach: f64,
) -> Result<Vec<CurvePoint>, SimError> {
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
    Ok(target)
}

impl<const N: usize> Setup<N> {
    /// Validates every setting and samples the target.
    pub fn new(settings: &Settings) -> Result<Self, SimError> {
        let arm = Arm::<N>::new(&settings.arm)?;
        let (pd, zeta0, phi) = checked_gains(&settings.gains)?;
        let task = &settings.task;
        let (steps, dt) = step_count("task.", task.duration, task.dt)?;
        let q0 = posture_from_deg::<N>("task.initial_posture_deg", &task.initial_posture_deg)?;
        settings.noise.check()?;
        settings.disturbance.check()?;
        settings.learning.check(task.dt)?;
        let true_arm = true_arm::<N>(settings)?;
        // The curve is anchored where the arm's endpoint is: measured, so the true arm's.
        let start = true_arm.as_ref().unwrap_or(&arm).endpoint(&q0);
        let reach = arm.reach();
        let (curve, ideal_offset) = anchored_curve(task, start, reach)?;
        let target = sampled_target(curve.as_ref(), steps, dt, reach)?;
        let inked = curve
            .has_pen_ups()
            .then(|| (0..=steps).map(|i| curve.inked(i as f64 * dt)).collect());
        let gravity = Gravity::new(&arm, &settings.gravity)?;
        let truth = match true_arm {
            Some(t) => {
                let control_lengths = (t.lengths != arm.lengths).then_some(arm.lengths);
                let g = Gravity::new(&t, &settings.gravity)?;
                Some(Truth {
                    plant: Plant::new(t, zeta0).with_gravity(g),
                    control_lengths,
                })
            }
            None => None,
        };
        Ok(Setup {
            settings: settings.clone(),
            plant: Plant::new(arm, zeta0).with_gravity(gravity),
            truth,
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

    /// The model's arm: what the controllers know.
    pub fn arm(&self) -> &Arm<N> {
        &self.plant.arm
    }

    /// The arm that moves: the true arm, or the model when they are the same.
    pub fn true_arm(&self) -> &Arm<N> {
        &self.simulated().arm
    }

    /// The true arm differs from the model.
    pub fn has_truth(&self) -> bool {
        self.truth.is_some()
    }

    /// The plant the simulation integrates.
    pub(crate) fn simulated(&self) -> &Plant<N> {
        self.truth.as_ref().map_or(&self.plant, |t| &t.plant)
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
