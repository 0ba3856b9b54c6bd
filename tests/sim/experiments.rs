//! The paper's other planar experiments, through the public API: reaching by the virtual
//! spring-damper (eqs. 13–15), geodesics to N_P' (eqs. 6, 18), variability (Section 8) and
//! the IK + computed-torque contrast (eqs. 9–10). Structural properties, not sample values.

use bernstein::sim::mechanics::arm::Arm;
use bernstein::sim::paper::contrast::{self, ContrastSettings, NullSpaceTerm};
use bernstein::sim::paper::geodesic::{self, GeodesicSettings, GeodesicStart};
use bernstein::sim::paper::reach::{self, ReachProblem, ReachSettings};
use bernstein::sim::paper::variability::{self, PerturbMode, VariabilitySettings};
use bernstein::sim::tools::checks::posture_from_deg;
use bernstein::sim::tools::{manifold, paths};
use bernstein::sim::{Setup, SimError, ideal_signal, task::presets};
use nalgebra::{SVector, Vector2};

type Q = SVector<f64, 4>;

fn paper_arm() -> (Arm<4>, Q) {
    let s = presets::paper();
    let arm = Arm::<4>::new(&s.arm).unwrap();
    let q0 = posture_from_deg::<4>("q0", &s.task.initial_posture_deg).unwrap();
    (arm, q0)
}

fn reach_settings(target: [f64; 2]) -> ReachSettings {
    let mut rs = ReachSettings::from_settings(&presets::paper());
    rs.target = target;
    rs
}

fn run_reach(rs: &ReachSettings) -> reach::ReachResult<4> {
    let (arm, q0) = paper_arm();
    ReachProblem::new(&arm, &q0, rs).unwrap().run().unwrap()
}

// --- Reaching, eqs. (13)–(15) ---------------------------------------------------------

#[test]
fn reach_obeys_the_energy_law_15() {
    // E(t) − E(0) = −∫ dissipation (+ the work of a rising κ) to integration accuracy,
    // for eq. (13) as written and with a smooth onset of the spring.
    for rise in [0.0, 0.4] {
        let mut rs = reach_settings(reach::DEFAULT_TARGET);
        rs.stiffness_rise = rise;
        let r = run_reach(&rs);
        let s = r.summary();
        let scale = r
            .energy
            .iter()
            .cloned()
            .fold(0.0, f64::max)
            .max(s.spring_work);
        assert!(scale > 0.01, "{scale}");
        assert!(
            s.energy_residual < 1e-4 * scale,
            "rise {rise}: residual {:e} J of {scale} J",
            s.energy_residual
        );
        // Dissipation is never negative.
        assert!(r.dissipated.windows(2).all(|w| w[1] >= w[0]));
        if rise == 0.0 {
            // E is a Lyapunov function: it never rises (beyond the integration error).
            assert!(
                r.energy
                    .windows(2)
                    .all(|w| w[1] <= w[0] + s.energy_residual)
            );
            assert!(s.energy_final < 1e-3 * s.energy_initial);
        }
    }
}

#[test]
fn reach_converges_onto_the_ep_manifold() {
    let (arm, _) = paper_arm();
    for target in [[-0.025, 0.25], [0.2, 0.3], [-0.1, 0.4]] {
        let mut rs = reach_settings(target);
        rs.duration = 6.0;
        let r = run_reach(&rs);
        let s = r.summary();
        // The endpoint converges to x_d and the arm comes to rest: the final posture lies
        // on N_P' = {q | x(q) = x_d}.
        assert!(s.final_error < 1e-4, "{target:?}: {}", s.final_error);
        assert!(s.final_error < 1e-3 * s.distance);
        assert!(
            s.final_joint_speed < 1e-3,
            "{target:?}: {}",
            s.final_joint_speed
        );
        let qf = Q::from_column_slice(&s.final_posture);
        let on = manifold::project_to_fibre(&arm, &qf, Vector2::from(target), 1e-13, 20).unwrap();
        assert!(
            (on - qf).norm() < 1e-3,
            "{target:?}: {} rad off N_P'",
            (on - qf).norm()
        );
        // The distance to the target ends far below where it started, and the run
        // settles.
        assert!(s.settling_time.is_some_and(|t| t < rs.duration));
    }
}

#[test]
fn reach_speed_profile_is_single_peaked_and_the_path_quasi_straight() {
    for target in [[-0.025, 0.25], [0.075, 0.2], [0.2, 0.3], [0.15, 0.45]] {
        let s = run_reach(&reach_settings(target)).summary();
        assert_eq!(s.speed_peaks, 1, "{target:?}");
        assert!(s.peak_speed > 0.0 && s.peak_speed_time > 0.0);
        assert!(s.straightness < 0.1, "{target:?}: {}", s.straightness);
        assert!(s.path_length >= s.distance * (1.0 - 1e-3));
    }
    // With a smooth onset of the spring the acceleration is double-peaked (speeding up,
    // slowing down) and the speed peak moves away from t = 0.
    let mut rs = reach_settings(reach::DEFAULT_TARGET);
    rs.stiffness = 20.0;
    rs.stiffness_rise = 0.4;
    let s = run_reach(&rs).summary();
    assert_eq!(s.speed_peaks, 1);
    assert_eq!(s.accel_peaks, 2, "{:?}", s.accel_peak_times);
    assert!(s.accel_peak_times[0] < s.peak_speed_time && s.peak_speed_time < s.accel_peak_times[1]);
}

#[test]
fn reach_bad_targets_are_typed_errors() {
    let (arm, q0) = paper_arm();
    for target in [[0.8, 0.0], [0.0, arm.reach()], [-0.6, -0.6]] {
        let e = ReachProblem::new(&arm, &q0, &reach_settings(target)).unwrap_err();
        match &e {
            SimError::TargetOutsideWorkspace { field, reach, .. } => {
                assert_eq!(field, "reach.target");
                assert!((reach - arm.reach()).abs() < 1e-15);
            }
            other => panic!("{other}"),
        }
    }
    for (target, field) in [
        ([f64::NAN, 0.3], "reach.target.x"),
        ([0.0, f64::INFINITY], "reach.target.y"),
    ] {
        let e = ReachProblem::new(&arm, &q0, &reach_settings(target)).unwrap_err();
        assert!(
            matches!(&e, SimError::InvalidParameter { field: f, .. } if f == field),
            "{e}"
        );
    }
    let mut rs = reach_settings(reach::DEFAULT_TARGET);
    rs.duration = f64::NAN;
    let e = ReachProblem::new(&arm, &q0, &rs).unwrap_err().to_string();
    assert!(e.contains("reach.duration"), "{e}");
    let mut rs = reach_settings(reach::DEFAULT_TARGET);
    rs.stiffness_rise = 10.0;
    let e = ReachProblem::new(&arm, &q0, &rs).unwrap_err().to_string();
    assert!(e.contains("reach.stiffness_rise"), "{e}");
}

// --- Geodesics, eqs. (6), (18), (19) ------------------------------------------------------

fn geodesics(target: [f64; 2]) -> (geodesic::Geodesic<4>, geodesic::Geodesic<4>) {
    let (arm, q0) = paper_arm();
    let mut s = GeodesicSettings::new(target);
    let t = geodesic::shoot(&arm, &q0, &s).unwrap();
    s.start = GeodesicStart::RangeJt;
    let r = geodesic::shoot(&arm, &q0, &s).unwrap();
    (t, r)
}

/// Riemannian length of a joint-space polyline, ∑ ‖Δq‖_G at the segment midpoints.
fn polyline_length(arm: &Arm<4>, q: &[Q]) -> f64 {
    q.windows(2)
        .map(|w| manifold::metric_norm(arm, &((w[0] + w[1]) * 0.5), &(w[1] - w[0])))
        .sum()
}

#[test]
fn geodesics_conserve_kinetic_energy_and_meet_their_end_conditions() {
    let (arm, q0) = paper_arm();
    let target = reach::DEFAULT_TARGET;
    let (t, r) = geodesics(target);
    for g in [&t, &r] {
        assert!(
            g.energy_drift < 1e-10,
            "{:?}: {:e}",
            g.start,
            g.energy_drift
        );
        for (q, v) in g.q.iter().zip(&g.q_dot).step_by(50) {
            let e = arm.kinetic_energy(&Q::from(*q), &Q::from(*v));
            assert!((e - 0.5).abs() < 1e-10);
        }
        // The shooting residual is below its tolerance, and the curve starts at q⁰.
        assert!(
            g.residual <= geodesic::DEFAULT_TOLERANCE,
            "{:e}",
            g.residual
        );
        let end = Q::from(g.q[g.q.len() - 1]);
        assert!((arm.endpoint(&end) - Vector2::from(target)).norm() <= geodesic::DEFAULT_TOLERANCE);
        assert_eq!(Q::from(g.q[0]), q0);
        assert!((g.s[g.s.len() - 1] - g.length).abs() < 1e-15);
    }
    // Transversal: G q̇ ∈ range Jᵀ at the end. Range-Jᵀ start: q̇(0) ∈ range Jᵀ(q⁰).
    assert!(t.transversality < geodesic::TRANSVERSALITY_TOLERANCE);
    assert!(r.start_range_deviation < 1e-12);
}

#[test]
fn the_riemannian_distance_is_not_longer_than_other_curves_to_n_p_prime() {
    let (arm, q0) = paper_arm();
    let target = reach::DEFAULT_TARGET;
    let xd = Vector2::from(target);
    let (t, r) = geodesics(target);
    let d = t.length;
    assert!(d > 0.0);
    // The eq.-(19)-at-start geodesic also reaches N_P', so it cannot be shorter.
    assert!(r.length >= d * (1.0 - 1e-9), "{} < {d}", r.length);
    // The reaching motion of eq. (13), closed onto N_P' by a short joint segment.
    let run = run_reach(&reach_settings(target));
    let q_end = Q::from(run.q[run.q.len() - 1]);
    let q_on = manifold::project_to_fibre(&arm, &q_end, xd, 1e-13, 20).unwrap();
    let closed = run.riemannian_length[run.riemannian_length.len() - 1]
        + manifold::straight_line_length(&arm, &q_end, &q_on, 40);
    assert!(closed > d, "reaching {closed} vs {d}");
    // Straight joint-space lines to postures on N_P': the reaching posture, the
    // geodesic's own end, the minimum-norm IK posture, and postures around those.
    let q_geo = Q::from(t.q[t.q.len() - 1]);
    let q_ik = manifold::project_to_fibre(&arm, &q0, xd, 1e-13, 50).unwrap();
    let mut ends = vec![q_on, q_geo, q_ik];
    for base in [q_on, q_geo] {
        let w = manifold::null_basis(&arm, &base).unwrap();
        for k in 0..6 {
            let a = k as f64 * std::f64::consts::TAU / 6.0;
            let step = (w[0] * a.cos() + w[1] * a.sin()) * 0.15;
            ends.push(manifold::project_to_fibre(&arm, &(base + step), xd, 1e-13, 50).unwrap());
        }
    }
    for q in &ends {
        assert!((arm.endpoint(q) - xd).norm() < 1e-12);
        let l = manifold::straight_line_length(&arm, &q0, q, 400);
        assert!(l >= d, "line to {q:?}: {l} < {d}");
    }
    // Bent copies of the geodesic with the same ends are longer (it is a local minimum).
    let path: Vec<Q> = t.q.iter().map(|q| Q::from(*q)).collect();
    let base = polyline_length(&arm, &path);
    assert!((base - d).abs() < 1e-6 * d, "{base} vs {d}");
    for dir in [
        Q::new(1.0, 0.0, 0.0, 0.0),
        Q::new(0.0, -1.0, 1.0, 0.0),
        Q::new(0.3, 0.2, -0.5, 1.0),
    ] {
        let n = path.len() - 1;
        let bent: Vec<Q> = path
            .iter()
            .enumerate()
            .map(|(i, q)| q + dir * (0.02 * (std::f64::consts::PI * i as f64 / n as f64).sin()))
            .collect();
        assert!(polyline_length(&arm, &bent) > base);
    }
}

#[test]
fn the_geodesic_endpoint_path_resembles_the_reaching_path() {
    // Section 5: the endpoint trajectory of the reaching motion resembles that of the
    // geodesic from the same posture to N_P'. Both go from x(q⁰) to x_d; compared after
    // resampling by arclength, they stay within a tenth of the distance of each other.
    let target = reach::DEFAULT_TARGET;
    let (t, _) = geodesics(target);
    let run = run_reach(&reach_settings(target));
    let c = paths::compare_paths(&t.x, &run.x, 201);
    let dist = run.summary().distance;
    assert!(c.mean_distance < 0.1 * dist, "{c:?}");
    // Nowhere do they part by more than a fifth of the distance.
    assert!(c.max_distance < 0.2 * dist, "{c:?}");
    assert!(c.straightness_a < 0.1 && c.straightness_b < 0.1, "{c:?}");
    let same = paths::compare_paths(&run.x, &run.x, 101);
    assert!(same.max_distance < 1e-15);
}

#[test]
fn geodesic_bad_input_is_a_typed_error_not_a_hang() {
    let (arm, q0) = paper_arm();
    let e = geodesic::shoot(&arm, &q0, &GeodesicSettings::new([0.9, 0.0])).unwrap_err();
    assert!(matches!(e, SimError::TargetOutsideWorkspace { .. }), "{e}");
    let mut s = GeodesicSettings::new([0.0, 0.3]);
    s.max_iterations = 2;
    s.tolerance = 1e-18;
    let e = geodesic::shoot(&arm, &q0, &s).unwrap_err();
    assert!(matches!(e, SimError::NoConvergence { .. }), "{e}");
    // A start on N_P' has distance zero.
    let x0: [f64; 2] = arm.endpoint(&q0).into();
    let g = geodesic::shoot(&arm, &q0, &GeodesicSettings::new(x0)).unwrap();
    assert_eq!(g.length, 0.0);
}

// --- Variability, Section 8 ---------------------------------------------------------------

fn small(mode: PerturbMode, seed: u64) -> VariabilitySettings {
    VariabilitySettings {
        cases: 4,
        seed,
        spread_deg: 3.0,
        mode,
        trials: 3,
    }
}

#[test]
fn joint_spread_is_much_larger_than_endpoint_spread() {
    let settings = presets::paper();
    let spread = 3f64.to_radians();
    // Null-space perturbations: the same start point, the same curve.
    let r = variability::run::<4>(&settings, &small(PerturbMode::Null, 1)).unwrap();
    assert!(r.start_offsets.iter().all(|d| *d < 1e-12));
    // Trial 3 of learning still has ≈ 0.3 mm of tracking error, so its endpoints spread
    // a little; the joints spread two orders of magnitude more.
    for sp in [&r.trial, &r.ideal] {
        assert!(sp.joint > 0.3 * spread, "{sp:?}");
        assert!(sp.ratio < 0.05, "{sp:?}");
        assert!(sp.ucm_orthogonal < 0.05 * sp.ucm_parallel, "{sp:?}");
    }
    // Across the cases, q_d differs along N_P' (the curvature of N_P' leaves a trace
    // across it, the mean posture being off the manifold).
    assert!(
        r.ideal.ucm_orthogonal < 0.01 * r.ideal.ucm_parallel,
        "{:?}",
        r.ideal
    );
    // The ideal motions put the endpoint exactly on the curve: no endpoint spread at all.
    assert!(
        r.ideal.endpoint < 1e-9 && r.ideal.ratio < 1e-6,
        "{:?}",
        r.ideal
    );
    // δq perturbations: translated copies of the curve; compare shapes with joint motions.
    let r = variability::run::<4>(&settings, &small(PerturbMode::Dq, 1)).unwrap();
    for sp in [&r.trial, &r.ideal] {
        assert!(sp.joint_motion > 0.1 * spread, "{sp:?}");
        assert!(sp.path_ratio < 0.05, "{sp:?}");
    }
    assert!(r.ideal.endpoint_path < 1e-9);
}

#[test]
fn variability_is_deterministic_for_a_seed() {
    let settings = presets::paper();
    let a = variability::run::<4>(&settings, &small(PerturbMode::Dq, 42)).unwrap();
    let b = variability::run::<4>(&settings, &small(PerturbMode::Dq, 42)).unwrap();
    assert_eq!(a, b);
    let (arm, q0) = paper_arm();
    let pa = variability::perturbed_postures(&arm, &q0, &small(PerturbMode::Dq, 42)).unwrap();
    let pc = variability::perturbed_postures(&arm, &q0, &small(PerturbMode::Dq, 43)).unwrap();
    assert_ne!(pa, pc);
}

#[test]
fn variability_bad_input_names_the_field() {
    let settings = presets::paper();
    let mut s = small(PerturbMode::Null, 1);
    s.cases = 10_000;
    let e = variability::run::<4>(&settings, &s)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("variability.cases") && e.contains("10000"),
        "{e}"
    );
    let mut s = small(PerturbMode::Null, 1);
    s.spread_deg = f64::INFINITY;
    let e = variability::run::<4>(&settings, &s)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("variability.spread_deg") && e.contains("inf"),
        "{e}"
    );
}

// --- The classical contrast, eqs. (9)–(10) ---------------------------------------------------

fn contrast_exp() -> Setup<4> {
    let mut s = presets::paper();
    s.task.dt = 0.002;
    Setup::new(&s).unwrap()
}

#[test]
fn ik_puts_the_endpoint_on_the_curve_and_nu_zero_stays_in_range_jt() {
    let exp = contrast_exp();
    let arm = exp.arm();
    for term in [NullSpaceTerm::None, NullSpaceTerm::centre()] {
        let ik = contrast::resolved_rate_ik(&exp, &term).unwrap();
        for (q, xd) in ik.q.iter().zip(&ik.x_d) {
            assert!((arm.endpoint(q) - xd).norm() < 1e-9, "{term:?}");
        }
        // x_d is the experiment's curve (anchored to the arm).
        for (i, xd) in ik.x_d.iter().enumerate().step_by(101) {
            assert!((xd - exp.curve.eval(ik.t[i]).x).norm() < 1e-12);
        }
    }
    let ik = contrast::resolved_rate_ik(&exp, &NullSpaceTerm::None).unwrap();
    for (q, v) in ik.q.iter().zip(&ik.q_dot) {
        let p = manifold::null_projector(&arm.jacobian(q)).unwrap();
        assert!((p * v).norm() <= 1e-12 * (1.0 + v.norm()));
    }
}

#[test]
fn computed_torque_tracks_the_ik_path() {
    let exp = contrast_exp();
    let r = contrast::run(&exp, None, &ContrastSettings::default()).unwrap();
    assert!(r.summary.arm_joint_error_max < 1e-6, "{:?}", r.summary);
    assert!(r.summary.arm_endpoint_error_max < 1e-6);
    // Started off the reference (q̇_ik(0) ≠ 0 when the centre is not q⁰), the error dies
    // out at the loop's bandwidth.
    let s = ContrastSettings {
        null_space: NullSpaceTerm::Centre {
            gain: 5.0,
            centre: vec![0.5, 1.2, 0.7, 0.9],
        },
        bandwidth: 20.0,
    };
    let r = contrast::run(&exp, None, &s).unwrap();
    let err: Vec<f64> = r
        .q_arm
        .iter()
        .zip(&r.q_ik)
        .map(|(a, b)| (Q::from(*a) - Q::from(*b)).norm())
        .collect();
    let early = err.iter().cloned().fold(0.0, f64::max);
    let late = err[err.len() / 2..].iter().cloned().fold(0.0, f64::max);
    assert!(early > 1e-4 && late < 1e-3 * early, "{early} {late}");
}

#[test]
fn two_indices_give_two_joint_paths_for_one_endpoint_path_and_neither_is_the_learnt_one() {
    let exp = contrast_exp();
    let ideal = ideal_signal(&exp).unwrap();
    let a = contrast::run(&exp, Some(&ideal), &ContrastSettings::default()).unwrap();
    let s = ContrastSettings {
        null_space: NullSpaceTerm::centre(),
        ..Default::default()
    };
    let b = contrast::run(&exp, Some(&ideal), &s).unwrap();
    let joint_gap = contrast::joint_path_distance(&a.q_ik, &b.q_ik);
    let endpoint_gap = a
        .x_ik
        .iter()
        .zip(&b.x_ik)
        .map(|(x, y)| (Vector2::from(*x) - Vector2::from(*y)).norm())
        .fold(0.0, f64::max);
    assert!(joint_gap > 1e-2, "{joint_gap}");
    assert!(endpoint_gap < 1e-9, "{endpoint_gap}");
    // The motion of Section 4 has a null-space velocity (η̇ ≠ 0); the minimum-norm IK has
    // none; and it is a different joint path from both IK paths.
    assert!(a.summary.ik_null_speed_rms < 1e-9);
    assert!(a.summary.ideal_null_speed_rms.unwrap() > 0.1);
    for r in [&a, &b] {
        assert!(
            r.summary.ideal_joint_diff_rms.unwrap() > 0.1,
            "{:?}",
            r.summary
        );
    }
}
