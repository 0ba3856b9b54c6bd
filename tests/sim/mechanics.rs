//! Structural tests of the simulation core on the paper's arm: energy, the ideal
//! signal's defining equations, and the learning claims of Section 5.

use crate::common::energy::rk4_drift;
use bernstein::sim::{Arm4, Session4, Setup, ideal_signal, task::presets};
use nalgebra::{Matrix2, Vector2, Vector4};

fn paper_arm() -> Arm4 {
    Arm4::new(&presets::paper().arm).unwrap()
}

/// Undamped, unforced arm: G q̈ + (½Ġ + S) q̇ = 0 conserves ½ q̇ᵀ G q̇. RK4's energy
/// error must shrink like h⁴ (factor ≈ 16 when h halves).
#[test]
fn rk4_conserves_energy_of_the_free_arm_to_fourth_order() {
    let arm = paper_arm();
    let q0 = Vector4::new(0.4, 1.2, 0.7, 1.0);
    let qd0 = Vector4::new(2.0, -3.0, 4.0, -5.0);
    let e0 = arm.kinetic_energy(&q0, &qd0);
    let drift = |h: f64| {
        rk4_drift(
            q0,
            qd0,
            h,
            |q, qd| arm.forward_dynamics(q, qd, &Vector4::zeros()),
            |s| arm.kinetic_energy(&s.q, &s.qd),
            e0,
        )
    };
    let (d1, d2) = (drift(4e-3), drift(2e-3));
    assert!(d1 < 1e-5, "relative energy drift {d1} at h = 4 ms");
    let ratio = d1 / d2;
    assert!(
        (10.0..24.0).contains(&ratio),
        "drift ratio {ratio} (h⁴ predicts 16)"
    );
}

#[test]
fn ideal_motion_tracks_the_curve_exactly() {
    let exp = Setup::<4>::new(&presets::paper()).unwrap();
    let id = ideal_signal(&exp).unwrap();
    let arm = exp.arm();
    let mut worst_x = 0.0f64;
    let mut worst_v = 0.0f64;
    for i in 0..id.t.len() {
        let q = Vector4::from(id.q[i]);
        let qd = Vector4::from(id.q_dot[i]);
        let tg = exp.target_at(i);
        worst_x = worst_x.max((arm.endpoint(&q) - tg.x).norm());
        worst_v = worst_v.max((arm.jacobian(&q) * qd - tg.xd).norm());
    }
    assert!(worst_x < 1e-9, "max |x(q_d) − x_d| = {worst_x} m");
    assert!(worst_v < 1e-9, "max |J q̇_d − ẋ_d| = {worst_v} m/s");
}

/// Along the ideal motion the residual r = G q̈_d + (½Ġ + S) q̇_d + C0 q̇_d of eq. (21)
/// lies in the range of Jᵀ (its null-space part is eq. (28)) and equals Jᵀ v_d.
#[test]
fn ideal_residual_lies_in_the_range_of_j_transpose() {
    let settings = presets::paper();
    let exp = Setup::<4>::new(&settings).unwrap();
    let id = ideal_signal(&exp).unwrap();
    let arm = exp.arm();
    let zeta0 = settings.gains.joint_damping_scale;
    let mut worst_null = 0.0f64;
    let mut worst_vd = 0.0f64;
    let mut scale = 0.0f64;
    for i in 0..id.t.len() {
        let q = Vector4::from(id.q[i]);
        let qd = Vector4::from(id.q_dot[i]);
        let qdd = Vector4::from(id.q_ddot[i]);
        let r = arm.mass_matrix(&q) * qdd
            + arm.velocity_terms(&q, &qd)
            + arm.damping_torque(zeta0, &qd);
        let j = arm.jacobian(&q);
        let jjt: Matrix2<f64> = j * j.transpose();
        let proj = j.transpose() * jjt.try_inverse().unwrap() * j * r;
        worst_null = worst_null.max((r - proj).norm());
        worst_vd = worst_vd.max((r - j.transpose() * id.v_at(i)).norm());
        scale = scale.max(r.norm());
    }
    assert!(scale > 0.1, "residual scale {scale}");
    assert!(
        worst_null < 1e-9 * scale,
        "null-space residual {worst_null} (scale {scale})"
    );
    assert!(worst_vd < 1e-9 * scale, "r − Jᵀ v_d = {worst_vd}");
}

/// The paper's null-space form: with W an orthonormal basis of ker J, η̇ = Wᵀ q̇_d starts
/// at zero and Wᵀ(G q̈_d + (½Ġ + S + C0) q̇_d) = 0 is eq. (28) with ẋ = ẋ_d; and the ideal
/// signal is unique: a second computation with half the step agrees to RK4 accuracy.
#[test]
fn ideal_signal_is_unique_and_starts_with_zero_null_velocity() {
    let mut settings = presets::paper();
    let exp = Setup::<4>::new(&settings).unwrap();
    let a = ideal_signal(&exp).unwrap();
    assert!(a.q_dot[0].iter().all(|v| *v == 0.0));
    settings.task.dt = 0.0005;
    let exp2 = Setup::<4>::new(&settings).unwrap();
    let b = ideal_signal(&exp2).unwrap();
    let mut worst = 0.0f64;
    for i in 0..a.t.len() {
        let d = (Vector2::from(a.v[i]) - Vector2::from(b.v[2 * i])).norm();
        worst = worst.max(d);
    }
    let vmax = a.v_max[0].max(a.v_max[1]);
    assert!(
        worst < 1e-6 * vmax,
        "v_d at dt and dt/2 differ by {worst} N"
    );
}

#[test]
fn learning_reproduces_the_papers_claims() {
    let mut s = Session4::new(&presets::paper()).unwrap();
    s.run(10).unwrap();
    let m = s.metrics();
    let vmax = {
        let id = s.ideal().unwrap();
        id.v_max[0].max(id.v_max[1])
    };
    assert!(
        m[0].rms_pos_err > 0.005,
        "trial 1 should miss by centimetres: {}",
        m[0].rms_pos_err
    );
    for w in m.windows(2) {
        assert!(
            w[1].rms_pos_err < w[0].rms_pos_err,
            "RMS error rose from trial {} to {}",
            w[0].trial,
            w[1].trial
        );
        assert!(
            w[1].rms_v_err.unwrap() < w[0].rms_v_err.unwrap(),
            "‖v_k − v_d‖ rose at trial {}",
            w[1].trial
        );
        assert!(
            w[1].rms_q_err.unwrap() < w[0].rms_q_err.unwrap(),
            "‖q_k − q_d‖ rose at trial {}",
            w[1].trial
        );
    }
    let last = m[9];
    assert!(
        last.rms_pos_err < 1e-4,
        "trial-10 RMS error {} m",
        last.rms_pos_err
    );
    assert!(
        last.rms_v_err.unwrap() < 0.01 * vmax,
        "trial-10 ‖v − v_d‖ {} N vs max |v_d| {vmax}",
        last.rms_v_err.unwrap()
    );
}

#[test]
fn the_first_trial_is_pure_pd_and_learning_applies_phi() {
    let settings = presets::paper();
    let mut s = Session4::new(&settings).unwrap();
    let r1 = s.step().unwrap();
    assert!(r1.v.iter().all(|v| v[0] == 0.0 && v[1] == 0.0), "v_0 = 0");
    let exp = s.setup().clone();
    // v_1 = v_0 − Φ Δẋ_1 sample by sample.
    for i in (0..r1.t.len()).step_by(97) {
        let dxd = Vector2::from(r1.x_dot[i]) - exp.target_at(i).xd;
        let want = -exp.learning_gain * dxd;
        let got = Vector2::from(r1.v_next[i]);
        assert!((want - got).norm() < 1e-15, "sample {i}");
    }
    let r2 = s.step().unwrap();
    assert_eq!(r2.v, r1.v_next, "trial 2 applies v_1");
}

#[test]
fn curve_anchor_keeps_the_written_curve_and_still_learns() {
    let mut settings = presets::paper();
    settings.task.anchor = bernstein::sim::Anchor::Curve;
    let mut s = Session4::new(&settings).unwrap();
    s.run(10).unwrap();
    let m = s.metrics();
    // The 0.024 mm start offset stays as an error the learning cannot remove entirely.
    assert!(m[9].rms_pos_err < 1e-4, "{}", m[9].rms_pos_err);
    let exp = s.setup();
    assert!((exp.target_at(0).x - Vector2::new(0.075, 0.400)).norm() < 1e-15);
}
