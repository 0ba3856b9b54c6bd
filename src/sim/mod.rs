//! The simulation core: the paper's mathematics, with no graphics dependency.
//!
//! Four groups, each importing only the ones above it (no import cycles):
//!
//! | group | file | what |
//! |---|---|---|
//! | [`mechanics`] | [`arm`] | n-link planar arm: parameters, validation, kinematics, J, J̇q̇ |
//! | | `trig` | sin/cos of the link angles, angle addition for small steps |
//! | | `lanes` | two f64 lanes (SSE2 on x86-64) for the four-link kernel |
//! | | `linalg` | θ = L q and relatives, LDLᵀ and 2 × 2-block solves of H |
//! | | [`dynamics`] | G(q), (½Ġ + S)q̇, Christoffel symbols (eq. (7)), forward dynamics |
//! | | `gravity` | the vertical plane of Section 6: g(q), the split of eq. (47), compensation |
//! | | [`integrate`] | fixed-step RK4 |
//! | | [`control`] | task-space PD + feedforward (eq. (45)), the constrained ideal motion; kernels and their dispatch |
//! | [`tools`] | `manifold` | ‖v‖_G, J⁺, I − J⁺J, ker J, projection onto a fibre N_P |
//! | | `paths` | path length, straightness, resampling, comparison, peaks |
//! | | `random` | seeded xorshift64* |
//! | | `checks` | postures in degrees, targets, states at time t |
//! | [`task`] | [`curve`] | x_d(t): the α of eqs. (43)–(44), user polylines |
//! | | `strokes`, `letters`, `svg`, `spec` | written curves with pen lifts, words, SVG paths; the preset's `[task.curve]` |
//! | | [`experiment`] | settings (presets) and their validation |
//! | | [`presets`] | the built-in presets |
//! | [`paper`] | [`ideal`] | v_d(t), q_d(t) of Section 4 |
//! | | [`ilc`] | the learning update (eq. (41)), trial records |
//! | | `session` | a learning session and its history |
//! | | `gravity_report` | Section 6: gravity against the horizontal plane |
//! | | [`reach`] | reaching by the virtual spring-damper, eqs. (13)–(15) |
//! | | [`geodesic`] | geodesics of the inertia metric to N_P', eqs. (6), (18)–(19) |
//! | | [`variability`] | perturbed initial postures, Section 8 |
//! | | [`contrast`] | pseudo-inverse IK + computed torque, eqs. (9)–(10) |
//!
//! `mechanics` imports nothing from the other groups; `tools` only `mechanics`; `task`
//! `mechanics` and `tools`; `paper` all three. [`error`] is shared by all.
//!
//! The modules are also re-exported here under their short names (`sim::reach`,
//! `sim::arm`, …): that is the public face the rest of the crate uses. [`gravity`] joins
//! the model (`mechanics::gravity`) and the report (`paper::gravity_report`).

pub mod error;
pub mod mechanics;
pub mod paper;
pub mod task;
pub mod tools;

pub use mechanics::{arm, control, dynamics, integrate};
pub use paper::{contrast, geodesic, ideal, ilc, reach, variability};
pub use task::{curve, experiment, letters, presets, spec, strokes, svg, written};

/// Gravity, Section 6: the model ([`mechanics::gravity`]) and the report
/// ([`paper::gravity_report`]) under the one name `sim::gravity`.
pub mod gravity {
    pub use super::mechanics::gravity::*;
    pub use super::paper::gravity_report::{GravityReport, report};
}

pub use arm::{Arm, Arm4, ArmParams};
pub use error::SimError;
pub use experiment::{Anchor, Experiment, Gains, LearningGain, Settings, TaskSettings};
pub use ideal::{IdealSolution, ideal_signal};
pub use ilc::{MAX_TRIALS, TrialMetrics, TrialRecord};
pub use paper::session::Session;

/// The paper's arm has four joints.
pub const PAPER_DOF: usize = 4;
/// A session of the paper's arm.
pub type Session4 = Session<PAPER_DOF>;

/// Fixtures shared by the unit tests of the sim modules.
#[cfg(test)]
pub(crate) mod test_support;
