//! [`Renderer`]: the pipelines for one target description plus per-canvas GPU buffers.

use super::camera::Camera2d;
use super::gpu::{Globals, GrowBuffer, RendererConfig, clamp_colour, clear_value, shader_module};
use super::grid::{self, GridLine};
use super::lines::{self, LineScratch, LineVertex};
use super::scene::Scene;
use super::shapes::{self, ShapeInstance};

const BACKGROUND_WGSL: &str = include_str!("../../shaders/background.wgsl");

/// Sizes of what the last [`Renderer::prepare_slot`] uploaded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PrepareStats {
    pub grid_lines: usize,
    pub line_vertices: usize,
    pub line_indices: usize,
    pub shape_instances: usize,
}

/// GPU buffers of one canvas (one scene per frame).
struct Slot {
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    grid_lines: GrowBuffer,
    grid_count: u32,
    line_vertices: GrowBuffer,
    line_indices: GrowBuffer,
    shapes: GrowBuffer,
    index_count: u32,
    shape_count: u32,
}

/// Draws [`Scene`]s with our own pipelines into a render pass of the configured target.
///
/// `prepare` uploads a scene (reusing and growing buffers), `paint` records the draws.
/// Several canvases can be drawn in one frame with distinct *slots*: each slot has its
/// own buffers, so preparing slot 1 does not disturb what slot 0 will paint.
pub struct Renderer {
    config: RendererConfig,
    layout: wgpu::BindGroupLayout,
    grid: wgpu::RenderPipeline,
    lines: wgpu::RenderPipeline,
    shapes: wgpu::RenderPipeline,
    slots: Vec<Slot>,
    line_scratch: LineScratch,
    grid_lines: Vec<GridLine>,
    line_vertices: Vec<LineVertex>,
    line_indices: Vec<u32>,
    shape_instances: Vec<ShapeInstance>,
    stats: PrepareStats,
    // Slot bookkeeping of the egui canvas callbacks (see `canvas.rs`).
    pub(crate) canvas_slots: crate::render::slots::CanvasSlots,
}

impl Renderer {
    /// Create the pipelines for `config` (target format, sample count, depth format).
    pub fn new(device: &wgpu::Device, config: RendererConfig) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("bernstein globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<Globals>() as u64),
                },
                count: None,
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("bernstein"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let module = shader_module(device, "bernstein background", BACKGROUND_WGSL);
        let grid = grid::create_pipeline(device, &pipeline_layout, &config, &module);
        let lines = lines::create_pipeline(device, &pipeline_layout, &config);
        let shapes = shapes::create_pipeline(device, &pipeline_layout, &config);
        log::debug!("render: pipelines created for {config:?}");
        Self {
            config,
            layout,
            grid,
            lines,
            shapes,
            slots: Vec::new(),
            line_scratch: LineScratch::default(),
            grid_lines: Vec::new(),
            line_vertices: Vec::new(),
            line_indices: Vec::new(),
            shape_instances: Vec::new(),
            stats: PrepareStats::default(),
            canvas_slots: Default::default(),
        }
    }

    pub fn config(&self) -> RendererConfig {
        self.config
    }

    /// What the last prepare uploaded.
    pub fn stats(&self) -> PrepareStats {
        self.stats
    }

    /// Upload `scene` for slot 0.
    pub fn prepare(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) {
        self.prepare_slot(device, queue, 0, scene, &scene.camera);
    }

    /// Record the draws of slot 0.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        self.paint_slot(pass, 0);
    }

    /// Upload `scene`, seen through `camera` (normally `scene.camera`, or the same view
    /// with the viewport of the actual paint rectangle), into `slot`.
    pub fn prepare_slot(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        slot: usize,
        scene: &Scene,
        camera: &Camera2d,
    ) {
        while self.slots.len() <= slot {
            self.slots.push(self.new_slot(device));
        }
        let globals = Globals::new(scene, camera);
        // The background fill first (see `paint_slot_over`), then the grid.
        let background = clamp_colour(scene.background);
        self.grid_lines.clear();
        self.grid_lines
            .push(grid::fill_line(background, globals.viewport()));
        if let Some(g) = &scene.grid {
            grid::push_grid(g, background, camera, &mut self.grid_lines);
        }

        self.line_vertices.clear();
        self.line_indices.clear();
        for line in &scene.polylines {
            lines::tessellate(
                line,
                camera,
                &mut self.line_scratch,
                &mut self.line_vertices,
                &mut self.line_indices,
            );
        }
        self.shape_instances.clear();
        for arm in &scene.arms {
            shapes::push_arm(arm, camera, &mut self.shape_instances);
        }
        for marker in &scene.markers {
            shapes::push_marker(marker, camera, &mut self.shape_instances);
        }

        let s = &mut self.slots[slot];
        queue.write_buffer(&s.globals, 0, bytemuck::bytes_of(&globals));
        s.grid_lines
            .write(device, queue, bytemuck::cast_slice(&self.grid_lines));
        s.grid_count = u32::try_from(self.grid_lines.len()).unwrap_or(u32::MAX);
        s.line_vertices
            .write(device, queue, bytemuck::cast_slice(&self.line_vertices));
        s.line_indices
            .write(device, queue, bytemuck::cast_slice(&self.line_indices));
        s.shapes
            .write(device, queue, bytemuck::cast_slice(&self.shape_instances));
        s.index_count = u32::try_from(self.line_indices.len()).unwrap_or(u32::MAX);
        s.shape_count = u32::try_from(self.shape_instances.len()).unwrap_or(u32::MAX);
        self.stats = PrepareStats {
            grid_lines: self.grid_lines.len(),
            line_vertices: self.line_vertices.len(),
            line_indices: self.line_indices.len(),
            shape_instances: self.shape_instances.len(),
        };
    }

    /// Record the draws of `slot` (background, grid, lines, shapes). A slot that was
    /// never prepared draws nothing.
    pub fn paint_slot(&self, pass: &mut wgpu::RenderPass<'_>, slot: usize) {
        self.paint_slot_over(pass, slot, true);
    }

    /// Record the draws of slot 0 into a pass whose target was cleared to the scene's
    /// background already ([`Self::clear_colour`]): all but the background fill, which
    /// on a software rasteriser costs as much as the clear.
    pub fn paint_cleared(&self, pass: &mut wgpu::RenderPass<'_>) {
        self.paint_slot_over(pass, 0, false);
    }

    /// The clear colour that stands for the background fill of `scene` on this target.
    pub fn clear_colour(&self, scene: &Scene) -> wgpu::Color {
        clear_value(scene.background, self.config.target_format)
    }

    fn paint_slot_over(&self, pass: &mut wgpu::RenderPass<'_>, slot: usize, fill: bool) {
        let Some(s) = self.slots.get(slot) else {
            log::warn!("render: paint of slot {slot}, which was never prepared");
            return;
        };
        pass.set_bind_group(0, &s.bind_group, &[]);
        // Instance 0 is the background fill.
        let first = u32::from(!fill);
        if let Some(grid) = s.grid_lines.slice()
            && s.grid_count > first
        {
            pass.set_pipeline(&self.grid);
            pass.set_vertex_buffer(0, grid);
            pass.draw(0..4, first..s.grid_count);
        }
        if let (Some(vb), Some(ib)) = (s.line_vertices.slice(), s.line_indices.slice()) {
            pass.set_pipeline(&self.lines);
            pass.set_vertex_buffer(0, vb);
            pass.set_index_buffer(ib, wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..s.index_count, 0, 0..1);
        }
        if let Some(instances) = s.shapes.slice() {
            pass.set_pipeline(&self.shapes);
            pass.set_vertex_buffer(0, instances);
            pass.draw(0..4, 0..s.shape_count);
        }
    }

    fn new_slot(&self, device: &wgpu::Device) -> Slot {
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("bernstein globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("bernstein globals"),
            layout: &self.layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        Slot {
            globals,
            bind_group,
            grid_lines: GrowBuffer::new("bernstein grid lines", wgpu::BufferUsages::VERTEX),
            grid_count: 0,
            line_vertices: GrowBuffer::new("bernstein line vertices", wgpu::BufferUsages::VERTEX),
            line_indices: GrowBuffer::new("bernstein line indices", wgpu::BufferUsages::INDEX),
            shapes: GrowBuffer::new("bernstein shapes", wgpu::BufferUsages::VERTEX),
            index_count: 0,
            shape_count: 0,
        }
    }
}
