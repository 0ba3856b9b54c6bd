//! The app: its frames driven headless (egui_kittest on wgpu), the Export menu, a real window under Xvfb.
//!
//! One test binary of modules (linking the crate once for all of them).
#![cfg(feature = "app")]

#[path = "../common/mod.rs"]
mod common;

mod arm;
mod export;
mod glyphs;
mod narrow;
mod no_globals;
mod plots;
mod snapshot;
mod window;
