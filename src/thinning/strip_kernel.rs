//! One step's rule over a stretch of a strip, compiled for the widest vector unit the CPU has.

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
#[derive(Clone, Copy, Debug)]
pub(super) enum StripKernel {
    Portable,
    #[cfg(target_arch = "x86_64")]
    Avx2,
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl StripKernel {
    pub(super) fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Self::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Self::Avx2;
            }
        }
        Self::Portable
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
            // SAFETY: `detect` chose these variants only where the CPU has the features.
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
