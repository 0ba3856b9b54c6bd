//! The whole app in egui_kittest with its wgpu renderer, as the UI tests drive it.

use bernstein::app::BernsteinApp;
use egui_kittest::Harness;

/// The harness's own wgpu state, with our canvas renderers registered in it (what
/// `BernsteinApp::new` does with eframe's).
pub fn render_state() -> egui_wgpu::RenderState {
    let render_state = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    bernstein::render::register(&render_state);
    render_state
}

/// `app` in a harness of `size` drawn with `render_state`'s device.
pub fn harness(
    size: [f32; 2],
    render_state: egui_wgpu::RenderState,
    app: BernsteinApp,
) -> Harness<'static, BernsteinApp> {
    Harness::builder()
        .with_size(size)
        .with_theme(egui::Theme::Light)
        .with_max_steps(50)
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            render_state,
        ))
        .build_ui_state(
            |ui, app: &mut BernsteinApp| {
                // The app lays out the whole window, as under eframe: give it a root `Ui`
                // over the full screen instead of the harness's framed one.
                let ctx = ui.ctx().clone();
                let mut root = egui::Ui::new(
                    ctx.clone(),
                    egui::Id::unique("app_root"),
                    egui::UiBuilder::new()
                        .layer_id(egui::LayerId::background())
                        .max_rect(ctx.content_rect()),
                );
                app.frame(&mut root);
            },
            app,
        )
}

/// Steps frames until the app has nothing queued (at most `max` frames).
pub fn settle(h: &mut Harness<'_, BernsteinApp>, max: usize) {
    for _ in 0..max {
        h.step();
        if !h.state().is_busy() {
            break;
        }
    }
    assert!(!h.state().is_busy(), "still busy after {max} frames");
    h.run_steps(3);
}

/// Steps frames until the shown mode has a result or an error (at most `max` frames).
pub fn settle_mode(h: &mut Harness<'_, BernsteinApp>, max: usize) {
    for _ in 0..max {
        h.step();
        let v = h.state().current_view();
        if !v.is_busy() && (v.has_result() || v.error().is_some()) {
            h.run_steps(2);
            return;
        }
    }
    panic!("no result of {:?} after {max} frames", h.state().mode());
}
