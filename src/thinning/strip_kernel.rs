//! One step's rule over a stretch of a strip, compiled for the widest vector unit the CPU has.
//!
//! The crate is built for baseline x86-64 (SSE2, two words a vector), so the same loop is also
//! compiled with AVX2 (four) and AVX-512 (eight, and three-input logic instructions) enabled, and
//! the widest the CPU supports is picked at run time: on office maps AVX-512 is about 7× faster
//! than the baseline.

use super::word_rule::removable;

/// Writes to `out[i]` the cells of word `centre[i + 1]` that the step removes, for every `i`.
/// `west`, `centre` and `east` are three neighbouring strips, consecutive rows of them, each
/// `out.len() + 2` words: the stretch with one row above and one below.
#[inline(always)]
fn removable_strip<const STEP_TWO: bool>(
    west: &[u64],
    centre: &[u64],
    east: &[u64],
    out: &mut [u64],
) {
    let n = out.len();
    let (west, centre, east) = (&west[..n + 2], &centre[..n + 2], &east[..n + 2]);
    for (i, out) in out.iter_mut().enumerate() {
        *out = removable::<STEP_TWO>(
            [west[i], centre[i], east[i]],
            [west[i + 1], centre[i + 1], east[i + 1]],
            [west[i + 2], centre[i + 2], east[i + 2]],
        );
    }
}

/// The instruction sets [`StripKernel::run`] can use, detected once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum StripKernel {
    Portable,
    #[cfg(target_arch = "x86_64")]
    Avx2,
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl StripKernel {
    /// The widest kernel this CPU supports.
    pub(super) fn detect() -> Self {
        Self::ALL
            .iter()
            .copied()
            .find(|kernel| kernel.supported())
            .unwrap_or(Self::Portable)
    }

    /// Every kernel, widest first.
    const ALL: &'static [Self] = &[
        #[cfg(target_arch = "x86_64")]
        Self::Avx512,
        #[cfg(target_arch = "x86_64")]
        Self::Avx2,
        Self::Portable,
    ];

    /// Whether this CPU has the instructions the kernel uses.
    fn supported(self) -> bool {
        match self {
            Self::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Self::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            Self::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
        }
    }

    /// [`removable_strip`] for step 1 (`STEP_TWO == false`) or step 2.
    #[inline]
    pub(super) fn run<const STEP_TWO: bool>(
        self,
        west: &[u64],
        centre: &[u64],
        east: &[u64],
        out: &mut [u64],
    ) {
        match self {
            Self::Portable => removable_strip::<STEP_TWO>(west, centre, east, out),
            // SAFETY: the kernels are only made by `detect` (and tests), which check `supported`.
            #[cfg(target_arch = "x86_64")]
            Self::Avx2 => unsafe { removable_strip_avx2::<STEP_TWO>(west, centre, east, out) },
            #[cfg(target_arch = "x86_64")]
            Self::Avx512 => unsafe { removable_strip_avx512::<STEP_TWO>(west, centre, east, out) },
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn removable_strip_avx2<const STEP_TWO: bool>(
    west: &[u64],
    centre: &[u64],
    east: &[u64],
    out: &mut [u64],
) {
    removable_strip::<STEP_TWO>(west, centre, east, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn removable_strip_avx512<const STEP_TWO: bool>(
    west: &[u64],
    centre: &[u64],
    east: &[u64],
    out: &mut [u64],
) {
    removable_strip::<STEP_TWO>(west, centre, east, out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Every kernel this CPU runs gives the scalar rule's answer, on stretches of every length
    /// around the vector widths.
    #[test]
    fn every_supported_kernel_agrees_with_the_scalar_rule() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for n in 0..40 {
            let mut strip = || -> Vec<u64> {
                // Dense words, so that many cells are removable in both steps.
                (0..n + 2)
                    .map(|_| rng.random::<u64>() | rng.random::<u64>())
                    .collect()
            };
            let (west, centre, east) = (strip(), strip(), strip());
            let expected = |step_two: bool| -> Vec<u64> {
                (0..n)
                    .map(|i| {
                        let rows = |r: usize| [west[r], centre[r], east[r]];
                        if step_two {
                            removable::<true>(rows(i), rows(i + 1), rows(i + 2))
                        } else {
                            removable::<false>(rows(i), rows(i + 1), rows(i + 2))
                        }
                    })
                    .collect()
            };
            for &kernel in StripKernel::ALL.iter().filter(|k| k.supported()) {
                let mut out = vec![0; n];
                kernel.run::<false>(&west, &centre, &east, &mut out);
                assert_eq!(out, expected(false), "{kernel:?}, step 1, {n} rows");
                kernel.run::<true>(&west, &centre, &east, &mut out);
                assert_eq!(out, expected(true), "{kernel:?}, step 2, {n} rows");
            }
        }
    }
}
