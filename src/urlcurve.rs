//! The curve in the link (`curve=…` of [`crate::urlstate`]): compact, and exact for
//! written curves, whose points lie on the 10 µm grid of [`GRID_PER_METRE`].
//!
//! - strokes: `s` then, in 5-bit groups with a continuation bit written in the URL-safe
//!   base64 alphabet (the scheme of the encoded-polyline format), the number of strokes,
//!   and per stroke its number of points and the zigzag deltas of each point from the
//!   previous one in grid units;
//! - a polyline: `p` then one stroke the same way;
//! - a word: `t_FONT_X0,Y0,X1,Y1_TEXT` (the text percent-encoded);
//! - the α: `a_CX,CY,AX,AY,R`.
//!
//! A link longer than [`MAX_CURVE_CHARS`] for its curve leaves the curve out (the app
//! says so and offers "Save as preset", in the browser Export › Settings TOML).

use crate::sim::task::letters::Font;
use crate::sim::task::spec::CurveSpec;
use crate::sim::task::written::GRID_PER_METRE;

/// The most characters the curve may take in a link: 8000, well within what browsers
/// keep in a URL fragment (and about 2 000 drawn points).
pub const MAX_CURVE_CHARS: usize = 8000;

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

fn push_uint(out: &mut String, mut v: u64) {
    loop {
        let chunk = (v & 0x1f) as usize;
        v >>= 5;
        let more = if v != 0 { 0x20 } else { 0 };
        out.push(ALPHABET[chunk | more] as char);
        if v == 0 {
            break;
        }
    }
}

fn push_int(out: &mut String, v: i64) {
    push_uint(out, ((v << 1) ^ (v >> 63)) as u64);
}

struct Reader<'a> {
    bytes: std::slice::Iter<'a, u8>,
}

impl Reader<'_> {
    fn uint(&mut self) -> Option<u64> {
        let mut v = 0u64;
        for shift in (0..64).step_by(5) {
            let b = *self.bytes.next()?;
            let d = ALPHABET.iter().position(|&c| c == b)? as u64;
            v |= (d & 0x1f) << shift;
            if d & 0x20 == 0 {
                return Some(v);
            }
        }
        None
    }

    fn int(&mut self) -> Option<i64> {
        let u = self.uint()?;
        Some((u >> 1) as i64 ^ -((u & 1) as i64))
    }
}

fn grid(v: f64) -> i64 {
    (v * GRID_PER_METRE).round() as i64
}

fn from_grid(q: i64) -> f64 {
    q as f64 / GRID_PER_METRE
}

fn encode_strokes(out: &mut String, strokes: &[Vec<[f64; 2]>]) {
    push_uint(out, strokes.len() as u64);
    let mut prev = [0i64; 2];
    for s in strokes {
        push_uint(out, s.len() as u64);
        for p in s {
            let q = [grid(p[0]), grid(p[1])];
            push_int(out, q[0] - prev[0]);
            push_int(out, q[1] - prev[1]);
            prev = q;
        }
    }
}

fn decode_strokes(text: &str) -> Option<Vec<Vec<[f64; 2]>>> {
    let mut r = Reader {
        bytes: text.as_bytes().iter(),
    };
    let n = r.uint()?;
    let mut prev = [0i64; 2];
    let mut out = Vec::new();
    for _ in 0..n.min(100_000) {
        let m = r.uint()?;
        let mut s = Vec::new();
        for _ in 0..m.min(100_000) {
            prev = [prev[0] + r.int()?, prev[1] + r.int()?];
            s.push([from_grid(prev[0]), from_grid(prev[1])]);
        }
        out.push(s);
    }
    // Trailing characters mean a damaged link.
    r.bytes.next().is_none().then_some(out)
}

fn nums(vs: &[f64]) -> String {
    vs.iter()
        .map(|v| format!("{v}"))
        .collect::<Vec<_>>()
        .join(",")
}

fn parse_nums<const K: usize>(v: &str) -> Option<[f64; K]> {
    let xs: Vec<f64> = v
        .split(',')
        .map(|x| x.parse().ok())
        .collect::<Option<_>>()?;
    xs.try_into().ok()
}

/// Percent-encodes all but the unreserved characters of a URL.
pub fn percent_encode(s: &str) -> String {
    let mut out = String::new();
    for b in s.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// The inverse of [`percent_encode`] (also `+` as a space); a `%` not followed by two
/// hex digits stays as it is.
pub fn percent_decode(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'%' if i + 2 < bytes.len() => {
                let hex = std::str::from_utf8(&bytes[i + 1..i + 3]).ok();
                match hex.and_then(|h| u8::from_str_radix(h, 16).ok()) {
                    Some(b) => {
                        out.push(b);
                        i += 3;
                    }
                    None => {
                        out.push(b'%');
                        i += 1;
                    }
                }
            }
            b'+' => {
                out.push(b' ');
                i += 1;
            }
            b => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The link value of a curve (already percent-encoded where needed).
pub fn encode(spec: &CurveSpec) -> String {
    let mut out = String::new();
    match spec {
        CurveSpec::Strokes { strokes } => {
            out.push('s');
            encode_strokes(&mut out, strokes);
        }
        CurveSpec::Polyline { points } => {
            out.push('p');
            encode_strokes(&mut out, std::slice::from_ref(points));
        }
        CurveSpec::Text { text, font, fit } => {
            out = format!("t_{}_{}_{}", font.name(), nums(fit), percent_encode(text));
        }
        CurveSpec::Alpha {
            center,
            amplitude,
            frequency_ratio,
        } => {
            out = format!(
                "a_{}",
                nums(&[
                    center[0],
                    center[1],
                    amplitude[0],
                    amplitude[1],
                    *frequency_ratio
                ])
            );
        }
    }
    out
}

/// The curve of a (percent-decoded) link value; `None` if it is malformed.
pub fn decode(value: &str) -> Option<CurveSpec> {
    if let Some(rest) = value.strip_prefix('s') {
        return decode_strokes(rest).map(|strokes| CurveSpec::Strokes { strokes });
    }
    if let Some(rest) = value.strip_prefix('p') {
        let mut s = decode_strokes(rest)?;
        return (s.len() == 1).then(|| CurveSpec::Polyline {
            points: s.remove(0),
        });
    }
    if let Some(rest) = value.strip_prefix("t_") {
        let mut parts = rest.splitn(3, '_');
        let font = parts.next()?;
        let font = Font::ALL.into_iter().find(|f| f.name() == font)?;
        let fit = parse_nums::<4>(parts.next()?)?;
        let text = parts.next()?.to_string();
        return Some(CurveSpec::Text { text, font, fit });
    }
    if let Some(rest) = value.strip_prefix("a_") {
        let [cx, cy, ax, ay, r] = parse_nums::<5>(rest)?;
        return Some(CurveSpec::Alpha {
            center: [cx, cy],
            amplitude: [ax, ay],
            frequency_ratio: r,
        });
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strokes_on_the_grid_round_trip_bit_for_bit() {
        let strokes = [
            vec![[0.01234, 0.30001], [-0.05, 0.41], [0.0, 0.0]],
            vec![[0.1, -0.2], [0.09999, 0.33333]],
        ];
        let strokes: Vec<Vec<[f64; 2]>> = strokes
            .iter()
            .map(|s| {
                s.iter()
                    .map(|p| [from_grid(grid(p[0])), from_grid(grid(p[1]))])
                    .collect()
            })
            .collect();
        let spec = CurveSpec::Strokes { strokes };
        let text = encode(&spec);
        assert!(text.bytes().all(|b| ALPHABET.contains(&b)), "{text}");
        assert_eq!(decode(&text), Some(spec));
        for spec in [
            CurveSpec::paper_alpha(),
            CurveSpec::Text {
                text: "a_b c&d=é".into(),
                font: Font::Greek,
                fit: [-0.1, 0.2, 0.1, 0.35],
            },
            CurveSpec::Polyline {
                points: vec![[0.0, 0.3], [0.01, 0.31]],
            },
        ] {
            let enc = encode(&spec);
            let link = percent_decode(&enc);
            assert_eq!(decode(&link), Some(spec), "{enc}");
        }
    }

    #[test]
    fn damaged_values_are_refused() {
        for v in [
            "",
            "x",
            "s",
            "sB",
            "s!!",
            "pCAA",
            "t_serif_0,0,1,1_a",
            "t_roman_0,1_a",
            "a_1,2",
        ] {
            assert_eq!(decode(v), None, "{v}");
        }
        let good = encode(&CurveSpec::Strokes {
            strokes: vec![vec![[0.0, 0.3], [0.01, 0.31]]],
        });
        assert_eq!(decode(&format!("{good}A")), None, "trailing characters");
        assert_eq!(decode(&good[..good.len() - 1]), None, "cut short");
    }
}
