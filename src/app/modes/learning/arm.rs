//! The arm and task panel: preset picker, link parameters (Table 1, reconstructed),
//! duration T, time step dt, initial posture q(0), where the curve is anchored, and
//! gravity (the vertical plane of Section 6).

use crate::sim::mechanics::gravity::{
    Compensation, InitialFeedforward, MAX_GRAVITY, STANDARD_GRAVITY,
};
use crate::sim::{Anchor, Settings, task::presets};

use crate::ui::{ERROR, Param, fmt_num, param_slider, show_note};

/// T, the duration of one trial.
pub const DURATION: Param = Param {
    label: "T duration",
    unit: " s",
    slider: 0.5..=10.0,
    accepted: 0.05..=120.0,
    logarithmic: true,
    hover: "Duration of one trial; the α is written once in T. Paper: 2 s.",
};

/// dt, in milliseconds.
pub const DT_MS: Param = Param {
    label: "dt RK4 step",
    unit: " ms",
    slider: 0.1..=10.0,
    accepted: 0.01..=1000.0,
    logarithmic: true,
    hover: "Integration step (rounded so that T/dt is whole). Default 1 ms.",
};

/// g, the gravitational acceleration of the vertical plane (0: horizontal).
pub const GRAVITY: Param = Param {
    label: "g gravity",
    unit: " m/s²",
    slider: 0.0..=20.0,
    accepted: 0.0..=MAX_GRAVITY,
    logarithmic: false,
    hover: "Section 6: the arm in a vertical plane, gravity along −y. 0 = horizontal plane \
            (Sections 4–5, the paper's α). Earth: 9.81 m/s².",
};

/// What each compensation means, for its menu entry and hover text.
fn compensation_text(c: Compensation) -> (&'static str, &'static str) {
    match c {
        Compensation::None => (
            "none",
            "Nothing fed forward at the joints: v learns (J+)^T g, but g2, the part of g in \
             the kernel of J (eq. 47), moves the posture and learning does not settle.",
        ),
        Compensation::NullSpace => (
            "g2 fed forward",
            "The joints feed forward g2 = (I − J+ J) g, which no task-space signal can \
             produce; the learned v takes over the rest, (J+)^T g. The ideal joint motion \
             stays that of Section 5.",
        ),
        Compensation::Full => (
            "all of g fed forward",
            "The joints feed forward g(q), as the paper's abstract assumes: Section 5 exactly.",
        ),
    }
}

/// View state of the arm panel.
#[derive(Debug, Default)]
pub struct ArmUi {
    pub note: Option<String>,
    /// Why the last preset could not be loaded.
    pub preset_error: Option<String>,
}

/// One column of the link table.
struct Column {
    header: &'static str,
    hover: &'static str,
    min: f64,
    speed: f64,
}

const COLUMNS: [Column; 4] = [
    Column {
        header: "l [m]",
        hover: "link length l_i",
        min: 1e-3,
        speed: 0.001,
    },
    Column {
        header: "m [kg]",
        hover: "link mass m_i",
        min: 1e-4,
        speed: 0.005,
    },
    Column {
        header: "l_c [m]",
        hover: "centre of mass from the proximal joint, l_ci",
        min: 0.0,
        speed: 0.001,
    },
    Column {
        header: "I [kg·m²]",
        hover: "moment of inertia about the centre of mass, I_i",
        min: 1e-7,
        speed: 1e-4,
    },
];

const LINKS: [&str; 4] = ["upper arm", "forearm", "palm", "finger"];

/// The arm and task panel; returns whether a setting changed.
pub fn show(ui: &mut egui::Ui, s: &mut Settings, st: &mut ArmUi) -> bool {
    let mut changed = false;
    ui.horizontal(|ui| {
        let label = ui.label("Preset");
        let current = s.name.clone();
        egui::ComboBox::from_id_salt("preset")
            .selected_text(if current.is_empty() {
                "custom"
            } else {
                &current
            })
            .show_ui(ui, |ui| {
                for name in presets::names() {
                    if ui.selectable_label(current == name, name).clicked() {
                        match presets::builtin(name) {
                            Ok(p) => {
                                *s = p;
                                st.preset_error = None;
                                st.note = None;
                                changed = true;
                            }
                            Err(e) => st.preset_error = Some(e.to_string()),
                        }
                    }
                }
            })
            .response
            .labelled_by(label.id);
    });
    if let Some(e) = &st.preset_error {
        ui.colored_label(ERROR, e);
    }
    if !s.description.is_empty() {
        egui::CollapsingHeader::new("About this preset")
            .id_salt("preset_about")
            .show(ui, |ui| {
                ui.label(egui::RichText::new(&s.description).small());
            });
    }

    egui::CollapsingHeader::new("Link parameters")
        .id_salt("links")
        .show(ui, |ui| {
            changed |= link_table(ui, s, &mut st.note);
        });

    let note = &mut st.note;
    changed |= param_slider(ui, &DURATION, &mut s.task.duration, note);
    let mut dt_ms = s.task.dt * 1e3;
    if param_slider(ui, &DT_MS, &mut dt_ms, note) {
        s.task.dt = dt_ms * 1e-3;
        changed = true;
    }

    ui.label("Initial posture q(0) [deg], relative angles");
    ui.horizontal(|ui| {
        for (i, q) in s.task.initial_posture_deg.iter_mut().enumerate() {
            let before = *q;
            let r = ui
                .add(
                    egui::DragValue::new(q)
                        .speed(0.2)
                        .range(-180.0..=180.0)
                        .max_decimals(2)
                        .prefix(format!("q{} ", i + 1))
                        .suffix("°")
                        .update_while_editing(false),
                )
                .on_hover_text(format!("joint {} ({})", i + 1, LINKS[i.min(3)]));
            changed |= r.changed() && *q != before;
        }
    });

    ui.horizontal(|ui| {
        let anchor_label = ui.label("Anchor");
        let label = |a: Anchor| match a {
            Anchor::Arm => "arm: curve starts at x(q(0))",
            Anchor::Curve => "curve: as written",
        };
        egui::ComboBox::from_id_salt("anchor")
            .selected_text(label(s.task.anchor))
            .show_ui(ui, |ui| {
                for a in [Anchor::Arm, Anchor::Curve] {
                    if ui.selectable_label(s.task.anchor == a, label(a)).clicked()
                        && s.task.anchor != a
                    {
                        s.task.anchor = a;
                        changed = true;
                    }
                }
            })
            .response
            .labelled_by(anchor_label.id);
    });
    changed |= gravity(ui, s, &mut st.note);
    show_note(ui, &st.note);
    changed
}

/// The vertical plane of Section 6: g, its compensation, and how trial 1 starts.
fn gravity(ui: &mut egui::Ui, s: &mut Settings, note: &mut Option<String>) -> bool {
    let g = &mut s.gravity;
    let mut changed = param_slider(ui, &GRAVITY, &mut g.acceleration, note);
    if g.acceleration == 0.0 {
        if ui
            .small_button("vertical plane (9.81 m/s²)")
            .on_hover_text("Section 6: put the arm in a vertical plane")
            .clicked()
        {
            g.acceleration = STANDARD_GRAVITY;
            changed = true;
        }
        return changed;
    }
    ui.horizontal(|ui| {
        let label = ui.label("Compensation");
        egui::ComboBox::from_id_salt("compensation")
            .selected_text(compensation_text(g.compensation).0)
            .show_ui(ui, |ui| {
                for c in Compensation::ALL {
                    let (name, hover) = compensation_text(c);
                    if ui
                        .selectable_label(g.compensation == c, name)
                        .on_hover_text(hover)
                        .clicked()
                        && g.compensation != c
                    {
                        g.compensation = c;
                        changed = true;
                    }
                }
            })
            .response
            .labelled_by(label.id)
            .on_hover_text(compensation_text(g.compensation).1);
    });
    let mut hold = g.initial_feedforward == InitialFeedforward::Hold;
    if ui
        .checkbox(&mut hold, "trial 1 starts from the hold force")
        .on_hover_text(
            "v_0 = (J+(q0))^T of what gravity leaves: the constant force that holds the \
             endpoint still at q(0). Off: v_0 = 0, as in Section 5.",
        )
        .changed()
    {
        g.initial_feedforward = if hold {
            InitialFeedforward::Hold
        } else {
            InitialFeedforward::Zero
        };
        changed = true;
    }
    changed
}

fn link_table(ui: &mut egui::Ui, s: &mut Settings, note: &mut Option<String>) -> bool {
    let mut changed = false;
    egui::Grid::new("link_table")
        .num_columns(5)
        .striped(true)
        .show(ui, |ui| {
            ui.label("link");
            for c in &COLUMNS {
                ui.label(c.header).on_hover_text(c.hover);
            }
            ui.end_row();
            let arm = &mut s.arm;
            let n = arm.lengths.len();
            for i in 0..n {
                ui.label(format!("{} {}", i + 1, LINKS.get(i).copied().unwrap_or("")));
                for (col, values) in COLUMNS.iter().zip([
                    &mut arm.lengths,
                    &mut arm.masses,
                    &mut arm.com,
                    &mut arm.inertias,
                ]) {
                    let Some(v) = values.get_mut(i) else {
                        ui.label("–");
                        continue;
                    };
                    let before = *v;
                    let r = ui
                        .add(
                            egui::DragValue::new(v)
                                .speed(col.speed)
                                .custom_formatter(|v, _| fmt_num(v))
                                .custom_parser(|t| t.trim().parse::<f64>().ok())
                                .update_while_editing(false),
                        )
                        .on_hover_text(format!("{} of link {}", col.hover, i + 1));
                    if r.changed() && *v != before {
                        if !v.is_finite() || *v < col.min {
                            *note = Some(format!(
                                "{} of link {} must be ≥ {}; set to {}",
                                col.header,
                                i + 1,
                                col.min,
                                col.min
                            ));
                            *v = col.min;
                        }
                        changed |= *v != before;
                    }
                }
                ui.end_row();
            }
        });
    changed
}
