//! The handwriting task of Sections 7–8: its settings (the `handwriting-*` presets), their
//! validation, and the curve laid out on the surface.
//!
//! Any planar [`CurveSpec`] is read in the surface's chart (u, v) (see
//! [`crate::sim::tools::surface`]): x_d(t) = X(u(t)), ẋ_d = X_u u̇ + X_v v̇,
//! ẍ_d = X_u ü + X_v v̈ + X_uu u̇² + 2 X_uv u̇ v̇ + X_vv v̇². The default is the paper's α
//! at half size (amplitudes 0.0375, 0.050 m) centred on the chart's origin.
//!
//! The arm is a **proposed** model (the paper gives no geometry); presets say so. The
//! start posture must put the pen on x_d(0); `task.assemble = true` moves it there first
//! by q ← q − J⁺(x(q) − x_d(0)).

use std::sync::Arc;

use nalgebra::{Matrix3, Vector3, Vector4};
use serde::{Deserialize, Serialize};

use super::curve::Curve;
use super::reality::{NoiseSettings, PlantSettings};
use super::settings::step_count;
use super::spec::CurveSpec;
use crate::sim::error::{SimError, require_finite, require_positive};
use crate::sim::mechanics::gravity::{Compensation, InitialFeedforward};
use crate::sim::mechanics::gravity::{GravitySettings, MAX_GRAVITY, STANDARD_GRAVITY};
use crate::sim::mechanics::spatial::{SpatialArm, SpatialArmParams};
use crate::sim::tools::surface::{Surface, SurfaceSpec};

/// The start posture is on the curve when the pen is this close to x_d(0) [m].
pub const START_TOLERANCE: f64 = 1e-9;
/// The smallest σ_min(J) accepted at the start posture [m/rad].
pub const MIN_START_SIGMA: f64 = 0.02;

/// Φ as a scalar multiple of the 3 × 3 identity or a full 3 × 3 matrix (rows).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "expected a number φ (Φ = φ I) or a 3 × 3 matrix [[…], […], […]]"
)]
pub enum LearningGain3 {
    Scalar(f64),
    Matrix([[f64; 3]; 3]),
}

impl LearningGain3 {
    pub fn matrix(&self) -> Matrix3<f64> {
        match *self {
            LearningGain3::Scalar(s) => Matrix3::identity() * s,
            LearningGain3::Matrix(m) => Matrix3::from_fn(|i, j| m[i][j]),
        }
    }
}

/// The desired pressing force f_d(t): a constant or a piecewise-linear profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    deny_unknown_fields,
    expecting = "expected a force [N] (a number) or a profile { times = [..], values = [..] } with no other keys"
)]
pub enum PressingForce {
    Constant(f64),
    Profile {
        /// Knot times [s], increasing; f_d is held constant outside them.
        times: Vec<f64>,
        /// f_d at the knots [N], each > 0.
        values: Vec<f64>,
    },
}

impl PressingForce {
    /// f_d(t) [N].
    pub fn at(&self, t: f64) -> f64 {
        match self {
            PressingForce::Constant(f) => *f,
            PressingForce::Profile { times, values } => {
                let i = times.partition_point(|&k| k <= t);
                if i == 0 {
                    values[0]
                } else if i >= times.len() {
                    values[values.len() - 1]
                } else {
                    let (t0, t1) = (times[i - 1], times[i]);
                    let s = (t - t0) / (t1 - t0);
                    values[i - 1] + s * (values[i] - values[i - 1])
                }
            }
        }
    }

    fn validate(&self) -> Result<(), SimError> {
        let positive = |field: String, f: f64| -> Result<(), SimError> {
            let f = require_finite(&field, f)?;
            if f <= 0.0 {
                return Err(SimError::invalid(
                    field,
                    f,
                    "the pressing force f_d must be greater than zero (the pen pushes on the surface)",
                ));
            }
            Ok(())
        };
        match self {
            PressingForce::Constant(f) => positive("task.pressing_force".into(), *f),
            PressingForce::Profile { times, values } => {
                if times.len() != values.len() || times.is_empty() {
                    return Err(SimError::WrongLength {
                        field: "task.pressing_force.values".into(),
                        got: values.len(),
                        expected: times.len().max(1),
                    });
                }
                for (i, f) in values.iter().enumerate() {
                    positive(format!("task.pressing_force.values[{i}]"), *f)?;
                }
                for (i, t) in times.iter().enumerate() {
                    let t = require_finite(&format!("task.pressing_force.times[{i}]"), *t)?;
                    if i > 0 && t <= times[i - 1] {
                        return Err(SimError::invalid(
                            format!("task.pressing_force.times[{i}]"),
                            t,
                            "the knot times must increase",
                        ));
                    }
                }
                Ok(())
            }
        }
    }
}

/// Gains of eqs. (76)–(77).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandwritingGains {
    /// κ [N/m].
    pub stiffness: f64,
    /// ζ [–], in [0.5, 2] in the paper.
    pub damping_ratio: f64,
    /// ζ0 [–]: C0 = ζ0 diag(c).
    pub joint_damping_scale: f64,
    /// Φ of eq. (77) [N·s/m].
    pub learning_gain: LearningGain3,
    /// ψ of eq. (77), in (0, 1).
    pub force_gain: f64,
}

/// The task: duration, step, start posture, curve, pressing force.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandwritingTaskSettings {
    /// T [s].
    pub duration: f64,
    /// RK4 step [s].
    pub dt: f64,
    /// q(0) [deg]: yaw, shoulder pitch, elbow, wrist (relative).
    pub initial_posture_deg: [f64; 4],
    /// Move q(0) onto x_d(0) first (q ← q − J⁺(x(q) − x_d(0))).
    #[serde(default)]
    pub assemble: bool,
    /// f_d [N].
    pub pressing_force: PressingForce,
    /// T_s of the Baumgarte stabilisation [s], at least 2 dt.
    #[serde(default = "default_stabilisation")]
    pub stabilisation_time: f64,
    /// The curve in the surface's chart (u, v) [m].
    pub curve: CurveSpec,
}

fn default_stabilisation() -> f64 {
    0.02
}

/// Settings of the handwriting experiment, as stored in `assets/presets/handwriting-*.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandwritingSettings {
    #[serde(default)]
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// "proposed": the arm's geometry is not the paper's (it gives none).
    #[serde(default)]
    pub model: String,
    pub arm: SpatialArmParams,
    pub surface: SurfaceSpec,
    pub gains: HandwritingGains,
    pub task: HandwritingTaskSettings,
    #[serde(default)]
    pub gravity: GravitySettings,
    /// The true arm, when it is not the model (`arm`): its masses, centres of mass,
    /// inertias and damping; absent: it is.
    #[serde(default, skip_serializing_if = "PlantSettings::is_exact")]
    pub plant: PlantSettings,
    /// Noise on the measured x, ẋ and pressing force; absent: perfect sensors.
    #[serde(default, skip_serializing_if = "NoiseSettings::is_off")]
    pub noise: NoiseSettings,
}

/// x_d, ẋ_d, ẍ_d in E³.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpacePoint {
    pub x: Vector3<f64>,
    pub xd: Vector3<f64>,
    pub xdd: Vector3<f64>,
}

/// A planar curve laid out on a surface through its chart.
#[derive(Debug, Clone)]
pub struct SurfaceCurve {
    pub curve: Arc<dyn Curve>,
    pub surface: Arc<dyn Surface>,
}

impl SurfaceCurve {
    /// x_d(t) and its derivatives by the chain rule.
    pub fn eval(&self, t: f64) -> SpacePoint {
        let p = self.curve.eval(t);
        let c = self.surface.chart(p.x.x, p.x.y);
        let (ud, vd) = (p.xd.x, p.xd.y);
        SpacePoint {
            x: c.x,
            xd: c.xu * ud + c.xv * vd,
            xdd: c.xu * p.xdd.x
                + c.xv * p.xdd.y
                + c.xuu * (ud * ud)
                + c.xuv * (2.0 * ud * vd)
                + c.xvv * (vd * vd),
        }
    }
}

/// A validated handwriting task.
#[derive(Debug, Clone)]
pub struct HandwritingTask {
    pub settings: HandwritingSettings,
    pub arm: SpatialArm,
    pub surface: Arc<dyn Surface>,
    pub curve: SurfaceCurve,
    /// q(0) [rad], on x_d(0).
    pub q0: Vector4<f64>,
    pub steps: usize,
    pub dt: f64,
    /// x_d on the half-step grid t_j = j dt / 2 (2 steps + 1 points).
    pub target: Vec<SpacePoint>,
    /// f_d(t_i) at the samples [N].
    pub pressing_force: Vec<f64>,
    /// n(x_d(t_i)) at the samples.
    pub target_normal: Vec<Vector3<f64>>,
    pub stiffness: f64,
    pub damping_ratio: f64,
    pub zeta0: f64,
    pub learning_gain: Matrix3<f64>,
    pub force_gain: f64,
    pub stabilisation_time: f64,
    /// γ of the potential U = Σ γ_j sin θ_j (zero without gravity).
    pub gravity: [f64; 3],
    pub compensation: Compensation,
    pub initial_feedforward: InitialFeedforward,
}

/// A curved surface must hold the curve: laid out from the chart's origin, it may go a
/// quarter of the way round (π R / 2) — on the sphere from the top, on the cylinder
/// around its axis — and no farther (beyond, the pen would write on the underside).
fn check_room(
    surface: &SurfaceSpec,
    curve: &dyn crate::sim::task::curve::Curve,
) -> Result<(), SimError> {
    let (radius, around): (f64, fn(nalgebra::Vector2<f64>) -> f64) = match surface {
        SurfaceSpec::Sphere { radius, .. } => (*radius, |p| p.norm()),
        SurfaceSpec::Cylinder { radius, .. } => (*radius, |p| p.y.abs()),
        SurfaceSpec::Plane { .. } => return Ok(()),
    };
    let n = 512;
    let far = (0..=n)
        .map(|i| around(curve.eval(curve.duration() * i as f64 / n as f64).x))
        .fold(0.0, f64::max);
    if far > std::f64::consts::FRAC_PI_2 * radius {
        return Err(SimError::invalid(
            "surface.radius",
            radius,
            "too small for the curve: laid out on it, the curve goes more than a quarter of the way round (π R / 2) from the chart's origin",
        ));
    }
    Ok(())
}

/// Moves q onto the tip position `x`: q ← q − J⁺(x(q) − x) (Newton on the fibre).
pub fn assemble(
    arm: &SpatialArm,
    q: Vector4<f64>,
    x: &Vector3<f64>,
) -> Result<Vector4<f64>, SimError> {
    let mut q = q;
    let mut res = f64::INFINITY;
    for _ in 0..50 {
        let e = arm.tip(&q) - x;
        res = e.norm();
        if res < 1e-14 {
            return Ok(q);
        }
        let j = arm.jacobian(&q);
        let jjt = (j * j.transpose())
            .cholesky()
            .ok_or(SimError::SingularJacobian {
                t: 0.0,
                sigma_min: 0.0,
                limit: MIN_START_SIGMA,
            })?;
        q -= j.transpose() * jjt.solve(&e);
    }
    if res < 1e-12 {
        return Ok(q);
    }
    Err(SimError::NoConvergence {
        what: "the assembly of q(0) (`task.initial_posture_deg`) onto the curve's start x_d(0), \
               which may be beyond the arm's reach,"
            .into(),
        iterations: 50,
        residual: res,
        tolerance: 1e-12,
    })
}

/// The gains of eqs. (76)–(77), each checked.
struct CheckedGains {
    stiffness: f64,
    damping_ratio: f64,
    zeta0: f64,
    /// Φ, positive semi-definite.
    phi: Matrix3<f64>,
    /// ψ, in (0, 1).
    psi: f64,
}

impl CheckedGains {
    fn new(g: &HandwritingGains) -> Result<Self, SimError> {
        let stiffness = require_positive("gains.stiffness", g.stiffness)?;
        let damping_ratio = require_positive("gains.damping_ratio", g.damping_ratio)?;
        let zeta0 = require_finite("gains.joint_damping_scale", g.joint_damping_scale)?;
        if zeta0 < 0.0 {
            return Err(SimError::invalid(
                "gains.joint_damping_scale",
                zeta0,
                "must not be negative",
            ));
        }
        let phi = g.learning_gain.matrix();
        if phi.iter().any(|v| !v.is_finite()) {
            return Err(SimError::invalid(
                "gains.learning_gain",
                f64::NAN,
                "must be finite",
            ));
        }
        let sym = (phi + phi.transpose()) * 0.5;
        let lmin = sym.symmetric_eigenvalues().min();
        if lmin < 0.0 {
            return Err(SimError::invalid(
                "gains.learning_gain",
                lmin,
                "Φ must be positive semi-definite (a scalar ≥ 0, or a matrix whose symmetric part has no negative eigenvalue)",
            ));
        }
        let psi = require_finite("gains.force_gain", g.force_gain)?;
        if !(psi > 0.0 && psi < 1.0) {
            return Err(SimError::invalid(
                "gains.force_gain",
                psi,
                "ψ of eq. (77) must lie in (0, 1)",
            ));
        }
        Ok(CheckedGains {
            stiffness,
            damping_ratio,
            zeta0,
            phi,
            psi,
        })
    }
}

/// The arm the task integrates: the true one. The controller needs of it only J (the
/// lengths, which a model error here leaves alone) and its gravity compensation, computed
/// for the arm that moves.
fn true_spatial_arm(s: &HandwritingSettings) -> Result<SpatialArm, SimError> {
    if s.plant.is_exact() {
        return SpatialArm::new(&s.arm);
    }
    let p = s.plant.error.true_spatial_params(&s.arm, s.plant.seed)?;
    SpatialArm::new(&p).map_err(|e| SimError::Preset {
        name: "plant.error".into(),
        message: format!("the true arm is not an arm: {e}"),
    })
}

/// q(0) of the task's posture, moved onto the curve's start `x0` when the task says so
/// ([`assemble`]): the pen there, and J far from singular.
fn start_posture(
    arm: &SpatialArm,
    t: &HandwritingTaskSettings,
    x0: &Vector3<f64>,
) -> Result<Vector4<f64>, SimError> {
    let mut q0 = Vector4::from_fn(|i, _| t.initial_posture_deg[i].to_radians());
    for (i, v) in t.initial_posture_deg.iter().enumerate() {
        require_finite(&format!("task.initial_posture_deg[{i}]"), *v)?;
    }
    if t.assemble {
        q0 = assemble(arm, q0, x0)?;
    }
    let miss = (arm.tip(&q0) - x0).norm();
    if miss > START_TOLERANCE {
        return Err(SimError::invalid(
            "task.initial_posture_deg",
            miss,
            "the pen at q(0) is not at the curve's start x_d(0) on the surface (the value is the distance in m); \
             set `task.assemble = true` to move it there (Newton steps through the pseudo-inverse of J)",
        ));
    }
    let sigma = arm.jacobian_sigma_min(&q0);
    if sigma < MIN_START_SIGMA {
        return Err(SimError::SingularJacobian {
            t: 0.0,
            sigma_min: sigma,
            limit: MIN_START_SIGMA,
        });
    }
    Ok(q0)
}

impl HandwritingTask {
    /// Validates `settings` (every error names its field) and samples the target.
    pub fn new(settings: &HandwritingSettings) -> Result<Self, SimError> {
        let s = settings;
        s.noise.check()?;
        let arm = true_spatial_arm(s)?;
        let surface: Arc<dyn Surface> = Arc::from(s.surface.build()?);
        let g = CheckedGains::new(&s.gains)?;
        let t = &s.task;
        let (steps, dt) = step_count("task.", t.duration, t.dt)?;
        let t_s = require_positive("task.stabilisation_time", t.stabilisation_time)?;
        if t_s < 2.0 * dt {
            return Err(SimError::invalid(
                "task.stabilisation_time",
                t_s,
                "the Baumgarte time T_s must be at least 2 dt",
            ));
        }
        t.pressing_force.validate()?;
        let ga = require_finite("gravity.acceleration", s.gravity.acceleration)?;
        if !(0.0..=MAX_GRAVITY).contains(&ga) {
            return Err(SimError::invalid(
                "gravity.acceleration",
                ga,
                format!("must be between 0 and {MAX_GRAVITY} m/s²"),
            ));
        }
        let planar: Arc<dyn crate::sim::task::curve::Curve> = Arc::from(t.curve.build(t.duration)?);
        check_room(&s.surface, planar.as_ref())?;
        let curve = SurfaceCurve {
            curve: planar,
            surface: surface.clone(),
        };
        let target: Vec<SpacePoint> = (0..=2 * steps)
            .map(|j| curve.eval(j as f64 * 0.5 * dt))
            .collect();
        let q0 = start_posture(&arm, t, &target[0].x)?;
        let pressing_force = (0..=steps)
            .map(|i| t.pressing_force.at(i as f64 * dt))
            .collect();
        let target_normal = (0..=steps)
            .map(|i| surface.gradient(&target[2 * i].x))
            .collect();
        Ok(HandwritingTask {
            settings: s.clone(),
            gravity: arm.gravity_coefficients(ga),
            arm,
            surface,
            curve,
            q0,
            steps,
            dt,
            target,
            pressing_force,
            target_normal,
            stiffness: g.stiffness,
            damping_ratio: g.damping_ratio,
            zeta0: g.zeta0,
            learning_gain: g.phi,
            force_gain: g.psi,
            stabilisation_time: t_s,
            compensation: s.gravity.compensation,
            initial_feedforward: s.gravity.initial_feedforward,
        })
    }

    /// The sample times t_i = i dt.
    pub fn times(&self) -> Vec<f64> {
        (0..=self.steps).map(|i| i as f64 * self.dt).collect()
    }
}

impl HandwritingSettings {
    /// The settings of docs/handwriting.md on the table (the built-in preset's values).
    pub fn proposed_table() -> Self {
        HandwritingSettings {
            name: "handwriting-table".into(),
            description: String::new(),
            model: "proposed".into(),
            arm: SpatialArmParams::proposed(),
            surface: SurfaceSpec::table(),
            gains: HandwritingGains {
                stiffness: 10.0,
                damping_ratio: 2.0,
                joint_damping_scale: 0.5,
                learning_gain: LearningGain3::Scalar(10.0),
                force_gain: 0.5,
            },
            task: HandwritingTaskSettings {
                duration: 2.0,
                dt: 0.001,
                initial_posture_deg: [-4.76, -80.10, 72.13, -39.04],
                assemble: true,
                pressing_force: PressingForce::Constant(1.0),
                stabilisation_time: 0.02,
                curve: CurveSpec::Alpha {
                    center: [0.0, 0.0],
                    amplitude: [0.0375, 0.050],
                    frequency_ratio: 1.5,
                },
            },
            gravity: GravitySettings {
                acceleration: STANDARD_GRAVITY,
                compensation: Compensation::Full,
                initial_feedforward: InitialFeedforward::Hold,
            },
            plant: PlantSettings::default(),
            noise: NoiseSettings::default(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn task(surface: &str) -> HandwritingTask {
        let mut s = HandwritingSettings::proposed_table();
        s.surface = SurfaceSpec::named(surface).unwrap();
        HandwritingTask::new(&s).unwrap()
    }

    #[test]
    fn the_curve_lies_on_every_surface_with_tangent_velocity_and_consistent_acceleration() {
        for name in crate::sim::tools::surface::SURFACE_NAMES {
            let t = task(name);
            let mut worst = [0.0f64; 3];
            for p in &t.target {
                let l = t.surface.local(&p.x);
                worst[0] = worst[0].max(l.phi.abs());
                worst[1] = worst[1].max(l.normal.dot(&p.xd).abs());
                // d²φ/dt² = nᵀẍ + ẋᵀHẋ = 0 along the curve.
                worst[2] =
                    worst[2].max((l.normal.dot(&p.xdd) + p.xd.dot(&(l.hessian * p.xd))).abs());
            }
            assert!(worst[0] < 1e-12, "{name}: φ(x_d) = {}", worst[0]);
            assert!(worst[1] < 1e-12, "{name}: nᵀẋ_d = {}", worst[1]);
            assert!(worst[2] < 1e-10, "{name}: nᵀẍ_d + ẋ_dᵀHẋ_d = {}", worst[2]);
        }
    }

    #[test]
    fn the_derivatives_of_the_laid_out_curve_match_finite_differences() {
        for name in ["incline", "sphere", "cylinder"] {
            let t = task(name);
            let h = 1e-5;
            for k in 1..40 {
                let tt = 0.05 * k as f64;
                let p = t.curve.eval(tt);
                let (a, b) = (t.curve.eval(tt - h), t.curve.eval(tt + h));
                assert!(((b.x - a.x) / (2.0 * h) - p.xd).norm() < 1e-8);
                assert!(((b.xd - a.xd) / (2.0 * h) - p.xdd).norm() < 1e-6);
            }
        }
    }

    #[test]
    fn the_proposed_start_posture_is_on_the_table_after_assembly() {
        let t = task("table");
        let deg = t.q0.map(f64::to_degrees);
        let want = [-4.76, -80.10, 72.13, -39.04];
        for i in 0..4 {
            assert!((deg[i] - want[i]).abs() < 0.05, "{deg}");
        }
        let s = t.arm.jacobian_sigma_min(&t.q0);
        assert!(s > 0.1, "σ_min(J(q0)) = {s}");
    }

    #[test]
    fn bad_settings_are_refused_with_the_field() {
        let check = |f: &dyn Fn(&mut HandwritingSettings), field: &str| {
            let mut s = HandwritingSettings::proposed_table();
            f(&mut s);
            let e = HandwritingTask::new(&s).unwrap_err().to_string();
            assert!(e.contains(field), "{field}: {e}");
        };
        check(&|s| s.gains.force_gain = 1.0, "gains.force_gain");
        check(&|s| s.gains.force_gain = 0.0, "gains.force_gain");
        check(
            &|s| s.task.pressing_force = PressingForce::Constant(0.0),
            "task.pressing_force",
        );
        check(
            &|s| {
                s.task.pressing_force = PressingForce::Profile {
                    times: vec![0.0, 1.0],
                    values: vec![1.0, -1.0],
                }
            },
            "task.pressing_force.values[1]",
        );
        check(
            &|s| {
                s.surface = SurfaceSpec::Sphere {
                    center: [0.4, 0.0, -0.62],
                    radius: 0.0,
                }
            },
            "surface.radius",
        );
        check(&|s| s.task.assemble = false, "task.assemble = true");
        check(
            &|s| s.task.stabilisation_time = 0.001,
            "task.stabilisation_time",
        );
        check(&|s| s.gains.stiffness = -1.0, "gains.stiffness");
    }

    #[test]
    fn a_profile_interpolates_and_holds_its_ends() {
        let f = PressingForce::Profile {
            times: vec![0.5, 1.5],
            values: vec![1.0, 2.0],
        };
        assert_eq!(f.at(0.0), 1.0);
        assert_eq!(f.at(1.0), 1.5);
        assert_eq!(f.at(2.0), 2.0);
    }
}
