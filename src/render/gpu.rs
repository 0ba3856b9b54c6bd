//! Shared GPU plumbing: the target description, the per-frame uniform block, growable
//! buffers and the pipeline state every layer uses.

use std::borrow::Cow;

use bytemuck::{Pod, Zeroable};

use super::camera::Camera2d;
use super::colour::Rgba;
use super::scene::Scene;

/// WGSL shared by all shaders (uniform block, colour output, coverage).
const COMMON_WGSL: &str = include_str!("../../shaders/common.wgsl");

/// What the pipelines draw into. Must match the render pass they are used in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RendererConfig {
    /// Colour target format. `Unorm` formats get sRGB values written directly (as egui
    /// does); `*Srgb` formats get linear values and the GPU encodes them.
    pub target_format: wgpu::TextureFormat,
    /// MSAA sample count of the colour target (1 = none; edges are anti-aliased by
    /// the shaders either way).
    pub sample_count: u32,
    /// Depth/stencil attachment format of the pass, if it has one (depth is ignored).
    pub depth_format: Option<wgpu::TextureFormat>,
}

impl RendererConfig {
    /// A single-sampled target without depth, e.g. eframe's default window surface.
    pub fn new(target_format: wgpu::TextureFormat) -> Self {
        Self {
            target_format,
            sample_count: 1,
            depth_format: None,
        }
    }
}

/// The uniform block of `shaders/common.wgsl` (`Globals`), std140-compatible.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub(crate) struct Globals {
    viewport: [f32; 2],
    _unused: [f32; 2],
    background: Rgba,
}

impl Globals {
    /// The viewport [px] the globals describe.
    pub(crate) fn viewport(&self) -> [f32; 2] {
        self.viewport
    }

    pub(crate) fn new(scene: &Scene, camera: &Camera2d) -> Self {
        Self {
            viewport: camera.viewport.max(glam::UVec2::ONE).as_vec2().to_array(),
            _unused: [0.0; 2],
            background: clamp_colour(scene.background),
        }
    }
}

/// Components clamped to 0..1, non-finite ones → 0.
pub(crate) fn clamp_colour(c: Rgba) -> Rgba {
    c.map(|v| {
        if v.is_finite() {
            v.clamp(0.0, 1.0)
        } else {
            0.0
        }
    })
}

/// A background colour as the clear value of a target of `format`: clamped,
/// premultiplied by its alpha, and made linear when the target stores sRGB.
pub(crate) fn clear_value(background: Rgba, format: wgpu::TextureFormat) -> wgpu::Color {
    let c = clamp_colour(background);
    let a = c[3];
    let linear = |v: f32| {
        if format.is_srgb() {
            super::colour::srgb_to_linear(v)
        } else {
            v
        }
    };
    let ch = |v: f32| f64::from(linear(v) * a);
    wgpu::Color {
        r: ch(c[0]),
        g: ch(c[1]),
        b: ch(c[2]),
        a: f64::from(a),
    }
}

/// A GPU buffer that grows (to the next power of two) when the data outgrows it.
pub(crate) struct GrowBuffer {
    label: &'static str,
    usage: wgpu::BufferUsages,
    buffer: Option<wgpu::Buffer>,
    len: u64,
}

impl GrowBuffer {
    pub(crate) fn new(label: &'static str, usage: wgpu::BufferUsages) -> Self {
        Self {
            label,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            buffer: None,
            len: 0,
        }
    }

    /// Upload `data` (length a multiple of 4), reallocating only when it does not fit.
    pub(crate) fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, data: &[u8]) {
        self.len = data.len() as u64;
        if data.is_empty() {
            return;
        }
        let fits = self.buffer.as_ref().is_some_and(|b| b.size() >= self.len);
        if !fits {
            let size = self.len.next_power_of_two().max(4096);
            log::debug!("render: allocating {} buffer of {size} bytes", self.label);
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size,
                usage: self.usage,
                mapped_at_creation: false,
            }));
        }
        if let Some(buffer) = &self.buffer {
            queue.write_buffer(buffer, 0, data);
        }
    }

    /// The part written last, if any.
    pub(crate) fn slice(&self) -> Option<wgpu::BufferSlice<'_>> {
        match &self.buffer {
            Some(b) if self.len > 0 => Some(b.slice(..self.len)),
            _ => None,
        }
    }
}

/// A shader module from `shaders/common.wgsl` followed by `source`.
pub(crate) fn shader_module(
    device: &wgpu::Device,
    label: &'static str,
    source: &str,
) -> wgpu::ShaderModule {
    let mut wgsl = String::with_capacity(COMMON_WGSL.len() + source.len() + 1);
    wgsl.push_str(COMMON_WGSL);
    wgsl.push('\n');
    wgsl.push_str(source);
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(Cow::Owned(wgsl)),
    })
}

/// Everything about a pipeline except its shaders and vertex layout.
pub(crate) struct PipelineParts<'a> {
    pub(crate) label: &'static str,
    pub(crate) layout: &'a wgpu::PipelineLayout,
    pub(crate) module: &'a wgpu::ShaderModule,
    pub(crate) vs: &'static str,
    pub(crate) fs: &'static str,
    pub(crate) buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    pub(crate) topology: wgpu::PrimitiveTopology,
}

/// A pipeline drawing premultiplied colour over the target, no culling, ignoring depth.
pub(crate) fn pipeline(
    device: &wgpu::Device,
    config: &RendererConfig,
    parts: PipelineParts<'_>,
) -> wgpu::RenderPipeline {
    let depth_stencil = config.depth_format.map(|format| {
        let has_depth = format.has_depth_aspect();
        wgpu::DepthStencilState {
            format,
            depth_write_enabled: has_depth.then_some(false),
            depth_compare: has_depth.then_some(wgpu::CompareFunction::Always),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }
    });
    let srgb = if config.target_format.is_srgb() {
        1.0
    } else {
        0.0
    };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(parts.label),
        layout: Some(parts.layout),
        vertex: wgpu::VertexState {
            module: parts.module,
            entry_point: Some(parts.vs),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers: parts.buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology: parts.topology,
            strip_index_format: None,
            front_face: wgpu::FrontFace::Ccw,
            cull_mode: None,
            unclipped_depth: false,
            polygon_mode: wgpu::PolygonMode::Fill,
            conservative: false,
        },
        depth_stencil,
        multisample: wgpu::MultisampleState {
            count: config.sample_count.max(1),
            mask: !0,
            alpha_to_coverage_enabled: false,
        },
        fragment: Some(wgpu::FragmentState {
            module: parts.module,
            entry_point: Some(parts.fs),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: &[("SRGB_TARGET", srgb)],
                ..Default::default()
            },
            targets: &[Some(wgpu::ColorTargetState {
                format: config.target_format,
                blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// A 2-D texture extent of `size`.
pub fn extent(size: glam::UVec2) -> wgpu::Extent3d {
    wgpu::Extent3d {
        width: size.x,
        height: size.y,
        depth_or_array_layers: 1,
    }
}
