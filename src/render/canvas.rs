//! Drawing a [`Scene`] inside an egui window: [`CanvasCallback`], an
//! [`egui_wgpu::CallbackTrait`] whose renderer lives in egui-wgpu's callback resources.
//!
//! ```ignore
//! // once, at start-up (eframe: `cc.wgpu_render_state`)
//! bernstein::render::register(render_state);
//! // every frame, in a panel
//! let (rect, _response) = ui.allocate_exact_size(size, egui::Sense::drag());
//! ui.painter().add(CanvasCallback::paint_callback(rect, ui.ctx().pixels_per_point(), scene));
//! ```

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use glam::UVec2;

use super::gpu::RendererConfig;
use super::renderer::Renderer;
use super::scene::Scene;

/// Insert a [`Renderer`] for eframe's window into the egui-wgpu callback resources.
///
/// Assumes eframe's defaults: no multisampling and no depth buffer
/// (`NativeOptions::multisampling == 0`, `depth_buffer == 0`). If the app changes those,
/// use [`register_with`] with the matching [`RendererConfig`], or the pipelines will not
/// match egui's render pass.
pub fn register(render_state: &egui_wgpu::RenderState) {
    register_with(
        render_state,
        RendererConfig::new(render_state.target_format),
    );
}

/// Insert a [`Renderer`] built for `config` into the egui-wgpu callback resources,
/// replacing any earlier one.
pub fn register_with(render_state: &egui_wgpu::RenderState, config: RendererConfig) {
    let renderer = Renderer::new(&render_state.device, config);
    render_state
        .renderer
        .write()
        .callback_resources
        .insert(renderer);
}

/// The viewport in physical pixels egui will give a paint callback for `rect`
/// (rounded as `egui::PaintCallbackInfo::viewport_in_pixels` rounds it).
pub fn viewport_for_rect(rect: egui::Rect, pixels_per_point: f32) -> UVec2 {
    let px = |v: f32| (v * pixels_per_point).round();
    let w = px(rect.max.x) - px(rect.min.x);
    let h = px(rect.max.y) - px(rect.min.y);
    UVec2::new(w.max(1.0) as u32, h.max(1.0) as u32)
}

/// Paints one [`Scene`] into the rectangle of an egui paint callback.
///
/// The scene's camera gives the centre and zoom; its viewport is replaced by the
/// actual rectangle when one was given ([`Self::with_viewport`], or
/// [`Self::paint_callback`]), so resizing the panel shows more or less of the world
/// instead of stretching it.
pub struct CanvasCallback {
    scene: Arc<Scene>,
    viewport: Option<UVec2>,
    slot: AtomicUsize,
}

impl CanvasCallback {
    pub fn new(scene: Arc<Scene>) -> Self {
        Self {
            scene,
            viewport: None,
            slot: AtomicUsize::new(0),
        }
    }

    /// Draw with this viewport (physical pixels) instead of `scene.camera.viewport`.
    pub fn with_viewport(mut self, viewport: UVec2) -> Self {
        self.viewport = Some(viewport);
        self
    }

    /// The egui paint callback drawing `scene` in `rect`.
    pub fn paint_callback(
        rect: egui::Rect,
        pixels_per_point: f32,
        scene: Arc<Scene>,
    ) -> egui::PaintCallback {
        let callback = Self::new(scene).with_viewport(viewport_for_rect(rect, pixels_per_point));
        egui_wgpu::Callback::new_paint_callback(rect, callback)
    }
}

impl egui_wgpu::CallbackTrait for CanvasCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen_descriptor: &egui_wgpu::ScreenDescriptor,
        _egui_encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(renderer) = resources.get_mut::<Renderer>() else {
            log::error!("render: CanvasCallback used before render::register()");
            return Vec::new();
        };
        let slot = renderer.canvas_slots.take();
        self.slot.store(slot, Ordering::Relaxed);
        let camera = match self.viewport {
            Some(v) => self.scene.camera.with_viewport(v),
            None => self.scene.camera,
        };
        renderer.prepare_slot(device, queue, slot, &self.scene, &camera);
        Vec::new()
    }

    fn finish_prepare(
        &self,
        _device: &wgpu::Device,
        _queue: &wgpu::Queue,
        _egui_encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(renderer) = resources.get_mut::<Renderer>() {
            renderer.canvas_slots.end_frame();
        }
        Vec::new()
    }

    fn paint(
        &self,
        info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let Some(renderer) = resources.get::<Renderer>() else {
            return;
        };
        let vp = info.viewport_in_pixels();
        let expected = self.viewport.unwrap_or(self.scene.camera.viewport);
        if (vp.width_px.max(0) as u32, vp.height_px.max(0) as u32) != (expected.x, expected.y) {
            log::debug!(
                "render: canvas viewport {}x{} px differs from the camera's {}x{} (stretched)",
                vp.width_px,
                vp.height_px,
                expected.x,
                expected.y
            );
        }
        renderer.paint_slot(render_pass, self.slot.load(Ordering::Relaxed));
    }
}
