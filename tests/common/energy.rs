//! RK4 energy drift of a conservative arm, for the energy tests.

use bernstein::sim::SimError;
use bernstein::sim::mechanics::integrate::{State, rk4_step};
use nalgebra::Vector4;

/// The largest |E(t) − E(0)| over 1 s of RK4 steps of size `h` from (q0, q̇0), divided by
/// `scale`. `accel` gives q̈ at (q, q̇); `energy` is the quantity that should stay.
pub fn rk4_drift(
    q0: Vector4<f64>,
    qd0: Vector4<f64>,
    h: f64,
    accel: impl Fn(&Vector4<f64>, &Vector4<f64>) -> Result<Vector4<f64>, SimError>,
    energy: impl Fn(&State<4>) -> f64,
    scale: f64,
) -> f64 {
    let mut s = State { q: q0, qd: qd0 };
    let e0 = energy(&s);
    let mut worst = 0.0f64;
    for _ in 0..(1.0 / h).round() as usize {
        s = rk4_step(&s, h, |_, q, qd| accel(q, qd)).unwrap();
        worst = worst.max((energy(&s) - e0).abs());
    }
    worst / scale
}
