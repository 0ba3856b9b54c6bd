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
#[cfg(target_arch = "x86_64")]
use crate::sim::mechanics::fused::Fused;
use crate::sim::mechanics::fused::{Madd, Plain};
use crate::sim::mechanics::gravity::Compensation;
use crate::sim::mechanics::integrate::{half_step_index, rk4_step_offsets_with};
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
    pub fn new<A: Madd>(p: &AbsPosture) -> Result<Self, Failure> {
        // Both tests are also false for NaN: a non-finite state is refused here.
        let (Some(pitch), true) = (Spd3::from_lower_with::<A>(p.h), p.g11 > 0.0) else {
            return Err(Failure::Inertia);
        };
        Ok(AbsInertia {
            inv_g11: 1.0 / p.g11,
            pitch,
        })
    }

    /// G_a⁻¹ r.
    #[inline(always)]
    pub fn solve<A: Madd>(&self, r: &[f64; 4]) -> [f64; 4] {
        let x = self.pitch.solve_with::<A>(&Vector3::new(r[1], r[2], r[3]));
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

/// a · b in the rounding `A`.
#[inline(always)]
fn dot3<A: Madd>(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    A::dot3(&(*a).into(), &(*b).into())
}

/// J_aᵀ F.
#[inline(always)]
fn jt_times<A: Madd>(p: &AbsPosture, f: &Vector3<f64>) -> [f64; 4] {
    std::array::from_fn(|i| dot3::<A>(&p.jac[i], f))
}

/// The closed loop of a task on a surface of type `S`, with its constants, its arithmetic
/// rounded as `A` says ([`Plain`], or [`Fused`] in the FMA copy of [`on_surface`]).
pub(crate) struct Loop<'a, S: Surface + ?Sized, A = Plain> {
    pub task: &'a HandwritingTask,
    pub surface: &'a S,
    /// The diagonal of C0; ζ √κ, 2/T_s, 1/T_s².
    c0: [f64; 4],
    kd: f64,
    drift_d: f64,
    drift_p: f64,
    rounding: std::marker::PhantomData<A>,
}

/// A job to run on [`Loop`] for the task's surface as its own type (see [`on_surface`]).
pub(crate) trait OnSurface {
    type Output;
    /// Mark implementations `#[inline(always)]`: so the whole time loop is compiled inside
    /// the FMA copy of [`on_surface`] (left out of line, its fused multiply-adds would be
    /// library calls).
    fn run<S: Surface + ?Sized, A: Madd>(self, l: &Loop<'_, S, A>) -> Self::Output;
}

/// Runs `job` on the loop of `task`, compiled for the surfaces this program knows
/// (static calls, inlined), and through the trait object for any other; compiled a second
/// time for FMA (and AVX2's three-operand instructions) and chosen when the CPU has it.
/// The two differ only in the rounding of a·b + c: their results agree to rounding, not
/// bit for bit.
pub(crate) fn on_surface<J: OnSurface>(task: &HandwritingTask, job: J) -> J::Output {
    if fused_available() && !plain_only() {
        // SAFETY: the CPU has FMA and AVX2, checked just above.
        #[cfg(target_arch = "x86_64")]
        return unsafe { on_surface_fma(task, job) };
    }
    on_surface_as::<J, Plain>(task, job)
}

/// Whether this CPU runs the FMA copy of [`on_surface`].
pub(crate) fn fused_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("fma") && std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[cfg(test)]
thread_local! {
    /// Set by [`plain_rounding`]: [`on_surface`] then runs the plain copy.
    static PLAIN_ONLY: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` with this thread's time loops in the plain rounding (the copy of a CPU
/// without FMA), so that the tests check both copies.
#[cfg(test)]
pub(crate) fn plain_rounding<R>(f: impl FnOnce() -> R) -> R {
    PLAIN_ONLY.set(true);
    let r = f();
    PLAIN_ONLY.set(false);
    r
}

#[inline(always)]
fn plain_only() -> bool {
    #[cfg(test)]
    {
        PLAIN_ONLY.get()
    }
    #[cfg(not(test))]
    {
        false
    }
}

/// [`on_surface`] compiled for FMA and AVX2 (the caller checks the CPU).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn on_surface_fma<J: OnSurface>(task: &HandwritingTask, job: J) -> J::Output {
    on_surface_as::<J, Fused>(task, job)
}

/// [`on_surface`] in the rounding `A`.
#[inline(always)]
fn on_surface_as<J: OnSurface, A: Madd>(task: &HandwritingTask, job: J) -> J::Output {
    match task.surface.known() {
        KnownSurface::Plane(s) => job.run(&Loop::<_, A>::rounded(task, s)),
        KnownSurface::Sphere(s) => job.run(&Loop::<_, A>::rounded(task, s)),
        KnownSurface::Cylinder(s) => job.run(&Loop::<_, A>::rounded(task, s)),
        KnownSurface::Other => job.run(&Loop::<_, A>::rounded(task, &*task.surface)),
    }
}

impl<'a, S: Surface + ?Sized> Loop<'a, S> {
    pub fn new(task: &'a HandwritingTask, surface: &'a S) -> Self {
        Self::rounded(task, surface)
    }
}

impl<'a, S: Surface + ?Sized, A: Madd> Loop<'a, S, A> {
    /// The loop of `task` on `surface` in the rounding `A`.
    #[inline(always)]
    pub fn rounded(task: &'a HandwritingTask, surface: &'a S) -> Self {
        let t_s = task.stabilisation_time;
        Loop {
            task,
            surface,
            c0: task.arm.damping_coefficients(task.zeta0),
            kd: task.damping_ratio * task.stiffness.sqrt(),
            drift_d: 2.0 / t_s,
            drift_p: 1.0 / (t_s * t_s),
            rounding: std::marker::PhantomData,
        }
    }

    fn arm(&self) -> &SpatialArm {
        &self.task.arm
    }

    /// The arm's posture at the trigonometry of a (as a time loop carries it).
    #[inline(always)]
    pub fn posture<T: CarriedTrig<4>>(&self, t: &T) -> AbsPosture {
        self.arm().abs_posture_with::<A>(&t.link_trig())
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
        let inertia = AbsInertia::new::<A>(p)?;
        let damping = SpatialArm::abs_damping(&self.c0, w);
        let r: [f64; 4] = std::array::from_fn(|i| drive[i] - m.velocity[i] - damping[i]);
        let a0 = inertia.solve::<A>(&r);
        let b = inertia.solve::<A>(jtn);
        let gamma = A::madd(
            -self.drift_p,
            terms.phi,
            A::madd(
                -self.drift_d,
                dot3::<A>(&n, &m.x_dot),
                -terms.curvature - dot3::<A>(&n, &m.jdot_w),
            ),
        );
        let schur = A::dot4(jtn, &b);
        if schur.is_nan() || schur <= 1e-12 {
            return Err(Failure::Singular(schur));
        }
        let force = (gamma - A::dot4(jtn, &a0)) / schur;
        Ok(AbsContact {
            acc: std::array::from_fn(|i| A::madd(b[i], force, a0[i])),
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
        let m = SpatialArm::abs_motion_with::<A>(p, w);
        let terms = self.surface.contact_terms(&p.x, &m.x_dot);
        // Jᵀ(F − σ n) with F the PD force and the learnt v; Jᵀn serves the contact too.
        let (e, e_dot) = (p.x - target.x, m.x_dot - target.xd);
        let (k, kd) = (self.task.stiffness, self.kd);
        let force = Vector3::from_fn(|i, _| A::madd(-e_dot[i], kd, -e[i] * k) + v[i]);
        let jtf = jt_times::<A>(p, &force);
        let jtn = jt_times::<A>(p, &terms.normal);
        let residual = self.uncompensated_gravity(p);
        let drive: [f64; 4] =
            std::array::from_fn(|i| A::madd(-sigma, jtn[i], jtf[i]) - residual[i]);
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
        let m = SpatialArm::abs_motion_with::<A>(p, w);
        let terms = self.surface.contact_terms(&p.x, &m.x_dot);
        let g = SpatialArm::abs_gravity(&self.task.gravity, &p.cos);
        let drive: [f64; 4] = std::array::from_fn(|i| u[i] - g[i]);
        self.contact(p, &m, &terms, &jt_times::<A>(p, &terms.normal), w, &drive)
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
        let m = SpatialArm::abs_motion_with::<A>(p, w);
        let damping = SpatialArm::abs_damping(&self.c0, w);
        let residual = self.uncompensated_gravity(p);
        let r: [f64; 4] = std::array::from_fn(|i| m.velocity[i] + damping[i] + residual[i]);
        let inv = AbsInertia::new::<A>(p)?;
        let ginv_r = inv.solve::<A>(&r);
        // The columns of G⁻¹ Jᵀ: G⁻¹ applied to the rows of J.
        let rows: [[f64; 4]; 3] = std::array::from_fn(|c| {
            inv.solve::<A>(&[p.jac[0][c], p.jac[1][c], p.jac[2][c], p.jac[3][c]])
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
    pub fn posture<S: Surface + ?Sized, A: Madd>(&self, l: &Loop<'_, S, A>) -> AbsPosture {
        l.posture(&self.trig.base)
    }

    /// One RK4 step of length dt from step `i`: `acc0` is ä at its start (evaluated where
    /// the caller records the sample), `accel(stage, posture, ȧ, j)` the acceleration of
    /// the other stages, with j the stage's index on the half-step grid.
    #[inline(always)]
    pub fn step<S: Surface + ?Sized, A: Madd>(
        &mut self,
        l: &Loop<'_, S, A>,
        i: usize,
        acc0: &[f64; 4],
        mut accel: impl FnMut(usize, &AbsPosture, &[f64; 4], usize) -> Result<[f64; 4], Failure>,
    ) -> Result<(), StepError> {
        let dt = l.task.dt;
        let mut failed = None;
        let trig = &self.trig;
        let (a_new, w_new, delta) = rk4_step_offsets_with::<A, 4>(
            &self.a,
            &self.w,
            acc0,
            dt,
            #[inline(always)]
            |stage, d, ws| {
                let p = l.posture(&trig.at_with::<A>(stage, d));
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
        self.trig.advance_with::<A>(&a_new, &delta);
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
