//! The simulation core: the paper's mathematics, with no graphics dependency.
//!
//! | file | what |
//! |---|---|
//! | [`arm`] | n-link planar arm: parameters, validation, kinematics, J, J̇q̇ |
//! | [`dynamics`] | G(q), (½Ġ + S)q̇, Christoffel symbols (eq. 7), forward dynamics |
//! | [`curve`] | x_d(t): the α of eqs. (43)–(44), user polylines |
//! | [`control`] | task-space PD + feedforward (eq. 45), the constrained ideal motion |
//! | [`gravity`] | the vertical plane of Section 6: g(q), the split of eq. (47), compensation |
//! | [`integrate`] | fixed-step RK4 |
//! | `lanes` | two f64 lanes (SSE2 on x86-64) for the four-link kernel |
//! | [`ideal`] | v_d(t), q_d(t) of Section 4 |
//! | [`ilc`] | the learning update (eq. 41), trial records, sessions |
//! | [`experiment`] | settings (presets) and their validation |
//! | [`presets`] | the built-in presets |
//! | [`reach`] | reaching by the virtual spring-damper, eqs. (13)–(15) |
//! | [`geodesic`] | geodesics of the inertia metric to N_P', eqs. (6), (18)–(19) |
//! | [`variability`] | perturbed initial postures, Section 8 |
//! | [`contrast`] | pseudo-inverse IK + computed torque, eqs. (9)–(10) |

pub mod arm;
pub mod contrast;
pub mod control;
pub mod curve;
pub mod dynamics;
pub mod error;
pub mod experiment;
pub mod geodesic;
pub mod gravity;
pub mod ideal;
pub mod ilc;
pub mod integrate;
pub(crate) mod lanes;
pub mod presets;
pub mod reach;
pub mod variability;

pub use arm::{Arm, Arm4, ArmParams};
pub use error::SimError;
pub use experiment::{Anchor, Experiment, Gains, LearningGain, Settings, TaskSettings};
pub use ideal::{IdealSolution, ideal_signal};
pub use ilc::{MAX_TRIALS, Session, TrialMetrics, TrialRecord};

/// The paper's arm has four joints.
pub const PAPER_DOF: usize = 4;
/// A session of the paper's arm.
pub type Session4 = Session<PAPER_DOF>;

/// Fixtures shared by the unit tests of the sim modules.
#[cfg(test)]
pub(crate) mod test_support {
    use nalgebra::SVector;

    use super::Arm;
    use super::arm::paper_arm_params;

    /// The reconstructed Table 1 arm.
    pub fn paper_arm() -> Arm<4> {
        Arm::new(&paper_arm_params()).expect("the paper arm is valid")
    }

    /// q(0) of Table 2 [rad].
    pub fn paper_q0() -> SVector<f64, 4> {
        SVector::<f64, 4>::new(21.02, 75.47, 44.20, 64.87).map(f64::to_radians)
    }
}
