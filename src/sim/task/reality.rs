//! The world the controllers do not know: a true arm that differs from the model, noise on
//! what is measured, forces from outside, and the robust options of the learning law. Each
//! is a table of a preset (`[plant]`, `[noise]`, `[disturbance]`, `[learning]`); absent, the
//! run is the paper's, bit for bit.
//!
//! A model error is written as a spec, the same in a preset, on the command line and in
//! the link: `mass=+20%,com=-5%,inertia=+10%,damping=+50%,length=+1%` scales every joint's
//! parameter of that kind, `mass=[+20%,0,0,-10%]` one per joint, and `random=0.2` scales
//! each parameter by a further 1 + U(−0.2, 0.2) drawn from `plant.seed`.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::sim::error::{SimError, require_finite};
use crate::sim::mechanics::arm::ArmParams;
use crate::sim::mechanics::spatial::SpatialArmParams;
use crate::sim::tools::random::XorShift;

/// The kinds of arm parameter a model error can scale, in spec order.
pub const ERROR_KINDS: [&str; 5] = ["mass", "com", "inertia", "damping", "length"];
/// Their places in [`ERROR_KINDS`] and [`PlantError::scales`].
const MASS: usize = 0;
const COM: usize = 1;
const INERTIA: usize = 2;
const DAMPING: usize = 3;
const LENGTH: usize = 4;

/// The stream of [`XorShift::stream`] the true arm is drawn from.
const TRUE_ARM_STREAM: u64 = 3;

/// Largest relative error of one parameter: ±90 % (a scale of 0.1 … 1.9).
pub const MAX_RELATIVE_ERROR: f64 = 0.9;

/// A relative error of one kind of parameter (a fraction: 0.2 is +20 %).
#[derive(Debug, Clone, PartialEq)]
pub enum Scale {
    /// The same for every joint.
    All(f64),
    /// One per joint.
    PerJoint(Vec<f64>),
}

impl Scale {
    fn at(&self, joint: usize) -> f64 {
        match self {
            Scale::All(e) => *e,
            Scale::PerJoint(v) => v.get(joint).copied().unwrap_or(0.0),
        }
    }

    fn is_zero(&self) -> bool {
        match self {
            Scale::All(e) => *e == 0.0,
            Scale::PerJoint(v) => v.iter().all(|e| *e == 0.0),
        }
    }
}

/// How the true arm differs from the model, per kind of parameter (see the module
/// documentation for the spec it is written as).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlantError {
    /// Relative errors by kind, in the order of [`ERROR_KINDS`]; `None`: exact.
    pub scales: [Option<Scale>; 5],
    /// Each parameter further scaled by 1 + U(−r, r) (0: none).
    pub random: f64,
}

impl PlantError {
    /// An error of one kind (one of [`ERROR_KINDS`]) on every joint.
    pub fn of(kind: &str, fraction: f64) -> Self {
        let mut e = PlantError::default();
        e.set_uniform(kind, fraction);
        e
    }

    /// Sets the error of one kind (one of [`ERROR_KINDS`]; any other is ignored) to the
    /// same fraction on every joint.
    pub fn set_uniform(&mut self, kind: &str, fraction: f64) {
        if let Some(k) = ERROR_KINDS.iter().position(|n| *n == kind) {
            self.scales[k] = Some(Scale::All(fraction));
        }
    }

    /// No error: the true arm is the model.
    pub fn is_exact(&self) -> bool {
        self.random == 0.0 && self.scales.iter().flatten().all(Scale::is_zero)
    }

    /// The error of one kind on every joint when it is written that way (0 when absent).
    pub fn uniform(&self, kind: &str) -> f64 {
        ERROR_KINDS
            .iter()
            .position(|n| *n == kind)
            .and_then(|k| match &self.scales[k] {
                Some(Scale::All(e)) => Some(*e),
                _ => None,
            })
            .unwrap_or(0.0)
    }

    /// The true arm's parameters from the model's: each scaled by its error and, with
    /// `random`, by a draw from `seed` (the same seed, the same arm).
    pub fn true_params(&self, nominal: &ArmParams, seed: u64) -> Result<ArmParams, SimError> {
        let mut out = nominal.clone();
        self.scale(
            seed,
            [
                (MASS, &mut out.masses),
                (COM, &mut out.com),
                (INERTIA, &mut out.inertias),
                (DAMPING, &mut out.joint_damping),
                (LENGTH, &mut out.lengths),
            ],
        )?;
        com_on_links(&mut out.com, &out.lengths);
        Ok(out)
    }

    /// The true handwriting arm's parameters from the model's: masses, centres of mass,
    /// inertias (transverse and axial) and damping as [`PlantError::true_params`]; a
    /// length error is refused (the handwriting loop maps the force through the arm's own
    /// Jacobian).
    pub fn true_spatial_params(
        &self,
        nominal: &SpatialArmParams,
        seed: u64,
    ) -> Result<SpatialArmParams, SimError> {
        if self.scales[LENGTH].as_ref().is_some_and(|s| !s.is_zero()) {
            return Err(SimError::Preset {
                name: "plant.error".into(),
                message: "handwriting models errors of mass, com, inertia and damping; \
                          not of the link lengths"
                    .into(),
            });
        }
        let mut out = nominal.clone();
        self.scale(
            seed,
            [
                (MASS, &mut out.masses),
                (COM, &mut out.com),
                (INERTIA, &mut out.inertias),
                (INERTIA, &mut out.axial_inertias),
                (DAMPING, &mut out.joint_damping),
            ],
        )?;
        com_on_links(&mut out.com, &out.lengths);
        Ok(out)
    }

    /// Scales each list of parameters by the error of its kind (an index of
    /// [`ERROR_KINDS`]) and the random part, drawn from `seed` in the lists' order.
    fn scale<const L: usize>(
        &self,
        seed: u64,
        lists: [(usize, &mut Vec<f64>); L],
    ) -> Result<(), SimError> {
        let mut rng = XorShift::stream(seed, TRUE_ARM_STREAM, 0);
        for (k, list) in lists {
            if let Some(Scale::PerJoint(v)) = &self.scales[k]
                && v.len() != list.len()
            {
                return Err(SimError::WrongLength {
                    field: format!("plant.error ({})", ERROR_KINDS[k]),
                    got: v.len(),
                    expected: list.len(),
                });
            }
            for (j, p) in list.iter_mut().enumerate() {
                let e = self.scales[k].as_ref().map_or(0.0, |s| s.at(j));
                let r = if self.random > 0.0 {
                    self.random * (2.0 * rng.uniform() - 1.0)
                } else {
                    0.0
                };
                *p *= (1.0 + e) * (1.0 + r);
            }
        }
        Ok(())
    }
}

/// The centre of mass stays on its link when the error moves it past the link's end.
fn com_on_links(com: &mut [f64], lengths: &[f64]) {
    for (c, l) in com.iter_mut().zip(lengths) {
        *c = c.min(*l);
    }
}

fn percent(v: f64) -> String {
    let p = v * 100.0;
    // The percentage as f64 prints it (shortest digits that read back to it).
    if p >= 0.0 {
        format!("+{p}%")
    } else {
        format!("{p}%")
    }
}

impl fmt::Display for PlantError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut items = Vec::new();
        for (k, s) in self.scales.iter().enumerate() {
            match s {
                Some(Scale::All(e)) if *e != 0.0 => {
                    items.push(format!("{}={}", ERROR_KINDS[k], percent(*e)))
                }
                Some(Scale::PerJoint(v)) if v.iter().any(|e| *e != 0.0) => items.push(format!(
                    "{}=[{}]",
                    ERROR_KINDS[k],
                    v.iter().map(|e| percent(*e)).collect::<Vec<_>>().join(",")
                )),
                _ => {}
            }
        }
        if self.random != 0.0 {
            items.push(format!("random={}", self.random));
        }
        if items.is_empty() {
            f.write_str("none")
        } else {
            f.write_str(&items.join(","))
        }
    }
}

/// One relative error, `+20%`, `-5%`, `0` (or `0%`), within ±[`MAX_RELATIVE_ERROR`].
fn parse_percent(kind: &str, s: &str) -> Result<f64, String> {
    let s = s.trim();
    let number = match s.strip_suffix('%') {
        Some(n) => n.trim(),
        None if s.parse::<f64>() == Ok(0.0) => s,
        None => {
            return Err(format!(
                "`{kind}={s}`: give the error as a percentage, e.g. {kind}=+20%"
            ));
        }
    };
    let p: f64 = number
        .parse()
        .map_err(|_| format!("`{kind}`: `{s}` is not a percentage such as +20%"))?;
    let e = p / 100.0;
    if !e.is_finite() || e.abs() > MAX_RELATIVE_ERROR {
        return Err(format!(
            "`{kind}={s}`: a relative error must lie within ±90 % (the true parameter stays positive)"
        ));
    }
    Ok(e)
}

/// Splits `a=1,b=[1,2],c=3` at the commas outside brackets.
fn split_items(s: &str) -> Vec<&str> {
    let (mut out, mut depth, mut start) = (Vec::new(), 0i32, 0);
    for (i, c) in s.char_indices() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            ',' if depth == 0 => {
                out.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&s[start..]);
    out
}

impl FromStr for PlantError {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let mut e = PlantError::default();
        let s = s.trim();
        if s.is_empty() || s == "none" || s == "exact" {
            return Ok(e);
        }
        for item in split_items(s) {
            let item = item.trim();
            let Some((kind, value)) = item.split_once('=') else {
                return Err(format!(
                    "`{item}`: expected KIND=VALUE, e.g. mass=+20% (kinds: {}, random)",
                    ERROR_KINDS.join(", ")
                ));
            };
            let (kind, value) = (kind.trim(), value.trim());
            if kind == "random" {
                let r = match value.strip_suffix('%') {
                    Some(p) => p.trim().parse::<f64>().map(|p| p / 100.0),
                    None => value.parse::<f64>(),
                }
                .map_err(|_| format!("`random={value}`: expected a number such as 0.2"))?;
                if !(0.0..=MAX_RELATIVE_ERROR).contains(&r) {
                    return Err(format!(
                        "`random={value}`: the spread must lie between 0 and 0.9"
                    ));
                }
                e.random = r;
                continue;
            }
            let Some(k) = ERROR_KINDS.iter().position(|n| *n == kind) else {
                return Err(format!(
                    "unknown kind `{kind}` (kinds: {}, random)",
                    ERROR_KINDS.join(", ")
                ));
            };
            if e.scales[k].is_some() {
                return Err(format!("`{kind}` is given twice"));
            }
            e.scales[k] = Some(match value.strip_prefix('[') {
                Some(rest) => {
                    let inner = rest
                        .strip_suffix(']')
                        .ok_or_else(|| format!("`{kind}={value}`: the list has no closing ]"))?;
                    Scale::PerJoint(
                        inner
                            .split(',')
                            .map(|v| parse_percent(kind, v))
                            .collect::<Result<_, _>>()?,
                    )
                }
                None => Scale::All(parse_percent(kind, value)?),
            });
        }
        Ok(e)
    }
}

impl Serialize for PlantError {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

impl<'de> Deserialize<'de> for PlantError {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// `[plant]`: the true arm, as the model's parameters and an error.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantSettings {
    /// How the true arm differs from the model (a spec, see the module documentation).
    #[serde(default)]
    pub error: PlantError,
    /// The seed of the `random` part of the error.
    #[serde(default)]
    pub seed: u64,
}

impl PlantSettings {
    pub fn is_exact(&self) -> bool {
        self.error.is_exact()
    }
}

/// `[noise]`: Gaussian noise on what the sensors measure, fresh at every sample of every
/// trial, drawn from `seed` and the trial's number.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSettings {
    /// σ of the measured endpoint position, per axis [m].
    #[serde(default)]
    pub x: f64,
    /// σ of the measured endpoint velocity, per axis [m/s].
    #[serde(default)]
    pub x_dot: f64,
    /// σ of the measured pressing force (handwriting) [N].
    #[serde(default)]
    pub force: f64,
    #[serde(default)]
    pub seed: u64,
}

impl NoiseSettings {
    pub fn is_off(&self) -> bool {
        self.x == 0.0 && self.x_dot == 0.0 && self.force == 0.0
    }
}

/// `[disturbance]`: forces on the endpoint from outside, which the controllers do not
/// know. The constant force and the curl field repeat every trial (learning can take them
/// away); the random force changes from trial to trial (it cannot).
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

    /// The disturbance written as the command line takes it (`none` when off).
    pub fn spec(&self) -> String {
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
        if items.is_empty() {
            "none".into()
        } else {
            items.join(";")
        }
    }

    /// Reads `const=FX,FY`, `curl=B`, `random=SIGMA`, or several joined by `;`
    /// (`none`: off); the seed is kept.
    pub fn parse_spec(&mut self, s: &str) -> Result<(), String> {
        let seed = self.seed;
        *self = DisturbanceSettings {
            seed,
            ..Default::default()
        };
        let s = s.trim();
        if s.is_empty() || s == "none" {
            return Ok(());
        }
        for item in s.split(';') {
            let item = item.trim();
            let (kind, value) = item
                .split_once('=')
                .ok_or_else(|| format!("`{item}`: expected const=FX,FY, curl=B or random=SIGMA"))?;
            let number = |v: &str| -> Result<f64, String> {
                v.trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| format!("`{item}`: `{}` is not a finite number", v.trim()))
            };
            match kind.trim() {
                "const" | "constant" => {
                    let (fx, fy) = value
                        .split_once(',')
                        .ok_or_else(|| format!("`{item}`: expected const=FX,FY in N"))?;
                    self.constant = [number(fx)?, number(fy)?];
                }
                "curl" => self.curl = number(value)?,
                "random" => self.random = number(value)?,
                k => {
                    return Err(format!(
                        "unknown disturbance `{k}` (kinds: const=FX,FY, curl=B, random=SIGMA)"
                    ));
                }
            }
        }
        self.check().map_err(|e| e.to_string())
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

/// Largest disturbance force [N].
pub const MAX_FORCE: f64 = 100.0;
/// Largest curl-field gain [N·s/m].
pub const MAX_CURL: f64 = 1000.0;
/// Largest noise on the measured position [m] and velocity [m/s].
pub const MAX_NOISE_X: f64 = 0.1;
pub const MAX_NOISE_X_DOT: f64 = 10.0;

fn check_sigma(field: &str, v: f64, max: f64, reason: &'static str) -> Result<f64, SimError> {
    let v = require_finite(field, v)?;
    if v < 0.0 {
        return Err(SimError::invalid(
            field,
            v,
            "a standard deviation must not be negative",
        ));
    }
    if v > max {
        return Err(SimError::invalid(field, v, reason));
    }
    Ok(v)
}

impl NoiseSettings {
    /// Checks the standard deviations: finite, ≥ 0 and below 0.1 m, 10 m/s, 100 N.
    pub fn check(&self) -> Result<(), SimError> {
        check_sigma("noise.x", self.x, MAX_NOISE_X, "at most 0.1 m")?;
        check_sigma("noise.x_dot", self.x_dot, MAX_NOISE_X_DOT, "at most 10 m/s")?;
        check_sigma("noise.force", self.force, MAX_FORCE, "at most 100 N")?;
        Ok(())
    }
}

/// `[learning]`: the robust options of the learning law, off by default (the paper's
/// eq. (41)): v_{k+1} = Q[(1 − γ) v_k − Φ Δẋ_k].
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LearningSettings {
    /// γ, the forgetting factor, 0 ≤ γ < 1 [–].
    #[serde(default)]
    pub forgetting: f64,
    /// The cut-off of a zero-phase low-pass Q-filter on the learned signal [Hz]; absent:
    /// no filter.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q_filter_hz: Option<f64>,
}

impl LearningSettings {
    pub fn is_paper(&self) -> bool {
        self.forgetting == 0.0 && self.q_filter_hz.is_none()
    }

    /// Checks γ ∈ [0, 1) and a cut-off between 0 and the Nyquist frequency 1/(2 dt).
    pub fn check(&self, dt: f64) -> Result<(), SimError> {
        let g = require_finite("learning.forgetting", self.forgetting)?;
        if !(0.0..1.0).contains(&g) {
            return Err(SimError::invalid(
                "learning.forgetting",
                g,
                "γ must lie in [0, 1)",
            ));
        }
        if let Some(hz) = self.q_filter_hz {
            let hz = crate::sim::error::require_positive("learning.q_filter_hz", hz)?;
            if hz >= 0.5 / dt {
                return Err(SimError::invalid(
                    "learning.q_filter_hz",
                    hz,
                    "must be below the Nyquist frequency 1/(2 dt)",
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_round_trip_and_bad_ones_are_refused() {
        for s in [
            "mass=+20%",
            "mass=+20%,com=-5%,inertia=+10%,damping=+50%,length=+1%",
            "mass=[+20%,+0%,+0%,-10%]",
            "random=0.3",
            "length=-2.5%,random=0.1",
        ] {
            let e: PlantError = s.parse().unwrap();
            assert!(!e.is_exact(), "{s}");
            assert_eq!(e.to_string().parse::<PlantError>().unwrap(), e, "{s}");
        }
        assert!("none".parse::<PlantError>().unwrap().is_exact());
        assert!("mass=0".parse::<PlantError>().unwrap().is_exact());
        for (bad, says) in [
            ("mass=+20", "percentage"),
            ("length=-100%", "±90"),
            ("weight=+5%", "unknown kind `weight`"),
            ("mass=NaN%", "±90"),
            ("mass=[+1%,2%", "closing"),
            ("random=-0.1", "between 0 and 0.9"),
            ("mass=+1%,mass=+2%", "twice"),
            ("mass", "KIND=VALUE"),
        ] {
            let err = bad.parse::<PlantError>().unwrap_err();
            assert!(err.contains(says), "{bad}: {err}");
        }
    }

    #[test]
    fn the_true_arm_scales_each_kind_and_the_seed_draws_the_same_arm() {
        // An arm of four links (the numbers of the paper's preset).
        let nominal = ArmParams {
            lengths: vec![0.28, 0.28, 0.095, 0.09],
            masses: vec![1.96, 1.12, 0.395, 0.025],
            com: vec![0.122, 0.120, 0.048, 0.041],
            inertias: vec![0.0159, 0.0081, 3.1e-4, 1.7e-5],
            joint_damping: vec![0.862, 0.569, 0.129, 0.0356],
        };
        let e: PlantError = "mass=+20%,length=[+1%,0,0,-1%]".parse().unwrap();
        let t = e.true_params(&nominal, 0).unwrap();
        for j in 0..4 {
            assert_eq!(t.masses[j], nominal.masses[j] * 1.2);
            assert_eq!(t.inertias[j], nominal.inertias[j]);
        }
        assert_eq!(t.lengths[0], nominal.lengths[0] * 1.01);
        assert_eq!(t.lengths[1], nominal.lengths[1]);
        assert_eq!(t.lengths[3], nominal.lengths[3] * 0.99);
        let r: PlantError = "random=0.3".parse().unwrap();
        let (a, b, c) = (
            r.true_params(&nominal, 1).unwrap(),
            r.true_params(&nominal, 1).unwrap(),
            r.true_params(&nominal, 2).unwrap(),
        );
        assert_eq!(a, b);
        assert_ne!(a, c);
        for j in 0..4 {
            let s = a.masses[j] / nominal.masses[j];
            assert!((0.7..=1.3).contains(&s), "{s}");
        }
        let wrong: PlantError = "mass=[+1%,0]".parse().unwrap();
        assert!(matches!(
            wrong.true_params(&nominal, 0),
            Err(SimError::WrongLength { got: 2, .. })
        ));
    }

    #[test]
    fn disturbance_specs_parse_and_bad_sizes_are_named() {
        let mut d = DisturbanceSettings::default();
        d.parse_spec("const=1,0").unwrap();
        assert_eq!(d.constant, [1.0, 0.0]);
        d.parse_spec("curl=10;random=0.5").unwrap();
        assert_eq!((d.constant, d.curl, d.random), ([0.0; 2], 10.0, 0.5));
        assert_eq!(d.spec(), "curl=10;random=0.5");
        for (bad, says) in [
            ("wind=3", "unknown disturbance"),
            ("const=1", "FX,FY"),
            ("curl=inf", "finite"),
            ("random=-1", "negative"),
            ("const=1000,0", "100 N"),
        ] {
            let err = d.parse_spec(bad).unwrap_err();
            assert!(err.contains(says), "{bad}: {err}");
        }
    }
}
