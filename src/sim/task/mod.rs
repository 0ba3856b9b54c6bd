//! The task: what the arm is asked to do, and the settings of an experiment. Imports the
//! mechanics and the tools, nothing from `paper`.
//!
//! | file | what |
//! |---|---|
//! | [`curve`] | x_d(t): the α of eqs. (43)–(44), user polylines, the minimum-jerk law |
//! | [`experiment`] | settings (presets) and their validation into an [`experiment::Experiment`]: the plant of eq. (45), Φ of eq. (41), x_d sampled for RK4 |
//! | [`handwriting`] | the handwriting task of Sections 7–8: settings, validation, the curve laid out on a surface |
//! | [`handwriting_presets`] | the built-in `handwriting-*` presets and handwriting preset files |
//! | [`presets`] | the built-in presets (Table 2, Section 6) and preset files |

pub mod curve;
pub mod experiment;
pub mod handwriting;
pub mod handwriting_presets;
pub mod presets;
