//! The comparison's figure: the RMS endpoint error against the rollouts executed, log–log,
//! for every learner (median over the seeds, the interquartile range as a band), the
//! model-based error, v_d fitted in the basis and the basis optimum as horizontal lines,
//! and 1 mm and 0.1 mm marked.

use super::plot::{Axis, FRAME, Plot, document, text};
use crate::experiments::compare::CompareOutcome;
use crate::palette::{FLOOR_COLOUR, LEARNER_COLOURS, OPTIMUM_COLOUR};
use crate::sim::paper::compare::{Learner, THRESHOLDS};

/// The colour of a learner (each keeps the one it had before CMA-ES joined).
pub fn learner_colour(l: Learner) -> [f32; 4] {
    LEARNER_COLOURS[match l {
        Learner::Ilc => 0,
        Learner::Pi2 => 1,
        Learner::Pibb => 2,
        Learner::Model => 3,
        Learner::Cmaes => 4,
    }]
}

/// The figure as an SVG document (160 × 110 mm).
pub fn compare_svg(o: &CompareOutcome) -> String {
    let frame = FRAME;
    let r = &o.result;
    let budget = r.settings.budget.max(2) as f64;
    let mut values: Vec<f64> = r
        .learners
        .iter()
        .flat_map(|l| {
            l.curve
                .iter()
                .flat_map(|p| [p.rms_q25, p.rms_q75])
                .chain([l.final_rms])
        })
        .chain(r.basis_fit.iter().map(|f| f.0))
        .chain(r.basis_optimum.iter().map(|f| f.0))
        .map(|v| v * 1e3)
        .filter(|v| v.is_finite() && *v > 0.0)
        .collect();
    values.extend([THRESHOLDS[1] * 1e3 * 0.5, THRESHOLDS[0] * 1e3 * 2.0]);
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(0.0, f64::max);
    let mut p = Plot::new(
        frame,
        Axis::log(1.0, budget, "rollouts executed"),
        Axis::log(lo, hi, "RMS endpoint error [mm]"),
    );
    let (x0, x1) = (p.x.min, p.x.max);
    let grey = [0.6, 0.6, 0.62, 1.0];
    for th in THRESHOLDS {
        p.curve(&[(x0, th * 1e3), (x1, th * 1e3)], grey, 0.2, true, "");
    }
    for l in &r.learners {
        let c = learner_colour(l.learner);
        if l.learner == Learner::Model {
            let y = l.final_rms * 1e3;
            p.curve(&[(x0, y), (x1, y)], c, 0.45, true, l.learner.label());
            continue;
        }
        let pts = |f: fn(&crate::sim::paper::compare::CurvePoint) -> f64| -> Vec<(f64, f64)> {
            l.curve
                .iter()
                // The first mean sits at 1 on the log axis when it is not counted.
                .map(|q| ((q.rollouts as f64).max(1.0), f(q) * 1e3))
                .collect()
        };
        if l.seeds > 1 {
            p.band(&pts(|q| q.rms_q25), &pts(|q| q.rms_q75), c, 0.22);
        }
        p.curve(&pts(|q| q.rms_median), c, 0.55, false, l.learner.label());
    }
    let b = r.settings.basis;
    for (line, colour, label) in [
        (
            &r.basis_fit,
            FLOOR_COLOUR,
            format!("v_d fitted in the basis (B = {b})"),
        ),
        (
            &r.basis_optimum,
            OPTIMUM_COLOUR,
            format!("the basis optimum (B = {b})"),
        ),
    ] {
        if let Some((f, _)) = line {
            let y = f * 1e3;
            p.curve(&[(x0, y), (x1, y)], colour, 0.35, true, &label);
        }
    }
    let mut marks = svg::node::element::Group::new();
    for (th, label) in THRESHOLDS.iter().zip(["1 mm", "0.1 mm"]) {
        let (px, py) = p.at(x0, th * 1e3);
        marks = marks.add(text(px + 1.0, py - 0.6, label, 2.4, "start"));
    }
    document(
        svg::node::element::Group::new()
            .add(p.finish("clip-compare"))
            .add(marks),
    )
}
