//! The comparison in shares: the shares of a run join to the whole, through their JSON;
//! shares of another comparison and damaged ones are refused naming the field.

use super::Compare;
use super::shard::{ShardDoc, merge};
use crate::experiments::JobMode;
use crate::sim::Settings;
use crate::sim::paper::compare::CompareSettings;
use crate::sim::paper::reward::SearchSettings;
use crate::sim::tools::shard::Shard;

/// A small comparison in a noisy world (ILC runs every seed).
fn small() -> (Settings, CompareSettings) {
    let mut base = crate::sim::task::presets::paper();
    base.noise.x = 1e-5;
    let p = CompareSettings {
        budget: 20,
        seeds: 2,
        basis: 6,
        search: SearchSettings {
            rollouts_per_update: 4,
            ..SearchSettings::default()
        },
        ..CompareSettings::default()
    };
    (base, p)
}

fn share(base: &Settings, p: &CompareSettings, k: usize, n: usize) -> ShardDoc {
    let p = CompareSettings {
        shard: Some(Shard { k, n }),
        ..p.clone()
    };
    let o = Compare.compute(base, &p).unwrap();
    // Through its JSON, as it travels.
    let text = Compare.report(&p, &o).json["shard"].to_string();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn shares_join_to_the_whole_comparison_and_others_are_refused_by_name() {
    let (base, p) = small();
    let whole = Compare.compute(&base, &p).unwrap();
    // ILC, CMA-ES, PI², PI^BB two seeds each, the model one.
    assert_eq!(p.units(true).len(), 9);
    let shares: Vec<ShardDoc> = (1..=3).map(|k| share(&base, &p, k, 3)).collect();
    // Each holds its units only: unit i in share i mod 3 + 1 (the model, unit 8, in
    // share 3).
    let held: Vec<usize> = shares.iter().map(|s| s.tracks.len()).collect();
    assert_eq!(held, [3, 3, 2]);
    assert!(shares[2].model.is_some());
    assert!(shares[0].model.is_none() && shares[1].model.is_none());
    // Every share computes the basis's lines (they are the settings').
    assert!(
        shares
            .iter()
            .all(|s| s.basis == shares[0].basis && s.basis.optimum.is_some())
    );
    let merged = merge(&[shares[2].clone(), shares[0].clone(), shares[1].clone()]).unwrap();
    let o = merged.outcome().unwrap();
    assert!(!o.partial);
    assert_eq!(o.result.learners, whole.result.learners);
    assert_eq!(o.result.tracks, whole.result.tracks);
    assert_eq!(o.result.basis_fit, whole.result.basis_fit);
    assert_eq!(o.result.basis_optimum, whole.result.basis_optimum);
    let strip = |mut v: serde_json::Value| {
        v.as_object_mut()
            .unwrap()
            .retain(|k, _| !k.ends_with("seconds"));
        v
    };
    assert_eq!(
        strip(Compare.report(&p, &o).json),
        strip(Compare.report(&p, &whole).json)
    );
    // A share twice is the same share; two of three leave a partial comparison.
    let again = merge(&[shares[0].clone(), shares[0].clone(), shares[1].clone()]).unwrap();
    assert!(again.outcome().unwrap().partial);
    // Another comparison's share is refused naming the field.
    let mut other = shares[1].clone();
    other.compare.budget = 30;
    let e = merge(&[shares[0].clone(), other]).unwrap_err();
    assert!(e.contains("`compare.budget`"), "{e}");
    let mut other = shares[1].clone();
    other.settings.gains.stiffness += 1.0;
    let e = merge(&[shares[0].clone(), other]).unwrap_err();
    assert!(e.contains("`settings.gains.stiffness`"), "{e}");
    // A damaged share is named.
    let mut bad = shares[1].clone();
    bad.k = 4;
    assert!(merge(&[bad]).unwrap_err().contains("shard.k"));
    let mut bad = shares[1].clone();
    bad.tracks[0].seed = 9;
    assert!(merge(&[bad]).unwrap_err().contains("shard.tracks[0]"));
    let mut bad = shares[0].clone();
    bad.tracks[0].curve[0].rms *= 2.0;
    let e = merge(&[shares[0].clone(), bad]).unwrap_err();
    assert!(e.contains("two comparisons with different results"), "{e}");
}
