//! The choice of kernel for a time loop, written once: the paper's four links in the
//! horizontal plane run on [`Plant4`] (two links per SSE2 register), compiled a second
//! time for AVX2 and chosen at run time when the CPU has it; any other arm runs on the
//! generic [`Plant`]. The AVX2 copy is the same code in three-operand instructions with
//! the same rounding (no FMA): results are identical, bit for bit (the tests of the
//! loops in `paper::ilc` and `paper::ideal` compare them).

use super::Plant;
use super::four_link::Plant4;
use super::kernel::Kernel;

/// A time loop written once for every [`Kernel`] (the learning trial of eq. (45), the
/// constrained motion of Section 4): what [`run_on_best_kernel`] runs.
pub(crate) trait KernelLoop<const N: usize> {
    type Output;

    /// Runs the loop on kernel `k`. Implementations are `#[inline(always)]`, so that the
    /// whole loop is compiled inside [`run_avx2`] for AVX2.
    fn run<K: Kernel<N>>(self, k: &K) -> Self::Output;
}

/// Runs `job` on the fastest kernel for `plant` (see the module documentation).
pub(crate) fn run_on_best_kernel<const N: usize, L: KernelLoop<N>>(
    plant: &Plant<N>,
    job: L,
) -> L::Output {
    match Plant4::new(plant) {
        Some(k) => run_four_link(&k, job),
        None => job.run(plant),
    }
}

/// `job` on the four-link kernel, for AVX2 when the CPU has it and for the baseline
/// otherwise.
fn run_four_link<const N: usize, L: KernelLoop<N>>(k: &Plant4, job: L) -> L::Output {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, checked just above.
        return unsafe { run_avx2(k, job) };
    }
    job.run(k)
}

/// `job` on the four-link kernel, compiled for AVX2 (the caller checks the CPU).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(crate) fn run_avx2<const N: usize, L: KernelLoop<N>>(k: &Plant4, job: L) -> L::Output {
    job.run(k)
}
