//! The one reader of RON files (worlds, scenarios, sweeps, replay settings): its errors name the
//! file, the line and column of the offending token, and the field being read there.
//!
//! ron 0.12's `SpannedError` span is the parser's cursor before and after its last step, so
//! neither end is the token on its own: after skipping blanks the token is at `end`, after
//! reading into a value it starts at `start`. [`RonFile::parse`] works out which, and finds the
//! field by walking the text up to the token (serde's errors do not say which field they were
//! reading). [`RonFile::line_of`] walks it the other way, to put a line on a validation error.

use std::path::{Path, PathBuf};

use ron::error::{Error as RonError, Position};
use serde::de::DeserializeOwned;

/// Scenario, sweep and settings files are read with `implicit_some`, so optional fields take
/// plain values (`graph: gvg`, not `graph: Some(gvg)`). World files are read without it.
pub fn implicit_some() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// A RON file read into memory: its text is kept to locate errors found after parsing.
#[derive(Clone, Debug)]
pub struct RonFile {
    pub path: PathBuf,
    pub text: String,
}

/// Why a RON file could not be read into its type.
#[derive(Debug, thiserror::Error)]
pub enum RonFileError {
    #[error("{}: cannot read", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    // RON's own word for an empty file is "Expected opening `(`", which hides the cause.
    #[error("{}: empty file: expected a RON value, `( ... )`", path.display())]
    Empty { path: PathBuf },
    // Boxed: every loader's error holds this one.
    #[error(transparent)]
    Parse(Box<ParseError>),
}

/// Text that does not parse as its type, located at the offending token.
#[derive(Debug, thiserror::Error)]
#[error("{}:{line}:{column}: {}{code} ({near})", path.display(), field_prefix(field))]
pub struct ParseError {
    pub path: PathBuf,
    /// 1-based, of the offending token.
    pub line: usize,
    /// 1-based, in characters.
    pub column: usize,
    /// The field being read there, e.g. `checks[2].bound` (none at the top level).
    pub field: Option<String>,
    pub code: RonError,
    pub near: Near,
}

fn field_prefix(field: &Option<String>) -> String {
    field.as_ref().map_or(String::new(), |f| format!("`{f}`: "))
}

/// What the error points at.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Near {
    /// The offending token, as written (cut to a few dozen characters).
    Token(String),
    EndOfFile,
}

impl std::fmt::Display for Near {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Near::Token(token) => write!(f, "at `{token}`"),
            Near::EndOfFile => f.write_str("at the end of the file"),
        }
    }
}

/// Reads and parses `path` in one step.
pub fn load<T: DeserializeOwned>(path: &Path, options: &ron::Options) -> Result<T, RonFileError> {
    RonFile::read(path)?.parse(options)
}

impl RonFile {
    pub fn read(path: &Path) -> Result<RonFile, RonFileError> {
        let text = std::fs::read_to_string(path).map_err(|source| RonFileError::Io {
            path: path.to_owned(),
            source,
        })?;
        Ok(RonFile {
            path: path.to_owned(),
            text,
        })
    }

    /// Text that is not on disk (generated, or a test's), named `path` in errors.
    pub fn from_text(path: &Path, text: impl Into<String>) -> RonFile {
        RonFile {
            path: path.to_owned(),
            text: text.into(),
        }
    }

    pub fn parse<T: DeserializeOwned>(&self, options: &ron::Options) -> Result<T, RonFileError> {
        options
            .from_str(&self.text)
            .map_err(|e| self.locate(e.code, e.span.start, e.span.end))
    }

    fn locate(&self, code: RonError, start: Position, end: Position) -> RonFileError {
        let text = self.text.as_str();
        if skip_blank(text, 0) == text.len() {
            return RonFileError::Empty {
                path: self.path.clone(),
            };
        }
        let (start, end) = (offset_of(text, start), offset_of(text, end));
        let stepped = &text[start..end.max(start)];
        let mut at = if skip_blank(stepped, 0) == stepped.len() {
            end
        } else {
            skip_blank(text, start)
        };
        // At the end of the text the parser stops without a step over blanks, so a missing `,`
        // or `)` would otherwise point at the last token it read.
        let structural = matches!(
            code,
            RonError::Eof
                | RonError::ExpectedComma
                | RonError::ExpectedArrayEnd
                | RonError::ExpectedMapEnd
                | RonError::ExpectedStructLikeEnd
                | RonError::ExpectedOptionEnd
                | RonError::ExpectedMapColon
        );
        if structural && skip_blank(text, end) == text.len() {
            at = end;
        }
        // Numbers are read after their sign.
        if text[at..].starts_with(|c: char| c.is_ascii_digit()) && text[..at].ends_with(['-', '+'])
        {
            at -= 1;
        }
        let near = if skip_blank(text, at) == text.len() {
            at = text.len();
            Near::EndOfFile
        } else {
            Near::Token(token_at(text, at))
        };
        let groups = walk(text, |pos, _| pos >= at);
        let field = match &code {
            // The struct that lacks, or does not have, the field: drop the innermost segment.
            RonError::MissingStructField { field, .. }
            | RonError::DuplicateStructField { field, .. } => Some(join(
                &render(&groups[..groups.len().saturating_sub(1)]),
                field,
            )),
            RonError::NoSuchStructField { found, .. } => Some(join(
                &render(&groups[..groups.len().saturating_sub(1)]),
                found,
            )),
            _ => Some(render(&groups)).filter(|f| !f.is_empty()),
        };
        let (line, column) = line_column(text, at);
        RonFileError::Parse(Box::new(ParseError {
            path: self.path.clone(),
            line,
            column,
            field,
            code,
            near,
        }))
    }

    /// The line of the value of `field` (a path as [`ParseError`] names them, e.g.
    /// `mapping.grid.cell_m` or `boxes[0].size.1`), or of its nearest enclosing field the
    /// file writes; none when the file writes none of it (a default).
    pub fn line_of(&self, field: &str) -> Option<usize> {
        let mut field = field;
        loop {
            let mut found = None;
            walk(&self.text, |pos, groups| {
                let hit = render(groups) == field;
                if hit {
                    found = Some(pos);
                }
                hit
            });
            if let Some(pos) = found {
                return Some(line_column(&self.text, pos).0);
            }
            field = &field[..field.rfind(['.', '['])?];
        }
    }
}

fn join(path: &str, field: &str) -> String {
    if path.is_empty() {
        field.to_owned()
    } else {
        format!("{path}.{field}")
    }
}

/// The byte offset of a ron position (1-based line, column in characters).
fn offset_of(text: &str, p: Position) -> usize {
    let line_start: usize = text
        .split_inclusive('\n')
        .take(p.line.saturating_sub(1))
        .map(str::len)
        .sum();
    let line = &text[line_start.min(text.len())..];
    line_start
        + line
            .char_indices()
            .nth(p.col.saturating_sub(1))
            .map_or(line.len(), |(i, _)| i)
}

fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (
        before.matches('\n').count() + 1,
        before[line_start..].chars().count() + 1,
    )
}

/// The offset of the first character at or after `from` that is neither white space nor in a
/// comment (nested block comments as RON has them).
fn skip_blank(text: &str, from: usize) -> usize {
    // Bytes, not str slices: a comment is walked a byte at a time, and a byte inside a
    // multi-byte character is no place to slice text (`/` and `*` never occur inside one).
    let bytes = text.as_bytes();
    let mut i = from;
    while i < bytes.len() {
        if bytes[i].is_ascii_whitespace() {
            i += 1;
        } else if bytes[i..].starts_with(b"//") {
            i = (bytes[i..].iter().position(|&b| b == b'\n')).map_or(bytes.len(), |n| i + n + 1);
        } else if bytes[i..].starts_with(b"/*") {
            let mut depth = 0;
            while i < bytes.len() {
                if bytes[i..].starts_with(b"/*") {
                    depth += 1;
                    i += 2;
                } else if bytes[i..].starts_with(b"*/") {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else {
            break;
        }
    }
    i.min(bytes.len())
}

fn is_word(c: char) -> bool {
    c.is_alphanumeric() || matches!(c, '_' | '.' | '+' | '-')
}

/// The token starting at `at`: a string, a word or number, or one character.
fn token_at(text: &str, at: usize) -> String {
    const MOST: usize = 40;
    let rest = &text[at..];
    let end = if rest.starts_with('"') {
        string_end(rest, 0)
    } else {
        rest.find(|c: char| !is_word(c)).unwrap_or(rest.len())
    };
    let end = if end == 0 {
        rest.chars().next().map_or(0, char::len_utf8)
    } else {
        end
    };
    rest[..end].chars().take(MOST).collect()
}

/// The offset just past the string starting at `from` (a `"`), escapes skipped.
fn string_end(text: &str, from: usize) -> usize {
    let mut escaped = false;
    for (i, c) in text[from + 1..].char_indices() {
        match c {
            _ if escaped => escaped = false,
            '\\' => escaped = true,
            '"' => return from + 1 + i + 1,
            _ => {}
        }
    }
    text.len()
}

/// The offset just past a raw string `r#"…"#` starting at `from` (the `r`).
fn raw_string_end(text: &str, from: usize) -> usize {
    let hashes = text[from + 1..].chars().take_while(|&c| c == '#').count();
    let body = from + 1 + hashes + 1;
    let close = format!("\"{}", "#".repeat(hashes));
    text.get(body..)
        .and_then(|rest| rest.find(&close))
        .map_or(text.len(), |n| body + n + close.len())
}

/// One open bracket of the text, and where in it the walk is.
#[derive(Clone, Debug)]
struct Group {
    open: u8,
    /// The key whose value is being read: a struct field or a map key.
    key: Option<String>,
    /// Elements of a list or tuple before the current one.
    index: usize,
    /// A struct (some key was seen), not a tuple.
    named: bool,
    /// `Some(…)`, which adds nothing to the path.
    transparent: bool,
}

/// A path as the validators name fields: `.field` in structs, `[i]` in lists, `.i` in tuples.
fn render(groups: &[Group]) -> String {
    let mut path = String::new();
    for g in groups.iter().filter(|g| !g.transparent) {
        let segment = match (g.open, &g.key) {
            (b'{', Some(key)) => format!("[{key}]"),
            (_, Some(key)) => format!(".{key}"),
            (b'[', None) => format!("[{}]", g.index),
            (b'(', None) if !g.named => format!(".{}", g.index),
            _ => continue,
        };
        path.push_str(&segment);
    }
    path.strip_prefix('.').map_or(path.clone(), str::to_owned)
}

/// Walks the tokens of `text`, calling `stop(offset, open groups)` at the start of each until it
/// returns true; returns the groups open there.
fn walk(text: &str, mut stop: impl FnMut(usize, &[Group]) -> bool) -> Vec<Group> {
    let mut groups: Vec<Group> = Vec::new();
    let mut last_word = "";
    let mut i = skip_blank(text, 0);
    while i < text.len() {
        if stop(i, &groups) {
            break;
        }
        let rest = &text[i..];
        let c = rest.chars().next().unwrap_or(' ');
        let mut word = "";
        let next = match c {
            '(' | '[' | '{' => {
                groups.push(Group {
                    open: c as u8,
                    key: None,
                    index: 0,
                    named: false,
                    transparent: c == '(' && last_word == "Some",
                });
                i + 1
            }
            ')' | ']' | '}' => {
                groups.pop();
                i + 1
            }
            ',' => {
                if let Some(g) = groups.last_mut() {
                    g.index += 1;
                    g.key = None;
                }
                i + 1
            }
            '#' => {
                // An attribute, `#![enable(…)]`: not part of any value.
                let close = rest.find(']').map_or(text.len(), |n| i + n + 1);
                close.min(text.len())
            }
            '"' => {
                let end = string_end(text, i);
                key_or_value(text, i, end, &mut groups)
            }
            'r' if rest[1..].starts_with(['"', '#']) => raw_string_end(text, i),
            '\'' => {
                let end = rest[1..]
                    .char_indices()
                    .scan(false, |escaped, (n, ch)| {
                        let close = ch == '\'' && !*escaped;
                        *escaped = ch == '\\' && !*escaped;
                        Some((n, close))
                    })
                    .find(|&(_, close)| close)
                    .map_or(text.len(), |(n, _)| i + 1 + n + 1);
                end.min(text.len())
            }
            c if is_word(c) => {
                let len = rest.find(|c: char| !is_word(c)).unwrap_or(rest.len());
                word = &rest[..len];
                key_or_value(text, i, i + len, &mut groups)
            }
            c => i + c.len_utf8(),
        };
        last_word = word;
        i = skip_blank(text, next);
    }
    groups
}

/// After a string or word at `from..end`: a key when `:` follows (not `::`), and the offset to go
/// on from.
fn key_or_value(text: &str, from: usize, end: usize, groups: &mut [Group]) -> usize {
    let after = skip_blank(text, end);
    let colon = text[after..].starts_with(':') && !text[after..].starts_with("::");
    match groups.last_mut() {
        Some(g) if colon && g.open != b'[' => {
            g.key = Some(text[from..end].to_owned());
            g.named = true;
            after + 1
        }
        _ => end,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Point {
        x: f64,
        #[serde(default)]
        y: f64,
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct File {
        #[serde(default)]
        name: String,
        #[serde(default)]
        seed: u64,
        #[serde(default)]
        points: Vec<Point>,
        #[serde(default)]
        size: (f64, f64),
    }

    fn error(text: &str) -> String {
        RonFile::from_text(Path::new("f.ron"), text)
            .parse::<File>(&implicit_some())
            .unwrap_err()
            .to_string()
    }

    /// settings_parse found it: an unclosed comment with a two-byte character in it made the
    /// blank skipper slice the text inside the character.
    #[test]
    fn an_unclosed_comment_with_a_multibyte_character_is_an_error() {
        let e = error("(grid: /*(cell_mrid: (cEl\u{250}\u{1}\0\0\0\0/c(: d_Jcel");
        assert!(e.starts_with("f.ron:1:"), "{e}");
        let e = error("(name: /* é */ 5)");
        assert!(e.starts_with("f.ron:1:"), "{e}");
    }

    #[test]
    fn a_syntax_error_on_line_3_points_at_its_token() {
        let e = error("(name: \"a\",\n  seed: 5\n  size: (1, 2))");
        assert_eq!(e, "f.ron:3:3: `seed`: Expected comma (at `size`)");
        let e = error("(name: \"a\",\n  seed: 5,\n  (size: 3))");
        assert_eq!(e, "f.ron:3:3: Expected identifier (at `(`)");
    }

    #[test]
    fn a_wrong_type_names_the_field_and_the_value() {
        let e = error("(name: \"a\",\n  seed: 5,\n  points: [(x: 1), (x: \"far\")])");
        assert_eq!(
            e,
            "f.ron:3:24: `points[1].x`: Expected float (at `\"far\"`)"
        );
        let e = error("(size: (1, \"b\"))");
        assert_eq!(e, "f.ron:1:12: `size.1`: Expected float (at `\"b\"`)");
    }

    #[test]
    fn an_unknown_field_is_named_where_it_is_written() {
        let e = error("(name: \"a\",\n  points: [(x: 1, z: 2)])");
        assert!(
            e.starts_with("f.ron:2:19: `points[0].z`: Unexpected field named `z`"),
            "{e}"
        );
        assert!(e.ends_with("(at `z`)"), "{e}");
    }

    #[test]
    fn a_missing_field_is_named_at_the_end_of_its_struct() {
        let e = error("(name: \"a\",\n  points: [(x: 1), (y: 2)])");
        assert!(
            e.starts_with("f.ron:2:25: `points[1].x`: Unexpected missing field named `x`"),
            "{e}"
        );
    }

    #[test]
    fn the_end_of_the_file_and_an_empty_file_are_said_in_words() {
        let e = error("(name: \"a\",\n  seed: 5");
        assert_eq!(
            e,
            "f.ron:2:10: `seed`: Expected comma (at the end of the file)"
        );
        assert_eq!(
            error("// nothing yet\n"),
            "f.ron: empty file: expected a RON value, `( ... )`"
        );
    }

    #[test]
    fn comments_strings_and_some_do_not_confuse_the_walk() {
        let e = error("( // a (comment\n  name: \"x, (y\", /* ] */ seed: -1)");
        assert_eq!(e, "f.ron:2:32: `seed`: Integer is out of bounds (at `-1`)");
        let file = RonFile::from_text(
            Path::new("f.ron"),
            "(a: Some((b: 1)),\n list: [(x: 0), (x: 1)],\n t: (0,\n  7))",
        );
        assert_eq!(file.line_of("a.b"), Some(1));
        assert_eq!(file.line_of("list[1].x"), Some(2));
        assert_eq!(file.line_of("t.1"), Some(4));
        // Not written: the nearest enclosing field's line, or none.
        assert_eq!(file.line_of("list[1].y"), Some(2));
        assert_eq!(file.line_of("seed"), None);
    }
}
