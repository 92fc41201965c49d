//! Output folders that never clobber what a user had.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use thinmap::io::write_atomically;

/// The file that marks a folder as thinmap's output, so a later run may replace what is in it.
const MARKER: &str = ".thinmap-out";

/// `out/<the input file's name without its extension>` (`out/<fallback>` for a path without a
/// name): where a command writes when `--out` is not given.
pub fn default_out(input: &Path, fallback: &str) -> PathBuf {
    let stem = input
        .file_stem()
        .map_or_else(|| fallback.into(), |s| s.to_string_lossy().into_owned());
    PathBuf::from("out").join(stem)
}

/// An output folder: new, empty, or one thinmap wrote before. Anything else is refused, so no
/// file a user had is overwritten; files are written to a temporary name and renamed into place.
pub struct OutDir {
    path: PathBuf,
}

impl OutDir {
    pub fn prepare(path: &Path) -> anyhow::Result<OutDir> {
        if path.exists() {
            if !path.is_dir() {
                bail!(
                    "{}: --out names an existing file, expected a folder (the file is left untouched)",
                    path.display()
                );
            }
            let mut entries = std::fs::read_dir(path)
                .with_context(|| format!("{}: cannot read the output folder", path.display()))?;
            if entries.next().is_some() && !path.join(MARKER).exists() {
                bail!(
                    "{}: --out names a folder that is not empty and was not written by thinmap; \
                     choose a new or empty folder (nothing in it was touched)",
                    path.display()
                );
            }
        }
        std::fs::create_dir_all(path)
            .with_context(|| format!("{}: cannot create the output folder", path.display()))?;
        let dir = OutDir {
            path: path.to_owned(),
        };
        dir.write(
            MARKER,
            b"written by thinmap; a later run may replace the files here\n",
        )?;
        Ok(dir)
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn write(&self, name: &str, bytes: &[u8]) -> anyhow::Result<PathBuf> {
        let file = self.path.join(name);
        write_atomically(&file, bytes)
            .with_context(|| format!("{}: cannot write", file.display()))?;
        Ok(file)
    }
}
