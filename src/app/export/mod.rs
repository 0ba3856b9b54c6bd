//! The app's Export menu, for the mode shown: its canvas as PNG (1×, 2×, 4× the canvas
//! size, rendered by our renderer on the app's own GPU device and read back across
//! frames) or as SVG ([`crate::figures::scene_svg`]), its plots as the paper's figures
//! (where [`crate::figures`] draws them), its per-trial table as CSV, the settings as
//! preset TOML, and for Learning a GIF recording (progress and Cancel in the top bar).
//!
//! Natively the files go into the directory shown in the menu (default: the current
//! one), each path checked before the work and the file written atomically; in the
//! browser they are downloaded. The outcome is one line beside the menu.

mod gif;
pub mod save;

use image::RgbaImage;

pub use gif::{GifJob, GifPoll};
pub use save::Destination;

use super::mode_view::ModeView;
use crate::render::space::{SPACE_SAMPLES, SpaceRenderer, SpaceScene};
use crate::render::{PendingImage, Renderer, Scene};
use crate::sim::Settings;
use crate::ui;
use crate::view::record::RecordSpec;

/// The canvas scales offered.
pub const PNG_SCALES: [u32; 3] = [1, 2, 4];

/// The file of the GIF recording.
pub const GIF_FILE: &str = "bernstein-learning.gif";

/// The app's GPU device, shared with eframe (or a test's), and the renderer of exports.
pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    renderer: Option<Renderer>,
    space: Option<SpaceRenderer>,
}

impl Gpu {
    pub fn new(device: wgpu::Device, queue: wgpu::Queue) -> Self {
        Self {
            device,
            queue,
            renderer: None,
            space: None,
        }
    }

    fn renderer(&mut self) -> &mut Renderer {
        self.renderer.get_or_insert_with(|| {
            Renderer::new(&self.device, crate::render::readback::readback_config())
        })
    }

    /// Starts rendering `scene` and reading it back.
    pub fn start(&mut self, scene: &Scene) -> Result<PendingImage, String> {
        let (device, queue) = (self.device.clone(), self.queue.clone());
        PendingImage::start(&device, &queue, self.renderer(), scene).map_err(|e| e.to_string())
    }

    /// Starts rendering the 3-D `scene` (with the window's MSAA) and reading it back.
    pub fn start_space(&mut self, scene: &SpaceScene) -> Result<PendingImage, String> {
        let (device, queue) = (self.device.clone(), self.queue.clone());
        let space = self.space.get_or_insert_with(|| {
            SpaceRenderer::new(
                &device,
                crate::render::readback::readback_config(),
                SPACE_SAMPLES,
            )
        });
        PendingImage::start_space(&device, &queue, space, scene).map_err(|e| e.to_string())
    }
}

/// What a PNG export draws: the 2-D canvas or a mode's 3-D view.
enum Picture {
    Flat(Scene),
    Space(SpaceScene),
}

/// A canvas PNG on its way back from the GPU.
struct PngJob {
    file: String,
    pending: PendingImage,
}

/// What was asked of the menu this frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Export {
    /// The canvas as PNG at this multiple of its size.
    CanvasPng(u32),
    /// The mode's 3-D view as PNG at this multiple of its size.
    SpacePng(u32),
    CanvasSvg,
    /// A figure of the mode, by file name.
    Figure(String),
    Csv,
    /// Another table of the mode, by file name.
    Table(String),
    Settings,
    RecordGif,
    CancelGif,
}

/// The Export menu's state: where files go, the last note, the work in flight.
#[derive(Default)]
pub struct ExportUi {
    pub destination: Destination,
    /// The last export: what was written, or why not (one line).
    pub note: Option<Result<String, String>>,
    gpu: Option<Gpu>,
    png: Option<PngJob>,
    gif: Option<GifJob>,
    /// How many of the menu's items were acted on (for tests that drive the app from
    /// outside: a click that reached the app).
    asked: u64,
    /// The frame the menu opened in, while it is open; the frame it was last drawn in.
    menu_since: Option<u64>,
    menu_drawn: u64,
}

/// `scene` at `scale` × its size: the same view with `scale` × the pixels, every width,
/// radius and dash in pixels scaled with it (a high-DPI render of the same picture).
pub fn scaled(scene: &Scene, scale: u32) -> Scene {
    let s = scale.max(1) as f32;
    let mut out = scene.clone();
    out.camera.viewport = scene.camera.viewport * scale.max(1);
    out.camera.pixels_per_metre *= s;
    if let Some(g) = &mut out.grid {
        g.minor_width_px *= s;
        g.major_width_px *= s;
        g.axis_width_px *= s;
    }
    for l in &mut out.polylines {
        l.width_px *= s;
        if let Some(d) = &mut l.dash {
            d.on_px *= s;
            d.off_px *= s;
        }
    }
    for a in &mut out.arms {
        a.outline_width_px *= s;
    }
    for m in &mut out.markers {
        m.radius_px *= s;
        m.outline_width_px *= s;
    }
    out
}

/// An error as one line of the top bar.
fn one_line(e: &str) -> String {
    e.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The PNG file of an image.
pub fn png_bytes(image: &RgbaImage) -> Result<Vec<u8>, String> {
    let mut bytes = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, image::ImageFormat::Png)
        .map_err(|e| format!("cannot encode the PNG: {e}"))?;
    Ok(bytes.into_inner())
}

impl ExportUi {
    /// Gives the exports the app's GPU device (eframe's, or a test's).
    pub fn set_gpu(&mut self, gpu: Gpu) {
        self.gpu = Some(gpu);
    }

    /// Whether a PNG or a recording is in flight (keep repainting).
    pub fn is_busy(&self) -> bool {
        self.png.is_some() || self.gif.is_some()
    }

    /// The recording in flight, if any.
    pub fn recording(&self) -> Option<&GifJob> {
        self.gif.as_ref()
    }

    /// Whether a PNG is being rendered.
    pub fn rendering_png(&self) -> bool {
        self.png.is_some()
    }

    /// How many times an item of the menu was acted on.
    pub fn asked(&self) -> u64 {
        self.asked
    }

    /// For how many frames up to `frame` the menu has been drawn without a break (0: it
    /// is closed). Its first frame only sizes it: an item's place is known from the
    /// second.
    pub fn menu_frames(&self, frame: u64) -> u64 {
        match self.menu_since {
            Some(since) if self.menu_drawn == frame => frame - since + 1,
            _ => 0,
        }
    }

    fn done(&mut self, r: Result<String, String>) {
        self.note = Some(r.map_err(|e| one_line(&e)));
    }

    /// Every frame: takes what the GPU and the recording have finished.
    pub fn poll(&mut self) {
        if let Some(job) = &mut self.png
            && let Some(result) = job.pending.poll()
        {
            let file = job.file.clone();
            self.png = None;
            let r = result
                .map_err(|e| e.to_string())
                .and_then(|image| png_bytes(&image))
                .and_then(|bytes| self.destination.save(&file, &bytes));
            self.done(r);
        }
        if let Some(job) = &mut self.gif {
            #[cfg(not(target_arch = "wasm32"))]
            let polled = job.poll();
            #[cfg(target_arch = "wasm32")]
            let polled = match &mut self.gpu {
                Some(gpu) => {
                    let (device, queue) = (gpu.device.clone(), gpu.queue.clone());
                    job.poll(&device, &queue, gpu.renderer())
                }
                None => GifPoll::Done(Err("no GPU device: cannot record".into())),
            };
            if let GifPoll::Done(r) = polled {
                let file = job.file.clone();
                self.gif = None;
                let r = r.and_then(|bytes| self.destination.save(&file, &bytes));
                self.done(r);
            }
        }
    }

    /// Does what the menu asked, for the mode `view` on the learning settings `base`;
    /// `trials`: the trials learnt in Learning (what a recording shows).
    pub fn apply(&mut self, what: Export, view: &dyn ModeView, base: &Settings, trials: usize) {
        self.asked += 1;
        let r = match what {
            Export::CanvasPng(scale) => self.start_png(view, scale).map(|()| None),
            Export::SpacePng(scale) => self.start_space_png(view, scale).map(|()| None),
            Export::CanvasSvg => match view.export_scene() {
                Some(scene) => {
                    let file = format!("bernstein-{}-canvas.svg", view.mode().key());
                    let svg = crate::figures::scene_svg(&scene);
                    self.destination.save(&file, svg.as_bytes()).map(Some)
                }
                None => Err("the canvas has not been drawn yet".into()),
            },
            Export::Figure(file) => match view.export_figure(&file) {
                Some(svg) => self.destination.save(&file, svg.as_bytes()).map(Some),
                None => Err(format!("{file}: nothing to draw yet")),
            },
            Export::Csv => match view.export_csv() {
                Some((file, text)) => self.destination.save(&file, text().as_bytes()).map(Some),
                None => Err("no table to export yet".into()),
            },
            Export::Table(file) => match view.export_table(&file) {
                Some(text) => self.destination.save(&file, text.as_bytes()).map(Some),
                None => Err(format!("{file}: nothing to write yet")),
            },
            Export::Settings => view
                .export_settings(base)
                .and_then(|(file, text)| self.destination.save(&file, text.as_bytes()))
                .map(Some),
            Export::RecordGif => self.start_gif(base, trials).map(|()| None),
            Export::CancelGif => {
                if let Some(g) = &mut self.gif {
                    g.cancel();
                }
                Ok(None)
            }
        };
        match r {
            Ok(Some(note)) => self.done(Ok(note)),
            Ok(None) => {}
            Err(e) => self.done(Err(e)),
        }
    }

    fn start_png(&mut self, view: &dyn ModeView, scale: u32) -> Result<(), String> {
        let scene = view
            .export_scene()
            .ok_or("the canvas has not been drawn yet")?;
        let file = format!("bernstein-{}-canvas-{scale}x.png", view.mode().key());
        self.start_picture(file, Picture::Flat(scaled(&scene, scale)))
    }

    fn start_space_png(&mut self, view: &dyn ModeView, scale: u32) -> Result<(), String> {
        let scene = view
            .export_space_scene()
            .ok_or("the 3-D view has not been drawn yet")?;
        let file = format!("bernstein-{}-3d-{scale}x.png", view.mode().key());
        // The same view with `scale` × the pixels (ink widths are in metres).
        let mut scene = (*scene).clone();
        scene.camera.viewport *= scale.max(1);
        self.start_picture(file, Picture::Space(scene))
    }

    /// Renders `picture` into the PNG `file`: on the app's device, read back over the
    /// next frames, or (natively, without it) on a device of its own, waited for.
    fn start_picture(&mut self, file: String, picture: Picture) -> Result<(), String> {
        if self.png.is_some() {
            return Err("a PNG is being rendered; wait for it".into());
        }
        self.destination.check(&file)?;
        match &mut self.gpu {
            Some(gpu) => {
                let pending = match &picture {
                    Picture::Flat(scene) => gpu.start(scene)?,
                    Picture::Space(scene) => gpu.start_space(scene)?,
                };
                self.png = Some(PngJob { file, pending });
                Ok(())
            }
            None => {
                // E.g. a test without a renderer.
                #[cfg(not(target_arch = "wasm32"))]
                {
                    let mut r =
                        crate::render::OffscreenRenderer::new().map_err(|e| e.to_string())?;
                    let image = match &picture {
                        Picture::Flat(scene) => r.render(scene),
                        Picture::Space(scene) => r.render_space(scene),
                    }
                    .map_err(|e| e.to_string())?;
                    let note = self.destination.save(&file, &png_bytes(&image)?)?;
                    self.done(Ok(note));
                    Ok(())
                }
                #[cfg(target_arch = "wasm32")]
                Err("no GPU device: the picture cannot be rendered".into())
            }
        }
    }

    fn start_gif(&mut self, base: &Settings, trials: usize) -> Result<(), String> {
        if self.gif.is_some() {
            return Err("a recording is running".into());
        }
        self.destination.check(GIF_FILE)?;
        let spec = RecordSpec {
            trials: if trials == 0 { 10 } else { trials.min(200) },
            ..RecordSpec::default()
        };
        self.gif = Some(GifJob::start(base, spec, GIF_FILE.into())?);
        self.note = None;
        Ok(())
    }

    /// The width [points] [`ExportUi::bar`] takes in `ui` this frame, its note left out
    /// (the top bar makes room for the rest before it is drawn; the note is shortened to
    /// what is left).
    pub fn bar_width(&self, ui: &egui::Ui) -> f32 {
        let text = |t: &str, style: egui::TextStyle| {
            egui::WidgetText::from(t)
                .into_galley(ui, Some(egui::TextWrapMode::Extend), f32::INFINITY, style)
                .size()
                .x
        };
        let sp = ui.spacing();
        let mut w = text("Export", egui::TextStyle::Button) + 2.0 * sp.button_padding.x;
        if self.gif.is_some() {
            w += 120.0 + sp.item_spacing.x;
            w += text("Cancel recording", egui::TextStyle::Small) + sp.item_spacing.x + 8.0;
        }
        if self.png.is_some() {
            w += sp.interact_size.y + sp.item_spacing.x;
        }
        // The note is left out: it is shortened to the room left.
        w
    }

    /// The menu button, the recording's progress and the last note, in a row of the top
    /// bar; returns what was asked.
    pub fn bar(&mut self, ui: &mut egui::Ui, view: &dyn ModeView) -> Option<Export> {
        let mut asked = None;
        let frame = ui.ctx().cumulative_frame_nr();
        let mut drawn = false;
        // Clicks inside (the folder field) keep the menu open; an item closes it.
        let config = egui::containers::menu::MenuConfig::new()
            .close_behavior(egui::PopupCloseBehavior::CloseOnClickOutside);
        let (button, _) = egui::containers::menu::MenuButton::new("Export")
            .config(config)
            .ui(ui, |ui| {
                drawn = true;
                asked = self.menu(ui, view);
                if asked.is_some() {
                    ui.close();
                }
            });
        // (A frame may run the UI twice, the first pass only sizing a new popup.)
        if drawn {
            let goes_on = self.menu_since.is_some() && self.menu_drawn + 1 >= frame;
            if !goes_on {
                self.menu_since = Some(frame);
            }
            self.menu_drawn = frame;
        } else if self.menu_drawn != frame {
            self.menu_since = None;
        }
        ui::probe::record(ui.ctx(), ui::probe::EXPORT_BUTTON, button.rect);
        if let Some(job) = &self.gif {
            let p = job.progress() as f32;
            ui.add(
                egui::ProgressBar::new(p)
                    .desired_width(120.0)
                    .text(format!("GIF {:.0} %", 100.0 * p)),
            );
            if ui.small_button("Cancel recording").clicked() {
                asked = Some(Export::CancelGif);
            }
        }
        if self.png.is_some() {
            ui.spinner();
        }
        match &self.note {
            Some(Ok(n)) => {
                ui.add(egui::Label::new(egui::RichText::new(n).small()).truncate());
            }
            Some(Err(e)) => {
                ui.add(
                    egui::Label::new(egui::RichText::new(e).small().color(ui::ERROR)).truncate(),
                );
            }
            None => {}
        }
        asked
    }

    fn menu(&mut self, ui: &mut egui::Ui, view: &dyn ModeView) -> Option<Export> {
        let mut asked = None;
        #[cfg(not(target_arch = "wasm32"))]
        ui.horizontal(|ui| {
            ui.label("Folder:");
            ui.add(
                egui::TextEdit::singleline(&mut self.destination.dir)
                    .desired_width(200.0)
                    .hint_text("."),
            )
            .on_hover_text("Exported files are written into this directory");
        });
        #[cfg(target_arch = "wasm32")]
        ui.weak("Files are downloaded by the browser");
        ui.separator();
        let scene = view.export_scene();
        let size = scene.as_ref().map(|s| s.camera.viewport);
        ui.add_enabled_ui(scene.is_some(), |ui| {
            for scale in PNG_SCALES {
                let label = match size {
                    Some(v) => format!("Canvas PNG {scale}× ({}×{})", v.x * scale, v.y * scale),
                    None => format!("Canvas PNG {scale}×"),
                };
                let r = ui.add_enabled(self.png.is_none(), egui::Button::new(label));
                if scale == 1 {
                    ui::probe::record(ui.ctx(), ui::probe::EXPORT_PNG, r.rect);
                }
                if r.clicked() {
                    asked = Some(Export::CanvasPng(scale));
                }
            }
            if ui.button("Canvas SVG").clicked() {
                asked = Some(Export::CanvasSvg);
            }
        });
        if let Some(space) = view.export_space_scene() {
            let v = space.camera.viewport;
            for scale in [1, 2] {
                let label = format!("3-D view PNG {scale}× ({}×{})", v.x * scale, v.y * scale);
                if ui
                    .add_enabled(self.png.is_none(), egui::Button::new(label))
                    .clicked()
                {
                    asked = Some(Export::SpacePng(scale));
                }
            }
        }
        let figures = view.export_figures();
        if !figures.is_empty() {
            ui.separator();
            for f in figures {
                if ui
                    .button(format!("{} (SVG)", f.label))
                    .on_hover_text(&f.file)
                    .clicked()
                {
                    asked = Some(Export::Figure(f.file));
                }
            }
        }
        ui.separator();
        if view.export_csv().is_some() && ui.button("Trial CSV").clicked() {
            asked = Some(Export::Csv);
        }
        for t in view.export_tables() {
            if ui.button(&t.label).on_hover_text(&t.file).clicked() {
                asked = Some(Export::Table(t.file));
            }
        }
        let settings = ui
            .button("Settings TOML")
            .on_hover_text("A preset file that `bernstein run --config FILE` reads back");
        ui::probe::record(ui.ctx(), ui::probe::EXPORT_SETTINGS, settings.rect);
        if settings.clicked() {
            asked = Some(Export::Settings);
        }
        if view.mode().key() == crate::experiments::registry::default_key() {
            ui.separator();
            let recording = self.gif.is_some();
            let record = ui
                .add_enabled(!recording, egui::Button::new("Record GIF"))
                .on_hover_text("The arm writing the trials learnt so far (10 if none), 640×400");
            ui::probe::record(ui.ctx(), ui::probe::EXPORT_GIF, record.rect);
            if record.clicked() {
                asked = Some(Export::RecordGif);
            }
        }
        asked
    }
}
