//! The world of one trial when it is not the paper's: the noise the sensors add at every
//! sample, the force from outside, and which kernel integrates the true arm.
//!
//! Noise on the measured x and ẋ enters the PD loop as κ n_x + ζ1 √κ n_ẋ, so the loop is
//! the paper's with a changed feedforward: v − κ n_x − ζ1 √κ n_ẋ (between samples linearly
//! interpolated, as v is). A constant force on the endpoint is, through Jᵀ, a change of the
//! feedforward too, as long as the controller's Jacobian is the arm's. Link-length errors
//! and the velocity-dependent curl field need the kernel of
//! [`crate::sim::mechanics::control::truth`].

use nalgebra::Vector2;

use crate::sim::mechanics::control::truth::TrueKernel;
use crate::sim::task::setup::Setup;
use crate::sim::tools::random::XorShift;

/// The streams of [`XorShift::stream`] the world draws from.
const NOISE: u64 = 1;
const FORCE: u64 = 2;

/// What one trial meets besides the model: drawn from the settings' seeds and the
/// trial's number.
#[derive(Debug, Clone, Default)]
pub struct TrialWorld {
    /// Noise on the measured x and ẋ at each sample (empty: none) [m], [m/s].
    pub noise_x: Vec<Vector2<f64>>,
    pub noise_x_dot: Vec<Vector2<f64>>,
    /// The constant force on the endpoint this trial: the repeating one plus this trial's
    /// random draw [N].
    pub force: Vector2<f64>,
}

impl TrialWorld {
    /// The world of trial `trial` (from 1); `None` in the paper's world.
    pub fn draw<const N: usize>(exp: &Setup<N>, trial: usize) -> Option<Self> {
        let s = &exp.settings;
        if s.is_paper_world() {
            return None;
        }
        let mut w = TrialWorld {
            force: force_of(exp, trial),
            ..TrialWorld::default()
        };
        let noise = &s.noise;
        if noise.x > 0.0 || noise.x_dot > 0.0 {
            let mut rng = XorShift::stream(noise.seed, NOISE, trial as u64);
            let (sx, sv) = (noise.x, noise.x_dot);
            let n = exp.steps + 1;
            w.noise_x.reserve(n);
            w.noise_x_dot.reserve(n);
            for _ in 0..n {
                let (a, b) = rng.normal_pair();
                let (c, d) = rng.normal_pair();
                let x = Vector2::new(a, b) * sx;
                let v = Vector2::new(c, d) * sv;
                w.noise_x.push(x);
                w.noise_x_dot.push(v);
            }
        }
        Some(w)
    }

    /// The noise on ẋ at sample i (zero without).
    pub fn x_dot_noise(&self, i: usize) -> Vector2<f64> {
        self.noise_x_dot.get(i).copied().unwrap_or_default()
    }

    /// The noise on x at sample i (zero without).
    pub fn x_noise(&self, i: usize) -> Vector2<f64> {
        self.noise_x.get(i).copied().unwrap_or_default()
    }

    /// The kernel of the true arm when the feedforward cannot stand for the difference
    /// (see the module documentation); `None`: the ordinary kernels, on
    /// [`Setup::simulated`].
    pub(crate) fn true_kernel<'a, const N: usize>(
        &self,
        exp: &'a Setup<N>,
    ) -> Option<TrueKernel<'a, N>> {
        repeating_kernel(exp).map(|k| TrueKernel {
            force: self.force,
            ..k
        })
    }

    /// The feedforward the loop applies for the learned `v`: the noise of the measurement
    /// taken in, and the force when no kernel of its own carries it.
    pub fn applied<const N: usize>(&self, exp: &Setup<N>, v: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
        let kappa = exp.pd.stiffness;
        let kd = exp.pd.damping_gain();
        let force = if repeating_kernel(exp).is_some() {
            Vector2::zeros()
        } else {
            self.force
        };
        v.iter()
            .enumerate()
            .map(|(i, v)| v + force - self.x_noise(i) * kappa - self.x_dot_noise(i) * kd)
            .collect()
    }
}

/// The constant force on the endpoint in trial `trial` (from 1): the repeating one plus the
/// trial's random draw [N]. [`TrialWorld::draw`]'s force, without drawing its noise.
pub fn force_of<const N: usize>(exp: &Setup<N>, trial: usize) -> Vector2<f64> {
    let d = &exp.settings.disturbance;
    let mut force = Vector2::from(d.constant);
    if d.random > 0.0 {
        let mut rng = XorShift::stream(d.seed, FORCE, trial as u64);
        force += Vector2::new(rng.normal(), rng.normal()) * d.random;
    }
    force
}

/// The true arm's kernel with the disturbances that repeat every trial, when the ordinary
/// kernels cannot carry them: lengths that differ from the model's, or a curl field. With
/// `constant_alone`, a constant force is reason enough (the ideal signal must take it in,
/// where a trial carries it in its feedforward).
fn kernel_for<const N: usize>(exp: &Setup<N>, constant_alone: bool) -> Option<TrueKernel<'_, N>> {
    let d = &exp.settings.disturbance;
    let control_lengths = exp.truth.as_ref().and_then(|t| t.control_lengths);
    let needed =
        control_lengths.is_some() || d.curl != 0.0 || (constant_alone && d.constant != [0.0; 2]);
    needed.then(|| TrueKernel {
        plant: exp.simulated(),
        control_lengths,
        force: Vector2::from(d.constant),
        curl: d.curl,
    })
}

/// The kernel of a trial of the true arm (see [`kernel_for`]); `None`: the ordinary ones.
pub(crate) fn repeating_kernel<const N: usize>(exp: &Setup<N>) -> Option<TrueKernel<'_, N>> {
    kernel_for(exp, false)
}

/// The kernel of the true arm's ideal signal (see [`kernel_for`]); `None`: the ordinary
/// ones on [`Setup::simulated`].
pub(crate) fn ideal_kernel<const N: usize>(exp: &Setup<N>) -> Option<TrueKernel<'_, N>> {
    kernel_for(exp, true)
}
