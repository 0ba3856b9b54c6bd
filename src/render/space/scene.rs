//! What the 3-D canvas draws: a plain [`SpaceScene`] in world metres, z up.

use glam::{Vec2, Vec3};

use super::camera::OrbitCamera;
use crate::render::colour::Rgba;

/// Everything one frame of the 3-D canvas shows. All positions in metres, z up.
#[derive(Clone, Debug, PartialEq)]
pub struct SpaceScene {
    pub camera: OrbitCamera,
    /// Behind everything (sRGB, straight alpha; normally opaque).
    pub background: Rgba,
    pub sheets: Vec<Sheet>,
    pub capsules: Vec<Capsule>,
    pub balls: Vec<Ball>,
    pub ribbons: Vec<Ribbon>,
    pub arrows: Vec<Arrow>,
}

impl SpaceScene {
    pub fn new(camera: OrbitCamera) -> Self {
        Self {
            camera,
            background: crate::render::colour::PAPER,
            sheets: Vec::new(),
            capsules: Vec::new(),
            balls: Vec::new(),
            ribbons: Vec::new(),
            arrows: Vec::new(),
        }
    }

    /// Points outlining every object (ends of capsules and arrows ± their radius along
    /// each axis, sheet points, every tenth ribbon point): what a camera fits to.
    pub fn outline(&self) -> Vec<Vec3> {
        let mut out = Vec::new();
        let mut add = |p: Vec3, r: f32| {
            out.push(p);
            if r > 0.0 {
                for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
                    out.push(p + r * axis);
                    out.push(p - r * axis);
                }
            }
        };
        for s in &self.sheets {
            s.positions.iter().for_each(|p| add(*p, 0.0));
        }
        for c in &self.capsules {
            add(c.a, c.radius);
            add(c.b, c.radius);
        }
        for b in &self.balls {
            add(b.centre, b.radius);
        }
        for r in &self.ribbons {
            r.points.iter().step_by(10).for_each(|p| add(*p, 0.0));
        }
        for a in &self.arrows {
            add(a.from, a.radius);
            add(a.to, a.radius);
        }
        out
    }
}

/// A surface patch: a grid of `rows × cols` points (row-major) with their normals and
/// chart coordinates (metres along the surface), shaded like paper with a faint grid
/// line every `spacing` metres of the chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Sheet {
    pub rows: usize,
    pub cols: usize,
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub chart: Vec<Vec2>,
    pub colour: Rgba,
    pub spacing: f32,
}

/// A shaded capsule from `a` to `b` (a link of the arm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    pub a: Vec3,
    pub b: Vec3,
    pub radius: f32,
    pub colour: Rgba,
}

/// A shaded ball (a joint, the pen tip).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ball {
    pub centre: Vec3,
    pub radius: f32,
    pub colour: Rgba,
}

/// A flat unlit band along `points`, lying in the plane normal to `normals` (one per
/// point), `widths[i]` metres wide at point i; a width ≤ 0 (or not finite) is a gap.
/// `dash`: (on, off) lengths in metres along the band.
#[derive(Clone, Debug, PartialEq)]
pub struct Ribbon {
    pub points: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub widths: Vec<f32>,
    pub colour: Rgba,
    pub dash: Option<(f32, f32)>,
}

/// A shaded arrow from `from` to `to`: a shaft of `radius` and a cone head.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arrow {
    pub from: Vec3,
    pub to: Vec3,
    pub radius: f32,
    pub colour: Rgba,
}
