//! Section 6: the arm in a vertical plane. Structural tests of the gravity model, of the
//! ideal motion of eqs. (53)–(57) under each compensation, and of learning with it.

use bernstein::sim::mechanics::gravity::{
    Compensation, Gravity, GravitySettings, STANDARD_GRAVITY,
};
use bernstein::sim::mechanics::integrate::State;

use crate::common::energy::rk4_drift;
use bernstein::sim::{IdealSolution, Session4, Settings, Setup, ideal_signal, task::presets};
use nalgebra::{Matrix2, Vector2, Vector4};

fn vertical(c: Compensation) -> Settings {
    let mut s = presets::paper();
    s.gravity = GravitySettings {
        acceleration: STANDARD_GRAVITY,
        compensation: c,
        ..GravitySettings::default()
    };
    s
}

fn ideal(s: &Settings) -> (Setup<4>, IdealSolution<4>) {
    let exp = Setup::<4>::new(s).unwrap();
    let id = ideal_signal(&exp).unwrap();
    (exp, id)
}

fn max_dist<const M: usize>(a: &[[f64; M]], b: &[[f64; M]]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .fold(0.0, f64::max)
}

/// Undamped, unforced arm under gravity: kinetic + potential energy is conserved, and
/// RK4's error shrinks like h⁴.
#[test]
fn rk4_conserves_kinetic_plus_potential_energy() {
    let exp = Setup::<4>::new(&vertical(Compensation::None)).unwrap();
    let arm = exp.arm();
    let grav = exp.gravity().unwrap();
    let q0 = Vector4::new(0.4, 1.2, 0.7, 1.0);
    let qd0 = Vector4::new(1.0, -1.5, 2.0, -2.5);
    let energy = |s: &State<4>| arm.kinetic_energy(&s.q, &s.qd) + grav.potential(&s.q);
    let scale = arm.kinetic_energy(&q0, &qd0);
    let drift = |h: f64| {
        rk4_drift(
            q0,
            qd0,
            h,
            |q, qd| arm.forward_dynamics(q, qd, &-grav.split(arm, q).g),
            energy,
            scale,
        )
    };
    // The arm falls and whips its light distal links: steps of 1 ms and 0.5 ms.
    let (d1, d2) = (drift(1e-3), drift(5e-4));
    assert!(d1 < 2e-4, "relative energy drift {d1} at h = 1 ms");
    let ratio = d1 / d2;
    assert!(
        (10.0..24.0).contains(&ratio),
        "drift ratio {ratio} (h⁴ predicts 16)"
    );
}

/// With gravity off the mode is Section 5 exactly: a `[gravity]` table with g = 0 gives
/// the same numbers, bit for bit, as none at all.
#[test]
fn gravity_off_is_section_5_exactly() {
    let mut off = presets::paper();
    off.gravity = GravitySettings {
        acceleration: 0.0,
        compensation: Compensation::None,
        ..GravitySettings::default()
    };
    let mut a = Session4::new(&presets::paper()).unwrap();
    let mut b = Session4::new(&off).unwrap();
    assert!(b.setup().gravity().is_none());
    a.run(3).unwrap();
    b.run(3).unwrap();
    assert_eq!(a.metrics(), b.metrics());
    assert_eq!(a.records(), b.records());
    assert_eq!(a.ideal().unwrap(), b.ideal().unwrap());
}

/// Full feedforward compensation of g (the paper's abstract) leaves Section 5: the
/// ideal motion and every trial agree with the horizontal plane to rounding.
#[test]
fn full_compensation_reduces_to_section_5() {
    let mut a = Session4::new(&presets::paper()).unwrap();
    let mut b = Session4::new(&vertical(Compensation::Full)).unwrap();
    assert!(b.setup().gravity().is_some());
    a.run(4).unwrap();
    b.run(4).unwrap();
    let (ia, ib) = (a.ideal().unwrap(), b.ideal().unwrap());
    assert!(max_dist(&ia.q, &ib.q) < 1e-10);
    assert!(max_dist(&ia.v, &ib.v) < 1e-9);
    assert!(ia.gravity_force.is_empty());
    assert!(ib.gravity_force.iter().all(|w| *w == [0.0, 0.0]));
    for (ra, rb) in a.records().iter().zip(b.records()) {
        assert!(max_dist(&ra.x, &rb.x) < 1e-10, "trial {}", ra.trial);
        assert!(
            max_dist(&ra.v_next, &rb.v_next) < 1e-8,
            "trial {}",
            ra.trial
        );
    }
}

/// With g2 fed forward, eq. (55) loses its gravity term (Wᵀ g1 = 0): the ideal joint
/// motion is that of Section 5, and v_d differs from Section 5's by exactly w = (J⁺)ᵀ g
/// along it, the part of gravity the learned signal takes over.
#[test]
fn null_space_compensation_keeps_the_joint_motion_and_shifts_v_d_by_the_task_force() {
    let (_, flat) = ideal(&presets::paper());
    let (exp, id) = ideal(&vertical(Compensation::NullSpace));
    let arm = exp.arm();
    let grav = exp.gravity().unwrap();
    assert!(max_dist(&flat.q, &id.q) < 1e-10, "q_d moved");
    let mut worst = 0.0f64;
    let mut w_max = 0.0f64;
    for i in 0..id.t.len() {
        let w = grav.split(arm, &Vector4::from(id.q[i])).w;
        assert_eq!(
            Vector2::from(id.gravity_force[i]),
            w,
            "the share drawn in Fig. 6"
        );
        let shift = Vector2::from(id.v[i]) - Vector2::from(flat.v[i]);
        worst = worst.max((shift - w).norm());
        w_max = w_max.max(w.norm());
    }
    assert!(
        w_max > 10.0,
        "gravity's task force is tens of newtons: {w_max}"
    );
    assert!(worst < 1e-9 * w_max, "v_d − v_d⁽⁵⁾ − w = {worst} N");
}

/// Without compensation the ideal motion still exists (eqs. (53)–(57)): the endpoint is
/// on the curve, the residual of eq. (51) with v = v_d vanishes, so its null-space part
/// (eq. (55), with Wᵀ g) holds; and g2 moves the joints away from Section 5's q_d.
#[test]
fn uncompensated_ideal_motion_satisfies_eq_51_and_leaves_section_5() {
    let settings = vertical(Compensation::None);
    let (exp, id) = ideal(&settings);
    let (_, flat) = ideal(&presets::paper());
    let arm = exp.arm();
    let grav = exp.gravity().unwrap();
    let zeta0 = settings.gains.joint_damping_scale;
    let (mut worst_x, mut worst_r, mut worst_null, mut scale) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for i in 0..id.t.len() {
        let q = Vector4::from(id.q[i]);
        let qd = Vector4::from(id.q_dot[i]);
        let qdd = Vector4::from(id.q_ddot[i]);
        worst_x = worst_x.max((arm.endpoint(&q) - exp.target_at(i).x).norm());
        let r = arm.mass_matrix(&q) * qdd
            + arm.velocity_terms(&q, &qd)
            + arm.damping_torque(zeta0, &qd)
            + grav.split(arm, &q).g;
        let j = arm.jacobian(&q);
        let jjt: Matrix2<f64> = j * j.transpose();
        let proj = j.transpose() * jjt.try_inverse().unwrap() * j * r;
        worst_null = worst_null.max((r - proj).norm());
        worst_r = worst_r.max((r - j.transpose() * id.v_at(i)).norm());
        scale = scale.max(r.norm());
    }
    // The constraint is kept by integrating ẍ = ẍ_d; the posture swings far, so RK4's
    // drift is larger than in Section 5 (1e-9).
    assert!(worst_x < 1e-7, "|x(q_d) − x_d| = {worst_x}");
    assert!(
        worst_null < 1e-9 * scale,
        "Wᵀ residual {worst_null} (scale {scale})"
    );
    assert!(worst_r < 1e-9 * scale, "r − Jᵀ v_d = {worst_r}");
    let sag = max_dist(&flat.q, &id.q);
    assert!(
        sag > 0.1,
        "g2 should move the posture: max |q_d − q_d⁽⁵⁾| = {sag} rad"
    );
}

/// The learned signal takes over gravity's task-space part: with g2 fed forward the
/// RMS error falls every trial and v_k approaches v_d (which contains w, see above).
#[test]
fn learning_takes_over_gravity_in_the_task_space() {
    let mut s = Session4::new(&presets::builtin("paper-alpha-gravity").unwrap()).unwrap();
    let v0 = s.setup().initial_feedforward();
    assert!(v0.norm() > 10.0, "trial 1 starts from the hold force: {v0}");
    assert!(s.next_signal().iter().all(|v| *v == v0));
    s.run(20).unwrap();
    let m = s.metrics();
    for w in m.windows(2) {
        assert!(
            w[1].rms_pos_err < w[0].rms_pos_err,
            "RMS error rose from trial {} to {}",
            w[0].trial,
            w[1].trial
        );
    }
    assert!(m[0].rms_pos_err > 0.01, "trial 1 {} m", m[0].rms_pos_err);
    let last = m.last().unwrap();
    assert!(last.rms_pos_err < 1e-5, "trial 20 {} m", last.rms_pos_err);
    assert!(last.rms_v_err.unwrap() < 0.01 * m[0].rms_v_err.unwrap());
    // Reset returns to the hold force.
    s.reset();
    assert!(s.next_signal().iter().all(|v| *v == v0));
}

#[test]
fn hold_force_is_the_static_balance_at_the_start() {
    let exp = Setup::<4>::new(&vertical(Compensation::NullSpace)).unwrap();
    let arm = exp.arm();
    let grav: &Gravity<4> = exp.gravity().unwrap();
    // Jᵀ v_0 + g2 = g at q(0): the arm starts at rest.
    let split = grav.split(arm, &exp.q0);
    let tau = arm.jacobian(&exp.q0).transpose() * exp.initial_feedforward() + split.g2;
    assert!((tau - split.g).norm() < 1e-12);
    let acc = arm
        .forward_dynamics(&exp.q0, &Vector4::zeros(), &(tau - split.g))
        .unwrap();
    assert!(acc.norm() < 1e-9, "q̈(0) = {acc}");
}

#[test]
fn gravity_settings_are_checked_and_named() {
    for (toml, field) in [
        ("acceleration = -9.8", "gravity.acceleration"),
        ("acceleration = 500.0", "gravity.acceleration"),
        ("acceleration = nan", "gravity.acceleration"),
        ("compensation = \"some\"", "compensation"),
        ("strength = 1.0", "strength"),
    ] {
        let src = format!(
            "{}\n[gravity]\n{toml}\n",
            include_str!("../../assets/presets/paper-alpha.toml")
        );
        let e = match presets::parse("test", &src) {
            Ok(s) => Setup::<4>::new(&s).unwrap_err().to_string(),
            Err(e) => e.to_string(),
        };
        assert!(e.contains(field), "{toml}: {e}");
    }
}

#[test]
fn gravity_presets_round_trip_through_toml() {
    for name in ["paper-alpha-gravity", "paper-alpha-gravity-uncompensated"] {
        let s = presets::builtin(name).unwrap();
        assert!(!s.gravity.is_off());
        let back = presets::parse(name, &presets::to_toml(&s).unwrap()).unwrap();
        assert_eq!(s, back);
    }
    // A horizontal preset writes no [gravity] table.
    assert!(
        !presets::to_toml(&presets::paper())
            .unwrap()
            .contains("gravity")
    );
}
