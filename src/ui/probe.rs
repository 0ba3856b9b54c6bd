//! Where some controls are on screen, for tests that drive the app from outside (the
//! browser test clicks "Step one trial" and drags the κ slider by these rectangles).
//! Recorded each frame in egui's temporary memory; costs a map insert per control. A
//! control not drawn in the last frame has no rectangle.

/// Records the rectangle of the control `name` for this frame.
pub fn record(ctx: &egui::Context, name: &str, rect: egui::Rect) {
    let pass = ctx.cumulative_pass_nr();
    ctx.data_mut(|d| d.insert_temp(egui::Id::unique(("probe", name)), (rect, pass)));
}

/// The rectangle of the control `name` as recorded in this pass or the one before (a
/// control not drawn since, e.g. another mode's, has none).
pub fn get(ctx: &egui::Context, name: &str) -> Option<egui::Rect> {
    let pass = ctx.cumulative_pass_nr();
    ctx.data(|d| d.get_temp::<(egui::Rect, u64)>(egui::Id::unique(("probe", name))))
        .filter(|(_, at)| at + 1 >= pass)
        .map(|(r, _)| r)
}

/// Probe name of the "Step one trial" button.
pub const STEP_BUTTON: &str = "step_button";

/// Probe name of a parameter slider's rail (the draggable part), by its label.
pub fn slider_name(label: &str) -> String {
    format!("slider:{label}")
}

/// Probe name of the canvas of the modes other than Learning.
pub const MODE_CANVAS: &str = "mode_canvas";

/// Probe name of the learning canvas.
pub const LEARNING_CANVAS: &str = "learning_canvas";

/// Probe name of the web page's "Open a curve file…" button.
pub const OPEN_FILE_BUTTON: &str = "open_file_button";

/// Probe name of the learning canvas's Draw toggle.
pub const DRAW_BUTTON: &str = "draw_button";

/// The Export menu's button in the top bar.
pub const EXPORT_BUTTON: &str = "export_button";

/// The Export menu's "Settings TOML" item (while the menu is open).
pub const EXPORT_SETTINGS: &str = "export_settings";

/// The Export menu's "Canvas PNG 1×" item (while the menu is open).
pub const EXPORT_PNG: &str = "export_png";

/// The Export menu's "Record GIF" item (while the menu is open, in Learning).
pub const EXPORT_GIF: &str = "export_gif";

/// The narrow layout's button that opens the drawer with the full panel.
pub const DRAWER_BUTTON: &str = "drawer_button";

/// The main action of the narrow layout's compact bar of a mode other than Learning
/// (handwriting's "Step one trial", the variability's new cases), if it has one.
pub const MAIN_ACTION: &str = "main_action";

/// The mode picker's menu button (when the row of modes does not fit the top bar).
pub const MODE_MENU: &str = "mode_menu";

/// Probe name of the mode `key`'s item in the mode picker's menu (as last open).
pub fn mode_item(key: &str) -> String {
    format!("mode_item:{key}")
}
