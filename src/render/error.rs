//! The format of images read back from the GPU, and what can go wrong rendering offscreen.

/// Colour format of the offscreen target (and of the PNGs it produces).
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// What can go wrong rendering offscreen.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no graphics adapter found (backends {backends:?}): {source}; without a GPU install a \
         software Vulkan driver (Debian: mesa-vulkan-drivers) and set WGPU_BACKEND=vulkan"
    )]
    NoAdapter {
        backends: wgpu::Backends,
        source: wgpu::RequestAdapterError,
    },
    #[error("adapter `{adapter}` refused to create a device: {source}")]
    RequestDevice {
        adapter: String,
        source: wgpu::RequestDeviceError,
    },
    #[error(
        "viewport {width}x{height} px cannot be rendered: width and height must be in \
         1..={max} on this device"
    )]
    InvalidSize { width: u32, height: u32, max: u32 },
    #[error(
        "sample_count {sample_count} is not supported for {format:?} (supported: {supported:?})"
    )]
    UnsupportedSampleCount {
        sample_count: u32,
        format: wgpu::TextureFormat,
        supported: Vec<u32>,
    },
    #[error("GPU error while rendering: {0}")]
    Gpu(String),
    #[error("waiting for the GPU failed: {0}")]
    Poll(#[from] wgpu::PollError),
    #[error("reading the rendered image back failed: {0}")]
    Readback(String),
}
