//! The grammar of a spec, one for the true arm's error (`mass=+20%,length=[+1%,0,0,-1%]`)
//! and for the disturbance (`const=1,0;curl=10`):
//!
//! ```text
//! spec   = "none" | item { SEP item }
//! item   = KIND "=" value
//! value  = number | "[" number { "," number } "]" | number { "," number }
//! number = a decimal number (as f64 reads it: +20, -2.5e-1, 0), "%" after it for a percentage
//! ```
//!
//! SEP is `,` in a plant error (where a list of numbers needs its brackets) and `;` in a
//! disturbance (where `const=FX,FY` lists two). Spaces may stand around the tokens, not
//! inside a number (`20 %` is refused). An empty spec, an empty item, an unknown kind and
//! a kind given twice are refused, naming what is wrong; what a kind's numbers mean is
//! the spec's own ([`SpecError::Value`]).

use thiserror::Error;

use crate::sim::error::SimError;

/// The kinds of item a spec takes (an enum), and how the spec is written.
pub trait SpecKind: Copy + PartialEq + Sized + 'static {
    /// What the spec describes, for messages ("model error").
    const WHAT: &'static str;
    /// Every kind, in the order a spec is written.
    const ALL: &'static [Self];
    /// What separates the items.
    const SEP: char;
    /// The words of an empty spec.
    const NONE: &'static [&'static str];
    /// An item as it is written, for messages.
    const EXAMPLE: &'static str;

    /// The kind's name in a spec.
    fn name(self) -> &'static str;

    /// Whether `word` names the kind (its name; a kind may take another word too).
    fn reads(self, word: &str) -> bool {
        word == self.name()
    }
}

/// Why a spec cannot be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SpecError {
    #[error("the spec is empty: write `{none}` for no {what}")]
    Empty {
        none: &'static str,
        what: &'static str,
    },
    #[error("`{spec}`: an empty item (a `{sep}` too many)")]
    EmptyItem { spec: String, sep: char },
    #[error("`{item}`: expected KIND=VALUE, e.g. {example} (kinds: {kinds})")]
    NoValue {
        item: String,
        example: &'static str,
        kinds: String,
    },
    #[error("`{kind}` is not a kind of {what} (kinds: {kinds})")]
    UnknownKind {
        kind: String,
        what: &'static str,
        kinds: String,
    },
    #[error("`{kind}` is given twice")]
    Twice { kind: &'static str },
    #[error("`{item}`: the list has no closing ]")]
    Unclosed { item: String },
    #[error("`{item}`: a number is missing")]
    NoNumber { item: String },
    #[error("`{item}`: `{text}` has a space inside the number")]
    Space { item: String, text: String },
    #[error("`{item}`: `{text}` is not a number")]
    NotANumber { item: String, text: String },
    /// The numbers of a kind that the spec cannot take.
    #[error("`{item}`: {message}")]
    Value { item: String, message: String },
    /// A value the settings refuse (a force too large).
    #[error(transparent)]
    Setting(#[from] SimError),
}

/// One number of a value: `+20%` is 20 with `percent`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Number {
    pub value: f64,
    pub percent: bool,
}

/// One `KIND=VALUE` of a spec.
#[derive(Debug, Clone, PartialEq)]
pub struct Item<'a, K> {
    pub kind: K,
    /// The item as written (trimmed), for messages.
    pub text: &'a str,
    /// The value was a bracketed list.
    pub list: bool,
    /// Its numbers (one, or a list's).
    pub numbers: Vec<Number>,
}

impl<K> Item<'_, K> {
    /// An error of this item's value.
    pub fn error(&self, message: impl Into<String>) -> SpecError {
        SpecError::Value {
            item: self.text.to_string(),
            message: message.into(),
        }
    }

    /// Its one number, not in brackets (`what`: what it should be, for the message).
    pub fn one(&self, what: &str) -> Result<Number, SpecError> {
        match self.numbers.as_slice() {
            [n] if !self.list => Ok(*n),
            _ => Err(self.error(format!("expected one number ({what})"))),
        }
    }
}

/// The names of every kind, for messages.
fn kind_list<K: SpecKind>() -> String {
    K::ALL
        .iter()
        .map(|k| k.name())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Splits `s` at the separators outside brackets.
fn split_items(s: &str, sep: char) -> Vec<&str> {
    let (mut out, mut depth, mut start) = (Vec::new(), 0i32, 0);
    for (i, c) in s.char_indices() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            c if c == sep && depth <= 0 => {
                out.push(&s[start..i]);
                start = i + c.len_utf8();
            }
            _ => {}
        }
    }
    out.push(&s[start..]);
    out
}

/// One number of `item`: no space inside, `%` for a percentage.
fn number(item: &str, text: &str) -> Result<Number, SpecError> {
    let t = text.trim();
    if t.is_empty() {
        return Err(SpecError::NoNumber { item: item.into() });
    }
    if t.contains(char::is_whitespace) {
        return Err(SpecError::Space {
            item: item.into(),
            text: t.into(),
        });
    }
    let (digits, percent) = match t.strip_suffix('%') {
        Some(d) => (d, true),
        None => (t, false),
    };
    let value = digits.parse::<f64>().map_err(|_| SpecError::NotANumber {
        item: item.into(),
        text: t.into(),
    })?;
    Ok(Number { value, percent })
}

/// The items of `spec` in the grammar of the module (none for `none`).
pub fn items<K: SpecKind>(spec: &str) -> Result<Vec<Item<'_, K>>, SpecError> {
    let spec = spec.trim();
    if spec.is_empty() {
        return Err(SpecError::Empty {
            none: K::NONE[0],
            what: K::WHAT,
        });
    }
    if K::NONE.contains(&spec) {
        return Ok(Vec::new());
    }
    let mut out: Vec<Item<'_, K>> = Vec::new();
    for text in split_items(spec, K::SEP) {
        let text = text.trim();
        if text.is_empty() {
            return Err(SpecError::EmptyItem {
                spec: spec.into(),
                sep: K::SEP,
            });
        }
        let Some((word, value)) = text.split_once('=') else {
            return Err(SpecError::NoValue {
                item: text.into(),
                example: K::EXAMPLE,
                kinds: kind_list::<K>(),
            });
        };
        let word = word.trim();
        let kind = K::ALL
            .iter()
            .copied()
            .find(|k| k.reads(word))
            .ok_or_else(|| SpecError::UnknownKind {
                kind: word.into(),
                what: K::WHAT,
                kinds: kind_list::<K>(),
            })?;
        if out.iter().any(|i| i.kind == kind) {
            return Err(SpecError::Twice { kind: kind.name() });
        }
        let value = value.trim();
        let (list, inner) = match value.strip_prefix('[') {
            Some(rest) => (
                true,
                rest.strip_suffix(']')
                    .ok_or_else(|| SpecError::Unclosed { item: text.into() })?,
            ),
            None => (false, value),
        };
        let numbers = inner
            .split(',')
            .map(|n| number(text, n))
            .collect::<Result<_, _>>()?;
        out.push(Item {
            kind,
            text,
            list,
            numbers,
        });
    }
    Ok(out)
}

/// A spec of written items: joined by the separator, or the first word of none.
pub fn join<K: SpecKind>(items: &[String]) -> String {
    if items.is_empty() {
        K::NONE[0].to_string()
    } else {
        items.join(&K::SEP.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, Copy, PartialEq)]
    enum K {
        A,
        B,
    }

    impl SpecKind for K {
        const WHAT: &'static str = "test";
        const ALL: &'static [K] = &[K::A, K::B];
        const SEP: char = ';';
        const NONE: &'static [&'static str] = &["none", "off"];
        const EXAMPLE: &'static str = "a=1";
        fn name(self) -> &'static str {
            match self {
                K::A => "a",
                K::B => "b",
            }
        }
        fn reads(self, word: &str) -> bool {
            word == self.name() || (self == K::B && word == "bee")
        }
    }

    #[test]
    fn items_are_read_with_their_numbers_and_written_back() {
        let it = items::<K>(" a = +20% ; bee=[1, -2.5e-1]").unwrap();
        assert_eq!(it.len(), 2);
        assert_eq!(
            (it[0].kind, it[0].text, it[0].list),
            (K::A, "a = +20%", false)
        );
        assert_eq!(
            it[0].numbers,
            [Number {
                value: 20.0,
                percent: true
            }]
        );
        assert_eq!((it[1].kind, it[1].list), (K::B, true));
        assert_eq!(it[1].numbers.len(), 2);
        assert_eq!(items::<K>("a=1,2").unwrap()[0].numbers.len(), 2);
        assert!(items::<K>("none").unwrap().is_empty());
        assert!(items::<K>("off").unwrap().is_empty());
        assert_eq!(join::<K>(&[]), "none");
        assert_eq!(join::<K>(&["a=1".into(), "b=2".into()]), "a=1;b=2");
    }

    #[test]
    fn every_malformed_spec_is_refused_naming_what_is_wrong() {
        for (bad, says) in [
            ("", "empty: write `none`"),
            ("  ", "empty"),
            ("a=1;", "an empty item"),
            ("a=1;;b=2", "an empty item"),
            (";a=1", "an empty item"),
            ("a", "KIND=VALUE, e.g. a=1 (kinds: a, b)"),
            ("c=1", "`c` is not a kind of test (kinds: a, b)"),
            ("a=1;a=2", "`a` is given twice"),
            ("b=1;bee=2", "`b` is given twice"),
            ("a=[1,2", "closing ]"),
            ("a=", "a number is missing"),
            ("a=[]", "a number is missing"),
            ("a=1,", "a number is missing"),
            ("a=20 %", "`20 %` has a space inside the number"),
            ("a=2 0", "space"),
            ("a=x", "`x` is not a number"),
            ("a=20%%", "not a number"),
        ] {
            let e = items::<K>(bad).unwrap_err().to_string();
            assert!(e.contains(says), "{bad:?}: {e}");
        }
    }
}
