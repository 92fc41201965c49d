//! The shape both files share: a row of numbers per line, whitespace-separated, `#` comments and
//! blank lines skipped; and its one error, which names the file, the line and the field.

use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::io::carmen_read::FieldProblem;

/// What can go wrong reading a file of rows. Lines count from 1; `field` counts from 1.
#[derive(Debug, Error)]
pub enum TableError {
    #[error("{}: cannot read: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(
        "{}:{line}: {found} fields, expected {} ({})",
        path.display(),
        names.len(),
        names.join(" ")
    )]
    FieldCount {
        path: PathBuf,
        line: u64,
        found: usize,
        /// The row's layout, so the reader sees what was meant.
        names: &'static [&'static str],
    },
    #[error("{}:{line}: field {field} ({name}): {found:?} is {problem}", path.display())]
    BadField {
        path: PathBuf,
        line: u64,
        field: usize,
        name: &'static str,
        found: String,
        problem: FieldProblem,
    },
}

pub fn read_text(path: &Path) -> Result<String, TableError> {
    std::fs::read_to_string(path).map_err(|source| TableError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Every row of `text`, each `N` finite numbers named by `names`.
pub fn rows<const N: usize>(
    text: &str,
    path: &Path,
    names: &'static [&'static str; N],
) -> Result<Vec<[f64; N]>, TableError> {
    let mut out = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let line = index as u64 + 1;
        let tokens: Vec<&str> = trimmed.split_whitespace().collect();
        if tokens.len() != N {
            return Err(TableError::FieldCount {
                path: path.to_path_buf(),
                line,
                found: tokens.len(),
                names,
            });
        }
        let mut row = [0.0; N];
        for (k, (value, token)) in row.iter_mut().zip(&tokens).enumerate() {
            let problem = match token.parse::<f64>() {
                Ok(v) if v.is_finite() => {
                    *value = v;
                    continue;
                }
                Ok(_) => FieldProblem::NotFinite,
                Err(_) => FieldProblem::NotANumber,
            };
            return Err(TableError::BadField {
                path: path.to_path_buf(),
                line,
                field: k + 1,
                name: names[k],
                found: (*token).to_owned(),
                problem,
            });
        }
        out.push(row);
    }
    Ok(out)
}
