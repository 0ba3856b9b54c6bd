//! The 3-D canvas's perspective camera, orbiting a target.

use glam::{Mat4, UVec2, Vec2, Vec3, Vec4};

/// A perspective camera orbiting `target`: `yaw` about z from the +x axis, `pitch` the
/// elevation above the xy plane (both radians), `distance` metres from the target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    pub target: Vec3,
    pub yaw: f32,
    pub pitch: f32,
    pub distance: f32,
    /// Vertical field of view [rad].
    pub fov_y: f32,
    /// Physical pixels.
    pub viewport: UVec2,
}

/// The steepest pitch: looking straight down would leave "up" undefined.
pub const MAX_PITCH: f32 = 89.5 * std::f32::consts::PI / 180.0;

impl OrbitCamera {
    /// A camera behind and to the left of a writer at the origin facing +x, looking
    /// down at 42° on `target` from `distance`.
    pub fn new(target: Vec3, distance: f32, viewport: UVec2) -> Self {
        Self {
            target,
            yaw: std::f32::consts::PI + 0.75,
            pitch: 42f32.to_radians(),
            distance,
            fov_y: 35f32.to_radians(),
            viewport,
        }
    }

    /// The same view at another viewport size.
    pub fn with_viewport(mut self, viewport: UVec2) -> Self {
        self.viewport = viewport;
        self
    }

    /// A camera from the default direction whose view just holds the box `lo..hi`.
    pub fn fitted(lo: Vec3, hi: Vec3, viewport: UVec2) -> Self {
        let corners: Vec<Vec3> = (0..8)
            .map(|k| {
                Vec3::new(
                    if k & 1 == 0 { lo.x } else { hi.x },
                    if k & 2 == 0 { lo.y } else { hi.y },
                    if k & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect();
        Self::new(Vec3::ZERO, 1.0, viewport).fit(&corners)
    }

    /// The same direction, from the nearest distance at which all `points` are in the
    /// picture (with 4 % to spare), aimed so that they are centred in it.
    pub fn fit(mut self, points: &[Vec3]) -> Self {
        let finite = || points.iter().copied().filter(|p| p.is_finite());
        let (lo, hi) = finite().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(p), hi.max(p)),
        );
        if lo.x > hi.x {
            return self;
        }
        self.target = 0.5 * (lo + hi);
        self.distance = 1.0;
        let (right, up, back) = self.basis();
        let (tx, ty) = ((0.5 * self.fov_x()).tan(), (0.5 * self.fov_y).tan());
        // Centre the points' extent across the picture (orthographically: close enough
        // for a first view), then back off until every one is inside.
        let span = |axis: Vec3| {
            finite().fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), p| {
                let x = (p - self.target).dot(axis);
                (a.min(x), b.max(x))
            })
        };
        let (r0, r1) = span(right);
        let (u0, u1) = span(up);
        self.target += 0.5 * (r0 + r1) * right + 0.5 * (u0 + u1) * up;
        let distance = |c: &Self| {
            finite().fold(1e-3_f32, |d, p| {
                let o = p - c.target;
                let z = o.dot(back);
                d.max(z + o.dot(right).abs() / tx)
                    .max(z + o.dot(up).abs() / ty)
                    .max(z / 0.9)
            })
        };
        // Perspective makes the near side larger: centre the projected extent, again.
        self.distance = distance(&self);
        let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        let vp = self.view_projection();
        for p in finite() {
            let c = vp * p.extend(1.0);
            if c.w > 0.0 {
                let ndc = c.truncate().truncate() / c.w;
                lo = lo.min(ndc);
                hi = hi.max(ndc);
            }
        }
        if lo.x <= hi.x {
            let mid = 0.5 * (lo + hi);
            self.target += self.distance * (mid.x * tx * right + mid.y * ty * up);
        }
        let d = distance(&self);
        self.distance = 1.04 * d;
        self
    }

    /// Straight down on the target, the writer's right to the right and forward up (the
    /// view of the unrolled paper).
    pub fn from_above(mut self) -> Self {
        self.yaw = std::f32::consts::PI;
        self.pitch = MAX_PITCH;
        self
    }

    /// Horizontal field of view [rad].
    pub fn fov_x(&self) -> f32 {
        2.0 * ((0.5 * self.fov_y).tan() * self.aspect()).atan()
    }

    fn aspect(&self) -> f32 {
        let v = self.viewport.max(UVec2::ONE).as_vec2();
        v.x / v.y
    }

    /// Where the camera is.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(cp * cy, cp * sy, sp)
    }

    /// World → view (right-handed: the camera looks down −z, y up on screen).
    pub fn view(&self) -> Mat4 {
        let eye = self.eye();
        let (s, u, back) = self.basis();
        let f = -back;
        Mat4::from_cols(
            Vec4::new(s.x, u.x, -f.x, 0.0),
            Vec4::new(s.y, u.y, -f.y, 0.0),
            Vec4::new(s.z, u.z, -f.z, 0.0),
            Vec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
        )
    }

    /// The camera's right, up and back directions in the world (the rows of
    /// [`OrbitCamera::view`]'s rotation).
    pub fn basis(&self) -> (Vec3, Vec3, Vec3) {
        let f = (self.target - self.eye()).normalize();
        let s = f.cross(Vec3::Z).normalize();
        (s, s.cross(f), -f)
    }

    /// View → clip: an infinite perspective with reversed depth (the near plane at
    /// depth 1, infinity at 0), WebGPU's z ∈ [0, 1].
    pub fn projection(&self) -> Mat4 {
        let f = 1.0 / (0.5 * self.fov_y).tan();
        let near = self.near();
        Mat4::from_cols(
            Vec4::new(f / self.aspect(), 0.0, 0.0, 0.0),
            Vec4::new(0.0, f, 0.0, 0.0),
            Vec4::new(0.0, 0.0, 0.0, -1.0),
            Vec4::new(0.0, 0.0, near, 0.0),
        )
    }

    /// The near plane: a twentieth of the distance (nothing we draw comes closer).
    pub fn near(&self) -> f32 {
        0.05 * self.distance
    }

    pub fn view_projection(&self) -> Mat4 {
        self.projection() * self.view()
    }

    /// A world point in physical pixels of the viewport (origin top-left, y down), or
    /// `None` behind the camera.
    pub fn project(&self, p: Vec3) -> Option<Vec2> {
        let c = self.view_projection() * p.extend(1.0);
        if c.w <= 0.0 {
            return None;
        }
        let ndc = c.truncate() / c.w;
        let v = self.viewport.as_vec2();
        Some(Vec2::new(
            (ndc.x + 1.0) * 0.5 * v.x,
            (1.0 - ndc.y) * 0.5 * v.y,
        ))
    }

    /// Orbit by a drag of `delta` physical pixels: a drag across the whole height turns
    /// the view by 180°.
    pub fn orbit(&mut self, delta: Vec2) {
        let rate = std::f32::consts::PI / self.viewport.y.max(1) as f32;
        self.yaw -= delta.x * rate;
        self.pitch = (self.pitch + delta.y * rate).clamp(-MAX_PITCH, MAX_PITCH);
    }

    /// Move the target by a drag of `delta` physical pixels in the image plane.
    pub fn pan(&mut self, delta: Vec2) {
        let (right, up, _) = self.basis();
        let per_px = 2.0 * self.distance * (0.5 * self.fov_y).tan() / self.viewport.y.max(1) as f32;
        self.target += per_px * (-delta.x * right + delta.y * up);
    }

    /// Move closer (`factor` > 1) or away, within 1 mm … 100 m.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance / factor).clamp(1e-3, 100.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> OrbitCamera {
        let mut c = OrbitCamera::new(Vec3::new(0.3, 0.1, 0.05), 0.8, UVec2::new(640, 480));
        c.yaw = 2.3;
        c.pitch = 0.4;
        c
    }

    #[test]
    fn the_view_puts_the_eye_at_the_origin_and_the_target_straight_ahead() {
        let c = camera();
        let v = c.view();
        assert!((v * c.eye().extend(1.0)).truncate().length() < 1e-6);
        let t = (v * c.target.extend(1.0)).truncate();
        assert!(
            (t - Vec3::new(0.0, 0.0, -c.distance)).length() < 1e-5,
            "{t}"
        );
        // Rigid: lengths are kept.
        let p = Vec3::new(0.1, -0.2, 0.3);
        let q = (v * p.extend(1.0)).truncate() - (v * Vec3::ZERO.extend(1.0)).truncate();
        assert!((q.length() - p.length()).abs() < 1e-5);
    }

    #[test]
    fn depth_is_reversed_one_at_the_near_plane_falling_with_distance() {
        let c = camera();
        let depth = |d: f32| {
            let p = (c.projection() * Vec4::new(0.0, 0.0, -d, 1.0)).to_array();
            p[2] / p[3]
        };
        assert!((depth(c.near()) - 1.0).abs() < 1e-6);
        assert!(depth(c.distance) < depth(0.5 * c.distance));
        assert!(depth(1e6) > 0.0 && depth(1e6) < 1e-6);
        // The target is in the middle of the picture.
        let s = c.project(c.target).unwrap();
        assert!((s - Vec2::new(320.0, 240.0)).length() < 1e-3, "{s}");
    }

    #[test]
    fn from_above_shows_the_writers_right_to_the_right_and_forward_up() {
        let c = camera().from_above();
        let centre = c.project(c.target).unwrap();
        let right = c.project(c.target - 0.05 * Vec3::Y).unwrap() - centre;
        let forward = c.project(c.target + 0.05 * Vec3::X).unwrap() - centre;
        assert!(right.x > 0.0 && right.y.abs() < 0.05 * right.x, "{right}");
        assert!(
            forward.y < 0.0 && forward.x.abs() < 0.05 * -forward.y,
            "{forward}"
        );
    }

    #[test]
    fn a_fitted_camera_sees_the_whole_box_and_orbiting_keeps_the_distance() {
        let lo = Vec3::new(-0.1, -0.3, 0.0);
        let hi = Vec3::new(0.5, 0.2, 0.4);
        let mut c = OrbitCamera::fitted(lo, hi, UVec2::new(800, 450));
        for _ in 0..3 {
            for k in 0..8 {
                let p = Vec3::new(
                    if k & 1 == 0 { lo.x } else { hi.x },
                    if k & 2 == 0 { lo.y } else { hi.y },
                    if k & 4 == 0 { lo.z } else { hi.z },
                );
                let s = c.project(p).unwrap();
                assert!(
                    s.x >= 0.0 && s.x <= 800.0 && s.y >= 0.0 && s.y <= 450.0,
                    "{s}"
                );
            }
            let d = c.distance;
            c.orbit(Vec2::new(130.0, -70.0));
            assert!(((c.eye() - c.target).length() - d).abs() < 1e-5);
        }
        c.orbit(Vec2::new(0.0, 1e6));
        assert!(c.pitch <= MAX_PITCH);
        c.zoom(f32::NAN);
        assert!(c.distance.is_finite());
    }

    #[test]
    fn panning_moves_the_target_in_the_image_plane() {
        let mut c = camera();
        let before = c.target;
        let eye_to_target = c.target - c.eye();
        c.pan(Vec2::new(40.0, -25.0));
        let moved = c.target - before;
        assert!(moved.length() > 0.0);
        assert!(moved.dot(eye_to_target).abs() < 1e-5 * moved.length().max(1e-9) * 10.0);
    }
}
