//! Words in a single-stroke font: the Hershey Roman and Greek simplex fonts
//! (`assets/fonts/*.jhf`, see `assets/fonts/LICENSE.md`), laid out left to right and
//! fitted into a box of the workspace, as strokes for [`super::strokes::StrokesCurve`].

use serde::{Deserialize, Serialize};

use crate::sim::error::SimError;

/// A single-stroke font.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Font {
    /// Hershey Roman simplex (`futural.jhf`).
    #[default]
    Roman,
    /// Hershey Greek simplex (`greek.jhf`): the Latin letters give the Greek ones
    /// (`a` α, `b` β, …).
    Greek,
}

impl Font {
    pub const ALL: [Font; 2] = [Font::Roman, Font::Greek];

    pub fn name(self) -> &'static str {
        match self {
            Font::Roman => "roman",
            Font::Greek => "greek",
        }
    }

    fn source(self) -> &'static str {
        match self {
            Font::Roman => include_str!("../../../assets/fonts/futural.jhf"),
            Font::Greek => include_str!("../../../assets/fonts/greek.jhf"),
        }
    }
}

/// The box a word is fitted into when none is given: around the α's place [m]
/// (x0, y0, x1, y1).
pub const DEFAULT_BOX: [f64; 4] = [-0.16, 0.25, 0.16, 0.37];

/// Most characters of a word.
pub const MAX_CHARS: usize = 40;

/// One glyph: side bearings and strokes in font units (y down).
#[derive(Debug, Clone, PartialEq)]
struct Glyph {
    left: i32,
    right: i32,
    strokes: Vec<Vec<[i32; 2]>>,
}

/// Parses one line of a `.jhf` file.
fn parse_glyph(line: &str) -> Option<Glyph> {
    let body = line.get(8..)?.as_bytes();
    let coord = |c: u8| i32::from(c) - i32::from(b'R');
    let (&l, &r) = (body.first()?, body.get(1)?);
    let mut strokes = vec![Vec::new()];
    for pair in body[2..].chunks_exact(2) {
        if pair == b" R" {
            strokes.push(Vec::new());
        } else if let Some(s) = strokes.last_mut() {
            s.push([coord(pair[0]), coord(pair[1])]);
        }
    }
    strokes.retain(|s| !s.is_empty());
    Some(Glyph {
        left: coord(l),
        right: coord(r),
        strokes,
    })
}

fn glyph(font: Font, c: char) -> Result<Glyph, SimError> {
    let refuse = || {
        SimError::InvalidCurve(format!(
            "the character {c:?} is not in the {} font (printable ASCII only)",
            font.name()
        ))
    };
    let code = u32::from(c);
    if !(32..=126).contains(&code) {
        return Err(refuse());
    }
    font.source()
        .lines()
        .nth((code - 32) as usize)
        .and_then(parse_glyph)
        .ok_or_else(refuse)
}

/// The strokes of `text` in font units, y up, the pen starting at x = 0.
fn layout_units(text: &str, font: Font) -> Result<Vec<Vec<[f64; 2]>>, SimError> {
    let mut out = Vec::new();
    let mut x = 0.0;
    for c in text.chars() {
        let g = glyph(font, c)?;
        for s in &g.strokes {
            out.push(
                s.iter()
                    .map(|p| [x + f64::from(p[0] - g.left), -f64::from(p[1])])
                    .collect(),
            );
        }
        x += f64::from(g.right - g.left);
    }
    Ok(out)
}

/// `text` laid out in `font` and fitted into `fit` = (x0, y0, x1, y1) [m]: scaled
/// uniformly to the largest size that fits, centred. Deterministic: the same text, font
/// and box give the same points, bit for bit.
pub fn layout(text: &str, font: Font, fit: [f64; 4]) -> Result<Vec<Vec<[f64; 2]>>, SimError> {
    let n = text.chars().count();
    if n > MAX_CHARS {
        return Err(SimError::InvalidCurve(format!(
            "the text has {n} characters, at most {MAX_CHARS} are written"
        )));
    }
    let strokes = layout_units(text, font)?;
    if strokes.is_empty() {
        return Err(SimError::InvalidCurve(format!(
            "the text {text:?} has nothing to write"
        )));
    }
    Ok(fit_into(&strokes, fit))
}

/// Strokes scaled uniformly and centred into `fit` = (x0, y0, x1, y1) [m].
pub fn fit_into(strokes: &[Vec<[f64; 2]>], fit: [f64; 4]) -> Vec<Vec<[f64; 2]>> {
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    for p in strokes.iter().flatten() {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let size = [hi[0] - lo[0], hi[1] - lo[1]];
    let room = [(fit[2] - fit[0]).abs(), (fit[3] - fit[1]).abs()];
    let scale = (0..2)
        .filter(|&k| size[k] > 0.0)
        .map(|k| room[k] / size[k])
        .fold(f64::INFINITY, f64::min);
    let scale = if scale.is_finite() { scale } else { 1.0 };
    let centre = [0.5 * (fit[0] + fit[2]), 0.5 * (fit[1] + fit[3])];
    let mid = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
    strokes
        .iter()
        .map(|s| {
            s.iter()
                .map(|p| {
                    [
                        centre[0] + (p[0] - mid[0]) * scale,
                        centre[1] + (p[1] - mid[1]) * scale,
                    ]
                })
                .collect()
        })
        .collect()
}

/// Checks a fitting box: four finite numbers spanning a positive width and height.
pub fn check_box(field: &str, fit: [f64; 4]) -> Result<(), SimError> {
    for (i, v) in fit.iter().enumerate() {
        crate::sim::error::require_finite(&format!("{field}[{i}]"), *v)?;
    }
    if fit[2] <= fit[0] || fit[3] <= fit[1] {
        return Err(SimError::InvalidCurve(format!(
            "`{field}` = {fit:?} must be (x0, y0, x1, y1) with x1 > x0 and y1 > y0"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_printable_character_parses_in_both_fonts() {
        for font in Font::ALL {
            assert!(font.source().lines().count() >= 95, "{font:?}");
            for c in ' '..='~' {
                let g = glyph(font, c).unwrap();
                assert!(g.right > g.left, "{c:?}");
                assert_eq!(g.strokes.is_empty(), c == ' ', "{font:?} {c:?}");
            }
        }
        assert!(
            glyph(Font::Roman, 'é')
                .unwrap_err()
                .to_string()
                .contains("'é'")
        );
    }

    #[test]
    fn the_layout_is_deterministic_and_fills_the_box() {
        let a = layout("Bernstein", Font::Roman, DEFAULT_BOX).unwrap();
        let b = layout("Bernstein", Font::Roman, DEFAULT_BOX).unwrap();
        assert_eq!(a, b);
        // B: two strokes (stem, bowls) … every letter at least one.
        assert!(a.len() >= 9, "{}", a.len());
        let xs = a.iter().flatten().map(|p| p[0]);
        let (lo, hi) = xs.fold((f64::MAX, f64::MIN), |(l, h), x| (l.min(x), h.max(x)));
        // The word is wider than tall: it spans the box's width, centred.
        assert!((lo - DEFAULT_BOX[0]).abs() < 1e-12 && (hi - DEFAULT_BOX[2]).abs() < 1e-12);
        for p in a.iter().flatten() {
            assert!(p[1] >= DEFAULT_BOX[1] - 1e-12 && p[1] <= DEFAULT_BOX[3] + 1e-12);
        }
        // Letters follow each other left to right.
        assert!(a[0][0][0] < a.last().unwrap()[0][0]);
    }

    #[test]
    fn bad_words_are_refused() {
        assert!(layout("", Font::Roman, DEFAULT_BOX).is_err());
        assert!(layout("   ", Font::Roman, DEFAULT_BOX).is_err());
        assert!(layout(&"a".repeat(41), Font::Roman, DEFAULT_BOX).is_err());
        assert!(check_box("fit", [0.0, 0.0, -1.0, 1.0]).is_err());
        assert!(check_box("fit", [0.0, f64::NAN, 1.0, 1.0]).is_err());
    }
}
