//! The gain map on the canvas: where each cell lies (the map is W × H "metres" of the
//! canvas's world, log axes in log values), the scene our renderer draws, and the numbers
//! written over it.

use egui::{Align2, Color32, FontId, Pos2};
use glam::Vec2;

use crate::experiments::sweep::cell::Verdict;
use crate::experiments::sweep::colour::{self, FAILED, INK, Range, cell_colour, contour};
use crate::experiments::sweep::grid::Axis;
use crate::experiments::sweep::png::{number as tick_label, tick_fractions};
use crate::experiments::sweep::{Metric, SweepOutcome, SweepParams};
use crate::render::{Marker, Polyline, Rgba, Scene};
use crate::sim::task::presets;
use crate::view::modes::empty_scene;

/// The map's size on the canvas [m of the canvas's world]: W × H.
pub const W: f64 = 0.4;
pub const H: f64 = 0.3;
/// The colour bar: its left edge and width.
pub const BAR_X: f64 = W + 0.025;
pub const BAR_W: f64 = 0.018;

pub fn rgba(c: [f32; 3]) -> Rgba {
    [c[0], c[1], c[2], 1.0]
}

/// The world point of grid point (gx, gy) (grid units: cell (ix, iy) is [ix, ix+1] × [iy, iy+1]).
fn world(p: &SweepParams, gx: f64, gy: f64) -> Vec2 {
    Vec2::new(
        (gx / p.x.count as f64 * W) as f32,
        (gy / p.y.count as f64 * H) as f32,
    )
}

/// The cell under world point `p`, if any.
pub fn cell_at(params: &SweepParams, p: [f64; 2]) -> Option<(usize, usize)> {
    let (fx, fy) = (p[0] / W, p[1] / H);
    if !((0.0..1.0).contains(&fx) && (0.0..1.0).contains(&fy)) {
        return None;
    }
    Some((
        (fx * params.x.count as f64) as usize,
        (fy * params.y.count as f64) as usize,
    ))
}

/// The centre of cell (ix, iy) in world coordinates.
pub fn cell_centre(params: &SweepParams, ix: usize, iy: usize) -> [f64; 2] {
    let c = world(params, ix as f64 + 0.5, iy as f64 + 0.5);
    [f64::from(c.x), f64::from(c.y)]
}

/// The map: a band per cell, failed cells hatched, the threshold contour, ticks, the
/// paper's setting and the colour bar.
pub fn map_scene(o: &SweepOutcome, metric: Metric) -> Scene {
    let p = &o.params;
    let mut scene = empty_scene();
    scene.grid = None;
    let range = Range::of(o, metric);
    let (nx, ny) = (p.x.count, p.y.count);
    let cell_h = (H / ny as f64) as f32;
    for iy in 0..ny {
        for ix in 0..nx {
            let c = o.cell(ix, iy);
            let colour = cell_colour(metric, &range, c);
            let y = iy as f64 + 0.5;
            scene.polylines.push(Polyline::band(
                world(p, ix as f64, y),
                world(p, (ix + 1) as f64, y),
                rgba(colour),
                cell_h,
            ));
            if colour == FAILED {
                let (a, b) = (
                    world(p, ix as f64, iy as f64),
                    world(p, (ix + 1) as f64, (iy + 1) as f64),
                );
                scene
                    .polylines
                    .push(Polyline::new(vec![a, b], [0.25, 0.0, 0.0, 0.8], 1.2));
            }
        }
    }
    // A white dot where the error grew before it fell (transient growth).
    for c in o.cells.iter().flatten() {
        if c.verdict() == Verdict::TransientGrowth {
            let at = world(p, c.ix as f64 + 0.5, c.iy as f64 + 0.5);
            scene.markers.push(Marker::disc(at, 2.5, [1.0; 4]));
        }
    }
    for [a, b] in contour(o) {
        scene.polylines.push(Polyline::new(
            vec![world(p, a[0], a[1]), world(p, b[0], b[1])],
            rgba(INK),
            2.5,
        ));
    }
    // A frame and the ticks.
    let frame = [(0.0, 0.0), (W, 0.0), (W, H), (0.0, H), (0.0, 0.0)];
    scene.polylines.push(Polyline::new(
        frame
            .iter()
            .map(|&(x, y)| Vec2::new(x as f32, y as f32))
            .collect(),
        [0.3, 0.3, 0.3, 1.0],
        1.0,
    ));
    for f in tick_fractions(&p.x) {
        let x = (f * W) as f32;
        scene.polylines.push(Polyline::new(
            vec![Vec2::new(x, 0.0), Vec2::new(x, -0.008)],
            rgba(INK),
            1.2,
        ));
    }
    for f in tick_fractions(&p.y) {
        let y = (f * H) as f32;
        scene.polylines.push(Polyline::new(
            vec![Vec2::new(0.0, y), Vec2::new(-0.008, y)],
            rgba(INK),
            1.2,
        ));
    }
    // The colour bar, low at the bottom.
    let steps = 64;
    let band_h = (H / f64::from(steps)) as f32;
    for i in 0..steps {
        let f = (f64::from(i) + 0.5) / f64::from(steps);
        let y = (f * H) as f32;
        scene.polylines.push(Polyline::band(
            Vec2::new(BAR_X as f32, y),
            Vec2::new((BAR_X + BAR_W) as f32, y),
            rgba(colour::scale(f)),
            band_h * 1.02,
        ));
    }
    for t in range.ticks() {
        let y = (range.fraction(t) * H) as f32;
        let x = (BAR_X + BAR_W) as f32;
        scene.polylines.push(Polyline::new(
            vec![Vec2::new(x, y), Vec2::new(x + 0.006, y)],
            rgba(INK),
            1.2,
        ));
    }
    // The paper's setting (κ = 10, Φ = 10, ζ1 = 2.5 …) where it is on the map.
    let paper = presets::paper();
    let (fx, fy) = (
        p.x.fraction(p.x.param.get(&paper)),
        p.y.fraction(p.y.param.get(&paper)),
    );
    if (0.0..=1.0).contains(&fx) && (0.0..=1.0).contains(&fy) {
        let at = Vec2::new((fx * W) as f32, (fy * H) as f32);
        scene.markers.push(Marker::ring(at, 9.0, [1.0; 4], 2.5));
        scene.markers.push(Marker::ring(at, 11.5, rgba(INK), 1.2));
    }
    // Room for the numbers of the overlay.
    for corner in [
        Vec2::new(-0.07, -0.06),
        Vec2::new((BAR_X + 0.09) as f32, (H + 0.03) as f32),
    ] {
        scene.markers.push(Marker::ring(corner, 1.0, [0.0; 4], 0.0));
    }
    scene
}

/// The values at the ticks of an axis.
fn tick_values(a: &Axis) -> Vec<(f64, f64)> {
    tick_fractions(a)
        .into_iter()
        .map(|f| (f, a.at_fraction(f)))
        .collect()
}

/// The axes' numbers and titles and the colour bar's, over the map (`to_screen`: from the
/// canvas's world to the painter's coordinates).
pub fn overlay(
    painter: &egui::Painter,
    to_screen: &dyn Fn([f64; 2]) -> Pos2,
    o: &SweepOutcome,
    metric: Metric,
) {
    let p = &o.params;
    let font = FontId::proportional(12.0);
    let ink = Color32::from_gray(30);
    for (f, v) in tick_values(&p.x) {
        painter.text(
            to_screen([f * W, -0.012]),
            Align2::CENTER_TOP,
            tick_label(v),
            font.clone(),
            ink,
        );
    }
    for (f, v) in tick_values(&p.y) {
        painter.text(
            to_screen([-0.012, f * H]),
            Align2::RIGHT_CENTER,
            tick_label(v),
            font.clone(),
            ink,
        );
    }
    painter.text(
        to_screen([0.5 * W, -0.035]),
        Align2::CENTER_TOP,
        format!("{} ({})", p.x.param.label(), p.x.scale.name()),
        FontId::proportional(14.0),
        ink,
    );
    // The y axis's title, upright along the axis.
    let galley = painter.layout_no_wrap(
        format!("{} ({})", p.y.param.label(), p.y.scale.name()),
        FontId::proportional(14.0),
        ink,
    );
    let corner = to_screen([-0.06, 0.5 * H]) - 0.5 * galley.size();
    painter.add(
        egui::epaint::TextShape::new(corner, galley, ink)
            .with_angle_and_anchor(-std::f32::consts::FRAC_PI_2, Align2::CENTER_CENTER),
    );
    // The colour bar's numbers and title.
    let range = Range::of(o, metric);
    for t in range.ticks() {
        painter.text(
            to_screen([BAR_X + BAR_W + 0.009, range.fraction(t) * H]),
            Align2::LEFT_CENTER,
            tick_label(t),
            font.clone(),
            ink,
        );
    }
    // Moved left as far as it must to end inside the canvas (a phone's is narrow).
    let galley = painter.layout_no_wrap(metric.title().to_string(), font, ink);
    let at = to_screen([BAR_X, H + 0.012]);
    let x = at.x.min(painter.clip_rect().max.x - galley.size().x - 4.0);
    painter.galley(Pos2::new(x, at.y - galley.size().y), galley, ink);
}
