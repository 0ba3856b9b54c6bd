//! The widgets every mode shares: numeric parameters with their accepted range
//! ([`Param`], [`param_slider`]), notes, short numbers and millimetres, the mode picker
//! ([`modes`]), the plots' layout, signal series and log axes ([`plot`]), the Reality
//! panel of the learning settings' world ([`reality`], shown by Learning and by modes
//! that run that world), the 3-D canvas's camera controls ([`orbit`]), and the probe
//! that tells the tests where widgets are ([`probe`]), the wide and narrow layouts' sizes and
//! touch style ([`layout`]). Each mode's own panels, summary and plots are in its app side
//! (`crate::app::modes`; Learning's in `crate::app::modes::learning`).

pub mod layout;
pub mod modes;
pub mod orbit;
pub mod plot;
pub mod probe;
pub mod reality;

use std::ops::RangeInclusive;

use egui::{Color32, SliderClamping};

/// Colour of notes about refused or clamped input, and of errors.
pub const WARN: Color32 = Color32::from_rgb(0xb0, 0x4a, 0x00);
pub const ERROR: Color32 = Color32::from_rgb(0xc0, 0x1c, 0x28);

/// A numeric setting: what its slider covers and what is accepted at all.
#[derive(Clone, Debug)]
pub struct Param {
    /// Label shown beside the slider (with the symbol of the paper).
    pub label: &'static str,
    /// Unit suffix of the value, e.g. " N/m" (empty for none).
    pub unit: &'static str,
    /// The slider's range (typed-in values may leave it within `accepted`).
    pub slider: RangeInclusive<f64>,
    /// Values outside are clamped into it, with a note.
    pub accepted: RangeInclusive<f64>,
    pub logarithmic: bool,
    pub hover: &'static str,
}

impl Param {
    /// Clamps `v` into the accepted range; returns the note to show when it had to.
    pub fn accept(&self, v: &mut f64) -> Option<String> {
        let (lo, hi) = (*self.accepted.start(), *self.accepted.end());
        if v.is_finite() && *v >= lo && *v <= hi {
            return None;
        }
        let was = *v;
        *v = if v.is_nan() { lo } else { v.clamp(lo, hi) };
        Some(format!(
            "{} = {}{} is outside {} … {}{}; set to {}{}",
            self.label,
            fmt_num(was),
            self.unit,
            fmt_num(lo),
            fmt_num(hi),
            self.unit,
            fmt_num(*v),
            self.unit
        ))
    }
}

/// A short number for notes.
pub fn fmt_num(v: f64) -> String {
    if v == 0.0 || (1e-3..1e5).contains(&v.abs()) {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        let s = format!("{v:.3e}");
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    }
}

/// A number as a widget shows it: egui's own digits, but short ([`fmt_num`]) where they
/// would be many (|v| ≥ 10⁶ or below 10⁻⁴): a value of 1e308 stays "1e308", and the panel
/// keeps its width.
pub fn widget_number(v: f64, decimals: std::ops::RangeInclusive<usize>) -> String {
    if v.is_finite() && v != 0.0 && !(1e-4..1e6).contains(&v.abs()) {
        fmt_num(v)
    } else {
        egui::emath::format_with_decimals_in_range(v, decimals)
    }
}

/// A drag value for a number of any size, shown by [`widget_number`].
pub fn number_drag(value: &mut f64) -> egui::DragValue<'_> {
    egui::DragValue::new(value).custom_formatter(widget_number)
}

/// A slider for `value` (typed-in values allowed beyond the slider, within `p.accepted`).
/// Returns whether the value changed; a clamping note goes to `note`.
pub fn param_slider(
    ui: &mut egui::Ui,
    p: &Param,
    value: &mut f64,
    note: &mut Option<String>,
) -> bool {
    slider_of(ui, p, value, note, false)
}

/// A [`param_slider`] for a count: whole numbers only.
pub fn count_slider(
    ui: &mut egui::Ui,
    p: &Param,
    value: &mut usize,
    note: &mut Option<String>,
) -> bool {
    let mut v = *value as f64;
    let changed = slider_of(ui, p, &mut v, note, true);
    let n = v.round().max(0.0) as usize;
    if changed && n != *value {
        *value = n;
        true
    } else {
        false
    }
}

fn slider_of(
    ui: &mut egui::Ui,
    p: &Param,
    value: &mut f64,
    note: &mut Option<String>,
    whole: bool,
) -> bool {
    let before = *value;
    let mut slider = egui::Slider::new(value, p.slider.clone())
        .custom_formatter(widget_number)
        .logarithmic(p.logarithmic)
        .clamping(SliderClamping::Never)
        .update_while_editing(false)
        .text(p.label);
    if !p.unit.is_empty() {
        slider = slider.suffix(p.unit);
    }
    if p.logarithmic {
        slider = slider.smallest_positive(*p.slider.start());
    }
    if whole {
        slider = slider.integer();
    }
    let r = ui.add(slider);
    let rail = egui::Rect::from_min_size(
        r.rect.min,
        egui::vec2(ui.spacing().slider_width, r.rect.height()),
    );
    probe::record(ui.ctx(), &probe::slider_name(p.label), rail);
    let r = if p.hover.is_empty() {
        r
    } else {
        r.on_hover_text(p.hover)
    };
    let mut changed = r.changed() && *value != before;
    if changed {
        *note = p.accept(value);
        changed = *value != before;
    }
    changed
}

/// An egui colour from a render colour (sRGB, straight alpha).
pub fn colour32(c: [f32; 4]) -> Color32 {
    let b = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    Color32::from_rgba_unmultiplied(b(c[0]), b(c[1]), b(c[2]), b(c[3]))
}

/// Shows a clamping note in the warning colour, if any.
pub fn show_note(ui: &mut egui::Ui, note: &Option<String>) {
    if let Some(n) = note {
        ui.colored_label(WARN, n);
    }
}

/// Millimetres with a sensible number of digits.
pub fn mm(metres: f64) -> String {
    let v = metres * 1e3;
    if !v.is_finite() {
        "–".into()
    } else if v >= 100.0 {
        format!("{v:.0} mm")
    } else if v >= 1.0 {
        format!("{v:.2} mm")
    } else if v >= 0.01 {
        format!("{v:.3} mm")
    } else {
        format!("{:.2} µm", v * 1e3)
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn huge_and_tiny_numbers_stay_short_in_widgets() {
        assert_eq!(widget_number(1e308, 0..=6), "1e308");
        assert!(widget_number(-1e300, 0..=6).len() < 10);
        assert!(widget_number(1e-9, 0..=6).len() < 10);
        for v in [0.0, 0.5, 10.0, 123.25, 99_999.0] {
            assert_eq!(
                widget_number(v, 0..=6),
                egui::emath::format_with_decimals_in_range(v, 0..=6)
            );
        }
    }

    use super::{fmt_num, mm, widget_number};

    #[test]
    fn short_numbers() {
        assert_eq!(fmt_num(0.0159), "0.0159");
        assert_eq!(fmt_num(10.0), "10");
        assert_eq!(fmt_num(1.7e-5), "1.7e-5");
        assert_eq!(fmt_num(3.1e-4), "3.1e-4");
        assert_eq!(fmt_num(-3.0), "-3");
        assert_eq!(fmt_num(2.5e6), "2.5e6");
    }

    #[test]
    fn millimetres() {
        assert_eq!(mm(0.0269), "26.90 mm");
        assert_eq!(mm(0.000_15), "0.150 mm");
        assert_eq!(mm(2e-6), "2.00 µm");
        assert_eq!(mm(f64::NAN), "–");
    }
}
