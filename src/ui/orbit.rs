//! The 3-D canvas's camera controls, shared by the modes that have one (handwriting, the
//! arm): drag orbits, right-, middle- or shift-drag pans, the wheel or a pinch zooms, a double-click
//! goes back to the first view.

use egui::{Rect, Sense};
use glam::{UVec2, Vec2};

use crate::render::space::OrbitCamera;

/// Handles the pointer over `rect` (widget `id`): `moved` is the camera once the user has
/// moved it (`None`: `fitted`, the first view; a double-click clears it). Returns the
/// camera to draw with, at `viewport`.
pub fn controls(
    ui: &mut egui::Ui,
    rect: Rect,
    id: egui::Id,
    moved: &mut Option<OrbitCamera>,
    fitted: OrbitCamera,
    viewport: UVec2,
) -> OrbitCamera {
    let ppp = ui.ctx().pixels_per_point();
    let mut camera = moved.unwrap_or(fitted).with_viewport(viewport);
    let resp = ui.interact(rect, id, Sense::click_and_drag());
    if resp.double_clicked() {
        *moved = None;
        camera = fitted;
    } else if resp.dragged() {
        let delta = resp.drag_delta() * ppp;
        let delta = Vec2::new(delta.x, delta.y);
        let pan = resp.dragged_by(egui::PointerButton::Secondary)
            || resp.dragged_by(egui::PointerButton::Middle)
            || ui.input(|i| i.modifiers.shift);
        if pan {
            camera.pan(delta);
        } else {
            camera.orbit(delta);
        }
        *moved = Some(camera);
    }
    // Two fingers over the view: a pinch zooms (one finger orbits).
    let touch = ui
        .input(|i| i.multi_touch())
        .filter(|t| rect.contains(t.center_pos));
    if resp.hovered() || touch.is_some() {
        let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
        let factor = (scroll / 200.0).exp() * pinch;
        if (factor - 1.0).abs() > 1e-4 {
            camera.zoom(factor);
            *moved = Some(camera);
        }
    }
    camera.with_viewport(viewport)
}
