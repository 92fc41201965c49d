//! A line's tokens, taken one field at a time, each checked and named for the errors.

use std::path::Path;
use std::str::SplitAsciiWhitespace;

use super::error::{CarmenError, FieldProblem, LineKind};
use crate::frame::Stamp;
use crate::geom::Pose2;

/// Walks a line's tokens, naming each field for the errors.
pub struct Cursor<'a> {
    text: &'a str,
    tokens: SplitAsciiWhitespace<'a>,
    /// Tokens taken so far (the next one is field `field + 1`).
    field: usize,
    total: usize,
    kind: LineKind,
    /// The line type's layout, for count errors.
    layout: &'static str,
    path: &'a Path,
    line: u64,
}

impl<'a> Cursor<'a> {
    pub fn new(
        kind: LineKind,
        layout: &'static str,
        text: &'a str,
        path: &'a Path,
        line: u64,
    ) -> Self {
        Self {
            text,
            tokens: text.split_ascii_whitespace(),
            field: 0,
            // A first pass to count, so a wrong count is reported as such before any parsing.
            total: text.split_ascii_whitespace().count(),
            kind,
            layout,
            path,
            line,
        }
    }

    fn count_error(&self, expected: usize) -> CarmenError {
        CarmenError::FieldCount {
            path: self.path.to_path_buf(),
            line: self.line,
            kind: self.kind,
            found: self.total,
            expected,
            layout: self.layout,
        }
    }

    pub fn expect_total(&self, expected: usize) -> Result<(), CarmenError> {
        if self.total == expected {
            Ok(())
        } else {
            Err(self.count_error(expected))
        }
    }

    pub fn expect_at_least(&self, expected: usize) -> Result<(), CarmenError> {
        if self.total >= expected {
            Ok(())
        } else {
            Err(self.count_error(expected))
        }
    }

    pub fn word(&mut self) -> Result<&'a str, CarmenError> {
        self.field += 1;
        // Totals are checked before fields are taken, so running out is a count error.
        match self.tokens.next() {
            Some(token) => Ok(token),
            None => Err(self.count_error(self.field)),
        }
    }

    fn bad(
        &self,
        token: &str,
        name: &'static str,
        problem: FieldProblem,
        expected: &'static str,
    ) -> CarmenError {
        CarmenError::BadField {
            path: self.path.to_path_buf(),
            line: self.line,
            column: token.as_ptr() as usize - self.text.as_ptr() as usize + 1,
            kind: self.kind,
            field: self.field,
            name,
            found: token.to_string(),
            problem,
            expected,
        }
    }

    pub fn bounded(
        &mut self,
        name: &'static str,
        expected: &'static str,
        ok: impl Fn(f64) -> bool,
    ) -> Result<f64, CarmenError> {
        let token = self.word()?;
        match token.parse::<f64>() {
            Err(_) => Err(self.bad(token, name, FieldProblem::NotANumber, expected)),
            Ok(v) if !v.is_finite() => {
                Err(self.bad(token, name, FieldProblem::NotFinite, expected))
            }
            Ok(v) if !ok(v) => Err(self.bad(token, name, FieldProblem::OutOfRange, expected)),
            Ok(v) => Ok(v),
        }
    }

    /// A finite timestamp and the decimals its text has, so that it can be written back as the
    /// log wrote it (see `Stamp`).
    pub fn stamp(&mut self, name: &'static str) -> Result<Stamp, CarmenError> {
        let token = self.word()?;
        if let Some(stamp) = Stamp::parse(token) {
            return Ok(stamp);
        }
        // An exponent form (`9.76e8`): its value, written back at microseconds.
        match token.parse::<f64>() {
            Ok(time_s) if time_s.is_finite() => Ok(Stamp {
                time_s,
                decimals: 6,
            }),
            Ok(_) => Err(self.bad(token, name, FieldProblem::NotFinite, "a finite number")),
            Err(_) => Err(self.bad(token, name, FieldProblem::NotANumber, "a finite number")),
        }
    }

    pub fn finite(&mut self, name: &'static str) -> Result<f64, CarmenError> {
        self.bounded(name, "a finite number", |_| true)
    }

    pub fn pose(&mut self, names: [&'static str; 3]) -> Result<Pose2, CarmenError> {
        Ok(Pose2::new(
            self.finite(names[0])?,
            self.finite(names[1])?,
            self.finite(names[2])?,
        ))
    }

    /// A count of items that must fit in the line with at least `after` more fields behind them,
    /// checked before anything is allocated for them.
    pub fn count(
        &mut self,
        name: &'static str,
        min: usize,
        after: usize,
    ) -> Result<usize, CarmenError> {
        let token = self.word()?;
        let expected = if min == 0 {
            "a whole number of items"
        } else {
            "a whole number of items, at least 1"
        };
        let n = match token.parse::<usize>() {
            Ok(n) if n >= min => n,
            Ok(_) => return Err(self.bad(token, name, FieldProblem::OutOfRange, expected)),
            Err(_) => return Err(self.bad(token, name, FieldProblem::NotANumber, expected)),
        };
        let needed = self.field.saturating_add(n).saturating_add(after);
        if needed > self.total {
            return Err(self.count_error(needed));
        }
        Ok(n)
    }

    pub fn ranges(&mut self, n: usize) -> Result<Vec<f64>, CarmenError> {
        let expected = "a range in metres, finite and >= 0";
        let mut ranges_m = Vec::with_capacity(n);
        for _ in 0..n {
            let token = self.word()?;
            let v = match token.parse::<f64>() {
                Err(_) => return Err(self.bad(token, "range", FieldProblem::NotANumber, expected)),
                Ok(v) => v,
            };
            if !v.is_finite() {
                return Err(self.bad(token, "range", FieldProblem::NotFinite, expected));
            }
            if v < 0.0 {
                return Err(self.bad(token, "range", FieldProblem::NegativeRange, expected));
            }
            ranges_m.push(v);
        }
        Ok(ranges_m)
    }
}
