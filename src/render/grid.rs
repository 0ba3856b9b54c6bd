//! The background fill and the metric [`Grid`] (`shaders/background.wgsl`), both drawn as
//! grid lines (the fill is one line as wide as the viewport, [`fill_line`]).
//!
//! Grid lines are generated on the CPU for the visible part of the world: one
//! instanced quad per line, snapped to the pixel grid, its colour mixed over the
//! background in advance (opaque), so a crossing of two lines looks like either line
//! and minor, major and axis lines simply paint over each other in that order. A
//! family whose lines come closer than 8 px fades out, and is skipped below 3 px.

use bytemuck::{Pod, Zeroable};

use super::camera::Camera2d;
use super::colour::Rgba;
use super::colour::pack_straight;
use super::gpu::{PipelineParts, RendererConfig, pipeline};
use super::scene::Grid;

/// One grid line (see `GridIn` in `shaders/background.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub(crate) struct GridLine {
    /// Centre (x of a vertical line, y of a horizontal one), width (px), vertical (1/0),
    /// unused.
    pub(crate) line: [f32; 4],
    pub(crate) colour: [u8; 4],
}

const ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x4, 1 => Unorm8x4];

/// More lines than this per family and axis are not drawn (they would be < 3 px apart
/// on any screen anyway).
const MAX_LINES: i64 = 4096;

/// Opacity of a family whose lines are `spacing_px` apart: full from 8 px, zero below
/// 3 px (smoothstep in between).
fn fade(spacing_px: f32) -> f32 {
    let t = ((spacing_px - 3.0) / 5.0).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// `top` (straight alpha, scaled by `alpha`) over `bottom` (straight alpha), both sRGB.
fn mix_over(top: Rgba, alpha: f32, bottom: Rgba) -> Rgba {
    let a = (top[3] * alpha).clamp(0.0, 1.0);
    let out_a = a + bottom[3] * (1.0 - a);
    if out_a <= 0.0 {
        return [0.0; 4];
    }
    let ch = |i: usize| (top[i] * a + bottom[i] * bottom[3] * (1.0 - a)) / out_a;
    [ch(0), ch(1), ch(2), out_a]
}

/// Screen coordinate of the centre of a `width` px line at `x`, snapped so that its
/// edges fall on pixel boundaries (a 1 px line covers exactly one pixel).
fn snap(x: f32, width: f32) -> f32 {
    (x - 0.5 * width + 0.5).floor() + 0.5 * width
}

fn sane(v: f32) -> bool {
    v.is_finite()
}

/// Append the lines of `grid` over `background` as seen by `camera`.
pub(crate) fn push_grid(grid: &Grid, background: Rgba, camera: &Camera2d, out: &mut Vec<GridLine>) {
    let ppm = camera.pixels_per_metre;
    let origin = camera.world_to_screen(grid.origin);
    if !(sane(ppm) && origin.is_finite()) {
        log::warn!(
            "grid skipped: origin {:?} at {ppm} px/m is not finite",
            grid.origin
        );
        return;
    }
    let (lo, hi) = camera.visible_world();
    let width = |w: f32| if sane(w) { w.clamp(0.0, 64.0) } else { 0.0 };
    let families = [
        (
            grid.minor_spacing,
            grid.minor_colour,
            width(grid.minor_width_px),
        ),
        (
            grid.major_spacing,
            grid.major_colour,
            width(grid.major_width_px),
        ),
    ];
    for (spacing, colour, w) in families {
        let spacing_px = spacing * ppm;
        let alpha = if sane(spacing_px) {
            fade(spacing_px)
        } else {
            0.0
        };
        if alpha <= 0.0 || w <= 0.0 {
            continue;
        }
        let c = pack_straight(mix_over(colour, alpha, background));
        for (axis, vertical) in [(0usize, 1.0f32), (1, 0.0)] {
            let (o, a, b) = (grid.origin[axis], lo[axis], hi[axis]);
            let k0 = ((a - o) / spacing).floor() as i64;
            let k1 = ((b - o) / spacing).ceil() as i64;
            if k1 - k0 > MAX_LINES {
                continue;
            }
            for k in k0..=k1 {
                let world = o + k as f32 * spacing;
                let mut p = grid.origin;
                p[axis] = world;
                let s = camera.world_to_screen(p)[axis];
                out.push(GridLine {
                    line: [snap(s, w), w, vertical, 0.0],
                    colour: c,
                });
            }
        }
    }
    let w = width(grid.axis_width_px);
    if w > 0.0 {
        let c = pack_straight(mix_over(grid.axis_colour, 1.0, background));
        for (axis, vertical) in [(0usize, 1.0f32), (1, 0.0)] {
            out.push(GridLine {
                line: [snap(origin[axis], w), w, vertical, 0.0],
                colour: c,
            });
        }
    }
}

/// The background fill of a `viewport` (px) as a grid line: one vertical line as wide as
/// the viewport, centred on it, so that every pixel is fully covered. The fill and the grid
/// share one pipeline (one shader program fewer to compile and link when the app starts).
pub(crate) fn fill_line(background: Rgba, viewport: [f32; 2]) -> GridLine {
    GridLine {
        line: [0.5 * viewport[0], viewport[0], 1.0, 0.0],
        colour: pack_straight(background),
    }
}

/// The pipeline of the grid lines and of the background fill ([`fill_line`]).
pub(crate) fn create_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    config: &RendererConfig,
    module: &wgpu::ShaderModule,
) -> wgpu::RenderPipeline {
    let buffers = [Some(wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<GridLine>() as wgpu::BufferAddress,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &ATTRIBUTES,
    })];
    pipeline(
        device,
        config,
        PipelineParts {
            label: "bernstein grid",
            layout,
            module,
            vs: "vs_grid",
            fs: "fs_grid",
            buffers: &buffers,
            topology: wgpu::PrimitiveTopology::TriangleStrip,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{UVec2, Vec2};

    #[test]
    fn snapping_puts_edges_on_pixel_boundaries() {
        assert_eq!(snap(10.3, 1.0), 10.5);
        assert_eq!(snap(10.9, 1.0), 10.5);
        assert_eq!(snap(10.3, 2.0), 10.0);
        assert_eq!(snap(10.6, 2.0), 11.0);
    }

    #[test]
    fn lines_cover_the_view_and_dense_families_vanish() {
        let cam = Camera2d::new(Vec2::ZERO, 1000.0, UVec2::new(400, 200));
        let mut out = Vec::new();
        push_grid(&Grid::default(), [1.0; 4], &cam, &mut out);
        // x from −0.2 to 0.2 m: 41 minor (1 cm) and 9 major (5 cm) lines, give or take
        // one at each edge, and the axis.
        let vertical = out.iter().filter(|l| l.line[2] == 1.0).count();
        assert!((41 + 9 + 1..=45 + 13 + 1).contains(&vertical), "{vertical}");
        assert!(out.iter().all(|l| l.line[0] > -2.0 && l.line[0] < 402.0));
        out.clear();
        // At 200 px/m the 1 cm lines are 2 px apart: only major lines and axes remain.
        let far = Camera2d::new(Vec2::ZERO, 200.0, UVec2::new(400, 200));
        push_grid(&Grid::default(), [1.0; 4], &far, &mut out);
        assert!(
            (41 + 21 + 2..=45 + 25 + 2).contains(&out.len()),
            "{}",
            out.len()
        );
    }

    #[test]
    fn colours_are_mixed_over_the_background() {
        let c = mix_over([0.0, 0.0, 0.0, 0.25], 1.0, [1.0, 1.0, 1.0, 1.0]);
        assert_eq!(c, [0.75, 0.75, 0.75, 1.0]);
        assert_eq!(mix_over([0.0; 4], 1.0, [0.0; 4]), [0.0; 4]);
    }
}
