//! Rigid-body dynamics of the planar arm, eq. (1)/(21):
//! G(q) q̈ + (½Ġ + S) q̇ + C0 q̇ = u.
//!
//! The arm is evaluated in absolute link angles θ = L q, where the inertia matrix has
//! the closed form H_jk = a_jk cos(θ_j − θ_k) and the velocity terms are
//! h_j = Σ_k a_jk sin(θ_j − θ_k) θ̇_k². In relative angles G = Lᵀ H L, the velocity
//! terms are Lᵀ h and a joint torque u acts as L⁻ᵀ u on θ. No evaluation allocates.
//!
//! Also here: `Cholesky` (LDLᵀ of H for any N), and for four links the lane-pair type
//! `F2` and `Block4`, H solved by 2 × 2 blocks.

// Index loops here spell out the subscripts of the formulas they implement.
#![allow(clippy::needless_range_loop)]

use nalgebra::{SMatrix, SVector};

use super::arm::{Arm, LinkTrig};
use super::error::SimError;
pub(crate) use super::lanes::{F2, lane};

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

/// Lᵀ M L for L the lower-triangular matrix of ones: (Lᵀ M L)_mn = Σ_{j ≥ m} Σ_{k ≥ n} M_jk.
pub(crate) fn congruence_l<const N: usize>(m: &[[f64; N]; N]) -> SMatrix<f64, N, N> {
    let mut suffix = [[0.0; N]; N];
    for n in 0..N {
        let mut acc = 0.0;
        for j in (0..N).rev() {
            let mut row = 0.0;
            for k in n..N {
                row += m[j][k];
            }
            acc += row;
            suffix[j][n] = acc;
        }
    }
    SMatrix::from_fn(|i, j| suffix[i][j])
}

/// Lᵀ w: suffix sums.
#[inline(always)]
pub(crate) fn lt_times<const N: usize>(w: &[f64; N]) -> SVector<f64, N> {
    let mut out = SVector::zeros();
    let mut acc = 0.0;
    for i in (0..N).rev() {
        acc += w[i];
        out[i] = acc;
    }
    out
}

/// L⁻ᵀ u: (L⁻ᵀ u)_i = u_i − u_{i+1}.
#[inline(always)]
pub(crate) fn l_inv_t_times<const N: usize>(u: &SVector<f64, N>) -> [f64; N] {
    std::array::from_fn(|i| if i + 1 < N { u[i] - u[i + 1] } else { u[i] })
}

/// L⁻¹ θ̈: (L⁻¹ w)_i = w_i − w_{i−1}.
#[inline(always)]
pub(crate) fn l_inv_times<const N: usize>(w: &[f64; N]) -> SVector<f64, N> {
    SVector::from_fn(|i, _| if i == 0 { w[0] } else { w[i] - w[i - 1] })
}

/// θ = L q: prefix sums (absolute link angles from relative joint angles).
#[inline(always)]
pub(crate) fn l_times<const N: usize>(q: &SVector<f64, N>) -> [f64; N] {
    let mut out = [0.0; N];
    let mut acc = 0.0;
    for i in 0..N {
        acc += q[i];
        out[i] = acc;
    }
    out
}

/// q = L⁻¹ θ: (L⁻¹ θ)_i = θ_i − θ_{i−1} (relative joint angles from absolute link angles).
#[inline(always)]
pub(crate) fn l_inv<const N: usize>(theta: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|i| {
        if i == 0 {
            theta[0]
        } else {
            theta[i] - theta[i - 1]
        }
    })
}

/// The factorisation M = L D Lᵀ (unit lower-triangular L, diagonal D > 0) of a symmetric
/// positive definite N × N matrix. No square roots, one division per column.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cholesky<const N: usize> {
    l: [[f64; N]; N],
    inv_d: [f64; N],
}

impl<const N: usize> Cholesky<N> {
    /// Factors M; `None` if M is not positive definite (or not finite).
    #[inline(always)]
    pub fn new(m: [[f64; N]; N]) -> Option<Self> {
        let (c, ok) = Self::factor(m);
        ok.then_some(c)
    }

    /// Factors M and tells whether every pivot was positive and finite. Branch-free: a bad
    /// pivot poisons the rest, and the caller decides once what to do about it.
    #[inline(always)]
    pub fn factor(m: [[f64; N]; N]) -> (Self, bool) {
        let mut l = [[0.0; N]; N];
        // w[i][k] = L_ik D_k.
        let mut w = [[0.0; N]; N];
        let mut inv_d = [0.0; N];
        let mut ok = true;
        for j in 0..N {
            let mut d = m[j][j];
            for k in 0..j {
                d -= w[j][k] * l[j][k];
            }
            let r = 1.0 / d;
            // d > 0 rejects NaN, zero and negative pivots, r > 0 rejects d = +∞. Two plain
            // comparisons: a test for finiteness would become integer bit tests.
            ok &= (d > 0.0) & (r > 0.0);
            inv_d[j] = r;
            for i in j + 1..N {
                let mut v = m[i][j];
                for k in 0..j {
                    v -= w[i][k] * l[j][k];
                }
                w[i][j] = v;
                l[i][j] = v * r;
            }
        }
        (Cholesky { l, inv_d }, ok)
    }

    /// Solves M x = b.
    #[inline(always)]
    pub fn solve(&self, mut b: [f64; N]) -> [f64; N] {
        let l = &self.l;
        for i in 0..N {
            for k in 0..i {
                b[i] -= l[i][k] * b[k];
            }
        }
        for i in 0..N {
            b[i] *= self.inv_d[i];
        }
        for i in (0..N).rev() {
            for k in i + 1..N {
                b[i] -= l[k][i] * b[k];
            }
        }
        b
    }
}

/// A symmetric positive definite 4 × 4 matrix M prepared for solving by 2 × 2 blocks:
/// M = [A B; Bᵀ C], X = A⁻¹ B and the Schur complement S = C − Bᵀ X (positive definite
/// with M). Then M x = b is x23 = S⁻¹ (b23 − Xᵀ b01), x01 = A⁻¹ b01 − X x23.
///
/// For four links this replaces [`Cholesky`]. The blocks are the lane pairs, and the
/// solve is three short 2 × 2 products where the triangular solves are a long chain of
/// dependent scalar steps; in RK4 that chain is what each stage waits on after the
/// previous stage's accelerations. Preparing M takes two divisions, not in sequence:
/// with adjugates, S' = det A · S = det A · C − Bᵀ adj(A) B needs no 1/det A, and
/// S⁻¹ = det A · adj(S') / det S'.
///
/// The off-diagonal entries come as the pairs P1 = (m20, m31), P2 = (m30, m21),
/// P3 = (m10, m32): the order in which an arm's link pairs (j, k) come out two at a time
/// from trigonometry held as links (0, 1), (2, 3).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Block4 {
    // A 2 × 2 matrix K is held as its diagonal (k00, k11) and its other diagonal
    // (k01, k10), so that K v = diag · v + off · swap(v): one shuffle per product where
    // columns need two broadcasts.
    /// A⁻¹ (symmetric: its other diagonal is (a01, a01)).
    a_diag: F2,
    a_off: F2,
    /// X = A⁻¹ B, and the other diagonal of Xᵀ.
    x_diag: F2,
    x_off: F2,
    xt_off: F2,
    /// S⁻¹.
    s_diag: F2,
    s_off: F2,
}

/// The constant part of the inertia matrix in absolute angles, as [`Block4::new`] takes it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Diag4 {
    /// (m11, m00): the diagonal of adj(A).
    adj_diag: F2,
    /// m00 m11.
    m00_m11: f64,
    /// (m22, m33).
    c_diag: F2,
}

impl Diag4 {
    pub fn new(diag: &[f64; 4]) -> Self {
        Diag4 {
            adj_diag: F2::new(diag[1], diag[0]),
            m00_m11: diag[0] * diag[1],
            c_diag: F2::new(diag[2], diag[3]),
        }
    }
}

impl Block4 {
    /// Prepares M given its constant diagonal and the pairs P1, P2, P3. Tells whether M
    /// passed Sylvester's test (leading minors m00, det A, det A · s00, det A · det S;
    /// m00 > 0 is the caller's: the arm's parameters are validated); NaN fails.
    #[inline(always)]
    pub fn new(d: &Diag4, p1: F2, p2: F2, p3: F2) -> (Self, bool) {
        let m10 = p3.lo();
        let m32 = p3.hi();
        // B = [m20 m30; m21 m31]: its diagonal is P1, its other diagonal swap(P2).
        let (p1s, p2s) = (p1.swap(), p2.swap());
        let det_a = d.m00_m11 - m10 * m10;
        let ia = 1.0 / det_a;
        // X' = adj(A) B = det A · X, with adj(A) = [m11 −m10; −m10 m00].
        let adj_off = F2::splat(-m10);
        let xd = d.adj_diag * p1 + adj_off * p2s;
        let xo = d.adj_diag * p2 + adj_off * p1s;
        // S' = det A · C − Bᵀ X' = det A · S: its diagonal, and (s'01, s'10) from
        // (m20 x'01, m31 x'10) + (m21 x'11, m30 x'00).
        let da = F2::splat(det_a);
        let s_diag = da * d.c_diag - (p1 * xd + p2s * xo.swap());
        let s_off = F2::splat(det_a * m32) - (p1 * xo + (p2 * xd).swap());
        let (s00, s11, s01) = (s_diag.lo(), s_diag.hi(), s_off.lo());
        let det_s = s00 * s11 - s01 * s01;
        // S⁻¹ = det A · adj(S') / det S'.
        let si = det_a / det_s;
        let ia2 = F2::splat(ia);
        let x_off = xo * ia2;
        let m = Block4 {
            a_diag: d.adj_diag * ia2,
            a_off: adj_off * ia2,
            x_diag: xd * ia2,
            x_off,
            xt_off: x_off.swap(),
            s_diag: s_diag.swap() * F2::splat(si),
            s_off: F2::splat(-s01 * si),
        };
        (m, (det_a > 0.0) & (s00 > 0.0) & (det_s > 0.0))
    }

    /// Solves M x = b for b = (b01, b23), two lanes each.
    #[inline(always)]
    pub fn solve(&self, b01: F2, b23: F2) -> (F2, F2) {
        let us = b01.swap();
        let v = b23 - (self.x_diag * b01 + self.xt_off * us);
        let x23 = self.s_diag * v + self.s_off * v.swap();
        let x01 =
            (self.a_diag * b01 + self.a_off * us) - (self.x_diag * x23 + self.x_off * x23.swap());
        (x01, x23)
    }
}

/// Solves M x = b for a symmetric positive definite M; `None` if M is not positive definite.
#[inline(always)]
pub(crate) fn solve_spd<const N: usize>(m: [[f64; N]; N], b: [f64; N]) -> Option<[f64; N]> {
    Cholesky::new(m).map(|c| c.solve(b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::arm::{Arm4, paper_arm_params};
    use nalgebra::{Matrix4, Vector4};

    fn arm() -> Arm4 {
        Arm4::new(&paper_arm_params()).unwrap()
    }

    fn randoms(n: usize, seed: u64, scale: f64) -> Vec<Vector4<f64>> {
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

    #[test]
    fn block_solve_agrees_with_cholesky() {
        // Inertia matrices of random postures, and matrices that are not positive definite.
        let arm = arm();
        let bs = randoms(100, 16, 2.0);
        for (q, b) in randoms(100, 15, 3.0).iter().zip(&bs) {
            let theta = l_times(q);
            let h: [[f64; 4]; 4] = std::array::from_fn(|j| {
                std::array::from_fn(|k| arm.a[j][k] * (theta[j] - theta[k]).cos())
            });
            let diag = [h[0][0], h[1][1], h[2][2], h[3][3]];
            let p = |a: (usize, usize), b: (usize, usize)| F2::new(h[a.0][a.1], h[b.0][b.1]);
            let (m, ok) = Block4::new(
                &Diag4::new(&diag),
                p((2, 0), (3, 1)),
                p((3, 0), (2, 1)),
                p((1, 0), (3, 2)),
            );
            assert!(ok);
            let (x01, x23) = m.solve(F2::new(b[0], b[1]), F2::new(b[2], b[3]));
            let x = [x01.lo(), x01.hi(), x23.lo(), x23.hi()];
            let want = solve_spd(h, [b[0], b[1], b[2], b[3]]).unwrap();
            let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..4 {
                assert!((x[i] - want[i]).abs() < 1e-11 * scale, "{x:?} vs {want:?}");
            }
        }
        let diag = Diag4::new(&[1.0, 1.0, 1.0, 1.0]);
        let z = F2::splat(0.0);
        assert!(!Block4::new(&diag, z, z, F2::new(1.5, 0.0)).1, "det A < 0");
        assert!(!Block4::new(&diag, F2::new(1.2, 0.0), z, z).1, "s00 < 0");
        assert!(!Block4::new(&diag, z, z, F2::new(0.0, 2.0)).1, "det S < 0");
        assert!(!Block4::new(&diag, z, z, F2::new(f64::NAN, 0.0)).1, "NaN");
        assert!(Block4::new(&diag, z, z, F2::new(0.5, -0.5)).1);
    }

    #[test]
    fn solve_spd_rejects_indefinite() {
        assert!(solve_spd([[1.0, 2.0], [2.0, 1.0]], [1.0, 1.0]).is_none());
        assert!(solve_spd([[f64::NAN, 0.0], [0.0, 1.0]], [1.0, 1.0]).is_none());
        let x = solve_spd([[4.0, 1.0], [1.0, 3.0]], [1.0, 2.0]).unwrap();
        assert!((4.0 * x[0] + x[1] - 1.0).abs() < 1e-15 && (x[0] + 3.0 * x[1] - 2.0).abs() < 1e-15);
    }
}
