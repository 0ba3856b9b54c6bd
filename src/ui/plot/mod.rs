//! What every mode's plots share (egui_plot): each plot a [`Chart`] (axes with units and
//! ticks, the legend a caption above the data, recorded for the tests), plots side by
//! side below the canvas, the colours of reference curves and joints, the signal series
//! simplified to the pixels they cover ([`series`]) and the marks and labels of linear,
//! count and log10 axes ([`ticks`]).

pub mod chart;
pub mod ticks;

pub use chart::{CaptionItem, Chart};

use egui::{Color32, Vec2};
use egui_plot::PlotPoints;

use crate::sim::tools::paths::every_nth;

/// The colour of reference curves.
pub const INK: Color32 = Color32::from_rgb(0x20, 0x20, 0x24);

/// The colours of the joints (q1 … q4).
pub const JOINT: [Color32; 4] = [
    Color32::from_rgb(0x1f, 0x6f, 0xb4),
    Color32::from_rgb(0xd0, 0x5a, 0x16),
    Color32::from_rgb(0x2a, 0x9d, 0x4a),
    Color32::from_rgb(0x8e, 0x44, 0xad),
];

/// Most samples of a signal [`series`] looks at (longer ones are subsampled evenly first).
const MAX_POINTS: usize = 20_000;

/// The least width of a plot side by side with others [points]: narrower, the plots
/// are stacked.
pub const MIN_PLOT_WIDTH: f32 = 260.0;
/// The height of a stacked plot [points], its axes and caption included.
pub const STACKED_PLOT_HEIGHT: f32 = 230.0;

/// Lays out `n` plots side by side, each drawn by `draw(ui, i)`; in the narrow layout
/// (whose plots scroll) as many to a row as are [`MIN_PLOT_WIDTH`] wide, the rows one
/// below the other, each [`STACKED_PLOT_HEIGHT`] high.
pub fn side_by_side(ui: &mut egui::Ui, n: usize, mut draw: impl FnMut(&mut egui::Ui, usize)) {
    let gap = ui.spacing().item_spacing.x;
    let width = ui.available_width();
    let per_row = (((width + gap) / (MIN_PLOT_WIDTH + gap)).floor() as usize).clamp(1, n.max(1));
    if per_row >= n || !crate::ui::layout::is_narrow(ui.ctx()) {
        let w = ((width - gap * (n as f32 - 1.0)) / n as f32).max(80.0);
        let h = ui.available_height();
        ui.horizontal_top(|ui| {
            for i in 0..n {
                ui.allocate_ui_with_layout(
                    Vec2::new(w, h),
                    egui::Layout::top_down(egui::Align::Min),
                    |ui| draw(ui, i),
                );
            }
        });
        return;
    }
    let w = (width - gap * (per_row as f32 - 1.0)) / per_row as f32;
    for row in (0..n).collect::<Vec<_>>().chunks(per_row) {
        ui.horizontal_top(|ui| {
            for &i in row {
                ui.allocate_ui_with_layout(
                    Vec2::new(w, STACKED_PLOT_HEIGHT),
                    egui::Layout::top_down(egui::Align::Min),
                    |ui| {
                        ui.set_min_height(STACKED_PLOT_HEIGHT);
                        draw(ui, i);
                    },
                );
            }
        });
    }
}

/// The name of the curve under the pointer (empty away from the data) and the point.
pub fn hovered(pos: &egui_plot::HoverPosition<'_>) -> (String, egui_plot::PlotPoint) {
    match pos {
        egui_plot::HoverPosition::NearDataPoint {
            plot_name,
            position,
            ..
        } => (plot_name.to_string(), *position),
        egui_plot::HoverPosition::Elsewhere { position } => (String::new(), *position),
    }
}

/// The (t, y) points of a signal as plot `p` draws them: the polyline simplified
/// (`simplify-polyline`: a radial-distance pass, then Douglas–Peucker, each to
/// [`SIMPLIFY_PX`]) so that every sample stays within 2 × [`SIMPLIFY_PX`] of the drawn
/// line at the plot's scale; a smooth 2 001-sample signal becomes a few dozen segments. The
/// scale is the finer of the plot's last bounds (zoomed in: more points) and the signal's
/// own extent (the bounds not fitted yet). Non-finite samples stay gaps.
pub fn series(
    p: &egui_plot::PlotUi<'_>,
    t: &[f64],
    n: usize,
    y: impl Fn(usize) -> f64,
) -> PlotPoints<'static> {
    let len = n.min(t.len());
    let step = len.div_ceil(MAX_POINTS).max(1);
    let samples: Vec<[f64; 2]> = every_nth(len, step).map(|i| [t[i], y(i)]).collect();
    let transform = p.transform();
    let (frame, bounds) = (transform.frame(), transform.bounds());
    let px = [f64::from(frame.width()), f64::from(frame.height())];
    let shown = [bounds.width(), bounds.height()];
    let sc = std::array::from_fn(|a| per_pixel(&samples, a, shown[a], px[a]));
    simplified(&samples, sc).into()
}

/// The tolerance [px] of each pass of [`series`]' simplification.
const SIMPLIFY_PX: f64 = 0.2;

/// Data units per pixel along axis `a`: the finer of the shown range and the signal's
/// own over `px` pixels (1 where neither is a positive number).
fn per_pixel(samples: &[[f64; 2]], a: usize, shown: f64, px: f64) -> f64 {
    let (lo, hi) = samples
        .iter()
        .map(|s| s[a])
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    let own = hi - lo;
    let range = match (own > 0.0, shown > 0.0 && shown.is_finite()) {
        (true, true) => own.min(shown),
        (true, false) => own,
        (false, true) => shown,
        (false, false) => return 1.0,
    };
    let scale = range / px.max(1.0);
    if scale > 0.0 && scale.is_finite() {
        scale
    } else {
        1.0
    }
}

/// `samples` simplified to within [`SIMPLIFY_PX`] at `scale` data units per pixel, each
/// run of finite samples on its own, the runs joined by a gap.
fn simplified(samples: &[[f64; 2]], scale: [f64; 2]) -> Vec<[f64; 2]> {
    use simplify_polyline::{Point, simplify};
    let mut out = Vec::new();
    for run in samples.split(|s| !(s[0].is_finite() && s[1].is_finite())) {
        if run.is_empty() {
            continue;
        }
        if !out.is_empty() {
            out.push([run[0][0], f64::NAN]);
        }
        let px: Vec<Point<2, f64>> = run
            .iter()
            .map(|s| Point {
                vec: [s[0] / scale[0], s[1] / scale[1]],
            })
            .collect();
        out.extend(
            simplify(&px, SIMPLIFY_PX, false)
                .iter()
                .map(|q| [q.vec[0] * scale[0], q.vec[1] * scale[1]]),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance from p to the segment ab.
    fn to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l2 = dx * dx + dy * dy;
        let u = if l2 > 0.0 {
            (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p[0] - a[0] - u * dx).hypot(p[1] - a[1] - u * dy)
    }

    #[test]
    fn a_simplified_signal_stays_within_a_fraction_of_a_pixel_of_every_sample() {
        // v(t) like Fig. 6 at 1 ms on a 250 × 200 px plot: a few dozen points remain,
        // and every sample is within 2 × SIMPLIFY_PX (measured in pixels) of the drawn
        // line (each of the two passes may move it by SIMPLIFY_PX).
        let samples: Vec<[f64; 2]> = (0..=2000)
            .map(|i| {
                let t = i as f64 * 1e-3;
                [t, 2.0 * (7.0 * t).sin() * (-(t - 1.0).powi(2)).exp()]
            })
            .collect();
        let scale = [
            per_pixel(&samples, 0, 2.2, 250.0),
            per_pixel(&samples, 1, 4.5, 200.0),
        ];
        let out = simplified(&samples, scale);
        assert!(out.len() < 120, "{} points kept", out.len());
        assert_eq!(out.first(), samples.first());
        let px = |p: [f64; 2]| [p[0] / scale[0], p[1] / scale[1]];
        for s in &samples {
            let d = out
                .windows(2)
                .map(|w| to_segment(px(*s), px(w[0]), px(w[1])))
                .fold(f64::INFINITY, f64::min);
            assert!(
                d <= 2.0 * SIMPLIFY_PX,
                "sample {s:?} is {d} px from the line"
            );
        }
        // Zoomed in 10× (the plot shows a tenth of the signal's height): more points.
        let zoomed = [scale[0], per_pixel(&samples, 1, 0.45, 200.0)];
        assert!(simplified(&samples, zoomed).len() > out.len());
    }

    #[test]
    fn non_finite_samples_stay_gaps_and_degenerate_axes_do_not_divide_by_zero() {
        let samples = vec![
            [0.0, 1.0],
            [1.0, 1.0],
            [2.0, f64::NAN],
            [3.0, 1.0],
            [4.0, 1.0],
        ];
        // A flat signal and no shown range: one data unit per pixel.
        assert_eq!(per_pixel(&samples, 1, f64::NAN, 200.0), 1.0);
        let out = simplified(&samples, [0.01, 1.0]);
        assert_eq!(out.len(), 5, "{out:?}");
        assert!(out[2][1].is_nan(), "the gap is kept: {out:?}");
        assert!(out.iter().filter(|p| p[1].is_finite()).all(|p| p[1] == 1.0));
    }
}
