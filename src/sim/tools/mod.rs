//! Tools the paper's experiments share, built on the mechanics only.
//!
//! | file | what |
//! |---|---|
//! | [`manifold`] | the posture manifold around N_P: ‖v‖_G, J⁺, I − J⁺J (eqs. (9), (19), (23)), a basis of ker J (W of eq. (22)), Newton projection onto the fibre (eq. (17)), straight-line Riemannian lengths |
//! | [`paths`] | endpoint paths: length, straightness, resampling by arclength, comparison, peaks of profiles |
//! | [`cmaes`] | CMA-ES (Hansen's tutorial): ask/tell, full covariance, CSA; test functions |
//! | [`random`] | seeded xorshift64*: uniform, normal, unit vectors |
//! | [`surface`] | writing surfaces φ(x) = 0 (plane, sphere, cylinder): φ, ∇φ, Hessian, a chart (u, v) ↦ X with its derivatives (Section 7) |
//! | [`filter`] | a zero-phase low-pass (Butterworth, forwards and backwards): the Q-filter of learning |
//! | [`parallel`] | independent work over many items: on all cores natively, in order in the browser |
//! | [`shard`] | a share K/N of independent work, for many machines |
//! | [`checks`] | a posture in degrees, a target inside the workspace, a state at time t |

pub mod checks;
pub mod cmaes;
pub mod filter;
pub mod manifold;
pub mod parallel;
pub mod paths;
pub mod random;
pub mod shard;
pub mod surface;
