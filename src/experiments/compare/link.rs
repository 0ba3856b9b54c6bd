//! The comparison's settings in a link (`&p=…`): learners joined by `+`, then budget,
//! seeds, B, K, σ0, the schedule (`decay:λ`, `fitted:fraction` or `adapt:floor`), h, the
//! first seed, what is counted (`all` or `perturbed`), the basis optimum (`1` or `0`) and
//! the rollouts reused, comma-separated (a link without the last three: all, 1, 0).

use super::cli::parse_learners;
use crate::sim::paper::compare::{CompareSettings, Count};
use crate::sim::paper::reward::{Schedule, SearchSettings};

/// The settings in a link.
pub fn link(p: &CompareSettings) -> String {
    let learners: Vec<&str> = p.learners.iter().map(|l| l.key()).collect();
    let s = &p.search;
    let schedule = match s.schedule {
        Schedule::Decay(l) => format!("decay:{l}"),
        Schedule::Adapt { floor } => format!("adapt:{floor}"),
        Schedule::Fitted { fraction } => format!("fitted:{fraction}"),
    };
    let count = match p.count {
        Count::All => "all",
        Count::Perturbed => "perturbed",
    };
    format!(
        "{},{},{},{},{},{},{schedule},{},{},{count},{},{}",
        learners.join("+"),
        p.budget,
        p.seeds,
        p.basis,
        s.rollouts_per_update,
        s.sigma0,
        s.eliteness,
        s.seed,
        u8::from(p.basis_optimum),
        s.reuse
    )
}

/// The settings of a link written by [`link`]; `None` when it does not parse or is out
/// of range.
pub fn from_link(text: &str) -> Option<CompareSettings> {
    let parts: Vec<&str> = text.split(',').collect();
    let (head, tail) = parts.split_at(parts.len().min(9));
    let [learners, budget, seeds, basis, k, sigma0, schedule, h, seed] = head else {
        return None;
    };
    let (count, optimum, reuse) = match tail {
        [] => (Count::All, true, 0),
        [count, optimum, reuse] => (
            match *count {
                "all" => Count::All,
                "perturbed" => Count::Perturbed,
                _ => return None,
            },
            match *optimum {
                "1" => true,
                "0" => false,
                _ => return None,
            },
            reuse.parse().ok()?,
        ),
        _ => return None,
    };
    let schedule = match schedule.split_once(':')? {
        ("decay", l) => Schedule::Decay(l.parse().ok()?),
        ("fitted", f) => Schedule::Fitted {
            fraction: f.parse().ok()?,
        },
        ("adapt", f) => Schedule::Adapt {
            floor: f.parse().ok()?,
        },
        _ => return None,
    };
    let p = CompareSettings {
        learners: parse_learners(&learners.replace('+', ",")).ok()?.0,
        budget: budget.parse().ok()?,
        seeds: seeds.parse().ok()?,
        basis: basis.parse().ok()?,
        search: SearchSettings {
            rollouts_per_update: k.parse().ok()?,
            sigma0: sigma0.parse().ok()?,
            schedule,
            eliteness: h.parse().ok()?,
            seed: seed.parse().ok()?,
            reuse,
        },
        arm: None,
        count,
        basis_optimum: optimum,
        shard: None,
    };
    p.validate().is_ok().then_some(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::paper::compare::Learner;

    #[test]
    fn the_link_round_trips_and_refuses_what_is_out_of_range() {
        let mut p = CompareSettings::default();
        assert_eq!(from_link(&link(&p)), Some(p.clone()));
        p.learners = vec![Learner::Pibb, Learner::Ilc];
        p.search.schedule = Schedule::Adapt { floor: 0.1 };
        p.search.sigma0 = 0.25;
        assert_eq!(from_link(&link(&p)), Some(p.clone()));
        p.count = Count::Perturbed;
        p.basis_optimum = false;
        p.search.schedule = Schedule::Decay(0.99);
        p.search.reuse = 5;
        assert_eq!(from_link(&link(&p)), Some(p.clone()));
        assert!(!link(&p).contains(['&', '=', '#', '%', ' ']));
        // A link of before: everything counted, the optimum searched.
        let old = from_link("ilc+pi2,100,5,20,10,0.5,decay:0.95,10,1").unwrap();
        assert!(old.count == Count::All && old.basis_optimum);
        assert_eq!(
            from_link("ilc,100,5,20,10,0.5,decay:0.95,10,1,some,1,0"),
            None
        );
        assert_eq!(from_link("ilc,100,5,20,10,0.5,decay:0.95,10,1,all,1"), None);
        assert_eq!(from_link("ilc,0,5,20,10,0.5,decay:0.95,10,1"), None);
        assert_eq!(from_link("nope,100,5,20,10,0.5,decay:0.95,10,1"), None);
        assert_eq!(from_link("ilc,100"), None);
    }
}
