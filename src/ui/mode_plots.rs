//! The plots of the other experiments (egui_plot), side by side below the canvas:
//! * Reaching: endpoint speed ‖ẋ‖(t) (bell-shaped), acceleration ‖ẍ‖(t) (double peak),
//!   E(t) against E(0) − ∫ dissipation (+ the work of a rising spring), eq. (15).
//! * Geodesic: ½ q̇ᵀ G q̇ along the geodesic (constant), the joint angles along it.
//! * Variability: the joint spread σ_q(t) and the endpoint spread σ_x(t) across cases.
//! * Contrast: the joint paths and the torques of the learnt and the IK motion.

use egui::{Color32, Vec2};
use egui_plot::{Legend, Line, LineStyle, Plot};

use crate::app::experiments::{
    ContrastOutcome, GeodesicOutcome, Outcome, ReachOutcome, VariabilityOutcome,
};
use crate::sim::PAPER_DOF;
use crate::view::modes::{GEODESIC_PATH, REACH_PATH};

use super::colour32;
use super::plots::{JOINT, series};

const INK: Color32 = Color32::from_rgb(0x20, 0x20, 0x24);

/// Lays out `n` plots side by side, each drawn by `draw(ui, i)`.
fn side_by_side(ui: &mut egui::Ui, n: usize, mut draw: impl FnMut(&mut egui::Ui, usize)) {
    let gap = ui.spacing().item_spacing.x;
    let w = ((ui.available_width() - gap * (n as f32 - 1.0)) / n as f32).max(80.0);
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
}

fn plot(id: &str, x: &str, y: &str) -> Plot<'static> {
    Plot::new(id.to_string())
        .legend(Legend::default().position(egui_plot::Corner::RightTop))
        .x_axis_label(x.to_string())
        .y_axis_label(y.to_string())
        .y_axis_min_width(48.0)
}

/// The plots of an outcome.
pub fn show(ui: &mut egui::Ui, outcome: Option<&Outcome>) {
    match outcome {
        None => {
            ui.weak("The plots appear when the run has finished.");
        }
        Some(Outcome::Reach(r)) => reach(ui, r),
        Some(Outcome::Geodesic(g)) => geodesic(ui, g),
        Some(Outcome::Variability(v)) => variability(ui, v),
        Some(Outcome::Contrast(c)) => contrast(ui, c),
    }
}

fn reach(ui: &mut egui::Ui, r: &ReachOutcome) {
    let run = &r.run;
    let t = &run.t;
    let n = t.len();
    let balance = r.energy_balance();
    side_by_side(ui, 3, |ui, i| match i {
        0 => {
            plot("reach_speed", "t [s]", "|dx/dt| [m/s]").show(ui, |p| {
                p.line(
                    Line::new("endpoint speed |dx/dt|", series(t, n, |i| run.speed[i]))
                        .color(colour32(REACH_PATH))
                        .width(2.0),
                );
            });
        }
        1 => {
            plot("reach_accel", "t [s]", "|d²x/dt²| [m/s²]").show(ui, |p| {
                p.line(
                    Line::new(
                        "endpoint acceleration |d²x/dt²|",
                        series(t, n, |i| run.accel[i]),
                    )
                    .color(colour32(GEODESIC_PATH))
                    .width(2.0),
                );
            });
        }
        _ => {
            plot("reach_energy", "t [s]", "E [J]").show(ui, |p| {
                p.line(
                    Line::new("E(t): kinetic + κ/2 |Δx|²", series(t, n, |i| run.energy[i]))
                        .color(INK)
                        .width(2.4),
                );
                p.line(
                    Line::new("E(0) − ∫ dissipation (+ W)", series(t, n, |i| balance[i]))
                        .color(colour32(GEODESIC_PATH))
                        .style(LineStyle::dashed_loose())
                        .width(1.6),
                );
            });
        }
    });
}

fn geodesic(ui: &mut egui::Ui, g: &GeodesicOutcome) {
    let geo = &g.geodesic;
    let s = &geo.s;
    let n = s.len();
    side_by_side(ui, 2, |ui, i| {
        if i == 0 {
            plot("geodesic_energy", "s [√kg·m]", "kinetic energy [–]")
                .include_y(0.0)
                .include_y(0.6)
                .show(ui, |p| {
                    p.line(
                        Line::new(
                            "½ (dq/ds)^T G (dq/ds) along the geodesic",
                            series(s, n, |i| g.kinetic_energy[i]),
                        )
                        .color(colour32(GEODESIC_PATH))
                        .width(2.0),
                    );
                });
        } else {
            plot("geodesic_joints", "s [√kg·m]", "q [deg]").show(ui, |p| {
                for (j, &c) in JOINT.iter().enumerate().take(PAPER_DOF) {
                    p.line(
                        Line::new(
                            format!("q{}", j + 1),
                            series(s, n, |i| geo.q[i][j].to_degrees()),
                        )
                        .color(c)
                        .width(1.8),
                    );
                }
            });
        }
    });
}

fn variability(ui: &mut egui::Ui, v: &VariabilityOutcome) {
    let r = &v.result;
    let k = r.settings.trials;
    let n = r.trial_series.joint_motion.len();
    let t: Vec<f64> = (0..n).map(|i| i as f64 * v.dt).collect();
    side_by_side(ui, 2, |ui, i| {
        if i == 0 {
            plot("variability_joint", "t [s]", "σ_q [deg]").show(ui, |p| {
                p.line(
                    Line::new(
                        format!("joints q − q(0), trial {k}"),
                        series(&t, n, |i| r.trial_series.joint_motion[i].to_degrees()),
                    )
                    .color(colour32(REACH_PATH))
                    .width(2.0),
                );
                let m = r.ideal_series.joint_motion.len().min(n);
                p.line(
                    Line::new(
                        "ideal q_d − q_d(0)",
                        series(&t, m, |i| r.ideal_series.joint_motion[i].to_degrees()),
                    )
                    .color(INK)
                    .style(LineStyle::dashed_dense())
                    .width(1.4),
                );
            });
        } else {
            plot("variability_endpoint", "t [s]", "σ_x [mm]")
                .include_y(0.0)
                .show(ui, |p| {
                    p.line(
                        Line::new(
                            format!("endpoint x − x(0), trial {k}"),
                            series(&t, n, |i| r.trial_series.endpoint_path[i] * 1e3),
                        )
                        .color(colour32(GEODESIC_PATH))
                        .width(2.0),
                    );
                    p.line(
                        Line::new(
                            "joint motion seen at the endpoint, σ_max(J) σ_q",
                            series(&t, n, |i| r.trial_series.motion_at_endpoint[i] * 1e3),
                        )
                        .color(colour32(REACH_PATH))
                        .style(LineStyle::dashed_dense())
                        .width(1.4),
                    );
                });
        }
    });
}

fn contrast(ui: &mut egui::Ui, c: &ContrastOutcome) {
    let r = &c.result;
    let t = &r.t;
    side_by_side(ui, 2, |ui, i| {
        if i == 0 {
            plot("contrast_joints", "t [s]", "q [deg]").show(ui, |p| {
                for (j, &col) in JOINT.iter().enumerate().take(PAPER_DOF) {
                    if let Some(id) = &c.ideal {
                        p.line(
                            Line::new(
                                format!("q{} learnt (q_d)", j + 1),
                                series(&id.t, id.q.len(), |i| id.q[i][j].to_degrees()),
                            )
                            .color(col)
                            .width(2.0),
                        );
                    }
                    p.line(
                        Line::new(
                            "IK q_ik (dashed)",
                            series(t, r.q_ik.len(), |i| r.q_ik[i][j].to_degrees()),
                        )
                        .color(col.gamma_multiply(0.8))
                        .style(LineStyle::dashed_dense())
                        .width(1.4),
                    );
                }
            });
        } else {
            plot("contrast_torques", "t [s]", "u [N·m]").show(ui, |p| {
                for (j, &col) in JOINT.iter().enumerate().take(PAPER_DOF) {
                    if let Some(id) = &c.ideal {
                        p.line(
                            Line::new(
                                format!("u{} learnt J^T v_d", j + 1),
                                series(&id.t, c.ideal_torque.len(), |i| c.ideal_torque[i][j]),
                            )
                            .color(col)
                            .width(2.0),
                        );
                    }
                    p.line(
                        Line::new(
                            "IK computed torque (dashed)",
                            series(t, r.torque.len(), |i| r.torque[i][j]),
                        )
                        .color(col.gamma_multiply(0.8))
                        .style(LineStyle::dashed_dense())
                        .width(1.4),
                    );
                }
            });
        }
    });
}
