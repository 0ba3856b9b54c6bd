//! Thick polylines with a constant pixel width, tessellated on the CPU into one
//! triangle strip per polyline (two vertices per point, mitred joins), drawn with the
//! anti-aliasing, butt ends and dashes of `shaders/lines.wgsl`.
//!
//! Because the strip has one quad per segment and adjacent quads share their mitre
//! edge, every pixel is covered once: translucent lines stay uniformly translucent and
//! the 1 px edge feather survives even when points are denser than pixels. The points
//! are first simplified on screen (sleeve fitting, within [`SIMPLIFY_TOLERANCE_PX`]):
//! a 2001-point curve becomes a few hundred segments, which keeps sub-pixel segments
//! from producing noisy normals and spares the rasteriser tens of thousands of sliver
//! triangles.

use bytemuck::{Pod, Zeroable};
use glam::Vec2;

use super::camera::Camera2d;
use super::colour::pack_straight;
use super::gpu::{PipelineParts, RendererConfig, pipeline, shader_module};
use super::scene::Polyline;

/// Largest distance of a dropped point from the simplified line, pixels.
pub const SIMPLIFY_TOLERANCE_PX: f32 = 0.2;
/// Mitre length limit, in half widths; sharper corners get a shorter mitre.
pub const MITER_LIMIT: f32 = 4.0;
/// Width of the anti-aliasing ramp outside the nominal edge, pixels.
const FEATHER_PX: f32 = 1.0;

const SHADER: &str = include_str!("../../shaders/lines.wgsl");

/// One strip vertex (see `LineIn` in `shaders/lines.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub(crate) struct LineVertex {
    /// Screen position, pixels.
    pub(crate) pos: [f32; 2],
    /// Signed distance from the centre line, arc length, half width, total length (px).
    pub(crate) edge: [f32; 4],
    /// Dash on / off lengths (px), zero for solid lines.
    pub(crate) dash: [f32; 2],
    /// Straight sRGB colour.
    pub(crate) colour: [u8; 4],
}

/// Reusable buffers of [`tessellate`]: screen points with their arc length (px), as
/// transformed and after simplification.
#[derive(Default)]
pub(crate) struct LineScratch {
    raw: Vec<(Vec2, f32)>,
    simplified: Vec<(Vec2, f32)>,
}

const ATTRIBUTES: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x4, 2 => Float32x2, 3 => Unorm8x4];

/// Append the strip of `line` as seen by `camera` to `vertices`/`indices`.
/// The scratch vectors are reused between calls to avoid allocation. Returns whether anything
/// was emitted (nothing for fewer than two distinct points, zero width or opacity, or
/// a line entirely outside the viewport).
pub(crate) fn tessellate(
    line: &Polyline,
    camera: &Camera2d,
    scratch: &mut LineScratch,
    vertices: &mut Vec<LineVertex>,
    indices: &mut Vec<u32>,
) -> bool {
    let mut width = line
        .width_m
        .map_or(line.width_px, |w| w * camera.pixels_per_metre);
    let mut colour = line.colour;
    if !(width.is_finite() && width > 0.0) {
        return false;
    }
    if width < 1.0 {
        // A hairline: one pixel wide, proportionally fainter.
        colour[3] *= width;
        width = 1.0;
    }
    let colour = pack_straight(colour);
    if colour[3] == 0 {
        return false;
    }
    let half_width = 0.5 * width;

    let LineScratch {
        raw,
        simplified: scratch,
    } = scratch;
    screen_points(line, camera, raw);
    simplify(raw, SIMPLIFY_TOLERANCE_PX, scratch);
    let n = scratch.len();
    if n < 2 || !visible(scratch, camera, half_width + FEATHER_PX) {
        return false;
    }
    let Ok(first) = u32::try_from(vertices.len()) else {
        log::warn!("polyline skipped: more than u32::MAX line vertices");
        return false;
    };

    let dash = match line.dash {
        Some(d) if d.on_px > 0.0 && d.off_px > 0.0 && (d.on_px + d.off_px).is_finite() => {
            [d.on_px, d.off_px]
        }
        _ => [0.0, 0.0],
    };
    let start_arc = scratch[0].1;
    let total = scratch[n - 1].1 - start_arc;
    let ext = half_width + FEATHER_PX;
    for i in 0..n {
        let (p, arc) = scratch[i];
        let d_prev = (i > 0).then(|| (p - scratch[i - 1].0).normalize_or_zero());
        let d_next = (i + 1 < n).then(|| (scratch[i + 1].0 - p).normalize_or_zero());
        let (tangent, scale, shift) = match (d_prev, d_next) {
            (None, Some(d)) => (d, 1.0, -FEATHER_PX),
            (Some(d), None) => (d, 1.0, FEATHER_PX),
            (Some(a), Some(b)) => {
                let sum = a + b;
                if sum.length_squared() < 1e-8 {
                    (a, 1.0, 0.0) // a full turnaround: cut square
                } else {
                    let t = sum.normalize();
                    let cos_half = t.perp().dot(a.perp());
                    (t, 1.0 / cos_half.max(1.0 / MITER_LIMIT), 0.0)
                }
            }
            (None, None) => unreachable!("n >= 2"),
        };
        let base = p + tangent * shift;
        let offset = tangent.perp() * (ext * scale);
        let along = arc - start_arc + shift;
        for (pos, cross) in [(base + offset, ext), (base - offset, -ext)] {
            vertices.push(LineVertex {
                pos: pos.to_array(),
                edge: [cross, along, half_width, total],
                dash,
                colour,
            });
        }
    }
    for i in 0..(n as u32 - 1) {
        let b = first + 2 * i;
        indices.extend_from_slice(&[b, b + 1, b + 2, b + 1, b + 3, b + 2]);
    }
    true
}

/// The finite points of `line` on screen with their arc length in pixels (measured
/// along all the points, so dashes do not crawl as the simplification changes),
/// without exact repeats.
fn screen_points(line: &Polyline, camera: &Camera2d, out: &mut Vec<(Vec2, f32)>) {
    out.clear();
    let mut arc = 0.0f32;
    for &w in &line.points {
        let s = camera.world_to_screen(w);
        if !s.is_finite() {
            continue;
        }
        if let Some(&(prev, _)) = out.last() {
            let step = (s - prev).length();
            if step < 1e-4 {
                continue;
            }
            arc += step;
        }
        out.push((s, arc));
    }
}

/// Sleeve-fitting simplification (Zhao & Saalfeld): from each kept point, extend the
/// segment while every skipped point stays within `tolerance` of it. First and last
/// points are kept. O(n).
fn simplify(points: &[(Vec2, f32)], tolerance: f32, out: &mut Vec<(Vec2, f32)>) {
    out.clear();
    let Some(&first) = points.first() else {
        return;
    };
    out.push(first);
    let mut anchor = first.0;
    // Directions (angles relative to `reference`) the segment may still take, and the
    // farthest skipped point: the run must move away from the anchor.
    let mut reference: Option<Vec2> = None;
    let (mut lo, mut hi, mut reach) = (-std::f32::consts::PI, std::f32::consts::PI, 0.0f32);
    for j in 1..points.len() {
        let p = points[j].0;
        let mut v = p - anchor;
        let mut r = v.length();
        if r <= tolerance {
            continue;
        }
        let mut dir = *reference.get_or_insert(v / r);
        let mut a = dir.perp_dot(v).atan2(dir.dot(v));
        if a < lo || a > hi || r < reach - tolerance {
            // p cannot be reached: keep the previous point and start again from it.
            out.push(points[j - 1]);
            anchor = points[j - 1].0;
            (lo, hi, reach) = (-std::f32::consts::PI, std::f32::consts::PI, 0.0);
            v = p - anchor;
            r = v.length();
            dir = v / r;
            reference = Some(dir);
            a = 0.0;
        }
        let half = (tolerance / r).asin();
        lo = lo.max(a - half);
        hi = hi.min(a + half);
        reach = reach.max(r);
    }
    if let Some(&last) = points.last()
        && out.last().is_some_and(|k| k.0 != last.0)
    {
        out.push(last);
    }
}

/// Whether the points' bounding box, grown by `margin` px, meets the viewport.
fn visible(points: &[(Vec2, f32)], camera: &Camera2d, margin: f32) -> bool {
    let (lo, hi) = points.iter().fold(
        (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY)),
        |(lo, hi), &(p, _)| (lo.min(p), hi.max(p)),
    );
    let vp = camera.viewport.as_vec2();
    hi.x >= -margin && hi.y >= -margin && lo.x <= vp.x + margin && lo.y <= vp.y + margin
}

pub(crate) fn create_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    config: &RendererConfig,
) -> wgpu::RenderPipeline {
    let module = shader_module(device, "bernstein lines", SHADER);
    let buffers = [Some(wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<LineVertex>() as wgpu::BufferAddress,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRIBUTES,
    })];
    pipeline(
        device,
        config,
        PipelineParts {
            label: "bernstein lines",
            layout,
            module: &module,
            vs: "vs_line",
            fs: "fs_line",
            buffers: &buffers,
            topology: wgpu::PrimitiveTopology::TriangleList,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::UVec2;

    fn camera() -> Camera2d {
        Camera2d::new(Vec2::ZERO, 100.0, UVec2::new(200, 200))
    }

    fn run(line: &Polyline) -> (Vec<LineVertex>, Vec<u32>) {
        run_with(line, &camera())
    }

    fn run_with(line: &Polyline, camera: &Camera2d) -> (Vec<LineVertex>, Vec<u32>) {
        let (mut s, mut v, mut i) = (LineScratch::default(), Vec::new(), Vec::new());
        tessellate(line, camera, &mut s, &mut v, &mut i);
        (v, i)
    }

    #[test]
    fn straight_line_is_one_quad_of_the_right_width() {
        let pts = vec![Vec2::new(-0.5, 0.0), Vec2::new(0.5, 0.0)];
        let line = Polyline::new(pts, [0.0, 0.0, 0.0, 1.0], 4.0);
        let (v, i) = run(&line);
        assert_eq!((v.len(), i.len()), (4, 6));
        // Screen y of the two sides: centre 100 px, ± (2 + 1 feather).
        let ys: Vec<f32> = v.iter().map(|v| v.pos[1]).collect();
        assert_eq!(ys, vec![103.0, 97.0, 103.0, 97.0]);
        // Ends extended by the feather, arc length measured in pixels.
        assert_eq!(v[0].pos[0], 49.0);
        assert_eq!(v[3].pos[0], 151.0);
        assert_eq!(v[0].edge, [3.0, -1.0, 2.0, 100.0]);
    }

    /// Distance from `p` to the polyline through `line`.
    fn distance_to(line: &[(Vec2, f32)], p: Vec2) -> f32 {
        line.windows(2)
            .map(|w| {
                let (a, b) = (w[0].0, w[1].0);
                let h = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
                (p - a - (b - a) * h).length()
            })
            .fold(f32::INFINITY, f32::min)
    }

    #[test]
    fn a_band_is_as_wide_as_its_width_in_metres_at_any_zoom() {
        for ppm in [100.0, 400.0] {
            let mut cam = camera();
            cam.pixels_per_metre = ppm;
            let band = Polyline::band(Vec2::ZERO, Vec2::new(0.1, 0.0), [1.0; 4], 0.05);
            let (v, _) = run_with(&band, &cam);
            let half = v[0].edge[2];
            assert!((half - 0.5 * 0.05 * ppm).abs() < 1e-3, "{half} at {ppm}");
        }
    }

    #[test]
    fn dense_collinear_points_become_one_segment() {
        let pts: Vec<Vec2> = (0..=1000)
            .map(|k| Vec2::new(k as f32 * 1e-4, 0.0))
            .collect();
        let line = Polyline::new(pts, [0.0, 0.0, 0.0, 1.0], 1.0);
        let (mut raw, mut s) = (Vec::new(), Vec::new());
        screen_points(&line, &camera(), &mut raw);
        simplify(&raw, SIMPLIFY_TOLERANCE_PX, &mut s);
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].0, Vec2::new(100.0, 100.0));
        assert!((s[1].0.x - 110.0).abs() < 1e-3 && (s[1].1 - 10.0).abs() < 1e-3);
    }

    #[test]
    fn simplified_curve_stays_within_tolerance() {
        // A spiral with a doubling back and a sharp corner: 4000 points.
        let mut pts: Vec<Vec2> = (0..3000)
            .map(|k| {
                let t = k as f32 / 3000.0 * 12.0;
                Vec2::new(t.cos(), t.sin()) * (0.05 + 0.05 * t)
            })
            .collect();
        let end = *pts.last().unwrap();
        pts.extend((0..500).map(|k| end - Vec2::new(k as f32 * 1e-3, 0.0)));
        pts.extend((0..500).map(|k| end - Vec2::new(0.5 - k as f32 * 2e-3, k as f32 * 1e-3)));
        let line = Polyline::new(pts, [0.0, 0.0, 0.0, 1.0], 1.0);
        let cam = Camera2d::new(Vec2::ZERO, 300.0, UVec2::new(800, 800));
        let (mut raw, mut s) = (Vec::new(), Vec::new());
        screen_points(&line, &cam, &mut raw);
        simplify(&raw, SIMPLIFY_TOLERANCE_PX, &mut s);
        assert!(
            s.len() < raw.len() / 5,
            "{} of {} points kept",
            s.len(),
            raw.len()
        );
        for &(p, _) in &raw {
            let d = distance_to(&s, p);
            assert!(d <= SIMPLIFY_TOLERANCE_PX + 1e-3, "{p} is {d} px off");
        }
        assert_eq!(s.first().unwrap().0, raw[0].0);
        assert_eq!(s.last().unwrap().0, raw.last().unwrap().0);
        // Arc lengths come from the original points.
        assert!(s.windows(2).all(|w| w[1].1 > w[0].1));
    }

    #[test]
    fn mitre_keeps_the_perpendicular_width() {
        let pts = vec![Vec2::new(-0.5, 0.0), Vec2::ZERO, Vec2::new(0.0, 0.5)];
        let line = Polyline::new(pts, [0.0, 0.0, 0.0, 1.0], 2.0);
        let (v, _) = run(&line);
        // Corner at screen (100, 100); a right angle has a mitre of sqrt(2) · 2 px.
        let corner = Vec2::from(v[2].pos) - Vec2::new(100.0, 100.0);
        assert!((corner.length() - 2.0 * std::f32::consts::SQRT_2).abs() < 1e-4);
    }

    #[test]
    fn degenerate_lines_emit_nothing() {
        let c = [0.0, 0.0, 0.0, 1.0];
        for line in [
            Polyline::new(vec![], c, 1.0),
            Polyline::new(vec![Vec2::ONE], c, 1.0),
            Polyline::new(vec![Vec2::ONE, Vec2::ONE], c, 1.0),
            Polyline::new(vec![Vec2::ZERO, Vec2::ONE], c, 0.0),
            Polyline::new(vec![Vec2::ZERO, Vec2::ONE], c, f32::NAN),
            Polyline::new(vec![Vec2::ZERO, Vec2::ONE], [0.0; 4], 1.0),
            Polyline::new(vec![Vec2::splat(50.0), Vec2::splat(60.0)], c, 1.0),
        ] {
            assert_eq!(run(&line).0.len(), 0, "{line:?}");
        }
        let with_nan = Polyline::new(vec![Vec2::ZERO, Vec2::NAN, Vec2::new(0.5, 0.0)], c, 1.0);
        assert_eq!(run(&with_nan).0.len(), 4);
    }
}
