//! The join of shares of one piece of work run apart (`--shard K/N` on many machines, the
//! Python package's executors): a gain map's cells (`sweep`), a comparison's units
//! (`compare`), each share given as the JSON its command wrote. The join is the report one
//! run of the whole gives (but its times).

use serde::de::DeserializeOwned;

use super::compare::{self, Compare, CompareOutcome};
use super::sweep::{self, Sweep, SweepOutcome, doc::SweepDoc};
use super::{Report, Series, report_of};

/// The commands whose work can be shared out.
pub const SHARDED: [&str; 2] = ["sweep", "compare"];

/// What the join gives: the report (JSON, summary, notes), the failure and the series, as a
/// run's; `complete` when no share is missing.
pub struct Merged {
    pub report: Report,
    pub failure: Option<String>,
    pub series: Vec<Series>,
    pub complete: bool,
    /// The whole as an outcome, for the files (`--csv`, `--png`, …).
    pub outcome: Outcome,
}

/// The joined outcome, by command.
pub enum Outcome {
    Sweep(Box<SweepOutcome>),
    Compare(Box<CompareOutcome>),
}

/// `text`, named `name`, read as a `T` (`what` says what it should have been).
fn parse<T: DeserializeOwned>(name: &str, text: &str, what: &str) -> Result<T, String> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize::<_, T>(de)
        .map_err(|e| format!("{name} is not {what}: at `{}`: {}", e.path(), e.inner()))
}

/// Joins the shares `docs` (name, JSON) of the command `key`.
pub fn merge(key: &str, docs: &[(String, String)]) -> Result<Merged, String> {
    match key {
        "sweep" => {
            let maps = docs
                .iter()
                .map(|(n, t)| parse::<SweepDoc>(n, t, "the JSON of a gain map (`sweep --json`)"))
                .collect::<Result<Vec<_>, _>>()?;
            let merged = sweep::doc::merge(&maps).map_err(|e| format!("cannot merge: {e}"))?;
            let o = merged.outcome()?;
            let (report, failure, series) = report_of(&Sweep, &o.params, &o, &o.base, false);
            Ok(Merged {
                report,
                failure,
                series,
                complete: merged.complete,
                outcome: Outcome::Sweep(Box::new(o)),
            })
        }
        "compare" => {
            let shares = docs
                .iter()
                .map(|(n, t)| {
                    let what = "the JSON of a share of a comparison (`compare --shard K/N --json`)";
                    let v: serde_json::Value = parse(n, t, what)?;
                    let share = v
                        .get("shard")
                        .ok_or_else(|| format!("{n} is not {what}: it has no `shard`"))?;
                    parse::<compare::shard::ShardDoc>(n, &share.to_string(), what)
                        .map_err(|e| e.replacen("at `", "at `shard.", 1))
                })
                .collect::<Result<Vec<_>, _>>()?;
            let merged =
                compare::shard::merge(&shares).map_err(|e| format!("cannot merge: {e}"))?;
            let o = merged.outcome()?;
            let p = &merged.compare;
            let (report, failure, series) = report_of(&Compare, p, &o, &o.base, false);
            Ok(Merged {
                report,
                failure,
                series,
                complete: !o.partial,
                outcome: Outcome::Compare(Box::new(o)),
            })
        }
        other => Err(format!(
            "`{other}`: only the work of {} is shared out and joined",
            SHARDED.join(" and ")
        )),
    }
}
