//! The canvas scenes of the other experiments (Reaching, Geodesic, Variability, Contrast)
//! from their outcomes: arm postures, endpoint paths, target markers. The camera is
//! fitted to the contents by [`fit_camera`] unless the user has moved it.

use glam::{UVec2, Vec2};
use nalgebra::SVector;

use crate::app::experiments::{
    ContrastOutcome, GeodesicOutcome, Outcome, ReachOutcome, VariabilityOutcome,
};
use crate::render::colour::{ENDPOINT, TARGET};
use crate::render::{ArmPose, Camera2d, Marker, Polyline, Rgba, Scene, viridis};
use crate::sim::PAPER_DOF;
use crate::sim::arm::Arm;

use super::to_vec2;

/// The reaching motion's endpoint path.
pub const REACH_PATH: Rgba = [0.12, 0.44, 0.71, 1.0];
/// The geodesic's endpoint path.
pub const GEODESIC_PATH: Rgba = [0.85, 0.35, 0.09, 1.0];
/// The IK + computed-torque motion.
pub const IK_MOTION: Rgba = [0.85, 0.35, 0.09, 1.0];
/// The learnt (ideal) motion.
pub const LEARNT_MOTION: Rgba = [0.12, 0.44, 0.71, 1.0];
/// Grey of reference lines (the straight segment start–target).
const REFERENCE: Rgba = [0.35, 0.35, 0.38, 0.8];
/// A requested target the run refused.
const REFUSED: Rgba = [0.75, 0.11, 0.16, 1.0];

/// Colour of case `i` of `n` (the variability experiment).
pub fn case_colour(i: usize, n: usize) -> Rgba {
    let t = if n <= 1 {
        0.0
    } else {
        i as f32 / (n - 1) as f32
    };
    viridis(0.05 + 0.8 * t)
}

/// What the scene shows besides the outcome.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModeSceneOptions {
    /// A target asked for that the last run refused (drawn as a red ring).
    pub refused_target: Option<[f64; 2]>,
}

fn joints(arm: &Arm<PAPER_DOF>, q: &[f64; PAPER_DOF]) -> Vec<Vec2> {
    arm.joint_positions(&SVector::from(*q))
        .iter()
        .map(|p| Vec2::new(p.x as f32, p.y as f32))
        .collect()
}

fn path(points: &[[f64; 2]]) -> Vec<Vec2> {
    points.iter().map(|p| to_vec2(*p)).collect()
}

/// A copy of `q` as a fixed array (missing entries 0).
fn fixed(q: &[f64]) -> [f64; PAPER_DOF] {
    std::array::from_fn(|k| q.get(k).copied().unwrap_or(0.0))
}

/// A posture with links of `colour`.
fn tinted(joints: Vec<Vec2>, colour: Rgba, alpha: f32) -> ArmPose {
    let mut a = ArmPose::new(joints).ghost(alpha);
    a.link_colour = colour;
    a
}

/// The target: a ring with a dot.
fn target_marker(scene: &mut Scene, p: [f64; 2]) {
    let p = to_vec2(p);
    scene
        .markers
        .push(Marker::ring(p, 11.0, [1.0, 1.0, 1.0, 0.9], 4.5));
    scene.markers.push(Marker::ring(p, 11.0, TARGET, 2.0));
    scene.markers.push(Marker::disc(p, 2.0, TARGET));
}

fn refused_marker(scene: &mut Scene, opts: &ModeSceneOptions) {
    if let Some(p) = opts.refused_target {
        scene
            .markers
            .push(Marker::ring(to_vec2(p), 11.0, REFUSED, 2.4));
    }
}

/// The scene of an outcome, with a placeholder camera (see [`fit_camera`]).
pub fn mode_scene(outcome: &Outcome, opts: &ModeSceneOptions) -> Scene {
    match outcome {
        Outcome::Reach(r) => reach_scene(r, opts),
        Outcome::Geodesic(g) => geodesic_scene(g, opts),
        Outcome::Variability(v) => variability_scene(v),
        Outcome::Contrast(c) => contrast_scene(c),
    }
}

/// The camera that shows everything in `scene`, with room for the base mount.
pub fn fit_camera(scene: &Scene, viewport: UVec2) -> Camera2d {
    let b = scene.content_bounds();
    if b.is_empty() {
        return Camera2d::fit(Vec2::new(-0.3, -0.05), Vec2::new(0.6, 0.7), viewport, 24.0);
    }
    let b = b.expanded(0.02);
    Camera2d::fit(b.min, b.max, viewport, 24.0)
}

/// `scene` with the fitted camera, or `camera` when given (its viewport replaced).
pub fn with_camera(mut scene: Scene, camera: Option<Camera2d>, viewport: UVec2) -> Scene {
    scene.camera = match camera {
        Some(c) => c.with_viewport(viewport),
        None => fit_camera(&scene, viewport),
    };
    scene
}

fn empty_scene() -> Scene {
    Scene::new(Camera2d::new(Vec2::ZERO, 1000.0, UVec2::new(800, 600)))
}

/// Reaching: the straight segment start–target (thin, dashed), the endpoint path, the
/// start posture as a ghost, the final posture, start and target markers.
pub fn reach_scene(r: &ReachOutcome, opts: &ModeSceneOptions) -> Scene {
    let mut scene = empty_scene();
    let run = &r.run;
    let (Some(q_start), Some(q_end)) = (run.q.first(), run.q.last()) else {
        target_marker(&mut scene, r.settings.target);
        return scene;
    };
    let start = to_vec2(run.x[0]);
    scene
        .polylines
        .push(Polyline::new(vec![start, to_vec2(run.target)], REFERENCE, 1.2).dashed(5.0, 4.0));
    scene
        .polylines
        .push(Polyline::new(path(&run.x), REACH_PATH, 2.6));
    scene
        .arms
        .push(ArmPose::new(joints(&r.arm, q_start)).ghost(0.3));
    let end = joints(&r.arm, q_end);
    let tip = end.last().copied().unwrap_or(Vec2::ZERO);
    // A little translucent, so the path shows through the links.
    scene.arms.push(ArmPose::new(end).ghost(0.85));
    scene.markers.push(Marker::disc(start, 3.5, REACH_PATH));
    target_marker(&mut scene, run.target);
    scene.markers.push(Marker::disc(tip, 3.5, ENDPOINT));
    refused_marker(&mut scene, opts);
    scene
}

/// Geodesic: the reaching path and the geodesic's endpoint path from the same q(0); the
/// start posture (ghost), the geodesic's end posture (solid, orange links) and the
/// reaching motion's (ghost).
pub fn geodesic_scene(g: &GeodesicOutcome, opts: &ModeSceneOptions) -> Scene {
    let mut scene = empty_scene();
    scene
        .polylines
        .push(Polyline::new(path(&g.reach.x), REACH_PATH, 2.4));
    scene
        .polylines
        .push(Polyline::new(path(&g.geodesic.x), GEODESIC_PATH, 2.4).dashed(8.0, 4.0));
    scene
        .arms
        .push(ArmPose::new(joints(&g.arm, &g.q0)).ghost(0.3));
    if let Some(q) = g.reach.q.last() {
        scene.arms.push(tinted(joints(&g.arm, q), REACH_PATH, 0.45));
    }
    if let Some(q) = g.geodesic.q.last() {
        scene
            .arms
            .push(tinted(joints(&g.arm, q), GEODESIC_PATH, 1.0));
    }
    if let Some(p) = g.reach.x.first() {
        scene
            .markers
            .push(Marker::disc(to_vec2(*p), 3.5, REACH_PATH));
    }
    target_marker(&mut scene, g.target);
    refused_marker(&mut scene, opts);
    scene
}

/// Variability: each case's endpoint path (one colour per case) and final posture (links
/// in the case's colour, translucent), the initial postures as faint ghosts.
pub fn variability_scene(v: &VariabilityOutcome) -> Scene {
    let mut scene = empty_scene();
    let n = v.endpoint_paths.len();
    for q in &v.result.initial_postures {
        scene.arms.push(tinted(
            joints(&v.arm, &fixed(q)),
            [0.6, 0.6, 0.62, 1.0],
            0.18,
        ));
    }
    for (i, case) in v.result.trial_q.iter().enumerate() {
        if let Some(q) = case.last() {
            scene
                .arms
                .push(tinted(joints(&v.arm, &fixed(q)), case_colour(i, n), 0.45));
        }
    }
    for (i, p) in v.endpoint_paths.iter().enumerate() {
        scene
            .polylines
            .push(Polyline::new(path(p), case_colour(i, n), 1.8));
    }
    for (i, p) in v.endpoint_paths.iter().enumerate() {
        if let Some(end) = p.last() {
            scene
                .markers
                .push(Marker::disc(to_vec2(*end), 3.0, case_colour(i, n)));
        }
    }
    scene
}

/// The posture of a sampled joint path at time t (nearest sample).
fn at_time(q: &[[f64; PAPER_DOF]], dt: f64, t: f64) -> Option<[f64; PAPER_DOF]> {
    if q.is_empty() || dt <= 0.0 {
        return None;
    }
    let i = ((t / dt).round().max(0.0) as usize).min(q.len() - 1);
    Some(q[i])
}

/// Contrast: the target curve (dashed), the learnt motion's endpoint path x(q_d) (thick,
/// blue) and the IK motion's x(q_ik) on it (thin, orange); the postures of both at the
/// middle and the end of the motion (blue links: learnt, orange: IK); the start posture.
pub fn contrast_scene(c: &ContrastOutcome) -> Scene {
    let mut scene = empty_scene();
    let exp = &c.experiment;
    let arm = exp.arm();
    let target = exp.target_path();
    scene
        .polylines
        .push(Polyline::new(path(&target), TARGET, 1.4).dashed(7.0, 4.0));
    if let Some(id) = &c.ideal {
        scene
            .polylines
            .push(Polyline::new(path(&id.x), LEARNT_MOTION, 4.0));
    }
    scene
        .polylines
        .push(Polyline::new(path(&c.result.x_ik), IK_MOTION, 1.6));
    let q0: [f64; PAPER_DOF] = exp.q0.into();
    scene.arms.push(ArmPose::new(joints(arm, &q0)).ghost(0.3));
    let duration = exp.duration();
    for (t, alpha) in [(0.5 * duration, 0.45), (duration, 1.0)] {
        if let Some(q) = c.ideal.as_ref().and_then(|id| at_time(&id.q, exp.dt, t)) {
            scene
                .arms
                .push(tinted(joints(arm, &q), LEARNT_MOTION, alpha));
        }
        if let Some(q) = at_time(&c.result.q_ik, exp.dt, t) {
            scene.arms.push(tinted(joints(arm, &q), IK_MOTION, alpha));
        }
    }
    if let Some(p) = c.result.x_ik.last() {
        scene.markers.push(Marker::disc(to_vec2(*p), 3.5, ENDPOINT));
    }
    scene
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::experiments::{Mode, ModeSettings};
    use crate::sim::presets;

    fn outcome(mode: Mode) -> Outcome {
        let s = presets::paper();
        ModeSettings::new(&s).job(mode, &s).unwrap().run().unwrap()
    }

    #[test]
    fn reach_scene_ends_on_the_target_and_fits() {
        let o = outcome(Mode::Reach);
        let Outcome::Reach(r) = &o else {
            unreachable!()
        };
        let scene = with_camera(
            mode_scene(&o, &ModeSceneOptions::default()),
            None,
            UVec2::new(800, 500),
        );
        assert_eq!(scene.arms.len(), 2);
        let tip = *scene.arms[1].joints.last().unwrap();
        assert!((tip - to_vec2(r.run.target)).length() < 1e-3);
        let (lo, hi) = scene.camera.visible_world();
        let b = scene.content_bounds();
        assert!(b.min.cmpge(lo).all() && b.max.cmple(hi).all());
    }

    #[test]
    fn every_mode_draws_arms_and_paths() {
        for mode in [Mode::Geodesic, Mode::Variability, Mode::Contrast] {
            let scene = mode_scene(&outcome(mode), &ModeSceneOptions::default());
            assert!(scene.arms.len() >= 2, "{mode:?}");
            assert!(scene.polylines.len() >= 2, "{mode:?}");
            assert!(!scene.content_bounds().is_empty());
        }
    }
}
