//! The world the controllers do not know: a true arm that differs from the model, noise on
//! what is measured, forces from outside, and the robust options of the learning law. Each
//! is a table of a preset (`[plant]`, `[noise]`, `[disturbance]`, `[learning]`); absent, the
//! run is the paper's, bit for bit.
//!
//! The true arm's error and the disturbance are written as specs in one grammar
//! ([`spec`]): `mass=+20%,com=-5%,length=[+1%,0,0,-1%],random=0.2` ([`plant`]) and
//! `const=1,0;curl=10;random=0.5` ([`disturbance`]), each read with `str::parse` and
//! written with `Display`, the same in a preset, on the command line and in the link.

pub mod disturbance;
pub mod limits;
pub mod plant;
pub mod spec;

use serde::{Deserialize, Serialize};

use crate::sim::error::{SimError, require_finite};
pub use disturbance::{DisturbanceSettings, ForceKind};
use limits::check_sigma;
pub use limits::{MAX_CURL, MAX_FORCE, MAX_NOISE_X, MAX_NOISE_X_DOT};
pub use plant::{ErrorKind, MAX_RELATIVE_ERROR, PlantError, PlantSettings, Scale};
pub use spec::SpecError;

/// `[noise]`: Gaussian noise on what the sensors measure, fresh at every sample of every
/// trial, drawn from `seed` and the trial's number.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSettings {
    /// σ of the measured endpoint position, per axis [m].
    #[serde(default)]
    pub x: f64,
    /// σ of the measured endpoint velocity, per axis [m/s].
    #[serde(default)]
    pub x_dot: f64,
    /// σ of the measured pressing force (handwriting) [N].
    #[serde(default)]
    pub force: f64,
    #[serde(default)]
    pub seed: u64,
}

impl NoiseSettings {
    pub fn is_off(&self) -> bool {
        self.x == 0.0 && self.x_dot == 0.0 && self.force == 0.0
    }

    /// Checks the standard deviations: finite, ≥ 0 and at most 0.1 m, 10 m/s, 100 N.
    pub fn check(&self) -> Result<(), SimError> {
        check_sigma("noise.x", self.x, MAX_NOISE_X, "at most 0.1 m")?;
        check_sigma("noise.x_dot", self.x_dot, MAX_NOISE_X_DOT, "at most 10 m/s")?;
        check_sigma("noise.force", self.force, MAX_FORCE, "at most 100 N")?;
        Ok(())
    }
}

/// `[learning]`: the robust options of the learning law, off by default (the paper's
/// eq. (41)): v_{k+1} = Q[(1 − γ) v_k − Φ Δẋ_k].
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LearningSettings {
    /// γ, the forgetting factor, 0 ≤ γ < 1 [–].
    #[serde(default)]
    pub forgetting: f64,
    /// The cut-off of a zero-phase low-pass Q-filter on the learned signal [Hz]; absent:
    /// no filter.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q_filter_hz: Option<f64>,
}

impl LearningSettings {
    pub fn is_paper(&self) -> bool {
        self.forgetting == 0.0 && self.q_filter_hz.is_none()
    }

    /// Checks γ ∈ [0, 1) and a cut-off between 0 and the Nyquist frequency 1/(2 dt).
    pub fn check(&self, dt: f64) -> Result<(), SimError> {
        let g = require_finite("learning.forgetting", self.forgetting)?;
        if !(0.0..1.0).contains(&g) {
            return Err(SimError::invalid(
                "learning.forgetting",
                g,
                "γ must lie in [0, 1)",
            ));
        }
        if let Some(hz) = self.q_filter_hz {
            let hz = crate::sim::error::require_positive("learning.q_filter_hz", hz)?;
            if hz >= 0.5 / dt {
                return Err(SimError::invalid(
                    "learning.q_filter_hz",
                    hz,
                    "must be below the Nyquist frequency 1/(2 dt)",
                ));
            }
        }
        Ok(())
    }
}
