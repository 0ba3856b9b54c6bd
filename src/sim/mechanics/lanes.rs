//! Two f64 lanes, the width of an SSE2 register. On x86-64 an `__m128d` and SSE2
//! intrinsics, so that code written in lane pairs stays in lane pairs (left to itself, the
//! compiler takes pairs apart and regroups them with many shuffles and spills); elsewhere
//! (e.g. wasm32) two plain f64.

pub(crate) use imp::F2;

#[cfg(target_arch = "x86_64")]
mod imp {
    // SAFETY (every `unsafe` below): SSE2 is part of the x86-64 baseline, so the intrinsics
    // are always available; none of them touches memory.
    use std::arch::x86_64::{
        __m128d, _mm_add_pd, _mm_add_sd, _mm_andnot_pd, _mm_cmpnlt_pd, _mm_cvtsd_f64, _mm_max_pd,
        _mm_movemask_pd, _mm_mul_pd, _mm_set_pd, _mm_set1_pd, _mm_shuffle_pd, _mm_sub_pd,
        _mm_unpackhi_pd, _mm_unpacklo_pd,
    };

    #[derive(Debug, Clone, Copy)]
    pub(crate) struct F2(__m128d);

    impl F2 {
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> Self {
            F2(unsafe { _mm_set_pd(b, a) })
        }

        #[inline(always)]
        pub fn splat(a: f64) -> Self {
            F2(unsafe { _mm_set1_pd(a) })
        }

        #[inline(always)]
        pub fn lo(self) -> f64 {
            unsafe { _mm_cvtsd_f64(self.0) }
        }

        #[inline(always)]
        pub fn hi(self) -> f64 {
            unsafe { _mm_cvtsd_f64(_mm_unpackhi_pd(self.0, self.0)) }
        }

        /// (a₁, a₀).
        #[inline(always)]
        pub fn swap(self) -> Self {
            F2(unsafe { _mm_shuffle_pd::<1>(self.0, self.0) })
        }

        /// (a₀, b₀).
        #[inline(always)]
        pub fn unpack_lo(a: Self, b: Self) -> Self {
            F2(unsafe { _mm_unpacklo_pd(a.0, b.0) })
        }

        /// (a₁, b₁).
        #[inline(always)]
        pub fn unpack_hi(a: Self, b: Self) -> Self {
            F2(unsafe { _mm_unpackhi_pd(a.0, b.0) })
        }

        /// a₀ + a₁.
        #[inline(always)]
        pub fn sum(self) -> f64 {
            unsafe { _mm_cvtsd_f64(_mm_add_sd(self.0, _mm_unpackhi_pd(self.0, self.0))) }
        }

        /// |a_i| < limit and |b_i| < limit for both lanes of both. A NaN in `a` may pass
        /// (maxpd keeps its second operand): callers use this to pick a fast path whose
        /// result is NaN for a NaN input, as the slow path's is.
        #[inline(always)]
        pub fn abs_below(a: Self, b: Self, limit: f64) -> bool {
            unsafe {
                let mask = _mm_set1_pd(-0.0);
                let m = _mm_max_pd(_mm_andnot_pd(mask, a.0), _mm_andnot_pd(mask, b.0));
                _mm_movemask_pd(_mm_cmpnlt_pd(m, _mm_set1_pd(limit))) == 0
            }
        }

        #[inline(always)]
        pub(super) fn add(self, b: Self) -> Self {
            F2(unsafe { _mm_add_pd(self.0, b.0) })
        }

        #[inline(always)]
        pub(super) fn sub(self, b: Self) -> Self {
            F2(unsafe { _mm_sub_pd(self.0, b.0) })
        }

        #[inline(always)]
        pub(super) fn mul(self, b: Self) -> Self {
            F2(unsafe { _mm_mul_pd(self.0, b.0) })
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod imp {
    #[derive(Debug, Clone, Copy)]
    pub(crate) struct F2([f64; 2]);

    impl F2 {
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> Self {
            F2([a, b])
        }

        #[inline(always)]
        pub fn splat(a: f64) -> Self {
            F2([a, a])
        }

        #[inline(always)]
        pub fn lo(self) -> f64 {
            self.0[0]
        }

        #[inline(always)]
        pub fn hi(self) -> f64 {
            self.0[1]
        }

        /// (a₁, a₀).
        #[inline(always)]
        pub fn swap(self) -> Self {
            F2([self.0[1], self.0[0]])
        }

        /// (a₀, b₀).
        #[inline(always)]
        pub fn unpack_lo(a: Self, b: Self) -> Self {
            F2([a.0[0], b.0[0]])
        }

        /// (a₁, b₁).
        #[inline(always)]
        pub fn unpack_hi(a: Self, b: Self) -> Self {
            F2([a.0[1], b.0[1]])
        }

        /// a₀ + a₁.
        #[inline(always)]
        pub fn sum(self) -> f64 {
            self.0[0] + self.0[1]
        }

        /// |a_i| < limit and |b_i| < limit for both lanes of both.
        #[inline(always)]
        pub fn abs_below(a: Self, b: Self, limit: f64) -> bool {
            (a.0[0].abs() < limit)
                & (a.0[1].abs() < limit)
                & (b.0[0].abs() < limit)
                & (b.0[1].abs() < limit)
        }

        #[inline(always)]
        pub(super) fn add(self, b: Self) -> Self {
            F2([self.0[0] + b.0[0], self.0[1] + b.0[1]])
        }

        #[inline(always)]
        pub(super) fn sub(self, b: Self) -> Self {
            F2([self.0[0] - b.0[0], self.0[1] - b.0[1]])
        }

        #[inline(always)]
        pub(super) fn mul(self, b: Self) -> Self {
            F2([self.0[0] * b.0[0], self.0[1] * b.0[1]])
        }
    }
}

impl F2 {
    /// Elements i and i + 1 of an array (0 beyond its end).
    #[inline(always)]
    pub fn pair<const N: usize>(a: &[f64; N], i: usize) -> Self {
        F2::new(lane(a, i), lane(a, i + 1))
    }
}

/// Element i of an array, 0 beyond its end: lets code written for four links compile
/// for every N without a panic path (for N = 4 the test folds away).
#[inline(always)]
pub(crate) fn lane<const N: usize>(a: &[f64; N], i: usize) -> f64 {
    a.get(i).copied().unwrap_or(0.0)
}

impl std::ops::Add for F2 {
    type Output = F2;
    #[inline(always)]
    fn add(self, b: F2) -> F2 {
        F2::add(self, b)
    }
}

impl std::ops::Sub for F2 {
    type Output = F2;
    #[inline(always)]
    fn sub(self, b: F2) -> F2 {
        F2::sub(self, b)
    }
}

impl std::ops::Mul for F2 {
    type Output = F2;
    #[inline(always)]
    fn mul(self, b: F2) -> F2 {
        F2::mul(self, b)
    }
}

impl std::ops::AddAssign for F2 {
    #[inline(always)]
    fn add_assign(&mut self, b: F2) {
        *self = F2::add(*self, b);
    }
}

impl std::ops::SubAssign for F2 {
    #[inline(always)]
    fn sub_assign(&mut self, b: F2) {
        *self = F2::sub(*self, b);
    }
}
