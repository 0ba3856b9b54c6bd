//! The grid of a gain map: two axes, each one of κ, ζ1, ζ0, Φ, T, dt or a parameter of the
//! world (the mass error, the sensor noise, γ) over a range,
//! linear or logarithmic, with a number of values; the rest of the settings stay. The
//! planar arm's [`Settings`] and an arm's from a file ([`ChainSettings`]) have these fields
//! alike ([`Swept`]), so one `set` serves both.

use std::borrow::Cow;
use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::sim::error::grouped;
use crate::sim::task::chain::ChainSettings;
use crate::sim::task::reality::{ErrorKind, LearningSettings, NoiseSettings, PlantSettings};
use crate::sim::{Gains, LearningGain, Settings};

/// Most values on one axis.
pub const MAX_COUNT: usize = 256;

/// A parameter a gain map can sweep (the field of the learning settings it sets).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Param {
    /// κ, `gains.stiffness` [N/m].
    Kappa,
    /// ζ1, `gains.damping_ratio` [–].
    Zeta1,
    /// ζ0, `gains.joint_damping_scale` [–].
    Zeta0,
    /// Φ (scalar, Φ = φ I₂), `gains.learning_gain` [N·s/m].
    Phi,
    /// T, `task.duration` [s].
    #[serde(rename = "T")]
    Duration,
    /// `task.dt` [s].
    Dt,
    /// The true arm's mass error, `plant.error` `mass=…` (a fraction: 0.2 is +20 %) [–].
    #[serde(rename = "mass_error")]
    MassError,
    /// σ of the noise on the measured x, `noise.x` [m].
    #[serde(rename = "noise_x")]
    NoiseX,
    /// σ of the noise on the measured ẋ, `noise.x_dot` [m/s].
    #[serde(rename = "noise_xdot")]
    NoiseXDot,
    /// γ, the forgetting factor, `learning.forgetting` [–].
    #[serde(rename = "forget")]
    Forget,
}

impl Param {
    pub const ALL: [Param; 10] = [
        Param::Kappa,
        Param::Zeta1,
        Param::Zeta0,
        Param::Phi,
        Param::Duration,
        Param::Dt,
        Param::MassError,
        Param::NoiseX,
        Param::NoiseXDot,
        Param::Forget,
    ];

    /// The name on the command line and in the JSON.
    pub fn name(self) -> &'static str {
        match self {
            Param::Kappa => "kappa",
            Param::Zeta1 => "zeta1",
            Param::Zeta0 => "zeta0",
            Param::Phi => "phi",
            Param::Duration => "T",
            Param::Dt => "dt",
            Param::MassError => "mass_error",
            Param::NoiseX => "noise_x",
            Param::NoiseXDot => "noise_xdot",
            Param::Forget => "forget",
        }
    }

    /// The symbol, for axes and summaries.
    pub fn symbol(self) -> &'static str {
        match self {
            Param::Kappa => "κ",
            Param::Zeta1 => "ζ1",
            Param::Zeta0 => "ζ0",
            Param::Phi => "Φ",
            Param::Duration => "T",
            Param::Dt => "dt",
            Param::MassError => "Δm/m",
            Param::NoiseX => "σ_x",
            Param::NoiseXDot => "σ_v",
            Param::Forget => "γ",
        }
    }

    /// The SI unit ("" for a pure number).
    pub fn unit(self) -> &'static str {
        match self {
            Param::Kappa => "N/m",
            Param::Zeta1 | Param::Zeta0 | Param::MassError | Param::Forget => "",
            Param::Phi => "N·s/m",
            Param::Duration | Param::Dt => "s",
            Param::NoiseX => "m",
            Param::NoiseXDot => "m/s",
        }
    }

    /// The field of the learning settings it sets.
    pub fn field(self) -> &'static str {
        match self {
            Param::Kappa => "gains.stiffness",
            Param::Zeta1 => "gains.damping_ratio",
            Param::Zeta0 => "gains.joint_damping_scale",
            Param::Phi => "gains.learning_gain",
            Param::Duration => "task.duration",
            Param::Dt => "task.dt",
            Param::MassError => "plant.error",
            Param::NoiseX => "noise.x",
            Param::NoiseXDot => "noise.x_dot",
            Param::Forget => "learning.forgetting",
        }
    }

    /// Its value in `s` (Φ: the mean of the diagonal of a matrix gain).
    pub fn get(self, s: &impl Swept) -> f64 {
        let f = s.fields();
        match self {
            Param::Kappa => f.gains.stiffness,
            Param::Zeta1 => f.gains.damping_ratio,
            Param::Zeta0 => f.gains.joint_damping_scale,
            Param::Phi => match f.gains.learning_gain {
                LearningGain::Scalar(v) => v,
                LearningGain::Matrix(m) => 0.5 * (m[0][0] + m[1][1]),
            },
            Param::Duration => f.duration,
            Param::Dt => f.dt,
            Param::MassError => f.plant.error.uniform(ErrorKind::Mass),
            Param::NoiseX => f.noise.x,
            Param::NoiseXDot => f.noise.x_dot,
            Param::Forget => f.learning.forgetting,
        }
    }

    /// Sets it in `s` (Φ becomes the scalar gain φ I).
    pub fn set(self, s: &mut impl Swept, v: f64) {
        let f = s.fields_mut();
        match self {
            Param::Kappa => f.gains.stiffness = v,
            Param::Zeta1 => f.gains.damping_ratio = v,
            Param::Zeta0 => f.gains.joint_damping_scale = v,
            Param::Phi => f.gains.learning_gain = LearningGain::Scalar(v),
            Param::Duration => *f.duration = v,
            Param::Dt => *f.dt = v,
            Param::MassError => f.plant.error.set_uniform(ErrorKind::Mass, v),
            Param::NoiseX => f.noise.x = v,
            Param::NoiseXDot => f.noise.x_dot = v,
            Param::Forget => f.learning.forgetting = v,
        }
    }

    /// The values the parameter can take, and what the check says of one outside:
    /// (lowest, highest, whether the lowest itself is excluded, reason).
    pub fn domain(self) -> (f64, f64, bool, &'static str) {
        match self {
            Param::Kappa
            | Param::Zeta1
            | Param::Zeta0
            | Param::Phi
            | Param::Duration
            | Param::Dt => (0.0, f64::INFINITY, true, "the parameter must be positive"),
            Param::MassError => (-0.9, 0.9, false, "a mass error lies within ±0.9 (±90 %)"),
            Param::NoiseX => (0.0, 0.1, false, "σ_x lies between 0 and 0.1 m"),
            Param::NoiseXDot => (0.0, 10.0, false, "σ_v lies between 0 and 10 m/s"),
            Param::Forget => (0.0, 0.99, false, "γ lies between 0 and 0.99"),
        }
    }

    /// An axis label with its unit: "κ [N/m]".
    pub fn label(self) -> String {
        match self.unit() {
            "" => self.symbol().to_string(),
            u => format!("{} [{u}]", self.symbol()),
        }
    }
}

/// The fields a gain map sets, borrowed from settings that have them.
pub struct Fields<'a> {
    pub gains: &'a Gains,
    /// T [s].
    pub duration: f64,
    pub dt: f64,
    pub plant: &'a PlantSettings,
    pub noise: &'a NoiseSettings,
    pub learning: &'a LearningSettings,
}

/// [`Fields`], to write.
pub struct FieldsMut<'a> {
    pub gains: &'a mut Gains,
    pub duration: &'a mut f64,
    pub dt: &'a mut f64,
    pub plant: &'a mut PlantSettings,
    pub noise: &'a mut NoiseSettings,
    pub learning: &'a mut LearningSettings,
}

/// Settings a gain map sweeps: the planar arm's and an arm's from a file have the same
/// gains, world and learning law (the same types under the same names) and a task with a
/// duration and a step, so every [`Param`] means the same field on both.
pub trait Swept {
    fn fields(&self) -> Fields<'_>;
    fn fields_mut(&mut self) -> FieldsMut<'_>;
}

/// [`Swept`] for settings with the fields under the same names.
macro_rules! swept {
    ($settings:ty) => {
        impl Swept for $settings {
            fn fields(&self) -> Fields<'_> {
                Fields {
                    gains: &self.gains,
                    duration: self.task.duration,
                    dt: self.task.dt,
                    plant: &self.plant,
                    noise: &self.noise,
                    learning: &self.learning,
                }
            }

            fn fields_mut(&mut self) -> FieldsMut<'_> {
                FieldsMut {
                    gains: &mut self.gains,
                    duration: &mut self.task.duration,
                    dt: &mut self.task.dt,
                    plant: &mut self.plant,
                    noise: &mut self.noise,
                    learning: &mut self.learning,
                }
            }
        }
    };
}

swept!(Settings);
swept!(ChainSettings);

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Param {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let p = match s.trim() {
            "kappa" | "κ" | "stiffness" => Param::Kappa,
            "zeta1" | "ζ1" | "damping_ratio" | "damping-ratio" => Param::Zeta1,
            "zeta0" | "ζ0" | "joint_damping_scale" | "joint-damping" => Param::Zeta0,
            "phi" | "Φ" | "learning_gain" | "learning-gain" => Param::Phi,
            "T" | "duration" => Param::Duration,
            "dt" => Param::Dt,
            "mass_error" | "mass-error" => Param::MassError,
            "noise_x" | "noise-x" => Param::NoiseX,
            "noise_xdot" | "noise-xdot" => Param::NoiseXDot,
            "forget" | "gamma" | "γ" => Param::Forget,
            other => {
                return Err(format!(
                    "unknown parameter `{other}`: expected one of kappa, zeta1, zeta0, phi, T, dt, \
                     mass_error, noise_x, noise_xdot, forget"
                ));
            }
        };
        Ok(p)
    }
}

/// How the values of an axis are spaced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    Linear,
    Log,
}

impl Scale {
    pub fn name(self) -> &'static str {
        match self {
            Scale::Linear => "lin",
            Scale::Log => "log",
        }
    }
}

/// One axis of a gain map: `count` values of `param` from `min` to `max`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    pub param: Param,
    pub min: f64,
    pub max: f64,
    pub scale: Scale,
    pub count: usize,
}

impl Axis {
    pub fn new(param: Param, min: f64, max: f64, scale: Scale, count: usize) -> Self {
        Axis {
            param,
            min,
            max,
            scale,
            count,
        }
    }

    /// Refuses an unusable axis: the reason and the bad value.
    pub fn check(&self) -> Result<(), (Cow<'static, str>, f64)> {
        let refused = |reason: &'static str, value: f64| Err((reason.into(), value));
        if !self.min.is_finite() {
            return refused("the range must be finite numbers", self.min);
        }
        if !self.max.is_finite() {
            return refused("the range must be finite numbers", self.max);
        }
        if self.min >= self.max {
            return refused("min must be less than max", self.min);
        }
        if self.scale == Scale::Log && self.min <= 0.0 {
            return refused("a log axis needs a positive range (min > 0)", self.min);
        }
        let (lo, hi, open, reason) = self.param.domain();
        if self.min < lo || (open && self.min <= lo) {
            return refused(reason, self.min);
        }
        if self.max > hi {
            return refused(reason, self.max);
        }
        if self.count == 0 || self.count > MAX_COUNT {
            let reason = format!("the count must be between 1 and {}", grouped(MAX_COUNT));
            return Err((reason.into(), self.count as f64));
        }
        Ok(())
    }

    /// Refuses an unusable axis; the message starts with `option` (`--x`, `--y`).
    pub fn validate(&self, option: &str) -> Result<(), String> {
        self.check().map_err(|(reason, value)| {
            format!(
                "{option}: {reason} (min {}, max {}, count {}; bad value {value})",
                self.min, self.max, self.count
            )
        })
    }

    /// The value at index `i` (0 ..= count − 1): the ends exactly `min` and `max`.
    pub fn value(&self, i: usize) -> f64 {
        if self.count <= 1 || i == 0 {
            return self.min;
        }
        if i + 1 == self.count {
            return self.max;
        }
        let f = i as f64 / (self.count - 1) as f64;
        match self.scale {
            Scale::Linear => self.min + f * (self.max - self.min),
            Scale::Log => (self.min.ln() + f * (self.max.ln() - self.min.ln())).exp(),
        }
    }

    pub fn values(&self) -> Vec<f64> {
        (0..self.count).map(|i| self.value(i)).collect()
    }

    /// Where `v` lies along the axis, 0 at `min`, 1 at `max` (log axes in log v).
    pub fn fraction(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => (v - self.min) / (self.max - self.min),
            Scale::Log => (v.ln() - self.min.ln()) / (self.max.ln() - self.min.ln()),
        }
    }

    /// The value at fraction `f` of the axis (the inverse of [`Axis::fraction`]).
    pub fn at_fraction(&self, f: f64) -> f64 {
        match self.scale {
            Scale::Linear => self.min + f * (self.max - self.min),
            Scale::Log => (self.min.ln() + f * (self.max.ln() - self.min.ln())).exp(),
        }
    }

    /// The spec of the command line: `kappa=1:100:log:32`.
    pub fn spec(&self) -> String {
        format!(
            "{}={}:{}:{}:{}",
            self.param,
            self.min,
            self.max,
            self.scale.name(),
            self.count
        )
    }
}

/// Parses `NAME=MIN:MAX:lin|log:COUNT` (the message does not name the option: clap adds it).
pub fn parse_axis(s: &str) -> Result<Axis, String> {
    let (name, rest) = s.split_once('=').ok_or_else(|| {
        format!(
            "`{s}`: expected NAME=MIN:MAX:lin|log:COUNT, \
             e.g. kappa=1:100:log:32"
        )
    })?;
    let param: Param = name.parse()?;
    let parts: Vec<&str> = rest.split(':').map(str::trim).collect();
    let [min, max, scale, count] = parts.as_slice() else {
        return Err(format!(
            "`{rest}`: expected MIN:MAX:lin|log:COUNT, e.g. 1:100:log:32"
        ));
    };
    let num = |what: &str, v: &str| {
        v.parse::<f64>()
            .map_err(|e| format!("{what} `{v}` is not a number: {e}"))
    };
    let scale = match *scale {
        "lin" | "linear" => Scale::Linear,
        "log" => Scale::Log,
        other => return Err(format!("scale `{other}`: expected lin or log")),
    };
    let count = count
        .parse::<usize>()
        .map_err(|e| format!("count `{count}` is not a whole number: {e}"))?;
    let axis = Axis::new(param, num("min", min)?, num("max", max)?, scale, count);
    // clap names the option in front of this message.
    axis.check()
        .map_err(|(reason, value)| format!("{reason}, got {value}"))?;
    Ok(axis)
}

pub use crate::sim::tools::shard::{Shard, parse_shard};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_and_span_their_range() {
        let a = parse_axis("kappa=1:100:log:3").unwrap();
        assert_eq!(a, Axis::new(Param::Kappa, 1.0, 100.0, Scale::Log, 3));
        let v = a.values();
        assert_eq!(v[0], 1.0);
        assert!((v[1] - 10.0).abs() < 1e-12);
        assert_eq!(v[2], 100.0);
        assert!((a.fraction(10.0) - 0.5).abs() < 1e-12);
        let b = parse_axis("T=1:3:lin:5").unwrap();
        assert_eq!(b.values(), [1.0, 1.5, 2.0, 2.5, 3.0]);
        assert_eq!(parse_axis(&b.spec()), Ok(b));
        assert_eq!(parse_axis("zeta1 = 0.5:4:lin:1").unwrap().values(), [0.5]);
    }

    #[test]
    fn bad_axes_are_refused_with_the_reason() {
        for (spec, needle) in [
            ("nope=1:2:lin:4", "unknown parameter `nope`"),
            ("kappa=2:1:lin:4", "less than max, got 2"),
            ("kappa=1:1:lin:4", "less than max"),
            ("kappa=0:10:log:4", "positive range"),
            ("kappa=-1:10:log:4", "positive range"),
            ("kappa=1:10:log:0", "between 1 and 256"),
            ("kappa=1:10:log:257", "between 1 and 256"),
            ("kappa=1:10:cubic:4", "scale `cubic`"),
            ("kappa=1:10:log", "expected MIN:MAX"),
            ("kappa", "expected NAME="),
        ] {
            let e = parse_axis(spec).unwrap_err();
            assert!(e.contains(needle), "{spec}: {e}");
        }
        let a = Axis::new(Param::Phi, 0.0, 1.0, Scale::Log, 4);
        assert!(a.validate("--y").unwrap_err().starts_with("--y:"));
    }

    #[test]
    fn parameters_set_the_fields_they_name() {
        let mut s = crate::sim::task::presets::paper();
        for (i, p) in Param::ALL.into_iter().enumerate() {
            let v = 0.001 * (i + 1) as f64;
            p.set(&mut s, v);
            assert_eq!(p.get(&s), v, "{p}");
            assert_eq!(p.name().parse::<Param>(), Ok(p));
        }
    }

    #[test]
    fn shards_split_the_cells() {
        let s = parse_shard("2/3").unwrap();
        assert_eq!(
            (0..7).filter(|&i| s.contains(i)).collect::<Vec<_>>(),
            [1, 4]
        );
        for bad in ["0/3", "4/3", "1/0", "3", "a/2"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
    }
}
