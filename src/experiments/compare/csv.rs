//! The comparison's curves as CSV (`bernstein compare --csv FILE`, the app's Export menu).

use std::fmt::Write as _;

use super::CompareOutcome;

impl CompareOutcome {
    /// Every learner's curve as CSV: one row per point (the model, the basis fit and the
    /// basis optimum at 0 rollouts, no spread) [m].
    pub fn csv(&self) -> String {
        let mut s = String::from("learner,rollouts,rms_median_m,rms_q25_m,rms_q75_m\n");
        for l in &self.result.learners {
            if l.curve.is_empty() {
                let v = l.final_rms;
                let _ = writeln!(s, "{},0,{v},{v},{v}", l.learner.key());
            }
            for p in &l.curve {
                let _ = writeln!(
                    s,
                    "{},{},{},{},{}",
                    l.learner.key(),
                    p.rollouts,
                    p.rms_median,
                    p.rms_q25,
                    p.rms_q75
                );
            }
        }
        for (key, line) in [
            ("basis_fit", &self.result.basis_fit),
            ("basis_optimum", &self.result.basis_optimum),
        ] {
            if let Some((f, _)) = line {
                let _ = writeln!(s, "{key},0,{f},{f},{f}");
            }
        }
        s
    }
}
