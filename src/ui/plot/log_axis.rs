//! The axes of the plots on a log10 scale (decades, and 2 and 5 within them when few
//! show) and of whole trial numbers, with the labels of their marks: an error in mm on a
//! log axis reads "0.1 mm", "20 µm".

use egui_plot::{GridInput, GridMark};

/// Marks of a log10 axis: decades, and 2…9 within them when few decades show.
pub fn log_marks(input: GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo || hi - lo > 60.0 {
        return Vec::new();
    }
    let mut marks = Vec::new();
    let minor = hi - lo < 4.0;
    for e in (lo.floor() as i32)..=(hi.ceil() as i32) {
        let e = f64::from(e);
        marks.push(GridMark {
            value: e,
            step_size: 1.0,
        });
        if minor {
            for m in 2..=9 {
                // 2 and 5 are labelled: their spacing is about 0.35 decades.
                let step_size = if m == 2 || m == 5 { 0.35 } else { 0.1 };
                marks.push(GridMark {
                    value: e + f64::from(m).log10(),
                    step_size,
                });
            }
        }
    }
    marks.retain(|m| m.value >= lo && m.value <= hi);
    marks
}

/// Marks of the trial axis: whole trial numbers only, in steps of 1, 2, 5 × 10^n.
pub fn trial_marks(input: GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return Vec::new();
    }
    let nice = |x: f64| {
        let e = 10f64.powf(x.max(1.0).log10().floor());
        [1.0, 2.0, 5.0, 10.0]
            .into_iter()
            .map(|m| m * e)
            .find(|s| *s >= x)
            .unwrap_or(10.0 * e)
    };
    let major = nice((hi - lo) / 6.0);
    let minor = nice(major / 5.0).min(major);
    let mut marks = Vec::new();
    for (step, size) in [(minor, minor), (major, major)] {
        let mut v = (lo / step).ceil() * step;
        while v <= hi {
            if size == major || (v / major).fract().abs() > 1e-9 {
                marks.push(GridMark {
                    value: v,
                    step_size: size,
                });
            }
            v += step;
        }
    }
    marks
}

/// A length in mm written for an axis label (values are powers of ten or 2…9 × them).
pub fn mm_label(log10_mm: f64) -> String {
    let v = 10f64.powf(log10_mm);
    if v >= 1e-3 {
        format!("{} mm", fmt_sig(v))
    } else {
        format!("{} µm", fmt_sig(v * 1e3))
    }
}

/// One significant digit for v < 1 (0.2, 0.05), whole numbers above.
fn fmt_sig(v: f64) -> String {
    if v >= 1.0 {
        format!("{v:.0}")
    } else {
        let digits = (-v.log10() - 1e-9).ceil().max(0.0) as usize;
        format!("{v:.digits$}")
    }
}

/// Whether a log10 mark is a decade, or 2 or 5 times one (the labelled marks).
pub fn labelled_log_mark(mark: &GridMark) -> bool {
    let frac = mark.value - mark.value.floor();
    let near = |x: f64| (frac - x).abs() < 1e-3;
    mark.step_size >= 1.0 || near(0.0) || near(2f64.log10()) || near(5f64.log10())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_axis_labels() {
        assert_eq!(mm_label(1.0), "10 mm");
        assert_eq!(mm_label(0.0), "1 mm");
        assert_eq!(mm_label(-1.0), "0.1 mm");
        assert_eq!(mm_label(-2.0), "0.01 mm");
        assert_eq!(mm_label(-4.0), "0.1 µm");
        assert_eq!(mm_label(2f64.log10()), "2 mm");
        let marks = log_marks(GridInput {
            bounds: (-1.5, 1.2),
            base_step_size: 0.01,
        });
        assert!(marks.iter().any(|m| m.value == 0.0 && m.step_size == 1.0));
        assert!(marks.iter().all(|m| (-1.5..=1.2).contains(&m.value)));
    }
}
