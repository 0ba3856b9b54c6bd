//! The one colour map of the crate, shared by the renderer (scenes of every mode) and
//! the gain map's colours (in the app and in the headless `sweep --png`): it imports
//! nothing, so every layer may use it.

/// Viridis (matplotlib's perceptually uniform map), `t` in 0..1 (clamped; NaN → 0),
/// as opaque sRGB: piecewise linear through its nine equally spaced stops.
pub fn viridis(t: f32) -> [f32; 4] {
    const STOPS: [[u8; 3]; 9] = [
        [0x44, 0x01, 0x54],
        [0x47, 0x2d, 0x7b],
        [0x3b, 0x52, 0x8b],
        [0x2c, 0x72, 0x8e],
        [0x21, 0x90, 0x8c],
        [0x27, 0xad, 0x81],
        [0x5d, 0xc8, 0x63],
        [0xaa, 0xdc, 0x32],
        [0xfd, 0xe7, 0x25],
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f32;
    let i = (x as usize).min(STOPS.len() - 2);
    let f = x - i as f32;
    let ch = |c: usize| {
        let (a, b) = (f32::from(STOPS[i][c]), f32::from(STOPS[i + 1][c]));
        (a + (b - a) * f) / 255.0
    };
    [ch(0), ch(1), ch(2), 1.0]
}

/// The colour of each learner of the comparison (ILC, PI², PI^BB, model-based, CMA-ES),
/// as opaque sRGB, the same in the app and the figures.
pub const LEARNER_COLOURS: [[f32; 4]; 5] = [
    [0.12, 0.44, 0.71, 1.0],
    [0.85, 0.35, 0.09, 1.0],
    [0.20, 0.60, 0.25, 1.0],
    [0.35, 0.35, 0.38, 1.0],
    [0.80, 0.62, 0.05, 1.0],
];

/// The colour of the basis fit (v_d fitted in the reward learners' basis).
pub const FLOOR_COLOUR: [f32; 4] = [0.55, 0.30, 0.62, 1.0];

/// The colour of the basis optimum (the weights minimising the closed-loop error).
pub const OPTIMUM_COLOUR: [f32; 4] = [0.80, 0.22, 0.45, 1.0];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_matches_table_ends() {
        // matplotlib: viridis(0) = #440154, viridis(1) = #fde725.
        let close =
            |a: [f32; 4], b: [u8; 3]| (0..3).all(|i| (a[i] * 255.0 - b[i] as f32).abs() < 3.0);
        assert!(close(viridis(0.0), [0x44, 0x01, 0x54]));
        assert!(close(viridis(1.0), [0xfd, 0xe7, 0x25]));
        assert!(close(viridis(0.5), [0x21, 0x91, 0x8c]));
    }

    #[test]
    fn viridis_clamps_and_maps_nan_to_its_start() {
        assert_eq!(viridis(-1.0), viridis(0.0));
        assert_eq!(viridis(2.0), viridis(1.0));
        assert_eq!(viridis(f32::NAN), viridis(0.0));
        assert!((0..3).all(|i| viridis(0.3)[i] <= 1.0 && viridis(0.3)[i] >= 0.0));
    }
}
