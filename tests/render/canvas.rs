//! The window path: scenes painted through `CanvasCallback` inside egui-wgpu's own
//! renderer (as eframe does) must give exactly the offscreen pixels, wherever the
//! canvas sits on the screen, with several canvases in one frame, frame after frame.
//!
//! Run with `WGPU_BACKEND=vulkan`.
#![cfg(feature = "app")]

use std::sync::Arc;

use crate::common::synthetic::synthetic_scene;
use bernstein::render::extent;
use bernstein::render::readback::readback_texture;
use bernstein::render::{
    CanvasCallback, OFFSCREEN_FORMAT, OffscreenRenderer, Renderer, RendererConfig, Scene,
};
use egui::{Rect, pos2, vec2};
use glam::UVec2;
use image::RgbaImage;

const SCREEN: [u32; 2] = [512, 300];
const CLEAR: [u8; 4] = [255, 0, 255, 255];

/// Draw `canvases` (rectangle in points, scene) with egui-wgpu at `pixels_per_point`
/// into a fresh `SCREEN`-sized texture and read it back.
fn paint_frame(
    off: &OffscreenRenderer,
    egui_renderer: &mut egui_wgpu::Renderer,
    canvases: &[(Rect, Arc<Scene>)],
    pixels_per_point: f32,
) -> RgbaImage {
    let (device, queue) = (off.device(), off.queue());
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let primitives: Vec<egui::ClippedPrimitive> = canvases
        .iter()
        .map(|(rect, scene)| egui::ClippedPrimitive {
            clip_rect: *rect,
            primitive: egui::epaint::Primitive::Callback(CanvasCallback::paint_callback(
                *rect,
                pixels_per_point,
                scene.clone(),
            )),
        })
        .collect();
    let screen = egui_wgpu::ScreenDescriptor {
        size_in_pixels: SCREEN,
        pixels_per_point,
    };
    let (texture, view) = readback_texture(device, UVec2::from(SCREEN), "test screen");
    let mut encoder = device.create_command_encoder(&Default::default());
    let mut commands =
        egui_renderer.update_buffers(device, queue, &mut encoder, &primitives, &screen);
    {
        let c = |v: u8| f64::from(v) / 255.0;
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: c(CLEAR[0]),
                            g: c(CLEAR[1]),
                            b: c(CLEAR[2]),
                            a: c(CLEAR[3]),
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            })
            .forget_lifetime();
        egui_renderer.render(&mut pass, &primitives, &screen);
    }
    let row = SCREEN[0] * 4; // 2048, a multiple of COPY_BYTES_PER_ROW_ALIGNMENT
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("test readback"),
        size: u64::from(row * SCREEN[1]),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row),
                rows_per_image: None,
            },
        },
        extent(UVec2::from(SCREEN)),
    );
    commands.push(encoder.finish());
    queue.submit(commands);
    buffer
        .slice(..)
        .map_async(wgpu::MapMode::Read, |r| r.expect("map"));
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .expect("poll");
    if let Some(e) = pollster::block_on(scope.pop()) {
        panic!("wgpu: {e}");
    }
    let pixels = buffer
        .slice(..)
        .get_mapped_range()
        .expect("mapped")
        .to_vec();
    RgbaImage::from_raw(SCREEN[0], SCREEN[1], pixels).expect("size")
}

/// The canvas at (`x0`, `y0`) of `screen` shows `expected`: rasterising at a viewport
/// offset may round an edge pixel differently by a level or two, nothing more.
fn assert_region_matches(screen: &RgbaImage, x0: u32, y0: u32, expected: &RgbaImage) {
    let (mut max, mut differing) = (0u8, 0usize);
    for (x, y, p) in expected.enumerate_pixels() {
        let q = screen.get_pixel(x0 + x, y0 + y);
        let d = (0..4).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
        max = max.max(d);
        differing += usize::from(d > 0);
    }
    let total = expected.pixels().len();
    eprintln!("canvas at ({x0}, {y0}): {differing} of {total} pixels differ, by at most {max}");
    assert!(max <= 2, "canvas at ({x0}, {y0}): a pixel differs by {max}");
    assert!(
        differing * 100 <= total,
        "canvas at ({x0}, {y0}): {differing} pixels differ"
    );
}

#[test]
fn canvas_in_egui_matches_offscreen_pixels() {
    let mut off = OffscreenRenderer::new().expect("offscreen renderer");
    let mut egui_renderer = egui_wgpu::Renderer::new(
        off.device(),
        OFFSCREEN_FORMAT,
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    // What `render::register` does with eframe's render state.
    let renderer = Renderer::new(off.device(), RendererConfig::new(OFFSCREEN_FORMAT));
    egui_renderer.callback_resources.insert(renderer);

    // Two canvases at odd offsets, one at 1.5 pixels per point.
    let a = Arc::new(synthetic_scene(UVec2::new(200, 120), 3, 500));
    let b = Arc::new(synthetic_scene(UVec2::new(150, 90), 5, 800));
    let ppp = 1.5;
    let rect_a = Rect::from_min_size(pos2(14.0, 10.0), vec2(200.0, 120.0) / ppp);
    let rect_b = Rect::from_min_size(pos2(160.0, 100.0), vec2(150.0, 90.0) / ppp);
    let expected_a = off.render(&a).expect("render a");
    let expected_b = off.render(&b).expect("render b");

    for frame in 0..2 {
        let canvases = [(rect_a, a.clone()), (rect_b, b.clone())];
        let screen = paint_frame(&off, &mut egui_renderer, &canvases, ppp);
        assert_region_matches(&screen, 21, 15, &expected_a);
        assert_region_matches(&screen, 240, 150, &expected_b);
        // Nothing outside the canvases.
        assert_eq!(screen.get_pixel(20, 14).0, CLEAR, "frame {frame}");
        assert_eq!(screen.get_pixel(221, 135).0, CLEAR, "frame {frame}");
        assert_eq!(screen.get_pixel(511, 299).0, CLEAR, "frame {frame}");
    }
}
