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
use super::fused::{Madd, Plain};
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
    /// The proposed arm of docs/handwriting.md: the reconstructed Table 1 upper arm and forearm,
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
    /// K of the yaw inertia G11 = cᵀ K c + Σ I∥_i sin²θ_i (see [`yaw_quadratic_form`]).
    yaw_k: [[f64; 3]; 3],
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

/// The angles whose trigonometry the arm needs: the yaw q1 and the absolute pitch
/// angles θ = L (q2, q3, q4), a = A q. The map is linear, so it also gives ȧ = A q̇.
#[inline(always)]
pub fn spatial_angles(q: &Vector4<f64>) -> [f64; 4] {
    [q[0], q[1], q[1] + q[2], q[1] + q[2] + q[3]]
}

/// The arm at one posture in the angles a = (q1, θ1, θ2, θ3) of [`spatial_angles`], where
/// the dynamics take the planar form of absolute angles: G_a = blockdiag(G11, H(θ)) with
/// H_jk = a_jk cos(θ_j − θ_k) (no congruence), each pitch column of J_a is its own link's,
/// and gravity is γ_j cos θ_j. With A = blockdiag(1, L) (a = A q): J_a = J A⁻¹,
/// G_a = A⁻ᵀ G A⁻¹, and a torque u acts as A⁻ᵀ u. Plain arrays, so that an RK4 stage
/// compiles to straight-line code.
#[derive(Debug, Clone, Copy)]
pub struct AbsPosture {
    /// The pen tip x [m].
    pub x: Vector3<f64>,
    /// The columns of J_a.
    pub jac: [Vector3<f64>; 4],
    /// sin q1, cos q1 and the reach r = Σ l_i cos θ_i.
    pub yaw: (f64, f64),
    pub reach: f64,
    /// −l_i sin θ_i and l_i cos θ_i (the planar Jacobian of the vertical plane).
    pub jr: [f64; 3],
    pub jz: [f64; 3],
    /// G11 and ∂G11/∂θ_j.
    pub g11: f64,
    pub dg11: [f64; 3],
    /// H(θ) (symmetric): entries 00, 10, 20, 11, 21, 22.
    pub h: [f64; 6],
    /// b_jk = a_jk sin(θ_j − θ_k) for j < k (the velocity terms).
    pub b: [f64; 3],
    /// cos θ_j.
    pub cos: [f64; 3],
}

/// What the velocity ȧ adds to an [`AbsPosture`].
#[derive(Debug, Clone, Copy)]
pub struct AbsMotion {
    /// ẋ = J_a ȧ [m/s].
    pub x_dot: Vector3<f64>,
    /// J̇_a ȧ [m/s²].
    pub jdot_w: Vector3<f64>,
    /// The velocity terms A⁻ᵀ(½Ġ + S)q̇ [N·m].
    pub velocity: [f64; 4],
}

impl SpatialArm {
    /// [`AbsPosture`] at the trigonometry of a.
    #[inline(always)]
    pub fn abs_posture(&self, t: &LinkTrig<4>) -> AbsPosture {
        self.abs_posture_with::<Plain>(t)
    }

    /// [`SpatialArm::abs_posture`] in the rounding `A`.
    #[inline(always)]
    pub(crate) fn abs_posture_with<A: Madd>(&self, t: &LinkTrig<4>) -> AbsPosture {
        let arm = &self.pitch;
        let (s1, c1) = (t.sin[0], t.cos[0]);
        let sin = [t.sin[1], t.sin[2], t.sin[3]];
        let cos = [t.cos[1], t.cos[2], t.cos[3]];
        let jr: [f64; 3] = std::array::from_fn(|i| -arm.lengths[i] * sin[i]);
        let jz: [f64; 3] = std::array::from_fn(|i| arm.lengths[i] * cos[i]);
        let reach = A::dot3(&arm.lengths, &cos);
        let z = -(jr[0] + jr[1] + jr[2]);
        let jac = [
            Vector3::new(-reach * s1, reach * c1, 0.0),
            Vector3::new(c1 * jr[0], s1 * jr[0], jz[0]),
            Vector3::new(c1 * jr[1], s1 * jr[1], jz[1]),
            Vector3::new(c1 * jr[2], s1 * jr[2], jz[2]),
        ];
        let a = &arm.a;
        let pair = |j: usize, k: usize| {
            (
                A::madd(sin[j], sin[k], cos[j] * cos[k]),
                A::madd(sin[j], cos[k], -(cos[j] * sin[k])),
            )
        };
        let ((c01, s01), (c02, s02), (c12, s12)) = (pair(0, 1), pair(0, 2), pair(1, 2));
        let (h01, h02, h12) = (a[0][1] * c01, a[0][2] * c02, a[1][2] * c12);
        let h = [a[0][0], h01, h02, a[1][1], h12, a[2][2]];
        let b = [a[0][1] * s01, a[0][2] * s02, a[1][2] * s12];
        let (g11, dg11) = self.yaw_inertia_abs::<A>(&sin, &cos);
        AbsPosture {
            x: Vector3::new(reach * c1, reach * s1, z),
            jac,
            yaw: (s1, c1),
            reach,
            jr,
            jz,
            g11,
            dg11,
            h,
            b,
            cos,
        }
    }

    /// [`AbsMotion`] at posture `p` and velocity ȧ = `w`.
    #[inline(always)]
    pub fn abs_motion(&self, p: &AbsPosture, w: &[f64; 4]) -> AbsMotion {
        Self::abs_motion_with::<Plain>(p, w)
    }

    /// [`SpatialArm::abs_motion`] in the rounding `A`.
    #[inline(always)]
    pub(crate) fn abs_motion_with<A: Madd>(p: &AbsPosture, w: &[f64; 4]) -> AbsMotion {
        let (s1, c1) = p.yaw;
        let w1 = w[0];
        let th = [w[1], w[2], w[3]];
        let r_dot = A::dot3(&p.jr, &th);
        let z_dot = A::dot3(&p.jz, &th);
        let r = p.reach;
        let x_dot = Vector3::new(
            A::madd(c1, r_dot, -(r * s1 * w1)),
            A::madd(s1, r_dot, r * c1 * w1),
            z_dot,
        );
        // J̇_p ṗ = −Σ l_i θ̇_i² (cos θ_i, sin θ_i) = Σ θ̇_i² (−jz_i, jr_i).
        let th2 = [th[0] * th[0], th[1] * th[1], th[2] * th[2]];
        let jdr = -A::dot3(&p.jz, &th2);
        let jdz = A::dot3(&p.jr, &th2);
        let jdot_w = Vector3::new(
            A::madd(
                -(r * c1 * w1),
                w1,
                A::madd(-(2.0 * r_dot * s1), w1, jdr * c1),
            ),
            A::madd(-(r * s1 * w1), w1, A::madd(2.0 * r_dot * c1, w1, jdr * s1)),
            jdz,
        );
        // Pitch: h_j = Σ_k a_jk sin(θ_j − θ_k) θ̇_k² − ½ ∂G11/∂θ_j q̇1²; yaw: (∇G11 · θ̇) q̇1.
        let [b01, b02, b12] = p.b;
        let half_w1 = 0.5 * w1 * w1;
        let velocity = [
            A::dot3(&p.dg11, &th) * w1,
            A::madd(-p.dg11[0], half_w1, A::madd(b02, th2[2], b01 * th2[1])),
            A::madd(-p.dg11[1], half_w1, A::madd(-b01, th2[0], b12 * th2[2])),
            A::madd(-p.dg11[2], half_w1, A::madd(-b12, th2[1], -b02 * th2[0])),
        ];
        AbsMotion {
            x_dot,
            jdot_w,
            velocity,
        }
    }

    /// The gravity torque A⁻ᵀ g = (0, γ_j cos θ_j) at cos θ = `cos` ([`AbsPosture::cos`]).
    #[inline(always)]
    pub fn abs_gravity(gamma: &[f64; 3], cos: &[f64; 3]) -> [f64; 4] {
        [0.0, gamma[0] * cos[0], gamma[1] * cos[1], gamma[2] * cos[2]]
    }

    /// The diagonal of C0 = ζ0 diag(c).
    pub fn damping_coefficients(&self, zeta0: f64) -> [f64; 4] {
        self.joint_damping.map(|c| zeta0 * c)
    }

    /// The joint damping A⁻ᵀ C0 q̇ at ȧ = `w`, for `c0` the diagonal of C0
    /// ([`SpatialArm::damping_coefficients`]).
    #[inline(always)]
    pub fn abs_damping(c0: &[f64; 4], w: &[f64; 4]) -> [f64; 4] {
        let qd = abs_to_relative(w);
        relative_to_abs_torque(&std::array::from_fn(|i| c0[i] * qd[i]))
    }

    /// G11 and ∂G11/∂θ_j (absolute angles) from sin θ, cos θ: with c = cos θ,
    /// G11 = cᵀ K c + Σ I∥_i sin²θ_i ([`SpatialArm::yaw_k`]), so
    /// ∂G11/∂θ_j = 2 sin θ_j (I∥_j cos θ_j − (K c)_j).
    #[inline(always)]
    fn yaw_inertia_abs<A: Madd>(&self, sin: &[f64; 3], cos: &[f64; 3]) -> (f64, [f64; 3]) {
        let k = &self.yaw_k;
        let kc: [f64; 3] = std::array::from_fn(|j| A::dot3(&k[j], cos));
        let ia = &self.axial;
        let axial = A::madd(
            ia[2] * sin[2],
            sin[2],
            A::madd(ia[1] * sin[1], sin[1], ia[0] * sin[0] * sin[0]),
        );
        let g11 = A::dot3(cos, &kc) + axial;
        let d = std::array::from_fn(|j| 2.0 * sin[j] * A::madd(ia[j], cos[j], -kc[j]));
        (g11, d)
    }
}

/// K of G11 = cᵀ K c + Σ I∥_i sin²θ_i (c = cos θ): the link centres' radii are
/// r_ci = Σ_j e_ij cos θ_j with e_ij = l_j (j < i), l_ci (j = i), so
/// K = Σ_i m_i e_i e_iᵀ + diag(I⊥).
fn yaw_quadratic_form(arm: &Arm<3>) -> [[f64; 3]; 3] {
    let e = |i: usize, j: usize| match j.cmp(&i) {
        std::cmp::Ordering::Less => arm.lengths[j],
        std::cmp::Ordering::Equal => arm.com[i],
        std::cmp::Ordering::Greater => 0.0,
    };
    std::array::from_fn(|j| {
        std::array::from_fn(|k| {
            let links: f64 = (0..3).map(|i| arm.masses[i] * e(i, j) * e(i, k)).sum();
            links + if j == k { arm.inertias[j] } else { 0.0 }
        })
    })
}

/// q̇ = A⁻¹ ȧ (also q from a).
#[inline(always)]
pub fn abs_to_relative(w: &[f64; 4]) -> [f64; 4] {
    [w[0], w[1], w[2] - w[1], w[3] - w[2]]
}

/// A⁻ᵀ u: a joint torque in the angles a.
#[inline(always)]
pub fn relative_to_abs_torque(u: &[f64; 4]) -> [f64; 4] {
    [u[0], u[1] - u[2], u[2] - u[3], u[3]]
}

/// Aᵀ τ: a torque in the angles a back to the joints.
#[inline(always)]
pub fn abs_to_relative_torque(tau: &[f64; 4]) -> [f64; 4] {
    [tau[0], tau[1] + tau[2] + tau[3], tau[2] + tau[3], tau[3]]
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
            yaw_k: yaw_quadratic_form(&pitch),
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
        let pd = pitch_of(qd);
        let t = LinkTrig::new(&pitch_of(q));
        let (s1, c1) = q[0].sin_cos();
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
    #[inline(always)]
    fn yaw_inertia(&self, t: &LinkTrig<3>) -> (f64, [f64; 3]) {
        let (g11, d_theta) = self.yaw_inertia_abs::<Plain>(&t.sin, &t.cos);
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

    /// A = blockdiag(1, L) of a = A q.
    fn a_matrix() -> Matrix4<f64> {
        Matrix4::new(
            1.0, 0.0, 0.0, 0.0, //
            0.0, 1.0, 0.0, 0.0, //
            0.0, 1.0, 1.0, 0.0, //
            0.0, 1.0, 1.0, 1.0,
        )
    }

    #[test]
    fn the_arm_in_absolute_angles_is_the_joint_angle_arm_after_the_change_of_coordinates() {
        // J = J_a A, G = Aᵀ G_a A, (½Ġ + S)q̇ = Aᵀ h_a, g = Aᵀ g_a, C0 q̇ = Aᵀ (damping)_a,
        // the same x and J̇q̇.
        let arm = arm();
        let a = a_matrix();
        let gamma = arm.gravity_coefficients(9.81);
        let qs = random_vectors(30, 31, 3.0);
        let qds = random_vectors(30, 32, 2.0);
        for (q, qd) in qs.iter().zip(&qds) {
            let ev = arm.eval(q, qd);
            let p = arm.abs_posture(&LinkTrig::from_angles(&spatial_angles(q)));
            let w = spatial_angles(qd);
            assert!((Vector4::from(w) - a * qd).norm() < 1e-14);
            let m = arm.abs_motion(&p, &w);
            assert!((p.x - ev.x).norm() < 1e-15);
            let ja = Matrix3x4::from_columns(&p.jac);
            assert!((ja * a - ev.jac).norm() < 1e-14, "{} vs {}", ja * a, ev.jac);
            let mut ga = Matrix4::zeros();
            ga[(0, 0)] = p.g11;
            let [h00, h10, h20, h11, h21, h22] = p.h;
            ga.fixed_view_mut::<3, 3>(1, 1)
                .copy_from(&Matrix3::new(h00, h10, h20, h10, h11, h21, h20, h21, h22));
            let g = a.transpose() * ga * a;
            assert!(
                (g - ev.mass_matrix()).norm() < 1e-14,
                "{g} vs {}",
                ev.mass_matrix()
            );
            assert!((m.x_dot - ev.jac * qd).norm() < 1e-14);
            assert!((m.jdot_w - ev.jdot_qdot).norm() < 1e-13);
            let h = a.transpose() * Vector4::from(m.velocity);
            assert!((h - ev.velocity).norm() < 1e-13, "{h} vs {}", ev.velocity);
            let gr = a.transpose() * Vector4::from(SpatialArm::abs_gravity(&gamma, &p.cos));
            assert!((gr - ev.gravity_torque(&gamma)).norm() < 1e-13);
            let c0 = arm.damping_coefficients(0.7);
            let d = a.transpose() * Vector4::from(SpatialArm::abs_damping(&c0, &w));
            assert!((d - arm.damping_torque(0.7, qd)).norm() < 1e-14);
            // And the three maps between the coordinates.
            let u = Vector4::new(0.3, -1.2, 0.7, 2.0);
            let ua = Vector4::from(relative_to_abs_torque(&u.into()));
            assert!((a.transpose() * ua - u).norm() < 1e-15);
            let back: [f64; 4] = (a.transpose() * ua).into();
            assert!(
                (Vector4::from(abs_to_relative_torque(&ua.into())) - Vector4::from(back)).norm()
                    < 1e-15
            );
            assert!((Vector4::from(abs_to_relative(&w)) - qd).norm() < 1e-14);
        }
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
