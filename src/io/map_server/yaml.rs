//! The flat YAML subset map_server files use: `key: value` lines, `[a, b, c]` lists, `#`
//! comments, single- or double-quoted strings. Nothing nested. Then typed access to the keys,
//! each error naming the file, the line and the key.

use std::collections::BTreeMap;
use std::path::Path;

use super::{MapMode, MapServerError};

/// A value and the line (1-based) it came from.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Entry {
    pub line: usize,
    pub value: Value,
}

#[derive(Clone, Debug, PartialEq)]
pub(super) enum Value {
    Scalar(String),
    List(Vec<String>),
}

impl Value {
    /// The value as written, for error messages.
    pub fn shown(&self) -> String {
        match self {
            Value::Scalar(s) => s.clone(),
            Value::List(items) => format!("[{}]", items.join(", ")),
        }
    }
}

/// Parses `text`; `path` only names the file in errors.
pub(super) fn parse_flat_yaml(
    text: &str,
    path: &Path,
) -> Result<BTreeMap<String, Entry>, MapServerError> {
    let mut entries = BTreeMap::new();
    let text = text.strip_prefix('\u{feff}').unwrap_or(text); // a byte-order mark from Windows editors
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let syntax = |expected: &'static str| MapServerError::Syntax {
            path: path.to_owned(),
            line,
            expected,
        };
        let content = strip_comment(raw).trim();
        if content.is_empty() || content == "---" {
            continue;
        }
        let (key, value) = content
            .split_once(':')
            .ok_or_else(|| syntax("a `key: value` line"))?;
        let key = key.trim();
        if key.is_empty() || !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(syntax("a key of letters, digits and `_` before `:`"));
        }
        let value = value.trim();
        let value = if let Some(inner) = value.strip_prefix('[') {
            let inner = inner
                .strip_suffix(']')
                .ok_or_else(|| syntax("a list closed by `]` on the same line"))?;
            let items = if inner.trim().is_empty() {
                Vec::new()
            } else {
                inner
                    .split(',')
                    .map(|item| unquote(item.trim()).ok_or_else(|| syntax("a closing quote")))
                    .collect::<Result<_, _>>()?
            };
            Value::List(items)
        } else {
            Value::Scalar(unquote(value).ok_or_else(|| syntax("a closing quote"))?)
        };
        if entries.contains_key(key) {
            return Err(MapServerError::DuplicateKey {
                path: path.to_owned(),
                line,
                key: key.to_owned(),
            });
        }
        entries.insert(key.to_owned(), Entry { line, value });
    }
    Ok(entries)
}

/// The line without a `#` comment: one at the start or after whitespace, outside quotes.
fn strip_comment(line: &str) -> &str {
    let mut quote = None;
    let mut previous = ' ';
    for (i, c) in line.char_indices() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if c == '"' || c == '\'' => quote = Some(c),
            None if c == '#' && previous.is_whitespace() => return &line[..i],
            None => {}
        }
        previous = c;
    }
    line
}

/// A scalar without its quotes; `None` for an unclosed quote.
fn unquote(text: &str) -> Option<String> {
    for q in ['"', '\''] {
        if let Some(rest) = text.strip_prefix(q) {
            return rest.strip_suffix(q).map(str::to_owned);
        }
    }
    Some(text.to_owned())
}

/// The parsed YAML with typed, located access.
pub(super) struct Keys<'a> {
    path: &'a Path,
    entries: BTreeMap<String, Entry>,
}

impl<'a> Keys<'a> {
    pub fn new(path: &'a Path, entries: BTreeMap<String, Entry>) -> Self {
        Self { path, entries }
    }

    fn get(&self, key: &'static str) -> Option<&Entry> {
        self.entries.get(key)
    }

    fn missing(&self, key: &'static str) -> MapServerError {
        MapServerError::MissingKey {
            path: self.path.to_owned(),
            key,
        }
    }

    pub fn bad(&self, key: &'static str, expected: &'static str) -> MapServerError {
        let entry = self.get(key);
        MapServerError::BadValue {
            path: self.path.to_owned(),
            line: entry.map_or(0, |e| e.line),
            key,
            found: entry.map_or_else(String::new, |e| e.value.shown()),
            expected,
        }
    }

    fn scalar(
        &self,
        key: &'static str,
        expected: &'static str,
    ) -> Result<Option<&str>, MapServerError> {
        match self.get(key).map(|e| &e.value) {
            None => Ok(None),
            Some(Value::Scalar(s)) => Ok(Some(s)),
            Some(Value::List(_)) => Err(self.bad(key, expected)),
        }
    }

    pub fn string(&self, key: &'static str) -> Result<&str, MapServerError> {
        match self.scalar(key, "a file name")? {
            Some(s) if !s.is_empty() => Ok(s),
            Some(_) => Err(self.bad(key, "a file name")),
            None => Err(self.missing(key)),
        }
    }

    pub fn number(
        &self,
        key: &'static str,
        default: Option<f64>,
        expected: &'static str,
    ) -> Result<f64, MapServerError> {
        match self.scalar(key, expected)? {
            None => default.ok_or_else(|| self.missing(key)),
            Some(s) => s
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| self.bad(key, expected)),
        }
    }

    pub fn origin(&self) -> Result<[f64; 3], MapServerError> {
        let expected = "a list of three numbers [x, y, yaw] (m, m, rad)";
        match self.get("origin").map(|e| &e.value) {
            None => Err(self.missing("origin")),
            Some(Value::List(items)) if items.len() == 3 => {
                let mut origin = [0.0; 3];
                for (slot, item) in origin.iter_mut().zip(items) {
                    *slot = item
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| self.bad("origin", expected))?;
                }
                Ok(origin)
            }
            Some(_) => Err(self.bad("origin", expected)),
        }
    }

    pub fn negate(&self) -> Result<bool, MapServerError> {
        match self.scalar("negate", "0 or 1")? {
            None | Some("0") | Some("false") => Ok(false),
            Some("1") | Some("true") => Ok(true),
            Some(_) => Err(self.bad("negate", "0 or 1")),
        }
    }

    pub fn mode(&self) -> Result<MapMode, MapServerError> {
        let expected = "trinary, scale or raw";
        match self.scalar("mode", expected)? {
            None | Some("trinary") => Ok(MapMode::Trinary),
            Some("scale") => Ok(MapMode::Scale),
            Some("raw") => Ok(MapMode::Raw),
            Some(_) => Err(self.bad("mode", expected)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<BTreeMap<String, Entry>, MapServerError> {
        parse_flat_yaml(text, Path::new("m.yaml"))
    }

    #[test]
    fn reads_scalars_lists_quotes_and_comments() {
        let map = parse(
            "\u{feff}# a map\r\nimage: \"my map.pgm\"  # the image\n\norigin: [-1.5, 2, 0.0]\nnegate: 0\nname: 'a#b'\n",
        )
        .unwrap();
        assert_eq!(map["image"].value, Value::Scalar("my map.pgm".into()));
        assert_eq!(map["image"].line, 2);
        assert_eq!(
            map["origin"].value,
            Value::List(vec!["-1.5".into(), "2".into(), "0.0".into()])
        );
        assert_eq!(map["name"].value, Value::Scalar("a#b".into()));
    }

    #[test]
    fn errors_name_the_line() {
        let msg = |t: &str| parse(t).unwrap_err().to_string();
        assert!(msg("image: a.pgm\nresolution 0.05\n").contains("m.yaml:2"));
        assert!(msg("origin: [1, 2\n").contains("closed by `]`"));
        assert!(msg("image: \"a.pgm\n").contains("closing quote"));
        assert!(msg("a: 1\na: 2\n").contains("m.yaml:2: key `a` appears twice"));
    }
}
