//! Shared helpers of the integration tests.
#![allow(dead_code)]

#[cfg(feature = "app")]
pub mod app;
pub mod energy;
#[cfg(feature = "app")]
pub mod synthetic;

/// Sends SIGTERM to process `pid` twice at once, as `timeout` does (to the process and to
/// its group).
#[cfg(unix)]
pub fn sigterm_twice(pid: u32) {
    let pid = pid.to_string();
    let killed = std::process::Command::new("kill")
        .args(["-TERM", &pid, &pid])
        .status()
        .expect("kill starts");
    assert!(killed.success());
}

/// The offscreen renderer, or a panic saying what to install.
#[cfg(feature = "app")]
pub fn offscreen() -> bernstein::render::OffscreenRenderer {
    bernstein::render::OffscreenRenderer::new().unwrap_or_else(|e| {
        panic!("offscreen renderer unavailable (install mesa-vulkan-drivers): {e}")
    })
}
