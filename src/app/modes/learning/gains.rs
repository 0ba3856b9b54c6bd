//! The gains panel: κ, ζ1, ζ0, Φ (scalar, or a 2 × 2 matrix in the advanced mode) and the
//! joint damping coefficients c_i of C0 = ζ0 diag(c) (Table 2 (b) of the paper).

use crate::sim::{LearningGain, Settings, task::presets};

use crate::ui::{Param, param_slider, show_note};

/// κ, task-space stiffness.
pub const STIFFNESS: Param = Param {
    label: "κ stiffness",
    unit: " N/m",
    slider: 0.5..=500.0,
    accepted: 1e-3..=1e5,
    logarithmic: true,
    hover: "Task-space spring κ of the PD loop J^T(κΔx + ζ1√κ dΔx/dt). Paper: 10 N/m.",
};

/// ζ1, task-space damping ratio.
pub const DAMPING_RATIO: Param = Param {
    label: "ζ1 damping ratio",
    unit: "",
    slider: 0.1..=20.0,
    accepted: 1e-3..=1e3,
    logarithmic: true,
    hover: "Task-space damping gain ζ1√κ. Paper: 2.5.",
};

/// ζ0, scale of the joint damping.
pub const JOINT_DAMPING_SCALE: Param = Param {
    label: "ζ0 joint damping",
    unit: "",
    slider: 0.01..=10.0,
    accepted: 1e-4..=1e3,
    logarithmic: true,
    hover: "Scale of the joint damping C0 = ζ0 diag(c). Paper: 0.5.",
};

/// Φ, the scalar learning gain.
pub const LEARNING_GAIN: Param = Param {
    label: "Φ learning gain",
    unit: " N·s/m",
    slider: 0.1..=100.0,
    accepted: 1e-4..=1e4,
    logarithmic: true,
    hover: "Learning update v_k = v_{k−1} − Φ (dΔx/dt)_k (eq. 41), Φ = φ I. Paper: 10.",
};

/// One entry of the advanced Φ matrix.
const PHI_ENTRY: Param = Param {
    label: "Φ",
    unit: "",
    slider: -100.0..=100.0,
    accepted: -1e4..=1e4,
    logarithmic: false,
    hover: "Φ must be positive definite (its symmetric part with positive eigenvalues).",
};

/// A joint damping coefficient c_i.
pub fn joint_damping(i: usize) -> Param {
    const LABELS: [&str; 4] = ["c1 shoulder", "c2 elbow", "c3 wrist", "c4 finger"];
    Param {
        label: LABELS.get(i).copied().unwrap_or("c"),
        unit: " N·m·s",
        slider: 0.0..=2.0,
        accepted: 0.0..=100.0,
        logarithmic: false,
        hover: "Joint damping coefficient c_i; C0 = ζ0 diag(c). Table 2 of the paper.",
    }
}

/// Clamps every gain of `s` into the range its slider accepts, as typing it would;
/// returns a note per value moved.
pub fn accept_all(s: &mut Settings) -> Vec<String> {
    let g = &mut s.gains;
    let mut notes: Vec<Option<String>> = vec![
        STIFFNESS.accept(&mut g.stiffness),
        DAMPING_RATIO.accept(&mut g.damping_ratio),
        JOINT_DAMPING_SCALE.accept(&mut g.joint_damping_scale),
    ];
    match &mut g.learning_gain {
        LearningGain::Scalar(p) => notes.push(LEARNING_GAIN.accept(p)),
        LearningGain::Matrix(m) => {
            for v in m.iter_mut().flatten() {
                notes.push(PHI_ENTRY.accept(v));
            }
        }
    }
    for (i, c) in s.arm.joint_damping.iter_mut().enumerate() {
        notes.push(joint_damping(i).accept(c));
    }
    notes.into_iter().flatten().collect()
}

/// View state of the gains panel.
#[derive(Debug, Default)]
pub struct GainsUi {
    /// Show Φ as a full 2 × 2 matrix.
    pub advanced: bool,
    pub note: Option<String>,
}

/// The gains panel; returns whether a setting changed.
pub fn show(ui: &mut egui::Ui, s: &mut Settings, st: &mut GainsUi) -> bool {
    let mut changed = false;
    let note = &mut st.note;
    let g = &mut s.gains;
    changed |= param_slider(ui, &STIFFNESS, &mut g.stiffness, note);
    changed |= param_slider(ui, &DAMPING_RATIO, &mut g.damping_ratio, note);
    changed |= param_slider(ui, &JOINT_DAMPING_SCALE, &mut g.joint_damping_scale, note);

    let was_advanced = st.advanced;
    ui.checkbox(&mut st.advanced, "Φ as a 2 × 2 matrix (advanced)");
    if st.advanced != was_advanced {
        let old = g.learning_gain.matrix();
        g.learning_gain = match (st.advanced, g.learning_gain) {
            (true, LearningGain::Scalar(p)) => LearningGain::Matrix([[p, 0.0], [0.0, p]]),
            (false, LearningGain::Matrix(m)) => {
                let p = 0.5 * (m[0][0] + m[1][1]);
                *note = (m[0][1] != 0.0 || m[1][0] != 0.0 || m[0][0] != m[1][1])
                    .then(|| format!("Φ matrix replaced by its mean diagonal, φ = {p:.3}"));
                LearningGain::Scalar(p)
            }
            (_, same) => same,
        };
        // Scalar → matrix is the same Φ; matrix → scalar may change it.
        changed |= g.learning_gain.matrix() != old;
    }
    match &mut g.learning_gain {
        LearningGain::Scalar(p) => {
            if st.advanced {
                st.advanced = false;
            }
            changed |= param_slider(ui, &LEARNING_GAIN, p, note);
        }
        LearningGain::Matrix(m) => {
            st.advanced = true;
            egui::Grid::new("phi_matrix").num_columns(2).show(ui, |ui| {
                for (r, row) in m.iter_mut().enumerate() {
                    for (c, v) in row.iter_mut().enumerate() {
                        let before = *v;
                        let resp = ui
                            .add(
                                egui::DragValue::new(v)
                                    .speed(0.1)
                                    .prefix(format!("Φ{}{} ", r + 1, c + 1))
                                    .suffix(" N·s/m")
                                    .update_while_editing(false),
                            )
                            .on_hover_text(PHI_ENTRY.hover);
                        if resp.changed() && *v != before {
                            *note = PHI_ENTRY.accept(v);
                            changed |= *v != before;
                        }
                    }
                    ui.end_row();
                }
            });
        }
    }

    ui.add_space(4.0);
    ui.label("Joint damping c_i (C0 = ζ0 diag c)");
    for (i, c) in s.arm.joint_damping.iter_mut().enumerate() {
        changed |= param_slider(ui, &joint_damping(i), c, note);
    }
    show_note(ui, note);
    if ui
        .button("Reset gains to paper")
        .on_hover_text("κ = 10 N/m, ζ1 = 2.5, ζ0 = 0.5, Φ = 10 I, c of Table 2")
        .clicked()
    {
        let p = presets::paper();
        if s.gains != p.gains || s.arm.joint_damping != p.arm.joint_damping {
            s.gains = p.gains;
            s.arm.joint_damping = p.arm.joint_damping;
            changed = true;
        }
        st.advanced = matches!(s.gains.learning_gain, LearningGain::Matrix(_));
        st.note = None;
    }
    changed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_values_are_clamped_with_a_note() {
        let mut v = -3.0;
        let note = STIFFNESS.accept(&mut v).unwrap();
        assert_eq!(v, 1e-3);
        assert!(
            note.contains("κ stiffness") && note.contains("-3"),
            "{note}"
        );
        let mut ok = 25.0;
        assert!(STIFFNESS.accept(&mut ok).is_none());
        let mut nan = f64::NAN;
        assert!(LEARNING_GAIN.accept(&mut nan).is_some());
        assert!(nan.is_finite());
    }

    #[test]
    fn paper_values_are_inside_the_sliders() {
        let g = presets::paper().gains;
        assert!(STIFFNESS.slider.contains(&g.stiffness));
        assert!(DAMPING_RATIO.slider.contains(&g.damping_ratio));
        assert!(JOINT_DAMPING_SCALE.slider.contains(&g.joint_damping_scale));
        for (i, c) in presets::paper().arm.joint_damping.iter().enumerate() {
            assert!(joint_damping(i).slider.contains(c));
        }
    }
}
