//! The inverse kinematics of eq. (9), resolved rate with a null-space term:
//! `q̇_ik = J⁺(q) ẋ_d + (I − J⁺J) ν(q)`, integrated by RK4 from q⁰ on the half-step grid,
//! with q̈_ik the derivative of the right-hand side along the flow (central differences).

use nalgebra::{SMatrix, SVector, Vector2};
use serde::{Deserialize, Serialize};

use crate::sim::error::{SimError, require_finite};
use crate::sim::mechanics::control::MIN_SIGMA_J;
use crate::sim::task::curve::CurvePoint;
use crate::sim::task::setup::Setup;
use crate::sim::tools::manifold::pseudo_inverse;

/// Default gain k of the joint-centring term [1/s].
pub const DEFAULT_CENTRE_GAIN: f64 = 5.0;
/// Time offset of the central difference for q̈_ik [s].
const DIFF_STEP: f64 = 1e-5;

/// The null-space velocity ν of eq. (9).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum NullSpaceTerm {
    /// ν = 0: the minimum-norm joint velocity, q̇ ∈ range Jᵀ.
    #[default]
    None,
    /// ν = k (q_c − q), the gradient of the index −½ k ‖q_c − q‖²: stay near q_c.
    Centre {
        /// k [1/s].
        gain: f64,
        /// q_c [rad]; empty means q⁰ (stay near the start posture).
        centre: Vec<f64>,
    },
}

impl NullSpaceTerm {
    /// The joint-centring term with the default gain, centred on q⁰.
    pub fn centre() -> Self {
        NullSpaceTerm::Centre {
            gain: DEFAULT_CENTRE_GAIN,
            centre: Vec::new(),
        }
    }
}

/// A validated ν(q).
#[derive(Debug, Clone, Copy)]
enum Nu<const N: usize> {
    Zero,
    Centre { gain: f64, centre: SVector<f64, N> },
}

impl<const N: usize> Nu<N> {
    fn new(term: &NullSpaceTerm, q0: &SVector<f64, N>) -> Result<Self, SimError> {
        match term {
            NullSpaceTerm::None => Ok(Nu::Zero),
            NullSpaceTerm::Centre { gain, centre } => {
                let gain = require_finite("contrast.null_space.gain", *gain)?;
                if gain < 0.0 {
                    return Err(SimError::invalid(
                        "contrast.null_space.gain",
                        gain,
                        "must not be negative",
                    ));
                }
                let c = if centre.is_empty() {
                    *q0
                } else if centre.len() != N {
                    return Err(SimError::WrongLength {
                        field: "contrast.null_space.centre".into(),
                        got: centre.len(),
                        expected: N,
                    });
                } else {
                    let mut c = SVector::<f64, N>::zeros();
                    for (i, v) in centre.iter().enumerate() {
                        c[i] = require_finite(&format!("contrast.null_space.centre[{i}]"), *v)?;
                    }
                    c
                };
                Ok(Nu::Centre { gain, centre: c })
            }
        }
    }

    fn eval(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        match self {
            Nu::Zero => SVector::zeros(),
            Nu::Centre { gain, centre } => (centre - q) * *gain,
        }
    }
}

/// The IK joint path on the half-step grid t_j = j·dt/2, j = 0..=2·steps.
#[derive(Debug, Clone, PartialEq)]
pub struct IkPath<const N: usize> {
    pub t: Vec<f64>,
    /// q_ik(t_j) [rad].
    pub q: Vec<SVector<f64, N>>,
    /// q̇_ik(t_j), eq. (9) [rad/s].
    pub q_dot: Vec<SVector<f64, N>>,
    /// q̈_ik(t_j) [rad/s²].
    pub q_ddot: Vec<SVector<f64, N>>,
    /// x_d(t_j) (the curve through the arm's start point) [m].
    pub x_d: Vec<Vector2<f64>>,
}

/// The curve the arm is asked to follow, shifted (if `anchor = "curve"`) to start at
/// x(q⁰), as the ideal signal is.
fn target<const N: usize>(exp: &Setup<N>, t: f64) -> CurvePoint {
    let offset = exp.arm().endpoint(&exp.q0) - exp.curve.eval(0.0).x;
    let p = exp.curve.eval(t);
    CurvePoint {
        x: p.x + offset,
        ..p
    }
}

/// The right-hand side of eq. (9) at time t.
fn ik_rate<const N: usize>(
    exp: &Setup<N>,
    nu: &Nu<N>,
    t: f64,
    q: &SVector<f64, N>,
) -> Result<SVector<f64, N>, SimError> {
    let arm = exp.arm();
    let j = arm.jacobian(q);
    let sigma_min = arm.jacobian_sigma_min(q);
    if sigma_min.is_nan() || sigma_min < MIN_SIGMA_J {
        return Err(SimError::SingularJacobian {
            t,
            sigma_min,
            limit: MIN_SIGMA_J,
        });
    }
    let jp: SMatrix<f64, N, 2> = pseudo_inverse(&j).ok_or(SimError::SingularJacobian {
        t,
        sigma_min,
        limit: MIN_SIGMA_J,
    })?;
    let xd = target(exp, t).xd;
    let v = nu.eval(q);
    Ok(jp * xd + (v - jp * (j * v)))
}

/// Integrates eq. (9) by RK4 on the half-step grid of the experiment.
pub fn resolved_rate_ik<const N: usize>(
    exp: &Setup<N>,
    term: &NullSpaceTerm,
) -> Result<IkPath<N>, SimError> {
    let nu = Nu::new(term, &exp.q0)?;
    let n = 2 * exp.steps;
    let h = 0.5 * exp.dt;
    let mut path = IkPath {
        t: Vec::with_capacity(n + 1),
        q: Vec::with_capacity(n + 1),
        q_dot: Vec::with_capacity(n + 1),
        q_ddot: Vec::with_capacity(n + 1),
        x_d: Vec::with_capacity(n + 1),
    };
    let mut q = exp.q0;
    for j in 0..=n {
        let t = j as f64 * h;
        if !q.iter().all(|v| v.is_finite()) {
            return Err(SimError::Diverged {
                t,
                what: "the IK joint path is not finite".into(),
            });
        }
        let f = ik_rate(exp, &nu, t, &q)?;
        // q̈ = ∂f/∂t + ∂f/∂q f, the derivative along the flow, by central differences.
        let e = DIFF_STEP;
        let fp = ik_rate(exp, &nu, t + e, &(q + f * e))?;
        let fm = ik_rate(exp, &nu, t - e, &(q - f * e))?;
        path.t.push(t);
        path.q.push(q);
        path.q_dot.push(f);
        path.q_ddot.push((fp - fm) / (2.0 * e));
        path.x_d.push(target(exp, t).x);
        if j == n {
            break;
        }
        let k1 = f;
        let k2 = ik_rate(exp, &nu, t + 0.5 * h, &(q + k1 * (0.5 * h)))?;
        let k3 = ik_rate(exp, &nu, t + 0.5 * h, &(q + k2 * (0.5 * h)))?;
        let k4 = ik_rate(exp, &nu, t + h, &(q + k3 * h))?;
        q += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
    }
    Ok(path)
}
