//! The one error of a validated setting outside its bounds, whatever the stage:
//! `field = value: expected RANGE`. The loader of the file adds `file:line: ` in front
//! ([`Located`]), finding the line with [`crate::ron_file::RonFile::line_of`].

use std::borrow::Cow;
use std::fmt;
use std::path::PathBuf;

/// A setting outside its bounds (a count is given as its `f64`, exact below 2⁵³).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field} = {value}: expected {expected}")]
pub struct OutOfRange {
    /// The setting's path in its file, e.g. `laser.beams`, `boxes[2].size.0`.
    pub field: String,
    pub value: f64,
    /// The range in words, e.g. `a number in [2, 4000]`, `a probability in (0.5, 1)`.
    pub expected: Cow<'static, str>,
}

impl OutOfRange {
    pub fn new(
        field: impl Into<String>,
        value: f64,
        expected: impl Into<Cow<'static, str>>,
    ) -> OutOfRange {
        OutOfRange {
            field: field.into(),
            value,
            expected: expected.into(),
        }
    }

    /// The same error seen from the enclosing section: `cell_m` in `grid` is `grid.cell_m`.
    pub fn within(mut self, section: &str) -> OutOfRange {
        self.field = format!("{section}.{}", self.field);
        self
    }
}

/// `value` if it is finite and in `[min, max]`.
pub fn in_range(field: &str, value: f64, min: f64, max: f64) -> Result<f64, OutOfRange> {
    if value.is_finite() && value >= min && value <= max {
        Ok(value)
    } else {
        Err(OutOfRange::new(
            field,
            value,
            format!("a number in [{min}, {max}]"),
        ))
    }
}

/// Where a setting is written: `file:line`, or only `file` when the file does not write it (a
/// default, a value from the command line) or the settings were built in code.
#[derive(Clone, Debug, PartialEq)]
pub struct Located {
    pub path: PathBuf,
    pub line: Option<usize>,
}

impl fmt::Display for Located {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{line}", self.path.display()),
            None => write!(f, "{}", self.path.display()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_shape_for_every_stage() {
        let e = in_range("beams", 0.0, 2.0, 4000.0)
            .unwrap_err()
            .within("laser");
        assert_eq!(
            e.to_string(),
            "laser.beams = 0: expected a number in [2, 4000]"
        );
        let e = OutOfRange::new("cell_m", f64::NAN, "a number in (0, 10] metres");
        assert_eq!(
            e.to_string(),
            "cell_m = NaN: expected a number in (0, 10] metres"
        );
    }
}
