//! Fixtures shared by the unit tests of the sim modules (they import nothing of the crate,
//! so that any module's tests may use them). The paper's arm and q(0) are
//! `mechanics::arm::{paper_arm, paper_q0}`.

use nalgebra::Vector4;

/// Deterministic pseudo-random vectors with entries in [−scale, scale) (xorshift).
pub fn random_vectors(n: usize, seed: u64, scale: f64) -> Vec<Vector4<f64>> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            Vector4::from_fn(|_, _| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                ((s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * scale
            })
        })
        .collect()
}

/// Deterministic pseudo-random postures, every angle in [−π, π).
pub fn random_postures(n: usize, seed: u64) -> Vec<Vector4<f64>> {
    random_vectors(n, seed, std::f64::consts::PI)
}
