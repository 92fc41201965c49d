//! Cell values: occupancy as quantized log-odds.
//!
//! A cell holds `round(1024 · ln(p / (1 − p)))` in an `i16`, with `i16::MIN` meaning "never
//! observed". Why `i16` rather than `f32`: half the memory (2 bytes a cell, 20 kB a 100 × 100
//! window), integer updates that are exact and platform-independent, and a sentinel for unobserved
//! cells without a second array. 1/1024 of a log-odds unit is far finer than any sensor model, and
//! OctoMap's clamp (0.12 … 0.97) spans only −2040 … 3560.

use crate::geom::CellState;

/// Quantization steps per log-odds unit.
pub const LOG_ODDS_STEPS_PER_UNIT: f64 = 1024.0;

/// The value of a cell never observed (or observed before its window dropped its cells; or,
/// kept as states, unknown when it did).
pub const UNOBSERVED: i16 = i16::MIN;

/// Quantized values saturate here, so that no probability collides with [`UNOBSERVED`].
const SATURATION: f64 = 30_000.0;

/// Quantizes a probability in (0, 1) to log-odds steps.
pub fn log_odds_of(probability: f64) -> i16 {
    let log_odds = (probability / (1.0 - probability)).ln() * LOG_ODDS_STEPS_PER_UNIT;
    log_odds.round().clamp(-SATURATION, SATURATION) as i16
}

/// The probability a quantized value stands for.
pub fn probability_of(value: i16) -> f64 {
    1.0 / (1.0 + (-f64::from(value) / LOG_ODDS_STEPS_PER_UNIT).exp())
}

/// The inverse sensor model and the state thresholds, in log-odds steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LogOddsModel {
    pub hit: i16,
    pub miss: i16,
    pub min: i16,
    pub max: i16,
    /// Free when the value is below this.
    pub free_below: i16,
    /// Occupied when the value is above this.
    pub occupied_above: i16,
}

impl LogOddsModel {
    /// Adds `delta` to a cell; an unobserved cell starts from the prior p = 0.5 (log-odds 0).
    #[inline]
    pub fn update(&self, value: i16, delta: i16) -> i16 {
        let base = if value == UNOBSERVED { 0 } else { value };
        base.saturating_add(delta).clamp(self.min, self.max)
    }

    /// What thinning sees: free below `free_below`, occupied above `occupied_above`, unknown in
    /// between and where never observed.
    #[inline]
    pub fn state(&self, value: i16) -> CellState {
        if value == UNOBSERVED {
            CellState::Unknown
        } else if value < self.free_below {
            CellState::Free
        } else if value > self.occupied_above {
            CellState::Occupied
        } else {
            CellState::Unknown
        }
    }

    /// Whether [`state`](Self::state) is occupied, in one comparison: [`UNOBSERVED`] lies below
    /// every threshold a probability quantizes to.
    #[inline]
    pub fn is_occupied(&self, value: i16) -> bool {
        value > self.occupied_above
    }

    /// The occupancy probability, or `None` where never observed.
    pub fn probability(&self, value: i16) -> Option<f64> {
        (value != UNOBSERVED).then(|| probability_of(value))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// OctoMap's model: hit 0.7, miss 0.4, clamped to [0.12, 0.97], thresholds 0.45 and 0.55
    /// (the grid settings' defaults, which `grid::settings` checks give this model).
    fn model() -> LogOddsModel {
        LogOddsModel {
            hit: log_odds_of(0.7),
            miss: log_odds_of(0.4),
            min: log_odds_of(0.12),
            max: log_odds_of(0.97),
            free_below: log_odds_of(0.45),
            occupied_above: log_odds_of(0.55),
        }
    }

    #[test]
    fn octomap_defaults_quantize_as_documented() {
        let m = model();
        assert_eq!((m.min, m.max), (-2040, 3560));
        assert_eq!((m.hit, m.miss), (868, -415));
        assert!((probability_of(m.hit) - 0.7).abs() < 1e-3);
    }

    #[test]
    fn one_miss_frees_and_one_hit_occupies() {
        let m = model();
        assert_eq!(m.state(m.update(UNOBSERVED, m.miss)), CellState::Free);
        assert_eq!(m.state(m.update(UNOBSERVED, m.hit)), CellState::Occupied);
        assert_eq!(m.state(UNOBSERVED), CellState::Unknown);
        assert_eq!(m.state(0), CellState::Unknown);
        assert_eq!(m.probability(UNOBSERVED), None);
    }

    #[test]
    fn updates_clamp() {
        let m = model();
        let mut v = UNOBSERVED;
        for _ in 0..20 {
            v = m.update(v, m.hit);
        }
        assert_eq!(v, m.max);
        for _ in 0..40 {
            v = m.update(v, m.miss);
        }
        assert_eq!(v, m.min);
    }
}
