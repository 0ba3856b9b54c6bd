//! The colours of a gain map, shared by the app and the `--png` figure: the crate's
//! viridis scale ([`crate::palette::viridis`])
//! (log for errors and growth), failed cells in a colour of their own.

use super::cell::Cell;
use super::run::{Metric, SweepOutcome};
use crate::palette::viridis;

/// A failed cell (diverged, singular Jacobian, refused settings).
pub const FAILED: [f32; 3] = [0.62, 0.10, 0.12];
/// A cell with nothing to colour by (e.g. the threshold not reached).
pub const NONE: [f32; 3] = [0.80, 0.80, 0.80];
/// A cell not computed yet.
pub const PENDING: [f32; 3] = [0.95, 0.95, 0.95];
/// The threshold contour and the paper's setting.
pub const INK: [f32; 3] = [0.05, 0.05, 0.05];

/// The colour at `f` ∈ [0, 1] of the scale (low: dark purple, high: yellow).
pub fn scale(f: f64) -> [f32; 3] {
    let f = if f.is_finite() {
        f.clamp(0.0, 1.0)
    } else {
        0.0
    } as f32;
    let c = viridis(f);
    [c[0], c[1], c[2]]
}

/// The range of the colour scale of a map: the metric's extremes over its cells (for
/// trials-to: 1 ..= N), widened to at least a decade on a log scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub lo: f64,
    pub hi: f64,
    pub log: bool,
}

impl Range {
    /// The range of `metric` over the cells of `o`.
    pub fn of(o: &SweepOutcome, m: Metric) -> Range {
        if m == Metric::TrialsTo {
            return Range {
                lo: 1.0,
                hi: (o.params.trials as f64).max(2.0),
                log: false,
            };
        }
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for c in o.cells.iter().flatten().filter(|c| c.error.is_none()) {
            if let Some(v) = m.value(c).filter(|v| v.is_finite() && *v > 0.0) {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        if !lo.is_finite() {
            (lo, hi) = (1e-6, 1e-2);
        }
        if m == Metric::Monotone {
            lo = 1.0;
        }
        // Whole decades, at least one.
        let (mut a, mut b) = (lo.log10().floor(), hi.log10().ceil());
        if b <= a {
            b = a + 1.0;
        }
        if m == Metric::Monotone {
            a = 0.0;
        }
        Range {
            lo: 10f64.powf(a),
            hi: 10f64.powf(b),
            log: true,
        }
    }

    /// Where `v` lies on the scale, in [0, 1].
    pub fn fraction(&self, v: f64) -> f64 {
        let f = if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        };
        f.clamp(0.0, 1.0)
    }

    /// The value at `f` ∈ [0, 1] of the scale.
    pub fn value(&self, f: f64) -> f64 {
        if self.log {
            10f64.powf(self.lo.log10() + f * (self.hi.log10() - self.lo.log10()))
        } else {
            self.lo + f * (self.hi - self.lo)
        }
    }

    /// The labelled values of the colour bar: each decade (log), else ~5 whole numbers.
    pub fn ticks(&self) -> Vec<f64> {
        if self.log {
            let (a, b) = (
                self.lo.log10().round() as i32,
                self.hi.log10().round() as i32,
            );
            (a..=b).map(|e| 10f64.powi(e)).collect()
        } else {
            let step = ((self.hi - self.lo) / 4.0).ceil().max(1.0);
            let mut v = Vec::new();
            let mut t = self.lo;
            while t <= self.hi + 1e-9 {
                v.push(t);
                t += step;
            }
            v
        }
    }
}

/// The colour of a cell: failed, nothing to show, or its metric on the scale.
pub fn cell_colour(metric: Metric, range: &Range, cell: Option<&Cell>) -> [f32; 3] {
    let Some(c) = cell else {
        return PENDING;
    };
    if c.error.is_some() {
        return FAILED;
    }
    match metric.value(c) {
        Some(v) if v.is_finite() => scale(range.fraction(v)),
        _ => NONE,
    }
}

/// Whether cell (ix, iy) reached the threshold (for the contour).
pub fn reached(o: &SweepOutcome, ix: usize, iy: usize) -> Option<bool> {
    o.cell(ix, iy)
        .map(|c| c.error.is_none() && c.trials_to.is_some())
}

/// The edges between cells that reached the threshold and cells that did not, in grid
/// units (cell (ix, iy) spans [ix, ix + 1] × [iy, iy + 1]): the threshold contour.
pub fn contour(o: &SweepOutcome) -> Vec<[[f64; 2]; 2]> {
    let (nx, ny) = (o.params.x.count, o.params.y.count);
    let mut edges = Vec::new();
    for iy in 0..ny {
        for ix in 0..nx {
            let Some(here) = reached(o, ix, iy) else {
                continue;
            };
            if ix + 1 < nx
                && let Some(right) = reached(o, ix + 1, iy)
                && right != here
            {
                let x = (ix + 1) as f64;
                edges.push([[x, iy as f64], [x, (iy + 1) as f64]]);
            }
            if iy + 1 < ny
                && let Some(up) = reached(o, ix, iy + 1)
                && up != here
            {
                let y = (iy + 1) as f64;
                edges.push([[ix as f64, y], [(ix + 1) as f64, y]]);
            }
        }
    }
    edges
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_runs_from_dark_to_light_and_ranges_are_whole_decades() {
        let (low, top) = (scale(0.0), scale(1.0));
        assert!(
            low.iter().sum::<f32>() < top.iter().sum::<f32>(),
            "dark to light"
        );
        assert_eq!(scale(f64::NAN), low);
        assert_eq!(scale(-1.0), low);
        let r = Range {
            lo: 1e-5,
            hi: 1e-2,
            log: true,
        };
        assert!((r.fraction(1e-4) - 1.0 / 3.0).abs() < 1e-12);
        assert!((r.value(r.fraction(3e-4)) - 3e-4).abs() < 1e-15);
        assert_eq!(r.ticks().len(), 4);
    }
}
