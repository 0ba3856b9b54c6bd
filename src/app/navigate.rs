//! Pan (drag), zoom (wheel or pinch, about the cursor) and fit (double-click) of a 2-D
//! canvas, and the world point under the pointer: shared by every mode's canvas.

use egui::{Pos2, Rect, Vec2};
use glam::Vec2 as GVec2;

use crate::render::{Camera2d, viewport_for_rect};

/// Pan (drag), zoom (wheel or pinch, about the cursor) and fit (double-click) of a canvas
/// in `rect`: updates `camera` (`None`: fitted by `fitted` every frame) and returns the
/// camera of this frame.
pub fn navigate(
    ui: &egui::Ui,
    resp: &egui::Response,
    rect: Rect,
    camera: &mut Option<Camera2d>,
    fitted: impl Fn(glam::UVec2) -> Camera2d,
) -> Camera2d {
    let ppp = ui.ctx().pixels_per_point();
    let viewport = viewport_for_rect(rect, ppp);
    if resp.double_clicked() {
        *camera = None;
        return fitted(viewport);
    }
    let mut cam = match *camera {
        Some(cam) => cam.with_viewport(viewport),
        None => fitted(viewport),
    };
    if resp.dragged() {
        let d = resp.drag_delta() * ppp;
        if d != Vec2::ZERO {
            cam.pan_by_pixels(GVec2::new(d.x, d.y));
            *camera = Some(cam);
        }
    }
    // Two fingers on the canvas: a pinch zooms about their middle (one finger drags).
    let touch = ui
        .input(|i| i.multi_touch())
        .filter(|t| rect.contains(t.center_pos));
    if resp.hovered() || touch.is_some() {
        let (scroll, pinch, pos) = ui.input(|i| {
            (
                i.smooth_scroll_delta.y,
                i.zoom_delta(),
                touch.map(|t| t.center_pos).or(i.pointer.hover_pos()),
            )
        });
        let factor = (scroll * 0.0025).exp() * pinch;
        if let Some(pos) = pos.filter(|_| (factor - 1.0).abs() > 1e-4) {
            cam.zoom_about(screen_px(rect, ppp, pos), factor);
            *camera = Some(cam);
        }
    }
    cam
}

/// A point in egui's logical coordinates → physical pixels from the top-left of `rect`
/// (the frame of [`Camera2d`]'s screen coordinates).
pub fn screen_px(rect: Rect, pixels_per_point: f32, pos: Pos2) -> GVec2 {
    GVec2::new(
        (pos.x - rect.min.x) * pixels_per_point,
        (pos.y - rect.min.y) * pixels_per_point,
    )
}

/// The world point [m] under `pos` (egui logical coordinates) on a canvas in `rect`
/// drawn with `camera`.
pub fn world_at(camera: &Camera2d, rect: Rect, pixels_per_point: f32, pos: Pos2) -> GVec2 {
    camera.screen_to_world(screen_px(rect, pixels_per_point, pos))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_click_maps_to_the_world_point_drawn_there() {
        let rect = Rect::from_min_size(Pos2::new(340.0, 30.0), Vec2::new(600.0, 400.0));
        for ppp in [1.0f32, 1.5, 2.0] {
            let vp = viewport_for_rect(rect, ppp);
            let cam = Camera2d::fit(GVec2::new(-0.2, 0.0), GVec2::new(0.4, 0.5), vp, 24.0);
            // The centre of the canvas shows the camera's centre.
            let w = world_at(&cam, rect, ppp, rect.center());
            assert!((w - cam.center).length() < 1e-5, "{w} vs {}", cam.center);
            // A world point drawn at a pixel is found again under that pixel.
            let p = GVec2::new(0.1, 0.3);
            let px = cam.world_to_screen(p);
            let pos = Pos2::new(rect.min.x + px.x / ppp, rect.min.y + px.y / ppp);
            assert!((world_at(&cam, rect, ppp, pos) - p).length() < 1e-5);
            // Up on the screen is up in the world.
            let above = world_at(&cam, rect, ppp, rect.center() - Vec2::new(0.0, 50.0));
            assert!(above.y > cam.center.y);
        }
    }
}
