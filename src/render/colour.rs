//! Colours: the paper-figure palette, the trial colour ramp and sRGB helpers; the colour
//! map is [`crate::palette::viridis`].
//!
//! All colours are [`Rgba`]: sRGB-encoded, straight alpha, 0..1 .

pub use crate::palette::viridis;

/// sRGB-encoded RGBA, 0..1, straight alpha.
pub type Rgba = [f32; 4];

/// Canvas background: a warm paper white.
pub const PAPER: Rgba = [0.992, 0.990, 0.982, 1.0];
/// The desired trajectory x_d: near-black ink.
pub const TARGET: Rgba = [0.10, 0.10, 0.12, 1.0];
/// Arm links: a muted slate blue-grey.
pub const ARM_LINK: Rgba = [0.56, 0.62, 0.70, 1.0];
/// Joint discs: white, so they read as pins.
pub const ARM_JOINT: Rgba = [1.0, 1.0, 1.0, 1.0];
/// Outlines of links, joints and markers.
pub const ARM_OUTLINE: Rgba = [0.16, 0.18, 0.22, 1.0];
/// The current endpoint (pen tip).
pub const ENDPOINT: Rgba = [0.86, 0.24, 0.16, 1.0];

/// Colour of trial `k` of `n` (k = 0 the first, k = n − 1 the latest).
///
/// Early trials are light yellow-green and translucent, later ones move along viridis
/// through teal to a deep blue; the latest trial is opaque so it stands out. `k ≥ n` is
/// treated as the latest.
pub fn trial_colour(k: usize, n: usize) -> Rgba {
    let t = if n <= 1 {
        1.0
    } else {
        k.min(n - 1) as f32 / (n - 1) as f32
    };
    let mut c = viridis(0.84 - 0.62 * t);
    let latest = n == 0 || k + 1 >= n;
    c[3] = if latest { 1.0 } else { 0.6 + 0.25 * t };
    c
}

/// sRGB-encoded component → linear light.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Straight-alpha colour as 8-bit unorm (for vertex colours), clamped, non-finite → 0.
pub(crate) fn pack_straight(c: Rgba) -> [u8; 4] {
    let f = |v: f32| {
        let v = if v.is_finite() {
            v.clamp(0.0, 1.0)
        } else {
            0.0
        };
        (v * 255.0 + 0.5) as u8
    };
    [f(c[0]), f(c[1]), f(c[2]), f(c[3])]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latest_trial_is_opaque_and_earlier_ones_fade() {
        assert_eq!(trial_colour(4, 5)[3], 1.0);
        assert_eq!(trial_colour(9, 5)[3], 1.0);
        assert_eq!(trial_colour(0, 1)[3], 1.0);
        assert!(trial_colour(0, 5)[3] < trial_colour(3, 5)[3]);
        assert!(trial_colour(3, 5)[3] < 1.0);
    }

    #[test]
    fn packing_clamps() {
        assert_eq!(pack_straight([f32::NAN, 0.5, 0.0, 1.0]), [0, 128, 0, 255]);
        assert_eq!(pack_straight([1.0, 0.0, -1.0, 1.0]), [255, 0, 0, 255]);
    }
}
