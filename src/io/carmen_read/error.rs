use std::fmt;
use std::path::PathBuf;

use thiserror::Error;

/// The line types the reader parses (others are skipped and counted by name).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineKind {
    Flaser,
    RobotLaser1,
    Odom,
    TruePos,
    Param,
}

impl LineKind {
    pub fn from_tag(tag: &str) -> Option<LineKind> {
        match tag {
            "FLASER" => Some(LineKind::Flaser),
            "ROBOTLASER1" => Some(LineKind::RobotLaser1),
            "ODOM" => Some(LineKind::Odom),
            "TRUEPOS" => Some(LineKind::TruePos),
            "PARAM" => Some(LineKind::Param),
            _ => None,
        }
    }

    pub fn tag(self) -> &'static str {
        match self {
            LineKind::Flaser => "FLASER",
            LineKind::RobotLaser1 => "ROBOTLASER1",
            LineKind::Odom => "ODOM",
            LineKind::TruePos => "TRUEPOS",
            LineKind::Param => "PARAM",
        }
    }
}

impl fmt::Display for LineKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.tag())
    }
}

/// What is wrong with one field of a line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FieldProblem {
    /// Not a number at all (or not an integer where a count is expected).
    NotANumber,
    /// NaN or infinite.
    NotFinite,
    /// A range reading below zero.
    NegativeRange,
    /// A count or setting outside what the format allows.
    OutOfRange,
}

impl fmt::Display for FieldProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FieldProblem::NotANumber => "not a number",
            FieldProblem::NotFinite => "not finite",
            FieldProblem::NegativeRange => "a negative range",
            FieldProblem::OutOfRange => "out of range",
        })
    }
}

/// Everything that can go wrong reading a CARMEN log. Line numbers count from 1; `field` is the
/// 1-based token number on the line (the tag is token 1) and `column` its 1-based byte column.
#[derive(Debug, Error)]
pub enum CarmenError {
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// Reading failed partway, as a truncated or corrupt gzip stream does: the line it was on.
    #[error("{}:{line}: cannot read: {source}; expected the rest of the log (truncated?)", path.display())]
    ReadLine {
        path: PathBuf,
        line: u64,
        source: std::io::Error,
    },
    #[error("{}:{line}: not UTF-8 text, expected a CARMEN log line", path.display())]
    NotText { path: PathBuf, line: u64 },
    #[error(
        "{}:{line}: {kind} line has {found} fields, expected {expected} ({layout})",
        path.display()
    )]
    FieldCount {
        path: PathBuf,
        line: u64,
        kind: LineKind,
        found: usize,
        expected: usize,
        /// The line's layout, so the reader sees what was meant.
        layout: &'static str,
    },
    #[error(
        "{}:{line}:{column}: {kind} field {field} ({name}) is `{found}`: {problem}, expected {expected}",
        path.display()
    )]
    BadField {
        path: PathBuf,
        line: u64,
        column: usize,
        kind: LineKind,
        field: usize,
        name: &'static str,
        found: String,
        problem: FieldProblem,
        expected: &'static str,
    },
    #[error("{}: {}", path.display(), no_scans(*lines))]
    NoScans { path: PathBuf, lines: u64 },
}

impl CarmenError {
    /// The line an error is on, where it is about one line.
    pub fn line(&self) -> Option<u64> {
        match self {
            CarmenError::NotText { line, .. }
            | CarmenError::FieldCount { line, .. }
            | CarmenError::BadField { line, .. }
            | CarmenError::ReadLine { line, .. } => Some(*line),
            CarmenError::Io { .. } | CarmenError::NoScans { .. } => None,
        }
    }
}

fn no_scans(lines: u64) -> String {
    if lines == 0 {
        "empty file: expected at least one laser scan (FLASER or ROBOTLASER1)".to_owned()
    } else {
        format!(
            "no usable laser scan (FLASER or ROBOTLASER1) in {lines} lines, expected at least one"
        )
    }
}
