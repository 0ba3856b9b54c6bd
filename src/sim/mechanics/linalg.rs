//! Dense linear algebra of the dynamics, allocation-free and fixed-size.
//!
//! * The matrix L of relative and absolute angles, θ = L q (L lower-triangular, all ones),
//!   applied without forming it: L q, L⁻¹ θ, Lᵀ w, L⁻ᵀ u and the congruence Lᵀ M L that
//!   turns the inertia matrix H(θ) of absolute angles into G(q) = Lᵀ H L of eq. (1).
//! * Solving H x = b for H symmetric positive definite: [`Cholesky`] (LDLᵀ, any N) and,
//!   for four links in lane pairs, [`Block4`] (2 × 2 blocks and a Schur complement);
//!   for 3 × 3, the explicit inverse [`Spd3`].

// Index loops here spell out the subscripts of the formulas they implement.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::fused::{Madd, Plain};
use super::lanes::F2;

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

/// The inverse of a symmetric positive definite 3 × 3 matrix, as its adjugate over its
/// determinant: the cofactors are independent products and there is one division, where
/// a factorisation chains three (what the contact force waits for at every RK4 stage).
/// Plain numbers, so that it stays in registers.
#[derive(Debug, Clone, Copy)]
pub struct Spd3 {
    /// A⁻¹ (symmetric): entries 00, 10, 20, 11, 21, 22.
    inv: [f64; 6],
}

impl Spd3 {
    /// None unless the leading minors are positive (Sylvester), so also for a
    /// non-finite matrix.
    #[inline(always)]
    pub fn new(a: &Matrix3<f64>) -> Option<Self> {
        Self::from_lower([
            a[(0, 0)],
            a[(1, 0)],
            a[(2, 0)],
            a[(1, 1)],
            a[(2, 1)],
            a[(2, 2)],
        ])
    }

    /// [`Spd3::new`] from the entries 00, 10, 20, 11, 21, 22.
    #[inline(always)]
    pub fn from_lower(a: [f64; 6]) -> Option<Self> {
        Self::from_lower_with::<Plain>(a)
    }

    /// [`Spd3::from_lower`] in the rounding `A`.
    #[inline(always)]
    pub(crate) fn from_lower_with<A: Madd>(
        [a00, a10, a20, a11, a21, a22]: [f64; 6],
    ) -> Option<Self> {
        let c00 = A::madd(a11, a22, -(a21 * a21));
        let c01 = A::madd(a20, a21, -(a10 * a22));
        let c02 = A::madd(a10, a21, -(a20 * a11));
        let c11 = A::madd(a00, a22, -(a20 * a20));
        let c12 = A::madd(a10, a20, -(a00 * a21));
        let c22 = A::madd(a00, a11, -(a10 * a10));
        let det = A::dot3(&[a00, a10, a20], &[c00, c01, c02]);
        if !(a00 > 0.0 && c22 > 0.0 && det > 0.0) {
            return None;
        }
        let k = 1.0 / det;
        Some(Spd3 {
            inv: [c00 * k, c01 * k, c02 * k, c11 * k, c12 * k, c22 * k],
        })
    }

    /// A⁻¹ r.
    #[inline(always)]
    pub fn solve(&self, r: &Vector3<f64>) -> Vector3<f64> {
        self.solve_with::<Plain>(r)
    }

    /// [`Spd3::solve`] in the rounding `A`.
    #[inline(always)]
    pub(crate) fn solve_with<A: Madd>(&self, r: &Vector3<f64>) -> Vector3<f64> {
        let [i00, i10, i20, i11, i21, i22] = self.inv;
        let r = [r[0], r[1], r[2]];
        Vector3::new(
            A::dot3(&[i00, i10, i20], &r),
            A::dot3(&[i10, i11, i21], &r),
            A::dot3(&[i20, i21, i22], &r),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::mechanics::arm::{Arm4, paper_arm_params};
    use crate::sim::test_support::random_vectors as randoms;

    #[test]
    fn spd3_inverts_positive_definite_matrices_and_refuses_the_others() {
        for (k, v) in randoms(50, 41, 1.0).iter().enumerate() {
            // M = B Bᵀ + εI with B random: positive definite, condition up to ~1e4.
            let b = Matrix3::new(
                v[0],
                v[1],
                v[2],
                v[3],
                0.3,
                -v[0],
                0.2 * k as f64,
                v[2],
                1.0,
            );
            let m = b * b.transpose() + Matrix3::identity() * 1e-3;
            let inv = Spd3::new(&m).unwrap();
            let r = Vector3::new(v[1], -v[3], 0.5);
            let x = inv.solve(&r);
            assert!((m * x - r).norm() < 1e-9 * r.norm() * m.norm(), "{m}");
        }
        let indefinite = Matrix3::new(1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert!(Spd3::new(&indefinite).is_none());
        let negative = Matrix3::new(-1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert!(Spd3::new(&negative).is_none());
        let mut nan = Matrix3::identity();
        nan[(2, 2)] = f64::NAN;
        assert!(Spd3::new(&nan).is_none());
    }

    fn arm() -> Arm4 {
        Arm4::new(&paper_arm_params()).unwrap()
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
