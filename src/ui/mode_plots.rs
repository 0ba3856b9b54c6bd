//! What the modes' plots share (egui_plot): plots side by side below the canvas, each
//! with a legend and axis labels.

use egui::{Color32, Vec2};
use egui_plot::{Legend, Plot};

/// The colour of reference curves.
pub const INK: Color32 = Color32::from_rgb(0x20, 0x20, 0x24);

/// Lays out `n` plots side by side, each drawn by `draw(ui, i)`.
pub fn side_by_side(ui: &mut egui::Ui, n: usize, mut draw: impl FnMut(&mut egui::Ui, usize)) {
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

/// A plot with a legend at the top right and axis labels.
pub fn plot(id: &str, x: &str, y: &str) -> Plot<'static> {
    Plot::new(id.to_string())
        .legend(Legend::default().position(egui_plot::Corner::RightTop))
        .x_axis_label(x.to_string())
        .y_axis_label(y.to_string())
        .y_axis_min_width(48.0)
}
