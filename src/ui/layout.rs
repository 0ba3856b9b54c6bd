//! The two layouts of the app, chosen by the size egui gives it (no separate page): wide
//! (a desktop's or a landscape tablet's window: the panel on the left, the canvas, the
//! plots below) and narrow (a phone, a portrait tablet, a landscape phone: the canvas first,
//! a compact bar of controls, the plots, the full panel in a drawer). What the narrow
//! layout changes in the widgets: touch targets at least [`TOUCH_TARGET`] high, no text
//! under [`MIN_TEXT`], plots that do not take a drag (it scrolls the page of plots).

use egui::{Rect, Style, TextStyle, Vec2};

/// Narrower than this [points]: the narrow layout (a portrait tablet is 820 wide).
pub const NARROW_BELOW: f32 = 900.0;
/// Lower than this [points]: the narrow layout too (a landscape phone is 390 high).
pub const SHORT_BELOW: f32 = 500.0;
/// The least height of a control in the narrow layout [points] (a thumb's).
pub const TOUCH_TARGET: f32 = 40.0;
/// The smallest text of the narrow layout [points].
pub const MIN_TEXT: f32 = 11.0;

/// Whether a window of `size` [points] gets the narrow layout.
pub fn is_narrow_size(size: Vec2) -> bool {
    size.x < NARROW_BELOW || size.y < SHORT_BELOW
}

fn narrow_id() -> egui::Id {
    egui::Id::unique("bernstein_narrow_layout")
}

/// Notes for the widgets of this frame whether the layout is the narrow one (the frame
/// calls it before any widget).
pub fn set_narrow(ctx: &egui::Context, narrow: bool) {
    ctx.data_mut(|d| d.insert_temp(narrow_id(), narrow));
}

/// Whether this frame's layout is the narrow one.
pub fn is_narrow(ctx: &egui::Context) -> bool {
    ctx.data(|d| d.get_temp(narrow_id())).unwrap_or(false)
}

/// `wide` made for fingers: controls at least [`TOUCH_TARGET`] high with room around
/// them, sliders with a larger handle, text at least [`MIN_TEXT`].
pub fn touch_style(wide: &Style) -> Style {
    let mut s = wide.clone();
    let sp = &mut s.spacing;
    sp.interact_size.y = TOUCH_TARGET;
    sp.item_spacing = Vec2::new(8.0, 6.0);
    sp.button_padding = Vec2::new(10.0, 6.0);
    sp.icon_width = 22.0;
    sp.icon_width_inner = 12.0;
    sp.icon_spacing = 6.0;
    sp.slider_rail_height = 10.0;
    sp.combo_height = 400.0;
    // A popup's first pass is sized within this: a menu of every mode is taller than 400.
    sp.default_area_size = Vec2::new(600.0, 900.0);
    sp.scroll.bar_width = 8.0;
    for (style, font) in s.text_styles.iter_mut() {
        let least = match style {
            TextStyle::Small => 12.0,
            TextStyle::Heading => 20.0,
            TextStyle::Monospace => 13.0,
            _ => 14.0,
        };
        font.size = font.size.max(least).max(MIN_TEXT);
    }
    s
}

/// A canvas shared by a 3-D view and the 2-D scene (handwriting, the arm): side by side,
/// the 3-D view on the left (62 %), in a wide `rect`; one above the other, the 3-D view on
/// top (55 %), in a tall one (a phone's). Paints the line between them; returns the 3-D
/// view's part, the 2-D scene's and whether they are stacked.
pub fn split_canvas(ui: &egui::Ui, rect: Rect) -> (Rect, Rect, bool) {
    let line = egui::Stroke::new(1.0, egui::Color32::from_gray(200));
    if rect.width() < 1.1 * rect.height() {
        let split = rect.min.y + (0.55 * rect.height()).round();
        ui.painter().hline(rect.x_range(), split, line);
        (
            Rect::from_min_max(rect.min, egui::pos2(rect.max.x, split)),
            Rect::from_min_max(egui::pos2(rect.min.x, split + 1.0), rect.max),
            true,
        )
    } else {
        let split = rect.min.x + (0.62 * rect.width()).round();
        ui.painter().vline(split, rect.y_range(), line);
        (
            Rect::from_min_max(rect.min, egui::pos2(split, rect.max.y)),
            Rect::from_min_max(egui::pos2(split + 1.0, rect.min.y), rect.max),
            false,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phones_and_portrait_tablets_are_narrow_and_laptops_wide() {
        for size in [[390.0, 844.0], [844.0, 390.0], [820.0, 1180.0]] {
            assert!(is_narrow_size(Vec2::from(size)), "{size:?}");
        }
        for size in [[1280.0, 720.0], [1100.0, 720.0], [1180.0, 820.0]] {
            assert!(!is_narrow_size(Vec2::from(size)), "{size:?}");
        }
    }

    #[test]
    fn the_touch_style_has_thumb_sized_controls_and_legible_text() {
        let s = touch_style(&Style::default());
        assert!(s.spacing.interact_size.y >= TOUCH_TARGET);
        for (style, font) in &s.text_styles {
            assert!(font.size >= MIN_TEXT, "{style:?}: {}", font.size);
        }
        // The wide style's small text is under the least: the touch style changes it.
        assert!(Style::default().text_styles[&TextStyle::Small].size < MIN_TEXT);
    }
}
