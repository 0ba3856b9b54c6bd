//! Tests of the task-space PD loop and its kernels.

use super::checks::{check_state, state_ok};
use super::four_link::{Plant4, Trig4};
use super::kernel::Kernel;
use super::*;
use crate::sim::mechanics::arm::paper_arm_params;
use crate::sim::mechanics::trig::CarriedTrig;

fn plant() -> Plant<4> {
    Plant::new(Arm::new(&paper_arm_params()).unwrap(), 0.5)
}

/// Deterministic pseudo-random numbers in [−1, 1) (xorshift).
fn randoms(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    let scale = a.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol * scale)
}

#[test]
fn four_link_kernel_agrees_with_the_generic_one() {
    let g = plant();
    let k = Plant4::new(&g).unwrap();
    let pd = TaskPd {
        stiffness: 10.0,
        damping_ratio: 2.5,
    };
    let kd = pd.damping_gain();
    let mut r = randoms(99);
    for _ in 0..500 {
        let theta: [f64; 4] = std::array::from_fn(|_| 3.0 * r());
        let w: [f64; 4] = std::array::from_fn(|_| 5.0 * r());
        let d: [f64; 4] = std::array::from_fn(|_| 0.0078 * r());
        let target = CurvePoint {
            x: Vector2::new(0.3 * r(), 0.3 + 0.2 * r()),
            xd: Vector2::new(r(), r()),
            xdd: Vector2::new(5.0 * r(), 5.0 * r()),
        };
        let v = Vector2::new(2.0 * r(), 2.0 * r());
        let lt = LinkTrig::from_angles(&theta);
        let t4 = <Trig4 as CarriedTrig<4>>::exact(&lt);
        // Stage trigonometry: the same operations in lanes.
        let a = lt.rotated(&d);
        let b = CarriedTrig::<4>::link_trig(&CarriedTrig::<4>::rotated(&t4, &d));
        assert_eq!(a, b);
        let pg = Kernel::<4>::posture(&g, &lt);
        let p4 = Kernel::<4>::posture(&k, &t4);
        assert!(<Plant4 as Kernel<4>>::factored(&p4));
        let xg = <Plant<4> as Kernel<4>>::endpoint(&pg);
        let x4 = <Plant4 as Kernel<4>>::endpoint(&p4);
        assert!((xg - x4).norm() < 1e-15, "{xg} vs {x4}");
        let (ag, vg) = Kernel::<4>::tracking(&g, &pd, kd, &pg, &w, &target, v);
        let (a4, v4) = Kernel::<4>::tracking(&k, &pd, kd, &p4, &w, &target, v);
        assert!(close(&ag, &a4, 1e-12), "{ag:?} vs {a4:?}");
        assert!((vg - v4).norm() < 1e-14, "{vg} vs {v4}");
        let cg = Kernel::<4>::constrained_posture(&g, &lt);
        let c4 = Kernel::<4>::constrained_posture(&k, &t4);
        assert!(<Plant4 as Kernel<4>>::solvable(&c4));
        let (ag, fg) = Kernel::<4>::constrained(&g, &cg, &w, &target);
        let (a4, f4) = Kernel::<4>::constrained(&k, &c4, &w, &target);
        assert!(close(&ag, &a4, 1e-11), "{ag:?} vs {a4:?}");
        assert!((fg - f4).norm() < 1e-11 * (1.0 + fg.norm()), "{fg} vs {f4}");
        let q: [f64; 4] = std::array::from_fn(|_| r());
        assert_eq!(
            <Plant<4> as Kernel<4>>::state_ok(&pg, &q, &w),
            <Plant4 as Kernel<4>>::state_ok(&p4, &q, &w)
        );
    }
}

#[test]
fn four_link_kernel_is_for_four_links_only() {
    let p3 = Plant::<3>::new(
        Arm::new(&crate::sim::mechanics::arm::ArmParams {
            lengths: vec![0.3, 0.3, 0.1],
            masses: vec![2.0, 1.0, 0.4],
            com: vec![0.1, 0.1, 0.05],
            inertias: vec![0.02, 0.01, 3e-4],
            joint_damping: vec![1.0, 0.5, 0.1],
        })
        .unwrap(),
        0.5,
    );
    assert!(Plant4::new(&p3).is_none());
    assert!(Plant4::new(&plant()).is_some());
}

#[test]
fn state_test_agrees_with_check_state() {
    let g = plant();
    let mut r = randoms(5);
    for i in 0..400 {
        let theta: [f64; 4] = std::array::from_fn(|_| 3.0 * r());
        let lt = LinkTrig::from_angles(&theta);
        let p = g.posture(&lt);
        let q: [f64; 4] = std::array::from_fn(|_| r());
        let mut qd: [f64; 4] = std::array::from_fn(|_| 900.0 * r());
        if i % 7 == 0 {
            qd[i % 4] = 2e3;
        }
        let mut q2 = q;
        if i % 11 == 0 {
            q2[1] = f64::NAN;
        }
        let fast = state_ok(&q2, &qd, &p.jx, &p.jy);
        let slow = check_state(&g.arm, 0.0, &lt, &q2, &qd).is_ok();
        assert_eq!(fast, slow, "{q2:?} {qd:?}");
    }
}
