//! Geodesics on the posture manifold {M, g_ij = G(q)}, eqs. (5)–(7), and the Riemannian
//! distance from a posture to the equilibrium-point manifold N_P', eqs. (16), (18), (19).
//!
//! A geodesic is a solution of the Euler equation (6), q̈^k = −Γ^k_ij q̇^i q̇^j, with the
//! Christoffel symbols of the second kind of eq. (7) — the free motion of eq. (4) without
//! damping or gravity. Along it the kinetic energy ½ q̇ᵀ G q̇ is constant, so a geodesic
//! started at unit speed is parametrised by its Riemannian arclength s.
//!
//! We integrate it by RK4 over a unit parameter interval τ ∈ [0, 1] from q(0) = q⁰ with
//! an initial velocity w, so that its length is ‖w‖_G = √(wᵀ G(q⁰) w) and s = ‖w‖_G τ,
//! and find w by shooting (Gauss–Newton with finite-difference Jacobians, a bounded
//! number of iterations) so that the geodesic ends on N_P' = {q | x(q) = x_d}:
//!
//! * [`GeodesicStart::Transversal`] (the default) — the minimiser of eq. (18). A shortest
//!   curve from a point to a submanifold arrives orthogonally to it in the metric G: at
//!   the end, G q̇ ∈ range Jᵀ (no component along T N_P' = ker J). This is the first-order
//!   condition of eq. (18); the initial velocity w ∈ R^N is free (N unknowns for the
//!   2 + (N − 2) conditions x(q(1)) = x_d and (I − J⁺J) G q̇(1) = 0).
//! * [`GeodesicStart::RangeJt`] — eq. (19) read literally at the start: q̇(0) = Jᵀ(q⁰) λ,
//!   λ ∈ R² (two unknowns for x(q(1)) = x_d). Eq. (19) is written with the Euclidean
//!   pseudo-inverse; this geodesic reaches N_P' but is in general *not* orthogonal to it
//!   in G, so it is at least as long as the transversal one. Both are reported, so the
//!   difference is visible.
//!
//! The length found, d(q⁰, N_P') = s*, is compared with the Riemannian length
//! ∫ √(q̇ᵀ G q̇) dt of other curves from q⁰ to N_P': the reaching motion of eq. (13)
//! (Section 3) and straight lines in joint space.

use std::ops::RangeInclusive;

use nalgebra::{DMatrix, DVector, SMatrix, SVector, Vector2};
use serde::{Deserialize, Serialize};

use crate::sim::error::{SimError, require_positive};
use crate::sim::mechanics::arm::Arm;
use crate::sim::mechanics::integrate::{State, rk4_step};
use crate::sim::tools::checks::{check_state, check_target};
use crate::sim::tools::manifold::{metric_norm, null_projector, singular};

/// Default RK4 steps over the geodesic.
pub const DEFAULT_STEPS: usize = 500;
/// Default tolerance on ‖x(q(s*)) − x_d‖ [m].
pub const DEFAULT_TOLERANCE: f64 = 1e-9;
/// Tolerance on the transversality residual ‖(I − J⁺J) G q̇‖ / ‖G q̇‖ at the end [–].
pub const TRANSVERSALITY_TOLERANCE: f64 = 1e-7;
/// Default iteration budget of the shooting.
pub const DEFAULT_MAX_ITERATIONS: usize = 40;

/// Which geodesics from q⁰ to N_P' the shooting looks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum GeodesicStart {
    /// Arrives G-orthogonally on N_P': the shortest curve, d(q⁰, N_P') of eq. (18).
    #[default]
    Transversal,
    /// Starts with q̇(0) = Jᵀ(q⁰) λ: eq. (19) imposed at t = 0.
    RangeJt,
}

/// Settings of the geodesic shooting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GeodesicSettings {
    /// x_d, which defines N_P' [m].
    pub target: [f64; 2],
    pub start: GeodesicStart,
    /// RK4 steps over the geodesic (10 ..= 100 000).
    pub steps: usize,
    /// Convergence tolerance on ‖x(q(s*)) − x_d‖ [m].
    pub tolerance: f64,
    /// Shooting iterations at most (1 ..= 1000).
    pub max_iterations: usize,
}

impl GeodesicSettings {
    /// Defaults for a target.
    pub fn new(target: [f64; 2]) -> Self {
        GeodesicSettings {
            target,
            start: GeodesicStart::Transversal,
            steps: DEFAULT_STEPS,
            tolerance: DEFAULT_TOLERANCE,
            max_iterations: DEFAULT_MAX_ITERATIONS,
        }
    }
}

/// The right-hand side of the Euler equation (6): q̈^k = −Γ^k_ij q̇^i q̇^j, from
/// [`Arm::christoffel_second`] (indexed `[k][i][j]`).
pub fn geodesic_acceleration<const N: usize>(
    arm: &Arm<N>,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
) -> Result<SVector<f64, N>, SimError> {
    let g = arm.christoffel_second(q)?;
    Ok(SVector::from_fn(|k, _| {
        let mut acc = 0.0;
        for i in 0..N {
            for j in 0..N {
                acc += g[k][i][j] * qd[i] * qd[j];
            }
        }
        -acc
    }))
}

/// A geodesic from q⁰, sampled at equal steps of arclength.
#[derive(Debug, Clone, PartialEq)]
pub struct Geodesic<const N: usize> {
    pub start: GeodesicStart,
    /// Arclength s_i [√kg·m].
    pub s: Vec<f64>,
    /// q(s_i) [rad].
    pub q: Vec<[f64; N]>,
    /// dq/ds (unit speed: ½ q̇ᵀ G q̇ = ½) [rad/(√kg·m)].
    pub q_dot: Vec<[f64; N]>,
    /// x(q(s_i)) [m].
    pub x: Vec<[f64; 2]>,
    /// The Riemannian length s* [√kg·m].
    pub length: f64,
    /// Shooting iterations used.
    pub iterations: usize,
    /// ‖x(q(s*)) − x_d‖ [m].
    pub residual: f64,
    /// ‖(I − J⁺J) G q̇‖ / ‖G q̇‖ at the end: 0 when the geodesic meets N_P' G-orthogonally.
    pub transversality: f64,
    /// ‖(I − J⁺J) q̇‖ / ‖q̇‖ at the start: 0 when q̇(0) ∈ range Jᵀ (eq. (19) at t = 0).
    pub start_range_deviation: f64,
    /// ‖(I − J⁺J) q̇‖ / ‖q̇‖ at the end: how far eq. (19) is from holding there.
    pub end_range_deviation: f64,
    /// max_s |½ q̇ᵀ G q̇ − ½|: the drift of the conserved kinetic energy [–].
    pub energy_drift: f64,
}

/// A geodesic integrated over τ ∈ [0, 1] from (q⁰, w): positions and velocities dq/dτ.
struct Flow<const N: usize> {
    q: Vec<SVector<f64, N>>,
    qd: Vec<SVector<f64, N>>,
}

fn integrate<const N: usize>(
    arm: &Arm<N>,
    q0: &SVector<f64, N>,
    w: &SVector<f64, N>,
    steps: usize,
) -> Result<Flow<N>, SimError> {
    let h = 1.0 / steps as f64;
    let mut s = State { q: *q0, qd: *w };
    let mut out = Flow {
        q: Vec::with_capacity(steps + 1),
        qd: Vec::with_capacity(steps + 1),
    };
    for i in 0..=steps {
        if !s.is_finite() {
            return Err(SimError::Diverged {
                t: i as f64 * h,
                what: "the geodesic left the finite numbers (parameter τ in place of t)".into(),
            });
        }
        out.q.push(s.q);
        out.qd.push(s.qd);
        if i == steps {
            break;
        }
        s = rk4_step(&s, h, |_, q, qd| geodesic_acceleration(arm, q, qd))?;
    }
    Ok(out)
}

/// The shooting problem: parameters p ↦ w(p), residual r(p).
struct Shooting<'a, const N: usize> {
    arm: &'a Arm<N>,
    q0: SVector<f64, N>,
    target: Vector2<f64>,
    start: GeodesicStart,
    steps: usize,
    /// Jᵀ(q⁰), for the range-Jᵀ start.
    jt0: SMatrix<f64, N, 2>,
    /// Scale of the transversality residual [m].
    scale: f64,
}

impl<const N: usize> Shooting<'_, N> {
    fn velocity(&self, p: &DVector<f64>) -> SVector<f64, N> {
        match self.start {
            GeodesicStart::RangeJt => self.jt0 * Vector2::new(p[0], p[1]),
            GeodesicStart::Transversal => SVector::from_fn(|i, _| p[i]),
        }
    }

    /// (x(q(1)) − x_d, transversality residual (I − J⁺J) G q̇ / ‖G q̇‖ at the end).
    fn end_residuals(&self, flow: &Flow<N>) -> Result<(Vector2<f64>, SVector<f64, N>), SimError> {
        // A flow always holds its start sample.
        let n = flow.q.len() - 1;
        let (q, qd) = (flow.q[n], flow.qd[n]);
        let dx = self.arm.endpoint(&q) - self.target;
        let p = null_projector(&self.arm.jacobian(&q)).ok_or_else(|| singular(&q, self.arm))?;
        let gq = self.arm.mass_matrix(&q) * qd;
        let n = gq.norm();
        let t = if n > 0.0 {
            p * gq / n
        } else {
            SVector::zeros()
        };
        Ok((dx, t))
    }

    fn residual(&self, p: &DVector<f64>) -> Result<(DVector<f64>, Flow<N>), SimError> {
        let flow = integrate(self.arm, &self.q0, &self.velocity(p), self.steps)?;
        let (dx, t) = self.end_residuals(&flow)?;
        let r = match self.start {
            GeodesicStart::RangeJt => DVector::from_column_slice(&[dx.x, dx.y]),
            GeodesicStart::Transversal => {
                let mut r = DVector::zeros(2 + N);
                r[0] = dx.x;
                r[1] = dx.y;
                for i in 0..N {
                    r[2 + i] = t[i] * self.scale;
                }
                r
            }
        };
        Ok((r, flow))
    }

    fn converged(&self, flow: &Flow<N>, tolerance: f64) -> Result<(bool, f64), SimError> {
        let (dx, t) = self.end_residuals(flow)?;
        let ok = dx.norm() <= tolerance
            && (self.start == GeodesicStart::RangeJt || t.norm() <= TRANSVERSALITY_TOLERANCE);
        Ok((ok, dx.norm()))
    }
}

/// RK4 steps a geodesic may take.
const STEPS: RangeInclusive<usize> = 10..=100_000;
/// Shooting iterations a run may take at most.
const ITERATIONS: RangeInclusive<usize> = 1..=1000;

/// "must be between LO and HI" of a range of counts.
fn between(range: &RangeInclusive<usize>) -> String {
    crate::sim::error::between(*range.start(), *range.end())
}

/// Finds the geodesic from q⁰ to N_P' of `s.start` by shooting.
pub fn shoot<const N: usize>(
    arm: &Arm<N>,
    q0: &SVector<f64, N>,
    s: &GeodesicSettings,
) -> Result<Geodesic<N>, SimError> {
    let target = check_target(arm, "geodesic.target", s.target)?;
    if !STEPS.contains(&s.steps) {
        return Err(SimError::invalid(
            "geodesic.steps",
            s.steps as f64,
            between(&STEPS),
        ));
    }
    let tolerance = require_positive("geodesic.tolerance", s.tolerance)?;
    if !ITERATIONS.contains(&s.max_iterations) {
        return Err(SimError::invalid(
            "geodesic.max_iterations",
            s.max_iterations as f64,
            between(&ITERATIONS),
        ));
    }
    check_state(arm, 0.0, q0, &SVector::zeros())?;
    let dx0 = target - arm.endpoint(q0);
    let sh = Shooting {
        arm,
        q0: *q0,
        target,
        start: s.start,
        steps: s.steps,
        jt0: arm.jacobian(q0).transpose(),
        scale: dx0.norm().max(1e-3),
    };
    let mut p = sh.first_guess(dx0)?;
    if dx0.norm() <= tolerance {
        // q⁰ is on N_P' already: the distance is zero.
        let rest = Flow {
            q: vec![*q0; 2],
            qd: vec![SVector::zeros(); 2],
        };
        return Ok(finish(&sh, &rest, 0, dx0.norm()));
    }
    let (mut r, mut flow) = sh.residual(&p)?;
    for iter in 0..=s.max_iterations {
        let (ok, res) = sh.converged(&flow, tolerance)?;
        if ok {
            return Ok(finish(&sh, &flow, iter, res));
        }
        if iter == s.max_iterations {
            break;
        }
        // Gauss–Newton step (least squares by SVD), halved until ‖r‖ decreases.
        let jac = sh.residual_jacobian(&p, &r)?;
        let step =
            jac.svd(true, true)
                .solve(&(-&r), 1e-12)
                .map_err(|e| SimError::NoConvergence {
                    what: format!("the geodesic shooting ({e})"),
                    iterations: iter,
                    residual: res,
                    tolerance,
                })?;
        let Some((pt, rt, ft)) = sh.line_search(&p, &r, &step) else {
            break;
        };
        (p, r, flow) = (pt, rt, ft);
    }
    let res = (sh.arm.endpoint(&flow.q[flow.q.len() - 1]) - target).norm();
    Err(SimError::NoConvergence {
        what: format!("the geodesic shooting ({:?} start)", s.start),
        iterations: s.max_iterations,
        residual: res,
        tolerance,
    })
}

impl<const N: usize> Shooting<'_, N> {
    /// The first-order guess: J w = Δx with w of least Euclidean norm in range Jᵀ
    /// (range-Jᵀ start), or of least G-norm, w = G⁻¹Jᵀ (J G⁻¹ Jᵀ)⁻¹ Δx (transversal);
    /// `dx0` = x_d − x(q⁰).
    fn first_guess(&self, dx0: Vector2<f64>) -> Result<DVector<f64>, SimError> {
        let (arm, q0) = (self.arm, &self.q0);
        let j0 = self.jt0.transpose();
        Ok(match self.start {
            GeodesicStart::RangeJt => {
                let lambda = (j0 * j0.transpose())
                    .try_inverse()
                    .ok_or_else(|| singular(q0, arm))?
                    * dx0;
                DVector::from_column_slice(&[lambda.x, lambda.y])
            }
            GeodesicStart::Transversal => {
                let g0 = arm.mass_matrix(q0);
                let ginv = g0.try_inverse().ok_or_else(|| SimError::Diverged {
                    t: 0.0,
                    what: "inertia matrix not invertible".into(),
                })?;
                let y = ginv * j0.transpose();
                let m = (j0 * y).try_inverse().ok_or_else(|| singular(q0, arm))?;
                let w = y * (m * dx0);
                DVector::from_column_slice(w.as_slice())
            }
        })
    }

    /// The Jacobian of r(p) at `p` (residual `r`) by forward differences.
    fn residual_jacobian(
        &self,
        p: &DVector<f64>,
        r: &DVector<f64>,
    ) -> Result<DMatrix<f64>, SimError> {
        let m = p.len();
        let mut jac = DMatrix::zeros(r.len(), m);
        let pn = p.norm().max(1e-3);
        for c in 0..m {
            let h = 1e-7 * pn;
            let mut pp = p.clone();
            pp[c] += h;
            let (rp, _) = self.residual(&pp)?;
            jac.set_column(c, &((rp - r) / h));
        }
        Ok(jac)
    }

    /// `p` moved along `step`, the step halved until ‖r‖ decreases (at most 12 times):
    /// the new parameters, residual and flow, or `None`.
    fn line_search(
        &self,
        p: &DVector<f64>,
        r: &DVector<f64>,
        step: &DVector<f64>,
    ) -> Option<(DVector<f64>, DVector<f64>, Flow<N>)> {
        let mut alpha = 1.0;
        for _ in 0..12 {
            let trial = p + step * alpha;
            if let Ok((rt, ft)) = self.residual(&trial)
                && rt.norm() < r.norm()
            {
                return Some((trial, rt, ft));
            }
            alpha *= 0.5;
        }
        None
    }
}

/// The geodesic of a converged flow, reparametrised by arclength.
fn finish<const N: usize>(
    sh: &Shooting<'_, N>,
    flow: &Flow<N>,
    iterations: usize,
    residual: f64,
) -> Geodesic<N> {
    let arm = sh.arm;
    let n = flow.q.len() - 1;
    let length = metric_norm(arm, &flow.q[0], &flow.qd[0]);
    let inv = if length > 0.0 { 1.0 / length } else { 0.0 };
    let range_dev = |q: &SVector<f64, N>, v: &SVector<f64, N>| {
        let nv = v.norm();
        match null_projector(&arm.jacobian(q)) {
            Some(p) if nv > 0.0 => (p * v).norm() / nv,
            _ => 0.0,
        }
    };
    let transversality = match sh.end_residuals(flow) {
        Ok((_, t)) => t.norm(),
        Err(_) => f64::NAN,
    };
    let mut energy_drift = 0.0f64;
    let mut g = Geodesic {
        start: sh.start,
        s: Vec::with_capacity(n + 1),
        q: Vec::with_capacity(n + 1),
        q_dot: Vec::with_capacity(n + 1),
        x: Vec::with_capacity(n + 1),
        length,
        iterations,
        residual,
        transversality,
        start_range_deviation: range_dev(&flow.q[0], &flow.qd[0]),
        end_range_deviation: range_dev(&flow.q[n], &flow.qd[n]),
        energy_drift: 0.0,
    };
    for i in 0..=n {
        let v = flow.qd[i] * inv;
        if length > 0.0 {
            energy_drift = energy_drift.max((arm.kinetic_energy(&flow.q[i], &v) - 0.5).abs());
        }
        g.s.push(length * i as f64 / n as f64);
        g.q.push(flow.q[i].into());
        g.q_dot.push(v.into());
        g.x.push(arm.endpoint(&flow.q[i]).into());
    }
    g.energy_drift = energy_drift;
    g
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::mechanics::arm::{paper_arm as arm, paper_q0 as q0};

    #[test]
    fn euler_equation_6_is_the_free_motion_of_eq_4() {
        // −Γ^k_ij q̇^i q̇^j equals q̈ of G q̈ + (½Ġ + S) q̇ = 0.
        let arm = arm();
        for (q, qd) in [
            (q0(), SVector::<f64, 4>::new(0.3, -0.7, 1.1, 2.0)),
            (
                SVector::<f64, 4>::new(0.4, 1.9, -0.6, 0.2),
                SVector::<f64, 4>::new(-1.0, 0.2, 0.5, -3.0),
            ),
        ] {
            let a = geodesic_acceleration(&arm, &q, &qd).unwrap();
            let b = arm.forward_dynamics(&q, &qd, &SVector::zeros()).unwrap();
            assert!((a - b).norm() < 1e-9 * (1.0 + b.norm()), "{a:?} vs {b:?}");
        }
    }

    #[test]
    fn bad_settings_are_typed_errors() {
        let arm = arm();
        let mut s = GeodesicSettings::new([0.0, 0.3]);
        s.steps = 1;
        assert!(
            shoot(&arm, &q0(), &s)
                .unwrap_err()
                .to_string()
                .contains("geodesic.steps")
        );
        let mut s = GeodesicSettings::new([0.0, 0.3]);
        s.tolerance = 0.0;
        assert!(
            shoot(&arm, &q0(), &s)
                .unwrap_err()
                .to_string()
                .contains("geodesic.tolerance")
        );
        let s = GeodesicSettings::new([f64::NAN, 0.3]);
        let e = shoot(&arm, &q0(), &s).unwrap_err().to_string();
        assert!(e.contains("geodesic.target.x") && e.contains("NaN"), "{e}");
        let s = GeodesicSettings::new([0.0, 0.8]);
        let e = shoot(&arm, &q0(), &s).unwrap_err();
        assert!(matches!(e, SimError::TargetOutsideWorkspace { .. }), "{e}");
        // One iteration is not enough from the first-order guess: a typed error, no hang.
        let mut s = GeodesicSettings::new([-0.025, 0.25]);
        s.max_iterations = 1;
        s.tolerance = 1e-15;
        let e = shoot(&arm, &q0(), &s).unwrap_err();
        assert!(matches!(e, SimError::NoConvergence { .. }), "{e}");
    }
}
