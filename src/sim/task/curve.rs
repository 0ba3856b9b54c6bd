//! Desired endpoint trajectories x_d(t) with their first two time derivatives: the α of
//! eqs. (43)–(44), user polylines, and the minimum-jerk time law. How a preset writes a
//! curve is [`super::spec::CurveSpec`].

use std::f64::consts::TAU;

use nalgebra::Vector2;

use crate::sim::error::{SimError, require_finite, require_positive};
/// x_d, ẋ_d and ẍ_d at one instant (defined with the controller that tracks it).
pub use crate::sim::mechanics::control::CurvePoint;

/// A desired endpoint trajectory over [0, T].
pub trait Curve: Send + Sync + std::fmt::Debug {
    /// Duration T [s].
    fn duration(&self) -> f64;
    /// x_d(t), ẋ_d(t), ẍ_d(t); t is clamped to [0, T].
    fn eval(&self, t: f64) -> CurvePoint;
    /// Whether the pen writes at t (false on the pen-up moves of [`super::strokes`]).
    fn inked(&self, _t: f64) -> bool {
        true
    }
    /// Whether the curve has pen-up moves at all.
    fn has_pen_ups(&self) -> bool {
        false
    }
}

/// The minimum-jerk time law σ(s) = 10 s³ − 15 s⁴ + 6 s⁵ on s ∈ [0, 1] and its derivatives.
#[inline]
pub fn min_jerk(s: f64) -> (f64, f64, f64) {
    let s = s.clamp(0.0, 1.0);
    let s2 = s * s;
    let s3 = s2 * s;
    (
        s3 * (10.0 - 15.0 * s + 6.0 * s2),
        30.0 * s2 * (1.0 - 2.0 * s + s2),
        60.0 * s * (1.0 - 3.0 * s + 2.0 * s2),
    )
}

/// The handwritten character α of eqs. (43)–(44):
/// x_d(t) = c + (a_x cos ω(t), a_y cos(r ω(t))), ω(t) = 2π (10 s³ − 15 s⁴ + 6 s⁵), s = t/T.
/// The paper has c = (0, 0.30) m, a = (0.075, 0.100) m, r = 1.5, T = 2 s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlphaCurve {
    pub center: Vector2<f64>,
    pub amplitude: Vector2<f64>,
    pub ratio: f64,
    pub duration: f64,
}

impl AlphaCurve {
    /// The paper's curve.
    pub fn paper() -> Self {
        AlphaCurve {
            center: Vector2::new(0.0, 0.30),
            amplitude: Vector2::new(0.075, 0.100),
            ratio: 1.5,
            duration: 2.0,
        }
    }
}

impl Curve for AlphaCurve {
    fn duration(&self) -> f64 {
        self.duration
    }

    fn eval(&self, t: f64) -> CurvePoint {
        let big_t = self.duration;
        let (sig, dsig, ddsig) = min_jerk(t / big_t);
        let w = TAU * sig;
        let wd = TAU * dsig / big_t;
        let wdd = TAU * ddsig / (big_t * big_t);
        let r = self.ratio;
        let (s1, c1) = w.sin_cos();
        let (s2, c2) = (r * w).sin_cos();
        let (ax, ay) = (self.amplitude.x, self.amplitude.y);
        CurvePoint {
            x: self.center + Vector2::new(ax * c1, ay * c2),
            xd: Vector2::new(-ax * s1 * wd, -ay * r * s2 * wd),
            xdd: Vector2::new(
                -ax * (c1 * wd * wd + s1 * wdd),
                -ay * r * (r * c2 * wd * wd + s2 * wdd),
            ),
        }
    }
}

/// A user curve through sampled points: a natural cubic spline through the points,
/// parameterised by chord length u, traversed with the minimum-jerk time law
/// u(t) = U σ(t/T). The result is C², starts and ends at rest.
#[derive(Debug, Clone, PartialEq)]
pub struct PolylineCurve {
    knots: Vec<f64>,
    x: Spline,
    y: Spline,
    duration: f64,
}

#[derive(Debug, Clone, PartialEq)]
struct Spline {
    values: Vec<f64>,
    /// Second derivatives at the knots.
    m: Vec<f64>,
}

impl Spline {
    fn natural(knots: &[f64], values: &[f64]) -> Self {
        let n = knots.len();
        let mut m = vec![0.0; n];
        if n > 2 {
            // Thomas algorithm for the interior second derivatives.
            let mut c_prime = vec![0.0; n];
            let mut d_prime = vec![0.0; n];
            for i in 1..n - 1 {
                let h0 = knots[i] - knots[i - 1];
                let h1 = knots[i + 1] - knots[i];
                let a = h0 / 6.0;
                let b = (h0 + h1) / 3.0;
                let c = h1 / 6.0;
                let d = (values[i + 1] - values[i]) / h1 - (values[i] - values[i - 1]) / h0;
                let denom = b - a * c_prime[i - 1];
                c_prime[i] = c / denom;
                d_prime[i] = (d - a * d_prime[i - 1]) / denom;
            }
            for i in (1..n - 1).rev() {
                m[i] = d_prime[i] - c_prime[i] * m[i + 1];
            }
        }
        Spline {
            values: values.to_vec(),
            m,
        }
    }

    /// Value and first two derivatives at u in segment i.
    fn eval(&self, knots: &[f64], i: usize, u: f64) -> (f64, f64, f64) {
        let h = knots[i + 1] - knots[i];
        let a = (knots[i + 1] - u) / h;
        let b = (u - knots[i]) / h;
        let (y0, y1, m0, m1) = (self.values[i], self.values[i + 1], self.m[i], self.m[i + 1]);
        let y = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let dy =
            (y1 - y0) / h - (3.0 * a * a - 1.0) / 6.0 * h * m0 + (3.0 * b * b - 1.0) / 6.0 * h * m1;
        let ddy = a * m0 + b * m1;
        (y, dy, ddy)
    }
}

impl PolylineCurve {
    /// Builds the curve; consecutive duplicate points are dropped.
    pub fn new(points: &[[f64; 2]], duration: f64) -> Result<Self, SimError> {
        require_positive("task.duration", duration)?;
        let mut pts: Vec<Vector2<f64>> = Vec::with_capacity(points.len());
        for (i, p) in points.iter().enumerate() {
            require_finite(&format!("task.curve.points[{i}][0]"), p[0])?;
            require_finite(&format!("task.curve.points[{i}][1]"), p[1])?;
            let v = Vector2::new(p[0], p[1]);
            if pts.last().is_none_or(|l| (l - v).norm() > 1e-9) {
                pts.push(v);
            }
        }
        if pts.len() < 2 {
            return Err(SimError::InvalidCurve(format!(
                "a polyline needs at least 2 distinct points, got {}",
                pts.len()
            )));
        }
        let mut knots = vec![0.0];
        for w in pts.windows(2) {
            knots.push(knots.last().copied().unwrap_or(0.0) + (w[1] - w[0]).norm());
        }
        let xs: Vec<f64> = pts.iter().map(|p| p.x).collect();
        let ys: Vec<f64> = pts.iter().map(|p| p.y).collect();
        Ok(PolylineCurve {
            x: Spline::natural(&knots, &xs),
            y: Spline::natural(&knots, &ys),
            knots,
            duration,
        })
    }

    /// Chord length U of the curve [m].
    pub fn chord_length(&self) -> f64 {
        self.knots.last().copied().unwrap_or(0.0)
    }
}

impl Curve for PolylineCurve {
    fn duration(&self) -> f64 {
        self.duration
    }

    fn eval(&self, t: f64) -> CurvePoint {
        let total = self.chord_length();
        let (sig, dsig, ddsig) = min_jerk(t / self.duration);
        let u = total * sig;
        let ud = total * dsig / self.duration;
        let udd = total * ddsig / (self.duration * self.duration);
        let seg = match self.knots.binary_search_by(|k| k.total_cmp(&u)) {
            Ok(i) => i.min(self.knots.len() - 2),
            Err(i) => i.saturating_sub(1).min(self.knots.len() - 2),
        };
        let (x, dx, ddx) = self.x.eval(&self.knots, seg, u);
        let (y, dy, ddy) = self.y.eval(&self.knots, seg, u);
        CurvePoint {
            x: Vector2::new(x, y),
            xd: Vector2::new(dx, dy) * ud,
            xdd: Vector2::new(ddx, ddy) * ud * ud + Vector2::new(dx, dy) * udd,
        }
    }
}

/// A curve translated by a constant offset (used to anchor a curve on the arm's endpoint).
#[derive(Debug)]
pub struct Shifted {
    pub curve: Box<dyn Curve>,
    pub offset: Vector2<f64>,
}

impl Curve for Shifted {
    fn duration(&self) -> f64 {
        self.curve.duration()
    }
    fn eval(&self, t: f64) -> CurvePoint {
        let mut p = self.curve.eval(t);
        p.x += self.offset;
        p
    }
    fn inked(&self, t: f64) -> bool {
        self.curve.inked(t)
    }
    fn has_pen_ups(&self) -> bool {
        self.curve.has_pen_ups()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check_derivatives(c: &dyn Curve) {
        let h = 1e-5;
        let n = 200;
        for i in 1..n {
            let t = c.duration() * i as f64 / n as f64;
            let p = c.eval(t);
            let (a, b) = (c.eval(t - h), c.eval(t + h));
            let xd = (b.x - a.x) / (2.0 * h);
            let xdd = (b.xd - a.xd) / (2.0 * h);
            assert!(
                (xd - p.xd).norm() < 1e-6 * (1.0 + p.xd.norm()),
                "ẋ at {t}: {xd} vs {}",
                p.xd
            );
            assert!(
                (xdd - p.xdd).norm() < 1e-5 * (1.0 + p.xdd.norm()),
                "ẍ at {t}: {xdd} vs {}",
                p.xdd
            );
        }
    }

    #[test]
    fn alpha_matches_the_paper_endpoints() {
        let c = AlphaCurve::paper();
        let p0 = c.eval(0.0);
        let p1 = c.eval(2.0);
        assert!((p0.x - Vector2::new(0.075, 0.400)).norm() < 1e-15);
        assert!((p1.x - Vector2::new(0.075, 0.200)).norm() < 1e-15);
        for p in [p0, p1] {
            assert!(p.xd.norm() < 1e-15 && p.xdd.norm() < 1e-15);
        }
    }

    #[test]
    fn alpha_derivatives_match_finite_differences() {
        check_derivatives(&AlphaCurve::paper());
    }

    #[test]
    fn polyline_is_smooth_and_passes_through_its_points() {
        let pts = [
            [0.0, 0.3],
            [0.05, 0.35],
            [0.1, 0.3],
            [0.05, 0.25],
            [0.02, 0.27],
        ];
        let c = PolylineCurve::new(&pts, 1.5).unwrap();
        check_derivatives(&c);
        let p0 = c.eval(0.0);
        let p1 = c.eval(1.5);
        assert!((p0.x - Vector2::new(0.0, 0.3)).norm() < 1e-15);
        assert!((p1.x - Vector2::new(0.02, 0.27)).norm() < 1e-12);
        assert!(p0.xd.norm() < 1e-15 && p1.xd.norm() < 1e-12);
        // An interior knot is visited.
        let on = (0..=3000)
            .any(|i| (c.eval(1.5 * i as f64 / 3000.0).x - Vector2::new(0.1, 0.3)).norm() < 2e-4);
        assert!(on);
    }

    #[test]
    fn polyline_rejects_bad_points() {
        assert!(PolylineCurve::new(&[[0.0, 0.0]], 1.0).is_err());
        assert!(PolylineCurve::new(&[[0.0, 0.0], [0.0, 0.0]], 1.0).is_err());
        let e = PolylineCurve::new(&[[0.0, 0.0], [f64::NAN, 1.0]], 1.0).unwrap_err();
        assert!(e.to_string().contains("points[1][0]"), "{e}");
        assert!(PolylineCurve::new(&[[0.0, 0.0], [1.0, 1.0]], -1.0).is_err());
    }
}
