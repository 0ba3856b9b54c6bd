//! A gain map as a document: its JSON (SI units), its CSV table, and the merge of shards.
//!
//! JSON: `axes` {`x`, `y`: `name`, `unit`, `scale`, `min`, `max`, `count`, `values`},
//! `trials`, `threshold` [m], `metric`, `shard` {`k`, `n`}, `cells_total` (of the whole
//! grid), `complete` (every cell of the shard, or of the grid once merged, is there),
//! `cells` [{`ix`, `iy`, `x`, `y`, `rms_per_trial` [m], `final_rms` [m], `trials_to`,
//! `monotone`, `v_err` [N], `error` {`kind`, `trial`, `t` [s], `message`} or null}],
//! `seconds` (wall clock; merged: the sum over the shards), `settings` (the learning
//! settings the cells start from). A map on an arm from a file (`--robot`) has, instead
//! of `settings`, `robot` (as `bernstein arm`'s JSON: `name`, `file`, `format`, `joints`,
//! `locked`, `tip`, `dof`, `task_dims`, `total_mass`, `reach`) and `arm_settings` (the
//! arm's settings the cells start from, as `bernstein arm`'s `params`).

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use super::cell::Cell;
use super::grid::{Axis, Param, Scale, Shard};
use super::run::{Metric, SweepOutcome, SweepParams};
use crate::sim::Settings;
use crate::sim::task::chain::ChainSettings;

/// One axis in the JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(expecting = "an axis: an object with name, unit, scale, min, max, count, values")]
pub struct AxisDoc {
    pub name: Param,
    pub unit: String,
    pub scale: Scale,
    pub min: f64,
    pub max: f64,
    pub count: usize,
    pub values: Vec<f64>,
}

impl AxisDoc {
    fn new(a: &Axis) -> Self {
        AxisDoc {
            name: a.param,
            unit: a.param.unit().to_string(),
            scale: a.scale,
            min: a.min,
            max: a.max,
            count: a.count,
            values: a.values(),
        }
    }

    fn axis(&self) -> Axis {
        Axis::new(self.name, self.min, self.max, self.scale, self.count)
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(expecting = "the axes: an object with x and y")]
pub struct Axes {
    pub x: AxisDoc,
    pub y: AxisDoc,
}

/// The JSON of a gain map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    expecting = "a gain map as `sweep --json` writes it: an object with axes, trials, cells, …"
)]
pub struct SweepDoc {
    pub axes: Axes,
    pub trials: usize,
    pub threshold: f64,
    pub metric: Metric,
    pub shard: Shard,
    pub cells_total: usize,
    pub complete: bool,
    pub cells: Vec<Cell>,
    pub seconds: f64,
    /// The planar arm's learning settings (absent from a map on an arm from a file).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settings: Option<Settings>,
    /// The arm from a file the cells learn on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<serde_json::Value>,
    /// Its settings, those of every cell but the two parameters.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm_settings: Option<ChainSettings>,
}

impl SweepDoc {
    pub fn new(o: &SweepOutcome) -> Self {
        let p = &o.params;
        SweepDoc {
            axes: Axes {
                x: AxisDoc::new(&p.x),
                y: AxisDoc::new(&p.y),
            },
            trials: p.trials,
            threshold: p.threshold,
            metric: p.metric,
            shard: p.shard,
            cells_total: p.cell_count(),
            complete: o.is_complete(),
            cells: o.cells.iter().flatten().cloned().collect(),
            seconds: o.seconds,
            settings: p.arm.is_none().then(|| o.base.clone()),
            robot: o.robot.clone(),
            arm_settings: p.arm.clone(),
        }
    }

    /// The map again (cells not in the document are missing).
    pub fn outcome(&self) -> Result<SweepOutcome, String> {
        let params = SweepParams {
            x: self.axes.x.axis(),
            y: self.axes.y.axis(),
            trials: self.trials,
            threshold: self.threshold,
            metric: self.metric,
            shard: self.shard,
            arm: self.arm_settings.clone(),
        };
        params.validate().map_err(|e| e.to_string())?;
        let (nx, n) = (params.x.count, params.cell_count());
        let mut cells = vec![None; n];
        for c in &self.cells {
            if c.ix >= nx || c.iy >= params.y.count {
                return Err(format!("cell ({}, {}) lies outside the grid", c.ix, c.iy));
            }
            cells[c.iy * nx + c.ix] = Some(c.clone());
        }
        let total = params.shard_cells().len();
        let base = match (&self.settings, &self.arm_settings) {
            (Some(s), None) => s.clone(),
            (None, Some(_)) => crate::sim::task::presets::paper(),
            _ => return Err(SETTINGS_MISSING.into()),
        };
        Ok(SweepOutcome {
            params,
            base,
            robot: self.robot.clone(),
            done: self.cells.len(),
            total,
            cells,
            seconds: self.seconds,
            // A shard's time natively is all computing.
            compute_seconds: self.seconds,
        })
    }
}

/// A document with both or neither of the planar and the arm's settings.
const SETTINGS_MISSING: &str = "settings: a gain map has the planar arm's `settings` or, on \
     an arm from a file, `robot` and `arm_settings` (one of the two)";

impl SweepDoc {
    /// Checks what a document says of itself against its axes before anything is
    /// allocated from it (a hand-edited or damaged shard): each axis usable, its values
    /// those of its range, `cells_total` the product of the counts, the trials within
    /// the limits of a run, and every cell on the grid, at its axes' values, with one RMS
    /// per trial it ran. The message names the field.
    pub fn check(&self) -> Result<(), String> {
        for (name, a) in [("axes.x", &self.axes.x), ("axes.y", &self.axes.y)] {
            let axis = a.axis();
            axis.check()
                .map_err(|(reason, v)| format!("{name}: {reason} (bad value {v})"))?;
            let on_axis = axis.values();
            let same = a.values.len() == on_axis.len()
                && a.values
                    .iter()
                    .zip(&on_axis)
                    .all(|(v, w)| (v - w).abs() <= 1e-9 * w.abs().max(1e-300));
            if !same {
                return Err(format!(
                    "{name}.values: {} values that are not those of {}..{} ({:?}, {} values)",
                    a.values.len(),
                    a.min,
                    a.max,
                    a.scale,
                    a.count
                ));
            }
        }
        let (planar, robot, arm) = (
            self.settings.is_some(),
            self.robot.is_some(),
            self.arm_settings.is_some(),
        );
        if !matches!(
            (planar, robot, arm),
            (true, false, false) | (false, true, true)
        ) {
            return Err(SETTINGS_MISSING.into());
        }
        let (nx, ny) = (self.axes.x.count, self.axes.y.count);
        if self.cells_total != nx * ny {
            return Err(format!(
                "cells_total: {} is not {nx} × {ny}, the product of the axes' counts",
                self.cells_total
            ));
        }
        crate::sim::paper::ilc::check_trial_count(self.trials).map_err(|e| e.to_string())?;
        if self.cells.len() > self.cells_total {
            return Err(format!(
                "cells: {} cells for a grid of {}",
                self.cells.len(),
                self.cells_total
            ));
        }
        for c in &self.cells {
            let at = format!("cell ({}, {})", c.ix, c.iy);
            if c.ix >= nx || c.iy >= ny {
                return Err(format!("{at}: outside the {nx} × {ny} grid"));
            }
            let (x, y) = (self.axes.x.values[c.ix], self.axes.y.values[c.iy]);
            if c.x != x || c.y != y {
                return Err(format!(
                    "{at}: its values ({}, {}) are not the axes' ({x}, {y})",
                    c.x, c.y
                ));
            }
            let runs = c.rms_per_trial.len();
            if runs > self.trials || (c.error.is_none() && runs != self.trials) {
                return Err(format!(
                    "{at}: rms_per_trial has {runs} values for {} trials",
                    self.trials
                ));
            }
        }
        Ok(())
    }
}

/// Joins the shards of one map: the same axes, trials, threshold and settings, no cell
/// twice. The result is the whole map (`shard` 1/1), `complete` when no cell is missing.
/// Each shard is checked first ([`SweepDoc::check`]).
pub fn merge(docs: &[SweepDoc]) -> Result<SweepDoc, String> {
    let Some(first) = docs.first() else {
        return Err("no maps to merge".into());
    };
    for (i, d) in docs.iter().enumerate() {
        d.check().map_err(|e| format!("map {}: {e}", i + 1))?;
    }
    let mut cells: Vec<Option<Cell>> = vec![None; first.cells_total];
    let mut seconds = 0.0;
    let what = |d: &SweepDoc| {
        // What makes two documents shards of one sweep, in the order they are named.
        [
            ("robot", serde_json::to_value(&d.robot)),
            ("arm_settings", serde_json::to_value(&d.arm_settings)),
            ("settings", serde_json::to_value(&d.settings)),
            ("axes", serde_json::to_value(&d.axes)),
            ("trials", serde_json::to_value(d.trials)),
            ("threshold", serde_json::to_value(d.threshold)),
            ("cells_total", serde_json::to_value(d.cells_total)),
        ]
        .map(|(name, v)| (name, v.unwrap_or(serde_json::Value::Null)))
    };
    let reference = what(first);
    for (i, d) in docs.iter().enumerate() {
        if let Some(field) = first_difference(&reference, &what(d)) {
            return Err(format!(
                "map {} is of another sweep than map 1: its `{field}` differs",
                i + 1
            ));
        }
        let nx = d.axes.x.count;
        for c in &d.cells {
            let at = c.iy * nx + c.ix;
            // On the grid: checked above.
            let slot = &mut cells[at];
            if slot.as_ref().is_some_and(|old| old != c) {
                return Err(format!(
                    "cell ({}, {}) is in two maps with different results",
                    c.ix, c.iy
                ));
            }
            *slot = Some(c.clone());
        }
        seconds += d.seconds;
    }
    let complete = cells.iter().all(Option::is_some);
    Ok(SweepDoc {
        shard: Shard::ALL,
        complete,
        cells: cells.into_iter().flatten().collect(),
        seconds,
        ..first.clone()
    })
}

/// The first field where the named values `theirs` differ from `reference` (in their
/// order, each by the path of its first differing leaf).
pub fn first_difference(
    reference: &[(&str, serde_json::Value)],
    theirs: &[(&str, serde_json::Value)],
) -> Option<String> {
    reference
        .iter()
        .zip(theirs)
        .find_map(|((name, a), (_, b))| differences(a, b, name).into_iter().next())
}

/// The paths of the leaves where `a` and `b` differ (`gains.stiffness`, `axes.x.max`,
/// `robot` when only one has it), below `path`, in the order of their keys.
pub fn differences(a: &serde_json::Value, b: &serde_json::Value, path: &str) -> Vec<String> {
    use serde_json::Value;
    let at = |k: &str| match path {
        "" => k.to_string(),
        p => format!("{p}.{k}"),
    };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let mut keys: Vec<&String> = x.keys().chain(y.keys()).collect();
            keys.sort();
            keys.dedup();
            keys.into_iter()
                .flat_map(|k| match (x.get(k), y.get(k)) {
                    (Some(u), Some(v)) => differences(u, v, &at(k)),
                    (Some(u), None) | (None, Some(u)) => differences(u, &Value::Null, &at(k)),
                    (None, None) => Vec::new(),
                })
                .collect()
        }
        (Value::Object(x), Value::Null) | (Value::Null, Value::Object(x)) if !x.is_empty() => x
            .iter()
            .flat_map(|(k, u)| differences(u, &Value::Null, &at(k)))
            .collect(),
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .flat_map(|(i, (u, v))| differences(u, v, &format!("{path}[{i}]")))
            .collect(),
        _ if a == b => Vec::new(),
        _ => vec![path.to_string()],
    }
}

fn opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

/// The CSV table: one row per cell, SI units.
pub fn csv(doc: &SweepDoc) -> String {
    let (xn, yn) = (doc.axes.x.name, doc.axes.y.name);
    let mut s = String::new();
    let _ = write!(
        s,
        "ix,iy,{xn},{yn},final_rms_m,trials_to,monotone,peak_growth,v_err_n,\
         error,error_trial,error_t_s"
    );
    for k in 1..=doc.trials {
        let _ = write!(s, ",rms_trial_{k}_m");
    }
    s.push('\n');
    for c in &doc.cells {
        let e = c.error.as_ref();
        let _ = write!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            c.ix,
            c.iy,
            c.x,
            c.y,
            opt(c.final_rms),
            opt(c.trials_to),
            c.monotone,
            c.peak_growth(),
            opt(c.v_err),
            e.map_or("", |e| e.kind.as_str()),
            opt(e.map(|e| e.trial)),
            opt(e.and_then(|e| e.t)),
        );
        for k in 0..doc.trials {
            let _ = write!(s, ",{}", opt(c.rms_per_trial.get(k)));
        }
        s.push('\n');
    }
    s
}
