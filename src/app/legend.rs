//! Canvas legends: the translucent box behind them and rows of line samples with labels.

use egui::{Align2, Color32, FontId, Pos2, Rect, Stroke, Vec2};

use crate::app::job_mode_view::LegendRow;
use crate::ui::colour32;

/// The rows of a legend (line sample and label each), top left of `rect`; nothing when
/// there are none.
pub fn paint_rows(ui: &egui::Ui, rect: Rect, rows: &[LegendRow]) {
    if rows.is_empty() {
        return;
    }
    let painter = ui.painter_at(rect);
    let font = FontId::proportional(12.0);
    let origin = rect.min + Vec2::new(10.0, 10.0);
    let bg = Rect::from_min_size(origin, Vec2::new(250.0, 10.0 + 16.0 * rows.len() as f32));
    legend_box(&painter, bg);
    for (k, (label, colour, dashed)) in rows.iter().enumerate() {
        let y = origin.y + 5.0 + 16.0 * k as f32 + 6.0;
        let x0 = origin.x + 8.0;
        let c = colour32(*colour);
        if *dashed {
            let mut x = x0;
            while x < x0 + 24.0 {
                painter.line_segment(
                    [Pos2::new(x, y), Pos2::new((x + 5.0).min(x0 + 24.0), y)],
                    Stroke::new(2.0, c),
                );
                x += 8.0;
            }
        } else {
            painter.line_segment(
                [Pos2::new(x0, y), Pos2::new(x0 + 24.0, y)],
                Stroke::new(2.5, c),
            );
        }
        painter.text(
            Pos2::new(x0 + 32.0, y),
            Align2::LEFT_CENTER,
            label,
            font.clone(),
            Color32::from_gray(40),
        );
    }
}

/// The translucent box behind a canvas legend.
pub fn legend_box(painter: &egui::Painter, rect: Rect) {
    painter.rect_filled(
        rect,
        4.0,
        Color32::from_rgba_unmultiplied(255, 255, 255, 215),
    );
    painter.rect_stroke(
        rect,
        4.0,
        Stroke::new(1.0, Color32::from_gray(200)),
        egui::StrokeKind::Inside,
    );
}
