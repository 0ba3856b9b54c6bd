//! The render layer: a plain [`Scene`] drawn by our own wgpu pipelines, inside an egui
//! window ([`CanvasCallback`]) or into an offscreen texture ([`OffscreenRenderer`]).
//! Both paths use the same [`Renderer`], so a screenshot shows what the window shows.
//!
//! | file | what |
//! |---|---|
//! | [`scene`] | the data contract: [`Scene`], polylines, arm postures, markers, grid |
//! | [`camera`] | [`Camera2d`]: world metres ↔ pixels ↔ clip space, pan and zoom |
//! | [`bounds`] | [`Bounds`] of a scene's contents |
//! | [`colour`] | paper palette, [`trial_colour`], viridis |
//! | `grid` | background fill and pixel-snapped metric grid (`shaders/background.wgsl`) |
//! | `lines` | thick anti-aliased polylines (CPU strips, `shaders/lines.wgsl`) |
//! | `shapes` | SDF discs, capsules, base marker (`shaders/shapes.wgsl`) |
//! | `renderer` | [`Renderer`]: pipelines plus per-canvas buffers |
//! | `canvas` | [`CanvasCallback`], [`register`]: the egui-wgpu paint callback |
//! | [`offscreen`] | [`OffscreenRenderer`]: headless device → [`image::RgbaImage`] |
//! | [`readback`] | [`PendingImage`]: a scene read back on any device, across frames |
//! | [`snapshot`] | reference-image comparison for screenshot tests |
//! | [`space`] | the 3-D canvas: [`space::SpaceScene`], orbit camera, the depth pass |
//!
//! Frame of the data: world x right, y up, metres; screen origin top-left, y down,
//! physical pixels. Colours are sRGB-encoded with straight alpha (see [`colour::Rgba`]).

pub mod bounds;
pub mod camera;
mod canvas;
pub mod colour;
mod error;
mod gpu;
mod grid;
mod lines;
pub mod offscreen;
pub mod readback;
mod renderer;
pub mod scene;
mod shapes;
mod slots;
pub mod snapshot;
pub mod space;

pub use bounds::Bounds;
pub use camera::Camera2d;
pub use canvas::{CanvasCallback, register, register_with, viewport_for_rect};
pub use colour::{Rgba, trial_colour, viridis};
pub use error::{OFFSCREEN_FORMAT, RenderError};
pub use gpu::{RendererConfig, extent};
pub use lines::{MITER_LIMIT, SIMPLIFY_TOLERANCE_PX};
pub use offscreen::{OffscreenOptions, OffscreenRenderer};
pub use readback::PendingImage;
pub use renderer::{PrepareStats, Renderer};
pub use scene::{ArmPose, BaseMarker, Dash, Grid, Marker, MarkerShape, Polyline, Scene};
pub use shapes::MAX_CHAIN_POINTS;
