//! The ideal signal v_d(t) and joint path q_d(t) of Section 4.
//!
//! The paper proves (eqs. (28)–(30)) that, for a start posture with x(q⁰) = x_d(0) and
//! q̇(0) = 0, there is exactly one motion with x(q_d(t)) = x_d(t) whose null-space
//! velocity η̇ starts at zero, and one task-space force v_d(t) that produces it through
//! Jᵀ. We integrate the equivalent constrained form: the endpoint acceleration is
//! imposed, ẍ = ẍ_d, and v_d is the Lagrange multiplier,
//! `[G −Jᵀ; J 0] [q̈; v_d] = [−(½Ġ + S) q̇ − C0 q̇; ẍ_d − J̇ q̇]`.
//! Its null-space part is eq. (28): Wᵀ(G q̈ + (½Ġ + S + C0) q̇) = 0, which the tests check.

use nalgebra::Vector2;

use super::world::ideal_kernel;
use crate::sim::error::SimError;
use crate::sim::mechanics::control::checks::{MIN_SIGMA_J, check_state};
use crate::sim::mechanics::control::dispatch::{KernelLoop, run_on_best_kernel};
use crate::sim::mechanics::control::kernel::Kernel;
use crate::sim::mechanics::control::{CurvePoint, Plant};
use crate::sim::mechanics::integrate::rk4_step_offsets;
use crate::sim::mechanics::linalg::{l_inv, l_times};
use crate::sim::mechanics::trig::TrigCarrier;
use crate::sim::task::setup::Setup;

/// The ideal motion sampled at t_i = i·dt.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IdealSolution<const N: usize> {
    pub t: Vec<f64>,
    /// q_d(t_i) [rad].
    pub q: Vec<[f64; N]>,
    /// q̇_d(t_i) [rad/s].
    pub q_dot: Vec<[f64; N]>,
    /// q̈_d(t_i) [rad/s²].
    pub q_ddot: Vec<[f64; N]>,
    /// x(q_d(t_i)) [m].
    pub x: Vec<[f64; 2]>,
    /// v_d(t_i) [N].
    pub v: Vec<[f64; 2]>,
    /// max_t |v_d,x| and max_t |v_d,y| [N].
    pub v_max: [f64; 2],
    /// In a vertical plane (Section 6): the part of v_d that stands for gravity,
    /// (J⁺)ᵀ of the uncompensated g at q_d(t_i) [N]; empty in the horizontal plane.
    pub gravity_force: Vec<[f64; 2]>,
}

impl<const N: usize> IdealSolution<N> {
    /// v_d at sample i.
    pub fn v_at(&self, i: usize) -> Vector2<f64> {
        Vector2::from(self.v[i])
    }
}

/// The error of a constrained motion whose J G⁻¹ Jᵀ became singular.
#[cold]
#[inline(never)]
fn singular(t: f64) -> SimError {
    SimError::SingularJacobian {
        t,
        sigma_min: 0.0,
        limit: MIN_SIGMA_J,
    }
}

#[inline(always)]
fn shifted(p: &CurvePoint, offset: Vector2<f64>) -> CurvePoint {
    CurvePoint {
        x: p.x + offset,
        ..*p
    }
}

/// Computes the ideal signal of an experiment by RK4 on the constrained dynamics: that of
/// the arm that moves (the true arm, with the disturbances that repeat every trial), which
/// is what learning must find.
pub fn ideal_signal<const N: usize>(exp: &Setup<N>) -> Result<IdealSolution<N>, SimError> {
    let mut out = IdealSolution {
        t: exp.times(),
        ..IdealSolution::default()
    };
    let job = IdealLoop {
        exp,
        offset: exp.ideal_curve_offset,
        out: &mut out,
    };
    match ideal_kernel(exp) {
        Some(k) => job.run(&k)?,
        // The paper's four links run on the lane-pair kernel, any other arm on the generic one.
        None => run_on_best_kernel(exp.simulated(), job)?,
    }
    with_gravity_force(exp.simulated(), out)
}

/// The ideal signal the model predicts, without the disturbances (for the curve shifted
/// onto the model's endpoint at q(0)); `None` when the world is the model's, where it is
/// [`ideal_signal`].
pub fn model_ideal_signal<const N: usize>(
    exp: &Setup<N>,
) -> Option<Result<IdealSolution<N>, SimError>> {
    // The model's arm, and nothing repeating that the ideal signal takes in: the same.
    if !exp.has_truth() && ideal_kernel(exp).is_none() {
        return None;
    }
    let mut out = IdealSolution {
        t: exp.times(),
        ..IdealSolution::default()
    };
    let offset =
        exp.ideal_curve_offset + exp.arm().endpoint(&exp.q0) - exp.true_arm().endpoint(&exp.q0);
    let job = IdealLoop {
        exp,
        offset,
        out: &mut out,
    };
    Some(run_on_best_kernel(&exp.plant, job).and_then(|()| with_gravity_force(&exp.plant, out)))
}

/// In a vertical plane, the part of v_d that stands for gravity.
fn with_gravity_force<const N: usize>(
    plant: &Plant<N>,
    mut out: IdealSolution<N>,
) -> Result<IdealSolution<N>, SimError> {
    let arm = &plant.arm;
    if let Some(g) = &plant.gravity {
        out.gravity_force = out
            .q
            .iter()
            .map(|q| {
                let q = nalgebra::SVector::<f64, N>::from(*q);
                g.task_force_of(arm, &q).into()
            })
            .collect();
    }
    Ok(out)
}

/// The time loop of the ideal motion, for [`run_on_best_kernel`].
struct IdealLoop<'a, const N: usize> {
    exp: &'a Setup<N>,
    /// Where the curve is moved so that it starts at the arm's endpoint.
    offset: Vector2<f64>,
    out: &'a mut IdealSolution<N>,
}

impl<const N: usize> KernelLoop<N> for IdealLoop<'_, N> {
    type Output = Result<(), SimError>;

    #[inline(always)]
    fn run<K: Kernel<N>>(self, k: &K) -> Self::Output {
        simulate_ideal(k, self.exp, self.offset, self.out)
    }
}

/// The time loop of [`ideal_signal`] on kernel `k`, filling `out`'s time series.
#[inline(always)]
fn simulate_ideal<const N: usize, K: Kernel<N>>(
    k: &K,
    exp: &Setup<N>,
    offset: Vector2<f64>,
    out: &mut IdealSolution<N>,
) -> Result<(), SimError> {
    let n = exp.steps;
    // Written in place, as in ilc::run_trial.
    out.q.resize(n + 1, [0.0; N]);
    out.q_dot.resize(n + 1, [0.0; N]);
    out.q_ddot.resize(n + 1, [0.0; N]);
    out.x.resize(n + 1, [0.0; 2]);
    out.v.resize(n + 1, [0.0; 2]);
    let (q_out, qd_out, qdd_out) = (
        &mut out.q[..=n],
        &mut out.q_dot[..=n],
        &mut out.q_ddot[..=n],
    );
    let (x_out, v_out) = (&mut out.x[..=n], &mut out.v[..=n]);
    let targets = &exp.target[..=2 * n];
    let mut v_max = [0.0f64; 2];
    let mut theta = l_times(&exp.q0);
    let mut omega = [0.0; N];
    let mut trig = TrigCarrier::<N, K::Trig>::new(&theta);
    for i in 0..=n {
        let t = i as f64 * exp.dt;
        let q = l_inv(&theta);
        let qd = l_inv(&omega);
        let cp = k.constrained_posture(&trig.base);
        if !K::state_ok(K::base(&cp), &q, &qd) {
            check_state(exp.true_arm(), t, &trig.base_link_trig(), &q, &qd)?;
        }
        if !K::solvable(&cp) {
            return Err(singular(t));
        }
        let (a0, vd) = k.constrained(&cp, &omega, &shifted(&targets[2 * i], offset));
        q_out[i] = q;
        qd_out[i] = qd;
        qdd_out[i] = l_inv(&a0);
        x_out[i] = K::endpoint(K::base(&cp)).into();
        v_out[i] = vd.into();
        v_max[0] = v_max[0].max(vd.x.abs());
        v_max[1] = v_max[1].max(vd.y.abs());
        if i == n {
            break;
        }
        let mut ok = true;
        let (theta_new, omega_new, delta) = rk4_step_offsets(
            &theta,
            &omega,
            &a0,
            exp.dt,
            #[inline(always)]
            |stage, d, w| {
                let cp = k.constrained_posture(&trig.at(stage, d));
                ok &= K::solvable(&cp);
                let p = shifted(exp.target_at_stage(i, stage), offset);
                k.constrained(&cp, w, &p).0
            },
        );
        if !ok {
            return Err(singular(t));
        }
        trig.advance(&theta_new, &delta);
        theta = theta_new;
        omega = omega_new;
    }
    out.v_max = v_max;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "x86_64")]
    use crate::sim::mechanics::control::dispatch::run_avx2;
    use crate::sim::mechanics::control::four_link::Plant4;
    use crate::sim::task::presets;

    #[test]
    fn four_link_kernel_computes_the_ideal_signal_of_the_generic_one() {
        let exp = Setup::<4>::new(&presets::paper()).unwrap();
        let empty = IdealSolution::<4>::default;
        let (mut a, mut b) = (empty(), empty());
        simulate_ideal(&exp.plant, &exp, Vector2::zeros(), &mut a).unwrap();
        simulate_ideal(
            &Plant4::new(&exp.plant).unwrap(),
            &exp,
            Vector2::zeros(),
            &mut b,
        )
        .unwrap();
        assert_eq!(a.q.len(), exp.steps + 1);
        for i in 0..=exp.steps {
            for j in 0..4 {
                assert!((a.q[i][j] - b.q[i][j]).abs() < 1e-12, "q at {i}");
                assert!((a.q_dot[i][j] - b.q_dot[i][j]).abs() < 1e-10, "q̇ at {i}");
            }
            for j in 0..2 {
                assert!((a.v[i][j] - b.v[i][j]).abs() < 1e-10, "v_d at {i}");
            }
        }
        for j in 0..2 {
            assert!((a.v_max[j] - b.v_max[j]).abs() < 1e-10 * a.v_max[j]);
        }
        // The AVX2 build of the same loop: identical, bit for bit.
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            let mut c = empty();
            let job = IdealLoop {
                exp: &exp,
                offset: Vector2::zeros(),
                out: &mut c,
            };
            // SAFETY: AVX2 is present, checked above.
            unsafe { run_avx2(&Plant4::new(&exp.plant).unwrap(), job) }.unwrap();
            assert_eq!(b, c);
        }
    }
}
