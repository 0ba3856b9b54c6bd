//! The preset parser on mutated presets (proptest): never a panic, and every refusal is
//! one line that names a field or a position, and is short.

use bernstein::sim::{PAPER_DOF, Setup, task::presets};
use proptest::prelude::*;

const PAPER: &str = include_str!("../../assets/presets/paper-alpha.toml");

/// Values that have broken parsers and validators before.
const NASTY: &[&str] = &[
    "-1",
    "0",
    "1e300",
    "-1e308",
    "nan",
    "inf",
    "-inf",
    "\"x\"",
    "[]",
    "[1]",
    "[1, 2, 3]",
    "[[1, 2], [3]]",
    "{}",
    "true",
    "9.2e18",
    "1e-300",
    "[0.0, -1e308]",
];

/// The paper preset with the value of line `line` replaced by `value`, or the line
/// deleted, or `cut` bytes removed at a char boundary.
fn mutate(line: usize, value: &str, op: u8, cut: usize) -> String {
    let lines: Vec<&str> = PAPER.lines().collect();
    let i = line % lines.len();
    match op % 3 {
        0 => lines
            .iter()
            .enumerate()
            .map(|(k, l)| match (k == i, l.split_once('=')) {
                (true, Some((key, _))) => format!("{key}= {value}"),
                _ => l.to_string(),
            })
            .collect::<Vec<_>>()
            .join("\n"),
        1 => lines
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != i)
            .map(|(_, l)| *l)
            .collect::<Vec<_>>()
            .join("\n"),
        _ => {
            let mut at = cut % PAPER.len();
            while !PAPER.is_char_boundary(at) {
                at -= 1;
            }
            let mut end = (at + 1 + cut % 7).min(PAPER.len());
            while !PAPER.is_char_boundary(end) {
                end += 1;
            }
            format!("{}{}", &PAPER[..at], &PAPER[end..])
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn a_mutated_preset_is_read_or_refused_in_one_line(
        line in 0usize..200,
        value in prop::sample::select(NASTY),
        op in 0u8..3,
        cut in 0usize..100_000,
    ) {
        let text = mutate(line, value, op, cut);
        let error = match presets::parse("fuzz", &text) {
            Err(e) => Some(e.to_string()),
            Ok(s) => Setup::<PAPER_DOF>::new(&s).err().map(|e| e.to_string()),
        };
        if let Some(e) = error {
            prop_assert!(!e.contains('\n'), "more than one line: {e}");
            prop_assert!(e.len() < 600, "too long ({} bytes): {e}", e.len());
            prop_assert!(
                e.contains('`') || e.contains("line ") || e.contains("curve"),
                "names no field or position: {e}"
            );
            prop_assert!(!e.contains("untagged enum"), "an internal type name: {e}");
        }
    }
}
