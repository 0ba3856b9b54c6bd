//! How a kernel rounds a·b + c: [`Plain`] (the product rounded, then the sum: what the
//! source says) or [`Fused`] (one rounding, the CPU's fused multiply-add). The handwriting
//! time loops are written once over [`Madd`] and compiled twice; the fused copy runs only
//! inside code compiled for FMA (see `paper::handwriting::contact::on_surface`), where it
//! is one instruction for two and a shorter dependency chain.

/// a·b + c in the kernel's rounding.
pub(crate) trait Madd: Copy {
    fn madd(a: f64, b: f64, c: f64) -> f64;

    /// a · b of two 3-vectors, ((a0 b0 + a1 b1) + a2 b2).
    #[inline(always)]
    fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
        Self::madd(a[2], b[2], Self::madd(a[1], b[1], a[0] * b[0]))
    }

    /// a · b of two 4-vectors, (((a0 b0 + a1 b1) + a2 b2) + a3 b3).
    #[inline(always)]
    fn dot4(a: &[f64; 4], b: &[f64; 4]) -> f64 {
        Self::madd(
            a[3],
            b[3],
            Self::dot3(&[a[0], a[1], a[2]], &[b[0], b[1], b[2]]),
        )
    }
}

/// The product rounded, then the sum: bit for bit the plain expression `a * b + c`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Plain;

impl Madd for Plain {
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
}

/// One rounding ([`f64::mul_add`]). Outside code compiled for FMA this is a library call,
/// so only the FMA copies of the loops use it.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(crate) struct Fused;

impl Madd for Fused {
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_is_the_expression_and_fused_rounds_once() {
        let (a, b, c) = (1.0 + f64::EPSILON, 1.0 - f64::EPSILON, -1.0);
        // a·b = 1 − ε², which rounds to 1 in f64: the plain sum is 0, the fused one −ε².
        assert_eq!(Plain::madd(a, b, c), a * b + c);
        assert_eq!(Plain::madd(a, b, c), 0.0);
        assert_eq!(Fused::madd(a, b, c), -f64::EPSILON * f64::EPSILON);
        let (x, y) = ([1.0, 2.0, 3.0, 4.0], [0.5, -1.0, 2.0, 0.25]);
        assert_eq!(Plain::dot4(&x, &y), ((0.5 - 2.0) + 6.0) + 1.0);
        assert_eq!(Plain::dot3(&[1.0, 2.0, 3.0], &[0.5, -1.0, 2.0]), 4.5);
    }
}
