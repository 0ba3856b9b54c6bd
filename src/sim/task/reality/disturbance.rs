//! `[disturbance]`: forces on the endpoint from outside, which the controllers do not know,
//! written as a spec (the grammar of [`super::spec`]) on the command line and in the
//! link: `const=FX,FY` [N], `curl=B` [N·s/m], `random=SIGMA` [N], several joined by `;`,
//! or `none`.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::limits::{MAX_CURL, MAX_FORCE, check_sigma};
use super::spec::{self, SpecError, SpecKind};
use crate::sim::error::{SimError, require_finite};

/// A kind of force of a disturbance spec.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceKind {
    /// `const=FX,FY` (also `constant=`).
    Constant,
    /// `curl=B`.
    Curl,
    /// `random=SIGMA`.
    Random,
}

impl SpecKind for ForceKind {
    const WHAT: &'static str = "disturbance";
    const ALL: &'static [ForceKind] = &[ForceKind::Constant, ForceKind::Curl, ForceKind::Random];
    const SEP: char = ';';
    const NONE: &'static [&'static str] = &["none"];
    const EXAMPLE: &'static str = "const=FX,FY, curl=B or random=SIGMA";

    fn name(self) -> &'static str {
        match self {
            ForceKind::Constant => "const",
            ForceKind::Curl => "curl",
            ForceKind::Random => "random",
        }
    }

    fn reads(self, word: &str) -> bool {
        word == self.name() || (self == ForceKind::Constant && word == "constant")
    }
}

/// `[disturbance]`: forces on the endpoint from outside. The constant force and the curl
/// field repeat every trial (learning can take them away); the random force changes from
/// trial to trial (it cannot). As a spec (`FromStr`, `Display`) it is the forces; the
/// seed is not part of it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceSettings {
    /// A constant force on the endpoint [N].
    #[serde(default)]
    pub constant: [f64; 2],
    /// A curl field F = B (ẏ, −ẋ), the force field of motor-adaptation studies [N·s/m].
    #[serde(default)]
    pub curl: f64,
    /// A constant force per trial with components drawn from N(0, σ²) [N].
    #[serde(default)]
    pub random: f64,
    #[serde(default)]
    pub seed: u64,
}

impl DisturbanceSettings {
    pub fn is_off(&self) -> bool {
        self.constant == [0.0; 2] && self.curl == 0.0 && self.random == 0.0
    }

    /// The forces of `spec` with this seed.
    pub fn with_forces_of(&self, spec: &DisturbanceSettings) -> DisturbanceSettings {
        DisturbanceSettings {
            seed: self.seed,
            ..spec.clone()
        }
    }

    /// Checks the sizes: finite, |F| ≤ 100 N, |B| ≤ 1000 N·s/m, 0 ≤ σ ≤ 100 N.
    pub fn check(&self) -> Result<(), SimError> {
        for (i, f) in self.constant.iter().enumerate() {
            require_finite(&format!("disturbance.constant[{i}]"), *f)?;
            if f.abs() > MAX_FORCE {
                return Err(SimError::invalid(
                    format!("disturbance.constant[{i}]"),
                    *f,
                    "at most 100 N",
                ));
            }
        }
        let curl = require_finite("disturbance.curl", self.curl)?;
        if curl.abs() > MAX_CURL {
            return Err(SimError::invalid(
                "disturbance.curl",
                curl,
                "at most 1000 N·s/m",
            ));
        }
        check_sigma(
            "disturbance.random",
            self.random,
            MAX_FORCE,
            "at most 100 N",
        )?;
        Ok(())
    }
}

impl fmt::Display for DisturbanceSettings {
    /// The forces as a spec (`none` when off).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut items = Vec::new();
        if self.constant != [0.0; 2] {
            items.push(format!("const={},{}", self.constant[0], self.constant[1]));
        }
        if self.curl != 0.0 {
            items.push(format!("curl={}", self.curl));
        }
        if self.random != 0.0 {
            items.push(format!("random={}", self.random));
        }
        f.write_str(&spec::join::<ForceKind>(&items))
    }
}

impl FromStr for DisturbanceSettings {
    type Err = SpecError;

    /// The forces of a spec, their sizes checked (seed 0).
    fn from_str(s: &str) -> Result<Self, SpecError> {
        let mut d = DisturbanceSettings::default();
        for item in spec::items::<ForceKind>(s)? {
            let mut forces = Vec::new();
            for n in &item.numbers {
                if n.percent {
                    return Err(item.error("a force is given in N, not in per cent"));
                }
                if !n.value.is_finite() {
                    return Err(item.error(format!("`{}` is not a finite number", n.value)));
                }
                forces.push(n.value);
            }
            match item.kind {
                ForceKind::Constant => match forces.as_slice() {
                    [fx, fy] => d.constant = [*fx, *fy],
                    _ => return Err(item.error("expected const=FX,FY in N")),
                },
                ForceKind::Curl => d.curl = item.one("B in N·s/m")?.value,
                ForceKind::Random => d.random = item.one("σ in N")?.value,
            }
        }
        d.check()?;
        Ok(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn disturbance_specs_parse_and_bad_sizes_are_named() {
        let d: DisturbanceSettings = "const=1,0".parse().unwrap();
        assert_eq!(d.constant, [1.0, 0.0]);
        let d: DisturbanceSettings = "curl=10; random=0.5".parse().unwrap();
        assert_eq!((d.constant, d.curl, d.random), ([0.0; 2], 10.0, 0.5));
        assert_eq!(d.to_string(), "curl=10;random=0.5");
        assert_eq!(
            "constant=[1,2]"
                .parse::<DisturbanceSettings>()
                .unwrap()
                .constant,
            [1.0, 2.0]
        );
        assert!("none".parse::<DisturbanceSettings>().unwrap().is_off());
        assert_eq!(DisturbanceSettings::default().to_string(), "none");
        let seeded = DisturbanceSettings {
            seed: 7,
            ..Default::default()
        };
        let d = seeded.with_forces_of(&"const=1,-0.5;curl=10".parse().unwrap());
        assert_eq!((d.seed, d.constant, d.curl), (7, [1.0, -0.5], 10.0));
        for (bad, says) in [
            ("wind=3", "`wind` is not a kind of disturbance"),
            ("const=1", "FX,FY"),
            ("curl=inf", "finite"),
            ("random=-1", "negative"),
            ("const=1000,0", "100 N"),
            ("", "empty"),
            ("const=1,0;const=2,0", "`const` is given twice"),
            ("const=1,0;constant=2,0", "twice"),
            ("curl=10%", "per cent"),
            ("curl=1,2", "one number"),
            ("curl=10;", "an empty item"),
        ] {
            let err = bad.parse::<DisturbanceSettings>().unwrap_err().to_string();
            assert!(err.contains(says), "{bad}: {err}");
        }
    }
}
