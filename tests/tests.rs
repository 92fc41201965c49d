//! One integration test binary, a module per capability (as ripgrep does): one link, one run.

mod architecture;
mod bad_input;
mod carmen;
mod features;
mod gen;
mod grid;
mod localization;
mod loops;
mod mapping;
mod navigation;
mod relations;
mod render;
mod replay;
mod rooms;
mod run;
mod sim;
mod study;
mod suite;
mod sweep;
mod thinning;
mod topology;
mod truth;

use std::path::{Path, PathBuf};

/// A file or folder of the shared data and goldens kept beside the repository, `../shared`
/// (`THINMAP_SHARED_DIR` names another `shared` folder: a git worktree may not sit beside it).
/// Missing, it fails the test at once with its path, rather than deep inside a parser.
pub fn shared_path(relative: &str) -> PathBuf {
    let (root, shown) = match std::env::var_os("THINMAP_SHARED_DIR") {
        Some(dir) => (PathBuf::from(&dir), PathBuf::from(dir).join(relative)),
        None => (
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared"),
            Path::new("../shared").join(relative),
        ),
    };
    let path = root.join(relative);
    if !path.exists() {
        panic!(
            "missing {}: tests need the shared data beside the repo",
            shown.display()
        );
    }
    path
}

#[test]
#[should_panic(expected = "no-such-log.gz: tests need the shared data beside the repo")]
fn a_missing_shared_file_fails_at_once_naming_it() {
    shared_path("data/no-such-log.gz");
}
