//! The arrows of ARCHITECTURE.md, kept by reading the `crate::` and `super::` paths of src/: a
//! module imports only modules of lower layers, and the files of a module import each other
//! without a ring.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The library's layers, lowest first. A module may import modules of lower layers only, never
/// a peer of its own layer nor anything above it.
const LAYERS: &[&[&str]] = &[
    &["bits", "fast_hash", "geom", "out_of_range", "ron_file"],
    &["frame", "thinning", "world"],
    &["grid", "sim", "topology"],
    &["features", "mapping"],
    &["hybrid"],
    &["truth"],
    &["io", "render"],
    &["localization", "navigation", "record", "rooms"],
    &["replay", "scenario"],
    &["gen", "study"],
    &["sweep"],
];

/// The mapping stack consumes frames and never knows whether they came from the simulator or a
/// log, nor what the truth is: these modules import neither the world nor the simulator
/// (scoring against a world is `truth`'s).
const TRUTH_BLIND: &[&str] = &[
    "grid", "thinning", "topology", "features", "mapping", "hybrid",
];
const TRUTH: &[&str] = &["world", "sim"];

/// A module path inside the crate (`["mapping", "view"]`), and the file that holds it.
type Modules = BTreeMap<Vec<String>, PathBuf>;

fn modules(src: &Path) -> Modules {
    let mut out = Modules::new();
    let mut stack = vec![src.to_owned()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("src/ is readable") {
            let path = entry.expect("a directory entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let relative = path.strip_prefix(src).expect("under src/");
                let mut parts: Vec<String> = (relative.with_extension("").iter())
                    .map(|p| p.to_string_lossy().into_owned())
                    .collect();
                if parts.last().is_some_and(|p| p == "mod") {
                    parts.pop();
                }
                out.insert(parts, path);
            }
        }
    }
    out
}

/// The code of a file without its comments (doc links name modules without importing them)
/// and without the unit tests at its end (their `super` is the file itself).
fn code(path: &Path) -> String {
    let text = std::fs::read_to_string(path).expect("a source file");
    let lines: Vec<&str> = text.lines().collect();
    let end = (0..lines.len())
        .find(|&k| {
            lines[k].trim() == "#[cfg(test)]"
                && lines
                    .get(k + 1)
                    .is_some_and(|l| l.trim_start().starts_with("mod "))
        })
        .unwrap_or(lines.len());
    (lines[..end].iter())
        .filter(|l| !l.trim_start().starts_with("//"))
        .copied()
        .collect::<Vec<_>>()
        .join("\n")
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Every path a file names from `crate::` or `super::` on, as segments from the crate root.
/// Braced groups (`super::{a, b::C}`) give one path a member.
fn paths(module: &[String], code: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let bytes: Vec<char> = code.chars().collect();
    let mut i = 0;
    while i < bytes.len() {
        let starts_word = i == 0 || !is_ident(bytes[i - 1]);
        let rest: String = bytes[i..bytes.len().min(i + 6)].iter().collect();
        if !(starts_word && (rest.starts_with("crate:") || rest.starts_with("super:"))) {
            i += 1;
            continue;
        }
        // Read `a::b::c` or `a::b::{c, d::e}` (one level of braces is all src/ uses).
        let mut j = i;
        let mut segments: Vec<String> = Vec::new();
        let mut group: Vec<Vec<String>> = Vec::new();
        loop {
            let start = j;
            while j < bytes.len() && is_ident(bytes[j]) {
                j += 1;
            }
            if start == j {
                break;
            }
            segments.push(bytes[start..j].iter().collect());
            if bytes.get(j) == Some(&':') && bytes.get(j + 1) == Some(&':') {
                j += 2;
                if bytes.get(j) == Some(&'{') {
                    let close = (j..bytes.len()).find(|&k| bytes[k] == '}').unwrap_or(j);
                    let inner: String = bytes[j + 1..close].iter().collect();
                    for member in inner.split(',') {
                        let member: Vec<String> = (member.trim().split("::"))
                            .map(|s| s.trim().to_owned())
                            .filter(|s| !s.is_empty() && s.chars().all(is_ident))
                            .collect();
                        if !member.is_empty() {
                            group.push(member);
                        }
                    }
                    j = close + 1;
                    break;
                }
            } else {
                break;
            }
        }
        i = j.max(i + 1);
        // Resolve the head against the file's module.
        let mut base: Vec<String> = Vec::new();
        let mut tail = segments.as_slice();
        if tail.first().is_some_and(|s| s == "crate") {
            tail = &tail[1..];
        } else {
            let supers = tail.iter().take_while(|s| *s == "super").count();
            // `super` of `a/b.rs` is `a`; of `a/b/mod.rs` (module `a::b`) it is `a` too.
            base = module[..module.len().saturating_sub(supers)].to_vec();
            tail = &tail[supers..];
        }
        let mut head = base;
        head.extend(tail.iter().cloned());
        if group.is_empty() {
            out.push(head);
        } else {
            for member in group {
                let mut path = head.clone();
                path.extend(member);
                out.push(path);
            }
        }
    }
    out
}

/// The module a path lands in: its longest prefix that is a module, followed through a module
/// root's `pub use child::{..name..}` to the child that holds `name`.
fn target(modules: &Modules, path: &[String]) -> Option<Vec<String>> {
    let found = (1..=path.len())
        .rev()
        .find(|&k| modules.contains_key(&path[..k]))?;
    let module = path[..found].to_vec();
    let Some(name) = path.get(found) else {
        return Some(module);
    };
    let root = code(&modules[&module]);
    for line in root.split(';') {
        let line = line.trim();
        let Some(rest) = line
            .strip_prefix("pub use ")
            .or_else(|| line.strip_prefix("pub(crate) use "))
        else {
            continue;
        };
        let Some((child, names)) = rest.split_once("::") else {
            continue;
        };
        let mut child_path = module.clone();
        child_path.push(child.trim().to_owned());
        let names: BTreeSet<&str> = names
            .split(|c: char| !is_ident(c))
            .filter(|s| !s.is_empty())
            .collect();
        if names.contains(name.as_str()) && modules.contains_key(&child_path) {
            return Some(child_path);
        }
    }
    Some(module)
}

/// Every import from one module file to another: (from, to).
fn imports() -> BTreeSet<(Vec<String>, Vec<String>)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let modules = modules(&src);
    let mut out = BTreeSet::new();
    for (module, file) in &modules {
        // The binary's files (main.rs, cli/) import the library as `thinmap::`.
        if module.is_empty() || module[0] == "lib" || module[0] == "main" || module[0] == "cli" {
            continue;
        }
        for path in paths(module, &code(file)) {
            if let Some(to) = target(&modules, &path) {
                if &to != module {
                    out.insert((module.clone(), to));
                }
            }
        }
    }
    out
}

fn layer_of(top: &str) -> Option<usize> {
    LAYERS.iter().position(|layer| layer.contains(&top))
}

#[test]
fn every_module_is_in_a_layer() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let unplaced: BTreeSet<String> = (modules(&src).keys())
        .filter_map(|m| m.first().cloned())
        .filter(|top| !["lib", "main", "cli"].contains(&top.as_str()))
        .filter(|top| layer_of(top).is_none())
        .collect();
    assert!(
        unplaced.is_empty(),
        "modules with no layer in LAYERS (tests/architecture.rs): {unplaced:?}"
    );
}

#[test]
fn modules_import_only_lower_layers() {
    let against: Vec<String> = imports()
        .into_iter()
        .filter_map(|(from, to)| {
            let (a, b) = (layer_of(&from[0])?, layer_of(&to[0])?);
            (from[0] != to[0] && a <= b)
                .then(|| format!("{} -> {}", from.join("::"), to.join("::")))
        })
        .collect();
    assert!(
        against.is_empty(),
        "imports against the layers:\n{}",
        against.join("\n")
    );
}

#[test]
fn the_mapping_stack_never_sees_the_truth() {
    let seeing: Vec<String> = imports()
        .into_iter()
        .filter(|(from, to)| {
            TRUTH_BLIND.contains(&from[0].as_str()) && TRUTH.contains(&to[0].as_str())
        })
        .map(|(from, to)| format!("{} -> {}", from.join("::"), to.join("::")))
        .collect();
    assert!(
        seeing.is_empty(),
        "the mapping stack imports the truth:\n{}",
        seeing.join("\n")
    );
}

#[test]
fn the_files_of_a_module_import_each_other_without_a_ring() {
    // Edges between sibling files of one module (a module root's table of contents aside).
    let mut siblings: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for (from, to) in imports() {
        if from.len() >= 2 && to.len() == from.len() && from[..from.len() - 1] == to[..to.len() - 1]
        {
            siblings.entry(from).or_default().insert(to);
        }
    }
    // A ring is a walk that comes back: depth-first search with the path on a stack.
    fn ring_from(
        at: &Vec<String>,
        edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        path: &mut Vec<Vec<String>>,
        done: &mut BTreeSet<Vec<String>>,
    ) -> Option<Vec<Vec<String>>> {
        if let Some(k) = path.iter().position(|p| p == at) {
            let mut ring = path[k..].to_vec();
            ring.push(at.clone());
            return Some(ring);
        }
        if !done.insert(at.clone()) {
            return None;
        }
        path.push(at.clone());
        for next in edges.get(at).into_iter().flatten() {
            if let Some(ring) = ring_from(next, edges, path, done) {
                return Some(ring);
            }
        }
        path.pop();
        None
    }
    let mut done = BTreeSet::new();
    for start in siblings.keys() {
        if let Some(ring) = ring_from(start, &siblings, &mut Vec::new(), &mut done) {
            let names: Vec<String> = ring.iter().map(|m| m.join("::")).collect();
            panic!("an import ring: {}", names.join(" -> "));
        }
    }
}

#[test]
fn the_reader_sees_the_imports_it_checks() {
    // The check is only as good as its reading: known imports of today's tree must be found.
    let found = imports();
    let has = |from: &[&str], to: &[&str]| {
        let own = |p: &[&str]| p.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
        found.contains(&(own(from), own(to)))
    };
    assert!(
        has(&["mapping", "export"], &["mapping", "view"]),
        "a plain `use super::x::Y`"
    );
    assert!(
        has(&["mapping", "view"], &["geom", "cells"]),
        "a grouped `use crate::geom::{{..}}` through a re-export"
    );
    assert!(
        has(&["topology", "extract"], &["topology", "assemble"]),
        "a grouped `use super::x::{{..}}`"
    );
    let into = |from: &str, to: &str| (found.iter()).any(|(f, t)| f == &[from] && t[0] == to);
    assert!(into("record", "render"), "a module root's import");
}
