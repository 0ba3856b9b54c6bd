//! The small parsers the modes' command-line options share (their subcommands are
//! `crate::experiments::registry::subcommands`).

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
}
