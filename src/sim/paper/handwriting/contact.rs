//! The arm with its pen on the surface: index-1 constrained dynamics, Baumgarte-stabilised,
//! the contact force solved in every RK4 stage by a 1 × 1 Schur complement:
//!
//! ```text
//! G q̈ + (½Ġ + S) q̇ + C0 q̇ + g(q) = u + f Jᵀ n,        φ(x(q)) = 0
//! a0 = G⁻¹(u − h − C0 q̇ − g),   b = G⁻¹ Jᵀ n
//! γ  = −ẋᵀ H ẋ − nᵀ J̇q̇ − (2/T_s) nᵀẋ − φ/T_s²
//! f  = (γ − nᵀ J a0) / (nᵀ J b),   q̈ = a0 + f b
//! ```
//!
//! so that φ̈ + (2/T_s) φ̇ + φ/T_s² = 0 (critically damped drift). f ≥ 0 is the surface
//! pushing on the pen; the contact is bilateral, as in the paper: a negative f ("the pen
//! would lift") is reported, not switched to another model.
//!
//! The evaluation runs in the angles a = (q1, θ1, θ2, θ3) of [`AbsPosture`], where G is
//! blockdiag(G11, H(θ)) and J's columns are the links' own: the same equations after the
//! change of coordinates a = A q (so q̈ = A⁻¹ ä, and a torque u acts as A⁻ᵀ u). The time
//! loops integrate a, ȧ; [`constrained_motion`] and [`closed_loop`] take and give joint
//! angles. A loop is compiled for the surface's own type ([`on_surface`]).

use nalgebra::{Matrix3, Matrix3x4, Vector3, Vector4};

use crate::sim::error::SimError;
use crate::sim::mechanics::gravity::Compensation;
use crate::sim::mechanics::integrate::{half_step_index, rk4_step_offsets};
use crate::sim::mechanics::linalg::Spd3;
use crate::sim::mechanics::spatial::{
    AbsMotion, AbsPosture, SpatialArm, SpatialEval, abs_to_relative, abs_to_relative_torque,
    relative_to_abs_torque, spatial_angles,
};
use crate::sim::mechanics::trig::{CarriedTrig, LinkTrig, TrigCarrier};
use crate::sim::task::handwriting::{HandwritingTask, SpacePoint};
use crate::sim::tools::surface::{ContactTerms, KnownSurface, Surface};

/// One evaluation of the constrained arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// q̈ [rad/s²].
    pub qdd: Vector4<f64>,
    /// The contact force f [N] (≥ 0: the surface pushes on the pen).
    pub force: f64,
    /// The pen tip x(q) [m] and its velocity ẋ = J q̇ [m/s].
    pub x: Vector3<f64>,
    pub x_dot: Vector3<f64>,
    /// φ(x) [m] and n = ∇φ(x).
    pub phi: f64,
    pub normal: Vector3<f64>,
}

/// [`Contact`] in the angles a: ä instead of q̈.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AbsContact {
    pub acc: [f64; 4],
    pub force: f64,
    pub x: Vector3<f64>,
    pub x_dot: Vector3<f64>,
    pub phi: f64,
    pub normal: Vector3<f64>,
}

impl AbsContact {
    fn relative(&self) -> Contact {
        Contact {
            qdd: abs_to_relative(&self.acc).into(),
            force: self.force,
            x: self.x,
            x_dot: self.x_dot,
            phi: self.phi,
            normal: self.normal,
        }
    }
}

/// G_a = blockdiag(G11, H) inverted: 1/G11 and H⁻¹.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AbsInertia {
    inv_g11: f64,
    pitch: Spd3,
}

impl AbsInertia {
    #[inline(always)]
    pub fn new(p: &AbsPosture) -> Result<Self, Failure> {
        // Both tests are also false for NaN: a non-finite state is refused here.
        let (Some(pitch), true) = (Spd3::from_lower(p.h), p.g11 > 0.0) else {
            return Err(Failure::Inertia);
        };
        Ok(AbsInertia {
            inv_g11: 1.0 / p.g11,
            pitch,
        })
    }

    /// G_a⁻¹ r.
    #[inline(always)]
    pub fn solve(&self, r: &[f64; 4]) -> [f64; 4] {
        let x = self.pitch.solve(&Vector3::new(r[1], r[2], r[3]));
        [r[0] * self.inv_g11, x[0], x[1], x[2]]
    }
}

/// Why an evaluation failed, small and `Copy` so that a stage's result stays in
/// registers; [`Failure::at`] makes it the [`SimError`] of time t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Failure {
    /// G is not positive definite (also: the state is not finite).
    Inertia,
    /// nᵀ J G⁻¹ Jᵀ n (or J G⁻¹ Jᵀ) cannot be inverted; the value is the Schur complement.
    Singular(f64),
}

impl Failure {
    #[cold]
    pub fn at(self, t: f64) -> SimError {
        match self {
            Failure::Inertia => SimError::Diverged {
                t,
                what: "the inertia matrix is not positive definite (non-finite state)".into(),
            },
            Failure::Singular(schur) => SimError::SingularJacobian {
                t,
                sigma_min: schur.max(0.0).sqrt(),
                limit: 1e-6,
            },
        }
    }
}

/// J⁺J g with J⁺ = Jᵀ(JJᵀ)⁻¹: the part of g the null-space compensation (I − J⁺J) g
/// leaves out (zero where JJᵀ cannot be inverted).
fn range_part(j: &Matrix3x4<f64>, g: &Vector4<f64>) -> Vector4<f64> {
    match Spd3::new(&(j * j.transpose())) {
        Some(c) => j.transpose() * c.solve(&(j * g)),
        None => Vector4::zeros(),
    }
}

/// The joint torque the controller feeds forward against gravity, g_c (joint angles).
pub(crate) fn compensation_torque(
    task: &HandwritingTask,
    ev: &SpatialEval,
    g: &Vector4<f64>,
) -> Vector4<f64> {
    match task.compensation {
        Compensation::None => Vector4::zeros(),
        Compensation::Full => *g,
        Compensation::NullSpace => g - range_part(&ev.jac, g),
    }
}

#[inline(always)]
fn dot4(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

/// J_aᵀ F.
#[inline(always)]
fn jt_times(p: &AbsPosture, f: &Vector3<f64>) -> [f64; 4] {
    std::array::from_fn(|i| p.jac[i].dot(f))
}

/// The closed loop of a task on a surface of type `S`, with its constants.
pub(crate) struct Loop<'a, S: Surface + ?Sized> {
    pub task: &'a HandwritingTask,
    pub surface: &'a S,
    /// The diagonal of C0; ζ √κ, 2/T_s, 1/T_s².
    c0: [f64; 4],
    kd: f64,
    drift_d: f64,
    drift_p: f64,
}

/// A job to run on [`Loop`] for the task's surface as its own type (see [`on_surface`]).
pub(crate) trait OnSurface {
    type Output;
    fn run<S: Surface + ?Sized>(self, l: &Loop<'_, S>) -> Self::Output;
}

/// Runs `job` on the loop of `task`, compiled for the surfaces this program knows
/// (static calls, inlined), and through the trait object for any other.
pub(crate) fn on_surface<J: OnSurface>(task: &HandwritingTask, job: J) -> J::Output {
    match task.surface.known() {
        KnownSurface::Plane(s) => job.run(&Loop::new(task, s)),
        KnownSurface::Sphere(s) => job.run(&Loop::new(task, s)),
        KnownSurface::Cylinder(s) => job.run(&Loop::new(task, s)),
        KnownSurface::Other => job.run(&Loop::new(task, &*task.surface)),
    }
}

impl<'a, S: Surface + ?Sized> Loop<'a, S> {
    pub fn new(task: &'a HandwritingTask, surface: &'a S) -> Self {
        let t_s = task.stabilisation_time;
        Loop {
            task,
            surface,
            c0: task.arm.damping_coefficients(task.zeta0),
            kd: task.damping_ratio * task.stiffness.sqrt(),
            drift_d: 2.0 / t_s,
            drift_p: 1.0 / (t_s * t_s),
        }
    }

    fn arm(&self) -> &SpatialArm {
        &self.task.arm
    }

    /// The arm's posture at the trigonometry of a (as a time loop carries it).
    #[inline(always)]
    pub fn posture<T: CarriedTrig<4>>(&self, t: &T) -> AbsPosture {
        self.arm().abs_posture(&t.link_trig())
    }

    /// (g − g_c) in the angles a: the gravity the controller leaves to the arm.
    #[inline(always)]
    fn uncompensated_gravity(&self, p: &AbsPosture) -> [f64; 4] {
        match self.task.compensation {
            Compensation::Full => [0.0; 4],
            Compensation::None => SpatialArm::abs_gravity(&self.task.gravity, &p.cos),
            Compensation::NullSpace => self.null_space_residual(p.jac, p.cos),
        }
    }

    /// A⁻ᵀ J⁺J g: the null-space compensation's residual, computed in joint angles, at
    /// the posture with Jacobian columns `jac` and cos θ = `cos` (passed by value: a
    /// reference would keep the whole posture in memory on every path).
    #[inline(never)]
    fn null_space_residual(&self, jac: [Vector3<f64>; 4], cos: [f64; 3]) -> [f64; 4] {
        let g = abs_to_relative_torque(&SpatialArm::abs_gravity(&self.task.gravity, &cos));
        // J = J_a A: the pitch columns of J are suffix sums of J_a's.
        let c3 = jac[3];
        let c2 = jac[2] + c3;
        let c1 = jac[1] + c2;
        let j = Matrix3x4::from_columns(&[jac[0], c1, c2, c3]);
        relative_to_abs_torque(&range_part(&j, &g.into()).into())
    }

    /// The constrained acceleration for the driving torque `drive` (in the angles a, every
    /// torque but the velocity terms, damping, uncompensated gravity and the contact).
    #[inline(always)]
    fn contact(
        &self,
        p: &AbsPosture,
        m: &AbsMotion,
        terms: &ContactTerms,
        jtn: &[f64; 4],
        w: &[f64; 4],
        drive: &[f64; 4],
    ) -> Result<AbsContact, Failure> {
        let n = terms.normal;
        let inertia = AbsInertia::new(p)?;
        let damping = SpatialArm::abs_damping(&self.c0, w);
        let r: [f64; 4] = std::array::from_fn(|i| drive[i] - m.velocity[i] - damping[i]);
        let a0 = inertia.solve(&r);
        let b = inertia.solve(jtn);
        let gamma = -terms.curvature
            - n.dot(&m.jdot_w)
            - self.drift_d * n.dot(&m.x_dot)
            - self.drift_p * terms.phi;
        let schur = dot4(jtn, &b);
        if schur.is_nan() || schur <= 1e-12 {
            return Err(Failure::Singular(schur));
        }
        let force = (gamma - dot4(jtn, &a0)) / schur;
        Ok(AbsContact {
            acc: std::array::from_fn(|i| a0[i] + b[i] * force),
            force,
            x: p.x,
            x_dot: m.x_dot,
            phi: terms.phi,
            normal: n,
        })
    }

    /// The closed loop of eq. (76) at posture `p`, velocity ȧ = `w`:
    /// u = g_c + Jᵀ[−κ Δx − ζ√κ Δẋ + v − σ n].
    #[inline(always)]
    pub fn closed_loop(
        &self,
        p: &AbsPosture,
        w: &[f64; 4],
        target: &SpacePoint,
        v: &Vector3<f64>,
        sigma: f64,
    ) -> Result<AbsContact, Failure> {
        let m = self.arm().abs_motion(p, w);
        let terms = self.surface.contact_terms(&p.x, &m.x_dot);
        // Jᵀ(F − σ n) with F the PD force and the learnt v; Jᵀn serves the contact too.
        let force = -(p.x - target.x) * self.task.stiffness - (m.x_dot - target.xd) * self.kd + v;
        let jtf = jt_times(p, &force);
        let jtn = jt_times(p, &terms.normal);
        let residual = self.uncompensated_gravity(p);
        let drive: [f64; 4] = std::array::from_fn(|i| jtf[i] - sigma * jtn[i] - residual[i]);
        self.contact(p, &m, &terms, &jtn, w, &drive)
    }

    /// The arm under the joint torque `u` (in the angles a, A⁻ᵀ u), gravity and damping
    /// its own.
    #[inline(always)]
    fn constrained(
        &self,
        p: &AbsPosture,
        w: &[f64; 4],
        u: &[f64; 4],
    ) -> Result<AbsContact, Failure> {
        let m = self.arm().abs_motion(p, w);
        let terms = self.surface.contact_terms(&p.x, &m.x_dot);
        let g = SpatialArm::abs_gravity(&self.task.gravity, &p.cos);
        let drive: [f64; 4] = std::array::from_fn(|i| u[i] - g[i]);
        self.contact(p, &m, &terms, &jt_times(p, &terms.normal), w, &drive)
    }

    /// ä and the endpoint force F of the constrained ideal motion (see [`super::ideal`]):
    /// [G −Jᵀ; J 0] [ä; F] = [−h − C0 q̇ − (g − g_c); a* − J̇ȧ].
    #[inline(always)]
    pub fn ideal(
        &self,
        p: &AbsPosture,
        w: &[f64; 4],
        target: &SpacePoint,
    ) -> Result<([f64; 4], Vector3<f64>), Failure> {
        let m = self.arm().abs_motion(p, w);
        let damping = SpatialArm::abs_damping(&self.c0, w);
        let residual = self.uncompensated_gravity(p);
        let r: [f64; 4] = std::array::from_fn(|i| m.velocity[i] + damping[i] + residual[i]);
        let inv = AbsInertia::new(p)?;
        let ginv_r = inv.solve(&r);
        // The columns of G⁻¹ Jᵀ: G⁻¹ applied to the rows of J.
        let rows: [[f64; 4]; 3] = std::array::from_fn(|c| {
            inv.solve(&[p.jac[0][c], p.jac[1][c], p.jac[2][c], p.jac[3][c]])
        });
        let j_times = |y: &[f64; 4]| -> Vector3<f64> {
            p.jac[0] * y[0] + p.jac[1] * y[1] + p.jac[2] * y[2] + p.jac[3] * y[3]
        };
        let (m0, m1, m2) = (j_times(&rows[0]), j_times(&rows[1]), j_times(&rows[2]));
        let mm = Matrix3::from_columns(&[m0, m1, m2]);
        let t_s_terms = (m.x_dot - target.xd) * self.drift_d + (p.x - target.x) * self.drift_p;
        let a_star = target.xdd - t_s_terms;
        let rhs = a_star - m.jdot_w + j_times(&ginv_r);
        let force = Spd3::new(&mm).ok_or(Failure::Singular(0.0))?.solve(&rhs);
        let acc = std::array::from_fn(|i| {
            rows[0][i] * force[0] + rows[1][i] * force[1] + rows[2][i] * force[2] - ginv_r[i]
        });
        Ok((acc, force))
    }
}

/// How a step of [`Stepper::step`] failed.
pub(crate) enum StepError {
    /// A stage's evaluation failed at time t.
    Stage(Failure, f64),
    /// The state it reached is not finite.
    NotFinite,
}

impl StepError {
    /// The [`SimError`] of this failure: a stage's at its own time, a non-finite state
    /// as "`what` is not finite" at `t`.
    #[cold]
    pub fn at(self, t: f64, what: &str) -> SimError {
        match self {
            StepError::Stage(f, tj) => f.at(tj),
            StepError::NotFinite => SimError::Diverged {
                t,
                what: format!("{what} is not finite"),
            },
        }
    }
}

/// The arm's state along a time loop, in the angles a: a, ȧ and the trigonometry of a
/// carried by angle addition (see [`TrigCarrier`]).
pub(crate) struct Stepper {
    pub a: [f64; 4],
    pub w: [f64; 4],
    trig: TrigCarrier<4, LinkTrig<4>>,
}

impl Stepper {
    /// At rest at joint angles q.
    pub fn at_rest(q: &Vector4<f64>) -> Self {
        let a = spatial_angles(q);
        Stepper {
            a,
            w: [0.0; 4],
            trig: TrigCarrier::new(&a),
        }
    }

    /// The posture at a.
    #[inline(always)]
    pub fn posture<S: Surface + ?Sized>(&self, l: &Loop<'_, S>) -> AbsPosture {
        l.posture(&self.trig.base)
    }

    /// One RK4 step of length dt from step `i`: `acc0` is ä at its start (evaluated where
    /// the caller records the sample), `accel(stage, posture, ȧ, j)` the acceleration of
    /// the other stages, with j the stage's index on the half-step grid.
    #[inline(always)]
    pub fn step<S: Surface + ?Sized>(
        &mut self,
        l: &Loop<'_, S>,
        i: usize,
        acc0: &[f64; 4],
        mut accel: impl FnMut(usize, &AbsPosture, &[f64; 4], usize) -> Result<[f64; 4], Failure>,
    ) -> Result<(), StepError> {
        let dt = l.task.dt;
        let mut failed = None;
        let trig = &self.trig;
        let (a_new, w_new, delta) = rk4_step_offsets(
            &self.a,
            &self.w,
            acc0,
            dt,
            #[inline(always)]
            |stage, d, ws| {
                let p = l.posture(&trig.at(stage, d));
                let j = half_step_index(i, stage);
                accel(stage, &p, ws, j).unwrap_or_else(|e| {
                    failed.get_or_insert((e, 0.5 * dt * j as f64));
                    [0.0; 4]
                })
            },
        );
        if let Some((e, tj)) = failed {
            return Err(StepError::Stage(e, tj));
        }
        if !a_new.iter().chain(&w_new).all(|v| v.is_finite()) {
            return Err(StepError::NotFinite);
        }
        self.trig.advance(&a_new, &delta);
        self.a = a_new;
        self.w = w_new;
        Ok(())
    }
}

/// The posture at joint angles q.
fn posture_at(arm: &SpatialArm, q: &Vector4<f64>) -> AbsPosture {
    arm.abs_posture(&LinkTrig::from_angles(&spatial_angles(q)))
}

/// The constrained arm under a joint torque `u` (gravity and damping are the arm's own).
pub fn constrained_motion(
    task: &HandwritingTask,
    q: &Vector4<f64>,
    qd: &Vector4<f64>,
    u: &Vector4<f64>,
    t: f64,
) -> Result<Contact, SimError> {
    let l = Loop::new(task, &*task.surface);
    let u = relative_to_abs_torque(&(*u).into());
    l.constrained(&posture_at(&task.arm, q), &spatial_angles(qd), &u)
        .map(|c| c.relative())
        .map_err(|f| f.at(t))
}

/// The closed loop of eq. (76) with the signs of this module's parent:
/// u = g_c + Jᵀ[−κ Δx − ζ√κ Δẋ + v − σ n].
pub fn closed_loop(
    task: &HandwritingTask,
    q: &Vector4<f64>,
    qd: &Vector4<f64>,
    target: &SpacePoint,
    v: &Vector3<f64>,
    sigma: f64,
    t: f64,
) -> Result<Contact, SimError> {
    let l = Loop::new(task, &*task.surface);
    l.closed_loop(
        &posture_at(&task.arm, q),
        &spatial_angles(qd),
        target,
        v,
        sigma,
    )
    .map(|c| c.relative())
    .map_err(|f| f.at(t))
}

/// P_t = I − n nᵀ.
pub fn tangent_projector(n: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::identity() - n * n.transpose()
}
