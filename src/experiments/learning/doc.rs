//! The JSON document of a learning run (`bernstein run --json`, and the Python package's
//! `run(...).json`: one schema, written once). SI units.

use serde_json::json;

use crate::sim::Session4;
use crate::sim::paper::gravity_report::GravityReport;
use crate::sim::tools::paths::rms_distance;

/// The document of `session` as far as it went: its settings, the ideal signal's peak,
/// every trial's metrics, what gravity does (when there is gravity) and why the run
/// stopped early (`error`), with the world's tables outside the paper's world.
pub fn run_json(
    session: &Session4,
    gravity: Option<&GravityReport>,
    error: Option<&str>,
) -> serde_json::Value {
    let exp = session.setup();
    let ideal = session.ideal().ok();
    let mut doc = json!({
        "params": &exp.settings,
        "dt": exp.dt,
        "duration": exp.duration(),
        "steps": exp.steps,
        "ideal": ideal.map(|i| json!({ "v_max": i.v_max })),
        "ideal_error": session.ideal().err().map(|e| e.to_string()),
        "trials": session.metrics(),
        "gravity": gravity,
        "error": error,
    });
    if let (Some(world), Some(map)) = (world_json(session), doc.as_object_mut()) {
        for (k, v) in world.as_object().into_iter().flatten() {
            map.insert(k.clone(), v.clone());
        }
    }
    doc
}

/// What the JSON of a run adds outside the paper's world: the true arm's parameters, the
/// noise, the disturbance, the learning law and the model's ideal signal beside the true
/// one (`None` in the paper's world, whose JSON stays as it was).
pub fn world_json(session: &Session4) -> Option<serde_json::Value> {
    let exp = session.setup();
    let s = &exp.settings;
    if s.is_paper_world() {
        return None;
    }
    let arm = exp.true_arm();
    let model = session.model_ideal().map(|r| match (r, session.ideal()) {
        (Ok(m), Ok(t)) => json!({
            "v_max": m.v_max,
            "rms_diff_from_true": rms_distance(&m.v, &t.v),
        }),
        (Ok(m), Err(_)) => json!({ "v_max": m.v_max }),
        (Err(e), _) => json!({ "error": e.to_string() }),
    });
    Some(json!({
        "plant": {
            "error": s.plant.error.to_string(),
            "seed": s.plant.seed,
            "exact": s.plant.is_exact(),
            "true_arm": {
                "lengths": arm.lengths,
                "masses": arm.masses,
                "com": arm.com,
                "inertias": arm.inertias,
                "joint_damping": arm.joint_damping,
            },
        },
        "noise": s.noise,
        "disturbance": s.disturbance,
        "learning": s.learning,
        "model_ideal": model,
    }))
}
