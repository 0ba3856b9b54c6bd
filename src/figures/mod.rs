//! The paper's figures from a learning session, as vector SVG (sizes in mm, text as text,
//! our colours and legends) and as PNG at a chosen resolution (the SVG rasterised by
//! resvg with the app's own fonts, so the two always agree):
//!
//! * Fig. 5 — the endpoint paths of chosen trials against the target α, with the arm's
//!   postures at t = 0 and t = T of the last of them;
//! * Fig. 6 — v_k(t) against the ideal v_d(t) for the last chosen trial;
//! * Fig. 7 — v_x(t) over the chosen trials, converging to v_dx(t);
//! * error — the RMS and maximum endpoint error per trial (log scale);
//! * compare — the comparison's error against rollouts, log–log ([`compare_svg`]);
//!
//! and any canvas [`crate::render::Scene`] as SVG ([`scene_svg`]).

mod compare;
mod plot;
mod scene_svg;

use std::sync::Arc;

use nalgebra::SVector;
use svg::node::element::{Circle, Group, Polyline};

use crate::experiments::compare::{CompareFigure, CompareOutcome};
use crate::render::colour::{ARM_LINK, ARM_OUTLINE, ENDPOINT, TARGET};
use crate::render::{Rgba, trial_colour};
use crate::sim::{IdealSolution, PAPER_DOF, Setup, TrialMetrics, TrialRecord};
pub use compare::{compare_svg, learner_colour};
use plot::{Axis, Plot, hex, text};
pub use scene_svg::scene_svg;

/// Which figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Figure {
    /// Fig. 5: endpoint paths of the chosen trials and the postures.
    #[value(name = "5")]
    Paths,
    /// Fig. 6: v_k against v_d.
    #[value(name = "6")]
    Signal,
    /// Fig. 7: v_x over the trials.
    #[value(name = "7")]
    SignalOverTrials,
    /// The endpoint error per trial.
    #[value(name = "error")]
    Error,
}

/// What the figures are drawn from.
pub struct FigureData<'a> {
    pub setup: &'a Setup<PAPER_DOF>,
    pub ideal: Option<&'a IdealSolution<PAPER_DOF>>,
    /// The chosen trials' records, oldest first.
    pub records: &'a [Arc<TrialRecord<PAPER_DOF>>],
    /// The metrics of every trial.
    pub metrics: &'a [TrialMetrics],
}

pub use plot::SIZE_MM;

/// The figure as an SVG document.
pub fn svg(fig: Figure, d: &FigureData<'_>) -> String {
    let frame = plot::FRAME;
    let body = match fig {
        Figure::Paths => paths(d, frame),
        Figure::Signal => signal(d, frame),
        Figure::SignalOverTrials => signal_over_trials(d, frame),
        Figure::Error => error(d, frame),
    };
    plot::document(body)
}

fn n_trials(d: &FigureData<'_>) -> usize {
    d.records.len()
}

fn colour_of(d: &FigureData<'_>, j: usize) -> Rgba {
    let mut c = trial_colour(j, n_trials(d));
    c[3] = 1.0;
    c
}

/// Fig. 5: x–y in mm, equal scale.
fn paths(d: &FigureData<'_>, frame: [f64; 4]) -> Group {
    let target = d.setup.target_path();
    let arm = d.setup.arm();
    let q0 = d.setup.q0;
    let last_q = d.records.last().and_then(|r| r.q.last()).copied();
    let joints = |q: &SVector<f64, PAPER_DOF>| -> Vec<(f64, f64)> {
        arm.joint_positions(q)
            .iter()
            .map(|p| (p.x * 1e3, p.y * 1e3))
            .collect()
    };
    let mut all: Vec<(f64, f64)> = target.iter().map(|p| (p[0] * 1e3, p[1] * 1e3)).collect();
    all.extend(joints(&q0));
    if let Some(q) = last_q {
        all.extend(joints(&SVector::from(q)));
    }
    // Equal scale: widen the shorter axis.
    let (mut x, mut y) = (
        Axis::fitted(all.iter().map(|p| p.0), "x [mm]", 0.06),
        Axis::fitted(all.iter().map(|p| p.1), "y [mm]", 0.06),
    );
    let sx = (x.max - x.min) / frame[2];
    let sy = (y.max - y.min) / frame[3];
    if sx > sy {
        let c = 0.5 * (y.min + y.max);
        let half = 0.5 * sx * frame[3];
        y = Axis::linear(c - half, c + half, "y [mm]");
    } else {
        let c = 0.5 * (x.min + x.max);
        let half = 0.5 * sy * frame[2];
        x = Axis::linear(c - half, c + half, "x [mm]");
    }
    let mut p = Plot::new(frame, x, y);
    let mm = |v: &[[f64; 2]]| -> Vec<(f64, f64)> {
        v.iter().map(|p| (p[0] * 1e3, p[1] * 1e3)).collect()
    };
    for (j, r) in d.records.iter().enumerate() {
        p.curve(
            &mm(&r.x),
            colour_of(d, j),
            0.45,
            false,
            &format!("trial {}", r.trial),
        );
    }
    p.curve(&mm(&target), TARGET, 0.3, true, "target x_d(t)");
    let mut arms = Group::new();
    let mut draw_arm = |q: &SVector<f64, PAPER_DOF>, opacity: f64| {
        let pts: Vec<String> = joints(q)
            .iter()
            .map(|(a, b)| {
                let (px, py) = p.at(*a, *b);
                format!("{px:.3},{py:.3}")
            })
            .collect();
        let mut g = Group::new().set("opacity", opacity).add(
            Polyline::new()
                .set("points", pts.join(" "))
                .set("fill", "none")
                .set("stroke", hex(ARM_LINK))
                .set("stroke-width", 1.6)
                .set("stroke-linecap", "round")
                .set("stroke-linejoin", "round"),
        );
        for s in &pts {
            let (cx, cy) = s.split_once(',').unwrap_or(("0", "0"));
            g = g.add(
                Circle::new()
                    .set("cx", cx)
                    .set("cy", cy)
                    .set("r", 0.7)
                    .set("fill", "#ffffff")
                    .set("stroke", hex(ARM_OUTLINE))
                    .set("stroke-width", 0.25),
            );
        }
        arms = std::mem::take(&mut arms).add(g);
    };
    draw_arm(&q0, 0.35);
    if let Some(q) = last_q {
        draw_arm(&SVector::from(q), 0.9);
        let tip = arm.endpoint(&SVector::from(q));
        let (cx, cy) = p.at(tip.x * 1e3, tip.y * 1e3);
        arms = arms.add(
            Circle::new()
                .set("cx", cx)
                .set("cy", cy)
                .set("r", 0.8)
                .set("fill", hex(ENDPOINT)),
        );
    }
    Group::new().add(arms).add(p.finish("clip-paths"))
}

/// Fig. 6: v_k(t) and v_d(t), both components.
fn signal(d: &FigureData<'_>, frame: [f64; 4]) -> Group {
    let Some(r) = d.records.last() else {
        return Group::new().add(text(frame[0], frame[1] + 5.0, "no trial", 3.0, "start"));
    };
    let t = &r.t;
    let comps = [(0usize, "x"), (1usize, "y")];
    let mut values: Vec<f64> = r.v_next.iter().flat_map(|v| [v[0], v[1]]).collect();
    if let Some(id) = d.ideal {
        values.extend(id.v.iter().flat_map(|v| [v[0], v[1]]));
    }
    let x = Axis::linear(0.0, *t.last().unwrap_or(&1.0), "t [s]");
    let y = Axis::fitted(values.into_iter(), "v [N]", 0.08);
    let mut p = Plot::new(frame, x, y);
    let colours: [Rgba; 2] = [[0.12, 0.44, 0.71, 1.0], [0.85, 0.35, 0.09, 1.0]];
    for ((c, name), colour) in comps.iter().zip(colours) {
        let pts: Vec<(f64, f64)> = t.iter().zip(&r.v_next).map(|(t, v)| (*t, v[*c])).collect();
        p.curve(
            &pts,
            colour,
            0.45,
            false,
            &format!("v_{name}, learnt from trial {}", r.trial),
        );
        if let Some(id) = d.ideal {
            let pts: Vec<(f64, f64)> = id.t.iter().zip(&id.v).map(|(t, v)| (*t, v[*c])).collect();
            p.curve(
                &pts,
                [0.13, 0.13, 0.15, 1.0],
                0.3,
                true,
                &format!("ideal v_d{name}"),
            );
        }
    }
    p.finish("clip-signal")
}

/// Fig. 7: v_x(t) of each chosen trial.
fn signal_over_trials(d: &FigureData<'_>, frame: [f64; 4]) -> Group {
    let duration = d.setup.duration();
    let mut values: Vec<f64> = d
        .records
        .iter()
        .flat_map(|r| r.v_next.iter().map(|v| v[0]))
        .collect();
    if let Some(id) = d.ideal {
        values.extend(id.v.iter().map(|v| v[0]));
    }
    let mut p = Plot::new(
        frame,
        Axis::linear(0.0, duration, "t [s]"),
        Axis::fitted(values.into_iter(), "v_x [N]", 0.08),
    );
    for (j, r) in d.records.iter().enumerate() {
        let pts: Vec<(f64, f64)> = r.t.iter().zip(&r.v_next).map(|(t, v)| (*t, v[0])).collect();
        p.curve(
            &pts,
            colour_of(d, j),
            0.4,
            false,
            &format!("after trial {}", r.trial),
        );
    }
    if let Some(id) = d.ideal {
        let pts: Vec<(f64, f64)> = id.t.iter().zip(&id.v).map(|(t, v)| (*t, v[0])).collect();
        p.curve(&pts, [0.13, 0.13, 0.15, 1.0], 0.3, true, "ideal v_dx");
    }
    p.finish("clip-over-trials")
}

/// The RMS and maximum endpoint error per trial [mm], log scale.
fn error(d: &FigureData<'_>, frame: [f64; 4]) -> Group {
    let m = d.metrics;
    let lo = m
        .iter()
        .map(|m| m.rms_pos_err * 1e3)
        .filter(|v| *v > 0.0)
        .fold(f64::INFINITY, f64::min);
    let hi = m.iter().map(|m| m.max_pos_err * 1e3).fold(0.0, f64::max);
    let (lo, hi) = if lo.is_finite() && hi > 0.0 {
        (lo, hi)
    } else {
        (1e-3, 1.0)
    };
    let mut p = Plot::new(
        frame,
        Axis::linear(0.5, m.len() as f64 + 0.5, "trial k"),
        Axis::log(lo, hi, "endpoint error [mm]"),
    );
    let rms: Vec<(f64, f64)> = m
        .iter()
        .map(|m| (m.trial as f64, m.rms_pos_err * 1e3))
        .collect();
    let max: Vec<(f64, f64)> = m
        .iter()
        .map(|m| (m.trial as f64, m.max_pos_err * 1e3))
        .collect();
    p.curve(&rms, [0.12, 0.44, 0.71, 1.0], 0.5, false, "RMS |x_k - x_d|");
    p.curve(&max, [0.85, 0.35, 0.09, 1.0], 0.4, true, "max |x_k - x_d|");
    p.finish("clip-error")
}

/// Resolution of the comparison's PNG (`bernstein compare --png`) [dots per inch].
const COMPARE_PNG_DPI: f64 = 200.0;

/// What draws `bernstein compare --png | --svg`.
impl CompareFigure for CompareOutcome {
    fn figure_svg(&self) -> String {
        compare_svg(self)
    }

    fn figure_png(svg: &str) -> Result<Vec<u8>, String> {
        png(svg, COMPARE_PNG_DPI).map_err(|e| e.to_string())
    }
}

/// The largest side of a PNG figure [px].
pub const MAX_PNG_SIDE: u32 = 16384;

/// Why a PNG could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PngError {
    #[error("the figure's SVG does not parse: {0}")]
    Parse(String),
    #[error("a {width}×{height} px image is out of range (1 ..= {MAX_PNG_SIDE} px a side)")]
    Size { width: u32, height: u32 },
    #[error("PNG encoding failed: {0}")]
    Encode(String),
}

/// The SVG rasterised at `dpi` dots per inch (the figure's size is in mm), with the
/// app's fonts: deterministic, the same bytes for the same input.
pub fn png(svg_text: &str, dpi: f64) -> Result<Vec<u8>, PngError> {
    let mut fonts = resvg::usvg::fontdb::Database::new();
    fonts.load_font_data(epaint_default_fonts::UBUNTU_LIGHT.to_vec());
    fonts.set_sans_serif_family("Ubuntu");
    let options = resvg::usvg::Options {
        fontdb: Arc::new(fonts),
        ..Default::default()
    };
    let tree = resvg::usvg::Tree::from_str(svg_text, &options)
        .map_err(|e| PngError::Parse(e.to_string()))?;
    let size = tree.size();
    // usvg reads mm at its default 96 dpi; scale to the asked resolution.
    let scale = (dpi / 96.0) as f32;
    let (width, height) = (
        (size.width() * scale).round() as u32,
        (size.height() * scale).round() as u32,
    );
    if !(1..=MAX_PNG_SIDE).contains(&width) || !(1..=MAX_PNG_SIDE).contains(&height) {
        return Err(PngError::Size { width, height });
    }
    let mut pixmap =
        resvg::tiny_skia::Pixmap::new(width, height).ok_or(PngError::Size { width, height })?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| PngError::Encode(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{Session4, task::presets};

    fn session() -> Session4 {
        let mut s = Session4::new(&presets::paper()).unwrap();
        s.run(3).unwrap();
        s
    }

    fn data(s: &Session4) -> FigureData<'_> {
        FigureData {
            setup: s.setup(),
            ideal: s.ideal().ok().map(|a| a.as_ref()),
            records: s.records(),
            metrics: s.metrics(),
        }
    }

    fn count(svg: &str, tag: &str) -> usize {
        svg.matches(&format!("<{tag}")).count()
    }

    #[test]
    fn every_figure_is_svg_with_its_curves_and_text_and_is_deterministic() {
        let s = session();
        let d = data(&s);
        for (fig, curves) in [
            // 3 trials + target + 2 arms; 2 components × (learnt + ideal); 3 + ideal; 2.
            (Figure::Paths, 3 + 1 + 2),
            (Figure::Signal, 4),
            (Figure::SignalOverTrials, 4),
            (Figure::Error, 2),
        ] {
            let a = svg(fig, &d);
            assert_eq!(a, svg(fig, &d), "{fig:?} is deterministic");
            assert!(
                a.starts_with("<svg") && a.contains("width=\"160mm\""),
                "{fig:?}"
            );
            assert_eq!(count(&a, "polyline"), curves, "{fig:?}");
            assert!(
                count(&a, "text") >= 6,
                "{fig:?}: tick and axis labels as text"
            );
            let png = png(&a, 96.0).unwrap();
            assert_eq!(png, super::png(&a, 96.0).unwrap());
            let img = image::load_from_memory(&png).unwrap();
            // 160 × 110 mm at 96 dpi.
            assert_eq!((img.width(), img.height()), (605, 416));
        }
    }

    #[test]
    fn log_ticks_are_decades_and_linear_ticks_are_round() {
        let a = Axis::log(0.003, 40.0, "e");
        assert_eq!((a.min, a.max), (1e-3, 100.0));
        let t: Vec<String> = a.ticks().into_iter().map(|t| t.1).collect();
        assert_eq!(t, ["1e-3", "1e-2", "1e-1", "1e0", "1e1", "1e2"]);
        let l = Axis::linear(-0.2, 2.1, "t");
        let v: Vec<f64> = l.ticks().into_iter().map(|t| t.0).collect();
        assert_eq!(v, [0.0, 0.5, 1.0, 1.5, 2.0]);
    }
}
