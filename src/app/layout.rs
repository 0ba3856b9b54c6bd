//! The frame's two layouts ([`crate::ui::layout`] says which one a size gets): wide, the
//! shown mode's controls on the left, its canvas in the middle, its plots below it; and
//! narrow (a phone, a portrait tablet, a landscape phone), the canvas first at full width
//! (on the left in landscape), a compact bar of the controls a visitor needs under it, the
//! plots and results below, and the full panel in a drawer opened from the top bar. The top
//! bar of both: the modes as a row of tabs when they fit beside the Export menu, else a menu.

use egui::{Align, Align2, Frame, Layout, Rect, UiBuilder, Vec2};

use super::export::Export;
use super::{BernsteinApp, share_link};
use crate::experiments::DynMode;
use crate::ui::{self, layout};

/// The drawer's widest [points] (a phone's leaves a strip of the canvas beside it).
const DRAWER_WIDTH: f32 = 420.0;
/// The strip of the page the drawer leaves uncovered on a phone [points].
const DRAWER_GAP: f32 = 40.0;
/// The portrait canvas's share of the height below the top bar.
const CANVAS_SHARE: f32 = 0.52;
/// The landscape canvas's share of the width.
const CANVAS_SHARE_LANDSCAPE: f32 = 0.58;

impl BernsteinApp {
    /// Chooses the layout for `ui`'s size and the style that goes with it (the touch
    /// style in the narrow layout, the app's own in the wide one); returns whether it is
    /// the narrow one.
    pub(super) fn choose_layout(&mut self, ui: &mut egui::Ui) -> bool {
        let ctx = ui.ctx().clone();
        let narrow = layout::is_narrow_size(ui.max_rect().size());
        layout::set_narrow(&ctx, narrow);
        match (narrow, self.wide_style.take()) {
            (true, None) => {
                let wide = ctx.global_style();
                let touch = layout::touch_style(&wide);
                ctx.set_global_style(touch.clone());
                ui.set_style(touch);
                self.wide_style = Some(wide);
            }
            (true, Some(wide)) => self.wide_style = Some(wide),
            (false, Some(wide)) => {
                ctx.set_global_style(wide.clone());
                ui.set_style(wide);
                self.drawer_open = false;
            }
            (false, None) => {}
        }
        narrow
    }

    /// The top bar: the drawer's button (narrow layout), the modes (a row when it fits,
    /// else a menu) and the Export menu with the recording's progress; returns what the
    /// Export menu was asked.
    pub(super) fn top_bar(
        &mut self,
        ui: &mut egui::Ui,
        panel_frame: Frame,
        narrow: bool,
    ) -> Option<Export> {
        let modes: Vec<&'static dyn DynMode> = self.views.iter().map(|v| v.mode()).collect();
        let mut asked = None;
        egui::Panel::top("mode_bar")
            .frame(panel_frame)
            .resizable(false)
            .show(ui, |ui| {
                ui.horizontal(|ui| {
                    if narrow {
                        let b = ui
                            .button("Settings")
                            .on_hover_text("The full panel: gains, reality, arm and task, …");
                        ui::probe::record(ui.ctx(), ui::probe::DRAWER_BUTTON, b.rect);
                        if b.clicked() {
                            self.drawer_open = !self.drawer_open;
                        }
                    }
                    let room = ui.available_width()
                        - self.export.bar_width(ui)
                        - 2.0 * ui.spacing().item_spacing.x
                        - 8.0;
                    // Each in a scope of its own id, so that the Export menu keeps its
                    // state when the modes change from a row to a menu.
                    let row = !narrow && ui::modes::picker_width(ui, &modes) <= room;
                    ui.push_id("modes", |ui| {
                        if row {
                            ui::modes::picker(ui, &modes, &mut self.current);
                        } else {
                            ui::modes::picker_menu(ui, &modes, &mut self.current);
                        }
                    });
                    ui.separator();
                    asked = ui
                        .push_id("export", |ui| {
                            self.export.bar(ui, self.views[self.current].as_ref())
                        })
                        .inner;
                });
            });
        asked
    }

    /// The wide layout: the controls on the left, the plots below, the canvas between.
    pub(super) fn wide_panels(&mut self, ui: &mut egui::Ui, panel_frame: Frame) {
        let view = &mut self.views[self.current];
        status_bar(ui, panel_frame, view.as_ref());
        let settings = &mut self.settings;
        egui::Panel::left("controls")
            .frame(panel_frame)
            .resizable(true)
            .default_size(340.0)
            .min_size(260.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .auto_shrink([false, false])
                    .show(ui, |ui| {
                        ui.heading(view.heading());
                        full_panel(ui, view.as_mut(), settings);
                    });
            });
        egui::Panel::bottom("plots")
            .frame(panel_frame)
            .resizable(true)
            .default_size(260.0)
            .min_size(120.0)
            .show(ui, |ui| view.plots(ui));
        egui::CentralPanel::no_frame().show(ui, |ui| view.canvas(ui));
    }

    /// The narrow layout: the canvas first, the compact bar, the plots and results in a
    /// column that scrolls; the drawer over them when it is open.
    pub(super) fn narrow_panels(&mut self, ui: &mut egui::Ui, panel_frame: Frame) {
        let view = &mut self.views[self.current];
        status_bar(ui, panel_frame, view.as_ref());
        egui::CentralPanel::no_frame().show(ui, |ui| {
            let full = ui.available_rect_before_wrap();
            let landscape = full.width() > 1.2 * full.height();
            let (canvas, column) = if landscape {
                let split = full.min.x + (CANVAS_SHARE_LANDSCAPE * full.width()).round();
                (
                    Rect::from_min_max(full.min, egui::pos2(split, full.max.y)),
                    Rect::from_min_max(egui::pos2(split, full.min.y), full.max),
                )
            } else {
                let h = (CANVAS_SHARE * full.height()).round().max(160.0);
                (
                    Rect::from_min_size(full.min, Vec2::new(full.width(), h)),
                    Rect::from_min_max(egui::pos2(full.min.x, full.min.y + h), full.max),
                )
            };
            ui.scope_builder(UiBuilder::new().max_rect(canvas), |ui| {
                ui.set_clip_rect(canvas);
                view.canvas(ui);
            });
            ui.scope_builder(
                UiBuilder::new()
                    .max_rect(column)
                    .layout(Layout::top_down(Align::Min)),
                |ui| {
                    ui.set_clip_rect(column);
                    panel_frame.show(ui, |ui| {
                        ui.horizontal_wrapped(|ui| view.compact(ui));
                        ui.separator();
                        egui::ScrollArea::vertical()
                            .id_salt("narrow_column")
                            .auto_shrink([false, false])
                            .show(ui, |ui| {
                                view.summary(ui);
                                view.plots(ui);
                            });
                    });
                },
            );
        });
        if self.drawer_open {
            self.drawer(ui.ctx());
        }
    }

    /// The drawer of the narrow layout: the full panel, from the left edge over the
    /// canvas; a tap beside it or on Close (or Escape) closes it.
    fn drawer(&mut self, ctx: &egui::Context) {
        let screen = ctx.content_rect();
        let width = (screen.width() - DRAWER_GAP).clamp(200.0, DRAWER_WIDTH);
        let id = egui::Id::unique("bernstein_drawer");
        let style = ctx.global_style();
        let view = &mut self.views[self.current];
        let settings = &mut self.settings;
        let mut close = false;
        let frame = Frame::side_top_panel(&style).inner_margin(egui::Margin::same(10));
        let shown = egui::Modal::new(id)
            .area(egui::Modal::default_area(id).anchor(Align2::LEFT_TOP, Vec2::ZERO))
            .frame(frame)
            .show(ctx, |ui| {
                let inner = width - 20.0;
                ui.set_width(inner);
                ui.set_height(screen.height() - 20.0);
                ui.spacing_mut().slider_width = (inner - 170.0).clamp(110.0, 240.0);
                ui.horizontal(|ui| {
                    ui.heading(view.heading());
                    ui.with_layout(Layout::right_to_left(Align::Center), |ui| {
                        close = ui.button("Close").clicked();
                    });
                });
                egui::ScrollArea::vertical()
                    .id_salt("drawer_scroll")
                    .auto_shrink([false, false])
                    .show(ui, |ui| full_panel(ui, view.as_mut(), settings));
            });
        // A tap beside the drawer (on the dimmed page) closes it: a press and its release
        // both beside it, read from the events (a touch's release is followed by the
        // pointer gone, in the same frame).
        let drawer = Rect::from_min_size(screen.min, Vec2::new(width, screen.height()));
        let mut beside = false;
        ctx.input(|i| {
            for e in &i.events {
                if let egui::Event::PointerButton {
                    pos,
                    button: egui::PointerButton::Primary,
                    pressed,
                    ..
                } = e
                {
                    let out = !drawer.contains(*pos);
                    if *pressed {
                        self.drawer_press_beside = out;
                    } else {
                        beside |= out && std::mem::take(&mut self.drawer_press_beside);
                    }
                }
            }
        });
        if close || beside || shown.should_close() {
            self.drawer_open = false;
        }
    }
}

/// The status bar at the bottom (both layouts).
fn status_bar(ui: &mut egui::Ui, panel_frame: Frame, view: &dyn super::mode_view::ModeView) {
    egui::Panel::bottom("status_bar")
        .frame(panel_frame)
        .resizable(false)
        .show(ui, |ui| view.status(ui));
}

/// The mode's blurb, "Copy link" and its panel (the left panel's and the drawer's).
fn full_panel(
    ui: &mut egui::Ui,
    view: &mut dyn super::mode_view::ModeView,
    settings: &mut crate::sim::Settings,
) {
    ui.label(egui::RichText::new(view.mode().blurb()).small());
    let copy = ui.small_button("Copy link").on_hover_text(
        "Copy a link that reopens the app with these settings \
         (web: the page URL; native: its # part)",
    );
    if copy.clicked() {
        let params = view.link_params();
        ui.ctx()
            .copy_text(share_link(settings, view.mode().key(), params.as_deref()));
    }
    ui.separator();
    view.panel(ui, settings);
}
