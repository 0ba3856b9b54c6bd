//! The app side of the contrast: the index and the computed-torque bandwidth, the
//! errors and torques of both motions, their joint paths and torques, and the canvas: the
//! learnt and the IK motion on the target curve.

use egui_plot::{Line, LineStyle};

use crate::app::job_mode_view::{JobModeView, LegendRow};
use crate::experiments::contrast::{Contrast, ContrastOutcome, ContrastParams, NullSpace};
use crate::render::colour::{ENDPOINT, TARGET};
use crate::render::{ArmPose, Marker, Polyline, Scene};
use crate::sim::PAPER_DOF;
use crate::ui::modes::{grid, list, row};
use crate::ui::plot::{CaptionItem, Chart, INK, side_by_side};
use crate::ui::plot::{JOINT, series};
use crate::ui::{Param, param_slider};
use crate::view::modes::{IK_MOTION, LEARNT_MOTION, empty_scene, joints, path, tinted};
use crate::view::to_vec2;

const CENTRE_GAIN: Param = Param {
    label: "k centring gain",
    unit: " 1/s",
    slider: 0.0..=50.0,
    accepted: 0.0..=1e4,
    logarithmic: false,
    hover: "ν = k (q(0) − q): the gradient of a joint-centring index.",
};
const BANDWIDTH: Param = Param {
    label: "ω bandwidth",
    unit: " rad/s",
    slider: 1.0..=400.0,
    accepted: 1e-3..=1e5,
    logarithmic: true,
    hover: "Computed torque K_p = ω², K_d = 2ω. ω·dt must stay at most 0.5.",
};

fn contrast_summary(ui: &mut egui::Ui, c: &ContrastOutcome) {
    let s = &c.result.summary;
    grid(ui, "contrast_summary", |ui| {
        row(
            ui,
            "IK endpoint error (max)",
            format!("{:.1e} m", s.ik_endpoint_error_max),
        );
        row(
            ui,
            "arm endpoint error (max)",
            format!("{:.1e} m", s.arm_endpoint_error_max),
        );
        row(
            ui,
            "IK null-space speed (RMS)",
            format!("{:.4} rad/s", s.ik_null_speed_rms),
        );
        if let Some(v) = s.ideal_null_speed_rms {
            row(ui, "learnt null-space speed (RMS)", format!("{v:.4} rad/s"));
        }
        if let (Some(rms), Some(max)) = (s.ideal_joint_diff_rms, s.ideal_joint_diff_max) {
            row(
                ui,
                "IK vs learnt joints (RMS / max)",
                format!("{rms:.4} / {max:.4} rad"),
            );
        }
        row(
            ui,
            "IK torque RMS",
            format!("[{}] N·m", list(&s.torque_rms, 3)),
        );
        if let Some(t) = &s.ideal_torque_rms {
            row(ui, "learnt J^T v_d RMS", format!("[{}] N·m", list(t, 3)));
        }
    });
    if let Some(e) = &c.ideal_error {
        ui.colored_label(crate::ui::WARN, format!("no learnt motion to compare: {e}"));
    }
}

fn contrast(ui: &mut egui::Ui, c: &ContrastOutcome) {
    let r = &c.result;
    let t = &r.t;
    side_by_side(ui, 2, |ui, i| {
        if i == 0 {
            let mut items: Vec<CaptionItem<'_>> =
                JOINT.iter().map(|&col| (col, "", false)).collect();
            items[PAPER_DOF - 1].1 = "q1 … q4 learnt (q_d)";
            items.push((INK, "IK q_ik (dashed, same colours)", true));
            let chart = Chart::new("contrast_joints", "t [s]", "q [deg]").caption(&items);
            chart.show(ui, |p| {
                for (j, &col) in JOINT.iter().enumerate().take(PAPER_DOF) {
                    if let Some(id) = &c.ideal {
                        p.line(
                            Line::new(
                                format!("q{} learnt (q_d)", j + 1),
                                series(p, &id.t, id.q.len(), |i| id.q[i][j].to_degrees()),
                            )
                            .color(col)
                            .width(2.0),
                        );
                    }
                    p.line(
                        Line::new(
                            "IK q_ik (dashed)",
                            series(p, t, r.q_ik.len(), |i| r.q_ik[i][j].to_degrees()),
                        )
                        .color(col.gamma_multiply(0.8))
                        .style(LineStyle::dashed_dense())
                        .width(1.4),
                    );
                }
            });
        } else {
            let mut items: Vec<CaptionItem<'_>> =
                JOINT.iter().map(|&col| (col, "", false)).collect();
            items[PAPER_DOF - 1].1 = "u1 … u4 learnt J^T v_d";
            items.push((INK, "IK computed torque (dashed, same colours)", true));
            let chart = Chart::new("contrast_torques", "t [s]", "u [N·m]").caption(&items);
            chart.show(ui, |p| {
                for (j, &col) in JOINT.iter().enumerate().take(PAPER_DOF) {
                    if let Some(id) = &c.ideal {
                        p.line(
                            Line::new(
                                format!("u{} learnt J^T v_d", j + 1),
                                series(p, &id.t, c.ideal_torque.len(), |i| c.ideal_torque[i][j]),
                            )
                            .color(col)
                            .width(2.0),
                        );
                    }
                    p.line(
                        Line::new(
                            "IK computed torque (dashed)",
                            series(p, t, r.torque.len(), |i| r.torque[i][j]),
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

/// The posture of a sampled joint path at time t (nearest sample).
fn at_time(q: &[[f64; PAPER_DOF]], dt: f64, t: f64) -> Option<[f64; PAPER_DOF]> {
    if q.is_empty() || dt <= 0.0 {
        return None;
    }
    let i = ((t / dt).round().max(0.0) as usize).min(q.len() - 1);
    Some(q[i])
}

/// Contrast: the target curve (dashed), the learnt motion's endpoint path x(q_d) (thick,
/// blue) and the IK motion's x(q_ik) on it (thin, orange); the postures of both at the
/// middle and the end of the motion (blue links: learnt, orange: IK); the start posture.
pub fn contrast_scene(c: &ContrastOutcome) -> Scene {
    let mut scene = empty_scene();
    let exp = &c.setup;
    let arm = exp.arm();
    let target = exp.target_path();
    scene
        .polylines
        .push(Polyline::new(path(&target), TARGET, 1.4).dashed(7.0, 4.0));
    if let Some(id) = &c.ideal {
        scene
            .polylines
            .push(Polyline::new(path(&id.x), LEARNT_MOTION, 4.0));
    }
    scene
        .polylines
        .push(Polyline::new(path(&c.result.x_ik), IK_MOTION, 1.6));
    let q0: [f64; PAPER_DOF] = exp.q0.into();
    scene.arms.push(ArmPose::new(joints(arm, &q0)).ghost(0.3));
    let duration = exp.duration();
    for (t, alpha) in [(0.5 * duration, 0.45), (duration, 1.0)] {
        if let Some(q) = c.ideal.as_ref().and_then(|id| at_time(&id.q, exp.dt, t)) {
            scene
                .arms
                .push(tinted(joints(arm, &q), LEARNT_MOTION, alpha));
        }
        if let Some(q) = at_time(&c.result.q_ik, exp.dt, t) {
            scene.arms.push(tinted(joints(arm, &q), IK_MOTION, alpha));
        }
    }
    if let Some(p) = c.result.x_ik.last() {
        scene.markers.push(Marker::disc(to_vec2(*p), 3.5, ENDPOINT));
    }
    scene
}

/// The app side of the contrast with inverse kinematics (it keeps nothing between frames).
#[derive(Debug, Default)]
pub struct ContrastView;

impl JobModeView for ContrastView {
    type Mode = Contrast;
    const MODE: &'static Contrast = &Contrast;

    fn params_ui(
        &mut self,
        ui: &mut egui::Ui,
        c: &mut ContrastParams,
        note: &mut Option<String>,
    ) -> bool {
        let mut changed = false;
        ui.label("null-space term ν of eq. (9)");
        ui.horizontal(|ui| {
            changed |= ui
                .radio_value(&mut c.null_space, NullSpace::None, "ν = 0 (minimum norm)")
                .changed();
            changed |= ui
                .radio_value(&mut c.null_space, NullSpace::Centre, "ν = k (q(0) − q)")
                .changed();
        });
        if c.null_space == NullSpace::Centre {
            changed |= param_slider(ui, &CENTRE_GAIN, &mut c.centre_gain, note);
        }
        changed |= param_slider(ui, &BANDWIDTH, &mut c.bandwidth, note);
        changed
    }

    /// The null-space term: the other of the two.
    fn compact_ui(
        &mut self,
        ui: &mut egui::Ui,
        c: &mut ContrastParams,
        _note: &mut Option<String>,
    ) -> bool {
        let (label, other) = match c.null_space {
            NullSpace::None => ("ν = k (q(0) − q)", NullSpace::Centre),
            NullSpace::Centre => ("ν = 0 (minimum norm)", NullSpace::None),
        };
        let b = ui
            .button(label)
            .on_hover_text("The null-space term ν of eq. (9) of the IK to compare with");
        crate::ui::probe::record(ui.ctx(), crate::ui::probe::MAIN_ACTION, b.rect);
        if b.clicked() {
            c.null_space = other;
        }
        b.clicked()
    }

    fn summary_ui(&mut self, ui: &mut egui::Ui, o: &ContrastOutcome) {
        contrast_summary(ui, o);
    }

    fn plots_ui(&mut self, ui: &mut egui::Ui, o: &ContrastOutcome) {
        contrast(ui, o);
    }

    fn scene(&self, o: &ContrastOutcome, _p: &ContrastParams, _refused: bool) -> Scene {
        contrast_scene(o)
    }

    fn legend(&self, _o: &ContrastOutcome) -> Vec<LegendRow> {
        vec![
            ("learnt motion q_d (no index)".into(), LEARNT_MOTION, false),
            ("IK + computed torque".into(), IK_MOTION, false),
            ("target x_d(t)".into(), TARGET, true),
        ]
    }
}
