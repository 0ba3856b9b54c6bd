//! The simulation and experiment layers through the public API (no graphics), and the layering of the crate.
//!
//! One test binary of modules (linking the crate once for all of them).

#[path = "../common/mod.rs"]
mod common;

mod compare;
mod experiments;
mod gravity;
mod handwriting;
mod inputs;
mod layering;
mod learning_engine;
mod mechanics;
mod preset_fuzz;
mod reality;
