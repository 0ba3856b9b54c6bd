//! The arm and its mechanics: everything about the n-link planar arm that does not depend
//! on a task. Imports nothing from `tools`, `task` or `paper`.
//!
//! | file | what |
//! |---|---|
//! | [`arm`] | parameters, validation, kinematics x(q), J, J̇q̇, σ_min(J) |
//! | [`trig`] | sin/cos of the absolute link angles θ = L q, angle addition for small steps |
//! | `lanes` | two f64 lanes (SSE2 on x86-64) for the four-link kernel |
//! | `linalg` | θ = L q and its relatives, Lᵀ M L; LDLᵀ (any N) and 2 × 2-block solves of H |
//! | [`dynamics`] | G(q), (½Ġ + S)q̇, Christoffel symbols (eq. (7)), forward dynamics (eq. (1)) |
//! | [`gravity`] | the vertical plane of Section 6: g(q), the split of eq. (47), compensation |
//! | [`integrate`] | fixed-step RK4 |
//! | [`spatial`] | the spatial 4-DOF writing arm of Sections 7–8 (proposed): x, 3 × 4 J, J̇q̇, G = blockdiag(G11, G_p), gravity |
//! | [`control`] | task-space PD + feedforward (eq. (45)), the constrained ideal motion (Section 4), the kernels and their dispatch |

pub mod arm;
pub mod control;
pub mod dynamics;
pub(crate) mod fused;
pub mod gravity;
pub mod integrate;
pub(crate) mod lanes;
pub(crate) mod linalg;
pub mod spatial;
pub mod trig;
