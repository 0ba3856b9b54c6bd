//! [`SpaceRenderer`]: the depth pass of the 3-D canvas into textures of its own, and the
//! copy of the finished picture into a render pass of the configured target.

use bytemuck::{Pod, Zeroable};
use glam::{UVec2, Vec3};

use super::mesh::{Mesh, SpaceVertex, tessellate};
use super::scene::SpaceScene;
use crate::render::gpu::{GrowBuffer, PipelineParts, RendererConfig, clear_value, shader_module};

const SPACE_WGSL: &str = include_str!("../../../shaders/space.wgsl");
const COPY_WGSL: &str = include_str!("../../../shaders/space_copy.wgsl");

/// The picture's format: sRGB-encoded values in a `Unorm` texture, like egui's targets
/// and the offscreen renderer's.
pub const SPACE_COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The depth buffer (reversed: cleared to 0, nearer is greater).
pub const SPACE_DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// MSAA samples of the depth pass (the edges of links and ink are geometry): 4, which
/// WebGPU guarantees for both formats.
pub const SPACE_SAMPLES: u32 = 4;

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct SpaceUniform {
    view_projection: [[f32; 4]; 4],
    eye: [f32; 4],
    light: [f32; 4],
}

/// The textures of one canvas at one size.
struct Targets {
    size: UVec2,
    /// Resolved picture: drawn from by the copy, read back offscreen.
    picture: wgpu::Texture,
    picture_view: wgpu::TextureView,
    msaa_view: Option<wgpu::TextureView>,
    depth_view: wgpu::TextureView,
    copy_group: wgpu::BindGroup,
}

/// GPU state of one canvas.
struct Slot {
    uniform: wgpu::Buffer,
    group: wgpu::BindGroup,
    vertices: GrowBuffer,
    indices: GrowBuffer,
    index_count: u32,
    /// The first `two_sided` indices are drawn without culling.
    two_sided: u32,
    targets: Option<Targets>,
}

/// Draws [`SpaceScene`]s with depth into textures of their own (one set per *slot*, so
/// several canvases of a frame do not disturb each other) and copies them into a
/// render pass of `config` (egui's window pass, normally).
pub struct SpaceRenderer {
    samples: u32,
    group_layout: wgpu::BindGroupLayout,
    copy_layout: wgpu::BindGroupLayout,
    /// Sheets and ribbons (both sides) and closed solids (back faces culled).
    two_sided: wgpu::RenderPipeline,
    solid: wgpu::RenderPipeline,
    copy: wgpu::RenderPipeline,
    slots: Vec<Slot>,
    mesh: Mesh,
    // Slot bookkeeping of the egui canvas callbacks (see `canvas.rs`).
    pub(crate) canvas_slots: crate::render::slots::CanvasSlots,
}

impl SpaceRenderer {
    /// Pipelines for the depth pass with `samples` MSAA samples (1 or
    /// [`SPACE_SAMPLES`]) and for copying into a pass of `config`.
    pub fn new(device: &wgpu::Device, config: RendererConfig, samples: u32) -> Self {
        let samples = samples.max(1);
        let group_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("bernstein space"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(
                        std::mem::size_of::<SpaceUniform>() as u64
                    ),
                },
                count: None,
            }],
        });
        let copy_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("bernstein space picture"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            }],
        });
        let solid_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("bernstein space"),
            bind_group_layouts: &[Some(&group_layout)],
            immediate_size: 0,
        });
        let solid_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("bernstein space"),
            source: wgpu::ShaderSource::Wgsl(SPACE_WGSL.into()),
        });
        let solids = (&solid_layout, &solid_module);
        let two_sided = solid_pipeline(device, solids, samples, None);
        let solid = solid_pipeline(device, solids, samples, Some(wgpu::Face::Back));
        let copy_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("bernstein space copy"),
            bind_group_layouts: &[None, Some(&copy_layout)],
            immediate_size: 0,
        });
        let module = shader_module(device, "bernstein space copy", COPY_WGSL);
        let copy = crate::render::gpu::pipeline(
            device,
            &config,
            PipelineParts {
                label: "bernstein space copy",
                layout: &copy_pipeline_layout,
                module: &module,
                vs: "vs_copy",
                fs: "fs_copy",
                buffers: &[],
                topology: wgpu::PrimitiveTopology::TriangleList,
            },
        );
        Self {
            samples,
            group_layout,
            copy_layout,
            two_sided,
            solid,
            copy,
            slots: Vec::new(),
            mesh: Mesh::default(),
            canvas_slots: Default::default(),
        }
    }

    /// Vertices and indices of the last scene drawn.
    pub fn mesh_size(&self) -> (usize, usize) {
        (self.mesh.vertices.len(), self.mesh.indices.len())
    }

    /// Tessellate and upload `scene` for `slot` and record its depth pass on `encoder`
    /// at the camera's viewport size.
    pub fn draw(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        slot: usize,
        scene: &SpaceScene,
    ) {
        while self.slots.len() <= slot {
            let s = self.new_slot(device);
            self.slots.push(s);
        }
        let size = scene.camera.viewport.max(UVec2::ONE);
        let samples = self.samples;
        let copy_layout = &self.copy_layout;
        let s = &mut self.slots[slot];
        if s.targets.as_ref().is_none_or(|t| t.size != size) {
            s.targets = Some(create_targets(device, copy_layout, size, samples));
        }
        tessellate(scene, &mut self.mesh);
        let camera = &scene.camera;
        let eye = camera.eye();
        // The light over the viewer's left shoulder, above.
        let (right, _, _) = camera.basis();
        let light = (eye - camera.target).normalize_or_zero() - 0.6 * right + 0.8 * Vec3::Z;
        let uniform = SpaceUniform {
            view_projection: camera.view_projection().to_cols_array_2d(),
            eye: eye.extend(1.0).to_array(),
            light: light.extend(0.0).to_array(),
        };
        queue.write_buffer(&s.uniform, 0, bytemuck::bytes_of(&uniform));
        s.vertices
            .write(device, queue, bytemuck::cast_slice(&self.mesh.vertices));
        s.indices
            .write(device, queue, bytemuck::cast_slice(&self.mesh.indices));
        s.index_count = u32::try_from(self.mesh.indices.len()).unwrap_or(u32::MAX);
        s.two_sided = u32::try_from(self.mesh.two_sided).unwrap_or(u32::MAX);

        let Some(t) = s.targets.as_ref() else {
            return;
        };
        let (view, resolve_target) = match &t.msaa_view {
            Some(msaa) => (msaa, Some(&t.picture_view)),
            None => (&t.picture_view, None),
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("bernstein space"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear_value(scene.background, SPACE_COLOUR_FORMAT)),
                    // With MSAA only the resolved picture is kept.
                    store: if resolve_target.is_some() {
                        wgpu::StoreOp::Discard
                    } else {
                        wgpu::StoreOp::Store
                    },
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &t.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if let (Some(vb), Some(ib)) = (s.vertices.slice(), s.indices.slice()) {
            pass.set_bind_group(0, &s.group, &[]);
            pass.set_vertex_buffer(0, vb);
            pass.set_index_buffer(ib, wgpu::IndexFormat::Uint32);
            if s.two_sided > 0 {
                pass.set_pipeline(&self.two_sided);
                pass.draw_indexed(0..s.two_sided, 0, 0..1);
            }
            if s.index_count > s.two_sided {
                pass.set_pipeline(&self.solid);
                pass.draw_indexed(s.two_sided..s.index_count, 0, 0..1);
            }
        }
    }

    /// The resolved picture of `slot` (for reading it back), if it was drawn.
    pub fn picture(&self, slot: usize) -> Option<&wgpu::Texture> {
        Some(&self.slots.get(slot)?.targets.as_ref()?.picture)
    }

    /// Copy the picture of `slot` into `pass` (whose viewport should be its size).
    pub fn paint_slot(&self, pass: &mut wgpu::RenderPass<'_>, slot: usize) {
        let Some(t) = self.slots.get(slot).and_then(|s| s.targets.as_ref()) else {
            log::warn!("render: paint of 3-D slot {slot}, which was never drawn");
            return;
        };
        pass.set_pipeline(&self.copy);
        pass.set_bind_group(1, &t.copy_group, &[]);
        pass.draw(0..3, 0..1);
    }

    fn new_slot(&self, device: &wgpu::Device) -> Slot {
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("bernstein space uniform"),
            size: std::mem::size_of::<SpaceUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("bernstein space"),
            layout: &self.group_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            }],
        });
        Slot {
            uniform,
            group,
            vertices: GrowBuffer::new("bernstein space vertices", wgpu::BufferUsages::VERTEX),
            indices: GrowBuffer::new("bernstein space indices", wgpu::BufferUsages::INDEX),
            index_count: 0,
            two_sided: 0,
            targets: None,
        }
    }
}

/// The depth pass's pipeline on `(layout, module)` of `space.wgsl`.
fn solid_pipeline(
    device: &wgpu::Device,
    (layout, module): (&wgpu::PipelineLayout, &wgpu::ShaderModule),
    samples: u32,
    cull_mode: Option<wgpu::Face>,
) -> wgpu::RenderPipeline {
    let attributes = wgpu::vertex_attr_array![
        0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 3 => Float32x2, 4 => Float32
    ];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("bernstein space"),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_space"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers: &[Some(wgpu::VertexBufferLayout {
                array_stride: std::mem::size_of::<SpaceVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &attributes,
            })],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            front_face: wgpu::FrontFace::Ccw,
            cull_mode,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: SPACE_DEPTH_FORMAT,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Greater),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: samples,
            mask: !0,
            alpha_to_coverage_enabled: false,
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_space"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            // Everything in the 3-D canvas is opaque (the depth test decides what shows):
            // no blending, which on a software rasteriser costs per sample.
            targets: &[Some(wgpu::ColorTargetState {
                format: SPACE_COLOUR_FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

fn create_targets(
    device: &wgpu::Device,
    copy_layout: &wgpu::BindGroupLayout,
    size: UVec2,
    samples: u32,
) -> Targets {
    log::debug!(
        "render: 3-D targets {}x{} ({samples}× MSAA)",
        size.x,
        size.y
    );
    let extent = crate::render::gpu::extent(size);
    let texture = |label, format, sample_count, usage| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: Some(label),
            size: extent,
            mip_level_count: 1,
            sample_count,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    };
    let picture = texture(
        "bernstein space picture",
        SPACE_COLOUR_FORMAT,
        1,
        wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
    );
    let picture_view = picture.create_view(&wgpu::TextureViewDescriptor::default());
    let msaa_view = (samples > 1).then(|| {
        texture(
            "bernstein space msaa",
            SPACE_COLOUR_FORMAT,
            samples,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        )
        .create_view(&wgpu::TextureViewDescriptor::default())
    });
    let depth_view = texture(
        "bernstein space depth",
        SPACE_DEPTH_FORMAT,
        samples,
        wgpu::TextureUsages::RENDER_ATTACHMENT,
    )
    .create_view(&wgpu::TextureViewDescriptor::default());
    let copy_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("bernstein space picture"),
        layout: copy_layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::TextureView(&picture_view),
        }],
    });
    Targets {
        size,
        picture,
        picture_view,
        msaa_view,
        depth_view,
        copy_group,
    }
}
