//! The posture manifold around N_P = {q | x(q) = P}: the metric norm ‖v‖_G of eq. (18),
//! J⁺ and the null-space projector I − J⁺J of eqs. (9), (19), (23), a basis of ker J (the
//! columns of W in eq. (22)), Newton projection onto the fibre N_P (eq. (17)), and the
//! Riemannian length of straight joint lines.

use nalgebra::{DMatrix, SMatrix, SVector, SymmetricEigen, Vector2};

use crate::sim::error::SimError;
use crate::sim::mechanics::arm::Arm;
use crate::sim::mechanics::control::MIN_SIGMA_J;

/// ‖v‖_G = √(vᵀ G(q) v).
pub fn metric_norm<const N: usize>(arm: &Arm<N>, q: &SVector<f64, N>, v: &SVector<f64, N>) -> f64 {
    v.dot(&(arm.mass_matrix(q) * v)).max(0.0).sqrt()
}

/// J⁺ = Jᵀ (J Jᵀ)⁻¹, or `None` when J J ᵀ is singular.
pub fn pseudo_inverse<const N: usize>(j: &SMatrix<f64, 2, N>) -> Option<SMatrix<f64, N, 2>> {
    let jjt = j * j.transpose();
    jjt.try_inverse().map(|m| j.transpose() * m)
}

/// The projector I − J⁺J onto ker J (N × N, symmetric, rank N − 2).
pub fn null_projector<const N: usize>(j: &SMatrix<f64, 2, N>) -> Option<SMatrix<f64, N, N>> {
    pseudo_inverse(j).map(|p| SMatrix::<f64, N, N>::identity() - p * j)
}

/// An orthonormal basis of ker J(q): the N − 2 eigenvectors of I − J⁺J with eigenvalue 1.
pub fn null_basis<const N: usize>(
    arm: &Arm<N>,
    q: &SVector<f64, N>,
) -> Result<Vec<SVector<f64, N>>, SimError> {
    let p = null_projector(&arm.jacobian(q)).ok_or_else(|| singular(q, arm))?;
    // A dynamic matrix: the fixed-size eigen-solver needs a typenum bound on N.
    let eig = SymmetricEigen::new(DMatrix::from_column_slice(N, N, p.as_slice()));
    Ok((0..N)
        .filter(|&i| eig.eigenvalues[i] > 0.5)
        .map(|i| SVector::from_fn(|r, _| eig.eigenvectors[(r, i)]))
        .collect())
}

pub(crate) fn singular<const N: usize>(q: &SVector<f64, N>, arm: &Arm<N>) -> SimError {
    SimError::SingularJacobian {
        t: 0.0,
        sigma_min: arm.jacobian_sigma_min(q),
        limit: MIN_SIGMA_J,
    }
}

/// Moves a posture onto {q | x(q) = x_target} by Newton's method with minimum-norm steps
/// q ← q + J⁺ (x_target − x(q)) (quadratic convergence; at most `max_iterations`).
pub fn project_to_fibre<const N: usize>(
    arm: &Arm<N>,
    q: &SVector<f64, N>,
    x_target: Vector2<f64>,
    tolerance: f64,
    max_iterations: usize,
) -> Result<SVector<f64, N>, SimError> {
    let mut q = *q;
    let mut err = f64::INFINITY;
    for _ in 0..=max_iterations {
        let dx = x_target - arm.endpoint(&q);
        err = dx.norm();
        if !err.is_finite() {
            break;
        }
        if err <= tolerance {
            return Ok(q);
        }
        let jp = pseudo_inverse(&arm.jacobian(&q)).ok_or_else(|| singular(&q, arm))?;
        q += jp * dx;
    }
    Err(SimError::NoConvergence {
        what: "the projection onto x(q) = x_d".into(),
        iterations: max_iterations,
        residual: err,
        tolerance,
    })
}

/// The Riemannian length ∫₀¹ √(Δqᵀ G(q_a + τ Δq) Δq) dτ of the straight joint-space line
/// from q_a to q_b, by composite Simpson with `intervals` (made even) intervals.
pub fn straight_line_length<const N: usize>(
    arm: &Arm<N>,
    qa: &SVector<f64, N>,
    qb: &SVector<f64, N>,
    intervals: usize,
) -> f64 {
    let m = intervals.max(2).div_ceil(2) * 2;
    let dq = qb - qa;
    let f = |tau: f64| metric_norm(arm, &(qa + dq * tau), &dq);
    let h = 1.0 / m as f64;
    let mut sum = f(0.0) + f(1.0);
    for k in 1..m {
        sum += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::mechanics::arm::{paper_arm as arm, paper_q0 as q0};

    #[test]
    fn null_basis_spans_the_kernel_of_j() {
        let arm = arm();
        let w = null_basis(&arm, &q0()).unwrap();
        assert_eq!(w.len(), 2);
        let j = arm.jacobian(&q0());
        for (a, wa) in w.iter().enumerate() {
            assert!((j * wa).norm() < 1e-12);
            for (b, wb) in w.iter().enumerate() {
                let want = if a == b { 1.0 } else { 0.0 };
                assert!((wa.dot(wb) - want).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn projection_lands_on_the_fibre() {
        let arm = arm();
        let q = q0() + SVector::<f64, 4>::new(0.05, -0.1, 0.2, 0.1);
        let target = arm.endpoint(&q0());
        let p = project_to_fibre(&arm, &q, target, 1e-13, 20).unwrap();
        assert!((arm.endpoint(&p) - target).norm() <= 1e-13);
    }

    #[test]
    fn straight_line_length_of_a_short_segment_is_the_metric_norm() {
        let arm = arm();
        let dq = SVector::<f64, 4>::new(1e-4, -2e-4, 3e-4, 1e-4);
        let l = straight_line_length(&arm, &q0(), &(q0() + dq), 8);
        let want = metric_norm(&arm, &(q0() + dq * 0.5), &dq);
        assert!((l - want).abs() < 1e-9 * want, "{l} vs {want}");
    }
}
