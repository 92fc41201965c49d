//! The precision outputs are written at, so that their bytes are the same on every machine.

/// The step every length and coordinate in an output file is rounded to (m): 0.1 mm.
pub const ROUNDING_M: f64 = 1e-4;

/// `value` rounded to [`ROUNDING_M`], printed as the shortest decimal (0.3, not
/// 0.30000000000000004) and never -0. Rounding twice gives the same value.
pub fn round_m(value: f64) -> f64 {
    let rounded = (value / ROUNDING_M).round() * ROUNDING_M;
    let rounded: f64 = format!("{rounded:.4}").parse().unwrap_or(rounded);
    if rounded == 0.0 {
        0.0
    } else {
        rounded
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounds_to_a_tenth_of_a_millimetre_and_again_to_itself() {
        assert_eq!(round_m(0.1 + 0.2), 0.3);
        assert_eq!(round_m(1.234_56), 1.2346);
        assert_eq!(round_m(-0.000_01).to_string(), "0");
        for v in [0.123_456_7, -3.000_05, 12_345.678_91, 1e-9] {
            assert_eq!(round_m(round_m(v)), round_m(v));
        }
    }
}
