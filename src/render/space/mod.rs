//! The 3-D canvas: a plain [`SpaceScene`] (surfaces, capsules, balls, ribbons, arrows in
//! world metres, z up) seen through an [`OrbitCamera`], drawn with a depth buffer by
//! [`SpaceRenderer`] into a texture of its own, which the egui canvas then copies into the
//! window ([`SpaceCallback`]) or the offscreen renderer reads back
//! ([`super::OffscreenRenderer::render_space`]).
//!
//! Why a texture of its own: egui's render pass has no depth attachment that our
//! pipelines could share (and egui_kittest renders without one), so the depth pass runs
//! in the callback's `prepare`, on egui's command encoder, and `paint` only copies the
//! finished picture (see docs/handwriting.md § Drawing it).
//!
//! | file | what |
//! |---|---|
//! | `scene` | [`SpaceScene`]: the data contract (sheets, capsules, balls, ribbons, arrows) |
//! | `camera` | [`OrbitCamera`] |
//! | `mesh` | CPU tessellation of a scene into one lit triangle mesh |
//! | `pass` | [`SpaceRenderer`]: the depth pass, its targets, the copy into egui's pass |
//! | `canvas` | [`SpaceCallback`]: the egui-wgpu paint callback |
//!
//! Depth is *reversed* (near plane → 1, infinity → 0, compare `Greater`) on a
//! `Depth32Float` buffer, so ink lifted a fraction of a millimetre off the paper stays
//! in front of it at any distance.

mod camera;
mod canvas;
pub mod mesh;
mod pass;
mod scene;

pub use camera::{MAX_PITCH, OrbitCamera};
pub use canvas::SpaceCallback;
pub use mesh::{Mesh, SpaceVertex, tessellate};
pub use pass::{SPACE_COLOUR_FORMAT, SPACE_DEPTH_FORMAT, SPACE_SAMPLES, SpaceRenderer};
pub use scene::{Arrow, Ball, Capsule, Ribbon, Sheet, SpaceScene};
