//! [`PendingImage`]: a [`Scene`] rendered on *any* device (the app's own, from eframe's
//! render state, or an [`super::OffscreenRenderer`]'s) into a texture of
//! [`OFFSCREEN_FORMAT`] and read back without blocking: [`PendingImage::poll`] answers
//! `None` until the GPU is done. In a browser the readback can only finish between
//! frames, so the caller polls once a frame; natively `poll` also drives the device.
//! The passes are those of [`super::OffscreenRenderer`] ([`encode_flat`],
//! [`encode_space`]); with its sample count 1 (the default of its 2-D pass) the pixels
//! are the same.

use std::sync::{Arc, Mutex};

use glam::UVec2;
use image::RgbaImage;

use super::error::{OFFSCREEN_FORMAT, RenderError};
use super::gpu::{RendererConfig, extent};
use super::renderer::Renderer;
use super::scene::Scene;
use super::space::{SpaceRenderer, SpaceScene};

/// The renderer configuration of a readback (single-sampled [`OFFSCREEN_FORMAT`]).
pub fn readback_config() -> RendererConfig {
    RendererConfig::new(OFFSCREEN_FORMAT)
}

type MapResult = Arc<Mutex<Option<Result<(), wgpu::BufferAsyncError>>>>;

/// A buffer an image of `size` is read back into, and its row pitch.
pub(crate) fn readback_buffer(device: &wgpu::Device, size: UVec2) -> (wgpu::Buffer, u32) {
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let padded_row = (size.x * 4).div_ceil(align) * align;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("bernstein readback"),
        size: u64::from(padded_row) * u64::from(size.y),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    (buffer, padded_row)
}

/// A single-sampled [`OFFSCREEN_FORMAT`] texture of `size` to render into and copy out
/// of, and its view.
pub fn readback_texture(
    device: &wgpu::Device,
    size: UVec2,
    label: &str,
) -> (wgpu::Texture, wgpu::TextureView) {
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: extent(size),
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: OFFSCREEN_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
    (texture, view)
}

/// A size the device can render.
pub(crate) fn check_size(device: &wgpu::Device, size: UVec2) -> Result<(), RenderError> {
    let max = device.limits().max_texture_dimension_2d;
    if size.x == 0 || size.y == 0 || size.x > max || size.y > max {
        return Err(RenderError::InvalidSize {
            width: size.x,
            height: size.y,
            max,
        });
    }
    Ok(())
}

/// A render whose pixels are on their way back from the GPU.
pub struct PendingImage {
    device: wgpu::Device,
    buffer: wgpu::Buffer,
    size: UVec2,
    padded_row: u32,
    mapped: MapResult,
}

/// Runs `f` inside error scopes of `filters` natively, so that a GPU error there is a
/// [`RenderError`] instead of the device's (a panic by default). A browser reports its
/// errors by itself: there `f` just runs.
pub(crate) fn scoped<T>(
    device: &wgpu::Device,
    filters: &[wgpu::ErrorFilter],
    f: impl FnOnce() -> Result<T, RenderError>,
) -> Result<T, RenderError> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        let scopes: Vec<_> = filters
            .iter()
            .map(|f| device.push_error_scope(*f))
            .collect();
        let result = f();
        for scope in scopes.into_iter().rev() {
            if let Some(e) = pollster::block_on(scope.pop()) {
                return Err(RenderError::Gpu(e.to_string()));
            }
        }
        result
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = (device, filters);
        f()
    }
}

/// The 2-D pass of `scene` (prepared on `renderer`) into `view` (an MSAA view resolving
/// into `resolve_target`, or the target itself): cleared to the background, then painted.
pub(crate) fn encode_flat(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    renderer: &mut Renderer,
    scene: &Scene,
    view: &wgpu::TextureView,
    resolve_target: Option<&wgpu::TextureView>,
) -> wgpu::CommandEncoder {
    renderer.prepare(device, queue, scene);
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("bernstein readback"),
    });
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("bernstein readback"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(renderer.clear_colour(scene)),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        renderer.paint_cleared(&mut pass);
    }
    encoder
}

/// The depth pass of the 3-D `scene` on `space`'s slot 0, and the picture it made.
pub(crate) fn encode_space<'a>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    space: &'a mut SpaceRenderer,
    scene: &SpaceScene,
) -> Result<(wgpu::CommandEncoder, &'a wgpu::Texture), RenderError> {
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("bernstein readback 3-D"),
    });
    space.draw(device, queue, &mut encoder, 0, scene);
    let picture = space
        .picture(0)
        .ok_or_else(|| RenderError::Readback("the 3-D picture was not made".into()))?;
    Ok((encoder, picture))
}

/// GPU memory and validation errors: what a readback on the app's device catches.
const READBACK_ERRORS: [wgpu::ErrorFilter; 2] = [
    wgpu::ErrorFilter::OutOfMemory,
    wgpu::ErrorFilter::Validation,
];

impl PendingImage {
    /// Renders `scene` at `scene.camera.viewport` with `renderer` (made for
    /// [`readback_config`] on `device`) and starts reading it back. Natively a GPU
    /// validation or memory error is this error, not the device's (a panic by default).
    pub fn start(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        renderer: &mut Renderer,
        scene: &Scene,
    ) -> Result<Self, RenderError> {
        let size = scene.camera.viewport;
        check_size(device, size)?;
        scoped(device, &READBACK_ERRORS, || {
            let (texture, view) = readback_texture(device, size, "bernstein readback target");
            let encoder = encode_flat(device, queue, renderer, scene, &view, None);
            Ok(Self::copy_and_map(device, queue, encoder, &texture, size))
        })
    }

    /// Renders the 3-D `scene` at `scene.camera.viewport` with `space` (made for
    /// [`readback_config`] on `device`) and starts reading it back.
    pub fn start_space(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        space: &mut SpaceRenderer,
        scene: &SpaceScene,
    ) -> Result<Self, RenderError> {
        let size = scene.camera.viewport;
        check_size(device, size)?;
        scoped(device, &READBACK_ERRORS, || {
            let (encoder, picture) = encode_space(device, queue, space, scene)?;
            Ok(Self::copy_and_map(device, queue, encoder, picture, size))
        })
    }

    /// Finishes `encoder` with a copy of `texture` into a new buffer and starts mapping it.
    fn copy_and_map(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: wgpu::CommandEncoder,
        texture: &wgpu::Texture,
        size: UVec2,
    ) -> Self {
        let (buffer, padded_row) = readback_buffer(device, size);
        Self::copy_into(device, queue, encoder, texture, buffer, padded_row, size)
    }

    /// Finishes `encoder` with a copy of `texture` into `buffer` (from
    /// [`readback_buffer`] for `size`, kept by a caller that reads back often) and starts
    /// mapping it.
    pub(crate) fn copy_into(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        mut encoder: wgpu::CommandEncoder,
        texture: &wgpu::Texture,
        buffer: wgpu::Buffer,
        padded_row: u32,
        size: UVec2,
    ) -> Self {
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_row),
                    rows_per_image: Some(size.y),
                },
            },
            extent(size),
        );
        queue.submit([encoder.finish()]);
        let mapped: MapResult = Arc::new(Mutex::new(None));
        let done = Arc::clone(&mapped);
        buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| {
            if let Ok(mut m) = done.lock() {
                *m = Some(r);
            }
        });
        Self {
            device: device.clone(),
            buffer,
            size,
            padded_row,
            mapped,
        }
    }

    /// The image once the GPU has finished (`None` until then; call again next frame).
    pub fn poll(&mut self) -> Option<Result<RgbaImage, RenderError>> {
        // Natively the map callback runs inside a poll of the device; a browser runs it
        // by itself between frames (polling there does nothing).
        if let Err(e) = self.device.poll(wgpu::PollType::Poll) {
            return Some(Err(RenderError::Poll(e)));
        }
        let result = self.mapped.lock().ok()?.take()?;
        Some(
            result
                .map_err(|e| RenderError::Readback(e.to_string()))
                .and_then(|()| self.pixels()),
        )
    }

    /// Waits for the image (natively; a browser cannot block on the GPU, so there it
    /// fails unless the map has already finished).
    pub fn wait(mut self) -> Result<RgbaImage, RenderError> {
        self.device.poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: None,
        })?;
        match self.poll() {
            Some(r) => r,
            None => Err(RenderError::Readback("the map callback never ran".into())),
        }
    }

    fn pixels(&self) -> Result<RgbaImage, RenderError> {
        let row = self.size.x as usize * 4;
        let mut pixels = Vec::with_capacity(row * self.size.y as usize);
        {
            let slice = self.buffer.slice(..);
            let mapped = slice
                .get_mapped_range()
                .map_err(|e| RenderError::Readback(e.to_string()))?;
            for y in 0..self.size.y as usize {
                let start = y * self.padded_row as usize;
                pixels.extend_from_slice(&mapped[start..start + row]);
            }
        }
        self.buffer.unmap();
        RgbaImage::from_raw(self.size.x, self.size.y, pixels)
            .ok_or_else(|| RenderError::Readback("pixel buffer has the wrong length".into()))
    }
}
