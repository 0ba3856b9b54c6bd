//! A small vector plot for the figures: a frame in millimetres, linear or logarithmic
//! axes with ticks and labels, curves, a legend — written with the `svg` crate, text as
//! text.

use svg::node::element::{Group, Line, Polyline, Rectangle, Text};

use crate::render::Rgba;

/// Font size of tick labels and legends [mm].
/// The size of a figure [mm].
pub const SIZE_MM: [f64; 2] = [160.0, 110.0];

/// The frame of a figure's one plot [mm]: left, top, width, height.
pub const FRAME: [f64; 4] = [20.0, 8.0, SIZE_MM[0] - 26.0, SIZE_MM[1] - 22.0];

/// A figure's SVG document: [`SIZE_MM`] on white, with `body`.
pub fn document(body: Group) -> String {
    let [w, h] = SIZE_MM;
    svg::Document::new()
        .set("width", format!("{w}mm"))
        .set("height", format!("{h}mm"))
        .set("viewBox", (0, 0, w, h))
        .add(
            Rectangle::new()
                .set("width", w)
                .set("height", h)
                .set("fill", "#ffffff"),
        )
        .add(body)
        .to_string()
}

const SMALL: f64 = 2.6;
/// Font size of axis labels [mm].
const LABEL: f64 = 3.0;

/// A length rounded to µm of the figure (compact files, same numbers every time).
pub fn r(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

/// `#rrggbb` of a colour.
pub fn hex(c: Rgba) -> String {
    let b = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    format!("#{:02x}{:02x}{:02x}", b(c[0]), b(c[1]), b(c[2]))
}

/// One axis: its range, whether logarithmic, its label.
#[derive(Debug, Clone)]
pub struct Axis {
    pub min: f64,
    pub max: f64,
    pub log: bool,
    pub label: String,
}

impl Axis {
    pub fn linear(min: f64, max: f64, label: &str) -> Self {
        let (min, max) = if max > min {
            (min, max)
        } else {
            (min - 1.0, min + 1.0)
        };
        Axis {
            min,
            max,
            log: false,
            label: label.into(),
        }
    }

    pub fn log(min: f64, max: f64, label: &str) -> Self {
        let lo = min.max(1e-300).log10().floor();
        let hi = max.max(min * 10.0).log10().ceil().max(lo + 1.0);
        Axis {
            min: 10f64.powf(lo),
            max: 10f64.powf(hi),
            log: true,
            label: label.into(),
        }
    }

    /// The axis over the finite values of `values`, with a margin (linear).
    pub fn fitted(values: impl Iterator<Item = f64>, label: &str, margin: f64) -> Self {
        let (lo, hi) = values
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        if !lo.is_finite() {
            return Axis::linear(0.0, 1.0, label);
        }
        let pad = (hi - lo).abs().max(1e-12) * margin;
        Axis::linear(lo - pad, hi + pad, label)
    }

    /// Where `v` falls, 0 at min and 1 at max.
    fn frac(&self, v: f64) -> f64 {
        if self.log {
            (v.max(1e-300).log10() - self.min.log10()) / (self.max.log10() - self.min.log10())
        } else {
            (v - self.min) / (self.max - self.min)
        }
    }

    /// Tick values and their labels.
    pub(crate) fn ticks(&self) -> Vec<(f64, String)> {
        if self.log {
            let (lo, hi) = (
                self.min.log10().round() as i32,
                self.max.log10().round() as i32,
            );
            return (lo..=hi)
                .map(|e| (10f64.powi(e), format!("1e{e}")))
                .collect();
        }
        let span = self.max - self.min;
        let raw = span / 5.0;
        let mag = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 2.5, 5.0, 10.0]
            .iter()
            .map(|m| m * mag)
            .find(|s| *s >= raw)
            .unwrap_or(10.0 * mag);
        let first = (self.min / step).ceil() as i64;
        let last = (self.max / step).floor() as i64;
        let digits = if step >= 1.0 {
            0
        } else {
            (-step.log10().floor()) as usize + 1
        };
        (first..=last)
            .map(|i| {
                let v = i as f64 * step;
                (v, format!("{:.*}", digits.min(6), v))
            })
            .collect()
    }
}

/// A plot area inside a figure, in mm from the figure's top left.
pub struct Plot {
    /// Left, top, width, height of the frame [mm].
    pub frame: [f64; 4],
    pub x: Axis,
    pub y: Axis,
    group: Group,
    legend: Vec<(String, Rgba, bool)>,
}

impl Plot {
    pub fn new(frame: [f64; 4], x: Axis, y: Axis) -> Self {
        Plot {
            frame,
            x,
            y,
            group: Group::new(),
            legend: Vec::new(),
        }
    }

    /// The point (x, y) of data space in mm.
    pub fn at(&self, x: f64, y: f64) -> (f64, f64) {
        let [l, t, w, h] = self.frame;
        (l + w * self.x.frac(x), t + h * (1.0 - self.y.frac(y)))
    }

    /// A curve through `points` (data space); `width` in mm, dashed or not; listed in the
    /// legend under `label` unless it is empty.
    pub fn curve(
        &mut self,
        points: &[(f64, f64)],
        colour: Rgba,
        width: f64,
        dashed: bool,
        label: &str,
    ) {
        let pts: String = points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite() && (!self.y.log || *y > 0.0))
            .map(|(x, y)| {
                let (px, py) = self.at(*x, *y);
                format!("{px:.3},{py:.3}")
            })
            .collect::<Vec<_>>()
            .join(" ");
        let mut line = Polyline::new()
            .set("points", pts)
            .set("fill", "none")
            .set("stroke", hex(colour))
            .set("stroke-opacity", f64::from(colour[3]))
            .set("stroke-width", width)
            .set("stroke-linejoin", "round");
        if dashed {
            line = line.set("stroke-dasharray", "1.6,1.0");
        }
        self.group = std::mem::take(&mut self.group).add(line);
        if !label.is_empty() {
            self.legend.push((label.to_string(), colour, dashed));
        }
    }

    /// A filled band between `lower` and `upper` (data space, same x), translucent.
    pub fn band(&mut self, lower: &[(f64, f64)], upper: &[(f64, f64)], colour: Rgba, opacity: f64) {
        let ok = |(x, y): &&(f64, f64)| x.is_finite() && y.is_finite() && (!self.y.log || *y > 0.0);
        let pts: Vec<String> = lower
            .iter()
            .filter(ok)
            .chain(upper.iter().rev().filter(ok))
            .map(|(x, y)| {
                let (px, py) = self.at(*x, *y);
                format!("{px:.3},{py:.3}")
            })
            .collect();
        if pts.len() < 3 {
            return;
        }
        let poly = svg::node::element::Polygon::new()
            .set("points", pts.join(" "))
            .set("fill", hex(colour))
            .set("fill-opacity", opacity)
            .set("stroke", "none");
        self.group = std::mem::take(&mut self.group).add(poly);
    }

    /// The plot as an SVG group: frame, ticks, labels, curves (clipped), legend.
    pub fn finish(self, clip_id: &str) -> Group {
        let [l, t, w, h] = self.frame;
        let ink = "#202024";
        let mut g = Group::new().add(
            svg::node::element::Definitions::new().add(
                svg::node::element::ClipPath::new().set("id", clip_id).add(
                    Rectangle::new()
                        .set("x", r(l))
                        .set("y", r(t))
                        .set("width", w)
                        .set("height", h),
                ),
            ),
        );
        g = g.add(
            Rectangle::new()
                .set("x", r(l))
                .set("y", r(t))
                .set("width", w)
                .set("height", h)
                .set("fill", "none")
                .set("stroke", ink)
                .set("stroke-width", 0.25),
        );
        for (v, label) in self.x.ticks() {
            let (px, _) = self.at(v, self.y.min);
            g = g.add(tick(px, t + h, px, t + h - 1.0)).add(text(
                px,
                t + h + 3.4,
                &label,
                SMALL,
                "middle",
            ));
        }
        for (v, label) in self.y.ticks() {
            let (_, py) = self.at(self.x.min, v);
            g = g
                .add(tick(l, py, l + 1.0, py))
                .add(text(l - 1.0, py + 0.9, &label, SMALL, "end"));
        }
        g = g.add(text(
            l + w / 2.0,
            t + h + 8.0,
            &self.x.label,
            LABEL,
            "middle",
        ));
        g = g.add(text(0.0, 0.0, &self.y.label, LABEL, "middle").set(
            "transform",
            format!("translate({:.3},{:.3}) rotate(-90)", l - 11.0, t + h / 2.0),
        ));
        g = g.add(self.group.set("clip-path", format!("url(#{clip_id})")));
        // Legend, top right inside the frame.
        let rows = self.legend.len() as f64;
        if rows > 0.0 {
            let lw = 4.0
                + self
                    .legend
                    .iter()
                    .map(|(s, _, _)| s.chars().count() as f64 * 1.45)
                    .fold(0.0, f64::max)
                + 8.0;
            let (x0, y0) = (l + w - lw - 1.5, t + 1.5);
            g = g.add(
                Rectangle::new()
                    .set("x", r(x0))
                    .set("y", r(y0))
                    .set("width", r(lw))
                    .set("height", r(1.5 + 3.6 * rows))
                    .set("fill", "#ffffff")
                    .set("fill-opacity", 0.85)
                    .set("stroke", "#c8c8c8")
                    .set("stroke-width", 0.2),
            );
            for (i, (label, colour, dashed)) in self.legend.iter().enumerate() {
                let y = y0 + 2.9 + 3.6 * i as f64;
                let mut line = Line::new()
                    .set("x1", r(x0 + 1.5))
                    .set("y1", r(y - 0.8))
                    .set("x2", r(x0 + 7.0))
                    .set("y2", r(y - 0.8))
                    .set("stroke", hex(*colour))
                    .set("stroke-width", 0.6);
                if *dashed {
                    line = line.set("stroke-dasharray", "1.2,0.8");
                }
                g = g.add(line).add(text(x0 + 8.5, y, label, SMALL, "start"));
            }
        }
        g
    }
}

fn tick(x1: f64, y1: f64, x2: f64, y2: f64) -> Line {
    Line::new()
        .set("x1", r(x1))
        .set("y1", r(y1))
        .set("x2", r(x2))
        .set("y2", r(y2))
        .set("stroke", "#202024")
        .set("stroke-width", 0.25)
}

/// A text label at (x, y) [mm].
pub fn text(x: f64, y: f64, s: &str, size: f64, anchor: &str) -> Text {
    Text::new(s)
        .set("x", r(x))
        .set("y", r(y))
        .set("font-family", "Ubuntu, DejaVu Sans, sans-serif")
        .set("font-size", size)
        .set("text-anchor", anchor)
        .set("fill", "#202024")
}
