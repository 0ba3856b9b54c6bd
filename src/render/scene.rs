//! The data contract between the application and the renderer: a plain [`Scene`].
//!
//! Nothing here knows about the simulation. Curves are point lists, arm postures are
//! joint points, all positions are world coordinates in **metres** (x right, y up), and
//! the [`Camera2d`] maps them to pixels.
//!
//! Colours are [`Rgba`]: **sRGB-encoded** components in 0..1 with straight (not
//! premultiplied) alpha — the same space as CSS colours and `egui::Color32`. Blending
//! happens in that space on a `Unorm` target, exactly as egui itself blends, so a canvas
//! in the window and an offscreen screenshot look the same.

use super::colour::{PAPER, Rgba};
use glam::Vec2;

pub use super::bounds::Bounds;
pub use super::camera::Camera2d;

/// Everything one frame of the canvas shows, drawn in this order:
/// background and grid, polylines (in order), arms (in order), markers (in order).
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub camera: Camera2d,
    /// Canvas colour behind everything (sRGB, see [`Rgba`]); alpha is normally 1.
    pub background: Rgba,
    pub grid: Option<Grid>,
    pub polylines: Vec<Polyline>,
    pub arms: Vec<ArmPose>,
    pub markers: Vec<Marker>,
}

impl Scene {
    /// An empty scene on the paper-white background with the default grid.
    pub fn new(camera: Camera2d) -> Self {
        Self {
            camera,
            background: PAPER,
            grid: Some(Grid::default()),
            polylines: Vec::new(),
            arms: Vec::new(),
            markers: Vec::new(),
        }
    }

    /// Bounds of all world-space content (polylines, arms with their link width and
    /// joint discs, marker centres). The grid has no extent and is ignored.
    pub fn content_bounds(&self) -> Bounds {
        let mut b = Bounds::EMPTY;
        for line in &self.polylines {
            b.include_points(&line.points);
        }
        for arm in &self.arms {
            let r = (0.5 * arm.link_width).max(arm.joint_radius);
            for &j in &arm.joints {
                b.include_circle(j, r);
            }
            if let (Some(base), BaseMarker::Mount { size }) = (arm.joints.first(), arm.base) {
                b.include_circle(*base + Vec2::new(0.0, -size), 1.3 * size);
            }
        }
        for m in &self.markers {
            b.include_point(m.position);
        }
        b
    }
}

/// A metric grid drawn behind everything, with axes through `origin`.
///
/// Lines are snapped to the pixel grid so 1 px lines stay crisp; a family of lines whose
/// on-screen spacing drops below 8 px fades out (gone below 3 px) instead of turning
/// into a fog. The colours are mixed over the background before drawing, which is
/// exact for an opaque background.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Spacing of the minor lines, metres (e.g. 0.01 = 1 cm).
    pub minor_spacing: f32,
    /// Spacing of the major lines, metres (e.g. 0.05 = 5 cm).
    pub major_spacing: f32,
    /// World point the axes pass through (and the lines are counted from).
    pub origin: Vec2,
    pub minor_colour: Rgba,
    pub major_colour: Rgba,
    pub axis_colour: Rgba,
    pub minor_width_px: f32,
    pub major_width_px: f32,
    pub axis_width_px: f32,
}

impl Default for Grid {
    /// 1 cm minor and 5 cm major lines in quiet greys, darker axes through (0, 0).
    fn default() -> Self {
        Self {
            minor_spacing: 0.01,
            major_spacing: 0.05,
            origin: Vec2::ZERO,
            minor_colour: [0.0, 0.0, 0.0, 0.055],
            major_colour: [0.0, 0.0, 0.0, 0.178],
            axis_colour: [0.0, 0.0, 0.0, 0.49],
            minor_width_px: 1.0,
            major_width_px: 1.0,
            axis_width_px: 1.0,
        }
    }
}

/// A dash pattern along a polyline, in pixels (constant under zoom).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dash {
    pub on_px: f32,
    pub off_px: f32,
}

/// A thick polyline with a constant on-screen width, mitred joins and butt ends.
#[derive(Clone, Debug, PartialEq)]
pub struct Polyline {
    /// World points, metres. Non-finite points are skipped; fewer than two points draw nothing.
    pub points: Vec<Vec2>,
    pub colour: Rgba,
    /// Line width in pixels (unchanged by zoom). Widths below 1 px draw as 1 px with
    /// proportionally lower opacity.
    pub width_px: f32,
    /// A width in metres instead (scaled by the zoom, like the world): a straight
    /// segment of width `w` is a filled rectangle, e.g. a cell of a map.
    pub width_m: Option<f32>,
    pub dash: Option<Dash>,
}

impl Polyline {
    pub fn new(points: Vec<Vec2>, colour: Rgba, width_px: f32) -> Self {
        Self {
            points,
            colour,
            width_px,
            width_m: None,
            dash: None,
        }
    }

    /// A segment from `a` to `b` of width `width_m` metres: a filled rectangle that
    /// zooms with the world (the cells of a map).
    pub fn band(a: Vec2, b: Vec2, colour: Rgba, width_m: f32) -> Self {
        Self {
            width_m: Some(width_m),
            ..Self::new(vec![a, b], colour, 1.0)
        }
    }

    /// The same polyline, dashed: `on_px` drawn, `off_px` gap.
    pub fn dashed(mut self, on_px: f32, off_px: f32) -> Self {
        self.dash = Some(Dash { on_px, off_px });
        self
    }
}

/// How the base (first joint) of an arm is marked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BaseMarker {
    None,
    /// A filled square of side `2 * half_size` metres centred on the base joint.
    Square {
        half_size: f32,
    },
    /// The mechanical "fixed support" symbol: a triangle under the base joint standing on
    /// a hatched ground bar; `size` (metres) is the triangle height.
    Mount {
        size: f32,
    },
}

/// One posture of a planar arm: links as capsules, joints as discs.
///
/// The whole arm is drawn as one shape (a union of signed distances), so a translucent
/// ghost posture has one uniform opacity — overlapping links do not darken the joints.
#[derive(Clone, Debug, PartialEq)]
pub struct ArmPose {
    /// Joint positions in metres: base first, endpoint last.
    pub joints: Vec<Vec2>,
    /// Link (capsule) width, metres.
    pub link_width: f32,
    /// Radius of the joint discs, metres (0 = no discs).
    pub joint_radius: f32,
    /// Whether the endpoint (last joint) also gets a disc.
    pub endpoint_disc: bool,
    pub link_colour: Rgba,
    pub joint_colour: Rgba,
    /// Outline of links, joints and the base marker.
    pub outline_colour: Rgba,
    pub outline_width_px: f32,
    /// Overall opacity multiplier (e.g. 0.35 for a ghost posture).
    pub alpha: f32,
    pub base: BaseMarker,
}

impl ArmPose {
    /// An arm in the default paper style: grey-blue links, white joints, dark outlines,
    /// a mount symbol at the base.
    pub fn new(joints: Vec<Vec2>) -> Self {
        use super::colour::{ARM_JOINT, ARM_LINK, ARM_OUTLINE};
        Self {
            joints,
            link_width: 0.016,
            joint_radius: 0.011,
            endpoint_disc: false,
            link_colour: ARM_LINK,
            joint_colour: ARM_JOINT,
            outline_colour: ARM_OUTLINE,
            outline_width_px: 1.5,
            alpha: 1.0,
            base: BaseMarker::Mount { size: 0.03 },
        }
    }

    /// The same posture as a translucent ghost (e.g. an earlier instant of the trial).
    pub fn ghost(mut self, alpha: f32) -> Self {
        self.alpha = alpha;
        self
    }
}

/// The outline of a [`Marker`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MarkerShape {
    Disc,
    Square,
}

/// A screen-sized marker at a world position (target point, current endpoint, …).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marker {
    /// World position, metres.
    pub position: Vec2,
    /// Radius (half side for squares) in pixels, unchanged by zoom.
    pub radius_px: f32,
    pub shape: MarkerShape,
    pub fill: Rgba,
    pub outline: Rgba,
    pub outline_width_px: f32,
}

impl Marker {
    /// A filled disc with a thin darker outline.
    pub fn disc(position: Vec2, radius_px: f32, fill: Rgba) -> Self {
        Self {
            position,
            radius_px,
            shape: MarkerShape::Disc,
            fill,
            outline: super::colour::ARM_OUTLINE,
            outline_width_px: 1.0,
        }
    }

    /// A hollow ring: transparent fill, `colour` outline of `width_px`.
    pub fn ring(position: Vec2, radius_px: f32, colour: Rgba, width_px: f32) -> Self {
        Self {
            position,
            radius_px,
            shape: MarkerShape::Disc,
            fill: [0.0; 4],
            outline: colour,
            outline_width_px: width_px,
        }
    }
}
