//! Shared helpers of the integration tests.
#![allow(dead_code)]

#[cfg(feature = "app")]
pub mod app;
pub mod energy;
#[cfg(feature = "app")]
pub mod synthetic;

/// The offscreen renderer, or a panic saying what to install.
#[cfg(feature = "app")]
pub fn offscreen() -> bernstein::render::OffscreenRenderer {
    bernstein::render::OffscreenRenderer::new().unwrap_or_else(|e| {
        panic!("offscreen renderer unavailable (install mesa-vulkan-drivers): {e}")
    })
}
