//! The spatial 4-DOF writing arm of Sections 7–8 (a **proposed** model: the paper gives no
//! geometry for its Figure 8).
//!
//! Shoulder at the origin, z up, x forward. q1 is the shoulder yaw about z; q2, q3, q4 are
//! the shoulder pitch, elbow and wrist about parallel horizontal axes
//! e_p = (sin q1, −cos q1, 0), as relative angles; the link elevations are θ = L (q2, q3, q4).
//! The pen tip is
//!
//! ```text
//! x(q) = (r cos q1, r sin q1, z),   (r, z) = the tip of a planar 3-link chain in the vertical plane,
//! ```
//!
//! so the pitch part is the planar machinery of [`super::arm`] and [`super::dynamics`]
//! (N = 3, its y axis is our z). With each link axially symmetric (I⊥ about its two
//! transverse axes, I∥ about its own axis) the kinetic energy separates:
//!
//! ```text
//! T = ½ G11(p) q̇1² + ½ ṗᵀ G_p(p) ṗ,   G11 = Σ m_i r_ci² + I⊥_i cos²θ_i + I∥_i sin²θ_i,
//! ```
//!
//! hence G = blockdiag(G11, G_p) and the velocity terms (½Ġ + S) q̇ are
//! h1 = (∇_p G11 · ṗ) q̇1 and h_p = (½Ġ_p + S_p) ṗ − ½ ∇_p G11 q̇1² (the centrifugal pull
//! of the yaw on the pitch joints). Gravity along −z is the vertical-plane gravity of
//! Section 6 acting on the pitch joints: U = Σ γ_j sin θ_j.
//!
//! Every evaluation works on fixed-size nalgebra types; none allocates.

// Index loops here spell out the subscripts of the formulas they implement.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Matrix3, Matrix3x4, Matrix4, SVector, Vector3, Vector4};
use serde::{Deserialize, Serialize};

use super::arm::{Arm, ArmParams};
use super::dynamics::AbsState;
use super::linalg::{congruence_l, lt_times};
use super::trig::LinkTrig;
use crate::sim::error::{SimError, require_finite, require_positive};

/// Joints of the spatial arm.
pub const SPATIAL_DOF: usize = 4;

/// Parameters of the spatial arm (SI units), as read from a preset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialArmParams {
    /// Link lengths l_i of the pitch chain (upper arm, forearm, hand + pen) [m].
    pub lengths: Vec<f64>,
    /// Link masses m_i [kg].
    pub masses: Vec<f64>,
    /// Centre of mass from the proximal joint, l_ci [m].
    pub com: Vec<f64>,
    /// Transverse moments of inertia about the COM, I⊥_i [kg·m²].
    pub inertias: Vec<f64>,
    /// Axial moments of inertia about the link's own axis, I∥_i [kg·m²].
    pub axial_inertias: Vec<f64>,
    /// Joint damping c_i of yaw, shoulder pitch, elbow, wrist [N·m·s]; C0 = ζ0 diag(c).
    pub joint_damping: Vec<f64>,
}

impl SpatialArmParams {
    /// The proposed arm of HANDWRITING.md: the reconstructed Table 1 upper arm and forearm,
    /// hand and pen as one rigid link; I∥ = ½ m ρ² with ρ = (0.04, 0.03, 0.02) m.
    pub fn proposed() -> Self {
        let masses = [1.96, 1.12, 0.42];
        let rho: [f64; 3] = [0.04, 0.03, 0.02];
        SpatialArmParams {
            lengths: vec![0.28, 0.28, 0.185],
            masses: masses.to_vec(),
            com: vec![0.122, 0.120, 0.053],
            inertias: vec![0.0159, 0.0081, 5.1e-4],
            axial_inertias: (0..3).map(|i| 0.5 * masses[i] * rho[i] * rho[i]).collect(),
            joint_damping: vec![0.862, 0.862, 0.569, 0.129],
        }
    }
}

/// A validated spatial arm: yaw joint + the planar pitch chain.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialArm {
    /// The pitch chain (q2, q3, q4) as a planar arm in the vertical plane (r, z).
    pub pitch: Arm<3>,
    /// I∥_i [kg·m²].
    pub axial: [f64; 3],
    /// Joint damping c of all four joints [N·m·s].
    pub joint_damping: [f64; 4],
}

/// Everything of one state (q, q̇) the closed loop needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialEval {
    /// The pen tip x(q) [m].
    pub x: Vector3<f64>,
    /// J(q) = ∂x/∂qᵀ (3 × 4).
    pub jac: Matrix3x4<f64>,
    /// J̇(q, q̇) q̇ [m/s²].
    pub jdot_qdot: Vector3<f64>,
    /// G11(q) [kg·m²].
    pub g11: f64,
    /// The pitch block G_p(q) (3 × 3).
    pub g_pitch: Matrix3<f64>,
    /// (½Ġ + S) q̇ [N·m].
    pub velocity: Vector4<f64>,
    /// cos θ_i of the absolute pitch angles (what the gravity torque needs).
    pub pitch_cos: [f64; 3],
}

impl SpatialEval {
    /// The gravity torque g(q) at this posture for the coefficients γ of
    /// [`SpatialArm::gravity_coefficients`] (as [`SpatialArm::gravity_torque`], without
    /// evaluating the trigonometry again).
    pub fn gravity_torque(&self, gamma: &[f64; 3]) -> Vector4<f64> {
        let g = lt_times::<3>(&std::array::from_fn(|j| gamma[j] * self.pitch_cos[j]));
        Vector4::new(0.0, g[0], g[1], g[2])
    }

    /// The full inertia matrix G = blockdiag(G11, G_p).
    pub fn mass_matrix(&self) -> Matrix4<f64> {
        let mut g = Matrix4::zeros();
        g[(0, 0)] = self.g11;
        g.fixed_view_mut::<3, 3>(1, 1).copy_from(&self.g_pitch);
        g
    }
}

fn pitch_of(q: &Vector4<f64>) -> SVector<f64, 3> {
    SVector::<f64, 3>::new(q[1], q[2], q[3])
}

impl SpatialArm {
    /// Builds the arm, checking every value (field names `arm.*`).
    pub fn new(p: &SpatialArmParams) -> Result<Self, SimError> {
        let damping: [f64; 4] = <[f64; 4]>::try_from(p.joint_damping.as_slice()).map_err(|_| {
            SimError::WrongLength {
                field: "arm.joint_damping".into(),
                got: p.joint_damping.len(),
                expected: 4,
            }
        })?;
        let axial: [f64; 3] = <[f64; 3]>::try_from(p.axial_inertias.as_slice()).map_err(|_| {
            SimError::WrongLength {
                field: "arm.axial_inertias".into(),
                got: p.axial_inertias.len(),
                expected: 3,
            }
        })?;
        for (i, a) in axial.iter().enumerate() {
            require_positive(&format!("arm.axial_inertias[{i}]"), *a)?;
        }
        let d0 = require_finite("arm.joint_damping[0]", damping[0])?;
        if d0 < 0.0 {
            return Err(SimError::invalid(
                "arm.joint_damping[0]",
                d0,
                "must not be negative",
            ));
        }
        let pitch = Arm::<3>::new(&ArmParams {
            lengths: p.lengths.clone(),
            masses: p.masses.clone(),
            com: p.com.clone(),
            inertias: p.inertias.clone(),
            joint_damping: damping[1..].to_vec(),
        })
        .map_err(|e| match e {
            // The pitch chain's damping entries are entries 1..4 of ours.
            SimError::InvalidParameter {
                field,
                value,
                reason,
            } if field.starts_with("arm.joint_damping[") => {
                let i: usize = field["arm.joint_damping[".len()..field.len() - 1]
                    .parse()
                    .unwrap_or(0);
                SimError::InvalidParameter {
                    field: format!("arm.joint_damping[{}]", i + 1),
                    value,
                    reason,
                }
            }
            e => e,
        })?;
        Ok(SpatialArm {
            pitch,
            axial,
            joint_damping: damping,
        })
    }

    /// The parameters this arm was built from.
    pub fn params(&self) -> SpatialArmParams {
        let p = self.pitch.params();
        SpatialArmParams {
            lengths: p.lengths,
            masses: p.masses,
            com: p.com,
            inertias: p.inertias,
            axial_inertias: self.axial.to_vec(),
            joint_damping: self.joint_damping.to_vec(),
        }
    }

    /// The pen tip x(q).
    pub fn tip(&self, q: &Vector4<f64>) -> Vector3<f64> {
        let t = LinkTrig::new(&pitch_of(q));
        let rz = self.pitch.endpoint_from(&t);
        let (s1, c1) = q[0].sin_cos();
        Vector3::new(rz.x * c1, rz.x * s1, rz.y)
    }

    /// The shoulder, elbow, wrist and pen tip (4 points).
    pub fn joint_positions(&self, q: &Vector4<f64>) -> [Vector3<f64>; 4] {
        let pts = self.pitch.joint_positions(&pitch_of(q));
        let (s1, c1) = q[0].sin_cos();
        std::array::from_fn(|i| Vector3::new(pts[i].x * c1, pts[i].x * s1, pts[i].y))
    }

    /// J(q) (3 × 4).
    pub fn jacobian(&self, q: &Vector4<f64>) -> Matrix3x4<f64> {
        self.eval(q, &Vector4::zeros()).jac
    }

    /// Smallest singular value of J(q) [m/rad].
    pub fn jacobian_sigma_min(&self, q: &Vector4<f64>) -> f64 {
        let j = self.jacobian(q);
        (j * j.transpose())
            .symmetric_eigenvalues()
            .min()
            .max(0.0)
            .sqrt()
    }

    /// x, J, J̇q̇, G and (½Ġ + S)q̇ at (q, q̇), in one pass.
    pub fn eval(&self, q: &Vector4<f64>, qd: &Vector4<f64>) -> SpatialEval {
        let p = pitch_of(q);
        let pd = pitch_of(qd);
        let t = LinkTrig::new(&p);
        let arm = &self.pitch;
        let rz = arm.endpoint_from(&t);
        let jp = arm.jacobian_from(&t);
        // J̇_p ṗ = −Σ l_i θ̇_i² (cos θ_i, sin θ_i).
        let mut jdp = [0.0; 2];
        let mut w = 0.0;
        for i in 0..3 {
            w += pd[i];
            jdp[0] -= arm.lengths[i] * w * w * t.cos[i];
            jdp[1] -= arm.lengths[i] * w * w * t.sin[i];
        }
        let (s1, c1) = q[0].sin_cos();
        let r = rz.x;
        let x = Vector3::new(r * c1, r * s1, rz.y);
        let mut jac = Matrix3x4::zeros();
        jac[(0, 0)] = -r * s1;
        jac[(1, 0)] = r * c1;
        let mut r_dot = 0.0;
        for m in 0..3 {
            jac[(0, m + 1)] = c1 * jp[(0, m)];
            jac[(1, m + 1)] = s1 * jp[(0, m)];
            jac[(2, m + 1)] = jp[(1, m)];
            r_dot += jp[(0, m)] * pd[m];
        }
        let w1 = qd[0];
        let jdot_qdot = Vector3::new(
            jdp[0] * c1 - 2.0 * r_dot * s1 * w1 - r * c1 * w1 * w1,
            jdp[0] * s1 + 2.0 * r_dot * c1 * w1 - r * s1 * w1 * w1,
            jdp[1],
        );
        let pitch_cos = t.cos;
        let abs = AbsState::from_trig(t, &pd);
        let g_pitch = congruence_l(&arm.inertia_abs(&abs));
        let hp = lt_times(&arm.velocity_abs(&abs));
        let (g11, dg11) = self.yaw_inertia(&t);
        let dg_dot_pd: f64 = (0..3).map(|m| dg11[m] * pd[m]).sum();
        let velocity = Vector4::new(
            dg_dot_pd * w1,
            hp[0] - 0.5 * dg11[0] * w1 * w1,
            hp[1] - 0.5 * dg11[1] * w1 * w1,
            hp[2] - 0.5 * dg11[2] * w1 * w1,
        );
        SpatialEval {
            x,
            jac,
            jdot_qdot,
            g11,
            g_pitch,
            velocity,
            pitch_cos,
        }
    }

    /// G11 and ∂G11/∂(q2, q3, q4) at link trigonometry `t`.
    fn yaw_inertia(&self, t: &LinkTrig<3>) -> (f64, [f64; 3]) {
        let arm = &self.pitch;
        // r_ci = Σ_{j<i} l_j cos θ_j + l_ci cos θ_i; ∂r_ci/∂θ_j = −l_j sin θ_j (j < i),
        // −l_ci sin θ_i (j = i).
        let mut g11 = 0.0;
        let mut d_theta = [0.0; 3];
        let mut base = 0.0;
        for i in 0..3 {
            let rc = base + arm.com[i] * t.cos[i];
            let (m, ip, ia) = (arm.masses[i], arm.inertias[i], self.axial[i]);
            g11 += m * rc * rc + ip * t.cos[i] * t.cos[i] + ia * t.sin[i] * t.sin[i];
            for j in 0..i {
                d_theta[j] += 2.0 * m * rc * (-arm.lengths[j] * t.sin[j]);
            }
            d_theta[i] +=
                2.0 * m * rc * (-arm.com[i] * t.sin[i]) + 2.0 * (ia - ip) * t.sin[i] * t.cos[i];
            base += arm.lengths[i] * t.cos[i];
        }
        // ∂/∂q_m = Σ_{j ≥ m} ∂/∂θ_j.
        let d = lt_times(&d_theta);
        (g11, [d[0], d[1], d[2]])
    }

    /// The inertia matrix G(q) (4 × 4, symmetric positive definite).
    pub fn mass_matrix(&self, q: &Vector4<f64>) -> Matrix4<f64> {
        self.eval(q, &Vector4::zeros()).mass_matrix()
    }

    /// Kinetic energy ½ q̇ᵀ G q̇ [J].
    pub fn kinetic_energy(&self, q: &Vector4<f64>, qd: &Vector4<f64>) -> f64 {
        0.5 * qd.dot(&(self.mass_matrix(q) * qd))
    }

    /// Joint damping torque C0 q̇, C0 = ζ0 diag(c).
    pub fn damping_torque(&self, zeta0: f64, qd: &Vector4<f64>) -> Vector4<f64> {
        Vector4::from_fn(|i, _| zeta0 * self.joint_damping[i] * qd[i])
    }

    /// γ_j = g (m_j l_cj + l_j Σ_{i>j} m_i): U = Σ γ_j sin θ_j for gravity `g` along −z.
    pub fn gravity_coefficients(&self, g: f64) -> [f64; 3] {
        let arm = &self.pitch;
        std::array::from_fn(|j| {
            let distal: f64 = arm.masses[j + 1..].iter().sum();
            g * (arm.masses[j] * arm.com[j] + arm.lengths[j] * distal)
        })
    }

    /// The potential U(q) = Σ γ_j sin θ_j [J].
    pub fn potential(&self, gamma: &[f64; 3], q: &Vector4<f64>) -> f64 {
        let t = LinkTrig::new(&pitch_of(q));
        (0..3).map(|j| gamma[j] * t.sin[j]).sum()
    }

    /// g(q) = ∂U/∂q = (0, Lᵀ (γ_j cos θ_j)) [N·m].
    pub fn gravity_torque(&self, gamma: &[f64; 3], q: &Vector4<f64>) -> Vector4<f64> {
        let t = LinkTrig::new(&pitch_of(q));
        let g = lt_times::<3>(&std::array::from_fn(|j| gamma[j] * t.cos[j]));
        Vector4::new(0.0, g[0], g[1], g[2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::test_support::random_vectors;

    fn arm() -> SpatialArm {
        SpatialArm::new(&SpatialArmParams::proposed()).unwrap()
    }

    fn fd_jacobian(arm: &SpatialArm, q: &Vector4<f64>) -> Matrix3x4<f64> {
        let h = 1e-6;
        Matrix3x4::from_fn(|r, m| {
            let mut qp = *q;
            let mut qm = *q;
            qp[m] += h;
            qm[m] -= h;
            (arm.tip(&qp)[r] - arm.tip(&qm)[r]) / (2.0 * h)
        })
    }

    #[test]
    fn the_evaluations_gravity_torque_is_the_arms() {
        let arm = arm();
        let gamma = arm.gravity_coefficients(9.81);
        for q in random_vectors(20, 5, 3.0) {
            let ev = arm.eval(&q, &Vector4::zeros());
            let d = ev.gravity_torque(&gamma) - arm.gravity_torque(&gamma, &q);
            assert!(d.norm() < 1e-12, "{d}");
        }
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let arm = arm();
        for q in random_vectors(50, 21, 3.0) {
            let j = arm.jacobian(&q);
            let fd = fd_jacobian(&arm, &q);
            assert!((j - fd).norm() < 1e-8, "{j} vs {fd}");
        }
    }

    #[test]
    fn jdot_qdot_matches_finite_differences() {
        let arm = arm();
        let qs = random_vectors(50, 22, 3.0);
        let qds = random_vectors(50, 23, 3.0);
        for (q, qd) in qs.iter().zip(&qds) {
            let h = 1e-6;
            let jdot = (arm.jacobian(&(q + qd * h)) - arm.jacobian(&(q - qd * h))) / (2.0 * h);
            let want = jdot * qd;
            let got = arm.eval(q, qd).jdot_qdot;
            assert!(
                (want - got).norm() < 1e-7 * (1.0 + want.norm()),
                "{want} vs {got}"
            );
        }
    }

    /// G from the links' velocities in 3-D: Σ m J_cᵀ J_c + J_ωᵀ R I Rᵀ J_ω.
    fn mass_matrix_from_links(arm: &SpatialArm, q: &Vector4<f64>) -> Matrix4<f64> {
        let com = |q: &Vector4<f64>| -> [Vector3<f64>; 3] {
            let p = pitch_of(q);
            let c = arm.pitch.com_positions(&p);
            let (s1, c1) = q[0].sin_cos();
            std::array::from_fn(|i| Vector3::new(c[i].x * c1, c[i].x * s1, c[i].y))
        };
        let h = 1e-6;
        let mut g = Matrix4::zeros();
        let (s1, c1) = q[0].sin_cos();
        let ez = Vector3::z();
        let ep = Vector3::new(s1, -c1, 0.0);
        let mut theta = 0.0;
        for i in 0..3 {
            theta += q[i + 1];
            let jc = Matrix3x4::from_fn(|r, m| {
                let mut qp = *q;
                let mut qm = *q;
                qp[m] += h;
                qm[m] -= h;
                (com(&qp)[i][r] - com(&qm)[i][r]) / (2.0 * h)
            });
            // ω = q̇1 e_z + θ̇_i e_p.
            let mut jw = Matrix3x4::zeros();
            jw.set_column(0, &ez);
            for m in 0..=i {
                jw.set_column(m + 1, &ep);
            }
            let axis = Vector3::new(theta.cos() * c1, theta.cos() * s1, theta.sin());
            let ip = arm.pitch.inertias[i];
            let inertia = Matrix3::identity() * ip + axis * axis.transpose() * (arm.axial[i] - ip);
            g += arm.pitch.masses[i] * jc.transpose() * jc + jw.transpose() * inertia * jw;
        }
        g
    }

    #[test]
    fn mass_matrix_is_spd_block_diagonal_and_matches_the_links() {
        let arm = arm();
        for q in random_vectors(50, 24, 3.0) {
            let g = arm.mass_matrix(&q);
            assert!((g - g.transpose()).norm() < 1e-15);
            assert!(g.symmetric_eigenvalues().min() > 0.0);
            for j in 1..4 {
                assert_eq!(g[(0, j)], 0.0);
                assert_eq!(g[(j, 0)], 0.0);
            }
            let want = mass_matrix_from_links(&arm, &q);
            assert!((g - want).norm() < 1e-8 * want.norm(), "{g} vs {want}");
            // The pitch block is the planar N = 3 matrix.
            let planar = arm.pitch.mass_matrix(&pitch_of(&q));
            assert!((g.fixed_view::<3, 3>(1, 1) - planar).norm() < 1e-15);
        }
    }

    #[test]
    fn velocity_terms_follow_lagrange_and_conserve_energy() {
        // h = Ġ q̇ − ∂T/∂q, and q̇ᵀ(Ġ − 2C)q̇ = q̇ᵀĠq̇ − 2 q̇ᵀh = 0.
        let arm = arm();
        let qs = random_vectors(30, 25, 3.0);
        let qds = random_vectors(30, 26, 2.0);
        for (q, qd) in qs.iter().zip(&qds) {
            let h = 1e-6;
            let gdot =
                (arm.mass_matrix(&(q + qd * h)) - arm.mass_matrix(&(q - qd * h))) / (2.0 * h);
            let dtdq = Vector4::from_fn(|m, _| {
                let mut qp = *q;
                let mut qm = *q;
                qp[m] += h;
                qm[m] -= h;
                (arm.kinetic_energy(&qp, qd) - arm.kinetic_energy(&qm, qd)) / (2.0 * h)
            });
            let want = gdot * qd - dtdq;
            let got = arm.eval(q, qd).velocity;
            assert!(
                (want - got).norm() < 1e-7 * (1.0 + want.norm()),
                "{want} vs {got}"
            );
            let quad = qd.dot(&(gdot * qd)) - 2.0 * qd.dot(&got);
            assert!(
                quad.abs() < 1e-7 * (1.0 + want.norm()),
                "q̇ᵀ(Ġ − 2C)q̇ = {quad}"
            );
        }
    }

    #[test]
    fn gravity_is_the_gradient_of_the_potential_and_the_planar_model() {
        let arm = arm();
        let gamma = arm.gravity_coefficients(9.81);
        let planar = crate::sim::mechanics::gravity::Gravity::<3>::new(
            &arm.pitch,
            &crate::sim::mechanics::gravity::GravitySettings {
                acceleration: 9.81,
                ..Default::default()
            },
        )
        .unwrap()
        .unwrap();
        for q in random_vectors(20, 27, 3.0) {
            let g = arm.gravity_torque(&gamma, &q);
            let fd = Vector4::from_fn(|m, _| {
                let h = 1e-6;
                let mut qp = q;
                let mut qm = q;
                qp[m] += h;
                qm[m] -= h;
                (arm.potential(&gamma, &qp) - arm.potential(&gamma, &qm)) / (2.0 * h)
            });
            assert!((g - fd).norm() < 1e-7, "{g} vs {fd}");
            let gp = planar.split(&arm.pitch, &pitch_of(&q)).g;
            assert!((g.fixed_rows::<3>(1) - gp).norm() < 1e-12);
            // The potential is Σ m g z_c.
            let u: f64 = {
                let c = arm.pitch.com_positions(&pitch_of(&q));
                (0..3).map(|i| arm.pitch.masses[i] * 9.81 * c[i].y).sum()
            };
            assert!((u - arm.potential(&gamma, &q)).abs() < 1e-12);
        }
    }

    #[test]
    fn kernel_of_j_is_one_dimensional_away_from_singularities() {
        let arm = arm();
        let q = Vector4::new(-4.76, -80.10, 72.13, -39.04).map(f64::to_radians);
        let s = arm.jacobian_sigma_min(&q);
        assert!(s > 0.1, "σ_min = {s}");
        let j = arm.jacobian(&q);
        let svd = j.transpose().svd(false, false);
        assert!(svd.singular_values.min() > 0.1);
    }

    #[test]
    fn bad_parameters_are_refused_with_the_field() {
        let mut p = SpatialArmParams::proposed();
        p.joint_damping[2] = -1.0;
        let e = SpatialArm::new(&p).unwrap_err().to_string();
        assert!(e.contains("arm.joint_damping[2]"), "{e}");
        let mut p = SpatialArmParams::proposed();
        p.axial_inertias = vec![1.0];
        assert!(
            SpatialArm::new(&p)
                .unwrap_err()
                .to_string()
                .contains("arm.axial_inertias")
        );
        let mut p = SpatialArmParams::proposed();
        p.lengths[1] = 0.0;
        assert!(
            SpatialArm::new(&p)
                .unwrap_err()
                .to_string()
                .contains("arm.lengths[1]")
        );
    }
}
