//! Built-in presets (`assets/presets/*.toml`, embedded in the binary) and preset files.

use super::experiment::Settings;
use crate::sim::error::SimError;

/// (name, TOML source) of every built-in preset.
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "paper-alpha",
        include_str!("../../../assets/presets/paper-alpha.toml"),
    ),
    (
        "paper-alpha-gravity",
        include_str!("../../../assets/presets/paper-alpha-gravity.toml"),
    ),
    (
        "paper-alpha-gravity-uncompensated",
        include_str!("../../../assets/presets/paper-alpha-gravity-uncompensated.toml"),
    ),
    // The gallery of written curves.
    (
        "greek-beta",
        include_str!("../../../assets/presets/greek-beta.toml"),
    ),
    (
        "letter-a",
        include_str!("../../../assets/presets/letter-a.toml"),
    ),
    (
        "letter-e",
        include_str!("../../../assets/presets/letter-e.toml"),
    ),
    (
        "figure-eight",
        include_str!("../../../assets/presets/figure-eight.toml"),
    ),
    (
        "spiral",
        include_str!("../../../assets/presets/spiral.toml"),
    ),
    (
        "word-bernstein",
        include_str!("../../../assets/presets/word-bernstein.toml"),
    ),
];

/// The default preset: the paper's α experiment.
pub const DEFAULT_PRESET: &str = "paper-alpha";

/// Names of the built-in presets.
pub fn names() -> Vec<&'static str> {
    BUILTIN.iter().map(|(n, _)| *n).collect()
}

/// Parses preset TOML; the error names the offending key and line.
pub fn parse(name: &str, source: &str) -> Result<Settings, SimError> {
    let mut s: Settings = toml::from_str(source).map_err(|e| SimError::Preset {
        name: name.to_string(),
        message: e.to_string().trim_end().to_string(),
    })?;
    if s.name.is_empty() {
        s.name = name.to_string();
    }
    Ok(s)
}

/// A built-in preset by name.
pub fn builtin(name: &str) -> Result<Settings, SimError> {
    let (_, src) = BUILTIN
        .iter()
        .find(|(n, _)| *n == name)
        .ok_or_else(|| SimError::Preset {
            name: name.to_string(),
            message: format!("no such built-in preset (known: {})", names().join(", ")),
        })?;
    parse(name, src)
}

/// The paper's preset.
pub fn paper() -> Settings {
    // The embedded preset is checked by the tests; failing here would be a build defect.
    builtin(DEFAULT_PRESET).expect("the built-in paper preset parses")
}

/// Reads a preset file.
pub fn from_file(path: &std::path::Path) -> Result<Settings, SimError> {
    let name = path.display().to_string();
    let src = std::fs::read_to_string(path).map_err(|e| SimError::Preset {
        name: name.clone(),
        message: format!("cannot read the file: {e}"),
    })?;
    parse(&name, &src)
}

/// Writes settings as preset TOML.
pub fn to_toml(s: &Settings) -> Result<String, SimError> {
    toml::to_string_pretty(s).map_err(|e| SimError::Preset {
        name: s.name.clone(),
        message: format!("cannot serialise: {e}"),
    })
}
