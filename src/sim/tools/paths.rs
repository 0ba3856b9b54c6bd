//! Path tools shared by the experiments: length, straightness, resampling by arclength,
//! thinning, the comparison of two endpoint paths, peak counting of sampled profiles.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// The indices of every `step`-th of `len` samples, 0, step, 2 step, …, and the last one,
/// `len − 1`, whether or not it is on that grid (a path thinned keeps its end).
pub fn every_nth(len: usize, step: usize) -> impl Iterator<Item = usize> {
    let step = step.max(1);
    let last = len.checked_sub(1).filter(|l| !l.is_multiple_of(step));
    (0..len).step_by(step).chain(last)
}

/// RMS over the samples of the distance between two series of points (paths, postures,
/// signals), sample by sample.
pub fn rms_distance<const M: usize>(a: &[[f64; M]], b: &[[f64; M]]) -> f64 {
    let (sum, n) = a.iter().zip(b).fold((0.0, 0usize), |(s, n), (p, q)| {
        let d2: f64 = p.iter().zip(q).map(|(x, y)| (x - y) * (x - y)).sum();
        (s + d2, n + 1)
    });
    if n == 0 { 0.0 } else { (sum / n as f64).sqrt() }
}

/// Length of a polyline [m].
pub fn path_length(path: &[[f64; 2]]) -> f64 {
    path.windows(2)
        .map(|w| (Vector2::from(w[1]) - Vector2::from(w[0])).norm())
        .sum()
}

/// Distance of point p from the segment a–b.
pub fn distance_to_segment(p: Vector2<f64>, a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    let ab = b - a;
    let l2 = ab.norm_squared();
    let s = if l2 > 0.0 {
        ((p - a).dot(&ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * s)).norm()
}

/// Straightness of a path from a to b: the largest distance of a path point from the
/// segment a–b, divided by ‖b − a‖ (0 for a straight path) [–].
pub fn straightness(path: &[[f64; 2]], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (a, b) = (Vector2::from(a), Vector2::from(b));
    let len = (b - a).norm();
    let dev = path
        .iter()
        .map(|p| distance_to_segment(Vector2::from(*p), a, b))
        .fold(0.0, f64::max);
    if len > 0.0 { dev / len } else { f64::INFINITY }
}

/// `m` ≥ 2 points equally spaced by arclength along a polyline (its first and last
/// points included). A path of zero length gives `m` copies of its first point.
pub fn resample_by_arclength(path: &[[f64; 2]], m: usize) -> Vec<[f64; 2]> {
    let m = m.max(2);
    if path.is_empty() {
        return Vec::new();
    }
    let mut cum = Vec::with_capacity(path.len());
    cum.push(0.0);
    for w in path.windows(2) {
        let d = (Vector2::from(w[1]) - Vector2::from(w[0])).norm();
        cum.push(cum.last().copied().unwrap_or(0.0) + d);
    }
    let total = cum.last().copied().unwrap_or(0.0);
    if total.is_nan() || total <= 0.0 {
        return vec![path[0]; m];
    }
    let mut out = Vec::with_capacity(m);
    let mut seg = 0;
    for k in 0..m {
        let s = total * k as f64 / (m - 1) as f64;
        while seg + 2 < cum.len() && cum[seg + 1] < s {
            seg += 1;
        }
        let (s0, s1) = (cum[seg], cum[seg + 1]);
        let f = if s1 > s0 {
            ((s - s0) / (s1 - s0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let p = Vector2::from(path[seg]) * (1.0 - f) + Vector2::from(path[seg + 1]) * f;
        out.push(p.into());
    }
    out
}

/// Indices of the peaks of a sampled profile: local maxima (a plateau counts once, at
/// its first sample) whose prominence is at least `min_prominence`. The prominence of a
/// maximum is its height above the higher of the two lowest points between it and the
/// nearest higher sample on either side (or the end of the profile; of two equal
/// maxima the first counts as the higher, so twin peaks count once). An end sample
/// higher than its neighbour is a peak too, measured on its one side: a profile that
/// starts at its maximum and falls has a peak at t = 0.
pub fn peak_indices(v: &[f64], min_prominence: f64) -> Vec<usize> {
    let n = v.len();
    let mut out = Vec::new();
    let mut i = 0;
    while i < n {
        // The plateau [i, j).
        let mut j = i + 1;
        while j < n && v[j] == v[i] {
            j += 1;
        }
        let left_lower = i == 0 || v[i - 1] < v[i];
        let right_lower = j == n || v[j] < v[i];
        if left_lower && right_lower && n > 1 {
            let mut left_min = f64::INFINITY;
            let mut k = i;
            while k > 0 && v[k - 1] < v[i] {
                k -= 1;
                left_min = left_min.min(v[k]);
            }
            let left_open = k > 0 || i > 0;
            let mut right_min = f64::INFINITY;
            let mut k = j;
            while k < n && v[k] <= v[i] {
                right_min = right_min.min(v[k]);
                k += 1;
            }
            let right_open = j < n;
            let base = match (left_open, right_open) {
                (true, true) => left_min.max(right_min),
                (true, false) => left_min,
                (false, true) => right_min,
                (false, false) => v[i],
            };
            if v[i] - base >= min_prominence {
                out.push(i);
            }
        }
        i = j;
    }
    out
}

/// The number of peaks of [`peak_indices`].
pub fn count_peaks(v: &[f64], min_prominence: f64) -> usize {
    peak_indices(v, min_prominence).len()
}

/// How close two endpoint paths are: both resampled to `points` points equally spaced by
/// arclength, the mean and the largest distance between corresponding points [m].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PathComparison {
    pub mean_distance: f64,
    pub max_distance: f64,
    /// Straightness of each path, see [`straightness`] [–].
    pub straightness_a: f64,
    pub straightness_b: f64,
}

/// Compares two endpoint paths (see [`PathComparison`]); each path's straightness is
/// measured against the segment between its own ends. Empty paths give NaNs.
pub fn compare_paths(a: &[[f64; 2]], b: &[[f64; 2]], points: usize) -> PathComparison {
    if a.is_empty() || b.is_empty() {
        return PathComparison {
            mean_distance: f64::NAN,
            max_distance: f64::NAN,
            straightness_a: f64::NAN,
            straightness_b: f64::NAN,
        };
    }
    let ra = resample_by_arclength(a, points);
    let rb = resample_by_arclength(b, points);
    let d: Vec<f64> = ra
        .iter()
        .zip(&rb)
        .map(|(p, q)| (Vector2::from(*p) - Vector2::from(*q)).norm())
        .collect();
    let end = |p: &[[f64; 2]]| (p[0], p[p.len() - 1]);
    let (a0, a1) = end(a);
    let (b0, b1) = end(b);
    PathComparison {
        mean_distance: d.iter().sum::<f64>() / d.len().max(1) as f64,
        max_distance: d.iter().cloned().fold(0.0, f64::max),
        straightness_a: straightness(a, a0, a1),
        straightness_b: straightness(b, b0, b1),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_nth_keeps_the_first_and_the_last_sample_once() {
        let all = |len, step| every_nth(len, step).collect::<Vec<_>>();
        assert_eq!(all(10, 4), [0, 4, 8, 9]);
        assert_eq!(all(9, 4), [0, 4, 8]);
        assert_eq!(all(3, 1), [0, 1, 2]);
        assert_eq!(all(3, 0), [0, 1, 2]);
        assert_eq!(all(1, 5), [0]);
        assert!(all(0, 5).is_empty());
    }

    #[test]
    fn peaks_of_simple_profiles() {
        assert_eq!(count_peaks(&[0.0, 1.0, 2.0, 1.0, 0.0], 0.1), 1);
        assert_eq!(count_peaks(&[3.0, 1.0, 0.0, 2.0, 0.0], 0.1), 2);
        // A shoulder of prominence 0.05 is not a peak at 0.1.
        assert_eq!(count_peaks(&[0.0, 1.0, 0.95, 1.0, 0.0], 0.1), 1);
        assert_eq!(count_peaks(&[0.0, 1.0, 1.0, 1.0, 0.0], 0.1), 1);
        assert_eq!(count_peaks(&[1.0, 1.0, 1.0], 0.1), 0);
        assert_eq!(peak_indices(&[0.0, 2.0, 0.0, 1.0, 0.5], 0.4), vec![1, 3]);
    }

    #[test]
    fn resampling_keeps_ends_and_spacing() {
        let path = [[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]];
        let r = resample_by_arclength(&path, 4);
        assert_eq!(r.len(), 4);
        assert_eq!(r[0], [0.0, 0.0]);
        assert!((Vector2::from(r[1]) - Vector2::new(1.0, 0.0)).norm() < 1e-12);
        assert!((Vector2::from(r[2]) - Vector2::new(1.0, 1.0)).norm() < 1e-12);
        assert!((Vector2::from(r[3]) - Vector2::new(1.0, 2.0)).norm() < 1e-12);
        assert!((path_length(&path) - 3.0).abs() < 1e-15);
        assert!(
            (straightness(&path, [0.0, 0.0], [1.0, 2.0]) - 2.0 / 5f64.sqrt() / 5f64.sqrt()).abs()
                < 1e-12
        );
    }
}
