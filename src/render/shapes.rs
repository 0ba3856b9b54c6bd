//! Discs, capsules and the base marker as signed-distance shapes in instanced quads
//! (`shaders/shapes.wgsl`).
//!
//! An arm posture is one chain: every fragment evaluates the union of all its link
//! capsules and joint discs, so a translucent ghost has one uniform opacity. The chain
//! is rasterised as one quad per link around that link only, and a pixel is written by
//! the quad of its nearest link alone, so nothing is blended twice and the large empty
//! bounding box of an arm costs nothing. Arms with more than [`MAX_CHAIN_POINTS`]
//! joints are split into chains sharing a joint (where a translucent arm then shows a
//! slightly denser joint).

use bytemuck::{Pod, Zeroable};
use glam::Vec2;

use super::camera::Camera2d;
use super::colour::Rgba;
use super::colour::pack_straight;
use super::gpu::{PipelineParts, RendererConfig, pipeline, shader_module};
use super::scene::{ArmPose, BaseMarker, Marker, MarkerShape};

/// Joints one shape instance can hold.
pub const MAX_CHAIN_POINTS: usize = 8;

const SHADER: &str = include_str!("../../shaders/shapes.wgsl");

const KIND_CHAIN: f32 = 0.0;
const KIND_SQUARE: f32 = 1.0;
const KIND_MOUNT: f32 = 2.0;

/// One quad of `shaders/shapes.wgsl` (`ShapeIn`). All lengths in screen pixels.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub(crate) struct ShapeInstance {
    /// Up to eight points, two per row.
    pub(crate) points: [[f32; 4]; 4],
    /// Quad: the segment a → b (a = b for a point), grown by `reach` on all sides.
    pub(crate) quad: [f32; 4],
    /// Link half width, disc radius (or marker size), outline width, opacity.
    pub(crate) params: [f32; 4],
    /// Kind, number of points, number of discs, owning link (−1: none).
    pub(crate) info: [f32; 4],
    pub(crate) fill: [u8; 4],
    pub(crate) fill2: [u8; 4],
    pub(crate) outline: [u8; 4],
    /// Growth of the quad beyond the segment, pixels.
    pub(crate) reach: f32,
}

const ATTRIBUTES: [wgpu::VertexAttribute; 11] = wgpu::vertex_attr_array![
    0 => Float32x4, 1 => Float32x4, 2 => Float32x4, 3 => Float32x4,
    4 => Float32x4, 5 => Float32x4, 6 => Float32x4,
    7 => Unorm8x4, 8 => Unorm8x4, 9 => Unorm8x4, 10 => Float32,
];

fn finite_or(v: f32, default: f32) -> f32 {
    if v.is_finite() { v } else { default }
}

struct Style {
    half_width: f32,
    radius: f32,
    outline_width: f32,
    alpha: f32,
    fill: Rgba,
    fill2: Rgba,
    outline: Rgba,
}

/// The instance drawing `points` in the quad around `points[owner]..points[owner + 1]`
/// (`owner = None`: around `points[0]`).
fn instance(
    kind: f32,
    points: &[Vec2],
    n_discs: usize,
    owner: Option<usize>,
    style: &Style,
    reach: f32,
) -> ShapeInstance {
    let mut packed = [[0.0f32; 4]; 4];
    for (k, p) in points.iter().take(MAX_CHAIN_POINTS).enumerate() {
        packed[k / 2][2 * (k % 2)] = p.x;
        packed[k / 2][2 * (k % 2) + 1] = p.y;
    }
    let (a, b) = match owner {
        Some(i) => (points[i], points[i + 1]),
        None => (points[0], points[0]),
    };
    ShapeInstance {
        points: packed,
        quad: [a.x, a.y, b.x, b.y],
        params: [
            style.half_width,
            style.radius,
            style.outline_width,
            style.alpha,
        ],
        info: [
            kind,
            points.len() as f32,
            n_discs as f32,
            owner.map_or(-1.0, |i| i as f32),
        ],
        fill: pack_straight(style.fill),
        fill2: pack_straight(style.fill2),
        outline: pack_straight(style.outline),
        reach,
    }
}

/// Whether the instance's quad (its axis-aligned hull) meets the viewport.
fn on_screen(i: &ShapeInstance, camera: &Camera2d) -> bool {
    let vp = camera.viewport.as_vec2();
    let [ax, ay, bx, by] = i.quad;
    let r = i.reach;
    let finite = i.quad.iter().all(|v| v.is_finite()) && r.is_finite();
    finite
        && ax.max(bx) + r >= 0.0
        && ay.max(by) + r >= 0.0
        && ax.min(bx) - r <= vp.x
        && ay.min(by) - r <= vp.y
}

/// Append the instances of one arm posture (base marker first, then the chain).
pub(crate) fn push_arm(arm: &ArmPose, camera: &Camera2d, out: &mut Vec<ShapeInstance>) {
    let alpha = finite_or(arm.alpha, 0.0).clamp(0.0, 1.0);
    let points: Vec<Vec2> = arm
        .joints
        .iter()
        .filter(|p| p.is_finite())
        .map(|&p| camera.world_to_screen(p))
        .filter(|s| s.is_finite())
        .collect();
    if alpha == 0.0 || points.is_empty() {
        return;
    }
    if points.len() != arm.joints.len() {
        log::warn!(
            "arm: {} of {} joints are not finite and were skipped",
            arm.joints.len() - points.len(),
            arm.joints.len()
        );
    }
    let ppm = camera.pixels_per_metre;
    let size = |metres: f32| (finite_or(metres, 0.0) * ppm).max(0.0);
    let outline_width = finite_or(arm.outline_width_px, 0.0).clamp(0.0, 32.0);
    let style = Style {
        half_width: size(0.5 * arm.link_width),
        radius: size(arm.joint_radius),
        outline_width,
        alpha,
        fill: arm.link_colour,
        fill2: arm.joint_colour,
        outline: arm.outline_colour,
    };
    let mut push = |i: ShapeInstance| {
        if on_screen(&i, camera) {
            out.push(i);
        }
    };

    let base = &points[..1];
    match arm.base {
        BaseMarker::None => {}
        BaseMarker::Square { half_size } => {
            let s = Style {
                radius: size(half_size),
                ..style
            };
            push(instance(
                KIND_SQUARE,
                base,
                0,
                None,
                &s,
                1.5 * s.radius + outline_width + 2.0,
            ));
        }
        BaseMarker::Mount { size: height } => {
            let s = Style {
                radius: size(height),
                ..style
            };
            push(instance(
                KIND_MOUNT,
                base,
                0,
                None,
                &s,
                1.5 * s.radius + outline_width + 2.0,
            ));
        }
    }

    let reach = style.half_width.max(style.radius) + outline_width + 2.0;
    let n = points.len();
    let mut start = 0;
    loop {
        let end = (start + MAX_CHAIN_POINTS).min(n);
        let chunk = &points[start..end];
        // Discs on every joint but the endpoint (unless asked for).
        let last_disc = if arm.endpoint_disc { n } else { n - 1 };
        let n_discs = last_disc.max(1).min(end) - start;
        if chunk.len() == 1 {
            push(instance(KIND_CHAIN, chunk, n_discs, None, &style, reach));
        }
        for link in 0..chunk.len().saturating_sub(1) {
            push(instance(
                KIND_CHAIN,
                chunk,
                n_discs,
                Some(link),
                &style,
                reach,
            ));
        }
        if end == n {
            break;
        }
        start = end - 1;
    }
}

/// Append the instance of one marker.
pub(crate) fn push_marker(marker: &Marker, camera: &Camera2d, out: &mut Vec<ShapeInstance>) {
    let centre = camera.world_to_screen(marker.position);
    let radius = finite_or(marker.radius_px, 0.0).max(0.0);
    if !centre.is_finite() || radius == 0.0 {
        return;
    }
    let outline_width = finite_or(marker.outline_width_px, 0.0).clamp(0.0, radius);
    let style = Style {
        half_width: 0.0,
        radius,
        outline_width,
        alpha: 1.0,
        fill: marker.fill,
        fill2: marker.fill,
        outline: marker.outline,
    };
    let reach = radius + 2.0;
    let i = match marker.shape {
        MarkerShape::Disc => instance(KIND_CHAIN, &[centre], 1, None, &style, reach),
        MarkerShape::Square => instance(KIND_SQUARE, &[centre], 0, None, &style, reach),
    };
    if on_screen(&i, camera) {
        out.push(i);
    }
}

pub(crate) fn create_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    config: &RendererConfig,
) -> wgpu::RenderPipeline {
    let module = shader_module(device, "bernstein shapes", SHADER);
    let buffers = [Some(wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<ShapeInstance>() as wgpu::BufferAddress,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &ATTRIBUTES,
    })];
    pipeline(
        device,
        config,
        PipelineParts {
            label: "bernstein shapes",
            layout,
            module: &module,
            vs: "vs_shape",
            fs: "fs_shape",
            buffers: &buffers,
            topology: wgpu::PrimitiveTopology::TriangleStrip,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::UVec2;

    fn camera() -> Camera2d {
        Camera2d::new(Vec2::ZERO, 100.0, UVec2::new(400, 400))
    }

    #[test]
    fn arm_is_base_plus_one_quad_per_link() {
        let joints = vec![Vec2::ZERO, Vec2::new(0.3, 0.0), Vec2::new(0.3, 0.3)];
        let mut out = Vec::new();
        push_arm(&ArmPose::new(joints), &camera(), &mut out);
        assert_eq!(out.len(), 3);
        assert_eq!(out[0].info[0], KIND_MOUNT);
        assert_eq!(out[1].info, [KIND_CHAIN, 3.0, 2.0, 0.0]);
        assert_eq!(out[2].info, [KIND_CHAIN, 3.0, 2.0, 1.0]);
        // Screen points: base at the viewport centre, y down; both quads see all joints.
        assert_eq!(out[1].points, out[2].points);
        assert_eq!(out[1].points[0], [200.0, 200.0, 230.0, 200.0]);
        assert_eq!(out[1].points[1][..2], [230.0, 170.0]);
        assert_eq!(out[2].quad, [230.0, 200.0, 230.0, 170.0]);
    }

    #[test]
    fn long_arms_are_split_sharing_a_joint() {
        let joints: Vec<Vec2> = (0..12).map(|k| Vec2::new(0.01 * k as f32, 0.0)).collect();
        let mut arm = ArmPose::new(joints);
        arm.base = BaseMarker::None;
        arm.endpoint_disc = true;
        let mut out = Vec::new();
        push_arm(&arm, &camera(), &mut out);
        // 7 + 4 links in two chains of 8 and 5 joints.
        assert_eq!(out.len(), 11);
        assert_eq!(out[0].info[1..3], [8.0, 8.0]);
        assert_eq!(out[7].info[1..], [5.0, 5.0, 0.0]);
        assert_eq!(out[7].points[0][..2], out[0].points[3][2..]);
    }

    #[test]
    fn invisible_things_are_skipped() {
        let mut out = Vec::new();
        push_arm(
            &ArmPose::new(vec![Vec2::ZERO]).ghost(0.0),
            &camera(),
            &mut out,
        );
        push_arm(&ArmPose::new(vec![Vec2::NAN]), &camera(), &mut out);
        push_marker(
            &Marker::disc(Vec2::splat(100.0), 4.0, [1.0; 4]),
            &camera(),
            &mut out,
        );
        push_marker(
            &Marker::disc(Vec2::ZERO, 0.0, [1.0; 4]),
            &camera(),
            &mut out,
        );
        assert!(out.is_empty());
    }
}
