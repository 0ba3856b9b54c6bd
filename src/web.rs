//! The browser entry point (wasm32): reads the shared state from the URL fragment,
//! starts the same app as natively, on WebGPU where the browser has it and WebGL2
//! otherwise, and reports errors on the page.
//!
//! The simulation runs inside the page's frame loop, time-sliced by each mode's runner
//! (`experiments::runner::Runner::inline`): one trial of the paper's experiment costs a few milliseconds,
//! so one trial per frame keeps the page responsive without a Web Worker (which would
//! need a second wasm instance, shared memory headers on the server and a message
//! protocol, for no gain at this cost per trial).
//!
//! The fragment may name a mode (`&mode=reach`, see [`urlstate::mode_key`]).
//!
//! URL switches: `?backend=webgl` / `?backend=webgpu` force a backend; `?bench` times
//! the paper experiment in the page and prints the median to `#bench` and the console;
//! `?floor` runs, instead of the app, the smallest eframe app (one panel, one label)
//! repainting every frame, whose frame time is the floor this browser's rasteriser allows
//! (written to `#app-state` as `{"frames", "frame_ms"}`, measured as the app measures).

use wasm_bindgen::prelude::*;

use crate::app::page::{mark, now_ms};
use crate::app::{AppInit, BernsteinApp};
use crate::experiments::registry;
use crate::urlstate;

fn document() -> Option<web_sys::Document> {
    web_sys::window()?.document()
}

/// Shows a message in the page's overlay (`fail` in index.html), or logs it.
fn show_error(text: &str) {
    web_sys::console::error_1(&text.into());
    if let Some(w) = web_sys::window() {
        if let Ok(f) = js_sys::Reflect::get(&w, &"bernsteinFail".into()) {
            if let Some(f) = f.dyn_ref::<js_sys::Function>() {
                let _ = f.call1(&JsValue::NULL, &text.into());
            }
        }
    }
}

fn hide_overlay() {
    if let Some(el) = document().and_then(|d| d.get_element_by_id("overlay")) {
        let _ = el.set_attribute("class", "hidden");
    }
}

/// `?floor`: one panel, one label, a repaint every frame.
#[derive(Default)]
struct Floor {
    frames: u64,
    frame_ms: f64,
}

impl eframe::App for Floor {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let dt_ms = f64::from(ui.ctx().input(|i| i.unstable_dt)) * 1e3;
        if self.frames > 2 && dt_ms > 0.0 && dt_ms < 1000.0 {
            self.frame_ms = crate::app::page::ema(self.frame_ms, dt_ms);
        }
        self.frames += 1;
        egui::CentralPanel::default().show(ui, |ui| {
            ui.label("the floor: one panel, one label");
        });
        if let Some(el) = document().and_then(|d| d.get_element_by_id("app-state")) {
            el.set_text_content(Some(&format!(
                "{{\"frames\":{},\"frame_ms\":{:.2}}}",
                self.frames, self.frame_ms
            )));
        }
        ui.ctx().request_repaint();
    }
}

/// `?bench`: the paper experiment and the handwriting experiment on the table (ideal
/// signal + 10 trials each, as `bernstein bench`), median of `repeat` runs.
fn bench(repeat: usize) -> String {
    use crate::experiments::bench::{handwriting_experiment, paper_experiment, time_runs};
    let paper = time_runs(repeat, now_ms, || paper_experiment(10));
    let handwriting = time_runs(repeat, now_ms, || handwriting_experiment(10));
    match (paper, handwriting) {
        (Ok(p), Ok(h)) => format!(
            "paper experiment in the browser: median {:.2} ms per experiment ({repeat} runs)\n\
             handwriting experiment (table) in the browser: median {:.2} ms per experiment ({repeat} runs)",
            p.median, h.median
        ),
        (Err(e), _) | (_, Err(e)) => format!("bench failed: {e}"),
    }
}

#[wasm_bindgen(start)]
pub fn start() {
    mark("wasm_started");
    crate::experiments::clock::install(crate::app::page::now_ms);
    eframe::WebLogger::init(log::LevelFilter::Info).ok();
    std::panic::set_hook(Box::new(|info| {
        show_error(&format!(
            "Bernstein stopped with an internal error:\n{info}"
        ));
    }));
    let Some(window) = web_sys::window() else {
        return;
    };
    let location = window.location();
    let query = location.search().unwrap_or_default();
    let hash = location.hash().unwrap_or_default();
    let (settings, mut notes) = urlstate::from_fragment(&hash);
    let mode = match urlstate::mode_key(&hash) {
        Some(k) => registry::find(&k).map(|m| m.key()).or_else(|| {
            notes.push(format!(
                "unknown mode `{k}` in the link (known: {}); showing the learning experiment",
                registry::keys().join(", ")
            ));
            None
        }),
        None => None,
    };
    let params = urlstate::mode_params(&hash);
    let still = query.contains("still");

    if query.contains("bench") {
        let line = bench(10);
        log::info!("{line}");
        if let Some(el) = document().and_then(|d| d.get_element_by_id("bench")) {
            el.set_text_content(Some(&line));
        }
    }

    let Some(canvas) = document()
        .and_then(|d| d.get_element_by_id("the_canvas_id"))
        .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
    else {
        show_error("the page has no canvas `the_canvas_id`");
        return;
    };
    let mut opts = eframe::WebOptions::default();
    if let egui_wgpu::WgpuSetup::CreateNew(c) = &mut opts.wgpu_options.wgpu_setup {
        if query.contains("backend=webgl") {
            c.instance_descriptor.backends = wgpu::Backends::GL;
        } else if query.contains("backend=webgpu") {
            c.instance_descriptor.backends = wgpu::Backends::BROWSER_WEBGPU;
        }
    }
    if query.contains("floor") {
        wasm_bindgen_futures::spawn_local(async move {
            let result = eframe::WebRunner::new()
                .start(canvas, opts, Box::new(|_| Ok(Box::new(Floor::default()))))
                .await;
            match result {
                Ok(()) => hide_overlay(),
                Err(e) => show_error(&format!("the floor app could not start: {e:?}")),
            }
        });
        return;
    }
    wasm_bindgen_futures::spawn_local(async move {
        let mut init = AppInit::new(settings, false);
        init.notes = notes;
        // A first visit (no settings in the link) is greeted by the learning itself.
        init.greet = hash.trim_start_matches('#').is_empty()
            && !query.contains("notour")
            && !still
            && crate::app::page::tour_on_open();
        let result = eframe::WebRunner::new()
            .start(
                canvas,
                opts,
                Box::new(move |cc| {
                    mark("graphics_ready");
                    let mut app = BernsteinApp::new(cc, init);
                    mark("app_made");
                    if let Some(m) = mode {
                        app.set_mode(m);
                    }
                    if let Some(p) = &params
                        && !app.set_link_params(p)
                    {
                        log::warn!("the mode's parameters `{p}` in the link were not understood");
                    }
                    if still {
                        // Reproducible pictures: no animation, the arm at t = 1 s.
                        app.pause_at(1.0);
                    }
                    Ok(Box::new(app))
                }),
            )
            .await;
        match result {
            Ok(()) => hide_overlay(),
            Err(e) => show_error(&format!(
                "Bernstein could not start its graphics (WebGPU or WebGL2):\n{e:?}"
            )),
        }
    });
}
