//! A [`SpaceScene`] as one indexed triangle mesh, tessellated on the CPU: sheets as
//! their grids, capsules and balls as rings of latitude, arrows as a shaft and a cone,
//! ribbons as strips. Every vertex carries its own colour and a *kind* telling the
//! shader how to shade it.

use std::f32::consts::{FRAC_PI_2, TAU};

use bytemuck::{Pod, Zeroable};
use glam::{Vec2, Vec3};

use super::scene::{Arrow, Ball, Capsule, Ribbon, Sheet, SpaceScene};
use crate::render::colour::Rgba;

/// Shaded with the light (links, balls, arrows).
pub const KIND_SOLID: f32 = 0.0;
/// Its own colour, unlit (ink, target).
pub const KIND_FLAT: f32 = 1.0;
/// Paper: lit, with grid lines at the integers of its chart coordinates.
pub const KIND_PAPER: f32 = 2.0;

/// One vertex of `shaders/space.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct SpaceVertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    /// sRGB, straight alpha.
    pub colour: [f32; 4],
    /// Chart coordinates in grid spacings (paper only).
    pub chart: [f32; 2],
    pub kind: f32,
}

/// Triangles: first those seen from both sides (sheets, ribbons), then the closed solids
/// (capsules, balls, arrows), counter-clockwise seen from outside, whose back faces the
/// renderer culls.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub vertices: Vec<SpaceVertex>,
    pub indices: Vec<u32>,
    /// `indices[..two_sided]` are the two-sided triangles.
    pub two_sided: usize,
}

/// Ribbon points closer than this on screen to the last one kept are left out [px].
pub const RIBBON_TOLERANCE_PX: f32 = 1.5;

/// Around a link or a ball.
const SEGMENTS: usize = 20;
/// Rings of latitude of each half sphere.
const HALF_RINGS: usize = 6;

impl Mesh {
    pub fn clear(&mut self) {
        self.vertices.clear();
        self.indices.clear();
        self.two_sided = 0;
    }

    fn base(&self) -> u32 {
        u32::try_from(self.vertices.len()).unwrap_or(u32::MAX)
    }

    fn push(&mut self, p: Vec3, n: Vec3, colour: Rgba, chart: Vec2, kind: f32) {
        self.vertices.push(SpaceVertex {
            position: p.to_array(),
            normal: n.to_array(),
            colour,
            chart: chart.to_array(),
            kind,
        });
    }

    /// Two triangles over the quad a b c d (in order around it).
    fn quad(&mut self, a: u32, b: u32, c: u32, d: u32) {
        self.indices.extend_from_slice(&[a, b, c, a, c, d]);
    }

    fn sheet(&mut self, s: &Sheet) {
        let n = s.rows * s.cols;
        if s.rows < 2 || s.cols < 2 || s.positions.len() != n || s.normals.len() != n {
            log::warn!(
                "render: a sheet of {}×{} with {} points and {} normals skipped",
                s.rows,
                s.cols,
                s.positions.len(),
                s.normals.len()
            );
            return;
        }
        let base = self.base();
        let spacing = if s.spacing > 0.0 {
            s.spacing
        } else {
            f32::INFINITY
        };
        for i in 0..n {
            let chart = s.chart.get(i).copied().unwrap_or(Vec2::ZERO) / spacing;
            self.push(s.positions[i], s.normals[i], s.colour, chart, KIND_PAPER);
        }
        let at = |r: usize, c: usize| base + (r * s.cols + c) as u32;
        for r in 0..s.rows - 1 {
            for c in 0..s.cols - 1 {
                self.quad(at(r, c), at(r, c + 1), at(r + 1, c + 1), at(r + 1, c));
            }
        }
    }

    /// A capsule from `a` to `b` (a ball when they coincide): half a sphere at each end
    /// joined by a cylinder, as rings of latitude φ ∈ [−π/2, π/2] about the axis.
    fn capsule(&mut self, c: &Capsule) {
        let axis = c.b - c.a;
        let d = axis.try_normalize().unwrap_or(Vec3::Z);
        let (e1, e2) = right_handed(d);
        let base = self.base();
        let mut rings = 0;
        for (centre, from) in [(c.a, -FRAC_PI_2), (c.b, 0.0)] {
            for j in 0..=HALF_RINGS {
                let phi = from + FRAC_PI_2 * j as f32 / HALF_RINGS as f32;
                let (sp, cp) = phi.sin_cos();
                for k in 0..=SEGMENTS {
                    let theta = TAU * k as f32 / SEGMENTS as f32;
                    let (st, ct) = theta.sin_cos();
                    let n = cp * (ct * e1 + st * e2) + sp * d;
                    self.push(centre + c.radius * n, n, c.colour, Vec2::ZERO, KIND_SOLID);
                }
                rings += 1;
            }
        }
        let row = (SEGMENTS + 1) as u32;
        for j in 0..rings - 1 {
            for k in 0..SEGMENTS as u32 {
                let a = base + j * row + k;
                self.quad(a, a + 1, a + row + 1, a + row);
            }
        }
    }

    fn ball(&mut self, b: &Ball) {
        self.capsule(&Capsule {
            a: b.centre,
            b: b.centre,
            radius: b.radius,
            colour: b.colour,
        });
    }

    /// A shaft of `radius` and a cone head 2.4 radii wide, at most a third of the arrow
    /// long.
    fn arrow(&mut self, a: &Arrow) {
        let axis = a.to - a.from;
        let length = axis.length();
        let Some(d) = axis.try_normalize() else {
            return;
        };
        let head = (6.0 * a.radius).min(length / 3.0);
        let neck = a.to - head * d;
        self.capsule(&Capsule {
            a: a.from,
            b: neck,
            radius: a.radius,
            colour: a.colour,
        });
        let (e1, e2) = right_handed(d);
        let r = 2.4 * a.radius;
        // The slanted side: normals tilted towards the tip by the cone's half angle.
        let slope = (r / head).atan();
        let base = self.base();
        for k in 0..=SEGMENTS {
            let theta = TAU * k as f32 / SEGMENTS as f32;
            let radial = theta.cos() * e1 + theta.sin() * e2;
            let n = slope.cos() * radial + slope.sin() * d;
            self.push(neck + r * radial, n, a.colour, Vec2::ZERO, KIND_SOLID);
            self.push(a.to, n, a.colour, Vec2::ZERO, KIND_SOLID);
        }
        for k in 0..SEGMENTS as u32 {
            let i = base + 2 * k;
            self.indices.extend_from_slice(&[i, i + 2, i + 1]);
        }
        // The disc under the head.
        let centre = self.base();
        self.push(neck, -d, a.colour, Vec2::ZERO, KIND_SOLID);
        for k in 0..=SEGMENTS {
            let theta = TAU * k as f32 / SEGMENTS as f32;
            let radial = theta.cos() * e1 + theta.sin() * e2;
            self.push(neck + r * radial, -d, a.colour, Vec2::ZERO, KIND_SOLID);
        }
        for k in 0..SEGMENTS as u32 {
            // Facing −d, away from the tip.
            self.indices
                .extend_from_slice(&[centre, centre + 2 + k, centre + 1 + k]);
        }
    }

    /// The band of a ribbon: a pair of vertices per usable point, joined where both ends
    /// of a segment are usable and its middle is in the "on" part of the dash.
    ///
    /// Only the points `keep` says are drawn (from [`visible_points`]: in range of every
    /// list of the ribbon; the others are too close on screen to matter).
    fn ribbon(&mut self, r: &Ribbon, keep: &[usize]) {
        let n = keep.len();
        if n < 2 {
            return;
        }
        let point = |k: usize| r.points[keep[k]];
        let mut pair: Vec<Option<u32>> = Vec::with_capacity(n);
        for (i, &at) in keep.iter().enumerate() {
            let p = r.points[at];
            let (w, normal) = (r.widths[at], r.normals[at]);
            let tangent = point((i + 1).min(n - 1)) - point(i.saturating_sub(1));
            let side = normal.cross(tangent).try_normalize();
            match side {
                Some(side) if w > 0.0 && w.is_finite() && p.is_finite() => {
                    let first = self.base();
                    let h = 0.5 * w * side;
                    self.push(p - h, normal, r.colour, Vec2::ZERO, KIND_FLAT);
                    self.push(p + h, normal, r.colour, Vec2::ZERO, KIND_FLAT);
                    pair.push(Some(first));
                }
                _ => pair.push(None),
            }
        }
        let mut s = 0.0;
        for i in 0..n - 1 {
            let step = (point(i + 1) - point(i)).length();
            let on = match r.dash {
                Some((on, off)) if on > 0.0 && off > 0.0 => (s + 0.5 * step) % (on + off) < on,
                _ => true,
            };
            s += if step.is_finite() { step } else { 0.0 };
            if let (true, Some(a), Some(b)) = (on, pair[i], pair[i + 1]) {
                self.quad(a, a + 1, b + 1, b);
            }
        }
    }
}

/// The whole scene as one mesh, into `mesh` (cleared first): sheets, capsules, balls,
/// arrows, then ribbons — an order the depth test makes irrelevant.
pub fn tessellate(scene: &SpaceScene, mesh: &mut Mesh) {
    mesh.clear();
    for s in &scene.sheets {
        mesh.sheet(s);
    }
    let view_projection = scene.camera.view_projection();
    let half = 0.5 * scene.camera.viewport.as_vec2();
    let mut keep = Vec::new();
    for r in &scene.ribbons {
        visible_points(r, view_projection, half, &mut keep);
        mesh.ribbon(r, &keep);
    }
    mesh.two_sided = mesh.indices.len();
    for c in &scene.capsules {
        mesh.capsule(c);
    }
    for b in &scene.balls {
        mesh.ball(b);
    }
    for a in &scene.arrows {
        mesh.arrow(a);
    }
}

/// Two unit vectors e1, e2 with (e1, e2, d) a right-handed orthonormal basis.
fn right_handed(d: Vec3) -> (Vec3, Vec3) {
    let (e1, e2) = d.any_orthonormal_pair();
    if e1.cross(e2).dot(d) >= 0.0 {
        (e1, e2)
    } else {
        (e2, e1)
    }
}

/// The points of `r` worth drawing, into `keep`: the ends, both ends of every gap, and
/// otherwise a point when it is [`RIBBON_TOLERANCE_PX`] or more from the last one kept
/// on screen (`half`: half the viewport in pixels). Points behind the camera are kept.
fn visible_points(r: &Ribbon, view_projection: glam::Mat4, half: Vec2, keep: &mut Vec<usize>) {
    keep.clear();
    let n = r.points.len().min(r.widths.len()).min(r.normals.len());
    let screen = |p: Vec3| {
        let c = view_projection * p.extend(1.0);
        (c.w > 0.0).then(|| Vec2::new(c.x, c.y) / c.w * half)
    };
    let inked = |i: usize| r.widths[i] > 0.0 && r.widths[i].is_finite();
    let mut last: Option<Vec2> = None;
    for i in 0..n {
        let s = screen(r.points[i]);
        let edge = i == 0 || i + 1 == n || inked(i) != inked(i - 1) || inked(i) != inked(i + 1);
        let far = match (s, last) {
            (Some(s), Some(l)) => s.distance(l) >= RIBBON_TOLERANCE_PX,
            _ => true,
        };
        if edge || far {
            keep.push(i);
            last = s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::space::OrbitCamera;
    use glam::UVec2;

    fn scene() -> SpaceScene {
        SpaceScene::new(OrbitCamera::new(Vec3::ZERO, 1.0, UVec2::new(100, 100)))
    }

    #[test]
    fn a_capsule_lies_at_its_radius_from_its_axis_with_outward_normals() {
        let mut s = scene();
        let (a, b, r) = (Vec3::new(0.1, 0.0, 0.2), Vec3::new(0.3, 0.1, 0.1), 0.02);
        s.capsules.push(Capsule {
            a,
            b,
            radius: r,
            colour: [1.0; 4],
        });
        let mut m = Mesh::default();
        tessellate(&s, &mut m);
        assert_eq!(m.indices.len() % 3, 0);
        assert!(m.indices.iter().all(|i| (*i as usize) < m.vertices.len()));
        for v in &m.vertices {
            let p = Vec3::from(v.position);
            // Distance to the segment ab.
            let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
            let foot = a + t * (b - a);
            assert!(((p - foot).length() - r).abs() < 1e-6, "{p}");
            let n = Vec3::from(v.normal);
            assert!((n.length() - 1.0).abs() < 1e-5);
            assert!((p - foot).normalize().dot(n) > 0.999);
        }
    }

    #[test]
    fn a_ribbon_has_gaps_where_the_width_is_not_positive_and_dashes_halve_it() {
        // Close enough that every point is kept (1 mm ≈ 30 px).
        let mut s = scene();
        s.camera.viewport = UVec2::new(20_000, 20_000);
        let points: Vec<Vec3> = (0..101)
            .map(|i| Vec3::new(i as f32 * 1e-3, 0.0, 0.0))
            .collect();
        let mut widths = vec![1e-3; 101];
        for w in &mut widths[40..60] {
            *w = -1.0;
        }
        s.ribbons.push(Ribbon {
            normals: vec![Vec3::Z; 101],
            points: points.clone(),
            widths,
            colour: [0.0, 0.0, 0.0, 1.0],
            dash: None,
        });
        let mut m = Mesh::default();
        tessellate(&s, &mut m);
        // 100 segments, 21 of them touch a gap point (39–40 … 59–60).
        assert_eq!(m.indices.len() / 6, 100 - 21);
        for v in &m.vertices {
            assert!((v.position[1].abs() - 0.5e-3).abs() < 1e-7);
            assert_eq!(v.kind, KIND_FLAT);
        }
        assert_eq!(m.two_sided, m.indices.len());
        s.ribbons[0].widths = vec![1e-3; 101];
        s.ribbons[0].dash = Some((5e-3, 5e-3));
        tessellate(&s, &mut m);
        assert_eq!(m.indices.len() / 6, 50);

        // Far away the points crowd on screen: fewer are drawn, but the ends and both
        // ends of a gap stay.
        s.camera.viewport = UVec2::new(100, 100);
        s.ribbons[0].dash = None;
        for w in &mut s.ribbons[0].widths[40..60] {
            *w = -1.0;
        }
        let mut keep = Vec::new();
        let vp = s.camera.view_projection();
        visible_points(&s.ribbons[0], vp, Vec2::new(50.0, 50.0), &mut keep);
        assert!(keep.len() < 20, "{keep:?}");
        for i in [0, 39, 40, 59, 60, 100] {
            assert!(keep.contains(&i), "{i} in {keep:?}");
        }
    }

    #[test]
    fn solids_wind_counter_clockwise_seen_from_outside() {
        let mut s = scene();
        s.capsules.push(Capsule {
            a: Vec3::new(0.1, 0.0, 0.2),
            b: Vec3::new(0.3, 0.1, 0.1),
            radius: 0.02,
            colour: [1.0; 4],
        });
        s.balls.push(Ball {
            centre: Vec3::new(-0.1, 0.2, 0.0),
            radius: 0.03,
            colour: [1.0; 4],
        });
        s.arrows.push(Arrow {
            from: Vec3::new(0.0, 0.0, 0.2),
            to: Vec3::new(0.05, -0.02, -0.1),
            radius: 0.004,
            colour: [1.0; 4],
        });
        let mut m = Mesh::default();
        tessellate(&s, &mut m);
        assert_eq!(m.two_sided, 0);
        let mut checked = 0;
        for t in m.indices.chunks(3) {
            let p = |k: usize| Vec3::from(m.vertices[t[k] as usize].position);
            let face = (p(1) - p(0)).cross(p(2) - p(0));
            let shortest = (p(1) - p(0))
                .length()
                .min((p(2) - p(1)).length())
                .min((p(0) - p(2)).length());
            if shortest < 1e-7 {
                continue; // at a pole: two corners coincide
            }
            let n: Vec3 = (0..3)
                .map(|k| Vec3::from(m.vertices[t[k] as usize].normal))
                .sum();
            assert!(face.dot(n) > 0.0, "triangle {t:?} faces inwards");
            checked += 1;
        }
        assert!(checked > 500);
    }

    #[test]
    fn a_sheet_is_its_grid_and_an_arrow_ends_at_its_tip() {
        let mut s = scene();
        let (rows, cols) = (3, 4);
        let positions: Vec<Vec3> = (0..rows * cols)
            .map(|i| Vec3::new((i % cols) as f32, (i / cols) as f32, 0.0))
            .collect();
        s.sheets.push(Sheet {
            rows,
            cols,
            chart: positions.iter().map(|p| p.truncate()).collect(),
            positions,
            normals: vec![Vec3::Z; rows * cols],
            colour: [1.0; 4],
            spacing: 0.5,
        });
        let mut m = Mesh::default();
        tessellate(&s, &mut m);
        assert_eq!(m.vertices.len(), 12);
        assert_eq!(m.indices.len(), 2 * 3 * 6);
        assert_eq!(m.vertices[11].chart, [6.0, 4.0]);
        let tip = Vec3::new(0.0, 0.0, -0.1);
        s.sheets.clear();
        s.arrows.push(Arrow {
            from: Vec3::new(0.0, 0.0, 0.2),
            to: tip,
            radius: 0.005,
            colour: [1.0; 4],
        });
        tessellate(&s, &mut m);
        let lowest = m
            .vertices
            .iter()
            .map(|v| v.position[2])
            .fold(f32::INFINITY, f32::min);
        assert!((lowest - tip.z).abs() < 1e-6);
    }
}
