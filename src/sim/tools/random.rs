//! Seeded pseudo-random numbers for the experiments (the perturbed postures of Section 8):
//! xorshift64*, uniform, standard normal by Box–Muller, and unit vectors uniform on the
//! sphere. Deterministic for a seed on every platform, with no extra crate.

use nalgebra::SVector;

/// xorshift64* (Vigna): a tiny deterministic generator, no extra crate.
#[derive(Debug, Clone)]
pub struct XorShift(u64);

impl XorShift {
    /// A generator from a seed (0 is replaced by a fixed odd constant: the state must not be 0).
    pub fn new(seed: u64) -> Self {
        XorShift(if seed == 0 {
            0x9E37_79B9_7F4A_7C15
        } else {
            seed
        })
    }

    /// A generator for draw `index` of the stream `salt` of a seed (the noise of trial k,
    /// the random force of trial k, the true arm): the same three, the same numbers, and
    /// neighbouring seeds or indices give unrelated streams (splitmix64 of the three).
    pub fn stream(seed: u64, salt: u64, index: u64) -> Self {
        let mut z = seed
            .wrapping_add(salt.wrapping_mul(0x9E37_79B9_7F4A_7C15))
            .wrapping_add(index.wrapping_mul(0xD1B5_4A32_D192_ED03));
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        XorShift::new(z ^ (z >> 31))
    }

    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform(); // (0, 1]
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// Two independent standard normals from one Box–Muller draw (its cosine and sine).
    pub fn normal_pair(&mut self) -> (f64, f64) {
        let u1 = 1.0 - self.uniform(); // (0, 1]
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        (r * c, r * s)
    }

    /// A random unit vector in R^n (uniform on the sphere).
    pub fn unit_vector<const N: usize>(&mut self) -> SVector<f64, N> {
        // A draw of norm ≈ 0 has probability ≈ 0; the bound keeps the loop finite anyway.
        for _ in 0..64 {
            let v = SVector::<f64, N>::from_fn(|_, _| self.normal());
            let n = v.norm();
            if n > 1e-12 {
                return v / n;
            }
        }
        SVector::<f64, N>::from_fn(|i, _| if i == 0 { 1.0 } else { 0.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xorshift_is_deterministic_and_roughly_normal() {
        let mut a = XorShift::new(7);
        let mut b = XorShift::new(7);
        let va: Vec<f64> = (0..20_000).map(|_| a.normal()).collect();
        let vb: Vec<f64> = (0..20_000).map(|_| b.normal()).collect();
        assert_eq!(va, vb);
        let mean = va.iter().sum::<f64>() / va.len() as f64;
        let var = va.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / va.len() as f64;
        assert!(
            mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
            "{mean} {var}"
        );
        assert_ne!(XorShift::new(0).next_u64(), 0);
        // The pairs: both halves standard normal and uncorrelated.
        let mut c = XorShift::new(9);
        let pairs: Vec<(f64, f64)> = (0..20_000).map(|_| c.normal_pair()).collect();
        let n = pairs.len() as f64;
        for half in [0, 1] {
            let v: Vec<f64> = pairs
                .iter()
                .map(|p| if half == 0 { p.0 } else { p.1 })
                .collect();
            let mean = v.iter().sum::<f64>() / n;
            let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n;
            assert!(
                mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
                "{mean} {var}"
            );
        }
        let cov = pairs.iter().map(|p| p.0 * p.1).sum::<f64>() / n;
        assert!(cov.abs() < 0.03, "{cov}");
    }
}
