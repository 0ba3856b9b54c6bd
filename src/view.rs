//! From simulation results to a [`Scene`]: the main canvas of the app, of `bernstein
//! screenshot` and of the screenshot tests (the paper's Fig. 5 view).
//!
//! It turns simulation results into render scenes: it imports `sim` and `render`,
//! which import nothing of it (see ARCHITECTURE.md, "Layers").

pub mod modes;
pub mod record;

use std::sync::Arc;

use glam::{UVec2, Vec2};
use nalgebra::SVector;

use crate::render::colour::{ENDPOINT, TARGET};
use crate::render::{ArmPose, Camera2d, Marker, Polyline, Scene, trial_colour};
use crate::sim::tools::paths::every_nth;
use crate::sim::{IdealSolution, PAPER_DOF, Setup, TrialRecord};

/// An endpoint path of one trial, kept by the app (possibly decimated).
#[derive(Debug, Clone, PartialEq)]
pub struct TrialPath {
    pub trial: usize,
    pub points: Arc<Vec<Vec2>>,
}

impl TrialPath {
    /// The full-resolution path of a record.
    pub fn of(record: &TrialRecord<PAPER_DOF>) -> Self {
        TrialPath {
            trial: record.trial,
            points: Arc::new(record.x.iter().map(|p| to_vec2(*p)).collect()),
        }
    }

    /// The path with every `step`-th sample (and the last), for old trials.
    pub fn decimated(&self, step: usize) -> Self {
        let pts = every_nth(self.points.len(), step).map(|i| self.points[i]);
        TrialPath {
            trial: self.trial,
            points: Arc::new(pts.collect()),
        }
    }
}

/// The colour of the path the true arm writes with the model's ideal signal.
pub const MODEL_PATH: [f32; 4] = [0.45, 0.25, 0.65, 0.85];

/// What the canvas shows besides the data.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewOptions {
    /// Draw x(q_d(t)), the ideal endpoint path (it lies on the target to within µm).
    pub show_ideal: bool,
    /// Ghost postures at t = 0 and t = T of the animated trial (as the paper's Fig. 5).
    pub show_ghosts: bool,
    /// Draw at most this many trial paths (the latest ones).
    pub max_paths: usize,
}

impl Default for ViewOptions {
    fn default() -> Self {
        ViewOptions {
            show_ideal: false,
            show_ghosts: true,
            max_paths: 40,
        }
    }
}

/// The inputs of one canvas frame.
pub struct CanvasInput<'a> {
    pub setup: &'a Setup<PAPER_DOF>,
    pub ideal: Option<&'a IdealSolution<PAPER_DOF>>,
    /// Outside the model's world: the path the true arm writes with the model's ideal
    /// signal (drawn when given).
    pub model_path: Option<&'a [[f64; 2]]>,
    /// Endpoint paths, oldest first.
    pub paths: &'a [TrialPath],
    /// The trial whose motion is animated (`None`: the arm rests at q(0)).
    pub animated: Option<&'a TrialRecord<PAPER_DOF>>,
    /// Animation time [s].
    pub time: f64,
}

pub fn to_vec2(p: [f64; 2]) -> Vec2 {
    Vec2::new(p[0] as f32, p[1] as f32)
}

/// Joint positions of the arm at posture q (the arm that moves: the true one when it is
/// not the model).
pub fn arm_joints(exp: &Setup<PAPER_DOF>, q: &[f64; PAPER_DOF]) -> Vec<Vec2> {
    exp.true_arm()
        .joint_positions(&SVector::from(*q))
        .iter()
        .map(|p| Vec2::new(p.x as f32, p.y as f32))
        .collect()
}

/// The posture of a record at time t, linearly interpolated between samples.
pub fn posture_at(rec: &TrialRecord<PAPER_DOF>, dt: f64, t: f64) -> [f64; PAPER_DOF] {
    let n = rec.q.len();
    if n == 0 {
        return [0.0; PAPER_DOF];
    }
    let s = (t / dt).clamp(0.0, (n - 1) as f64);
    let i = (s.floor() as usize).min(n - 1);
    let j = (i + 1).min(n - 1);
    let f = s - i as f64;
    std::array::from_fn(|k| rec.q[i][k] * (1.0 - f) + rec.q[j][k] * f)
}

/// A camera that shows the arm's base, the curve and the start posture.
pub fn fit_camera(exp: &Setup<PAPER_DOF>, viewport: UVec2) -> Camera2d {
    let mut pts: Vec<Vec2> = exp.target_path().into_iter().map(to_vec2).collect();
    let q0: [f64; PAPER_DOF] = exp.q0.into();
    pts.extend(arm_joints(exp, &q0));
    let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
    for p in pts {
        lo = lo.min(p);
        hi = hi.max(p);
    }
    // Room below the base for its mount symbol.
    lo -= Vec2::splat(0.05);
    hi += Vec2::splat(0.03);
    Camera2d::fit(lo, hi, viewport, 24.0)
}

/// A written target in runs: the inked parts solid ink, the pen-up moves faint dashes.
fn pen_runs(target: &[Vec2], inked: &[bool]) -> Vec<Polyline> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=target.len() {
        if i == target.len() || inked[i] != inked[start] {
            // Runs share their end points, so the path has no gaps.
            let pts = target[start..(i + 1).min(target.len())].to_vec();
            out.push(if inked[start] {
                Polyline::new(pts, TARGET, 1.8)
            } else {
                let mut faint = TARGET;
                faint[3] *= 0.3;
                Polyline::new(pts, faint, 1.2).dashed(3.0, 4.0)
            });
            start = i;
        }
    }
    out
}

/// The canvas scene: grid, target curve (dashed ink; a written one solid where inked and
/// faint on its pen-up moves), every trial's endpoint path
/// coloured by trial number (the latest opaque and thicker), the optional ideal path,
/// ghost postures, the arm at the animation time with the pen tip and the target point.
pub fn canvas_scene(input: &CanvasInput<'_>, camera: Camera2d, opts: &ViewOptions) -> Scene {
    let exp = input.setup;
    let mut scene = Scene::new(camera);
    let target: Vec<Vec2> = exp.target_path().into_iter().map(to_vec2).collect();
    match &exp.inked {
        None => scene
            .polylines
            .push(Polyline::new(target, TARGET, 1.6).dashed(7.0, 4.0)),
        Some(inked) => scene.polylines.extend(pen_runs(&target, inked)),
    }
    let shown = &input.paths[input.paths.len().saturating_sub(opts.max_paths.max(1))..];
    let n = shown.len();
    for (k, path) in shown.iter().enumerate() {
        let latest = k + 1 == n;
        let width = if latest { 2.6 } else { 1.5 };
        scene.polylines.push(Polyline::new(
            path.points.to_vec(),
            trial_colour(k, n),
            width,
        ));
    }
    if let Some(path) = input.model_path {
        let pts = path.iter().map(|p| to_vec2(*p)).collect();
        scene
            .polylines
            .push(Polyline::new(pts, MODEL_PATH, 1.6).dashed(5.0, 3.0));
    }
    if let (true, Some(id)) = (opts.show_ideal, input.ideal) {
        let pts = id.x.iter().map(|p| to_vec2(*p)).collect();
        scene
            .polylines
            .push(Polyline::new(pts, [0.85, 0.33, 0.10, 0.9], 1.2).dashed(2.0, 3.0));
    }
    let dt = exp.dt;
    let duration = exp.duration();
    let q0: [f64; PAPER_DOF] = exp.q0.into();
    match input.animated {
        Some(rec) => {
            if opts.show_ghosts {
                let last = rec.q.last().copied().unwrap_or(q0);
                scene
                    .arms
                    .push(ArmPose::new(arm_joints(exp, &q0)).ghost(0.30));
                scene
                    .arms
                    .push(ArmPose::new(arm_joints(exp, &last)).ghost(0.30));
            }
            let t = input.time.clamp(0.0, duration);
            let q = posture_at(rec, dt, t);
            let joints = arm_joints(exp, &q);
            let tip = joints.last().copied().unwrap_or(Vec2::ZERO);
            scene.arms.push(ArmPose::new(joints));
            let xd = exp.curve.eval(t).x;
            scene.markers.push(Marker::ring(
                Vec2::new(xd.x as f32, xd.y as f32),
                5.0,
                TARGET,
                1.5,
            ));
            scene.markers.push(Marker::disc(tip, 3.5, ENDPOINT));
        }
        None => {
            let joints = arm_joints(exp, &q0);
            let tip = joints.last().copied().unwrap_or(Vec2::ZERO);
            scene.arms.push(ArmPose::new(joints));
            scene.markers.push(Marker::disc(tip, 3.5, ENDPOINT));
        }
    }
    scene
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{Session4, task::presets};

    #[test]
    fn decimation_keeps_the_ends() {
        let p = TrialPath {
            trial: 1,
            points: Arc::new((0..11).map(|i| Vec2::splat(i as f32)).collect()),
        };
        let d = p.decimated(4);
        assert_eq!(
            *d.points,
            vec![
                Vec2::splat(0.0),
                Vec2::splat(4.0),
                Vec2::splat(8.0),
                Vec2::splat(10.0)
            ]
        );
        assert_eq!(p.decimated(5).points.len(), 3);
    }

    #[test]
    fn scene_has_target_paths_and_arm() {
        let mut s = Session4::new(&presets::paper()).unwrap();
        s.run(3).unwrap();
        let paths: Vec<TrialPath> = s.records().iter().map(|r| TrialPath::of(r)).collect();
        let exp = s.setup().clone();
        let rec = s.records().last().unwrap().clone();
        let input = CanvasInput {
            setup: &exp,
            ideal: s.ideal().ok().map(|a| a.as_ref()),
            model_path: None,
            paths: &paths,
            animated: Some(&rec),
            time: 1.0,
        };
        let cam = fit_camera(&exp, UVec2::new(800, 600));
        let scene = canvas_scene(&input, cam, &ViewOptions::default());
        assert_eq!(scene.polylines.len(), 4);
        assert_eq!(scene.arms.len(), 3);
        // The endpoint of the drawn arm is the record's x at t = 1 s.
        let tip = *scene.arms[2].joints.last().unwrap();
        assert!((tip - to_vec2(rec.x[1000])).length() < 1e-6);
        // Everything is inside the fitted view.
        let (lo, hi) = cam.visible_world();
        let b = scene.content_bounds();
        assert!(
            b.min.cmpge(lo).all() && b.max.cmple(hi).all(),
            "{b:?} vs {lo} {hi}"
        );
    }
}
