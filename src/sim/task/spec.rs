//! How a preset writes its curve (`[task.curve]`, tagged by `kind`) and how it is built
//! into an x_d(t): the α, a polyline, strokes with pen lifts, or a word.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::curve::{AlphaCurve, Curve, PolylineCurve};
use super::letters::{self, Font};
use super::strokes::{StrokesCurve, check_peaks};
use crate::sim::error::{SimError, require_finite, require_positive};

/// How a curve is written in a preset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    rename_all = "kebab-case",
    deny_unknown_fields,
    expecting = "a curve table with its kind (alpha, polyline, strokes, text, …) and that kind's keys"
)]
pub enum CurveSpec {
    /// The α of eq. (43).
    Alpha {
        /// Centre c [m].
        center: [f64; 2],
        /// Amplitudes (a_x, a_y) [m].
        amplitude: [f64; 2],
        /// Frequency ratio r of the y component (1.5 in the paper).
        frequency_ratio: f64,
    },
    /// A user curve through points [m], see [`PolylineCurve`].
    Polyline { points: Vec<[f64; 2]> },
    /// Strokes [m] written with pen lifts between them, see [`StrokesCurve`].
    Strokes { strokes: Vec<Vec<[f64; 2]>> },
    /// A word in a single-stroke font fitted into a box, see [`letters::layout`].
    Text {
        text: String,
        #[serde(default)]
        font: Font,
        /// (x0, y0, x1, y1) [m]: the word is scaled to fit, aspect kept, centred.
        #[serde(default = "default_box")]
        fit: [f64; 4],
    },
}

fn default_box() -> [f64; 4] {
    letters::DEFAULT_BOX
}

impl CurveSpec {
    /// The `kind` of the curve, as in a preset (`alpha`, `polyline`, `strokes`, `text`).
    pub fn kind_name(&self) -> &'static str {
        match self {
            CurveSpec::Alpha { .. } => "alpha",
            CurveSpec::Polyline { .. } => "polyline",
            CurveSpec::Strokes { .. } => "strokes",
            CurveSpec::Text { .. } => "text",
        }
    }

    /// The paper's α.
    pub fn paper_alpha() -> Self {
        CurveSpec::Alpha {
            center: [0.0, 0.30],
            amplitude: [0.075, 0.100],
            frequency_ratio: 1.5,
        }
    }

    /// The strokes of a written curve (strokes, or a word laid out); `None` for the others.
    pub fn strokes(&self) -> Option<Result<Vec<Vec<[f64; 2]>>, SimError>> {
        match self {
            CurveSpec::Strokes { strokes } => Some(Ok(strokes.clone())),
            CurveSpec::Text { text, font, fit } => Some(letters::layout(text, *font, *fit)),
            _ => None,
        }
    }

    /// Builds the curve for a duration T, validating every value.
    pub fn build(&self, duration: f64) -> Result<Box<dyn Curve>, SimError> {
        require_positive("task.duration", duration)?;
        match self {
            CurveSpec::Alpha {
                center,
                amplitude,
                frequency_ratio,
            } => {
                require_finite("task.curve.center[0]", center[0])?;
                require_finite("task.curve.center[1]", center[1])?;
                require_positive("task.curve.amplitude[0]", amplitude[0])?;
                require_positive("task.curve.amplitude[1]", amplitude[1])?;
                require_positive("task.curve.frequency_ratio", *frequency_ratio)?;
                Ok(Box::new(AlphaCurve {
                    center: Vector2::from(*center),
                    amplitude: Vector2::from(*amplitude),
                    ratio: *frequency_ratio,
                    duration,
                }))
            }
            CurveSpec::Polyline { points } => Ok(Box::new(PolylineCurve::new(points, duration)?)),
            CurveSpec::Strokes { strokes } => written(strokes, duration),
            CurveSpec::Text { text, font, fit } => {
                letters::check_box("task.curve.fit", *fit)?;
                written(&letters::layout(text, *font, *fit)?, duration)
            }
        }
    }
}

/// A written curve from strokes, refused when it is too fast for its duration.
fn written(strokes: &[Vec<[f64; 2]>], duration: f64) -> Result<Box<dyn Curve>, SimError> {
    let c = StrokesCurve::new(strokes, duration)?;
    check_peaks(&c)?;
    Ok(Box::new(c))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_specs_read_back_from_toml() {
        let src = r#"
            kind = "text"
            text = "ae"
        "#;
        let spec: CurveSpec = toml::from_str(src).unwrap();
        assert_eq!(
            spec,
            CurveSpec::Text {
                text: "ae".into(),
                font: Font::Roman,
                fit: letters::DEFAULT_BOX
            }
        );
        let c = spec.build(4.0).unwrap();
        assert!(c.has_pen_ups());
        let strokes = CurveSpec::Strokes {
            strokes: vec![
                vec![[0.0, 0.3], [0.01, 0.31]],
                vec![[0.02, 0.3], [0.03, 0.3]],
            ],
        };
        let back: CurveSpec = toml::from_str(&toml::to_string(&strokes).unwrap()).unwrap();
        assert_eq!(back, strokes);
        let e = CurveSpec::Text {
            text: "a".into(),
            font: Font::Greek,
            fit: [0.0, 0.0, 0.0, 1.0],
        }
        .build(1.0)
        .unwrap_err();
        assert!(e.to_string().contains("task.curve.fit"), "{e}");
    }
}
