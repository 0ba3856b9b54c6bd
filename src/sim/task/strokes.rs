//! Curves with pen lifts: several strokes written one after the other, joined by pen-up
//! moves that the arm travels but does not ink. Each stroke and each pen-up move is a
//! rest-to-rest segment timed by the minimum-jerk law, so x_d(t) is C² in time even where
//! the path has corners (ẋ_d = ẍ_d = 0 at every joint of two segments).

use nalgebra::Vector2;

use super::curve::{Curve, CurvePoint, PolylineCurve};
use crate::sim::error::{SimError, require_finite, require_positive};

/// Pen-up moves shorter than this are left out: the strokes touch [m].
pub const JOIN_TOLERANCE: f64 = 1e-6;

/// A stroke turning by more than this at one of its points [rad] (60°) is split there:
/// the pen stops at the corner instead of the spline rounding it off.
pub const CORNER_ANGLE: f64 = std::f64::consts::FRAC_PI_3;

/// Largest peak speed |ẋ_d| of a written curve [m/s]: about six times the α's (0.49 m/s);
/// beyond it the feedback loop of eq. (45) lags by more than the curve's size.
pub const MAX_SPEED: f64 = 3.0;

/// Largest peak acceleration |ẍ_d| of a written curve [m/s²] (the α's is 1.5 m/s²).
pub const MAX_ACCELERATION: f64 = 60.0;

/// One rest-to-rest piece of a written curve.
#[derive(Debug, Clone, PartialEq)]
struct Segment {
    /// Start time [s].
    t0: f64,
    path: PolylineCurve,
    inked: bool,
}

/// Strokes joined by straight pen-up moves, see the module documentation.
///
/// Segment i lasts τ_i = T √L_i / Σ_j √L_j, L_i its chord length: a minimum-jerk segment
/// peaks at |ẍ| ≈ 5.77 L/τ², so this gives every segment the same peak acceleration.
#[derive(Debug, Clone, PartialEq)]
pub struct StrokesCurve {
    segments: Vec<Segment>,
    duration: f64,
}

impl StrokesCurve {
    /// Builds the curve over `duration` from strokes of points [m]; consecutive duplicate
    /// points are dropped, and each stroke needs two distinct points.
    pub fn new(strokes: &[Vec<[f64; 2]>], duration: f64) -> Result<Self, SimError> {
        require_positive("task.duration", duration)?;
        if strokes.is_empty() {
            return Err(SimError::InvalidCurve(
                "a written curve needs at least one stroke".into(),
            ));
        }
        // (points, inked, stroke number) of every piece, pen-up moves included.
        let mut pieces: Vec<(Vec<[f64; 2]>, bool, usize)> = Vec::new();
        for (s, stroke) in strokes.iter().enumerate() {
            for (i, p) in stroke.iter().enumerate() {
                require_finite(&format!("task.curve.strokes[{s}][{i}][0]"), p[0])?;
                require_finite(&format!("task.curve.strokes[{s}][{i}][1]"), p[1])?;
            }
            if let (Some((prev, _, _)), Some(first)) = (pieces.last(), stroke.first())
                && let Some(last) = prev.last()
                && dist(last, first) > JOIN_TOLERANCE
            {
                pieces.push((vec![*last, *first], false, s + 1));
            }
            for piece in split_at_corners(stroke) {
                pieces.push((piece, true, s + 1));
            }
        }
        let mut built = Vec::with_capacity(pieces.len());
        for (points, inked, number) in &pieces {
            // Unit duration first, to learn the chord length.
            let path = PolylineCurve::new(points, 1.0).map_err(|e| match e {
                SimError::InvalidCurve(m) => {
                    SimError::InvalidCurve(format!("stroke {number} of the written curve: {m}"))
                }
                other => other,
            })?;
            built.push((points, *inked, path.chord_length().sqrt()));
        }
        let total: f64 = built.iter().map(|b| b.2).sum();
        let mut t0 = 0.0;
        let mut segments = Vec::with_capacity(built.len());
        for (points, inked, w) in built {
            let tau = duration * w / total;
            segments.push(Segment {
                t0,
                path: PolylineCurve::new(points, tau)?,
                inked,
            });
            t0 += tau;
        }
        Ok(StrokesCurve { segments, duration })
    }

    /// The segment active at t (the last one whose start is ≤ t).
    fn segment(&self, t: f64) -> &Segment {
        let i = self.segments.partition_point(|s| s.t0 <= t);
        &self.segments[i.saturating_sub(1)]
    }

    /// (start, end, inked) of every segment [s].
    pub fn segment_times(&self) -> Vec<(f64, f64, bool)> {
        self.segments
            .iter()
            .map(|s| (s.t0, s.t0 + s.path.duration(), s.inked))
            .collect()
    }

    /// Number of inked strokes.
    pub fn stroke_count(&self) -> usize {
        self.segments.iter().filter(|s| s.inked).count()
    }
}

/// A stroke cut at its corners (turns above [`CORNER_ANGLE`]) into pieces that touch.
pub fn split_at_corners(stroke: &[[f64; 2]]) -> Vec<Vec<[f64; 2]>> {
    let mut pts: Vec<[f64; 2]> = Vec::with_capacity(stroke.len());
    for p in stroke {
        if pts.last().is_none_or(|l| dist(l, p) > 1e-9) {
            pts.push(*p);
        }
    }
    let mut out = Vec::new();
    let mut cur = pts.first().map(|p| vec![*p]).unwrap_or_default();
    for i in 1..pts.len() {
        cur.push(pts[i]);
        if let Some(next) = pts.get(i + 1) {
            let (a, b, c) = (pts[i - 1], pts[i], *next);
            let u = [b[0] - a[0], b[1] - a[1]];
            let v = [c[0] - b[0], c[1] - b[1]];
            let turn = (u[0] * v[1] - u[1] * v[0]).atan2(u[0] * v[0] + u[1] * v[1]);
            if turn.abs() > CORNER_ANGLE {
                out.push(std::mem::replace(&mut cur, vec![b]));
            }
        }
    }
    out.push(cur);
    out
}

fn dist(a: &[f64; 2], b: &[f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

impl Curve for StrokesCurve {
    fn duration(&self) -> f64 {
        self.duration
    }

    fn eval(&self, t: f64) -> CurvePoint {
        let t = t.clamp(0.0, self.duration);
        let s = self.segment(t);
        s.path.eval(t - s.t0)
    }

    fn inked(&self, t: f64) -> bool {
        self.segment(t.clamp(0.0, self.duration)).inked
    }

    fn has_pen_ups(&self) -> bool {
        self.segments.iter().any(|s| !s.inked)
    }
}

/// Peak |ẋ_d| and |ẍ_d| of a curve, sampled at 2000 instants.
pub fn peaks(curve: &dyn Curve) -> (f64, f64) {
    let n = 2000;
    (0..=n).fold((0.0f64, 0.0f64), |(v, a), i| {
        let p = curve.eval(curve.duration() * i as f64 / n as f64);
        (v.max(p.xd.norm()), a.max(p.xdd.norm()))
    })
}

/// Refuses a curve whose peak speed or acceleration exceeds [`MAX_SPEED`] or
/// [`MAX_ACCELERATION`], suggesting the duration that would bring it within both.
pub fn check_peaks(curve: &dyn Curve) -> Result<(), SimError> {
    let (v, a) = peaks(curve);
    if v > MAX_SPEED || a > MAX_ACCELERATION {
        // Speed scales with 1/T, acceleration with 1/T².
        let t = curve.duration();
        let suggested = (t * v / MAX_SPEED).max(t * (a / MAX_ACCELERATION).sqrt());
        return Err(SimError::InvalidCurve(format!(
            "the curve is too fast for T = {t} s: it needs a peak speed of {v:.2} m/s and a peak \
             acceleration of {a:.1} m/s² (at most {MAX_SPEED} m/s and {MAX_ACCELERATION} m/s²); \
             set `task.duration` to at least {:.1} s",
            (suggested * 10.0).ceil() / 10.0
        )));
    }
    Ok(())
}

/// Resamples a drawn stroke by arc length at `spacing` [m] (first and last point kept) and
/// rounds every point to a grid of `per_metre` points a metre (0: no rounding), as
/// n / per_metre with n whole (so that the value is the closest to the grid point). The spline through the
/// result stays within `spacing / 2` of the drawn points on strokes whose curvature radius
/// is above the spacing (see the tests).
pub fn resample_stroke(points: &[[f64; 2]], spacing: f64, per_metre: f64) -> Vec<[f64; 2]> {
    let q = |p: Vector2<f64>| -> [f64; 2] {
        if per_metre > 0.0 {
            [
                (p.x * per_metre).round() / per_metre,
                (p.y * per_metre).round() / per_metre,
            ]
        } else {
            [p.x, p.y]
        }
    };
    let pts: Vec<Vector2<f64>> = points.iter().map(|p| Vector2::new(p[0], p[1])).collect();
    let Some(first) = pts.first() else {
        return Vec::new();
    };
    let mut cum = vec![0.0];
    for w in pts.windows(2) {
        cum.push(cum.last().copied().unwrap_or(0.0) + (w[1] - w[0]).norm());
    }
    let total = cum.last().copied().unwrap_or(0.0);
    let n = (total / spacing).ceil().max(1.0) as usize;
    let mut out = vec![q(*first)];
    let mut j = 0;
    for k in 1..=n {
        let s = total * k as f64 / n as f64;
        while j + 2 < cum.len() && cum[j + 1] < s {
            j += 1;
        }
        let h = cum.get(j + 1).copied().unwrap_or(total) - cum[j];
        let f = if h > 0.0 {
            ((s - cum[j]) / h).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let p = pts[j] + (pts.get(j + 1).copied().unwrap_or(pts[j]) - pts[j]) * f;
        let p = q(p);
        if out.last().is_none_or(|l| dist(l, &p) > 1e-12) {
            out.push(p);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_strokes() -> Vec<Vec<[f64; 2]>> {
        vec![
            vec![[0.0, 0.30], [0.02, 0.31], [0.04, 0.31], [0.05, 0.30]],
            // A corner: the second stroke starts away from the first's end.
            vec![[0.06, 0.32], [0.06, 0.28], [0.09, 0.28]],
            // Touching the previous end: no pen-up between them.
            vec![[0.09, 0.28], [0.10, 0.30]],
        ]
    }

    #[test]
    fn x_d_is_c2_in_time_by_finite_differences() {
        let c = StrokesCurve::new(&two_strokes(), 3.0).unwrap();
        let h = 1e-5;
        let n = 3000;
        for i in 1..n {
            let t = 3.0 * i as f64 / n as f64;
            let (a, p, b) = (c.eval(t - h), c.eval(t), c.eval(t + h));
            let xd = (b.x - a.x) / (2.0 * h);
            let xdd = (b.xd - a.xd) / (2.0 * h);
            assert!((xd - p.xd).norm() < 1e-5 * (1.0 + p.xd.norm()), "ẋ at {t}");
            assert!(
                (xdd - p.xdd).norm() < 1e-3 * (1.0 + p.xdd.norm()),
                "ẍ at {t}"
            );
            // ẍ_d continuous: no jump across any instant (also the segment joints).
            assert!((b.xdd - a.xdd).norm() < 1e-2, "ẍ jumps at {t}");
        }
    }

    #[test]
    fn pen_up_segments_start_and_end_at_rest() {
        let c = StrokesCurve::new(&two_strokes(), 3.0).unwrap();
        let segs = c.segment_times();
        // stroke, pen-up, stroke cut at its right-angle corner, stroke.
        let kinds: Vec<bool> = segs.iter().map(|s| s.2).collect();
        assert_eq!(kinds, [true, false, true, true, true]);
        assert_eq!(c.stroke_count(), 4);
        // The pen stops at the corner (0.06, 0.28).
        assert!((c.eval(segs[2].1).x - Vector2::new(0.06, 0.28)).norm() < 1e-12);
        assert!(c.has_pen_ups());
        for (t0, t1, _) in &segs {
            for t in [*t0, *t1] {
                let p = c.eval(t);
                assert!(p.xd.norm() < 1e-9 && p.xdd.norm() < 1e-9, "{t}: {p:?}");
            }
        }
        let (t0, t1, _) = segs[1];
        assert!(!c.inked(0.5 * (t0 + t1)));
        assert!(c.inked(0.5 * segs[0].1));
        // The pen-up move is the straight line between the strokes.
        assert!((c.eval(t0).x - Vector2::new(0.05, 0.30)).norm() < 1e-12);
        assert!((c.eval(t1).x - Vector2::new(0.06, 0.32)).norm() < 1e-12);
        assert!((segs.last().unwrap().1 - 3.0).abs() < 1e-12);
    }

    #[test]
    fn degenerate_strokes_are_refused_by_number() {
        let e =
            StrokesCurve::new(&[vec![[0.0, 0.3], [0.1, 0.3]], vec![[0.2, 0.3]]], 1.0).unwrap_err();
        assert!(e.to_string().contains("stroke 2"), "{e}");
        assert!(StrokesCurve::new(&[], 1.0).is_err());
        let e = StrokesCurve::new(&[vec![[0.0, 0.3], [f64::NAN, 0.3]]], 1.0).unwrap_err();
        assert!(e.to_string().contains("strokes[0][1][0]"), "{e}");
    }

    #[test]
    fn a_too_fast_curve_is_refused_with_a_longer_t() {
        let c = StrokesCurve::new(&two_strokes(), 0.05).unwrap();
        let e = check_peaks(&c).unwrap_err().to_string();
        assert!(e.contains("task.duration") && e.contains("at least"), "{e}");
        assert!(check_peaks(&StrokesCurve::new(&two_strokes(), 3.0).unwrap()).is_ok());
    }

    #[test]
    fn resampling_keeps_the_drawn_points_within_half_the_spacing() {
        // A drawn arc of radius 4 cm, sampled unevenly as a mouse would.
        let drawn: Vec<[f64; 2]> = (0..=120)
            .map(|i| {
                let s = (i as f64 / 120.0).powf(1.3) * 4.0;
                [0.04 * s.cos(), 0.3 + 0.04 * s.sin()]
            })
            .collect();
        let spacing = 0.003;
        let pts = resample_stroke(&drawn, spacing, 1e4);
        assert_eq!(pts[0], [0.04, 0.3]);
        let c = PolylineCurve::new(&pts, 1.0).unwrap();
        let samples: Vec<Vector2<f64>> =
            (0..=20000).map(|i| c.eval(i as f64 / 20000.0).x).collect();
        for p in &drawn {
            let p = Vector2::new(p[0], p[1]);
            let d = samples
                .iter()
                .map(|s| (s - p).norm())
                .fold(f64::MAX, f64::min);
            assert!(d < spacing / 2.0, "{p}: {d}");
        }
        // Points on the 0.1 mm grid.
        for p in &pts {
            for v in p {
                assert!((v * 1e4 - (v * 1e4).round()).abs() < 1e-6, "{v}");
            }
        }
    }
}
