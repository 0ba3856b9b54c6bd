//! The plots (egui_plot): RMS endpoint error per trial (log scale), v_k(t) against the
//! ideal v_d(t) for the trial shown (the paper's Fig. 6), one component of v_k(t) over
//! several trials (Fig. 7) and the joint angles q_k(t) against q_d(t).

use std::sync::Arc;

use egui::{Color32, Vec2};
use egui_plot::{Line, LineStyle, PlotPoints, VLine};

use crate::render::trial_colour;
use crate::sim::{IdealSolution, PAPER_DOF, TrialMetrics, TrialRecord};

use crate::ui::colour32;
use crate::ui::plot::{
    CaptionItem, Chart, JOINT, MIN_PLOT_WIDTH, STACKED_PLOT_HEIGHT, series, side_by_side,
};

/// Which plot the right-hand side shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PlotTab {
    /// v_k(t) and v_d(t), both components (Fig. 6).
    #[default]
    Signal,
    /// One component of v_k(t) for several k (Fig. 7).
    OverTrials,
    /// q_k(t) and q_d(t).
    Joints,
}

/// View state of the plots.
#[derive(Debug, Clone, Default)]
pub struct PlotsUi {
    pub tab: PlotTab,
    /// Component shown in the Fig. 7 tab: 0 = x, 1 = y.
    pub component: usize,
    /// Trial axis of the error plot on a log scale (for long sessions).
    pub log_trials: bool,
}

/// What the plots draw.
pub struct PlotData<'a> {
    /// Every trial's metrics, trial 1 first.
    pub metrics: &'a [TrialMetrics],
    /// The trial shown (0 = none).
    pub selected: usize,
    /// Its full record (or the nearest kept one before it).
    pub record: Option<&'a TrialRecord<PAPER_DOF>>,
    /// Records for the Fig. 7 plot, oldest first.
    pub over_trials: &'a [Arc<TrialRecord<PAPER_DOF>>],
    pub ideal: Option<&'a IdealSolution<PAPER_DOF>>,
    /// The animation time [s], marked in the time plots.
    pub time: f64,
}

const IDEAL: Color32 = Color32::from_rgb(0x20, 0x20, 0x24);
/// (J⁺)ᵀg, the part of v_d that gravity asks for (Section 6).
const GRAVITY: Color32 = Color32::from_rgb(0x7a, 0x5c, 0x2e);
const COMPONENT: [Color32; 2] = [
    Color32::from_rgb(0x1f, 0x6f, 0xb4),
    Color32::from_rgb(0xd0, 0x5a, 0x16),
];
/// The bottom panel: the error plot on the left, the tabbed time plots on the right.
pub fn show(ui: &mut egui::Ui, st: &mut PlotsUi, d: &PlotData<'_>) {
    let size = ui.available_size();
    if crate::ui::layout::is_narrow(ui.ctx()) && size.x < 2.0 * MIN_PLOT_WIDTH + 220.0 {
        stacked(ui, st, d);
        return;
    }
    let left = (size.x * 0.34).clamp(220.0, 520.0);
    ui.horizontal_top(|ui| {
        ui.allocate_ui_with_layout(
            Vec2::new(left, size.y),
            egui::Layout::top_down(egui::Align::Min),
            |ui| {
                ui.horizontal(|ui| {
                    ui.label("Endpoint error per trial");
                    ui.checkbox(&mut st.log_trials, "log k")
                        .on_hover_text("Trial axis on a log scale");
                });
                error_plot(ui, d, st.log_trials);
            },
        );
        ui.separator();
        ui.vertical(|ui| {
            ui.horizontal(|ui| tabs(ui, st));
            match st.tab {
                PlotTab::Signal => signal_plots(ui, d),
                PlotTab::OverTrials => over_trials_plot(ui, d, st.component),
                PlotTab::Joints => joints_plot(ui, d),
            }
        });
    });
}

/// The plots one below the other (a narrow window, whose plots scroll): the error per
/// trial, then the tabs and the plot they choose.
fn stacked(ui: &mut egui::Ui, st: &mut PlotsUi, d: &PlotData<'_>) {
    ui.horizontal_wrapped(|ui| {
        ui.label("Endpoint error per trial");
        ui.checkbox(&mut st.log_trials, "log k");
    });
    ui.allocate_ui_with_layout(
        Vec2::new(ui.available_width(), STACKED_PLOT_HEIGHT),
        egui::Layout::top_down(egui::Align::Min),
        |ui| error_plot(ui, d, st.log_trials),
    );
    ui.horizontal_wrapped(|ui| tabs(ui, st));
    match st.tab {
        PlotTab::Signal => signal_plots(ui, d),
        PlotTab::OverTrials => {
            ui.allocate_ui_with_layout(
                Vec2::new(ui.available_width(), STACKED_PLOT_HEIGHT),
                egui::Layout::top_down(egui::Align::Min),
                |ui| over_trials_plot(ui, d, st.component),
            )
            .inner
        }
        PlotTab::Joints => {
            ui.allocate_ui_with_layout(
                Vec2::new(ui.available_width(), STACKED_PLOT_HEIGHT),
                egui::Layout::top_down(egui::Align::Min),
                |ui| joints_plot(ui, d),
            )
            .inner
        }
    }
}

/// The tabs of the time plots (and the component of Fig. 7's).
fn tabs(ui: &mut egui::Ui, st: &mut PlotsUi) {
    ui.selectable_value(&mut st.tab, PlotTab::Signal, "v_k vs v_d (Fig. 6)");
    ui.selectable_value(&mut st.tab, PlotTab::OverTrials, "v over trials (Fig. 7)");
    ui.selectable_value(&mut st.tab, PlotTab::Joints, "q_k vs q_d");
    if st.tab == PlotTab::OverTrials {
        ui.separator();
        ui.selectable_value(&mut st.component, 0, "v_x");
        ui.selectable_value(&mut st.component, 1, "v_y");
    }
}

fn error_plot(ui: &mut egui::Ui, d: &PlotData<'_>, log_trials: bool) {
    let log_mm = |m: f64| (m * 1e3).max(1e-9).log10();
    let x_of = move |k: f64| if log_trials { k.log10() } else { k };
    let rms: PlotPoints = d
        .metrics
        .iter()
        .map(|m| [x_of(m.trial as f64), log_mm(m.rms_pos_err)])
        .collect();
    let max: PlotPoints = d
        .metrics
        .iter()
        .map(|m| [x_of(m.trial as f64), log_mm(m.max_pos_err)])
        .collect();
    let chart = Chart::new(
        format!("error_per_trial_{log_trials}"),
        "trial k",
        "endpoint error",
    );
    let chart = if log_trials {
        chart.x_log_count()
    } else {
        chart.x_count()
    };
    let caption = [
        (COMPONENT[0], "RMS |x − x_d|", false),
        (COMPONENT[1], "max |x − x_d|", false),
    ];
    let chart = chart.y_log_mm().caption(&caption).with(|p| {
        p.label_formatter(move |pos| {
            let (name, p) = crate::ui::plot::hovered(pos);
            let k = if log_trials { 10f64.powf(p.x) } else { p.x };
            Some(format!(
                "{name}\ntrial {k:.0}: {}",
                crate::ui::mm(10f64.powf(p.y) * 1e-3)
            ))
        })
        .include_x(x_of(1.0))
    });
    chart.show(ui, |p| {
        p.line(
            Line::new("RMS |x − x_d|", rms)
                .color(COMPONENT[0])
                .width(2.0),
        );
        p.line(
            Line::new("max |x − x_d|", max)
                .color(COMPONENT[1])
                .width(1.2),
        );
        if d.selected > 0 {
            p.vline(
                VLine::new("", x_of(d.selected as f64))
                    .color(Color32::from_gray(140))
                    .style(LineStyle::dashed_dense()),
            );
        }
    });
}

fn no_record_note(ui: &mut egui::Ui, d: &PlotData<'_>) -> bool {
    match d.record {
        None => {
            ui.weak(if d.selected == 0 {
                "Step a trial to see its signals."
            } else {
                "The full record of this trial is no longer kept."
            });
            true
        }
        Some(r) if r.trial != d.selected => {
            ui.weak(format!(
                "Trial {} is not kept in full; showing trial {}.",
                d.selected, r.trial
            ));
            false
        }
        Some(_) => false,
    }
}

fn signal_plots(ui: &mut egui::Ui, d: &PlotData<'_>) {
    if no_record_note(ui, d) {
        return;
    }
    let Some(rec) = d.record else { return };
    side_by_side(ui, 2, |ui, c| signal_plot(ui, d, rec, c));
}

/// Component `c` (0: x, 1: y) of v_k(t) learned in trial k against v_d(t) and, under
/// gravity, the part of v_d that stands for it (Section 6).
fn signal_plot(ui: &mut egui::Ui, d: &PlotData<'_>, rec: &TrialRecord<PAPER_DOF>, c: usize) {
    let k = rec.trial;
    let name = ["x", "y"][c];
    let ideal_name = format!("v_d,{name} (ideal)");
    let gravity_name = format!("(J+)^T g_{name}: gravity's share of v_d");
    let learned_name = format!("v_{k},{name} (learned in trial {k})");
    let gravity = d.ideal.filter(|id| id.gravity_force.len() == id.t.len());
    let mut caption: Vec<CaptionItem<'_>> = Vec::new();
    if d.ideal.is_some() {
        caption.push((IDEAL, &ideal_name, true));
    }
    if gravity.is_some() {
        caption.push((GRAVITY, &gravity_name, true));
    }
    caption.push((COMPONENT[c], &learned_name, false));
    Chart::new(format!("signal_{name}"), "t [s]", &format!("v_{name} [N]"))
        .caption(&caption)
        .show(ui, |p| {
            if let Some(id) = d.ideal {
                p.line(
                    Line::new(
                        ideal_name.as_str(),
                        series(p, &id.t, id.v.len(), |i| id.v[i][c]),
                    )
                    .color(IDEAL)
                    .style(LineStyle::dashed_dense())
                    .width(1.6),
                );
            }
            if let Some(id) = gravity {
                let g = &id.gravity_force;
                p.line(
                    Line::new(
                        gravity_name.as_str(),
                        series(p, &id.t, g.len(), |i| g[i][c]),
                    )
                    .color(GRAVITY)
                    .style(LineStyle::dotted_dense())
                    .width(1.6),
                );
            }
            p.line(
                Line::new(
                    learned_name.as_str(),
                    series(p, &rec.t, rec.v_next.len(), |i| rec.v_next[i][c]),
                )
                .color(COMPONENT[c])
                .width(2.0),
            );
            p.vline(VLine::new("", d.time).color(Color32::from_gray(170)));
        });
}

fn over_trials_plot(ui: &mut egui::Ui, d: &PlotData<'_>, c: usize) {
    let (Some(first), Some(last)) = (d.over_trials.first(), d.over_trials.last()) else {
        ui.weak("Step a trial to see its signals.");
        return;
    };
    let c = c.min(1);
    let name = ["x", "y"][c];
    let n = d.over_trials.len();
    // One line sample per trial, the ramp named once.
    let trials = format!("v_k,{name} for k = {} … {}", first.trial, last.trial);
    let mut caption: Vec<CaptionItem<'_>> = (0..n)
        .map(|j| (colour32(trial_colour(j, n)), "", false))
        .collect();
    caption[n - 1].1 = &trials;
    if d.ideal.is_some() {
        caption.push((IDEAL, "v_d (ideal)", true));
    }
    Chart::new(
        format!("over_trials_{name}"),
        "t [s]",
        &format!("v_{name} [N]"),
    )
    .caption(&caption)
    .show(ui, |p| {
        for (j, rec) in d.over_trials.iter().enumerate() {
            let col = colour32(trial_colour(j, n));
            p.line(
                Line::new(
                    format!("k = {}", rec.trial),
                    series(p, &rec.t, rec.v_next.len(), |i| rec.v_next[i][c]),
                )
                .color(col)
                .width(if j + 1 == n { 2.2 } else { 1.4 }),
            );
        }
        if let Some(id) = d.ideal {
            p.line(
                Line::new("v_d (ideal)", series(p, &id.t, id.v.len(), |i| id.v[i][c]))
                    .color(IDEAL)
                    .style(LineStyle::dashed_dense())
                    .width(1.6),
            );
        }
    });
}

fn joints_plot(ui: &mut egui::Ui, d: &PlotData<'_>) {
    if no_record_note(ui, d) {
        return;
    }
    let Some(rec) = d.record else { return };
    let k = rec.trial;
    let learned = format!("q1 … q4 (trial {k})");
    let mut caption: Vec<CaptionItem<'_>> = JOINT
        .iter()
        .take(PAPER_DOF)
        .map(|&col| (col, "", false))
        .collect();
    caption[PAPER_DOF - 1].1 = &learned;
    if d.ideal.is_some() {
        caption.push((IDEAL, "q_d, ideal (dashed, same colours)", true));
    }
    Chart::new("joints", "t [s]", "q [deg]")
        .caption(&caption)
        .show(ui, |p| {
            for (j, &colour) in JOINT.iter().enumerate().take(PAPER_DOF) {
                p.line(
                    Line::new(
                        format!("q{} (trial {k})", j + 1),
                        series(p, &rec.t, rec.q.len(), |i| rec.q[i][j].to_degrees()),
                    )
                    .color(colour)
                    .width(1.8),
                );
                if let Some(id) = d.ideal {
                    p.line(
                        Line::new(
                            "q_d, ideal (dashed)",
                            series(p, &id.t, id.q.len(), |i| id.q[i][j].to_degrees()),
                        )
                        .color(colour.gamma_multiply(0.7))
                        .style(LineStyle::dashed_dense())
                        .width(1.2),
                    );
                }
            }
            p.vline(VLine::new("", d.time).color(Color32::from_gray(170)));
        });
}
