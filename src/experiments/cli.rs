//! The registry's experiments on the command line: one subcommand per registered mode
//! that has one ([`subcommands`]), and the small parsers their options share.

use crate::registry;

/// The subcommand of every registered mode that has one, in registry order, each
/// passed through `common` (which adds the options every command shares: where the
/// settings come from, `--json`).
pub fn subcommands(common: impl Fn(clap::Command) -> clap::Command) -> Vec<clap::Command> {
    registry::modes()
        .filter_map(|e| e.mode.cli_command())
        .map(common)
        .collect()
}

/// Parses "X,Y" [m].
pub fn parse_pair(s: &str) -> Result<[f64; 2], String> {
    let v = parse_list(s)?;
    <[f64; 2]>::try_from(v.as_slice()).map_err(|_| format!("expected X,Y (two numbers), got `{s}`"))
}

/// A comma-separated list of numbers (a newtype: clap reads `Vec<T>` as repeated values).
#[derive(Debug, Clone, PartialEq)]
pub struct NumberList(pub Vec<f64>);

pub fn parse_number_list(s: &str) -> Result<NumberList, String> {
    parse_list(s).map(NumberList)
}

/// Parses a comma-separated list of numbers.
pub fn parse_list(s: &str) -> Result<Vec<f64>, String> {
    s.split(',')
        .map(|p| {
            p.trim()
                .parse::<f64>()
                .map_err(|e| format!("`{}` is not a number: {e}", p.trim()))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_and_lists_parse() {
        assert_eq!(parse_pair("-0.025, 0.25"), Ok([-0.025, 0.25]));
        assert!(parse_pair("1").is_err());
        assert!(parse_pair("1,2,3").is_err());
        assert!(parse_pair("a,2").unwrap_err().contains("`a`"));
        assert_eq!(parse_list("10,20,30,40"), Ok(vec![10.0, 20.0, 30.0, 40.0]));
    }

    #[test]
    fn every_registered_mode_with_a_command_is_a_subcommand() {
        let names: Vec<String> = subcommands(|c| c)
            .iter()
            .map(|c| c.get_name().to_string())
            .collect();
        for key in ["reach", "geodesic", "variability", "contrast"] {
            assert!(names.iter().any(|n| n == key), "{key} in {names:?}");
        }
        // Learning's command is `run`, not one of these.
        assert!(!names.iter().any(|n| n == "learning"));
        // The test-only mode shows up without any list being touched.
        assert!(
            names
                .iter()
                .any(|n| n == crate::experiments::dummy::Dummy::KEY_STR)
        );
    }
}
