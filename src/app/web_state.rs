//! In the browser only: keep the URL fragment in step with the settings (the shareable
//! state) and publish the app's state as JSON in `#app-state` every frame, for the page
//! and the browser test (frames, trials, κ, busy, where "Step one trial" and the κ slider
//! are, frame time, the mode, whether its run is done, the keys of the registry's
//! modes, where the Export menu is and its last note; the layout, the drawer, the
//! compact bar's main action, the canvas's zoom and the runs asked of the mode).

use super::BernsteinApp;
use super::page::{ema, mark, now_ms};
use crate::ui::probe;

fn rect_json(r: Option<egui::Rect>) -> String {
    r.map_or("null".into(), |r| {
        format!(
            "[{:.1},{:.1},{:.1},{:.1}]",
            r.min.x,
            r.min.y,
            r.width(),
            r.height()
        )
    })
}

impl BernsteinApp {
    pub(super) fn web_frame_start(&mut self) {
        self.web.started = now_ms();
    }

    pub(super) fn web_frame_end(&mut self, ctx: &egui::Context) {
        // Taken out while the rest of the app is read, put back at the end.
        let mut s = std::mem::take(&mut self.web);
        let learning = self.learning();
        let continuous = learning.has_queued() || learning.is_playing();
        let dt_ms = f64::from(ctx.input(|i| i.unstable_dt)) * 1e3;
        let mode = self.mode();
        let frag = self.link_fragment();
        let view = self.current_view();
        let mode_done = !view.is_busy() && view.has_result();
        let mode_error = view.error();
        let mode_timing = view
            .timing()
            .map_or("null".into(), |[w, c]| format!("[{w:.3},{c:.3}]"));
        let keys = self.mode_keys();
        // The canvas's zoom as drawn last (pixels per metre), and the 3-D view's (1 / its
        // distance), for the browser test's pinch.
        let zoom = view.export_scene().map(|s| s.camera.pixels_per_metre);
        let zoom3d = view
            .export_space_scene()
            .map(|s| 1.0 / s.camera.distance.max(1e-6));
        let json = {
            let cpu = now_ms() - s.started;
            s.cpu_ms = ema(s.cpu_ms, cpu);
            if continuous && dt_ms > 0.0 && dt_ms < 1000.0 {
                s.frame_ms = ema(s.frame_ms, dt_ms);
            }
            if frag != s.fragment {
                if let Some(h) = web_sys::window().and_then(|w| w.history().ok()) {
                    let _ = h.replace_state_with_url(
                        &wasm_bindgen::JsValue::NULL,
                        "",
                        Some(&format!("#{frag}")),
                    );
                }
                s.fragment = frag.clone();
            }
            format!(
                "{{\"frames\":{},\"trials\":{},\"kappa\":{},\"busy\":{},\"error\":{},\"step_button\":{},\"kappa_slider\":{},\"frame_ms\":{:.2},\"cpu_ms\":{:.2},\"hash\":\"#{}\",\"mode\":\"{}\",\"mode_done\":{},\"mode_error\":{},\"modes\":{:?},\"tour\":{},\"selected\":{},\"draw_button\":{},\"canvas\":{},\"curve\":\"{}\",\"open_file_button\":{},\"mode_canvas\":{},\"export_button\":{},\"export_settings\":{},\"export_png\":{},\"export_gif\":{},\"gif_progress\":{},\"export_note\":{},\"plant\":\"{}\",\"mode_timing\":{},\"export_menu\":{},\"export_asked\":{},\"png_busy\":{},\"narrow\":{},\"drawer\":{},\"drawer_button\":{},\"main_action\":{},\"mode_menu\":{},\"zoom\":{},\"zoom3d\":{},\"runs\":{},\"mode_items\":{{{}}}}}",
                self.frames(),
                learning.trial_count(),
                self.settings().gains.stiffness,
                learning.is_learning(),
                learning
                    .last_error()
                    .map_or("null".into(), |e| format!("{e:?}")),
                rect_json(probe::get(ctx, probe::STEP_BUTTON)),
                rect_json(probe::get(ctx, &probe::slider_name("κ stiffness"))),
                s.frame_ms,
                s.cpu_ms,
                frag,
                mode,
                mode_done,
                mode_error.map_or("null".into(), |e| format!("{e:?}")),
                keys,
                learning.is_touring(),
                learning.selected(),
                rect_json(probe::get(ctx, probe::DRAW_BUTTON)),
                rect_json(probe::get(ctx, probe::LEARNING_CANVAS)),
                self.settings().task.curve.kind_name(),
                rect_json(probe::get(ctx, probe::OPEN_FILE_BUTTON)),
                rect_json(probe::get(ctx, probe::MODE_CANVAS)),
                rect_json(probe::get(ctx, probe::EXPORT_BUTTON)),
                rect_json(probe::get(ctx, probe::EXPORT_SETTINGS)),
                rect_json(probe::get(ctx, probe::EXPORT_PNG)),
                rect_json(probe::get(ctx, probe::EXPORT_GIF)),
                self.export_ui()
                    .recording()
                    .map_or("null".into(), |g| format!("{:.3}", g.progress())),
                match &self.export_ui().note {
                    Some(Ok(n)) => format!("{n:?}"),
                    Some(Err(e)) => format!("{:?}", format!("error: {e}")),
                    None => "null".into(),
                },
                self.settings().plant.error,
                mode_timing,
                self.export_ui().menu_frames(ctx.cumulative_frame_nr()),
                self.export_ui().asked(),
                self.export_ui().rendering_png(),
                crate::ui::layout::is_narrow(ctx),
                self.drawer_open,
                rect_json(probe::get(ctx, probe::DRAWER_BUTTON)),
                rect_json(probe::get(ctx, probe::MAIN_ACTION)),
                rect_json(probe::get(ctx, probe::MODE_MENU)),
                zoom.map_or("null".into(), |z| format!("{z:.3}")),
                zoom3d.map_or("null".into(), |z| format!("{z:.5}")),
                view.runs(),
                keys.iter()
                    .filter_map(|k| probe::get(ctx, &probe::mode_item(k))
                        .map(|r| format!("\"{k}\":{}", rect_json(Some(r)))))
                    .collect::<Vec<_>>()
                    .join(","),
            )
        };
        self.web = s;
        if let Some(el) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.get_element_by_id("app-state"))
        {
            el.set_text_content(Some(&json));
        }
        mark("first_frame");
    }
}
