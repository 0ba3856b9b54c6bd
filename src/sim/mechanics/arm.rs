//! The n-link planar serial arm: parameters, validation and kinematics.
//!
//! Joint angles `q` are *relative* (q_i is link i measured from link i−1, q_1 from
//! the x axis), as in Table 2 of the paper. The absolute angle of link i is
//! θ_i = q_1 + … + q_i, i.e. θ = L q with L the lower-triangular matrix of ones.
//! Their sines and cosines are a [`LinkTrig`] ([`super::trig`]); x(q) = Σ l_i (cos θ_i,
//! sin θ_i) and the Jacobian J(q) = ∂x/∂qᵀ follow from it.

// Index loops here spell out the subscripts of the formulas they implement.
#![allow(clippy::needless_range_loop)]

use nalgebra::{SMatrix, SVector, Vector2};
use serde::{Deserialize, Serialize};

use super::trig::LinkTrig;
use crate::sim::error::{SimError, power_of_ten, require_finite, require_positive};

/// Physical parameters of an n-link planar arm, as read from a preset (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmParams {
    /// Link lengths l_i [m].
    pub lengths: Vec<f64>,
    /// Link masses m_i [kg].
    pub masses: Vec<f64>,
    /// Distance of each link's centre of mass from its proximal joint, l_ci [m].
    pub com: Vec<f64>,
    /// Moment of inertia of each link about its centre of mass, I_i [kg·m²].
    pub inertias: Vec<f64>,
    /// Joint damping coefficients c_i [N·m·s]; the damping matrix is C0 = ζ0·diag(c), eq. (14).
    pub joint_damping: Vec<f64>,
}

/// A validated n-link planar arm with the constants of its inertia matrix precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct Arm<const N: usize> {
    pub lengths: [f64; N],
    pub masses: [f64; N],
    pub com: [f64; N],
    pub inertias: [f64; N],
    pub joint_damping: [f64; N],
    /// In absolute angles the inertia matrix is H_jk(θ) = a_jk cos(θ_j − θ_k).
    pub(crate) a: [[f64; N]; N],
}

/// The arm of the paper: shoulder, elbow, wrist and index-finger MP joint.
pub type Arm4 = Arm<4>;

fn fixed<const N: usize>(field: &str, values: &[f64]) -> Result<[f64; N], SimError> {
    <[f64; N]>::try_from(values).map_err(|_| SimError::WrongLength {
        field: field.to_string(),
        got: values.len(),
        expected: N,
    })
}

/// Largest link length accepted [m].
pub const MAX_LENGTH: f64 = 100.0;
/// Largest link mass accepted [kg].
pub const MAX_MASS: f64 = 1e6;
/// Largest link inertia accepted [kg·m²].
pub const MAX_INERTIA: f64 = 1e6;
/// Largest joint damping accepted [N·m·s].
pub const MAX_DAMPING: f64 = 1e6;

impl<const N: usize> Arm<N> {
    /// Builds an arm from parameters, checking every value (finite; lengths, masses and
    /// inertias > 0; the centre of mass inside its link; damping ≥ 0).
    pub fn new(p: &ArmParams) -> Result<Self, SimError> {
        let lengths: [f64; N] = fixed("arm.lengths", &p.lengths)?;
        let masses: [f64; N] = fixed("arm.masses", &p.masses)?;
        let com: [f64; N] = fixed("arm.com", &p.com)?;
        let inertias: [f64; N] = fixed("arm.inertias", &p.inertias)?;
        let joint_damping: [f64; N] = fixed("arm.joint_damping", &p.joint_damping)?;
        for i in 0..N {
            require_positive(&format!("arm.lengths[{i}]"), lengths[i])?;
            require_positive(&format!("arm.masses[{i}]"), masses[i])?;
            require_positive(&format!("arm.inertias[{i}]"), inertias[i])?;
            // Far beyond any arm, and where the inertia matrix would overflow.
            for (field, v, max) in [
                ("lengths", lengths[i], MAX_LENGTH),
                ("masses", masses[i], MAX_MASS),
                ("inertias", inertias[i], MAX_INERTIA),
                ("joint_damping", joint_damping[i], MAX_DAMPING),
            ] {
                if v > max {
                    return Err(SimError::invalid(
                        format!("arm.{field}[{i}]"),
                        v,
                        format!(
                            "is beyond any arm (lengths ≤ {MAX_LENGTH} m, masses ≤ {} kg, \
                             inertias ≤ {} kg·m², dampings ≤ {} N·m·s)",
                            power_of_ten(MAX_MASS),
                            power_of_ten(MAX_INERTIA),
                            power_of_ten(MAX_DAMPING)
                        ),
                    ));
                }
            }
            let c = require_finite(&format!("arm.com[{i}]"), com[i])?;
            if !(0.0..=lengths[i]).contains(&c) {
                return Err(SimError::invalid(
                    format!("arm.com[{i}]"),
                    c,
                    "the centre of mass must lie on its link (0 ≤ l_c ≤ l)",
                ));
            }
            let d = require_finite(&format!("arm.joint_damping[{i}]"), joint_damping[i])?;
            if d < 0.0 {
                return Err(SimError::invalid(
                    format!("arm.joint_damping[{i}]"),
                    d,
                    "must not be negative",
                ));
            }
        }
        Ok(Self::from_arrays(
            lengths,
            masses,
            com,
            inertias,
            joint_damping,
        ))
    }

    fn from_arrays(
        lengths: [f64; N],
        masses: [f64; N],
        com: [f64; N],
        inertias: [f64; N],
        joint_damping: [f64; N],
    ) -> Self {
        // Kinetic energy T = ½ Σ_i m_i |ṗ_ci|² + I_i θ̇_i², with
        // ṗ_ci = Σ_{j<i} l_j θ̇_j e⊥(θ_j) + l_ci θ̇_i e⊥(θ_i), gives
        // a_jj = I_j + m_j l_cj² + l_j² Σ_{i>j} m_i and, for j < k,
        // a_jk = l_j (m_k l_ck + l_k Σ_{i>k} m_i).
        let mut a = [[0.0; N]; N];
        for j in 0..N {
            let outer_j: f64 = masses[j + 1..].iter().sum();
            a[j][j] = inertias[j] + masses[j] * com[j] * com[j] + lengths[j] * lengths[j] * outer_j;
            for k in j + 1..N {
                let outer_k: f64 = masses[k + 1..].iter().sum();
                let v = lengths[j] * (masses[k] * com[k] + lengths[k] * outer_k);
                a[j][k] = v;
                a[k][j] = v;
            }
        }
        Arm {
            lengths,
            masses,
            com,
            inertias,
            joint_damping,
            a,
        }
    }

    /// The parameters this arm was built from.
    pub fn params(&self) -> ArmParams {
        ArmParams {
            lengths: self.lengths.to_vec(),
            masses: self.masses.to_vec(),
            com: self.com.to_vec(),
            inertias: self.inertias.to_vec(),
            joint_damping: self.joint_damping.to_vec(),
        }
    }

    /// Total reach Σ l_i [m].
    pub fn reach(&self) -> f64 {
        self.lengths.iter().sum()
    }

    /// Position of the base, of every joint and of the endpoint (N + 1 points, base first).
    pub fn joint_positions(&self, q: &SVector<f64, N>) -> Vec<Vector2<f64>> {
        let trig = LinkTrig::new(q);
        let mut out = Vec::with_capacity(N + 1);
        let mut p = Vector2::zeros();
        out.push(p);
        for i in 0..N {
            p += self.lengths[i] * Vector2::new(trig.cos[i], trig.sin[i]);
            out.push(p);
        }
        out
    }

    /// Endpoint position x(q) = Σ l_i (cos θ_i, sin θ_i).
    #[inline]
    pub fn endpoint(&self, q: &SVector<f64, N>) -> Vector2<f64> {
        self.endpoint_from(&LinkTrig::new(q))
    }

    #[inline]
    pub(crate) fn endpoint_from(&self, t: &LinkTrig<N>) -> Vector2<f64> {
        let mut x = Vector2::zeros();
        for i in 0..N {
            x.x += self.lengths[i] * t.cos[i];
            x.y += self.lengths[i] * t.sin[i];
        }
        x
    }

    /// Positions of the links' centres of mass.
    pub fn com_positions(&self, q: &SVector<f64, N>) -> [Vector2<f64>; N] {
        let trig = LinkTrig::new(q);
        let mut out = [Vector2::zeros(); N];
        let mut p = Vector2::zeros();
        for i in 0..N {
            let e = Vector2::new(trig.cos[i], trig.sin[i]);
            out[i] = p + self.com[i] * e;
            p += self.lengths[i] * e;
        }
        out
    }

    /// Jacobian J(q) = ∂x/∂qᵀ (2 × N) in relative joint angles.
    pub fn jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, 2, N> {
        self.jacobian_from(&LinkTrig::new(q))
    }

    pub(crate) fn jacobian_from(&self, t: &LinkTrig<N>) -> SMatrix<f64, 2, N> {
        // Column m: Σ_{i ≥ m} l_i (−sin θ_i, cos θ_i).
        let mut j = SMatrix::<f64, 2, N>::zeros();
        let (mut sx, mut sy) = (0.0, 0.0);
        for m in (0..N).rev() {
            sx -= self.lengths[m] * t.sin[m];
            sy += self.lengths[m] * t.cos[m];
            j[(0, m)] = sx;
            j[(1, m)] = sy;
        }
        j
    }

    /// The velocity-product term of the endpoint acceleration, J̇(q, q̇) q̇ = −Σ l_i θ̇_i² (cos θ_i, sin θ_i).
    pub fn jacobian_dot_qdot(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Vector2<f64> {
        let t = LinkTrig::new(q);
        let mut out = Vector2::zeros();
        let mut w = 0.0;
        for i in 0..N {
            w += qd[i];
            out.x -= self.lengths[i] * w * w * t.cos[i];
            out.y -= self.lengths[i] * w * w * t.sin[i];
        }
        out
    }

    /// Smallest singular value of J(q) [m/rad], from the eigenvalues of the 2 × 2 matrix J Jᵀ.
    pub fn jacobian_sigma_min(&self, q: &SVector<f64, N>) -> f64 {
        sigma_min_2xn(&self.jacobian(q))
    }

    pub(crate) fn jacobian_sigma_min_from(&self, t: &LinkTrig<N>) -> f64 {
        sigma_min_2xn(&self.jacobian_from(t))
    }

    /// σ_min(J) ≥ limit, decided without square roots: λ_min(JJᵀ) ≥ limit² ⇔
    /// det ≥ limit² (tr − limit²) and tr ≥ 2 limit².
    #[inline(always)]
    pub(crate) fn sigma_min_at_least(&self, t: &LinkTrig<N>, limit: f64) -> bool {
        let (mut sx, mut sy) = (0.0, 0.0);
        let (mut a, mut b, mut d) = (0.0, 0.0, 0.0);
        for m in (0..N).rev() {
            sx -= self.lengths[m] * t.sin[m];
            sy += self.lengths[m] * t.cos[m];
            a += sx * sx;
            b += sx * sy;
            d += sy * sy;
        }
        let l2 = limit * limit;
        let tr = a + d;
        a * d - b * b >= l2 * (tr - l2) && tr >= 2.0 * l2
    }
}

/// Smallest singular value of a 2 × N matrix.
pub fn sigma_min_2xn<const N: usize>(j: &SMatrix<f64, 2, N>) -> f64 {
    let r0 = j.row(0);
    let r1 = j.row(1);
    let a = r0.dot(&r0);
    let b = r0.dot(&r1);
    let d = r1.dot(&r1);
    let mean = 0.5 * (a + d);
    let det = a * d - b * b;
    let disc = (mean * mean - det).max(0.0).sqrt();
    // λ_min = det / λ_max is accurate even when λ_min ≪ λ_max.
    let lmax = mean + disc;
    if lmax <= 0.0 {
        0.0
    } else {
        (det / lmax).max(0.0).sqrt()
    }
}

/// The reconstructed Table 1 arm of `docs/parameters.md`: the `[arm]` of the planar presets,
/// for the unit tests (what runs reads its arm from a preset).
pub fn paper_arm_params() -> ArmParams {
    ArmParams {
        lengths: vec![0.28, 0.28, 0.095, 0.09],
        masses: vec![1.96, 1.12, 0.395, 0.025],
        com: vec![0.122, 0.120, 0.048, 0.041],
        inertias: vec![0.0159, 0.0081, 3.1e-4, 1.7e-5],
        joint_damping: vec![0.862, 0.569, 0.129, 0.0356],
    }
}

/// The reconstructed Table 1 arm.
#[cfg(test)]
pub(crate) fn paper_arm() -> Arm<4> {
    Arm::new(&paper_arm_params()).expect("the paper arm is valid")
}

/// q(0) of Table 2 [rad].
#[cfg(test)]
pub(crate) fn paper_q0() -> nalgebra::SVector<f64, 4> {
    nalgebra::SVector::<f64, 4>::new(21.02, 75.47, 44.20, 64.87).map(f64::to_radians)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::test_support::random_postures as postures;
    use nalgebra::Vector4;

    fn arm() -> Arm4 {
        Arm4::new(&paper_arm_params()).unwrap()
    }

    #[test]
    fn paper_posture_puts_endpoint_on_alpha_start() {
        let q0 = Vector4::new(21.02f64, 75.47, 44.20, 64.87).map(f64::to_radians);
        let x = arm().endpoint(&q0);
        let err = (x - Vector2::new(0.075, 0.400)).norm();
        assert!(err < 0.05e-3, "x(q0) = {x:?}, {err} m from x_d(0)");
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let arm = arm();
        for q in postures(50, 7) {
            let j = arm.jacobian(&q);
            let h = 1e-6;
            for m in 0..4 {
                let mut qp = q;
                let mut qm = q;
                qp[m] += h;
                qm[m] -= h;
                let fd = (arm.endpoint(&qp) - arm.endpoint(&qm)) / (2.0 * h);
                assert!(
                    (fd - j.column(m)).norm() < 1e-8,
                    "column {m}: {fd:?} vs {:?}",
                    j.column(m)
                );
            }
        }
    }

    #[test]
    fn jacobian_dot_matches_finite_differences_of_j() {
        let arm = arm();
        let qs = postures(20, 11);
        let qds = postures(20, 13);
        for (q, qd) in qs.iter().zip(&qds) {
            let h = 1e-6;
            let jd = (arm.jacobian(&(q + qd * h)) - arm.jacobian(&(q - qd * h))) / (2.0 * h);
            let want = jd * qd;
            let got = arm.jacobian_dot_qdot(q, qd);
            assert!(
                (want - got).norm() < 1e-6 * (1.0 + want.norm()),
                "{want:?} vs {got:?}"
            );
        }
    }

    #[test]
    fn endpoint_is_last_joint_position() {
        let arm = arm();
        for q in postures(10, 3) {
            let p = arm.joint_positions(&q);
            assert_eq!(p.len(), 5);
            assert!((p[4] - arm.endpoint(&q)).norm() < 1e-15);
            for i in 0..4 {
                assert!(((p[i + 1] - p[i]).norm() - arm.lengths[i]).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn sigma_min_threshold_agrees_with_sigma_min() {
        let arm = arm();
        let mut qs = postures(300, 31);
        qs.push(Vector4::zeros());
        qs.push(Vector4::new(0.0, 1e-4, 0.0, 0.0));
        for q in qs {
            let s = arm.jacobian_sigma_min(&q);
            for limit in [1e-3, 0.01, 0.05, 0.1] {
                if (s - limit).abs() > 1e-9 {
                    assert_eq!(
                        arm.sigma_min_at_least(&LinkTrig::new(&q), limit),
                        s >= limit,
                        "{s} vs {limit}"
                    );
                }
            }
        }
    }

    #[test]
    fn sigma_min_vanishes_when_stretched() {
        let arm = arm();
        assert!(arm.jacobian_sigma_min(&Vector4::zeros()) < 1e-12);
        let q0 = Vector4::new(21.02f64, 75.47, 44.20, 64.87).map(f64::to_radians);
        assert!(arm.jacobian_sigma_min(&q0) > 0.01);
    }

    #[test]
    fn bad_parameters_name_the_field() {
        let mut p = paper_arm_params();
        p.masses[2] = -1.0;
        let e = Arm4::new(&p).unwrap_err().to_string();
        assert!(e.contains("arm.masses[2]") && e.contains("-1"), "{e}");
        let mut p = paper_arm_params();
        p.lengths[0] = f64::NAN;
        let e = Arm4::new(&p).unwrap_err().to_string();
        assert!(e.contains("arm.lengths[0]") && e.contains("NaN"), "{e}");
        let mut p = paper_arm_params();
        p.inertias.pop();
        let e = Arm4::new(&p).unwrap_err().to_string();
        assert!(e.contains("arm.inertias") && e.contains("3 entries"), "{e}");
        let mut p = paper_arm_params();
        p.com[1] = 0.5;
        assert!(
            Arm4::new(&p)
                .unwrap_err()
                .to_string()
                .contains("arm.com[1]")
        );
        let mut p = paper_arm_params();
        p.joint_damping[3] = f64::INFINITY;
        assert!(
            Arm4::new(&p)
                .unwrap_err()
                .to_string()
                .contains("arm.joint_damping[3]")
        );
    }
}
