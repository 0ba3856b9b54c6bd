//! The mode picker (the modes of [`crate::experiments::registry`], a row or a menu) and the
//! small widgets the modes' panels share: the rows of a summary grid, the buttons that learn one or ten trials
//! more, the row of gravity compensations.

use egui::RichText;

use crate::experiments::DynMode;
use crate::sim::mechanics::gravity::Compensation;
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

/// The width [points] of `text` as a button's label in `ui`.
fn text_width(ui: &egui::Ui, text: RichText) -> f32 {
    egui::WidgetText::from(text)
        .into_galley(
            ui,
            Some(egui::TextWrapMode::Extend),
            f32::INFINITY,
            egui::TextStyle::Button,
        )
        .size()
        .x
}

/// The width [points] the row of [`picker`] takes in `ui`.
pub fn picker_width(ui: &egui::Ui, modes: &[&'static dyn DynMode]) -> f32 {
    let sp = ui.spacing();
    let buttons: f32 = modes
        .iter()
        .map(|m| text_width(ui, RichText::new(m.label())) + 2.0 * sp.button_padding.x)
        .sum();
    text_width(ui, RichText::new("Experiment:").strong())
        + buttons
        + sp.item_spacing.x * modes.len() as f32
}

/// The modes as a menu (for a bar too narrow for [`picker`]'s row): a button with the
/// mode shown, opening the list; returns whether the mode changed.
pub fn picker_menu(ui: &mut egui::Ui, modes: &[&'static dyn DynMode], current: &mut usize) -> bool {
    let before = *current;
    let label = modes.get(*current).map_or("Experiment", |m| m.label());
    let width = modes
        .iter()
        .map(|m| text_width(ui, RichText::new(m.label())))
        .fold(0.0, f32::max);
    let r = egui::ComboBox::from_id_salt("mode_menu")
        .selected_text(label)
        .width(width + ui.spacing().icon_width + 2.0 * ui.spacing().button_padding.x)
        // Every mode in view (a phone's screen has room for them all).
        .height(ui.ctx().content_rect().height())
        .show_ui(ui, |ui| {
            for (i, m) in modes.iter().enumerate() {
                let item = ui
                    .selectable_value(current, i, m.label())
                    .on_hover_text(m.blurb());
                super::probe::record(ui.ctx(), &super::probe::mode_item(m.key()), item.rect);
            }
        });
    let button = r
        .response
        .on_hover_text("The experiment shown: tap to pick another");
    super::probe::record(ui.ctx(), super::probe::MODE_MENU, button.rect);
    *current != before
}

/// Step, run and reset as in Learning, for a mode that learns `trials` trials in one
/// deterministic run: learning one more re-runs the same trials and adds the next.
/// Keeps `trials` in 1 ..= `max`; returns whether it changed.
pub fn trial_steps(ui: &mut egui::Ui, trials: &mut usize, max: usize) -> bool {
    let now = *trials;
    let mut wanted = now;
    ui.horizontal(|ui| {
        let step = ui
            .button("Step one trial")
            .on_hover_text("Learn one more trial.");
        super::probe::record(ui.ctx(), super::probe::MAIN_ACTION, step.rect);
        if step.clicked() {
            wanted = now + 1;
        }
        if ui
            .button("Run 10 more")
            .on_hover_text("Learn ten more trials.")
            .clicked()
        {
            wanted = now + 10;
        }
        if ui
            .button("Reset")
            .on_hover_text("Back to the first trial (the signals it starts from).")
            .clicked()
        {
            wanted = 1;
        }
    });
    if wanted != now {
        *trials = wanted.clamp(1, max.max(1));
    }
    *trials != now
}

/// The gravity compensation of Section 6 (none, null-space, full) as a row of buttons;
/// returns whether it changed.
pub fn compensation_row(ui: &mut egui::Ui, c: &mut Compensation) -> bool {
    let before = *c;
    ui.horizontal(|ui| {
        ui.label("gravity compensation");
        for k in Compensation::ALL {
            if ui.selectable_label(*c == k, k.name()).clicked() {
                *c = k;
            }
        }
    });
    *c != before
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
