//! The arm a comparison (`paper::compare`) runs on: the paper's planar arm, or an arm from
//! a robot description (`paper::chain`). Per seed it gives ILC's trials (a learning
//! session, every trial one rollout) and the reward learners' rollouts (a
//! [`reward::Arena`](Arena)); the learners and the curves do not know which arm it is.

use std::sync::Arc;

use crate::sim::error::SimError;
use crate::sim::paper::chain::rollout::ChainArena;
use crate::sim::paper::chain::{ChainRecord, ChainSession};
use crate::sim::paper::reward::{Arena, Basis, Plane, Rollout};
use crate::sim::paper::session::Session;
use crate::sim::task::chain::{ChainSettings, ChainSetup};
use crate::sim::task::settings::Settings;
use crate::sim::task::setup::Setup;

/// A learning session as ILC's track of the comparison.
pub trait IlcTrials: Send {
    fn trial_count(&self) -> usize;
    /// Runs the next trial: its true RMS endpoint error [m] and its path in the plane
    /// (empty on an arm from a file).
    fn trial(&mut self) -> Result<(f64, &[[f64; 2]]), SimError>;
}

impl IlcTrials for Session<4> {
    fn trial_count(&self) -> usize {
        Session::trial_count(self)
    }

    fn trial(&mut self) -> Result<(f64, &[[f64; 2]]), SimError> {
        let rms = self.step()?.metrics.rms_pos_err;
        Ok((rms, self.records().last().map_or(&[][..], |r| &r.x[..])))
    }
}

impl IlcTrials for ChainSession {
    fn trial_count(&self) -> usize {
        ChainSession::trial_count(self)
    }

    fn trial(&mut self) -> Result<(f64, &[[f64; 2]]), SimError> {
        let rec: Arc<ChainRecord> = self.step()?;
        Ok((rec.metrics.rms_pos_err, &[]))
    }
}

/// The rollouts of the planar arm, owning its setup and basis.
struct PlaneArena {
    exp: Arc<Setup<4>>,
    basis: Arc<Basis>,
}

impl Arena for PlaneArena {
    fn basis(&self) -> &Basis {
        &self.basis
    }

    fn dims(&self) -> usize {
        2
    }

    fn rollout(&self, w: &[f64], index: usize) -> Result<Rollout, SimError> {
        Plane {
            exp: &self.exp,
            basis: &self.basis,
        }
        .rollout(w, index)
    }

    fn errors(&self, w: &[f64], index: usize) -> Result<Vec<f64>, SimError> {
        Plane {
            exp: &self.exp,
            basis: &self.basis,
        }
        .errors(w, index)
    }
}

/// What a failure says of the force on the arm: whether one acts, whether it is drawn
/// anew every trial, its description and its seed.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceNote {
    pub acts: bool,
    pub random: bool,
    pub text: String,
    pub seed: u64,
}

/// The arm of a comparison, seed by seed (seed 0 is the settings as given; seed s moves
/// the world's seeds, noise and random force, by s).
pub trait Subject {
    /// The task's axes (2 in a plane, 3 in space).
    fn dims(&self) -> usize;
    /// The world draws something at random in each trial (noise, a random force).
    fn random(&self) -> bool;
    /// The basis of `count` functions at the task's samples, over ILC's first feedforward.
    fn basis(&self, count: usize) -> Result<Basis, SimError>;
    /// ILC's session of seed `seed`.
    fn ilc(&mut self, seed: usize) -> Result<Box<dyn IlcTrials>, SimError>;
    /// The rollouts of seed `seed` in `basis`.
    fn arena(&self, seed: usize, basis: Arc<Basis>) -> Result<Box<dyn Arena + Send>, SimError>;
    /// The force of seed `seed`, for the notes of a failure.
    fn force(&self, seed: usize) -> ForceNote;
    /// The basis fit of `basis`: the ideal signal v_d fitted in force, its weights and
    /// its rollout (uncounted, seed 0's world, the world's draws of index 0); `None`
    /// without an ideal signal.
    fn basis_fit(&self, basis: &Arc<Basis>) -> Option<Result<(Vec<f64>, Rollout), SimError>>;
}

/// The world draws something at random in each trial (noise, a random force).
pub fn world_is_random(s: &Settings) -> bool {
    s.noise.x > 0.0 || s.noise.x_dot > 0.0 || s.disturbance.random > 0.0
}

/// The world of an arm from a file draws something at random in each trial.
pub fn chain_world_is_random(s: &ChainSettings) -> bool {
    s.noise.x > 0.0 || s.noise.x_dot > 0.0 || s.disturbance.random > 0.0
}

/// The settings of seed `s` (from 0): the world's noise and random force drawn anew.
fn seeded(base: &Settings, s: usize) -> Settings {
    let mut settings = base.clone();
    move_seeds(&mut settings.noise.seed, &mut settings.disturbance.seed, s);
    settings
}

/// The world's seeds, the noise's and the random force's, moved by `s`.
fn move_seeds(noise: &mut u64, force: &mut u64, s: usize) {
    *noise = noise.wrapping_add(s as u64);
    *force = force.wrapping_add(s as u64);
}

/// The paper's planar arm.
pub struct PlanarSubject {
    pub base: Settings,
    /// Seed 0's setup.
    pub exp: Arc<Setup<4>>,
    /// Seed 0's session, its ideal signal computed once (taken by ILC's first seed).
    pub session0: Option<Session<4>>,
}

impl PlanarSubject {
    pub fn new(base: &Settings) -> Result<Self, SimError> {
        let exp = Arc::new(Setup::<4>::new(base)?);
        let session0 = Session::from_setup(exp.clone());
        Ok(PlanarSubject {
            base: base.clone(),
            exp,
            session0: Some(session0),
        })
    }

    fn setup(&self, seed: usize) -> Result<Arc<Setup<4>>, SimError> {
        if seed == 0 {
            Ok(self.exp.clone())
        } else {
            Ok(Arc::new(Setup::<4>::new(&seeded(&self.base, seed))?))
        }
    }
}

impl Subject for PlanarSubject {
    fn dims(&self) -> usize {
        2
    }

    fn random(&self) -> bool {
        world_is_random(&self.base)
    }

    fn basis(&self, count: usize) -> Result<Basis, SimError> {
        Basis::new(&self.exp, count)
    }

    fn ilc(&mut self, seed: usize) -> Result<Box<dyn IlcTrials>, SimError> {
        let exp = self.setup(seed)?;
        Ok(Box::new(match self.session0.take() {
            Some(s) if seed == 0 => s.with_record_limit(2),
            _ => Session::from_setup(exp).with_record_limit(2),
        }))
    }

    fn arena(&self, seed: usize, basis: Arc<Basis>) -> Result<Box<dyn Arena + Send>, SimError> {
        Ok(Box::new(PlaneArena {
            exp: self.setup(seed)?,
            basis,
        }))
    }

    fn force(&self, seed: usize) -> ForceNote {
        let d = &seeded(&self.base, seed).disturbance;
        ForceNote {
            acts: !d.is_off(),
            random: d.random > 0.0,
            text: d.to_string(),
            seed: d.seed,
        }
    }

    fn basis_fit(&self, basis: &Arc<Basis>) -> Option<Result<(Vec<f64>, Rollout), SimError>> {
        let ideal = match &self.session0 {
            Some(s) => s.ideal().ok().cloned(),
            None => Session::from_setup(self.exp.clone()).ideal().ok().cloned(),
        }?;
        let plane = Plane {
            exp: &self.exp,
            basis,
        };
        Some(
            basis
                .fit(&ideal.v)
                .and_then(|w| plane.rollout(&w, 0).map(|r| (w, r))),
        )
    }
}

/// The chain's settings of seed `s`: the world's noise and random force drawn anew.
fn chain_seeded(base: &ChainSettings, s: usize) -> ChainSettings {
    let mut settings = base.clone();
    move_seeds(&mut settings.noise.seed, &mut settings.disturbance.seed, s);
    settings
}

/// An arm from a robot description.
pub struct ChainSubject {
    /// Seed 0's session (its setup, its ideal signal computed once).
    pub session0: ChainSession,
    /// The reduced model, read once and shared by every seed's setup.
    model: Arc<crate::sim::robot::model::Model>,
}

impl ChainSubject {
    pub fn new(setup: Arc<ChainSetup>) -> Self {
        let model = setup.model.clone();
        ChainSubject {
            session0: ChainSession::from_setup(setup),
            model,
        }
    }

    pub fn setup(&self) -> &Arc<ChainSetup> {
        self.session0.setup()
    }

    /// Seed `seed`'s setup: the same model (already read and reduced), its world's seeds
    /// moved.
    fn seeded_setup(&self, seed: usize) -> Result<Arc<ChainSetup>, SimError> {
        if seed == 0 {
            return Ok(self.setup().clone());
        }
        let s = chain_seeded(&self.setup().settings, seed);
        Ok(Arc::new(ChainSetup::with_model(&s, (*self.model).clone())?))
    }
}

impl Subject for ChainSubject {
    fn dims(&self) -> usize {
        self.setup().space.dims
    }

    fn random(&self) -> bool {
        chain_world_is_random(&self.setup().settings)
    }

    fn basis(&self, count: usize) -> Result<Basis, SimError> {
        ChainArena::basis_of(self.setup(), count)
    }

    fn ilc(&mut self, seed: usize) -> Result<Box<dyn IlcTrials>, SimError> {
        let session = if seed == 0 {
            self.session0.clone()
        } else {
            ChainSession::from_setup(self.seeded_setup(seed)?)
        };
        Ok(Box::new(session.with_record_limit(2)))
    }

    fn arena(&self, seed: usize, basis: Arc<Basis>) -> Result<Box<dyn Arena + Send>, SimError> {
        Ok(Box::new(ChainArena::new(self.seeded_setup(seed)?, basis)))
    }

    fn force(&self, seed: usize) -> ForceNote {
        let d = &chain_seeded(&self.setup().settings, seed).disturbance;
        ForceNote {
            acts: !d.is_off(),
            random: d.random > 0.0,
            text: format!(
                "constant [{}, {}, {}] N, random σ {} N",
                d.constant[0], d.constant[1], d.constant[2], d.random
            ),
            seed: d.seed,
        }
    }

    fn basis_fit(&self, basis: &Arc<Basis>) -> Option<Result<(Vec<f64>, Rollout), SimError>> {
        let ideal = self.session0.ideal().ok()?;
        let arena = ChainArena::new(self.setup().clone(), basis.clone());
        Some(
            arena
                .fit(ideal)
                .and_then(|w| arena.rollout(&w, 0).map(|r| (w, r))),
        )
    }
}
