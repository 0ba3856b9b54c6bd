//! A canvas [`Scene`] as SVG: what the canvas shows, in vector form. World metres map to
//! the SVG's pixels exactly as the canvas maps them (the scene's [`crate::render::Camera2d`],
//! its viewport the SVG's size), so an export at the canvas size overlays a screenshot.
//!
//! Drawn in the canvas's order: the background, the grid (major lines and axes), each
//! polyline as one `<path class="polyline">`, each arm as one `<g class="arm">` (links,
//! joint discs, the base marker), each marker as a `<circle>` or `<rect>` of
//! `class="marker"`. Widths in pixels stay pixels; a band's width in metres is scaled.

use glam::Vec2;
use svg::node::element::{Circle, Group, Line, Path, Rectangle};
use svg::{Document, Node};

use crate::render::{ArmPose, BaseMarker, Dash, Marker, MarkerShape, Polyline, Rgba, Scene};

use super::plot::hex;

/// Two decimals: enough for pixels, short files.
fn n(v: f32) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

fn opacity(c: Rgba, alpha: f32) -> String {
    n((c[3] * alpha).clamp(0.0, 1.0))
}

/// Path data through the finite points (`M x y L …`), `None` below two points.
fn path_data(points: impl Iterator<Item = Vec2>) -> Option<String> {
    let mut d = String::new();
    let mut count = 0;
    for p in points.filter(|p| p.is_finite()) {
        d.push_str(if count == 0 { "M" } else { " L" });
        d.push_str(&format!("{} {}", n(p.x), n(p.y)));
        count += 1;
    }
    (count >= 2).then_some(d)
}

/// The scene as an SVG document of `scene.camera.viewport` pixels.
pub fn scene_svg(scene: &Scene) -> String {
    let cam = scene.camera;
    let (w, h) = (cam.viewport.x, cam.viewport.y);
    let to = |p: Vec2| cam.world_to_screen(p);
    let mut doc = Document::new()
        .set("width", w)
        .set("height", h)
        .set("viewBox", (0, 0, w, h))
        .add(
            Rectangle::new()
                .set("width", w)
                .set("height", h)
                .set("fill", hex(scene.background))
                .set("fill-opacity", opacity(scene.background, 1.0)),
        );
    if let Some(grid) = &scene.grid {
        doc = doc.add(grid_group(scene, grid));
    }
    for line in &scene.polylines {
        if let Some(p) = polyline(line, &to, cam.pixels_per_metre) {
            doc = doc.add(p);
        }
    }
    for arm in &scene.arms {
        doc = doc.add(arm_group(arm, &to, cam.pixels_per_metre));
    }
    for m in &scene.markers {
        doc = doc.add(marker(m, &to));
    }
    doc.to_string()
}

/// The grid's major lines and axes (the minor lines are left out: at print sizes they
/// are a fog).
fn grid_group(scene: &Scene, grid: &crate::render::Grid) -> Group {
    let cam = scene.camera;
    let (lo, hi) = cam.visible_world();
    let mut g = Group::new().set("class", "grid");
    let spacing = grid.major_spacing;
    if !(spacing > 0.0 && spacing * cam.pixels_per_metre >= 8.0) {
        return g;
    }
    let line = |a: Vec2, b: Vec2, c: Rgba, width: f32| {
        let (a, b) = (cam.world_to_screen(a), cam.world_to_screen(b));
        Line::new()
            .set("x1", n(a.x))
            .set("y1", n(a.y))
            .set("x2", n(b.x))
            .set("y2", n(b.y))
            .set("stroke", hex(c))
            .set("stroke-opacity", opacity(c, 1.0))
            .set("stroke-width", n(width))
    };
    let o = grid.origin;
    // The line across the view at coordinate `at` of axis `axis` (0: x = at, 1: y = at).
    let across = |axis: usize, at: f32| {
        if axis == 0 {
            (Vec2::new(at, lo.y), Vec2::new(at, hi.y))
        } else {
            (Vec2::new(lo.x, at), Vec2::new(hi.x, at))
        }
    };
    let range = |axis: usize| {
        (
            ((lo[axis] - o[axis]) / spacing).ceil() as i64,
            ((hi[axis] - o[axis]) / spacing).floor() as i64,
        )
    };
    let (rx, ry) = (range(0), range(1));
    // At most a few hundred lines (a zoomed-out view falls back to the axes only).
    if (rx.1 - rx.0) + (ry.1 - ry.0) < 400 {
        for (axis, (k0, k1)) in [(0, rx), (1, ry)] {
            for k in (k0..=k1).filter(|&k| k != 0) {
                let (a, b) = across(axis, o[axis] + k as f32 * spacing);
                g = g.add(line(a, b, grid.major_colour, grid.major_width_px));
            }
        }
    }
    for axis in 0..2 {
        if (lo[axis]..=hi[axis]).contains(&o[axis]) {
            let (a, b) = across(axis, o[axis]);
            g = g.add(line(a, b, grid.axis_colour, grid.axis_width_px));
        }
    }
    g
}

fn polyline(line: &Polyline, to: &dyn Fn(Vec2) -> Vec2, ppm: f32) -> Option<Path> {
    let d = path_data(line.points.iter().map(|p| to(*p)))?;
    let width = match line.width_m {
        Some(m) => m * ppm,
        None => line.width_px.max(1.0),
    };
    // Below 1 px the canvas draws 1 px at proportionally lower opacity.
    let fade = match line.width_m {
        None if line.width_px < 1.0 => line.width_px.max(0.0),
        _ => 1.0,
    };
    let banded = line.width_m.is_some();
    let mut p = Path::new()
        .set("class", "polyline")
        .set("d", d)
        .set("fill", "none")
        .set("stroke", hex(line.colour))
        .set("stroke-opacity", opacity(line.colour, fade))
        .set("stroke-width", n(width))
        .set("stroke-linecap", "butt")
        .set("stroke-linejoin", if banded { "miter" } else { "round" });
    if let Some(Dash { on_px, off_px }) = line.dash {
        p = p.set("stroke-dasharray", format!("{} {}", n(on_px), n(off_px)));
    }
    Some(p)
}

fn arm_group(arm: &ArmPose, to: &dyn Fn(Vec2) -> Vec2, ppm: f32) -> Group {
    let mut g = Group::new()
        .set("class", "arm")
        .set("opacity", n(arm.alpha.clamp(0.0, 1.0)));
    let outline = hex(arm.outline_colour);
    let ow = n(arm.outline_width_px);
    if let (Some(base), BaseMarker::Mount { size }) = (arm.joints.first(), arm.base) {
        // The fixed support: a triangle under the base standing on a ground bar.
        let b = to(*base);
        let s = size * ppm;
        let tri = format!(
            "M{} {} L{} {} L{} {} Z",
            n(b.x),
            n(b.y),
            n(b.x - 0.6 * s),
            n(b.y + s),
            n(b.x + 0.6 * s),
            n(b.y + s)
        );
        g = g.add(
            Path::new()
                .set("class", "mount")
                .set("d", tri)
                .set("fill", hex(arm.link_colour))
                .set("stroke", outline.clone())
                .set("stroke-width", ow.clone()),
        );
        g = g.add(
            Line::new()
                .set("x1", n(b.x - 1.0 * s))
                .set("y1", n(b.y + s))
                .set("x2", n(b.x + 1.0 * s))
                .set("y2", n(b.y + s))
                .set("stroke", outline.clone())
                .set("stroke-width", n(2.0 * arm.outline_width_px)),
        );
    }
    if let (Some(base), BaseMarker::Square { half_size }) = (arm.joints.first(), arm.base) {
        let b = to(*base);
        let s = half_size * ppm;
        g = g.add(
            Rectangle::new()
                .set("x", n(b.x - s))
                .set("y", n(b.y - s))
                .set("width", n(2.0 * s))
                .set("height", n(2.0 * s))
                .set("fill", hex(arm.link_colour))
                .set("stroke", outline.clone())
                .set("stroke-width", ow.clone()),
        );
    }
    if let Some(d) = path_data(arm.joints.iter().map(|p| to(*p))) {
        let width = arm.link_width * ppm;
        // The outline under the link: one wider stroke, then the link's colour.
        g = g.add(
            Path::new()
                .set("class", "links")
                .set("d", d.clone())
                .set("fill", "none")
                .set("stroke", outline.clone())
                .set("stroke-width", n(width + 2.0 * arm.outline_width_px))
                .set("stroke-linecap", "round")
                .set("stroke-linejoin", "round"),
        );
        g = g.add(
            Path::new()
                .set("d", d)
                .set("fill", "none")
                .set("stroke", hex(arm.link_colour))
                .set("stroke-width", n(width))
                .set("stroke-linecap", "round")
                .set("stroke-linejoin", "round"),
        );
    }
    if arm.joint_radius > 0.0 {
        let last = arm.joints.len().saturating_sub(1);
        for (i, j) in arm.joints.iter().enumerate() {
            if i == last && !arm.endpoint_disc {
                continue;
            }
            let c = to(*j);
            g = g.add(
                Circle::new()
                    .set("cx", n(c.x))
                    .set("cy", n(c.y))
                    .set("r", n(arm.joint_radius * ppm))
                    .set("fill", hex(arm.joint_colour))
                    .set("stroke", outline.clone())
                    .set("stroke-width", ow.clone()),
            );
        }
    }
    g
}

fn marker(m: &Marker, to: &dyn Fn(Vec2) -> Vec2) -> svg::node::element::Element {
    let c = to(m.position);
    let r = m.radius_px;
    let style = |e: svg::node::element::Element| {
        let mut e = e;
        e.assign("class", "marker");
        e.assign("fill", hex(m.fill));
        e.assign("fill-opacity", opacity(m.fill, 1.0));
        e.assign("stroke", hex(m.outline));
        e.assign("stroke-opacity", opacity(m.outline, 1.0));
        e.assign("stroke-width", n(m.outline_width_px));
        e
    };
    match m.shape {
        MarkerShape::Disc => style(
            Circle::new()
                .set("cx", n(c.x))
                .set("cy", n(c.y))
                .set("r", n(r))
                .into(),
        ),
        MarkerShape::Square => style(
            Rectangle::new()
                .set("x", n(c.x - r))
                .set("y", n(c.y - r))
                .set("width", n(2.0 * r))
                .set("height", n(2.0 * r))
                .into(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::Camera2d;
    use glam::UVec2;

    #[test]
    fn every_polyline_arm_and_marker_is_an_element_at_the_canvas_position() {
        let cam = Camera2d::new(Vec2::ZERO, 1000.0, UVec2::new(200, 100));
        let mut s = Scene::new(cam);
        s.polylines.push(Polyline::new(
            vec![Vec2::new(-0.05, 0.0), Vec2::new(0.05, 0.02)],
            [1.0, 0.0, 0.0, 1.0],
            2.0,
        ));
        s.polylines
            .push(Polyline::new(vec![Vec2::ZERO], [0.0; 4], 1.0).dashed(2.0, 2.0));
        s.arms
            .push(ArmPose::new(vec![Vec2::ZERO, Vec2::new(0.03, 0.03)]));
        s.markers.push(Marker::disc(
            Vec2::new(0.05, 0.0),
            4.0,
            [0.0, 0.0, 1.0, 1.0],
        ));
        let text = scene_svg(&s);
        let doc = roxmltree::Document::parse(&text).unwrap();
        let class = |c: &str| {
            doc.descendants()
                .filter(|n| n.attribute("class") == Some(c))
                .count()
        };
        // A polyline of one point draws nothing, as on the canvas.
        assert_eq!(class("polyline"), 1);
        assert_eq!(class("arm"), 1);
        assert_eq!(class("marker"), 1);
        let root = doc.root_element();
        assert_eq!(root.attribute("width"), Some("200"));
        // World (0.05, 0) is 50 px right of the centre (100, 50).
        let m = doc
            .descendants()
            .find(|n| n.attribute("class") == Some("marker"))
            .unwrap();
        assert_eq!(m.attribute("cx"), Some("150"));
        assert_eq!(m.attribute("cy"), Some("50"));
        let p = doc
            .descendants()
            .find(|n| n.attribute("class") == Some("polyline"))
            .unwrap();
        assert_eq!(p.attribute("d"), Some("M50 50 L150 30"));
    }
}
