//! What the modes' canvases share: their colours, postures and paths as scene parts,
//! the target marker, and the camera fitted to a scene's contents unless the user has
//! moved it. Each mode's scene is in its app side (`crate::app::modes`).

use glam::{UVec2, Vec2};
use nalgebra::SVector;

use crate::render::colour::TARGET;
use crate::render::{ArmPose, Camera2d, Marker, Rgba, Scene, viridis};
use crate::sim::PAPER_DOF;
use crate::sim::mechanics::arm::Arm;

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
pub const REFERENCE: Rgba = [0.35, 0.35, 0.38, 0.8];
/// A requested target the run refused.
pub const REFUSED: Rgba = [0.75, 0.11, 0.16, 1.0];

/// Colour of case `i` of `n` (the variability experiment).
pub fn case_colour(i: usize, n: usize) -> Rgba {
    let t = if n <= 1 {
        0.0
    } else {
        i as f32 / (n - 1) as f32
    };
    viridis(0.05 + 0.8 * t)
}

pub fn joints(arm: &Arm<PAPER_DOF>, q: &[f64; PAPER_DOF]) -> Vec<Vec2> {
    arm.joint_positions(&SVector::from(*q))
        .iter()
        .map(|p| Vec2::new(p.x as f32, p.y as f32))
        .collect()
}

pub fn path(points: &[[f64; 2]]) -> Vec<Vec2> {
    points.iter().map(|p| to_vec2(*p)).collect()
}

/// A copy of `q` as a fixed array (missing entries 0).
pub fn fixed(q: &[f64]) -> [f64; PAPER_DOF] {
    std::array::from_fn(|k| q.get(k).copied().unwrap_or(0.0))
}

/// A posture with links of `colour`.
pub fn tinted(joints: Vec<Vec2>, colour: Rgba, alpha: f32) -> ArmPose {
    let mut a = ArmPose::new(joints).ghost(alpha);
    a.link_colour = colour;
    a
}

/// The target: a ring with a dot.
pub fn target_marker(scene: &mut Scene, p: [f64; 2]) {
    let p = to_vec2(p);
    scene
        .markers
        .push(Marker::ring(p, 11.0, [1.0, 1.0, 1.0, 0.9], 4.5));
    scene.markers.push(Marker::ring(p, 11.0, TARGET, 2.0));
    scene.markers.push(Marker::disc(p, 2.0, TARGET));
}

/// A target asked for that the last run refused: a red ring.
pub fn refused_marker(scene: &mut Scene, refused: Option<[f64; 2]>) {
    if let Some(p) = refused {
        scene
            .markers
            .push(Marker::ring(to_vec2(p), 11.0, REFUSED, 2.4));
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

/// A scene with a placeholder camera (see [`fit_camera`]).
pub fn empty_scene() -> Scene {
    Scene::new(Camera2d::new(Vec2::ZERO, 1000.0, UVec2::new(800, 600)))
}
