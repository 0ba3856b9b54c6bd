//! Handwriting's plots below the canvas: f_k against f_d, σ_k against σ_d, the
//! per-trial errors on a log scale with the (1 − ψ)^k line, P_t v_k against v_d and q_k
//! against q_d.

use egui_plot::{Line, LineStyle};

use crate::experiments::handwriting::HandwritingOutcome;
use crate::sim::paper::handwriting::{HandwritingMetrics, HandwritingRun};
use crate::ui::colour32;
use crate::ui::plot::{Chart, INK, JOINT, series, side_by_side};
use crate::view::modes::case_colour;

/// The five plots side by side: f, σ, the errors per trial, P_t v and q.
pub fn plots(ui: &mut egui::Ui, o: &HandwritingOutcome) {
    let run = &o.run;
    let t = run.task.times();
    side_by_side(ui, 5, |ui, i| match i {
        0 => force_plot(ui, run, &t),
        1 => sigma_plot(ui, run, &t),
        2 => errors_plot(ui, run),
        3 => signal_plot(ui, run, &t),
        _ => joints_plot(ui, run, &t),
    });
}

/// f_k(t) of every trial against f_d(t).
fn force_plot(ui: &mut egui::Ui, run: &HandwritingRun, t: &[f64]) {
    let n = t.len();
    let k = run.trials.len();
    let (first, last_colour) = (
        colour32(case_colour(0, k)),
        colour32(case_colour(k.saturating_sub(1), k)),
    );
    let name = format!("f_1 … f_{k}");
    let caption = [
        (first, "", false),
        (last_colour, name.as_str(), false),
        (INK, "f_d", true),
    ];
    Chart::new("hw_force", "t [s]", "f [N]")
        .caption(&caption)
        .show(ui, |p| {
            for (j, tr) in run.trials.iter().enumerate() {
                p.line(
                    Line::new(format!("f_{}", j + 1), series(p, t, n, |i| tr.force[i]))
                        .color(colour32(case_colour(j, k)))
                        .width(1.4),
                );
            }
            p.line(
                Line::new("f_d", series(p, t, n, |i| run.task.pressing_force[i]))
                    .color(INK)
                    .style(LineStyle::dashed_loose())
                    .width(2.0),
            );
        });
}

/// The last trial's σ_k − n^T v_k against σ_d.
fn sigma_plot(ui: &mut egui::Ui, run: &HandwritingRun, t: &[f64]) {
    let n = t.len();
    let k = run.trials.len();
    let c = colour32(case_colour(k.saturating_sub(1), k));
    let caption = [(c, "σ_k − n^T v_k", false), (INK, "σ_d", true)];
    Chart::new("hw_sigma", "t [s]", "σ [N]")
        .caption(&caption)
        .show(ui, |p| {
            if let Some(tr) = run.trials.last() {
                p.line(
                    Line::new(
                        "σ_k − n^Tv_k",
                        series(p, t, n, |i| {
                            let nn = nalgebra::Vector3::from(run.ideal.normal[i]);
                            tr.sigma_next[i] - nn.dot(&nalgebra::Vector3::from(tr.v_next[i]))
                        }),
                    )
                    .color(c)
                    .width(1.8),
                );
            }
            p.line(
                Line::new("σ_d", series(p, t, n, |i| run.ideal.sigma[i]))
                    .color(INK)
                    .style(LineStyle::dashed_loose())
                    .width(2.0),
            );
        });
}

/// The per-trial errors on a log scale, with the (1 − ψ)^k line of the force error.
fn errors_plot(ui: &mut egui::Ui, run: &HandwritingRun) {
    let psi = run.task.force_gain;
    let m = run.metrics();
    let pts = |f: &dyn Fn(&HandwritingMetrics) -> f64| {
        m.iter()
            .map(|m| [m.trial as f64, f(m).max(1e-300).log10()])
            .collect::<Vec<_>>()
    };
    let caption = [
        (JOINT[0], "RMS Δx_t [mm]", false),
        (JOINT[1], "max |f − f_d| [N]", false),
        (INK, "(1 − ψ)^k · RMS Δf_1 [N]", true),
    ];
    let chart = Chart::new("hw_errors", "trial k", "error [mm], [N]");
    chart.x_count().y_log().caption(&caption).show(ui, |p| {
        p.line(
            Line::new("RMS Δx_t [mm]", pts(&|m| m.rms_tangential_err * 1e3))
                .color(JOINT[0])
                .width(2.0),
        );
        p.line(
            Line::new("max |f − f_d| [N]", pts(&|m| m.max_force_err))
                .color(JOINT[1])
                .width(2.0),
        );
        if let Some(f) = m.first() {
            let line: Vec<[f64; 2]> = m
                .iter()
                .map(|x| {
                    [
                        x.trial as f64,
                        (f.rms_force_err * (1.0 - psi).powi(x.trial as i32 - 1))
                            .max(1e-300)
                            .log10(),
                    ]
                })
                .collect();
            p.line(
                Line::new("(1 − ψ)^k · RMS Δf_1", line)
                    .color(INK)
                    .style(LineStyle::dashed_loose()),
            );
        }
    });
}

/// Fig. 6 in 3-D: the tangential part of the last trial's learned signal against v_d.
fn signal_plot(ui: &mut egui::Ui, run: &HandwritingRun, t: &[f64]) {
    let n = t.len();
    let caption = [
        (JOINT[0], "x", false),
        (JOINT[1], "y", false),
        (JOINT[2], "z: (P_t v_k)", false),
        (INK, "v_d", true),
    ];
    Chart::new("hw_v", "t [s]", "P_t v [N]")
        .caption(&caption)
        .show(ui, |p| {
            let axes = ["x", "y", "z"];
            for (j, axis) in axes.iter().enumerate() {
                p.line(
                    Line::new(format!("v_d{axis}"), series(p, t, n, |i| run.ideal.v[i][j]))
                        .color(INK)
                        .style(LineStyle::dashed_loose()),
                );
                if let Some(tr) = run.trials.last() {
                    p.line(
                        Line::new(
                            format!("(P_t v_k){axis}"),
                            series(p, t, n, |i| {
                                let nn = nalgebra::Vector3::from(run.ideal.normal[i]);
                                let v = nalgebra::Vector3::from(tr.v_next[i]);
                                (v - nn * nn.dot(&v))[j]
                            }),
                        )
                        .color(JOINT[j])
                        .width(1.6),
                    );
                }
            }
        });
}

/// The last trial's joint angles q_k(t) against q_d(t).
fn joints_plot(ui: &mut egui::Ui, run: &HandwritingRun, t: &[f64]) {
    let n = t.len();
    let caption = [
        (JOINT[0], "q_1", false),
        (JOINT[1], "q_2", false),
        (JOINT[2], "q_3", false),
        (JOINT[3], "q_4", false),
        (INK, "q_d", true),
    ];
    Chart::new("hw_q", "t [s]", "q [rad]")
        .caption(&caption)
        .show(ui, |p| {
            for (j, &colour) in JOINT.iter().enumerate() {
                p.line(
                    Line::new(
                        format!("q_d{}", j + 1),
                        series(p, t, n, |i| run.ideal.q[i][j]),
                    )
                    .color(INK)
                    .style(LineStyle::dashed_loose()),
                );
                if let Some(tr) = run.trials.last() {
                    p.line(
                        Line::new(format!("q_{}", j + 1), series(p, t, n, |i| tr.q[i][j]))
                            .color(colour)
                            .width(1.6),
                    );
                }
            }
        });
}
