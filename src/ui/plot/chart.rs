//! A plot as every mode draws it ([`Chart`]): both axes labelled with their units and
//! ticked, the legend a caption above the data (so that it hides none of it); and what
//! the tests read of each plot a frame drew ([`records`]: where its data and axes are,
//! its labels, where each axis says its unit, where its legend is).

use egui::{Color32, Rect};
use egui_plot::{AxisHints, Plot, PlotUi};

use super::ticks::{
    GRID_MIN_PX, count_label, linear_label, linear_marks, log_count_label, log_marks, mm_label,
    number_label,
};

/// One entry of a caption: the colour of the line, what it is, whether it is dashed.
pub type CaptionItem<'a> = (Color32, &'a str, bool);

/// Where an axis says its unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Units {
    /// In its label, in brackets: "t [s]", "kinetic energy [–]".
    Label,
    /// On every tick label: a log axis of lengths ("0.1 mm", "20 µm").
    Ticks,
    /// It counts what its label names (trial k, rollouts): whole-number ticks.
    Count,
}

/// An axis of a recorded plot.
#[derive(Clone, Debug, PartialEq)]
pub struct AxisRecord {
    pub label: String,
    pub units: Units,
}

/// What a frame drew of one plot.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotRecord {
    pub id: String,
    /// The data area (its items are painted clipped to it) [points].
    pub frame: Rect,
    /// The whole plot with its axes [points].
    pub outer: Rect,
    /// x, y.
    pub axes: [AxisRecord; 2],
    /// The legend above the plot, if it has one [points].
    pub caption: Option<Rect>,
}

/// The plots of a pass, in the order drawn.
#[derive(Clone, Debug, Default)]
struct Records {
    pass: u64,
    plots: Vec<PlotRecord>,
}

fn records_id() -> egui::Id {
    egui::Id::unique("bernstein_plot_records")
}

fn record(ctx: &egui::Context, r: PlotRecord) {
    let pass = ctx.cumulative_pass_nr();
    ctx.data_mut(|d| {
        let rs = d.get_temp_mut_or_default::<Records>(records_id());
        if rs.pass != pass {
            *rs = Records {
                pass,
                plots: Vec::new(),
            };
        }
        rs.plots.push(r);
    });
}

/// The plots the last completed pass drew (none if it drew none).
pub fn records(ctx: &egui::Context) -> Vec<PlotRecord> {
    let last = ctx.cumulative_pass_nr().wrapping_sub(1);
    ctx.data(|d| d.get_temp::<Records>(records_id()))
        .filter(|r| r.pass == last)
        .map(|r| r.plots)
        .unwrap_or_default()
}

/// A plot with labelled, ticked axes and its legend as a caption above it.
pub struct Chart<'a> {
    id: String,
    plot: Plot<'a>,
    axes: [AxisRecord; 2],
    caption: Vec<(Color32, String, bool)>,
}

/// The width kept for the y axis's ticks and label [points].
const Y_AXIS_WIDTH: f32 = 48.0;
/// The same for a y axis of lengths, whose labels carry their unit ("20 µm") [points].
const Y_MM_AXIS_WIDTH: f32 = 56.0;
/// The screen spacing [points] over which an x axis's tick labels fade in (its numbers
/// are short: 0.5, 1000); the spacers of [`super::ticks`] put labelled marks the end of it
/// apart.
const X_LABELS: std::ops::RangeInclusive<f32> = 30.0..=45.0;
/// The same of a y axis (egui_plot's: labels are one line high).
const Y_LABELS: std::ops::RangeInclusive<f32> = 20.0..=30.0;

/// An x axis labelled `label`, its ticks written by `ticks`.
fn x_axis<'a>(label: &str, ticks: fn(egui_plot::GridMark) -> String) -> AxisHints<'a> {
    AxisHints::new_x()
        .label(label.to_string())
        .label_spacing(X_LABELS)
        .formatter(move |m, _| ticks(m))
}

/// A y axis labelled `label`, its ticks written by `ticks`.
fn y_axis<'a>(label: &str, ticks: fn(egui_plot::GridMark) -> String) -> AxisHints<'a> {
    AxisHints::new_y()
        .label(label.to_string())
        .label_spacing(Y_LABELS)
        .min_thickness(Y_AXIS_WIDTH)
        .formatter(move |m, _| ticks(m))
}

impl<'a> Chart<'a> {
    /// A plot of `y` against `x`, each label with its unit in brackets ("t [s]"), both
    /// axes linear in steps of 1, 2 or 5 × 10^n.
    pub fn new(id: impl Into<String>, x: &str, y: &str) -> Self {
        let id = id.into();
        let plot = Plot::new(id.clone())
            .grid_spacing(GRID_MIN_PX..=300.0)
            .custom_x_axes(vec![x_axis(x, linear_label)])
            .custom_y_axes(vec![y_axis(y, linear_label)])
            .x_grid_spacer(linear_marks(X_LABELS, false))
            .y_grid_spacer(linear_marks(Y_LABELS, false));
        let axis = |label: &str| AxisRecord {
            label: label.to_string(),
            units: Units::Label,
        };
        Chart {
            id,
            plot,
            axes: [axis(x), axis(y)],
            caption: Vec::new(),
        }
    }

    /// The x axis counts what its label names (trial k): whole-number ticks.
    pub fn x_count(mut self) -> Self {
        self.plot = self
            .plot
            .custom_x_axes(vec![x_axis(&self.axes[0].label, |m| count_label(m.value))])
            .x_grid_spacer(linear_marks(X_LABELS, true));
        self.axes[0].units = Units::Count;
        self
    }

    /// The x axis is log10 of a count (rollouts, trials): ticks 1, 10, 100 (and 2, 5
    /// times them as space allows).
    pub fn x_log_count(mut self) -> Self {
        self.plot = self
            .plot
            .custom_x_axes(vec![x_axis(&self.axes[0].label, |m| {
                log_count_label(m.value)
            })])
            .x_grid_spacer(log_marks(X_LABELS));
        self.axes[0].units = Units::Count;
        self
    }

    /// The y axis is log10 of a length in mm: its ticks say "1 mm", "20 µm".
    pub fn y_log_mm(mut self) -> Self {
        self.plot = self
            .plot
            .custom_y_axes(vec![
                y_axis(&self.axes[1].label, |m| mm_label(m.value)).min_thickness(Y_MM_AXIS_WIDTH),
            ])
            .y_grid_spacer(log_marks(Y_LABELS));
        self.axes[1].units = Units::Ticks;
        self
    }

    /// The y axis is log10 of what its label names (with its unit): ticks 0.01, 0.1, 1.
    pub fn y_log(mut self) -> Self {
        self.plot = self
            .plot
            .custom_y_axes(vec![y_axis(&self.axes[1].label, |m| number_label(m.value))])
            .y_grid_spacer(log_marks(Y_LABELS));
        self
    }

    /// The legend, as a line of text above the plot: a line sample in each curve's colour
    /// (solid —, dashed - -) and its name; an item without a name shares the next one's
    /// (one name for a colour ramp).
    pub fn caption(mut self, items: &[CaptionItem<'_>]) -> Self {
        self.caption = items
            .iter()
            .map(|&(c, name, dashed)| (c, name.to_string(), dashed))
            .collect();
        self
    }

    /// More of egui_plot's settings (bounds to include, a fixed size, a hover label).
    pub fn with(mut self, f: impl FnOnce(Plot<'a>) -> Plot<'a>) -> Self {
        self.plot = f(self.plot);
        self
    }

    /// Draws the caption and the plot, its items added by `build`, and records it.
    pub fn show<R>(self, ui: &mut egui::Ui, build: impl FnOnce(&mut PlotUi<'a>) -> R + 'a) -> R {
        let caption = (!self.caption.is_empty()).then(|| caption(ui, &self.caption));
        // The narrow layout's plots scroll with the page under a finger: a drag is the
        // page's, and a long press shows the values (egui_plot's hover label).
        let plot = if crate::ui::layout::is_narrow(ui.ctx()) {
            self.plot
                .allow_drag(false)
                .allow_scroll(false)
                .allow_zoom(false)
                .allow_boxed_zoom(false)
        } else {
            self.plot
        };
        let shown = ui.scope(|ui| plot.show(ui, build));
        record(
            ui.ctx(),
            PlotRecord {
                id: self.id,
                frame: *shown.inner.transform.frame(),
                outer: shown.response.rect,
                axes: self.axes,
                caption,
            },
        );
        shown.inner.inner
    }
}

/// The caption's line of text; returns where it is.
fn caption(ui: &mut egui::Ui, items: &[(Color32, String, bool)]) -> Rect {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 3.0;
        for (colour, name, dashed) in items {
            let sample = if *dashed { "- -" } else { "—" };
            ui.label(egui::RichText::new(sample).small().strong().color(*colour));
            if !name.is_empty() {
                ui.label(egui::RichText::new(name).small());
                ui.add_space(4.0);
            }
        }
    })
    .response
    .rect
}
