//! The path data of an SVG file as strokes: every `<path d="…">` (lines, cubic and
//! quadratic Béziers, arcs, closed subpaths), with the `transform`s of the path and its
//! ancestors, parsed by `roxmltree` and `svgtypes` and flattened by `kurbo`. Each subpath
//! is one stroke; y is flipped (SVG's y grows downwards, the workspace's upwards).

use kurbo::{Affine, BezPath, PathEl, Point, Shape};

use crate::sim::error::SimError;

/// Most points of all strokes of one file.
pub const MAX_POINTS: usize = 20_000;

/// The flattening tolerance as a fraction of the drawing's size (its bounding box
/// diagonal).
pub const RELATIVE_TOLERANCE: f64 = 2e-4;

fn bad(message: impl Into<String>) -> SimError {
    SimError::InvalidCurve(format!("SVG: {}", message.into()))
}

fn transform_of(node: roxmltree::Node<'_, '_>) -> Result<Affine, SimError> {
    let mut affine = Affine::IDENTITY;
    for n in node.ancestors().filter(|n| n.is_element()) {
        if let Some(t) = n.attribute("transform") {
            let t: svgtypes::Transform = t
                .parse()
                .map_err(|e| bad(format!("transform {t:?} of <{}>: {e}", n.tag_name().name())))?;
            affine = Affine::new([t.a, t.b, t.c, t.d, t.e, t.f]) * affine;
        }
    }
    Ok(affine)
}

/// The path data `d` as a kurbo path (arcs and the smooth/relative forms resolved by
/// svgtypes' simplifying parser).
pub fn parse_path_data(d: &str) -> Result<BezPath, SimError> {
    let mut path = BezPath::new();
    for seg in svgtypes::SimplifyingPathParser::from(d) {
        let seg = seg.map_err(|e| bad(format!("path data {:?}: {e}", short(d))))?;
        use svgtypes::SimplePathSegment as S;
        match seg {
            S::MoveTo { x, y } => path.move_to((x, y)),
            S::LineTo { x, y } => path.line_to((x, y)),
            S::CurveTo {
                x1,
                y1,
                x2,
                y2,
                x,
                y,
            } => path.curve_to((x1, y1), (x2, y2), (x, y)),
            S::Quadratic { x1, y1, x, y } => path.quad_to((x1, y1), (x, y)),
            S::ClosePath => path.close_path(),
        }
    }
    Ok(path)
}

fn short(d: &str) -> String {
    d.chars().take(40).collect()
}

/// Strokes (y up, in the file's user units) of every path of an SVG document.
pub fn strokes_from_svg(source: &str) -> Result<Vec<Vec<[f64; 2]>>, SimError> {
    let doc = roxmltree::Document::parse(source).map_err(|e| bad(format!("not XML: {e}")))?;
    let mut all = BezPath::new();
    for node in doc.descendants().filter(|n| n.has_tag_name("path")) {
        let Some(d) = node.attribute("d") else {
            continue;
        };
        let path = parse_path_data(d)?;
        let affine = transform_of(node)?;
        for el in path.elements() {
            all.push(affine * *el);
        }
    }
    if all.elements().is_empty() {
        return Err(bad("no <path> with path data `d` found"));
    }
    let bb = all.bounding_box();
    let size = bb.width().hypot(bb.height());
    if !(size.is_finite() && size > 0.0) {
        return Err(bad(format!("the paths have no extent (size {size})")));
    }
    let mut strokes: Vec<Vec<[f64; 2]>> = Vec::new();
    let mut start = Point::ZERO;
    let mut count = 0usize;
    let mut push = |strokes: &mut Vec<Vec<[f64; 2]>>, p: Point| {
        count += 1;
        if let Some(s) = strokes.last_mut() {
            s.push([p.x, -p.y]);
        }
    };
    kurbo::flatten(
        all.elements().iter().copied(),
        size * RELATIVE_TOLERANCE,
        |el| match el {
            PathEl::MoveTo(p) => {
                start = p;
                strokes.push(Vec::new());
                push(&mut strokes, p);
            }
            PathEl::LineTo(p) => push(&mut strokes, p),
            PathEl::ClosePath => push(&mut strokes, start),
            // flatten emits lines only.
            PathEl::QuadTo(_, p) | PathEl::CurveTo(_, _, p) => push(&mut strokes, p),
        },
    );
    if count > MAX_POINTS {
        return Err(bad(format!(
            "the paths flatten to {count} points, at most {MAX_POINTS} are accepted"
        )));
    }
    // A subpath of one point (a lone moveto) draws nothing.
    strokes.retain(|s| s.len() >= 2);
    if strokes.is_empty() {
        return Err(bad("the paths draw nothing (only move-tos)"));
    }
    Ok(strokes)
}

/// Strokes scaled by `scale` and moved by `offset` [m]: p ↦ offset + scale·p.
pub fn scale_offset(strokes: &[Vec<[f64; 2]>], scale: f64, offset: [f64; 2]) -> Vec<Vec<[f64; 2]>> {
    strokes
        .iter()
        .map(|s| {
            s.iter()
                .map(|p| [offset[0] + scale * p[0], offset[1] + scale * p[1]])
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every segment type: M/L/H/V, C/S, Q/T, A, Z, relative forms, a group transform.
    const ALL_SEGMENTS: &str = r#"<?xml version="1.0"?>
<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">
  <path d="M 10 10 L 20 10 H 30 V 20 l -5 5 Z"/>
  <g transform="translate(50 0)">
    <path d="M 0 50 C 10 40 20 40 30 50 S 50 60 60 50"/>
  </g>
  <path d="M 10 80 Q 20 70 30 80 T 50 80"/>
  <path d="M 60 80 A 10 10 0 0 1 80 80"/>
</svg>"#;

    #[test]
    fn every_segment_type_parses_and_flattens() {
        let s = strokes_from_svg(ALL_SEGMENTS).unwrap();
        assert_eq!(s.len(), 4);
        // Lines: M L H V l Z → 6 points, closed, y flipped.
        assert_eq!(s[0].len(), 6);
        assert_eq!(s[0][0], [10.0, -10.0]);
        assert_eq!(s[0][3], [30.0, -20.0]);
        assert_eq!(s[0].last(), s[0].first());
        // The cubics moved by the group's transform, ending at (110, 50).
        assert_eq!(s[1][0], [50.0, -50.0]);
        let end = s[1].last().unwrap();
        assert!((end[0] - 110.0).abs() < 1e-9 && (end[1] + 50.0).abs() < 1e-9);
        assert!(s[1].len() > 8, "a cubic flattens to many points");
        // Quadratic + smooth quadratic end at (50, 80).
        let end = s[2].last().unwrap();
        assert!((end[0] - 50.0).abs() < 1e-9 && (end[1] + 80.0).abs() < 1e-9);
        // The arc's half circle of radius 10 about (70, 80) bulges to y = 70 (−70 flipped:
        // sweep 1 goes through the top in SVG's frame).
        let top = s[3].iter().map(|p| p[1]).fold(f64::MIN, f64::max);
        assert!((top + 70.0).abs() < 0.05, "{top}");
        for p in &s[3] {
            let r = (p[0] - 70.0).hypot(p[1] + 80.0);
            assert!((r - 10.0).abs() < 0.05, "{p:?}: {r}");
        }
    }

    #[test]
    fn malformed_files_say_what_is_wrong() {
        let e = strokes_from_svg("<svg><path d='M 0 0 L'/>")
            .unwrap_err()
            .to_string();
        assert!(e.contains("not XML"), "{e}");
        let e = strokes_from_svg("<svg><rect/></svg>")
            .unwrap_err()
            .to_string();
        assert!(e.contains("no <path>"), "{e}");
        let e = strokes_from_svg("<svg><path d='M 0 0 L 1 x'/></svg>")
            .unwrap_err()
            .to_string();
        assert!(e.contains("path data"), "{e}");
        let e = strokes_from_svg("<svg><path d='M 0 0 L 1 1' transform='skew(('/></svg>")
            .unwrap_err()
            .to_string();
        assert!(e.contains("transform"), "{e}");
        let e = strokes_from_svg("<svg><path d='M 5 5'/></svg>")
            .unwrap_err()
            .to_string();
        assert!(e.contains("no extent") || e.contains("nothing"), "{e}");
    }
}
