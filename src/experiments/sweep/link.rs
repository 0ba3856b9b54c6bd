//! The gain map's parameters in a link (`&p=…`):
//! `kappa:1:100:log:12,phi:0.5:50:log:12,10,0.0001,final`, the axes (as `--x`, with `:`
//! for `=`), the trials, the threshold [m] and the metric (the shard is the command line's
//! business).

use super::grid::{Axis, parse_axis};
use super::{SweepParams, default_params};

/// The parameters in a link.
pub fn link(p: &SweepParams) -> String {
    let axis = |a: &Axis| a.spec().replacen('=', ":", 1);
    format!(
        "{},{},{},{},{}",
        axis(&p.x),
        axis(&p.y),
        p.trials,
        p.threshold,
        p.metric.name()
    )
}

/// The parameters of a link written by [`link`]; `None` when it does not parse or is out
/// of range.
pub fn from_link(text: &str) -> Option<SweepParams> {
    let parts: Vec<&str> = text.split(',').collect();
    let [x, y, trials, threshold, metric] = parts.as_slice() else {
        return None;
    };
    let axis = |s: &str| parse_axis(&s.replacen(':', "=", 1)).ok();
    let p = SweepParams {
        x: axis(x)?,
        y: axis(y)?,
        trials: trials.parse().ok()?,
        threshold: threshold.parse().ok()?,
        metric: metric.parse().ok()?,
        ..default_params()
    };
    p.validate().is_ok().then_some(p)
}
