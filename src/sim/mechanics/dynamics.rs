//! Rigid-body dynamics of the planar arm, eq. (1)/(21):
//! G(q) q̈ + (½Ġ + S) q̇ + C0 q̇ = u.
//!
//! The arm is evaluated in absolute link angles θ = L q, where the inertia matrix has
//! the closed form H_jk = a_jk cos(θ_j − θ_k) and the velocity terms are
//! h_j = Σ_k a_jk sin(θ_j − θ_k) θ̇_k². In relative angles G = Lᵀ H L, the velocity
//! terms are Lᵀ h and a joint torque u acts as L⁻ᵀ u on θ. No evaluation allocates.
//! The Christoffel symbols of eq. (7) give the geodesics of eq. (6). The products with L
//! and the solvers of H are in `mechanics::linalg`.

// Index loops here spell out the subscripts of the formulas they implement.
#![allow(clippy::needless_range_loop)]

use nalgebra::{SMatrix, SVector};

use super::arm::Arm;
use super::linalg::{congruence_l, l_inv_t_times, l_inv_times, lt_times, solve_spd};
use super::trig::LinkTrig;
use crate::sim::error::SimError;

/// Christoffel symbols as `[i][k][j]` (first kind, Γ_ikj) or `[k][i][j]` (second kind, Γ^k_ij).
pub type Christoffel<const N: usize> = [[[f64; N]; N]; N];

/// Everything about a state (q, q̇) that the dynamics needs, in absolute angles.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AbsState<const N: usize> {
    /// θ̇ = L q̇.
    pub theta_dot: [f64; N],
    /// sin(θ_j − θ_k) and cos(θ_j − θ_k).
    pub sin_diff: [[f64; N]; N],
    pub cos_diff: [[f64; N]; N],
}

impl<const N: usize> AbsState<N> {
    #[inline(always)]
    pub fn from_trig(trig: LinkTrig<N>, qd: &SVector<f64, N>) -> Self {
        let mut theta_dot = [0.0; N];
        let mut w = 0.0;
        for i in 0..N {
            w += qd[i];
            theta_dot[i] = w;
        }
        let mut sin_diff = [[0.0; N]; N];
        let mut cos_diff = [[1.0; N]; N];
        for j in 0..N {
            for k in j + 1..N {
                let s = trig.sin[j] * trig.cos[k] - trig.cos[j] * trig.sin[k];
                let c = trig.cos[j] * trig.cos[k] + trig.sin[j] * trig.sin[k];
                sin_diff[j][k] = s;
                sin_diff[k][j] = -s;
                cos_diff[j][k] = c;
                cos_diff[k][j] = c;
            }
        }
        AbsState {
            theta_dot,
            sin_diff,
            cos_diff,
        }
    }

    #[inline]
    pub fn new(q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Self {
        Self::from_trig(LinkTrig::new(q), qd)
    }
}

impl<const N: usize> Arm<N> {
    /// H(θ) in absolute angles.
    #[inline(always)]
    pub(crate) fn inertia_abs(&self, s: &AbsState<N>) -> [[f64; N]; N] {
        let mut h = [[0.0; N]; N];
        for j in 0..N {
            for k in 0..N {
                h[j][k] = self.a[j][k] * s.cos_diff[j][k];
            }
        }
        h
    }

    /// Velocity terms in absolute angles, h_j = Σ_k a_jk sin(θ_j − θ_k) θ̇_k².
    #[inline(always)]
    pub(crate) fn velocity_abs(&self, s: &AbsState<N>) -> [f64; N] {
        let mut h = [0.0; N];
        for j in 0..N {
            let mut acc = 0.0;
            for k in 0..N {
                acc += self.a[j][k] * s.sin_diff[j][k] * s.theta_dot[k] * s.theta_dot[k];
            }
            h[j] = acc;
        }
        h
    }

    /// Inertia matrix G(q) in relative joint angles (symmetric positive definite).
    pub fn mass_matrix(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let s = AbsState::new(q, &SVector::zeros());
        congruence_l(&self.inertia_abs(&s))
    }

    /// The velocity terms (½Ġ + S(q, q̇)) q̇ of eq. (1), in relative joint angles.
    pub fn velocity_terms(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        let s = AbsState::new(q, qd);
        lt_times(&self.velocity_abs(&s))
    }

    /// Joint damping torque C0 q̇ with C0 = ζ0 diag(c), eq. (14).
    pub fn damping_torque(&self, zeta0: f64, qd: &SVector<f64, N>) -> SVector<f64, N> {
        SVector::from_fn(|i, _| zeta0 * self.joint_damping[i] * qd[i])
    }

    /// Kinetic energy ½ q̇ᵀ G(q) q̇.
    pub fn kinetic_energy(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> f64 {
        0.5 * qd.dot(&(self.mass_matrix(q) * qd))
    }

    /// ∂G/∂q_m for every m.
    pub fn mass_matrix_partials(&self, q: &SVector<f64, N>) -> [SMatrix<f64, N, N>; N] {
        let s = AbsState::new(q, &SVector::zeros());
        std::array::from_fn(|m| {
            // Σ_{k ≥ m} ∂H_jl/∂θ_k = −a_jl sin(θ_j − θ_l) ([j ≥ m] − [l ≥ m]).
            let mut d = [[0.0; N]; N];
            for (j, row) in d.iter_mut().enumerate() {
                for (l, v) in row.iter_mut().enumerate() {
                    let ind = (j >= m) as i32 - (l >= m) as i32;
                    *v = -self.a[j][l] * s.sin_diff[j][l] * ind as f64;
                }
            }
            congruence_l(&d)
        })
    }

    /// Ġ = Σ_m ∂G/∂q_m q̇_m.
    pub fn mass_matrix_dot(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let parts = self.mass_matrix_partials(q);
        let mut out = SMatrix::zeros();
        for m in 0..N {
            out += parts[m] * qd[m];
        }
        out
    }

    /// Christoffel symbols of the first kind, eq. (7):
    /// Γ_ikj = ½ (∂g_jk/∂q_i + ∂g_ik/∂q_j − ∂g_ij/∂q_k), indexed `[i][k][j]`.
    pub fn christoffel_first(&self, q: &SVector<f64, N>) -> Christoffel<N> {
        let d = self.mass_matrix_partials(q);
        let mut g = [[[0.0; N]; N]; N];
        for (i, gi) in g.iter_mut().enumerate() {
            for (k, gik) in gi.iter_mut().enumerate() {
                for (j, v) in gik.iter_mut().enumerate() {
                    *v = 0.5 * (d[i][(j, k)] + d[j][(i, k)] - d[k][(i, j)]);
                }
            }
        }
        g
    }

    /// Christoffel symbols of the second kind, eq. (7): Γ^k_ij = Σ_l g^{lk} Γ_ilj, indexed `[k][i][j]`.
    pub fn christoffel_second(&self, q: &SVector<f64, N>) -> Result<Christoffel<N>, SimError> {
        let first = self.christoffel_first(q);
        let ginv = self
            .mass_matrix(q)
            .try_inverse()
            .ok_or_else(|| SimError::Diverged {
                t: 0.0,
                what: "inertia matrix not invertible".into(),
            })?;
        let mut out = [[[0.0; N]; N]; N];
        for (k, ok) in out.iter_mut().enumerate() {
            for (i, oki) in ok.iter_mut().enumerate() {
                for (j, v) in oki.iter_mut().enumerate() {
                    *v = (0..N).map(|l| ginv[(l, k)] * first[i][l][j]).sum();
                }
            }
        }
        Ok(out)
    }

    /// The Coriolis/centrifugal matrix C(q, q̇) with C_kj = Σ_i Γ_ikj q̇_i, so that
    /// C q̇ = (½Ġ + S) q̇ and Ġ − 2C is skew-symmetric.
    pub fn coriolis_matrix(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let g = self.christoffel_first(q);
        SMatrix::from_fn(|k, j| (0..N).map(|i| g[i][k][j] * qd[i]).sum())
    }

    /// Forward dynamics: q̈ from G q̈ + (½Ġ + S) q̇ = u (u includes every torque, damping too).
    pub fn forward_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        u: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, SimError> {
        let s = AbsState::new(q, qd);
        let h = self.velocity_abs(&s);
        let ut = l_inv_t_times(u);
        let mut rhs = [0.0; N];
        for j in 0..N {
            rhs[j] = ut[j] - h[j];
        }
        let theta_dd = solve_spd(self.inertia_abs(&s), rhs).ok_or_else(|| SimError::Diverged {
            t: f64::NAN,
            what: "inertia matrix not positive definite".into(),
        })?;
        Ok(l_inv_times(&theta_dd))
    }
}

#[cfg(test)]
mod tests {
    use crate::sim::mechanics::arm::{Arm4, paper_arm_params};
    use crate::sim::test_support::random_vectors as randoms;
    use nalgebra::{Matrix4, Vector4};

    fn arm() -> Arm4 {
        Arm4::new(&paper_arm_params()).unwrap()
    }

    /// G computed independently from the COM Jacobians: Σ m_i J_ciᵀ J_ci + I_i J_ωiᵀ J_ωi.
    fn mass_matrix_from_com_jacobians(arm: &Arm4, q: &Vector4<f64>) -> Matrix4<f64> {
        let h = 1e-6;
        let mut g = Matrix4::zeros();
        let c0 = arm.com_positions(q);
        for i in 0..4 {
            let mut jc = nalgebra::Matrix2x4::zeros();
            for m in 0..4 {
                let mut qp = *q;
                let mut qm = *q;
                qp[m] += h;
                qm[m] -= h;
                let d = (arm.com_positions(&qp)[i] - arm.com_positions(&qm)[i]) / (2.0 * h);
                jc.set_column(m, &d);
            }
            let jw = nalgebra::RowVector4::from_fn(|_, m| if m <= i { 1.0 } else { 0.0 });
            g += arm.masses[i] * jc.transpose() * jc + arm.inertias[i] * jw.transpose() * jw;
            let _ = c0;
        }
        g
    }

    #[test]
    fn mass_matrix_is_symmetric_positive_definite() {
        let arm = arm();
        for q in randoms(200, 1, std::f64::consts::PI) {
            let g = arm.mass_matrix(&q);
            assert!((g - g.transpose()).norm() < 1e-15);
            let eig = g.symmetric_eigenvalues();
            assert!(eig.min() > 0.0, "eigenvalues {eig:?} at {q:?}");
        }
    }

    #[test]
    fn mass_matrix_matches_com_jacobians() {
        let arm = arm();
        for q in randoms(20, 2, std::f64::consts::PI) {
            let g = arm.mass_matrix(&q);
            let want = mass_matrix_from_com_jacobians(&arm, &q);
            assert!((g - want).norm() < 1e-8 * want.norm(), "{g} vs {want}");
        }
    }

    #[test]
    fn partials_match_finite_differences() {
        let arm = arm();
        for q in randoms(20, 3, 3.0) {
            let d = arm.mass_matrix_partials(&q);
            for m in 0..4 {
                let h = 1e-6;
                let mut qp = q;
                let mut qm = q;
                qp[m] += h;
                qm[m] -= h;
                let fd = (arm.mass_matrix(&qp) - arm.mass_matrix(&qm)) / (2.0 * h);
                assert!((fd - d[m]).norm() < 1e-8, "m = {m}");
            }
        }
    }

    #[test]
    fn g_dot_minus_two_c_is_skew_symmetric() {
        let arm = arm();
        let qs = randoms(100, 4, 3.0);
        let qds = randoms(100, 5, 4.0);
        for (q, qd) in qs.iter().zip(&qds) {
            let n = arm.mass_matrix_dot(q, qd) - 2.0 * arm.coriolis_matrix(q, qd);
            assert!((n + n.transpose()).norm() < 1e-12, "not skew: {n}");
            let quad = qd.dot(&(n * qd));
            assert!(quad.abs() < 1e-12, "q̇ᵀ(Ġ − 2C)q̇ = {quad}");
        }
    }

    #[test]
    fn fast_velocity_terms_equal_christoffel_form() {
        let arm = arm();
        let qs = randoms(100, 6, 3.0);
        let qds = randoms(100, 7, 4.0);
        for (q, qd) in qs.iter().zip(&qds) {
            let fast = arm.velocity_terms(q, qd);
            let slow = arm.coriolis_matrix(q, qd) * qd;
            assert!(
                (fast - slow).norm() < 1e-12 * (1.0 + slow.norm()),
                "{fast} vs {slow}"
            );
        }
    }

    #[test]
    fn velocity_terms_match_lagrange_equation_by_finite_differences() {
        // c(q, q̇) = Ġ q̇ − ∂T/∂q with T = ½ q̇ᵀ G q̇.
        let arm = arm();
        let qs = randoms(20, 8, 3.0);
        let qds = randoms(20, 9, 2.0);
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
            let got = arm.velocity_terms(q, qd);
            assert!(
                (want - got).norm() < 1e-7 * (1.0 + want.norm()),
                "{want} vs {got}"
            );
        }
    }

    #[test]
    fn forward_dynamics_inverts_the_equation_of_motion() {
        let arm = arm();
        let qs = randoms(50, 10, 3.0);
        let qds = randoms(50, 11, 3.0);
        let us = randoms(50, 12, 5.0);
        for ((q, qd), u) in qs.iter().zip(&qds).zip(&us) {
            let qdd = arm.forward_dynamics(q, qd, u).unwrap();
            let res = arm.mass_matrix(q) * qdd + arm.velocity_terms(q, qd) - u;
            assert!(res.norm() < 1e-11 * (1.0 + u.norm()), "residual {res}");
        }
    }

    #[test]
    fn christoffel_second_kind_gives_geodesic_acceleration() {
        // q̈^k = −Γ^k_ij q̇^i q̇^j must equal the unforced forward dynamics.
        let arm = arm();
        let qs = randoms(20, 13, 3.0);
        let qds = randoms(20, 14, 3.0);
        for (q, qd) in qs.iter().zip(&qds) {
            let g2 = arm.christoffel_second(q).unwrap();
            let acc = Vector4::from_fn(|k, _| {
                let mut s = 0.0;
                for i in 0..4 {
                    for j in 0..4 {
                        s -= g2[k][i][j] * qd[i] * qd[j];
                    }
                }
                s
            });
            let want = arm.forward_dynamics(q, qd, &Vector4::zeros()).unwrap();
            assert!(
                (acc - want).norm() < 1e-9 * (1.0 + want.norm()),
                "{acc} vs {want}"
            );
        }
    }
}
