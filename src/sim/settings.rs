/// A setting outside its bounds; `field` is its path in the scenario file, e.g. `laser.beams`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SettingsError {
    #[error("`{field}` is {value}, expected a number in [{min}, {max}]")]
    OutOfRange {
        field: &'static str,
        value: f64,
        min: f64,
        max: f64,
    },
    #[error("`{field}` is {value}, expected one of {allowed:?}")]
    NotAllowed {
        field: &'static str,
        value: f64,
        allowed: &'static [f64],
    },
}

/// Checks that `value` is finite and within [`min`, `max`].
pub(crate) fn in_range(
    field: &'static str,
    value: f64,
    min: f64,
    max: f64,
) -> Result<f64, SettingsError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(value)
    } else {
        Err(SettingsError::OutOfRange {
            field,
            value,
            min,
            max,
        })
    }
}
