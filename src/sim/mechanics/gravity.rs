//! Gravity, Section 6: the arm in a vertical plane (the model; what it does to the ideal
//! motion is the report of `paper::gravity_report`).
//!
//! With the plane vertical (gravity along −y) the arm's potential is
//! U(q) = Σ_i m_i g y_ci(q) and eq. (46) gains the term g(q) = ∂U/∂q. In absolute link
//! angles θ = L q the potential is U = Σ_j γ_j sin θ_j with
//! γ_j = g (m_j l_cj + l_j Σ_{i>j} m_i), so ∂U/∂θ_j = γ_j cos θ_j, and g(q) = Lᵀ ∂U/∂θ.
//!
//! Eq. (47) splits g into g1 = J⁺J g, in the range of Jᵀ, and g2 = (I − J⁺J) g, in the
//! kernel of J (J⁺ = Jᵀ(JJᵀ)⁻¹). g1 = Jᵀ w with w = (J⁺)ᵀ g, a task-space force: a
//! feedforward v can produce it, and the ideal signal of eq. (53) contains it. g2 no
//! task-space signal can produce (Jᵀv is never in the kernel of J); left alone it
//! drives the null-space motion of eq. (55), so the arm's posture sags along the
//! self-motion manifold while the endpoint writes the curve.
//!
//! What the controller adds at the joints is the [`Compensation`]:
//! * `none`: nothing; v learns w along the path, g2 moves the posture.
//! * `null-space` (default): the feedforward torque g2(q), the part no v can supply.
//!   Then the ideal joint motion is exactly that of Section 5 and v_d = v_d⁽⁵⁾ + w(q_d):
//!   learning takes over the rest of gravity.
//! * `full`: the feedforward torque g(q), as the paper's abstract assumes ("provided that
//!   the gravity term is compensated in a feedforward manner"); the experiment is then
//!   Section 5 exactly.
//!
//! Trial 1 starts from the force that holds the endpoint still at q(0),
//! v_0 = (J⁺(q⁰))ᵀ r(q⁰) for what gravity leaves uncompensated, r (zero without gravity
//! and with full compensation), unless `initial_feedforward = "zero"`.

// Index loops here spell out the subscripts of the formulas they implement.
#![allow(clippy::needless_range_loop)]

use nalgebra::{SVector, Vector2};
use serde::{Deserialize, Serialize};

use super::arm::Arm;
use super::linalg::lt_times;
use super::trig::LinkTrig;
use crate::sim::error::{SimError, require_finite};

/// Standard gravity [m/s²].
pub const STANDARD_GRAVITY: f64 = 9.80665;
/// The largest gravitational acceleration accepted [m/s²] (about 5 g).
pub const MAX_GRAVITY: f64 = 50.0;

/// What the controller feeds forward at the joints against gravity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Compensation {
    /// Nothing: v learns the task-space part, g2 moves the posture.
    None,
    /// g2(q) = (I − J⁺J) g(q), the part no task-space signal can produce.
    #[default]
    NullSpace,
    /// All of g(q): Section 5 exactly.
    Full,
}

impl Compensation {
    pub const ALL: [Compensation; 3] = [
        Compensation::None,
        Compensation::NullSpace,
        Compensation::Full,
    ];

    /// The name used in preset files.
    pub fn name(self) -> &'static str {
        match self {
            Compensation::None => "none",
            Compensation::NullSpace => "null-space",
            Compensation::Full => "full",
        }
    }
}

/// The feedforward of the first trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum InitialFeedforward {
    /// The constant force that holds the endpoint still at q(0).
    #[default]
    Hold,
    /// v_0 = 0, as in Section 5.
    Zero,
}

/// The `[gravity]` table of a preset. Absent or with `acceleration = 0`: a horizontal
/// plane, Sections 4–5.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct GravitySettings {
    /// g [m/s²], along −y of the task plane; 0 for a horizontal plane.
    #[serde(default)]
    pub acceleration: f64,
    #[serde(default)]
    pub compensation: Compensation,
    #[serde(default)]
    pub initial_feedforward: InitialFeedforward,
}

impl GravitySettings {
    /// No gravity (the serialised settings then leave the table out).
    pub fn is_off(&self) -> bool {
        *self == GravitySettings::default()
    }
}

/// The validated gravity model of an arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gravity<const N: usize> {
    /// ∂U/∂θ_j = γ_j cos θ_j [N·m].
    gamma: [f64; N],
    pub compensation: Compensation,
    pub initial_feedforward: InitialFeedforward,
}

/// The split of eq. (47) at one posture, in joint space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GravitySplit<const N: usize> {
    /// g(q) = ∂U/∂q [N·m].
    pub g: SVector<f64, N>,
    /// g1 = J⁺J g = Jᵀ w, the part in the range of Jᵀ.
    pub g1: SVector<f64, N>,
    /// g2 = (I − J⁺J) g, the part in the kernel of J.
    pub g2: SVector<f64, N>,
    /// w = (J⁺)ᵀ g [N]: the task-space force whose Jᵀ is g1.
    pub w: Vector2<f64>,
}

impl<const N: usize> Gravity<N> {
    /// The gravity model of `arm`; `None` for a horizontal plane (acceleration 0).
    pub fn new(arm: &Arm<N>, s: &GravitySettings) -> Result<Option<Self>, SimError> {
        let g = require_finite("gravity.acceleration", s.acceleration)?;
        if !(0.0..=MAX_GRAVITY).contains(&g) {
            return Err(SimError::invalid(
                "gravity.acceleration",
                g,
                format!("must be between 0 (horizontal plane) and {MAX_GRAVITY} m/s²"),
            ));
        }
        if g == 0.0 {
            return Ok(None);
        }
        let gamma = std::array::from_fn(|j| {
            let distal: f64 = arm.masses[j + 1..].iter().sum();
            g * (arm.masses[j] * arm.com[j] + arm.lengths[j] * distal)
        });
        Ok(Some(Gravity {
            gamma,
            compensation: s.compensation,
            initial_feedforward: s.initial_feedforward,
        }))
    }

    /// The potential energy U [J], zero with every link horizontal.
    pub fn potential(&self, q: &SVector<f64, N>) -> f64 {
        let t = LinkTrig::new(q);
        (0..N).map(|j| self.gamma[j] * t.sin[j]).sum()
    }

    /// ∂U/∂θ in absolute angles at link trigonometry `t`.
    #[inline(always)]
    fn link_force(&self, t: &LinkTrig<N>) -> [f64; N] {
        std::array::from_fn(|j| self.gamma[j] * t.cos[j])
    }

    /// w = (J⁺)ᵀ g(q) = (JJᵀ)⁻¹ J g from the absolute-angle pieces: J_θ's columns
    /// `jx`, `jy` and ∂U/∂θ. In joint space J = J_θ L and g = Lᵀ ∂U/∂θ, so both are
    /// suffix sums over the links.
    #[inline(always)]
    fn task_force_from(jx: &[f64; N], jy: &[f64; N], g_theta: &[f64; N]) -> Vector2<f64> {
        let (mut ax, mut ay, mut gq) = (0.0, 0.0, 0.0);
        let (mut m00, mut m01, mut m11, mut bx, mut by) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for i in (0..N).rev() {
            ax += jx[i];
            ay += jy[i];
            gq += g_theta[i];
            m00 += ax * ax;
            m01 += ax * ay;
            m11 += ay * ay;
            bx += ax * gq;
            by += ay * gq;
        }
        let r = 1.0 / (m00 * m11 - m01 * m01);
        Vector2::new((m11 * bx - m01 * by) * r, (m00 * by - m01 * bx) * r)
    }

    /// The generalised force, in absolute angles, that gravity leaves after the
    /// compensation: −(g − compensation) seen in θ. For `null-space` that is −J_θᵀ w.
    #[inline(always)]
    pub(crate) fn residual_force(&self, t: &LinkTrig<N>, jx: &[f64; N], jy: &[f64; N]) -> [f64; N] {
        match self.compensation {
            Compensation::None => self.link_force(t).map(|g| -g),
            Compensation::NullSpace => {
                let w = Self::task_force_from(jx, jy, &self.link_force(t));
                std::array::from_fn(|j| -(jx[j] * w.x + jy[j] * w.y))
            }
            // The model's g(q) cancels the arm's exactly.
            Compensation::Full => [0.0; N],
        }
    }

    /// The split of eq. (47) at q.
    pub fn split(&self, arm: &Arm<N>, q: &SVector<f64, N>) -> GravitySplit<N> {
        let t = LinkTrig::new(q);
        let gt = self.link_force(&t);
        let (jx, jy) = theta_jacobian(arm, &t);
        let w = Self::task_force_from(&jx, &jy, &gt);
        let g = lt_times(&gt);
        // Jᵀ w = Lᵀ J_θᵀ w.
        let g1 = lt_times(&std::array::from_fn(|j| jx[j] * w.x + jy[j] * w.y));
        GravitySplit {
            g,
            g1,
            g2: g - g1,
            w,
        }
    }

    /// The joint torque gravity leaves to the controller, g(q) − compensation [N·m].
    pub fn uncompensated(&self, arm: &Arm<N>, q: &SVector<f64, N>) -> SVector<f64, N> {
        let s = self.split(arm, q);
        match self.compensation {
            Compensation::None => s.g,
            Compensation::NullSpace => s.g1,
            Compensation::Full => SVector::zeros(),
        }
    }

    /// (J⁺)ᵀ of the uncompensated torque at q: the part of the ideal signal that stands
    /// for gravity (w with `none` or `null-space`, zero with `full`) [N].
    pub fn task_force_of(&self, arm: &Arm<N>, q: &SVector<f64, N>) -> Vector2<f64> {
        if self.compensation == Compensation::Full {
            return Vector2::zeros();
        }
        let t = LinkTrig::new(q);
        let (jx, jy) = theta_jacobian(arm, &t);
        Self::task_force_from(&jx, &jy, &self.link_force(&t))
    }

    /// The constant feedforward that holds the endpoint still at q: (J⁺)ᵀ of the
    /// uncompensated torque (zero with full compensation or `initial_feedforward = "zero"`).
    pub fn hold_force(&self, arm: &Arm<N>, q: &SVector<f64, N>) -> Vector2<f64> {
        match self.initial_feedforward {
            InitialFeedforward::Zero => Vector2::zeros(),
            InitialFeedforward::Hold => self.task_force_of(arm, q),
        }
    }
}

/// The columns of J_θ = ∂x/∂θ at link trigonometry `t`.
fn theta_jacobian<const N: usize>(arm: &Arm<N>, t: &LinkTrig<N>) -> ([f64; N], [f64; N]) {
    (
        std::array::from_fn(|i| -arm.lengths[i] * t.sin[i]),
        std::array::from_fn(|i| arm.lengths[i] * t.cos[i]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::mechanics::arm::{paper_arm, paper_q0};
    use nalgebra::Vector4;

    fn model(c: Compensation) -> Gravity<4> {
        let s = GravitySettings {
            acceleration: STANDARD_GRAVITY,
            compensation: c,
            initial_feedforward: InitialFeedforward::Hold,
        };
        Gravity::new(&paper_arm(), &s).unwrap().unwrap()
    }

    fn postures() -> Vec<Vector4<f64>> {
        let mut v = vec![paper_q0()];
        for k in 0..20 {
            let f = k as f64;
            v.push(Vector4::new(
                0.3 * f - 2.0,
                0.4 + 0.11 * f,
                (0.7 * f).sin() + 0.5,
                1.9 - 0.13 * f,
            ));
        }
        v
    }

    /// g(q) = ∂U/∂q, with U = Σ m_i g y_ci from the centres of mass.
    #[test]
    fn gravity_torque_is_the_gradient_of_the_potential() {
        let arm = paper_arm();
        let grav = model(Compensation::None);
        for q in postures() {
            let com = arm.com_positions(&q);
            let u: f64 = (0..4)
                .map(|i| arm.masses[i] * STANDARD_GRAVITY * com[i].y)
                .sum();
            assert!((grav.potential(&q) - u).abs() < 1e-12, "U at {q:?}");
            let g = grav.split(&arm, &q).g;
            for i in 0..4 {
                let h = 1e-6;
                let mut qp = q;
                let mut qm = q;
                qp[i] += h;
                qm[i] -= h;
                let fd = (grav.potential(&qp) - grav.potential(&qm)) / (2.0 * h);
                assert!((g[i] - fd).abs() < 1e-7, "∂U/∂q_{i} = {fd}, g = {}", g[i]);
            }
        }
    }

    /// Eq. (47): g1 + g2 = g, g1 = Jᵀ w in the range of Jᵀ, J g2 = 0, g1 ⟂ g2.
    #[test]
    fn split_is_the_orthogonal_range_kernel_decomposition() {
        let arm = paper_arm();
        let grav = model(Compensation::None);
        for q in postures() {
            let s = grav.split(&arm, &q);
            let j = arm.jacobian(&q);
            let scale = s.g.norm();
            assert!((s.g1 + s.g2 - s.g).norm() < 1e-12 * scale);
            assert!((j * s.g2).norm() < 1e-12 * scale, "J g2 = {}", j * s.g2);
            assert!(s.g1.dot(&s.g2).abs() < 1e-12 * scale * scale);
            // w = (JJᵀ)⁻¹ J g, by nalgebra.
            let jjt = j * j.transpose();
            let w = jjt.try_inverse().unwrap() * j * s.g;
            assert!((w - s.w).norm() < 1e-10 * w.norm(), "{w} vs {}", s.w);
        }
    }

    /// In absolute angles the residual force is L⁻ᵀ of the uncompensated joint torque.
    #[test]
    fn residual_force_matches_the_joint_space_split() {
        let arm = paper_arm();
        for c in Compensation::ALL {
            let grav = model(c);
            for q in postures() {
                let t = LinkTrig::new(&q);
                let (jx, jy) = theta_jacobian(&arm, &t);
                let r = grav.residual_force(&t, &jx, &jy);
                // Lᵀ r = −(g − compensation).
                let joint = lt_times(&r);
                let want = -grav.uncompensated(&arm, &q);
                assert!((joint - want).norm() < 1e-12 * (1.0 + want.norm()), "{c:?}");
            }
        }
    }

    #[test]
    fn hold_force_holds_the_endpoint_still() {
        let arm = paper_arm();
        let q = paper_q0();
        let grav = model(Compensation::NullSpace);
        let w = grav.hold_force(&arm, &q);
        // Jᵀ w balances what is left of gravity: g1.
        let j = arm.jacobian(&q);
        assert!((j.transpose() * w - grav.uncompensated(&arm, &q)).norm() < 1e-12);
        assert!(w.norm() > 10.0, "the arm weighs 34 N: w = {w}");
        assert_eq!(
            model(Compensation::Full).hold_force(&arm, &q),
            Vector2::zeros()
        );
    }

    #[test]
    fn bad_accelerations_are_refused() {
        let arm = paper_arm();
        for g in [f64::NAN, -1.0, 51.0, f64::INFINITY] {
            let s = GravitySettings {
                acceleration: g,
                ..GravitySettings::default()
            };
            let e = Gravity::new(&arm, &s).unwrap_err().to_string();
            assert!(e.contains("gravity.acceleration"), "{e}");
        }
        assert_eq!(
            Gravity::new(&arm, &GravitySettings::default()).unwrap(),
            None
        );
    }
}
