//! Structural tests of docs/handwriting.md § Structural tests, for the contact, the ideal
//! and the learning.

// Index loops compare samples of several series at once.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Matrix4, Vector3, Vector4};

use super::*;
use crate::sim::mechanics::gravity::Compensation;
use crate::sim::mechanics::integrate::{State, rk4_step};
use crate::sim::task::handwriting::{LearningGain3, PressingForce, assemble};
use crate::sim::tools::surface::{SURFACE_NAMES, SurfaceSpec};

fn settings(surface: &str) -> HandwritingSettings {
    let mut s = HandwritingSettings::proposed_table();
    s.surface = SurfaceSpec::named(surface).unwrap();
    s
}

fn task_of(s: &HandwritingSettings) -> HandwritingTask {
    HandwritingTask::new(s).unwrap()
}

/// Integrates the constrained arm under u(q, q̇) for `steps` steps; returns the states.
fn integrate(
    task: &HandwritingTask,
    q0: Vector4<f64>,
    qd0: Vector4<f64>,
    steps: usize,
    u: impl Fn(&Vector4<f64>, &Vector4<f64>) -> Vector4<f64>,
) -> Vec<State<4>> {
    let mut s = State { q: q0, qd: qd0 };
    let mut out = vec![s];
    for _ in 0..steps {
        s = rk4_step(&s, task.dt, |_, q, qd| {
            constrained_motion(task, q, qd, &u(q, qd), 0.0).map(|c| c.qdd)
        })
        .unwrap();
        out.push(s);
    }
    out
}

#[test]
fn the_contact_force_does_no_work_energy_is_conserved_without_torque_and_damping() {
    // Free fall onto the surface from a sliding start: T + U is conserved up to RK4's
    // O(dt⁴) error (it falls by ≥ 10× when dt halves); a force with a normal-velocity part
    // or a wrong curvature term would do work at every dt.
    for name in SURFACE_NAMES {
        let drift_at = |dt: f64| -> (f64, f64, f64) {
            let mut s = settings(name);
            s.gains.joint_damping_scale = 0.0;
            s.task.dt = dt;
            let task = task_of(&s);
            let ev = task.arm.eval(&task.q0, &Vector4::zeros());
            let n = task.surface.gradient(&ev.x);
            let jtn = ev.jac.transpose() * n;
            // A joint velocity tangent to the surface (its normal part removed in the G metric).
            let mut qd0 = Vector4::new(0.6, -0.4, 0.9, -1.2);
            let ginv_jtn = ev.mass_matrix().try_inverse().unwrap() * jtn;
            qd0 -= ginv_jtn * (n.dot(&(ev.jac * qd0)) / jtn.dot(&ginv_jtn));
            assert!(n.dot(&(ev.jac * qd0)).abs() < 1e-14);
            let energy = |st: &State<4>| {
                task.arm.kinetic_energy(&st.q, &st.qd) + task.arm.potential(&task.gravity, &st.q)
            };
            let steps = (0.2 / dt).round() as usize;
            let states = integrate(&task, task.q0, qd0, steps, |_, _| Vector4::zeros());
            let e0 = energy(&states[0]);
            let u0 = task.arm.potential(&task.gravity, &states[0].q);
            let (mut drift, mut phi, mut exchanged) = (0.0f64, 0.0f64, 0.0f64);
            for st in &states {
                drift = drift.max((energy(st) - e0).abs());
                phi = phi.max(task.surface.phi(&task.arm.tip(&st.q)).abs());
                exchanged = exchanged.max((task.arm.potential(&task.gravity, &st.q) - u0).abs());
            }
            (drift, phi, exchanged)
        };
        let (d1, phi, exchanged) = drift_at(0.001);
        let (d2, _, _) = drift_at(0.0005);
        assert!(
            exchanged > 0.05,
            "{name}: the arm should fall ({exchanged} J)"
        );
        assert!(
            d1 < 1e-5 * exchanged,
            "{name}: energy drift {d1:.3e} J of {exchanged:.3} J exchanged"
        );
        assert!(
            d1 / d2 > 10.0,
            "{name}: drift {d1:.3e} → {d2:.3e} J when dt halves"
        );
        assert!(phi < 1e-7, "{name}: |φ| = {phi:.3e}");
    }
}

#[test]
fn baumgarte_pulls_an_offset_pen_back_to_the_surface() {
    for name in SURFACE_NAMES {
        let task = task_of(&settings(name));
        let x0 = task.arm.tip(&task.q0);
        let n = task.surface.gradient(&x0);
        let q0 = assemble(&task.arm, task.q0, &(x0 + n * 1e-4)).unwrap();
        let phi0 = task.surface.phi(&task.arm.tip(&q0));
        assert!((phi0 - 1e-4).abs() < 1e-9, "{phi0}");
        let steps = (10.0 * task.stabilisation_time / task.dt).round() as usize;
        // Gravity held by the joints, the pen pressed with 1 N.
        let states = integrate(&task, q0, Vector4::zeros(), steps, |q, _| {
            let ev = task.arm.eval(q, &Vector4::zeros());
            task.arm.gravity_torque(&task.gravity, q)
                - ev.jac.transpose() * task.surface.gradient(&ev.x)
        });
        let last = states.last().unwrap();
        let phi = task.surface.phi(&task.arm.tip(&last.q));
        assert!(phi.abs() < 1e-3 * phi0, "{name}: φ(10 T_s) = {phi:.3e}");
        // Critically damped: φ (1 + t/T_s) e^(−t/T_s) at 10 T_s is 5.0e-4 φ0.
        assert!(
            phi > 0.0 && phi > 1e-4 * phi0,
            "{name}: φ(10 T_s) = {phi:.3e}"
        );
    }
}

#[test]
fn sigma_does_not_change_the_motion_and_shifts_the_force_exactly() {
    let task = task_of(&settings("sphere"));
    let n = task.steps + 1;
    let v: Vec<Vector3<f64>> = (0..n)
        .map(|i| Vector3::new(0.3 * (i as f64 * 0.003).sin(), 0.1, -0.2))
        .collect();
    let sigma_a: Vec<f64> = vec![1.0; n];
    let delta: Vec<f64> = (0..n)
        .map(|i| 0.7 + 0.5 * (i as f64 * 0.004).cos())
        .collect();
    let sigma_b: Vec<f64> = sigma_a.iter().zip(&delta).map(|(a, d)| a + d).collect();
    let a = run_trial(&task, None, &v, &sigma_a, 1).unwrap();
    let b = run_trial(&task, None, &v, &sigma_b, 1).unwrap();
    for i in 0..n {
        let dq = (Vector4::from(a.q[i]) - Vector4::from(b.q[i])).norm();
        assert!(dq < 1e-12, "q differs by {dq:.3e} at {i}");
        let df = b.force[i] - a.force[i] - delta[i];
        assert!(df.abs() < 1e-9, "f_B − f_A − δ = {df:.3e} at {i}");
    }
}

#[test]
fn the_ideal_motion_writes_the_curve_and_its_residual_is_in_the_range_of_jt() {
    for name in SURFACE_NAMES {
        for comp in [Compensation::Full, Compensation::NullSpace] {
            let mut s = settings(name);
            s.gravity.compensation = comp;
            let task = task_of(&s);
            let id = ideal_signal(&task).unwrap();
            let dt = task.dt;
            for i in 0..=task.steps {
                let x = Vector3::from(id.x[i]);
                assert!(
                    (x - task.target[2 * i].x).norm() < 1e-9,
                    "{name}: x(q_d) ≠ x_d at {i}"
                );
                assert!(
                    Vector3::from(id.v[i])
                        .dot(&Vector3::from(id.normal[i]))
                        .abs()
                        < 1e-12
                );
            }
            // Eq. (74): G q̈_d + h + C0 q̇_d + g − g_c = Jᵀ F, so (I − J⁺J) of it vanishes;
            // q̈_d by central differences of q̇_d.
            let mut worst: f64 = 0.0;
            let mut scale: f64 = 0.0;
            for i in (1..task.steps).step_by(37) {
                let q = Vector4::from(id.q[i]);
                let qd = Vector4::from(id.q_dot[i]);
                let qdd =
                    (Vector4::from(id.q_dot[i + 1]) - Vector4::from(id.q_dot[i - 1])) / (2.0 * dt);
                let ev = task.arm.eval(&q, &qd);
                let g = task.arm.gravity_torque(&task.gravity, &q);
                let gc = contact::compensation_torque(&task, &ev, &g);
                let r = ev.mass_matrix() * qdd
                    + ev.velocity
                    + task.arm.damping_torque(task.zeta0, &qd)
                    + g
                    - gc;
                let j = ev.jac;
                let p = Matrix4::identity()
                    - j.transpose() * (j * j.transpose()).try_inverse().unwrap() * j;
                worst = worst.max((p * r).norm());
                scale = scale.max(r.norm());
            }
            assert!(
                worst < 1e-5 * (1.0 + scale),
                "{name} {comp:?}: null-space residual {worst:.3e}"
            );
        }
    }
}

#[test]
fn the_ideal_starts_at_rest_with_v_zero_and_sigma_f_d_and_f_d_shifts_only_sigma() {
    let s1 = settings("incline");
    let mut s2 = s1.clone();
    s2.task.pressing_force = PressingForce::Constant(2.5);
    let a = ideal_signal(&task_of(&s1)).unwrap();
    let b = ideal_signal(&task_of(&s2)).unwrap();
    assert!(
        Vector3::from(a.v[0]).norm() < 1e-12,
        "v_d(0) = {:?}",
        a.v[0]
    );
    assert!((a.sigma[0] - 1.0).abs() < 1e-12, "σ_d(0) = {}", a.sigma[0]);
    assert_eq!(a.q, b.q);
    assert_eq!(a.v, b.v);
    for (sa, sb) in a.sigma.iter().zip(&b.sigma) {
        assert!((sb - sa - 1.5).abs() < 1e-12);
    }
}

#[test]
fn replaying_the_ideal_signal_reproduces_q_d_and_f_d_at_second_order() {
    let mut errs = Vec::new();
    for dt in [0.002, 0.001] {
        let mut s = settings("cylinder");
        s.task.dt = dt;
        s.task.stabilisation_time = 0.02;
        let task = task_of(&s);
        let id = ideal_signal(&task).unwrap();
        let v: Vec<Vector3<f64>> = id.v.iter().map(|p| Vector3::from(*p)).collect();
        let rec = run_trial(&task, Some(&id), &v, &id.sigma, 1).unwrap();
        let dq = rec.metrics.rms_q_err;
        let df = rec.metrics.max_force_err;
        errs.push((dq, df));
    }
    let (q2, f2) = errs[0];
    let (q1, f1) = errs[1];
    assert!(
        q1 < 1e-5 && f1 < 1e-3,
        "‖q − q_d‖ = {q1:.3e} rad, |f − f_d| = {f1:.3e} N"
    );
    assert!(q2 / q1 > 3.0 && f2 / f1 > 3.0, "not second order: {errs:?}");
}

#[test]
fn with_phi_zero_the_force_error_contracts_by_one_minus_psi() {
    let mut s = settings("table");
    s.gains.learning_gain = LearningGain3::Scalar(0.0);
    s.gains.force_gain = 0.3;
    let mut run = HandwritingRun::new(&s).unwrap();
    run.run(6).unwrap();
    let m = run.metrics();
    for k in 1..m.len() {
        let want = m[0].rms_force_err * 0.7f64.powi(k as i32);
        let got = m[k].rms_force_err;
        assert!(
            (got - want).abs() < 1e-9 * (1.0 + want),
            "trial {}: {got} vs {want}",
            k + 1
        );
        // The motion is the same every trial.
        assert!((m[k].rms_tangential_err - m[0].rms_tangential_err).abs() < 1e-12);
    }
}

#[test]
fn learning_converges_to_the_ideal_signal_on_the_table() {
    let mut run = HandwritingRun::new(&settings("table")).unwrap();
    run.run(12).unwrap();
    let m = run.metrics();
    let (first, last) = (m[0], m[m.len() - 1]);
    assert!(
        last.rms_tangential_err < 0.02 * first.rms_tangential_err,
        "{first:?} → {last:?}"
    );
    assert!(
        last.rms_v_err < 0.2 * first.rms_v_err,
        "P_t v_k → v_d: {first:?} → {last:?}"
    );
    assert!(
        last.rms_sigma_err < 0.2 * first.rms_sigma_err,
        "σ_k − nᵀv_k → σ_d: {first:?} → {last:?}"
    );
    assert!(last.max_phi < 1e-8, "drift {}", last.max_phi);
}

#[test]
fn the_trial_loop_is_the_joint_angle_closed_loop_integrated_by_rk4() {
    // The loop integrates a = A q, carries the trigonometry by angle addition, steps with
    // offsets and is compiled for the surface's type. Integrating eq. (76) in joint angles
    // (q, q̇ as state, the library's sin/cos at every stage, the trait object) must give
    // the same trial to rounding, on every surface and with every gravity compensation.
    // (The evaluation itself is checked by the mechanics tests above and, piece by piece
    // against the joint-angle arm, in `mechanics::spatial`.)
    for name in SURFACE_NAMES {
        for compensation in [
            Compensation::None,
            Compensation::Full,
            Compensation::NullSpace,
        ] {
            let mut s = settings(name);
            s.gravity.compensation = compensation;
            s.task.duration = 0.6;
            let task = task_of(&s);
            let (v, sigma) = initial_signals(&task);
            let rec = run_trial(&task, None, &v, &sigma, 1).unwrap();
            let dt = task.dt;
            let mut st = State::at_rest(task.q0);
            for i in 0..=task.steps {
                let c = closed_loop(
                    &task,
                    &st.q,
                    &st.qd,
                    &task.target[2 * i],
                    &v[i],
                    sigma[i],
                    0.0,
                )
                .unwrap();
                let dq = (st.q - Vector4::from(rec.q[i])).norm();
                let df = (c.force - rec.force[i]).abs();
                assert!(
                    dq < 1e-11 && df < 1e-7,
                    "{name}, {compensation:?}, t = {}: Δq = {dq:.2e} rad, Δf = {df:.2e} N",
                    i as f64 * dt
                );
                if i == task.steps {
                    break;
                }
                st = rk4_step(&st, dt, |stage, q, qd| {
                    let j = 2 * i + stage.div_ceil(2);
                    let mix = |a: f64, b: f64| match stage {
                        0 => a,
                        3 => b,
                        _ => (a + b) * 0.5,
                    };
                    let vj = match stage {
                        0 => v[i],
                        3 => v[i + 1],
                        _ => (v[i] + v[i + 1]) * 0.5,
                    };
                    closed_loop(
                        &task,
                        q,
                        qd,
                        &task.target[j],
                        &vj,
                        mix(sigma[i], sigma[i + 1]),
                        0.0,
                    )
                    .map(|c| c.qdd)
                })
                .unwrap();
            }
        }
    }
}

#[test]
fn the_fma_copy_of_the_loops_agrees_with_the_plain_copy_to_rounding() {
    // On a CPU with FMA the loops run in a second copy whose a·b + c is rounded once
    // (`contact::on_surface`). Both copies must give the same trial and ideal to
    // rounding, and on such a CPU they must differ somewhere (or the FMA copy did not run).
    let mut differs = false;
    for name in SURFACE_NAMES {
        let mut s = settings(name);
        s.task.duration = 0.6;
        let task = task_of(&s);
        let (v, sigma) = initial_signals(&task);
        let fused = run_trial(&task, None, &v, &sigma, 1).unwrap();
        let plain = contact::plain_rounding(|| run_trial(&task, None, &v, &sigma, 1).unwrap());
        for i in 0..=task.steps {
            let dq = (Vector4::from(fused.q[i]) - Vector4::from(plain.q[i])).norm();
            let df = (fused.force[i] - plain.force[i]).abs();
            assert!(
                dq < 1e-12 && df < 1e-8,
                "{name}, step {i}: Δq = {dq:.2e} rad, Δf = {df:.2e} N"
            );
            differs |= fused.q[i] != plain.q[i];
        }
        let id_fused = ideal::ideal_signal(&task).unwrap();
        let id_plain = contact::plain_rounding(|| ideal::ideal_signal(&task).unwrap());
        for (a, b) in id_fused.q.iter().zip(&id_plain.q) {
            let dq = (Vector4::from(*a) - Vector4::from(*b)).norm();
            assert!(dq < 1e-12, "{name}, ideal: Δq = {dq:.2e} rad");
        }
    }
    assert_eq!(
        differs,
        contact::fused_available(),
        "the FMA copy ran: {differs}"
    );
}
