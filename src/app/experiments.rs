//! The paper's other experiments as app modes: what each one needs to run (a [`Job`]) and
//! what the canvas and plots show of it (an [`Outcome`]). Plain data and simulation calls,
//! no egui: the [`super::runner`] runs jobs off the UI thread, `crate::view::modes` turns
//! outcomes into scenes, `crate::ui::modes` edits the settings.

use std::sync::Arc;

use nalgebra::{SVector, Vector2};

use crate::sim::arm::Arm;
use crate::sim::contrast::{self, ContrastResult, ContrastSettings, NullSpaceTerm};
use crate::sim::geodesic::{self, Geodesic, GeodesicSettings, PathComparison};
use crate::sim::reach::{
    self, ReachProblem, ReachResult, ReachSettings, ReachSummary, arm_and_start,
};
use crate::sim::variability::{self, PerturbMode, VariabilityResult, VariabilitySettings};
use crate::sim::{Experiment, IdealSolution, PAPER_DOF, Settings, SimError, ideal_signal};

type Q = SVector<f64, PAPER_DOF>;

/// The app's reaching defaults: κ [N/m] and a smooth onset τ [s] of the spring, with
/// which the acceleration is double-peaked (speeding up, slowing down) and the speed
/// bell-shaped. τ = 0 is eq. (13) as written (the panel has a button for it).
pub const APP_REACH_STIFFNESS: f64 = 20.0;
pub const APP_REACH_RISE: f64 = 0.4;

/// The app's default perturbation of q(0) in the variability mode [deg]: larger than the
/// command line's, so that the different final postures can be told apart on the canvas.
pub const APP_SPREAD_DEG: f64 = 10.0;

/// What the app shows: the learning experiment or one of the others.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum Mode {
    /// The α-writing learning experiment (Sections 5–7).
    #[default]
    Learning,
    /// Reaching a point by the virtual spring-damper, eqs. (13)–(15).
    Reach,
    /// The geodesic from q(0) to N_P', eqs. (6), (18), (19).
    Geodesic,
    /// Perturbed initial postures, Section 8.
    Variability,
    /// Pseudo-inverse IK + computed torque, eqs. (9)–(10).
    Contrast,
}

impl Mode {
    pub const ALL: [Mode; 5] = [
        Mode::Learning,
        Mode::Reach,
        Mode::Geodesic,
        Mode::Variability,
        Mode::Contrast,
    ];

    /// The name on the mode picker.
    pub fn label(self) -> &'static str {
        match self {
            Mode::Learning => "Learning (α)",
            Mode::Reach => "Reaching",
            Mode::Geodesic => "Geodesic",
            Mode::Variability => "Variability",
            Mode::Contrast => "Contrast",
        }
    }

    /// The name in links (`mode=reach`).
    pub fn key(self) -> &'static str {
        match self {
            Mode::Learning => "learning",
            Mode::Reach => "reach",
            Mode::Geodesic => "geodesic",
            Mode::Variability => "variability",
            Mode::Contrast => "contrast",
        }
    }

    pub fn from_key(key: &str) -> Option<Mode> {
        Mode::ALL.into_iter().find(|m| m.key() == key)
    }

    /// One line on what the mode shows.
    pub fn blurb(self) -> &'static str {
        match self {
            Mode::Learning => {
                "A 4-joint arm learns to write α by task-space iterative learning \
                 (Arimoto, Sekimoto, Tahara 2010)."
            }
            Mode::Reach => {
                "Reaching a point by a virtual spring-damper, eqs. (13)–(15): a \
                 quasi-straight path, a bell-shaped speed, the energy law. Click the \
                 canvas to move the target."
            }
            Mode::Geodesic => {
                "The shortest curve from q(0) to N_P' = {q | x(q) = x_d} in the inertia \
                 metric (eqs. 6, 18), against the reaching motion. Click the canvas to \
                 move the target."
            }
            Mode::Variability => {
                "Section 8: perturbed initial postures, each learnt: the joint motions \
                 differ, the endpoint paths do not."
            }
            Mode::Contrast => {
                "Eqs. (9)–(10): pseudo-inverse IK with a performance index + computed \
                 torque, against the motion learnt without any index (q_d)."
            }
        }
    }
}

/// The null-space term of the contrast, as the panel offers it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NullSpaceChoice {
    /// ν = 0, minimum-norm joint velocity.
    #[default]
    None,
    /// ν = k (q(0) − q), stay near the start posture.
    Centre,
}

/// The settings of the contrast, as the panel edits them.
#[derive(Debug, Clone, PartialEq)]
pub struct ContrastOptions {
    pub null_space: NullSpaceChoice,
    /// k of ν = k (q(0) − q) [1/s].
    pub centre_gain: f64,
    /// ω of the computed-torque loop [rad/s].
    pub bandwidth: f64,
}

impl Default for ContrastOptions {
    fn default() -> Self {
        ContrastOptions {
            null_space: NullSpaceChoice::None,
            centre_gain: contrast::DEFAULT_CENTRE_GAIN,
            bandwidth: contrast::DEFAULT_BANDWIDTH,
        }
    }
}

impl ContrastOptions {
    pub fn settings(&self) -> ContrastSettings {
        ContrastSettings {
            null_space: match self.null_space {
                NullSpaceChoice::None => NullSpaceTerm::None,
                NullSpaceChoice::Centre => NullSpaceTerm::Centre {
                    gain: self.centre_gain,
                    centre: Vec::new(),
                },
            },
            bandwidth: self.bandwidth,
        }
    }
}

/// The settings of every mode but Learning (which edits [`Settings`] itself). Reaching and
/// the geodesic share the target and the reaching gains.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeSettings {
    pub reach: ReachSettings,
    pub geodesic_steps: usize,
    pub variability: VariabilitySettings,
    pub contrast: ContrastOptions,
}

impl ModeSettings {
    /// The defaults for the arm and gains of `s`; reaching with [`APP_REACH_STIFFNESS`]
    /// and [`APP_REACH_RISE`]. Variability starts with moves of
    /// [`APP_SPREAD_DEG`] along N_P (every case at the same start point), where the
    /// picture is clearest.
    pub fn new(s: &Settings) -> Self {
        ModeSettings {
            reach: ReachSettings {
                stiffness: APP_REACH_STIFFNESS,
                stiffness_rise: APP_REACH_RISE,
                ..ReachSettings::from_settings(s)
            },
            geodesic_steps: geodesic::DEFAULT_STEPS,
            variability: VariabilitySettings {
                mode: PerturbMode::Null,
                spread_deg: APP_SPREAD_DEG,
                ..VariabilitySettings::default()
            },
            contrast: ContrastOptions::default(),
        }
    }

    /// The job that runs `mode` (`None` for Learning, which has its own worker).
    pub fn job(&self, mode: Mode, settings: &Settings) -> Option<Job> {
        let settings = Box::new(settings.clone());
        match mode {
            Mode::Learning => None,
            Mode::Reach => Some(Job::Reach {
                settings,
                reach: self.reach.clone(),
            }),
            Mode::Geodesic => Some(Job::Geodesic {
                settings,
                reach: self.reach.clone(),
                steps: self.geodesic_steps,
            }),
            Mode::Variability => Some(Job::Variability {
                settings,
                variability: self.variability.clone(),
            }),
            Mode::Contrast => Some(Job::Contrast {
                settings,
                contrast: self.contrast.clone(),
            }),
        }
    }
}

/// One run of an experiment, with everything it needs.
#[derive(Debug, Clone, PartialEq)]
pub enum Job {
    Reach {
        settings: Box<Settings>,
        reach: ReachSettings,
    },
    Geodesic {
        settings: Box<Settings>,
        reach: ReachSettings,
        steps: usize,
    },
    Variability {
        settings: Box<Settings>,
        variability: VariabilitySettings,
    },
    Contrast {
        settings: Box<Settings>,
        contrast: ContrastOptions,
    },
}

impl Job {
    pub fn mode(&self) -> Mode {
        match self {
            Job::Reach { .. } => Mode::Reach,
            Job::Geodesic { .. } => Mode::Geodesic,
            Job::Variability { .. } => Mode::Variability,
            Job::Contrast { .. } => Mode::Contrast,
        }
    }

    /// Runs the experiment (tens of ms to about a second natively).
    pub fn run(&self) -> Result<Outcome, SimError> {
        Ok(match self {
            Job::Reach { settings, reach } => Outcome::Reach(Arc::new(run_reach(settings, reach)?)),
            Job::Geodesic {
                settings,
                reach,
                steps,
            } => Outcome::Geodesic(Arc::new(run_geodesic(settings, reach, *steps)?)),
            Job::Variability {
                settings,
                variability,
            } => Outcome::Variability(Arc::new(run_variability(settings, variability)?)),
            Job::Contrast { settings, contrast } => {
                Outcome::Contrast(Arc::new(run_contrast(settings, contrast)?))
            }
        })
    }
}

/// The result of a job.
#[derive(Debug, Clone)]
pub enum Outcome {
    Reach(Arc<ReachOutcome>),
    Geodesic(Arc<GeodesicOutcome>),
    Variability(Arc<VariabilityOutcome>),
    Contrast(Arc<ContrastOutcome>),
}

impl Outcome {
    pub fn mode(&self) -> Mode {
        match self {
            Outcome::Reach(_) => Mode::Reach,
            Outcome::Geodesic(_) => Mode::Geodesic,
            Outcome::Variability(_) => Mode::Variability,
            Outcome::Contrast(_) => Mode::Contrast,
        }
    }
}

/// A reaching movement and its numbers.
#[derive(Debug, Clone)]
pub struct ReachOutcome {
    pub arm: Arm<PAPER_DOF>,
    pub settings: ReachSettings,
    pub run: ReachResult<PAPER_DOF>,
    pub summary: ReachSummary,
}

impl ReachOutcome {
    /// E(0) − D(t) + W(t): what the energy law (15) says E(t) must be [J].
    pub fn energy_balance(&self) -> Vec<f64> {
        let e0 = self.run.energy.first().copied().unwrap_or(f64::NAN);
        self.run
            .dissipated
            .iter()
            .zip(&self.run.spring_work)
            .map(|(d, w)| e0 - d + w)
            .collect()
    }
}

/// The geodesic to N_P' and the reaching motion from the same q(0).
#[derive(Debug, Clone)]
pub struct GeodesicOutcome {
    pub arm: Arm<PAPER_DOF>,
    pub target: [f64; 2],
    pub q0: [f64; PAPER_DOF],
    pub geodesic: Geodesic<PAPER_DOF>,
    pub reach: ReachResult<PAPER_DOF>,
    pub reach_summary: ReachSummary,
    /// The endpoint path of the geodesic against the reaching path.
    pub comparison: PathComparison,
    /// ½ q̇ᵀ G q̇ along the geodesic (unit speed: ½ everywhere).
    pub kinetic_energy: Vec<f64>,
}

/// The variability experiment with each case's endpoint path.
#[derive(Debug, Clone)]
pub struct VariabilityOutcome {
    pub arm: Arm<PAPER_DOF>,
    pub result: VariabilityResult,
    /// Trial k's endpoint path of each case [m].
    pub endpoint_paths: Vec<Vec<[f64; 2]>>,
    /// Sample time [s].
    pub dt: f64,
}

/// The IK + computed-torque motion and the learnt (ideal) one.
#[derive(Debug, Clone)]
pub struct ContrastOutcome {
    pub experiment: Arc<Experiment<PAPER_DOF>>,
    pub result: ContrastResult<PAPER_DOF>,
    pub ideal: Option<Arc<IdealSolution<PAPER_DOF>>>,
    /// Jᵀ v_d(t) along q_d: the torque of the learnt motion's feedforward [N·m].
    pub ideal_torque: Vec<[f64; PAPER_DOF]>,
    /// Why there is no ideal motion, if there is none.
    pub ideal_error: Option<String>,
}

pub fn run_reach(settings: &Settings, rs: &ReachSettings) -> Result<ReachOutcome, SimError> {
    let (arm, q0) = arm_and_start::<PAPER_DOF>(settings)?;
    let run = ReachProblem::new(&arm, &q0, rs)?.run()?;
    let summary = run.summary();
    Ok(ReachOutcome {
        arm,
        settings: rs.clone(),
        run,
        summary,
    })
}

pub fn run_geodesic(
    settings: &Settings,
    rs: &ReachSettings,
    steps: usize,
) -> Result<GeodesicOutcome, SimError> {
    let (arm, q0) = arm_and_start::<PAPER_DOF>(settings)?;
    let reach = ReachProblem::new(&arm, &q0, rs)?.run()?;
    let reach_summary = reach.summary();
    let mut gs = GeodesicSettings::new(rs.target);
    gs.steps = steps;
    let g = geodesic::shoot(&arm, &q0, &gs)?;
    let comparison = geodesic::compare_paths(&g.x, &reach.x, 201);
    let kinetic_energy =
        g.q.iter()
            .zip(&g.q_dot)
            .map(|(q, v)| arm.kinetic_energy(&Q::from(*q), &Q::from(*v)))
            .collect();
    Ok(GeodesicOutcome {
        arm,
        target: rs.target,
        q0: q0.into(),
        geodesic: g,
        reach,
        reach_summary,
        comparison,
        kinetic_energy,
    })
}

pub fn run_variability(
    settings: &Settings,
    vs: &VariabilitySettings,
) -> Result<VariabilityOutcome, SimError> {
    let arm = Arm::<PAPER_DOF>::new(&settings.arm)?;
    let result = variability::run::<PAPER_DOF>(settings, vs)?;
    let endpoint_paths = result
        .trial_q
        .iter()
        .map(|case| {
            case.iter()
                .map(|q| {
                    let q: [f64; PAPER_DOF] =
                        std::array::from_fn(|k| q.get(k).copied().unwrap_or(0.0));
                    arm.endpoint(&Q::from(q)).into()
                })
                .collect()
        })
        .collect();
    Ok(VariabilityOutcome {
        arm,
        result,
        endpoint_paths,
        dt: settings.task.dt,
    })
}

pub fn run_contrast(
    settings: &Settings,
    options: &ContrastOptions,
) -> Result<ContrastOutcome, SimError> {
    let experiment = Arc::new(Experiment::<PAPER_DOF>::new(settings)?);
    let (ideal, ideal_error) = match ideal_signal(&experiment) {
        Ok(id) => (Some(Arc::new(id)), None),
        Err(e) => (None, Some(e.to_string())),
    };
    let result = contrast::run(&experiment, ideal.as_deref(), &options.settings())?;
    let arm = experiment.arm();
    let ideal_torque = ideal.as_ref().map_or_else(Vec::new, |id| {
        id.q.iter()
            .zip(&id.v)
            .map(|(q, v)| (arm.jacobian(&Q::from(*q)).transpose() * Vector2::from(*v)).into())
            .collect()
    });
    Ok(ContrastOutcome {
        experiment,
        result,
        ideal,
        ideal_torque,
        ideal_error,
    })
}

/// The straightness of a path between its ends (re-exported for the panels).
pub fn straightness(path: &[[f64; 2]]) -> f64 {
    match (path.first(), path.last()) {
        (Some(a), Some(b)) => reach::straightness(path, *a, *b),
        _ => f64::NAN,
    }
}

/// The settings kept by a mode, the last result and the last error.
#[derive(Debug, Clone, Default)]
pub struct ModeSlot {
    pub outcome: Option<Outcome>,
    /// The error of the last run, shown as a note; the previous outcome stays.
    pub error: Option<String>,
}

impl ModeSlot {
    /// Takes the result of a run: a success replaces the outcome and clears the error, a
    /// failure keeps the outcome and sets the error.
    pub fn accept(&mut self, result: Result<Outcome, SimError>) {
        match result {
            Ok(o) => {
                self.outcome = Some(o);
                self.error = None;
            }
            Err(e) => {
                self.error = Some(if self.outcome.is_some() {
                    format!("{e} (the previous result is shown)")
                } else {
                    e.to_string()
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::presets;

    #[test]
    fn mode_keys_round_trip() {
        for m in Mode::ALL {
            assert_eq!(Mode::from_key(m.key()), Some(m));
        }
        assert_eq!(Mode::from_key("nope"), None);
        assert_eq!(Mode::default(), Mode::Learning);
    }

    #[test]
    fn reach_job_obeys_the_energy_law() {
        let s = presets::paper();
        let ms = ModeSettings::new(&s);
        let Outcome::Reach(r) = ms.job(Mode::Reach, &s).unwrap().run().unwrap() else {
            panic!("not a reach outcome");
        };
        let balance = r.energy_balance();
        assert_eq!(balance.len(), r.run.energy.len());
        let worst = r
            .run
            .energy
            .iter()
            .zip(&balance)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= r.summary.energy_residual * 1.0001 + 1e-15,
            "{worst}"
        );
        assert!(r.summary.final_error < 1e-3);
    }

    #[test]
    fn a_failed_run_keeps_the_previous_outcome_and_shows_the_error() {
        let s = presets::paper();
        let mut ms = ModeSettings::new(&s);
        let mut slot = ModeSlot::default();
        slot.accept(ms.job(Mode::Reach, &s).unwrap().run());
        assert!(slot.outcome.is_some() && slot.error.is_none());
        ms.reach.target = [2.0, 2.0];
        slot.accept(ms.job(Mode::Reach, &s).unwrap().run());
        let e = slot.error.clone().expect("an error note");
        assert!(e.contains("reach.target"), "{e}");
        assert!(e.contains("previous result"), "{e}");
        let Some(Outcome::Reach(r)) = &slot.outcome else {
            panic!("the old outcome is gone");
        };
        assert_eq!(r.settings.target, reach::DEFAULT_TARGET);
        // A good run again clears the note.
        ms.reach.target = [0.0, 0.3];
        slot.accept(ms.job(Mode::Reach, &s).unwrap().run());
        assert!(slot.error.is_none());
    }

    #[test]
    fn geodesic_keeps_its_kinetic_energy_and_variability_has_a_path_per_case() {
        let s = presets::paper();
        let ms = ModeSettings::new(&s);
        let Outcome::Geodesic(g) = ms.job(Mode::Geodesic, &s).unwrap().run().unwrap() else {
            panic!("not a geodesic outcome");
        };
        assert!(g.kinetic_energy.iter().all(|e| (e - 0.5).abs() < 1e-6));
        assert!(g.comparison.max_distance.is_finite());
        let Outcome::Variability(v) = ms.job(Mode::Variability, &s).unwrap().run().unwrap() else {
            panic!("not a variability outcome");
        };
        assert_eq!(v.endpoint_paths.len(), ms.variability.cases);
        assert_eq!(v.endpoint_paths[0].len(), v.result.trial_q[0].len());
    }

    #[test]
    fn contrast_has_both_torques() {
        let s = presets::paper();
        let ms = ModeSettings::new(&s);
        let Outcome::Contrast(c) = ms.job(Mode::Contrast, &s).unwrap().run().unwrap() else {
            panic!("not a contrast outcome");
        };
        assert!(c.ideal.is_some());
        assert_eq!(c.ideal_torque.len(), c.ideal.as_ref().unwrap().q.len());
        assert_eq!(c.result.torque.len(), c.result.t.len());
    }
}
