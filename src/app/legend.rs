//! Canvas legends: the translucent box behind them and rows of line samples with labels.

use egui::{Color32, FontId, Pos2, Rect, Stroke, Vec2};

use crate::app::job_mode_view::LegendRow;
use crate::ui::colour32;

/// The least width of a legend's box [points].
const MIN_WIDTH: f32 = 250.0;
/// Where a row's label starts, from the box's left edge [points].
const LABEL_X: f32 = 40.0;

/// The rows of a legend (line sample and label each), top left of `rect`; nothing when
/// there are none. A label longer than the canvas leaves room for wraps onto more lines.
pub fn paint_rows(ui: &egui::Ui, rect: Rect, rows: &[LegendRow]) {
    if rows.is_empty() {
        return;
    }
    let painter = ui.painter_at(rect);
    let font = FontId::proportional(12.0);
    let ink = Color32::from_gray(40);
    let origin = rect.min + Vec2::new(10.0, 10.0);
    let wrap = (rect.width() - 20.0 - LABEL_X - 8.0).max(60.0);
    let galleys: Vec<_> = rows
        .iter()
        .map(|(label, _, _)| painter.layout(label.clone(), font.clone(), ink, wrap))
        .collect();
    let text_w = galleys.iter().map(|g| g.size().x).fold(0.0, f32::max);
    let width = (LABEL_X + text_w + 8.0).max(MIN_WIDTH.min(rect.width() - 20.0));
    let height: f32 = galleys.iter().map(|g| g.size().y.max(16.0)).sum();
    legend_box(
        &painter,
        Rect::from_min_size(origin, Vec2::new(width, 10.0 + height)),
    );
    let mut top = origin.y + 5.0;
    for ((_, colour, dashed), galley) in rows.iter().zip(galleys) {
        let row_h = galley.size().y.max(16.0);
        // The sample line beside the label's first line.
        let y = top + 8.0;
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
        let at = Pos2::new(
            origin.x + LABEL_X,
            top + 8.0 - galley.rows.first().map_or(7.0, |r| r.height() / 2.0),
        );
        painter.galley(at, galley, ink);
        top += row_h;
    }
}

/// The rows of a legend as widgets (the narrow layout's, below the canvas): a line
/// sample and the label, which wraps.
pub fn rows_ui(ui: &mut egui::Ui, rows: &[LegendRow]) {
    // Rows of text, not controls: as high as their text.
    ui.spacing_mut().interact_size.y = 16.0;
    for (label, colour, dashed) in rows {
        ui.horizontal(|ui| {
            let (r, _) = ui.allocate_exact_size(Vec2::new(28.0, 14.0), egui::Sense::hover());
            let c = colour32(*colour);
            let y = r.center().y;
            if *dashed {
                let mut x = r.min.x;
                while x < r.max.x {
                    ui.painter().line_segment(
                        [Pos2::new(x, y), Pos2::new((x + 5.0).min(r.max.x), y)],
                        Stroke::new(2.0, c),
                    );
                    x += 8.0;
                }
            } else {
                ui.painter().line_segment(
                    [Pos2::new(r.min.x, y), Pos2::new(r.max.x, y)],
                    Stroke::new(2.5, c),
                );
            }
            ui.add(egui::Label::new(egui::RichText::new(label).small()).wrap());
        });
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
