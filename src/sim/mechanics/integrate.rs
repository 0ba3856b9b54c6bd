//! Fixed-step classical Runge–Kutta (RK4) for second-order systems q̈ = a(t, q, q̇).

use nalgebra::SVector;

use super::fused::{Madd, Plain};

/// Joint state (q, q̇).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State<const N: usize> {
    pub q: SVector<f64, N>,
    pub qd: SVector<f64, N>,
}

impl<const N: usize> State<N> {
    /// At rest at posture `q`.
    pub fn at_rest(q: SVector<f64, N>) -> Self {
        State {
            q,
            qd: SVector::zeros(),
        }
    }

    pub fn is_finite(&self) -> bool {
        self.q.iter().chain(self.qd.iter()).all(|v| v.is_finite())
    }
}

/// The RK4 stage times as multiples of the step: stage `s` is evaluated at t + STAGE_TIME[s]·h.
pub const STAGE_TIME: [f64; 4] = [0.0, 0.5, 0.5, 1.0];

/// The index of a stage on the half-step grid t_j = j·h/2 for the step that starts at t_i:
/// stage 0 ↦ 2i, stages 1 and 2 ↦ 2i + 1, stage 3 ↦ 2i + 2.
#[inline(always)]
pub fn half_step_index(step: usize, stage: usize) -> usize {
    // ⌈stage / 2⌉ is 0, 1, 1, 2: arithmetic, where a table would be stored and read on
    // every stage.
    debug_assert!(stage < 4, "RK4 has four stages");
    2 * step + stage.div_ceil(2)
}

/// One classical RK4 step of length `h`. `accel(stage, q, q̇)` returns q̈ at the stage's
/// time (see [`STAGE_TIME`]); its error aborts the step.
#[inline(always)]
pub fn rk4_step<const N: usize, E>(
    s: &State<N>,
    h: f64,
    mut accel: impl FnMut(usize, &SVector<f64, N>, &SVector<f64, N>) -> Result<SVector<f64, N>, E>,
) -> Result<State<N>, E> {
    let half = 0.5 * h;
    let a1 = accel(0, &s.q, &s.qd)?;
    let q2 = s.q + s.qd * half;
    let qd2 = s.qd + a1 * half;
    let a2 = accel(1, &q2, &qd2)?;
    let q3 = s.q + qd2 * half;
    let qd3 = s.qd + a2 * half;
    let a3 = accel(2, &q3, &qd3)?;
    let q4 = s.q + qd3 * h;
    let qd4 = s.qd + a3 * h;
    let a4 = accel(3, &q4, &qd4)?;
    let sixth = h / 6.0;
    Ok(State {
        q: s.q + (s.qd + (qd2 + qd3) * 2.0 + qd4) * sixth,
        qd: s.qd + (a1 + (a2 + a3) * 2.0 + a4) * sixth,
    })
}

/// One classical RK4 step of θ̈ = a(t, θ, θ̇) for a right-hand side that reads the
/// position only through its offset from the step's start (the caller carries what it
/// needs of θ, e.g. the link trigonometry, and moves it by the offset).
///
/// The stage positions are θ + d_s with d_1 = h/2 θ̇, d_2 = h/2 θ̇_2, d_3 = h θ̇_3, and the
/// stage velocities θ̇_{s+1} = θ̇ + c_s h a_s: the arithmetic of [`rk4_step`], except that
/// θ + d_s is never rounded to a number. `a0` is the acceleration at the step's start (the
/// caller evaluates it at the sample, where it also records the state);
/// `accel(stage, d, θ̇_s)` gives the others. Returns θ, θ̇ at the end of the step and the
/// increment θ_new − θ before rounding. Mark `accel` `#[inline(always)]`: it is called
/// three times, and an evaluation left out of line passes everything through memory.
#[inline(always)]
pub(crate) fn rk4_step_offsets<const N: usize>(
    theta: &[f64; N],
    omega: &[f64; N],
    a0: &[f64; N],
    h: f64,
    accel: impl FnMut(usize, &[f64; N], &[f64; N]) -> [f64; N],
) -> ([f64; N], [f64; N], [f64; N]) {
    rk4_step_offsets_with::<Plain, N>(theta, omega, a0, h, accel)
}

/// [`rk4_step_offsets`] in the rounding `A`.
#[inline(always)]
pub(crate) fn rk4_step_offsets_with<A: Madd, const N: usize>(
    theta: &[f64; N],
    omega: &[f64; N],
    a0: &[f64; N],
    h: f64,
    mut accel: impl FnMut(usize, &[f64; N], &[f64; N]) -> [f64; N],
) -> ([f64; N], [f64; N], [f64; N]) {
    let half = 0.5 * h;
    let d1: [f64; N] = std::array::from_fn(|i| omega[i] * half);
    let w1: [f64; N] = std::array::from_fn(|i| A::madd(a0[i], half, omega[i]));
    let a1 = accel(1, &d1, &w1);
    let d2: [f64; N] = std::array::from_fn(|i| w1[i] * half);
    let w2: [f64; N] = std::array::from_fn(|i| A::madd(a1[i], half, omega[i]));
    let a2 = accel(2, &d2, &w2);
    let d3: [f64; N] = std::array::from_fn(|i| w2[i] * h);
    let w3: [f64; N] = std::array::from_fn(|i| A::madd(a2[i], h, omega[i]));
    let a3 = accel(3, &d3, &w3);
    let sixth = h / 6.0;
    let delta: [f64; N] =
        std::array::from_fn(|i| (omega[i] + (w1[i] + w2[i]) * 2.0 + w3[i]) * sixth);
    let theta_new = std::array::from_fn(|i| theta[i] + delta[i]);
    let omega_new =
        std::array::from_fn(|i| A::madd(a0[i] + (a1[i] + a2[i]) * 2.0 + a3[i], sixth, omega[i]));
    (theta_new, omega_new, delta)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    #[test]
    fn rk4_is_fourth_order_on_the_harmonic_oscillator() {
        // q̈ = −q, q(0) = 1: error at t = 1 should fall by ≈ 16 when h halves.
        let err = |n: usize| {
            let h = 1.0 / n as f64;
            let mut s = State {
                q: Vector1::new(1.0),
                qd: Vector1::new(0.0),
            };
            for _ in 0..n {
                s = rk4_step(&s, h, |_, q, _| Ok::<_, ()>(-q)).unwrap();
            }
            (s.q[0] - 1f64.cos()).abs()
        };
        let ratio = err(20) / err(40);
        assert!((14.0..18.0).contains(&ratio), "ratio {ratio}");
    }

    #[test]
    fn offset_form_is_rk4() {
        // A nonlinear pendulum pair, θ̈ = −sin θ − 0.1 θ̇, both forms from the same state.
        let f = |q: f64, w: f64| -q.sin() - 0.1 * w;
        let mut s = State {
            q: nalgebra::Vector2::new(1.0, -0.5),
            qd: nalgebra::Vector2::new(0.3, 2.0),
        };
        let mut theta = [1.0, -0.5];
        let mut omega = [0.3, 2.0];
        let h = 0.01;
        for _ in 0..500 {
            s = rk4_step(&s, h, |_, q, qd| {
                Ok::<_, ()>(nalgebra::Vector2::new(f(q[0], qd[0]), f(q[1], qd[1])))
            })
            .unwrap();
            let a0 = [f(theta[0], omega[0]), f(theta[1], omega[1])];
            let base = theta;
            let (t, w, delta) = rk4_step_offsets(&theta, &omega, &a0, h, |_, d, w| {
                [f(base[0] + d[0], w[0]), f(base[1] + d[1], w[1])]
            });
            assert_eq!(t, [base[0] + delta[0], base[1] + delta[1]]);
            theta = t;
            omega = w;
        }
        // The same operations in the same order: equal to the last bit.
        assert_eq!([s.q[0], s.q[1]], theta);
        assert_eq!([s.qd[0], s.qd[1]], omega);
    }
}
