//! The marks of the plots' axes and the labels on them: a linear axis in steps of 1, 2 or
//! 5 × 10^n ([`linear_marks`], also of whole numbers for counts), a log10 axis in decades
//! and, as space allows, 2 and 5, … 9 times them, or every few decades when they crowd
//! ([`log_marks`]); an error in mm on a log axis reads "0.1 mm", "20 µm".
//!
//! egui_plot draws a mark's label when its `step_size` is more than the axis's label
//! spacing apart on screen (fading in over the range `labels`, in pixels), and the
//! spacers here know the screen: [`GridInput::base_step_size`] is [`GRID_MIN_PX`] pixels
//! in data units. So each spacer gives the marks that should carry a label the step of
//! their spacing (the end of `labels` apart, or down to its start when that is what
//! puts two labels on the axis), and the others a step too small for a label (grid
//! lines only).

use std::ops::RangeInclusive;

use egui_plot::{GridInput, GridMark};

/// The fewest pixels between two grid lines the plots draw (egui_plot's default, set by
/// [`super::Chart`]).
pub const GRID_MIN_PX: f32 = 8.0;

/// Pixels per data unit of the axis `input` is of (infinite for an empty axis).
fn px_per_unit(input: &GridInput) -> f64 {
    if input.base_step_size > 0.0 {
        f64::from(GRID_MIN_PX) / input.base_step_size
    } else {
        f64::INFINITY
    }
}

/// The step of marks that only draw a grid line: 1.5 × the closest grid lines, too
/// close for a label.
fn grid_only(input: &GridInput) -> f64 {
    1.5 * input.base_step_size
}

/// The smallest step of 1, 2 or 5 × 10^n (at least 1, when `whole`) that is at
/// least `px` pixels on screen.
fn nice_step(px_per_unit: f64, px: f64, whole: bool) -> f64 {
    let want = (px / px_per_unit).max(if whole { 1.0 } else { 0.0 });
    if !(want.is_finite() && want > 0.0) {
        return 1.0;
    }
    let e = 10f64.powf(want.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * e)
        .find(|s| *s >= want * (1.0 - 1e-9))
        .unwrap_or(10.0 * e)
}

/// Multiples of `step` within `lo..=hi`.
fn multiples(step: f64, lo: f64, hi: f64) -> f64 {
    ((hi / step).floor() - (lo / step).ceil() + 1.0).max(0.0)
}

/// Marks of a linear axis: labelled every 1, 2 or 5 × 10^n, `labels.end()` pixels apart
/// (or down to `labels.start()` for a second label), with grid lines between (a fifth or
/// a quarter of the step). `whole`: a count, whose marks are whole numbers.
pub fn linear_marks(
    labels: RangeInclusive<f32>,
    whole: bool,
) -> impl Fn(GridInput) -> Vec<GridMark> {
    move |input| {
        let (lo, hi) = input.bounds;
        if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
            return Vec::new();
        }
        let px = px_per_unit(&input);
        let mut major = nice_step(px, f64::from(*labels.end()), whole);
        let closer = nice_step(px, f64::from(*labels.start()) + 1.0, whole);
        if multiples(major, lo, hi) < 2.0 && multiples(closer, lo, hi) > multiples(major, lo, hi) {
            major = closer;
        }
        let lead = major / 10f64.powf(major.log10().floor());
        let minor = major / if (lead - 2.0).abs() < 1e-6 { 4.0 } else { 5.0 };
        let minor = if whole { minor.max(1.0) } else { minor };
        let first = (lo / minor).ceil() as i64;
        let last = (hi / minor).floor() as i64;
        if last - first > 10_000 {
            return Vec::new();
        }
        (first..=last)
            .map(|i| {
                let value = i as f64 * minor;
                let on_major = ((value / major).round() * major - value).abs() < 1e-9 * major;
                GridMark {
                    // Exactly the major step's multiple (no -0.0, no 0.30000000000000004).
                    value: if on_major {
                        (value / major).round() * major
                    } else {
                        value
                    },
                    step_size: if on_major { major } else { grid_only(&input) },
                }
            })
            .collect()
    }
}

/// The multipliers within a decade that may carry a label, from the sparsest set to the
/// densest, and the smallest gap between two of them [decades].
fn label_sets() -> [(Vec<f64>, f64); 6] {
    let steps = |d: f64| -> Vec<f64> {
        let n = (9.0 / d).round() as usize;
        (0..n).map(|i| 1.0 + i as f64 * d).collect()
    };
    let gap = |d: f64| (10.0 / (10.0 - d)).log10();
    [
        (vec![1.0], 1.0),
        (vec![1.0, 2.0, 5.0], 2f64.log10()),
        (vec![1.0, 2.0, 3.0, 5.0], 1.5f64.log10()),
        (steps(1.0), gap(1.0)),
        (steps(0.5), gap(0.5)),
        (steps(0.2), gap(0.2)),
    ]
}

/// How many marks of the multipliers `set` lie within `lo..=hi` [log10].
fn labels_within(set: &[f64], lo: f64, hi: f64) -> usize {
    ((lo.floor() as i32)..=(hi.ceil() as i32))
        .flat_map(|e| set.iter().map(move |m| f64::from(e) + m.log10()))
        .filter(|v| (lo..=hi).contains(v))
        .count()
}

/// Marks of a log10 axis, labelled `labels.end()` pixels apart (or down to
/// `labels.start()` for a second label): the decades, and within them 2 and 5, then 3,
/// then every whole multiple, then halves and fifths as the axis is stretched; grid lines
/// at every whole multiple when few decades show. When decades are closer than that (a
/// comparison spanning 1 m to 1 pm), every 2nd, 3rd, 5th, 10th … decade is labelled.
pub fn log_marks(labels: RangeInclusive<f32>) -> impl Fn(GridInput) -> Vec<GridMark> {
    move |input| {
        let (lo, hi) = input.bounds;
        if !(lo.is_finite() && hi.is_finite()) || hi <= lo || hi - lo > 60.0 {
            return Vec::new();
        }
        let px = px_per_unit(&input);
        let (least, full) = (f64::from(*labels.start()), f64::from(*labels.end()));
        let every = [1, 2, 3, 5, 10, 20]
            .into_iter()
            .find(|n| f64::from(*n) * px >= full)
            .unwrap_or(30);
        let sets = label_sets();
        let mut chosen = sets
            .iter()
            .rposition(|(_, gap)| gap * px >= full)
            .unwrap_or(0);
        // Too few labels in full: a denser set whose labels are still drawn.
        if labels_within(&sets[chosen].0, lo, hi) < 2
            && let Some(denser) = (chosen + 1..sets.len())
                .find(|&i| sets[i].1 * px > least + 1.0 && labels_within(&sets[i].0, lo, hi) >= 2)
        {
            chosen = denser;
        }
        let (labelled, gap) = &sets[chosen];
        let grid: &[f64] = if hi - lo < 4.0 { &sets[3].0 } else { &[1.0] };
        // The marks inside a decade, the same in every decade.
        let is_labelled = |m: f64| labelled.iter().any(|l| (l - m).abs() < 1e-9);
        let mut ms: Vec<f64> = labelled
            .iter()
            .chain(grid)
            .copied()
            .filter(|m| *m > 1.0)
            .collect();
        ms.sort_by(f64::total_cmp);
        ms.dedup();
        let mut marks = Vec::new();
        for e in (lo.floor() as i32)..=(hi.ceil() as i32) {
            let decade = f64::from(e);
            marks.push(GridMark {
                value: decade,
                step_size: match every {
                    1 => *gap,
                    n if e % n == 0 => f64::from(n),
                    _ => 1.0,
                },
            });
            if every > 1 {
                continue;
            }
            for &m in &ms {
                marks.push(GridMark {
                    value: decade + m.log10(),
                    step_size: if is_labelled(m) {
                        *gap
                    } else {
                        grid_only(&input)
                    },
                });
            }
        }
        marks.retain(|m| m.value >= lo && m.value <= hi);
        marks
    }
}

/// A number with as many decimals as it has (at most 6): 0.5, 1.5, 20, 0.05.
pub fn short_number(v: f64) -> String {
    (0..=6)
        .map(|d| format!("{v:.d$}"))
        .find(|s| {
            s.parse::<f64>()
                .is_ok_and(|p| (p - v).abs() <= 1e-9 * v.abs().max(1e-12))
        })
        .unwrap_or_else(|| format!("{v:.6}"))
}

/// The label of a mark of a linear axis: its value to the decimals of its step, without
/// trailing zeros ("0.5", "1", "1.5"; a grid-only mark gets one too, egui_plot does not
/// draw it).
pub fn linear_label(mark: GridMark) -> String {
    let decimals = (-(mark.step_size.log10() + 1e-9).floor()).max(0.0) as usize;
    let s = format!("{:.*}", decimals.min(9), mark.value);
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    // No "-0".
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// A length in mm written for a log axis label (`log10_mm` of a mark of
/// [`log_marks`]), in mm, µm, nm or pm.
pub fn mm_label(log10_mm: f64) -> String {
    let v = round_sig(10f64.powf(log10_mm));
    let (scale, unit) = [(1.0, "mm"), (1e-3, "µm"), (1e-6, "nm")]
        .into_iter()
        .find(|(s, _)| v >= s * 1e-3 * (1.0 - 1e-9))
        .unwrap_or((1e-9, "pm"));
    format!("{} {unit}", short_number(round_sig(v / scale)))
}

/// A number of a log axis (`log10` of a mark of [`log_marks`]): "0.05", "20", "1e-6".
pub fn number_label(log10: f64) -> String {
    // Marks have at most two significant digits: the notes' short form writes them whole.
    crate::ui::fmt_num(round_sig(10f64.powf(log10)))
}

/// `v` to 6 significant digits (10^0.30103 is 1.99999…).
fn round_sig(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let scale = 10f64.powf(5.0 - v.abs().log10().floor());
    (v * scale).round() / scale
}

/// A whole number of a log count axis (`log10` of a mark of [`log_marks`]; "" between
/// whole numbers).
pub fn log_count_label(log10: f64) -> String {
    count_label(round_sig(10f64.powf(log10)))
}

/// A whole number of a count axis ("" for a mark below 0 or between whole numbers).
pub fn count_label(v: f64) -> String {
    if v >= -1e-9 && (v - v.round()).abs() < 1e-6 {
        format!("{:.0}", v.round())
    } else {
        String::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The labels egui_plot draws of the marks `spacer` gives for `bounds` at `px` pixels
    /// per unit: of the marks more than `least` pixels apart, written by `label`.
    fn drawn(
        spacer: impl Fn(GridInput) -> Vec<GridMark>,
        bounds: (f64, f64),
        px: f64,
        least: f64,
        label: impl Fn(GridMark) -> String,
    ) -> Vec<String> {
        let input = GridInput {
            bounds,
            base_step_size: f64::from(GRID_MIN_PX) / px,
        };
        spacer(input)
            .into_iter()
            .filter(|m| m.step_size * px > least)
            .map(label)
            .collect()
    }

    #[test]
    fn labels_of_log_axes() {
        assert_eq!(mm_label(1.0), "10 mm");
        assert_eq!(mm_label(0.0), "1 mm");
        assert_eq!(mm_label(-1.0), "0.1 mm");
        assert_eq!(mm_label(-2.0), "0.01 mm");
        assert_eq!(mm_label(-4.0), "0.1 µm");
        assert_eq!(mm_label(2f64.log10()), "2 mm");
        assert_eq!(mm_label(1.5f64.log10() - 3.0), "0.0015 mm");
        assert_eq!(mm_label(1.5f64.log10() - 4.0), "0.15 µm");
        assert_eq!(mm_label(-7.0), "0.1 nm");
        assert_eq!(mm_label(-9.0), "0.001 nm");
        assert_eq!(mm_label(-10.0), "0.1 pm");
        assert_eq!(number_label(-2.0), "0.01");
        assert_eq!(number_label(5f64.log10() + 1.0), "50");
        assert_eq!(number_label(-6.0), "1e-6");
        assert_eq!(number_label(2f64.log10() - 6.0), "2e-6");
        assert_eq!(count_label(3.0), "3");
        assert_eq!(count_label(2.5), "");
        assert_eq!(count_label(-1.0), "");
        assert_eq!(log_count_label(2f64.log10()), "2");
        assert_eq!(log_count_label(1.5f64.log10()), "");
    }

    #[test]
    fn crowded_decades_are_labelled_every_few() {
        // Eleven decades on 150 px (the comparison with computed torque's 1 pm): 13.6 px
        // a decade, so every 3rd decade carries a label, 41 px apart.
        let px = 150.0 / 11.0;
        let all = drawn(log_marks(20.0..=30.0), (-9.5, 1.5), px, 0.0, |m| {
            mm_label(m.value)
        });
        // Every decade still has its grid line.
        assert_eq!(all.len(), 11);
        let labelled = drawn(log_marks(20.0..=30.0), (-9.5, 1.5), px, 20.0, |m| {
            mm_label(m.value)
        });
        assert_eq!(labelled, ["0.001 nm", "0.001 µm", "0.001 mm", "1 mm"]);
    }

    #[test]
    fn a_short_log_axis_labels_more_multiples() {
        // The labels of a y axis from `lo` to `hi` [mm] on `height` px.
        let y = |lo: f64, hi: f64, height: f64, label: fn(f64) -> String| {
            let (lo, hi) = (lo.log10(), hi.log10());
            let px = height / (hi - lo);
            drawn(log_marks(20.0..=30.0), (lo, hi), px, 20.0, |m| {
                label(m.value)
            })
        };
        // 12 … 45 mm (0.57 decades) on 140 px: 1, 2, 3 and 5 times a decade are 43 px
        // apart at least: 20 and 30 carry labels.
        assert_eq!(y(12.0, 45.0, 140.0, number_label), ["20", "30"]);
        // A few decades on a tall axis (120 px a decade): 1, 2 and 5.
        let want = [
            "0.1 mm", "0.2 mm", "0.5 mm", "1 mm", "2 mm", "5 mm", "10 mm",
        ];
        assert_eq!(y(10f64.powf(-1.2), 10f64.powf(1.1), 276.0, mm_label), want);
        // 1.2 … 70 mm on 170 px (96 px a decade): the decades alone would label 10 mm
        // only; 2 and 5 times them are 29 px apart, still drawn.
        let want = ["2 mm", "5 mm", "10 mm", "20 mm", "50 mm"];
        assert_eq!(y(1.2, 70.0, 170.0, mm_label), want);
    }

    #[test]
    fn linear_axes_are_labelled_in_steps_of_one_two_or_five() {
        let x = || linear_marks(30.0..=45.0, false);
        // 0 … 2.2 s on 125 px, labels 45 px apart at least: every 1 s (57 px).
        let got = drawn(x(), (0.0, 2.2), 125.0 / 2.2, 30.0, linear_label);
        assert_eq!(got, ["0", "1", "2"]);
        // 60 … 130 deg on 130 px, 30 px apart: every 20 deg.
        let y = linear_marks(20.0..=30.0, false);
        let got = drawn(y, (60.0, 130.0), 130.0 / 70.0, 20.0, linear_label);
        assert_eq!(got, ["60", "80", "100", "120"]);
        // Halves are written with their decimal; no "-0".
        let got = drawn(x(), (-0.6, 1.1), 100.0, 30.0, linear_label);
        assert_eq!(got, ["-0.5", "0", "0.5", "1"]);
        // A count: whole numbers only, also when the axis is stretched.
        let count = linear_marks(30.0..=45.0, true);
        let got = drawn(count, (0.5, 3.5), 200.0, 0.0, |m| count_label(m.value));
        assert_eq!(got, ["1", "2", "3"]);
    }
}
