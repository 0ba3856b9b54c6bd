//! From user input to a written curve: point lists (JSON, TOML) and SVG files read as
//! strokes, placed in the workspace (fitted into a box, or scaled and moved), resampled
//! by arc length and rounded to a grid, and a duration that follows the length.

use crate::sim::PAPER_DOF;
use crate::sim::mechanics::arm::Arm;
use crate::sim::task::settings::{Anchor, Settings};
use crate::sim::task::setup::Setup;
use crate::sim::tools::checks::posture_from_deg;
use crate::sim::tools::manifold::project_to_fibre;
use std::path::Path;

use serde::Deserialize;

use super::curve::AlphaCurve;
use super::letters::{self, fit_into};
use super::spec::CurveSpec;
use super::strokes::{StrokesCurve, peaks, resample_stroke, split_at_corners};
use super::svg;
use crate::sim::error::SimError;

/// The grid written points are rounded to, points a metre (10 µm): what the link stores.
pub const GRID_PER_METRE: f64 = 100_000.0;

/// The arc-length spacing of resampled strokes [m].
pub const SPACING: f64 = 0.002;

/// Strokes shorter than this are dropped (a click without a drag) [m].
pub const MIN_STROKE: f64 = 0.002;

/// Strokes of points [m] (or file units).
pub type Strokes = Vec<Vec<[f64; 2]>>;

/// Where a curve read from a file goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Placement {
    /// Scaled uniformly and centred into (x0, y0, x1, y1) [m].
    Fit([f64; 4]),
    /// p ↦ offset + scale·p.
    ScaleOffset { scale: f64, offset: [f64; 2] },
    /// The coordinates are metres already.
    AsWritten,
}

/// A point list file: `points = [[x, y], …]` (one stroke) or `strokes = [[[x, y], …], …]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PointTable {
    points: Option<Vec<[f64; 2]>>,
    strokes: Option<Vec<Vec<[f64; 2]>>>,
}

/// A JSON point list: a table as above, a bare list of points or a bare list of strokes.
#[derive(Debug, Deserialize)]
#[serde(untagged, expecting = "expected one of these")]
enum PointJson {
    Points(Vec<[f64; 2]>),
    Strokes(Vec<Vec<[f64; 2]>>),
    Table(PointTable),
}

fn from_table(name: &str, t: PointTable) -> Result<Vec<Vec<[f64; 2]>>, SimError> {
    match (t.points, t.strokes) {
        (Some(p), None) => Ok(vec![p]),
        (None, Some(s)) => Ok(s),
        _ => Err(SimError::InvalidCurve(format!(
            "{name}: give either `points` (one stroke) or `strokes`, not both or neither"
        ))),
    }
}

/// The strokes of a curve file by its extension (`.svg`, `.json`, `.toml`), in the file's
/// units (y up), and whether it is an SVG (whose units are not metres).
pub fn parse_curve_file(name: &str, text: &str) -> Result<(Strokes, bool), SimError> {
    let ext = Path::new(name)
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let bad = |m: String| SimError::InvalidCurve(format!("{name}: {m}"));
    match ext.as_deref() {
        Some("svg") => Ok((svg::strokes_from_svg(text)?, true)),
        Some("json") => {
            let j: PointJson = serde_json::from_str(text).map_err(|e| {
                bad(format!(
                    "not a point list ([[x, y], …], [[[x, y], …], …] or {{\"strokes\": …}}): {e}"
                ))
            })?;
            match j {
                PointJson::Points(p) => Ok((vec![p], false)),
                PointJson::Strokes(s) => Ok((s, false)),
                PointJson::Table(t) => Ok((from_table(name, t)?, false)),
            }
        }
        Some("toml") => {
            let t: PointTable =
                toml::from_str(text).map_err(|e| bad(super::presets::parse_message(text, &e)))?;
            Ok((from_table(name, t)?, false))
        }
        _ => Err(bad("the curve file must end in .svg, .json or .toml".into())),
    }
}

/// Reads a curve file, see [`parse_curve_file`].
pub fn read_curve_file(path: &Path) -> Result<(Strokes, bool), SimError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| SimError::InvalidCurve(format!("{name}: cannot read the file: {e}")))?;
    parse_curve_file(&name, &text)
}

/// Strokes placed in the workspace.
pub fn place(
    strokes: &[Vec<[f64; 2]>],
    placement: Placement,
) -> Result<Vec<Vec<[f64; 2]>>, SimError> {
    match placement {
        Placement::Fit(b) => {
            letters::check_box("fit", b)?;
            Ok(fit_into(strokes, b))
        }
        Placement::ScaleOffset { scale, offset } => {
            crate::sim::error::require_positive("scale", scale)?;
            crate::sim::error::require_finite("offset[0]", offset[0])?;
            crate::sim::error::require_finite("offset[1]", offset[1])?;
            Ok(svg::scale_offset(strokes, scale, offset))
        }
        Placement::AsWritten => Ok(strokes.to_vec()),
    }
}

fn length(s: &[[f64; 2]]) -> f64 {
    s.windows(2)
        .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
        .sum()
}

/// How far from the shoulder a point of a curve may lie before it is resampled [m]: ten
/// times the reach of any arm of the presets, so that coordinates in the wrong unit (µm
/// given as metres, an SVG scaled by 10⁶) are refused at once instead of being resampled
/// every [`SPACING`] into gigabytes; the reach of the arm itself is checked later.
pub const MAX_EXTENT: f64 = 10.0;

/// A number for a message: as it is, or in exponent form when very large or small.
fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:.4e}")
    }
}

/// The longest curve that is resampled [m]: 50 000 samples of [`SPACING`].
pub const MAX_PATH: f64 = 100.0;

/// Every point finite and within [`MAX_EXTENT`] of the shoulder, or the first that is
/// not, named by its stroke and number (from 1); and the whole path at most [`MAX_PATH`].
fn check_extent(strokes: &[Vec<[f64; 2]>]) -> Result<(), SimError> {
    for (i, s) in strokes.iter().enumerate() {
        for (j, p) in s.iter().enumerate() {
            let at = if strokes.len() > 1 {
                format!("curve point {} of stroke {}", j + 1, i + 1)
            } else {
                format!("curve point {}", j + 1)
            };
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(SimError::InvalidCurve(format!(
                    "{at} ({}, {}) is not a finite number",
                    num(p[0]),
                    num(p[1])
                )));
            }
            let d = p[0].hypot(p[1]);
            if d > MAX_EXTENT {
                return Err(SimError::InvalidCurve(format!(
                    "{at} ({}, {}) m is {} m from the shoulder; an arm reaches about a metre \
                     — are the coordinates in metres (or the scale too large)?",
                    num(p[0]),
                    num(p[1]),
                    num(d)
                )));
            }
        }
    }
    let total: f64 = strokes.iter().map(|s| length(s)).sum();
    if total > MAX_PATH {
        return Err(SimError::InvalidCurve(format!(
            "the curve is {} m long; at most {MAX_PATH} m is written (a sample every {} mm)",
            num(total),
            SPACING * 1e3
        )));
    }
    Ok(())
}

/// Strokes [m] made ready to write: strokes shorter than [`MIN_STROKE`] dropped, each
/// resampled every [`SPACING`] and rounded to the grid of [`GRID_PER_METRE`]. `drawn`: a hand-drawn stroke
/// (resampled first, then cut at its corners, so that the jitter of the pointer makes no
/// corners); otherwise cut at the corners first (kept exact).
pub fn prepare(strokes: &[Vec<[f64; 2]>], drawn: bool) -> Result<Vec<Vec<[f64; 2]>>, SimError> {
    check_extent(strokes)?;
    let mut out = Vec::new();
    for s in strokes.iter().filter(|s| length(s) >= MIN_STROKE) {
        if drawn {
            out.extend(split_at_corners(&resample_stroke(
                s,
                SPACING,
                GRID_PER_METRE,
            )));
        } else {
            for piece in split_at_corners(s) {
                out.push(resample_stroke(&piece, SPACING, GRID_PER_METRE));
            }
        }
    }
    out.retain(|s| s.len() >= 2);
    if out.is_empty() {
        return Err(SimError::InvalidCurve(format!(
            "nothing to write: every stroke is shorter than {} mm",
            MIN_STROKE * 1e3
        )));
    }
    Ok(out)
}

/// The duration T [s] for writing `strokes` about as fast as the paper's α is written:
/// the peak speed and the peak acceleration at most the α's, rounded up to 0.5 s.
pub fn suggested_duration(strokes: &[Vec<[f64; 2]>]) -> Result<f64, SimError> {
    let unit = StrokesCurve::new(strokes, 1.0)?;
    let (v1, a1) = peaks(&unit);
    let (va, aa) = peaks(&AlphaCurve::paper());
    // Speed scales with 1/T, acceleration with 1/T².
    let t = (v1 / va).max((a1 / aa).sqrt()).max(0.5);
    Ok((t * 2.0).ceil() / 2.0)
}

/// The preset curve of prepared strokes.
pub fn strokes_spec(strokes: Vec<Vec<[f64; 2]>>) -> CurveSpec {
    CurveSpec::Strokes { strokes }
}

/// The settings with the curve `spec` and its duration T, checked by building their
/// [`Setup`]; or why not, with the point where the curve leaves the reach if it does.
/// `move_arm`: q(0) is moved along the arm so that the pen starts on the curve.
pub fn with_curve(
    settings: &Settings,
    spec: CurveSpec,
    duration: f64,
    move_arm: bool,
) -> Result<Settings, (String, Option<[f64; 2]>)> {
    let mut s = settings.clone();
    s.task.curve = spec;
    s.task.duration = duration;
    if move_arm {
        move_arm_to_start(&mut s)?;
    }
    match Setup::<PAPER_DOF>::new(&s) {
        Ok(_) => Ok(s),
        Err(e @ SimError::OutsideWorkspace { x, y, .. }) => Err((e.to_string(), Some([x, y]))),
        Err(e) => Err((e.to_string(), None)),
    }
}

/// q(0) moved along the arm (the nearest posture, by Newton steps onto the fibre
/// x(q) = x_d(0), eq. (17)) so that the pen starts where the curve does; the curve then
/// stays where it was written (`anchor = "curve"`).
fn move_arm_to_start(s: &mut Settings) -> Result<(), (String, Option<[f64; 2]>)> {
    let start = s
        .task
        .curve
        .build(s.task.duration)
        .map_err(|e| (e.to_string(), None))?
        .eval(0.0)
        .x;
    let arm = Arm::<PAPER_DOF>::new(&s.arm).map_err(|e| (e.to_string(), None))?;
    let q0 = posture_from_deg::<PAPER_DOF>("task.initial_posture_deg", &s.task.initial_posture_deg)
        .map_err(|e| (e.to_string(), None))?;
    let q = project_to_fibre(&arm, &q0, start, 1e-12, 50).map_err(|e| {
        (
            format!("the arm cannot start on the stroke: {e}"),
            Some([start.x, start.y]),
        )
    })?;
    s.task.initial_posture_deg = q.iter().map(|v| v.to_degrees()).collect();
    s.task.anchor = Anchor::Curve;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_files_in_every_form() {
        let one = r#"[[0, 0.3], [0.01, 0.31]]"#;
        let (s, svg) = parse_curve_file("a.json", one).unwrap();
        assert_eq!((s.len(), svg), (1, false));
        let many = r#"{"strokes": [[[0, 0.3], [0.01, 0.31]], [[0.02, 0.3], [0.03, 0.3]]]}"#;
        assert_eq!(parse_curve_file("a.json", many).unwrap().0.len(), 2);
        let bare = r#"[[[0, 0.3], [0.01, 0.31]], [[0.02, 0.3], [0.03, 0.3]]]"#;
        assert_eq!(parse_curve_file("a.json", bare).unwrap().0.len(), 2);
        let t = "points = [[0.0, 0.3], [0.01, 0.31]]";
        assert_eq!(parse_curve_file("a.TOML", t).unwrap().0.len(), 1);
        for (name, text) in [
            ("a.json", "{\"points\": 3}"),
            ("a.toml", "points = [[0.0, 0.3]]\nstrokes = []"),
            ("a.txt", "0 0"),
            ("a.svg", "<svg/>"),
        ] {
            let e = parse_curve_file(name, text).unwrap_err().to_string();
            assert!(e.contains(name) || e.contains("SVG"), "{e}");
        }
    }

    #[test]
    fn prepared_strokes_are_on_the_grid_and_the_duration_follows_the_length() {
        let s = vec![
            vec![[0.0, 0.3], [0.05, 0.3]],
            vec![[0.0, 0.31], [0.0, 0.3100001]],
        ];
        let p = prepare(&s, true).unwrap();
        assert_eq!(p.len(), 1, "the click is dropped");
        for v in p.iter().flatten().flatten() {
            assert_eq!((v * GRID_PER_METRE).round() / GRID_PER_METRE, *v);
        }
        let short = suggested_duration(&p).unwrap();
        let long = suggested_duration(
            &place(
                &p,
                Placement::ScaleOffset {
                    scale: 20.0,
                    offset: [0.0, 0.0],
                },
            )
            .unwrap(),
        )
        .unwrap();
        assert!(long > short, "{short} {long}");
        assert!(prepare(&[vec![[0.0, 0.0], [0.0, 0.001]]], false).is_err());
    }

    /// A coordinate as a hostile file may give it: small, huge, or not a number.
    fn coordinate() -> impl proptest::strategy::Strategy<Value = f64> {
        use proptest::prelude::*;
        prop_oneof![
            6 => -0.5f64..0.5,
            1 => (-300i32..300).prop_map(|e| 10f64.powi(e)),
            1 => Just(f64::NAN),
            1 => Just(f64::INFINITY),
            1 => Just(f64::NEG_INFINITY),
        ]
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]
        /// Whatever the points, the scale and the count, a curve file gives strokes of a
        /// bounded number of samples or one error, at once.
        #[test]
        fn any_curve_file_gives_bounded_strokes_or_one_error(
            strokes in proptest::collection::vec(
                proptest::collection::vec((coordinate(), coordinate()), 0..40), 0..4),
            scale_exp in -300i32..300,
            fit in proptest::bool::ANY,
        ) {
            let strokes: Strokes = strokes
                .into_iter()
                .map(|s| s.into_iter().map(|(x, y)| [x, y]).collect())
                .collect();
            let placement = if fit {
                Placement::Fit(letters::DEFAULT_BOX)
            } else {
                Placement::ScaleOffset { scale: 10f64.powi(scale_exp), offset: [0.0, 0.3] }
            };
            let started = std::time::Instant::now();
            match place(&strokes, placement).and_then(|s| prepare(&s, false)) {
                Ok(out) => {
                    let samples: usize = out.iter().map(Vec::len).sum();
                    let bound = (MAX_PATH / SPACING) as usize + 4 * 40 * 4;
                    proptest::prop_assert!(samples <= bound, "{samples} samples");
                    proptest::prop_assert!(out.iter().flatten().all(|p| p[0].is_finite() && p[1].is_finite()));
                }
                Err(e) => {
                    let text = e.to_string();
                    proptest::prop_assert!(!text.contains('\n') && text.len() < 400, "{text}");
                }
            }
            proptest::prop_assert!(started.elapsed().as_secs_f64() < 5.0);
        }
    }
}
