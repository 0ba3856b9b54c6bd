//! A zero-phase low-pass filter: a second-order Butterworth section run forwards, then
//! backwards over the samples (so no phase lag, and the magnitude response squared: −6 dB
//! at the cut-off). Each pass starts in the steady state of its first sample, as if the
//! signal went on constant beyond its ends, so that a constant signal passes unchanged.

/// A second-order Butterworth low-pass (bilinear transform, prewarped), direct form II
/// transposed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowPass {
    b0: f64,
    b1: f64,
    b2: f64,
    a1: f64,
    a2: f64,
}

impl LowPass {
    /// A low-pass with cut-off `hz` for samples `dt` apart (0 < hz < 1/(2 dt)).
    pub fn new(hz: f64, dt: f64) -> Self {
        let k = (std::f64::consts::PI * hz * dt).tan();
        let s2 = std::f64::consts::SQRT_2;
        let norm = 1.0 / (1.0 + s2 * k + k * k);
        let b0 = k * k * norm;
        LowPass {
            b0,
            b1: 2.0 * b0,
            b2: b0,
            a1: 2.0 * (k * k - 1.0) * norm,
            a2: (1.0 - s2 * k + k * k) * norm,
        }
    }

    /// One pass over `x` in the order `order` gives.
    fn pass(&self, x: &mut [f64], order: impl Iterator<Item = usize> + Clone) {
        let Some(first) = order.clone().next() else {
            return;
        };
        let x0 = x[first];
        let mut z2 = (self.b2 - self.a2) * x0;
        let mut z1 = (self.b1 - self.a1) * x0 + z2;
        for i in order {
            let u = x[i];
            let y = self.b0 * u + z1;
            z1 = self.b1 * u - self.a1 * y + z2;
            z2 = self.b2 * u - self.a2 * y;
            x[i] = y;
        }
    }

    /// Filters `x` in place, forwards then backwards.
    pub fn zero_phase(&self, x: &mut [f64]) {
        let n = x.len();
        self.pass(x, 0..n);
        self.pass(x, (0..n).rev());
    }

    /// Filters each component of a series of points in place.
    pub fn zero_phase_points<const M: usize>(&self, points: &mut [[f64; M]]) {
        let mut axis = vec![0.0; points.len()];
        for c in 0..M {
            for (a, p) in axis.iter_mut().zip(points.iter()) {
                *a = p[c];
            }
            self.zero_phase(&mut axis);
            for (a, p) in axis.iter().zip(points.iter_mut()) {
                p[c] = *a;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// RMS amplitude of a unit sine of `hz` after filtering, away from the ends.
    fn gain(f: &LowPass, hz: f64, dt: f64) -> f64 {
        let n = 20_000;
        let mut x: Vec<f64> = (0..n)
            .map(|i| (std::f64::consts::TAU * hz * i as f64 * dt).sin())
            .collect();
        f.zero_phase(&mut x);
        let mid = &x[n / 4..3 * n / 4];
        (mid.iter().map(|v| v * v).sum::<f64>() / mid.len() as f64).sqrt() * 2f64.sqrt()
    }

    #[test]
    fn passes_constants_and_low_frequencies_and_stops_high_ones_without_lag() {
        let dt = 1e-3;
        let f = LowPass::new(10.0, dt);
        let mut c = vec![3.5; 500];
        f.zero_phase(&mut c);
        assert!(c.iter().all(|v| (v - 3.5).abs() < 1e-12));
        // Butterworth squared: |H|² = 1 / (1 + (f/fc)⁴) at the analogue frequencies.
        assert!((gain(&f, 1.0, dt) - 1.0).abs() < 1e-3);
        assert!((gain(&f, 10.0, dt) - 0.5).abs() < 0.01);
        assert!(gain(&f, 100.0, dt) < 2e-4);
        // Zero phase: a slow sine keeps its peak where it was.
        let n = 4000;
        let mut s: Vec<f64> = (0..n)
            .map(|i| (std::f64::consts::TAU * 0.5 * i as f64 * dt).sin())
            .collect();
        f.zero_phase(&mut s);
        let peak = (0..n / 2).max_by(|a, b| s[*a].total_cmp(&s[*b])).unwrap();
        assert!((peak as i64 - 500).abs() <= 1, "{peak}");
    }
}
