//! The mode picker (the modes of [`crate::experiments::registry`]) and the small widgets the modes'
//! panels share: the rows of a summary grid.

use egui::RichText;

use crate::experiments::DynMode;
use crate::sim::tools::paths;

use super::fmt_num;

/// The row of mode buttons over `modes`; returns the index picked this frame, if it
/// changed.
pub fn picker(ui: &mut egui::Ui, modes: &[&'static dyn DynMode], current: &mut usize) -> bool {
    let before = *current;
    ui.horizontal(|ui| {
        ui.label(RichText::new("Experiment:").strong());
        for (i, m) in modes.iter().enumerate() {
            ui.selectable_value(current, i, m.label())
                .on_hover_text(m.blurb());
        }
    });
    *current != before
}

/// A "name value" row of the summary grid.
pub fn row(ui: &mut egui::Ui, name: &str, value: String) {
    ui.label(name);
    ui.label(RichText::new(value).monospace());
    ui.end_row();
}

/// A two-column striped grid of [`row`]s.
pub fn grid(ui: &mut egui::Ui, id: &str, body: impl FnOnce(&mut egui::Ui)) {
    egui::Grid::new(id)
        .num_columns(2)
        .spacing([12.0, 2.0])
        .striped(true)
        .show(ui, body);
}

/// Numbers with `digits` decimals, comma-separated.
pub fn list(v: &[f64], digits: usize) -> String {
    v.iter()
        .map(|x| format!("{x:.digits$}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The straightness of a path between its ends.
pub fn straightness(path: &[[f64; 2]]) -> f64 {
    match (path.first(), path.last()) {
        (Some(a), Some(b)) => paths::straightness(path, *a, *b),
        _ => f64::NAN,
    }
}

/// "x = …, y = … m" for notes.
pub fn point(p: [f64; 2]) -> String {
    format!("({}, {}) m", fmt_num(p[0]), fmt_num(p[1]))
}
