//! The comparison's summary table and JSON (see the module doc of [`super`]).

use std::fmt::Write as _;

use serde_json::json;

use super::CompareOutcome;
use crate::experiments::Report;
use crate::sim::paper::compare::{
    CompareSettings, Count, CurvePoint, Learner, LearnerResult, THRESHOLDS, cmaes_population,
};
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

/// The task's axes of an outcome: 2 on the planar arm, the arm's otherwise.
fn dims(o: &CompareOutcome) -> usize {
    o.chain.as_ref().map_or(2, |c| c.space.dims)
}

/// Each seed's rollouts to `threshold` [m] (the first point of its curve at or below it;
/// `None`: not within the budget).
pub fn seeds_rollouts_to(l: &LearnerResult, threshold: f64) -> Vec<Option<usize>> {
    l.runs
        .iter()
        .map(|run| run.iter().find(|p| p.rms <= threshold).map(|p| p.rollouts))
        .collect()
}

/// A learner's settings for the JSON; ILC's from the arm's settings when it ran on one.
fn learner_settings(p: &CompareSettings, l: Learner, o: &CompareOutcome) -> serde_json::Value {
    let s = &p.search;
    let schedule = match s.schedule {
        Schedule::Decay(l) => json!({"kind": "decay", "lambda": l}),
        Schedule::Adapt { floor } => json!({"kind": "adapt", "floor": floor}),
        Schedule::Fitted { fraction } => {
            let lambda = match s.fitted(p.updates(l, dims(o))).schedule {
                Schedule::Decay(l) => l,
                _ => 1.0,
            };
            json!({"kind": "fitted", "final_fraction": fraction, "lambda": lambda})
        }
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
        Learner::Cmaes => json!({
            "basis": p.basis,
            "population": cmaes_population(dims(o) * p.basis),
            "sigma0": s.sigma0,
            "seed": s.seed,
        }),
        Learner::Pi2 | Learner::Pibb => json!({
            "basis": p.basis,
            "rollouts_per_update": s.rollouts_per_update,
            "eliteness": s.eliteness,
            "sigma0": s.sigma0,
            "schedule": schedule,
            "seed": s.seed,
            "reuse": s.reuse,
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

/// What the column of `threshold` says of `l`: its rollouts, or "below the basis
/// optimum" for a learner of the basis when that optimum is above the threshold (no
/// learner of the basis can reach it: the column would measure the basis, not the
/// learner), else "> budget".
pub fn count_to(l: &LearnerResult, threshold: usize, budget: usize) -> String {
    let th = THRESHOLDS[threshold];
    match (l.rollouts_to[threshold], l.basis_optimum) {
        (None, Some(o)) if o > th => "below the basis optimum".into(),
        (v, _) => count(v, budget),
    }
}

/// The rollout counts of the table's "after" columns: 10, 100, 1000 and 10 000 within
/// the budget (10, 100 and 1000 always).
pub fn after_columns(budget: usize) -> Vec<usize> {
    [10, 100, 1000, 10_000]
        .into_iter()
        .filter(|&n| n <= budget.max(1000))
        .collect()
}

/// The summary table of an outcome, one row per learner.
pub fn table(o: &CompareOutcome) -> String {
    let r = &o.result;
    let budget = r.settings.budget;
    let after = after_columns(budget);
    let mut out = String::new();
    let _ = write!(
        out,
        "{:28} {:>8} {:>23} {:>9}",
        "learner", "to 1 mm", "to 0.1 mm", "to opt.+10%"
    );
    for n in &after {
        let _ = write!(out, " {:>12}", format!("after {n}"));
    }
    let _ = writeln!(out, " {:>12}", "final");
    for l in &r.learners {
        let to_optimum = match (l.learner.searches(), l.basis_optimum) {
            (true, Some(_)) => count(l.rollouts_to_optimum, budget),
            _ => "—".into(),
        };
        let _ = write!(
            out,
            "{:28} {:>8} {:>23} {:>9}",
            l.learner.label(),
            count(l.rollouts_to[0], budget),
            count_to(l, 1, budget),
            to_optimum,
        );
        for n in &after {
            let _ = write!(out, " {:>12}", mm(error_after(l, *n)));
        }
        let _ = writeln!(
            out,
            " {:>12}{}",
            mm(Some(l.final_rms)),
            l.failed
                .as_ref()
                .map(|f| format!("  (stopped: {f})"))
                .unwrap_or_default()
        );
    }
    let b = r.settings.basis;
    if let Some((f, _)) = &r.basis_fit {
        let _ = writeln!(out, "v_d fitted in the basis (B = {b}): {}", mm(Some(*f)));
    }
    if let Some((f, _)) = &r.basis_optimum {
        let _ = writeln!(
            out,
            "the basis optimum (B = {b}, Gauss–Newton on rollouts): {}",
            mm(Some(*f))
        );
    }
    if let Some(e) = &r.basis_optimum_failed {
        let _ = writeln!(out, "the basis optimum: not found ({e})");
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
                "rollouts_to_basis_optimum": l.rollouts_to_optimum,
                "seeds_rollouts_to_1mm": seeds_rollouts_to(l, THRESHOLDS[0]),
                "final_rms": l.final_rms,
                "basis_fit": l.basis_fit,
                "basis_optimum": l.basis_optimum,
                "failed": l.failed,
                "curve": l.curve,
            })
        })
        .collect();
    let mut json = json!({
        "learners": learners,
        "budget": p.budget,
        "count": p.count,
        "basis_fit": r.basis_fit.as_ref().map(|f| f.0),
        "basis_optimum": r.basis_optimum.as_ref().map(|f| f.0),
        "basis_optimum_failed": r.basis_optimum_failed,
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
    if p.count == Count::Perturbed {
        notes.push(
            "counted: the perturbed rollouts only (--count perturbed); the mean policy's \
             evaluations are executed but not counted"
                .into(),
        );
    }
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
