//! [`SpaceCallback`]: the 3-D canvas inside an egui window. `prepare` records the depth
//! pass on egui's command encoder (into the canvas's own textures), `paint` copies the
//! picture into egui's pass. The [`SpaceRenderer`] is made on first use, for the target
//! of the 2-D renderer that [`crate::render::register`] put into the callback resources.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use super::pass::{SPACE_SAMPLES, SpaceRenderer};
use super::scene::SpaceScene;
use crate::render::renderer::Renderer;

/// Paints one [`SpaceScene`] into the rectangle of an egui paint callback (its
/// camera's viewport replaced by the rectangle's size in physical pixels).
pub struct SpaceCallback {
    scene: Arc<SpaceScene>,
    slot: AtomicUsize,
}

impl SpaceCallback {
    /// The egui paint callback drawing `scene` as it is (its camera's viewport should be
    /// `rect`'s size in physical pixels, see [`crate::render::canvas::viewport_for_rect`]).
    pub fn paint_shared(rect: egui::Rect, scene: Arc<SpaceScene>) -> egui::PaintCallback {
        let callback = Self {
            scene,
            slot: AtomicUsize::new(0),
        };
        egui_wgpu::Callback::new_paint_callback(rect, callback)
    }
}

impl egui_wgpu::CallbackTrait for SpaceCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen_descriptor: &egui_wgpu::ScreenDescriptor,
        egui_encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if resources.get::<SpaceRenderer>().is_none() {
            let Some(config) = resources.get::<Renderer>().map(Renderer::config) else {
                log::error!("render: SpaceCallback used before render::register()");
                return Vec::new();
            };
            resources.insert(SpaceRenderer::new(device, config, SPACE_SAMPLES));
        }
        let Some(renderer) = resources.get_mut::<SpaceRenderer>() else {
            return Vec::new();
        };
        let slot = renderer.canvas_slots.take();
        self.slot.store(slot, Ordering::Relaxed);
        renderer.draw(device, queue, egui_encoder, slot, &self.scene);
        Vec::new()
    }

    fn finish_prepare(
        &self,
        _device: &wgpu::Device,
        _queue: &wgpu::Queue,
        _egui_encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(renderer) = resources.get_mut::<SpaceRenderer>() {
            renderer.canvas_slots.end_frame();
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(renderer) = resources.get::<SpaceRenderer>() {
            renderer.paint_slot(render_pass, self.slot.load(Ordering::Relaxed));
        }
    }
}
