//! [`OffscreenRenderer`]: a headless wgpu device drawing [`Scene`]s into a texture
//! read back as an [`image::RgbaImage`] — for screenshots, tests and benchmarks.
//!
//! The target is [`OFFSCREEN_FORMAT`] (`Rgba8Unorm`): like egui's window surface, a
//! `Unorm` target receiving sRGB-encoded values, so screenshots show exactly what the
//! window shows. Device, pipelines, target texture and readback buffer are kept between
//! frames (the texture is recreated only when the size changes).

use std::sync::Arc;

use glam::UVec2;
use image::RgbaImage;

use super::error::{OFFSCREEN_FORMAT, RenderError};
use super::gpu::{RendererConfig, extent};
use super::readback::{
    PendingImage, check_size, encode_flat, encode_space, readback_buffer, readback_config,
    readback_texture, scoped,
};
use super::renderer::Renderer;
use super::scene::Scene;
use super::space::{
    SPACE_COLOUR_FORMAT, SPACE_DEPTH_FORMAT, SPACE_SAMPLES, SpaceRenderer, SpaceScene,
};

/// Options for [`OffscreenRenderer::with_options`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OffscreenOptions {
    /// MSAA samples (1 = off; the shaders anti-alias edges on their own). 4 is
    /// supported by lavapipe and practically every GPU.
    pub sample_count: u32,
    /// MSAA samples of the 3-D canvas ([`OffscreenRenderer::render_space`]): 4 (as in
    /// the window) where the device has it, else 1; 1 to trade its smooth edges for speed.
    pub space_sample_count: u32,
}

impl Default for OffscreenOptions {
    fn default() -> Self {
        Self {
            sample_count: 1,
            space_sample_count: SPACE_SAMPLES,
        }
    }
}

struct Target {
    size: UVec2,
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    msaa_view: Option<wgpu::TextureView>,
    readback: wgpu::Buffer,
    padded_row: u32,
}

/// A headless device plus a [`Renderer`] for [`OFFSCREEN_FORMAT`], reusable for many
/// frames.
pub struct OffscreenRenderer {
    adapter: wgpu::Adapter,
    device: wgpu::Device,
    queue: wgpu::Queue,
    renderer: Renderer,
    options: OffscreenOptions,
    target: Option<Target>,
    space: Option<SpaceRenderer>,
    space_readback: Option<(UVec2, wgpu::Buffer, u32)>,
}

impl OffscreenRenderer {
    /// A renderer on the first adapter wgpu offers (honouring `WGPU_BACKEND`,
    /// `WGPU_ADAPTER_NAME`, …), single-sampled.
    pub fn new() -> Result<Self, RenderError> {
        Self::with_options(OffscreenOptions::default())
    }

    pub fn with_options(options: OffscreenOptions) -> Result<Self, RenderError> {
        let desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        let backends = desc.backends;
        let instance = wgpu::Instance::new(desc);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::from_env().unwrap_or_default(),
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
        .map_err(|source| RenderError::NoAdapter { backends, source })?;
        let info = adapter.get_info();
        log::info!(
            "offscreen: adapter `{}` ({:?}, {:?}, driver {} {})",
            info.name,
            info.backend,
            info.device_type,
            info.driver,
            info.driver_info
        );

        let sample_count = options.sample_count.max(1);
        let flags = adapter.get_texture_format_features(OFFSCREEN_FORMAT).flags;
        if !flags.sample_count_supported(sample_count) {
            return Err(RenderError::UnsupportedSampleCount {
                sample_count,
                format: OFFSCREEN_FORMAT,
                supported: flags.supported_sample_counts(),
            });
        }

        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("bernstein offscreen"),
            required_features: wgpu::Features::empty(),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|source| RenderError::RequestDevice {
            adapter: info.name.clone(),
            source,
        })?;
        // Errors are caught per frame with an error scope; anything escaping it is
        // logged instead of wgpu's default panic.
        device.on_uncaptured_error(Arc::new(|e| log::error!("offscreen: wgpu error: {e}")));

        let config = RendererConfig {
            target_format: OFFSCREEN_FORMAT,
            sample_count,
            depth_format: None,
        };
        let renderer = Renderer::new(&device, config);
        Ok(Self {
            adapter,
            device,
            queue,
            renderer,
            options: OffscreenOptions {
                sample_count,
                ..options
            },
            target: None,
            space: None,
            space_readback: None,
        })
    }

    pub fn adapter_info(&self) -> wgpu::AdapterInfo {
        self.adapter.get_info()
    }

    pub fn options(&self) -> OffscreenOptions {
        self.options
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    pub fn renderer(&self) -> &Renderer {
        &self.renderer
    }

    /// Render `scene` at `scene.camera.viewport` and read the pixels back.
    pub fn render(&mut self, scene: &Scene) -> Result<RgbaImage, RenderError> {
        let size = scene.camera.viewport;
        check_size(&self.device, size)?;
        let device = self.device.clone();
        scoped(&device, &[wgpu::ErrorFilter::Validation], || {
            if self.target.as_ref().is_none_or(|t| t.size != size) {
                self.target = Some(self.create_target(size));
            }
            let Some(target) = self.target.as_ref() else {
                unreachable!("target created above");
            };
            let (view, resolve_target) = match &target.msaa_view {
                Some(msaa) => (msaa, Some(&target.view)),
                None => (&target.view, None),
            };
            let encoder = encode_flat(
                &self.device,
                &self.queue,
                &mut self.renderer,
                scene,
                view,
                resolve_target,
            );
            PendingImage::copy_into(
                &self.device,
                &self.queue,
                encoder,
                &target.texture,
                target.readback.clone(),
                target.padded_row,
                size,
            )
            .wait()
        })
    }

    /// Render the 3-D `scene` at `scene.camera.viewport` (with its depth pass, as the
    /// window does) and read the pixels back.
    pub fn render_space(&mut self, scene: &SpaceScene) -> Result<RgbaImage, RenderError> {
        let size = scene.camera.viewport;
        check_size(&self.device, size)?;
        let device = self.device.clone();
        scoped(&device, &[wgpu::ErrorFilter::Validation], || {
            self.render_space_unscoped(scene, size)
        })
    }

    fn render_space_unscoped(
        &mut self,
        scene: &SpaceScene,
        size: UVec2,
    ) -> Result<RgbaImage, RenderError> {
        if self.space.is_none() {
            let flags = self
                .adapter
                .get_texture_format_features(SPACE_COLOUR_FORMAT)
                .flags;
            let depth = self
                .adapter
                .get_texture_format_features(SPACE_DEPTH_FORMAT)
                .flags;
            let wanted = self.options.space_sample_count.max(1);
            let samples =
                if flags.sample_count_supported(wanted) && depth.sample_count_supported(wanted) {
                    wanted
                } else {
                    1
                };
            self.space = Some(SpaceRenderer::new(&self.device, readback_config(), samples));
        }
        if self.space_readback.as_ref().is_none_or(|r| r.0 != size) {
            let (buffer, padded) = readback_buffer(&self.device, size);
            self.space_readback = Some((size, buffer, padded));
        }
        let (Some(space), Some((_, readback, padded_row))) =
            (self.space.as_mut(), self.space_readback.as_ref())
        else {
            unreachable!("made above");
        };
        let (encoder, picture) = encode_space(&self.device, &self.queue, space, scene)?;
        PendingImage::copy_into(
            &self.device,
            &self.queue,
            encoder,
            picture,
            readback.clone(),
            *padded_row,
            size,
        )
        .wait()
    }

    /// The 3-D renderer (after a first [`Self::render_space`]).
    pub fn space_renderer(&self) -> Option<&SpaceRenderer> {
        self.space.as_ref()
    }

    fn create_target(&self, size: UVec2) -> Target {
        log::debug!("offscreen: creating {}x{} target", size.x, size.y);
        let (texture, view) = readback_texture(&self.device, size, "bernstein offscreen target");
        let msaa_view = (self.options.sample_count > 1).then(|| {
            self.device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("bernstein offscreen msaa"),
                    size: extent(size),
                    mip_level_count: 1,
                    sample_count: self.options.sample_count,
                    dimension: wgpu::TextureDimension::D2,
                    format: OFFSCREEN_FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        });
        let (readback, padded_row) = readback_buffer(&self.device, size);
        Target {
            size,
            texture,
            view,
            msaa_view,
            readback,
            padded_row,
        }
    }
}
