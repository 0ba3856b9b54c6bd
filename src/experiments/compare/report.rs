//! The comparison's summary table and JSON (see the module doc of [`super`]).

use std::fmt::Write as _;

use serde_json::json;

use super::CompareOutcome;
use crate::experiments::Report;
use crate::sim::paper::compare::{CompareSettings, CurvePoint, Learner, LearnerResult};
use crate::sim::paper::reward::Schedule;

/// The median error after at most `rollouts` rollouts (the model's whatever the count).
pub fn error_after(l: &LearnerResult, rollouts: usize) -> Option<f64> {
    if l.learner == Learner::Model {
        return Some(l.final_rms);
    }
    l.curve
        .iter()
        .rev()
        .find(|p: &&CurvePoint| p.rollouts <= rollouts)
        .map(|p| p.rms_median)
}

/// A learner's settings for the JSON; ILC's from the arm's settings when it ran on one.
fn learner_settings(p: &CompareSettings, l: Learner, o: &CompareOutcome) -> serde_json::Value {
    let s = &p.search;
    let schedule = match s.schedule {
        Schedule::Decay(l) => json!({"kind": "decay", "lambda": l}),
        Schedule::Adapt { floor } => json!({"kind": "adapt", "floor": floor}),
    };
    match l {
        Learner::Ilc => {
            let (gains, learning) = match &o.chain {
                Some(c) => (&c.settings.gains, &c.settings.learning),
                None => (&o.base.gains, &o.base.learning),
            };
            json!({
                "learning_gain_phi": gains.learning_gain,
                "forgetting": learning.forgetting,
                "q_filter_hz": learning.q_filter_hz,
            })
        }
        Learner::Pi2 | Learner::Pibb => json!({
            "basis": p.basis,
            "rollouts_per_update": s.rollouts_per_update,
            "eliteness": s.eliteness,
            "sigma0": s.sigma0,
            "schedule": schedule,
            "seed": s.seed,
        }),
        Learner::Model => json!({
            "bandwidth": crate::sim::paper::contrast::DEFAULT_BANDWIDTH,
        }),
    }
}

/// Millimetres with a sensible number of digits, or "—".
fn mm(v: Option<f64>) -> String {
    match v {
        Some(v) if v.is_finite() => {
            let mm = v * 1e3;
            if mm >= 0.1 {
                format!("{mm:.3} mm")
            } else {
                format!("{mm:.2e} mm")
            }
        }
        _ => "—".into(),
    }
}

/// A count of rollouts, or "> budget" when not within it.
pub fn count(v: Option<usize>, budget: usize) -> String {
    v.map_or_else(|| format!("> {budget}"), |n| n.to_string())
}

/// The summary table of an outcome, one row per learner.
pub fn table(o: &CompareOutcome) -> String {
    let r = &o.result;
    let budget = r.settings.budget;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:28} {:>8} {:>9} {:>12} {:>12} {:>12} {:>12}",
        "learner", "to 1 mm", "to 0.1 mm", "after 10", "after 100", "after 1000", "final"
    );
    for l in &r.learners {
        let _ = writeln!(
            out,
            "{:28} {:>8} {:>9} {:>12} {:>12} {:>12} {:>12}{}",
            l.learner.label(),
            count(l.rollouts_to[0], budget),
            count(l.rollouts_to[1], budget),
            mm(error_after(l, 10)),
            mm(error_after(l, 100)),
            mm(error_after(l, 1000)),
            mm(Some(l.final_rms)),
            l.failed
                .as_ref()
                .map(|f| format!("  (stopped: {f})"))
                .unwrap_or_default()
        );
    }
    if let Some((f, _)) = &r.floor {
        let _ = writeln!(
            out,
            "floor of the basis (B = {}, v_d fitted): {}",
            r.settings.basis,
            mm(Some(*f))
        );
    }
    out
}

/// The JSON of an outcome of `p`.
fn json(p: &CompareSettings, o: &CompareOutcome) -> serde_json::Value {
    let r = &o.result;
    let base = &o.base;
    let learners: Vec<serde_json::Value> = r
        .learners
        .iter()
        .map(|l| {
            json!({
                "key": l.learner.key(),
                "label": l.learner.label(),
                "settings": learner_settings(p, l.learner, o),
                "seeds": l.seeds,
                "rollouts_to_1mm": l.rollouts_to[0],
                "rollouts_to_0_1mm": l.rollouts_to[1],
                "final_rms": l.final_rms,
                "floor": l.floor,
                "failed": l.failed,
                "curve": l.curve,
            })
        })
        .collect();
    let mut json = json!({
        "learners": learners,
        "budget": p.budget,
        "floor": r.floor.as_ref().map(|f| f.0),
        "plant": {
            "error": base.plant.error.to_string(),
            "seed": base.plant.seed,
            "exact": base.plant.is_exact(),
        },
        "noise": base.noise,
        "disturbance": base.disturbance,
        "seconds": o.seconds,
        "compute_seconds": o.compute_seconds,
    });
    if let Some(c) = &o.chain {
        // On an arm from a file: its world, and the arm.
        let s = &c.settings;
        json["plant"] = json!({
            "error": s.plant.error.to_string(),
            "seed": s.plant.seed,
            "exact": s.plant.is_exact(),
        });
        json["noise"] = json!(s.noise);
        json["disturbance"] = json!(s.disturbance);
        json["robot"] = crate::experiments::arm::doc::setup_json(c);
        json["params"] = json!(s);
    }
    if o.partial {
        // Stopped before every learner finished (Ctrl-C): the curves so far.
        json["partial"] = json!(true);
    }
    if p.shard.is_some() {
        // A share: what the join needs.
        json["shard"] = json!(super::shard::ShardDoc::new(p, o));
    }
    json
}

/// The summary, the JSON and the notes of an outcome of `p`.
pub fn report(p: &CompareSettings, o: &CompareOutcome) -> Report {
    let r = &o.result;
    let mut summary = format!(
        "compare: budget {} rollouts, {} seeds, B = {}, K = {}, σ0 = {} N; {:.2} s\n",
        p.budget, p.seeds, p.basis, p.search.rollouts_per_update, p.search.sigma0, o.seconds
    );
    if let Some(s) = p.shard {
        let random = super::shard::random(p, &o.base);
        let all = p.units(random).len();
        let mine = p.shard_units(random).len();
        summary.push_str(&format!(
            "shard {}/{}: {mine} of the {all} units (learner, seed); join the shards with \
             `bernstein compare-merge`\n",
            s.k, s.n
        ));
    }
    summary.push_str(&table(o));
    let mut notes = Vec::new();
    if r.learners
        .iter()
        .any(|l| l.learner == Learner::Ilc && l.seeds == 1)
        && p.seeds > 1
        && !match &o.chain {
            Some(c) => crate::sim::paper::compare::arms::chain_world_is_random(&c.settings),
            None => crate::sim::paper::compare::world_is_random(&o.base),
        }
    {
        notes.push(
            "ILC has nothing random in a world without noise or random force: it runs once".into(),
        );
    }
    Report {
        notes,
        summary,
        json: json(p, o),
    }
}
