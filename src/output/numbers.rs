//! Numbers in messages, in a form a person can read.

/// Longest number written out as it is; longer ones get the short scientific form.
const LONGEST: usize = 12;

/// `v` with six significant digits at most, in scientific form: `1e-300`, `-2.5e18`.
fn scientific(v: f64) -> String {
    let s = format!("{v:.5e}");
    match s.split_once('e') {
        Some((mantissa, exp)) if mantissa.contains('.') => {
            let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
            format!("{mantissa}e{exp}")
        }
        _ => s,
    }
}

/// Whether a number may start after `c`: at a word boundary, not inside a name or a path.
fn opens(c: Option<char>) -> bool {
    c.is_none_or(|c| c.is_whitespace() || "=([{,:;".contains(c))
}

/// Whether a number may end before `c`.
fn closes(c: Option<char>) -> bool {
    c.is_none_or(|c| !(c.is_alphanumeric() || "/\\_-".contains(c)))
}

/// Rewrites every stand-alone decimal number longer than 12 characters in `text` in short
/// scientific form: `--dt 1e-300` is printed `0.000…0001` (302 characters) by `{}`, this
/// makes it `1e-300` again. Numbers inside names and paths are left alone.
pub fn short_numbers(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let start = i;
        let prev = start.checked_sub(1).map(|p| chars[p]);
        let mut j = i;
        if chars[j] == '-' {
            j += 1;
        }
        let digits_from = j;
        while j < chars.len() && (chars[j].is_ascii_digit() || chars[j] == '.') {
            j += 1;
        }
        let has_digit = chars[digits_from..j].iter().any(char::is_ascii_digit);
        if has_digit && j < chars.len() && (chars[j] == 'e' || chars[j] == 'E') {
            let mut k = j + 1;
            if k < chars.len() && (chars[k] == '-' || chars[k] == '+') {
                k += 1;
            }
            let exp_from = k;
            while k < chars.len() && chars[k].is_ascii_digit() {
                k += 1;
            }
            if k > exp_from {
                j = k;
            }
        }
        let token: String = chars[start..j].iter().collect();
        let long = j - start > LONGEST;
        match token.parse::<f64>() {
            Ok(v) if has_digit && long && opens(prev) && closes(chars.get(j).copied()) => {
                out.push_str(&scientific(v));
                i = j;
            }
            _ if has_digit && j > start => {
                // Keep the token as it is (a short number or one inside a name).
                out.push_str(&token);
                i = j;
            }
            _ => {
                out.push(chars[i]);
                i += 1;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_numbers_become_short_and_the_rest_stays() {
        let tiny = format!("{}", 1e-300);
        assert!(tiny.len() > 300);
        let msg = format!("invalid parameter `task.dt` = {tiny}: too small");
        assert_eq!(
            short_numbers(&msg),
            "invalid parameter `task.dt` = 1e-300: too small"
        );
        let big = format!("x = ({}, {}) m", -9.2e18, 1.5e300);
        assert_eq!(short_numbers(&big), "x = (-9.2e18, 1.5e300) m");
        assert_eq!(
            short_numbers("v = 0.123456789012345678, 1.5"),
            "v = 1.23457e-1, 1.5"
        );
        for kept in [
            "trial 12 failed (11 trials finished) at t = 0.0010 s",
            "cannot write /tmp/run-20261215183700123/out.json",
            "file_12345678901234567.csv and x12345678901234567",
            "-- --dt -1e-3 1e-300x",
        ] {
            assert_eq!(short_numbers(kept), kept);
        }
    }
}
