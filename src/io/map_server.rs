//! ROS map_server maps: a flat YAML file naming an image (PGM or PNG), its resolution, origin and
//! the thresholds that turn shades into free, occupied and unknown cells.

mod image;
mod yaml;

use std::path::{Path, PathBuf};

use crate::geom::{CellState, RasterFrame};
use crate::io::pgm::{encode_pgm, PgmError};
use crate::io::write_atomically;
use crate::thinning::BitGrid;
use yaml::{parse_flat_yaml, Keys};

/// How shades become cell states (map_server's `mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum MapMode {
    /// Occupied above `occupied_thresh`, free below `free_thresh`, unknown between.
    Trinary,
    /// As trinary, and any pixel that is not fully opaque is unknown (the in-between shades,
    /// which map_server keeps as probabilities, are unknown here: cells have three states).
    Scale,
    /// The pixel value is the occupancy in percent (0-100; above 100 unknown), thresholded as
    /// above; `negate` does not apply, as in map_server.
    Raw,
}

/// A map_server map: cells row-major in image order (row 0 is the top row, the largest y).
#[derive(Clone, Debug, PartialEq)]
pub struct MapServerMap {
    pub frame: RasterFrame,
    pub cells: Vec<CellState>,
    /// The `yaw` of the YAML `origin` (rad): map_server records it, and nothing rotates by it.
    pub origin_yaw_rad: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum MapServerError {
    #[error("{}: cannot read: {source}", path.display())]
    ReadYaml {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}:{line}: expected {expected}", path.display())]
    Syntax {
        path: PathBuf,
        line: usize,
        expected: &'static str,
    },
    #[error("{}:{line}: key `{key}` appears twice", path.display())]
    DuplicateKey {
        path: PathBuf,
        line: usize,
        key: String,
    },
    #[error("{}: missing key `{key}`, which a map_server map needs", path.display())]
    MissingKey { path: PathBuf, key: &'static str },
    #[error("{}:{line}: key `{key}` is {found:?}, expected {expected}", path.display())]
    BadValue {
        path: PathBuf,
        line: usize,
        key: &'static str,
        found: String,
        expected: &'static str,
    },
    #[error("{}: free_thresh {free_thresh} is above occupied_thresh {occupied_thresh}", path.display())]
    Thresholds {
        path: PathBuf,
        free_thresh: f64,
        occupied_thresh: f64,
    },
    #[error("{}: cannot read its image {}: {source}", yaml.display(), image.display())]
    ReadImage {
        yaml: PathBuf,
        image: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: its image: {source}", yaml.display())]
    Pgm { yaml: PathBuf, source: PgmError },
    #[error("{}: its PNG image {}: {source}", yaml.display(), image.display())]
    Png {
        yaml: PathBuf,
        image: PathBuf,
        source: png::DecodingError,
    },
    #[error("{}: its image {} of {width} × {height} cells exceeds the limit of {limit} cells", yaml.display(), image.display())]
    TooLarge {
        yaml: PathBuf,
        image: PathBuf,
        width: usize,
        height: usize,
        limit: usize,
    },
    #[error("{}: its image {} is truncated: {expected} pixels declared, {found} decoded", yaml.display(), image.display())]
    Truncated {
        yaml: PathBuf,
        image: PathBuf,
        expected: usize,
        found: usize,
    },
    #[error("{}: a map of {width} × {height} cells needs {expected} cell states, it has {found}", path.display())]
    CellCount {
        path: PathBuf,
        width: usize,
        height: usize,
        expected: usize,
        found: usize,
    },
    #[error("{}: the YAML path has no file name to name its image after", path.display())]
    NoFileName { path: PathBuf },
    #[error("{}: cannot write: {source}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
}

/// Whether `path` names a map_server YAML (`.yaml` or `.yml`) rather than an image.
pub fn is_map_server_yaml(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml"))
}

/// Reads a map_server YAML and its image (a path relative to the YAML's folder, as map_server
/// resolves it). Keys other than map_server's are ignored. `occupied_thresh` (default 0.65),
/// `free_thresh` (default 0.196), `negate` (default 0) and `mode` (default trinary) are optional.
pub fn load_map_server(yaml_path: &Path) -> Result<MapServerMap, MapServerError> {
    let text = std::fs::read_to_string(yaml_path).map_err(|source| MapServerError::ReadYaml {
        path: yaml_path.to_owned(),
        source,
    })?;
    let keys = Keys::new(yaml_path, parse_flat_yaml(&text, yaml_path)?);
    let image_name = keys.string("image")?;
    let resolution_m = keys.number("resolution", None, "a positive number of metres")?;
    if !(resolution_m > 0.0 && resolution_m.is_finite()) {
        return Err(keys.bad("resolution", "a positive number of metres"));
    }
    let origin = keys.origin()?;
    let unit = "a number from 0 to 1";
    let occupied_thresh = keys.number("occupied_thresh", Some(0.65), unit)?;
    let free_thresh = keys.number("free_thresh", Some(0.196), unit)?;
    for (key, value) in [
        ("occupied_thresh", occupied_thresh),
        ("free_thresh", free_thresh),
    ] {
        if !(0.0..=1.0).contains(&value) {
            return Err(keys.bad(key, unit));
        }
    }
    if free_thresh > occupied_thresh {
        return Err(MapServerError::Thresholds {
            path: yaml_path.to_owned(),
            free_thresh,
            occupied_thresh,
        });
    }
    let negate = keys.negate()?;
    let mode = keys.mode()?;
    let folder = yaml_path.parent().unwrap_or(Path::new(""));
    let shades = image::read_shades(yaml_path, &folder.join(image_name))?;
    let classify = |[shade, alpha]: [u8; 2]| {
        let occupancy = match mode {
            MapMode::Raw if shade > 100 => return CellState::Unknown,
            MapMode::Raw => f64::from(shade) / 100.0,
            MapMode::Scale if alpha != 255 => return CellState::Unknown,
            _ if negate => f64::from(shade) / 255.0,
            _ => f64::from(255 - shade) / 255.0,
        };
        if occupancy > occupied_thresh {
            CellState::Occupied
        } else if occupancy < free_thresh {
            CellState::Free
        } else {
            CellState::Unknown
        }
    };
    Ok(MapServerMap {
        frame: RasterFrame {
            width: shades.width,
            height: shades.height,
            resolution_m,
            origin_m: [origin[0], origin[1]],
        },
        cells: shades.pixels.into_iter().map(classify).collect(),
        origin_yaw_rad: origin[2],
    })
}

/// Writes `map` as map_server does in trinary mode: `<yaml stem>.pgm` beside the YAML (see
/// [`map_server_files`]). Both files are written atomically.
pub fn save_map_server(yaml_path: &Path, map: &MapServerMap) -> Result<(), MapServerError> {
    let stem = yaml_path
        .file_stem()
        .ok_or_else(|| MapServerError::NoFileName {
            path: yaml_path.to_owned(),
        })?;
    let image_name = format!("{}.pgm", stem.to_string_lossy());
    let (yaml, pgm) = map_server_files(map, &image_name).map_err(|e| e.at(yaml_path))?;
    let write = |path: PathBuf, bytes: &[u8]| {
        write_atomically(&path, bytes).map_err(|source| MapServerError::Write { path, source })
    };
    let folder = yaml_path.parent().unwrap_or(Path::new(""));
    write(folder.join(&image_name), &pgm)?;
    write(yaml_path.to_owned(), yaml.as_bytes())
}

/// A map of `width` × `height` cells given a different number of cell states.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("a map of {width} × {height} cells given {found} cell states")]
pub struct CellCountMismatch {
    pub width: usize,
    pub height: usize,
    pub found: usize,
}

impl CellCountMismatch {
    fn at(self, path: &Path) -> MapServerError {
        MapServerError::CellCount {
            path: path.to_owned(),
            width: self.width,
            height: self.height,
            expected: self.width * self.height,
            found: self.found,
        }
    }
}

/// `map` in map_server's trinary form: the YAML text naming `image_name`, and that image as
/// PGM bytes (254 free, 205 unknown, 0 occupied; thresholds 0.65 and 0.196, which read those
/// shades back as they were written).
pub fn map_server_files(
    map: &MapServerMap,
    image_name: &str,
) -> Result<(String, Vec<u8>), CellCountMismatch> {
    let (width, height) = (map.frame.width, map.frame.height);
    if map.cells.len() != width * height {
        return Err(CellCountMismatch {
            width,
            height,
            found: map.cells.len(),
        });
    }
    let pixels: Vec<u8> = map
        .cells
        .iter()
        .map(|state| match state {
            CellState::Free => 254,
            CellState::Unknown => 205,
            CellState::Occupied => 0,
        })
        .collect();
    let [x, y] = map.frame.origin_m;
    let yaml = format!(
        "image: {image_name}\nmode: trinary\nresolution: {}\norigin: [{x}, {y}, {}]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
        map.frame.resolution_m, map.origin_yaw_rad
    );
    Ok((yaml, encode_pgm(width, height, &pixels)))
}

impl MapServerMap {
    /// The cells in state `state` as a bit grid (e.g. free space for thinning, occupied cells as
    /// obstacles for clearance).
    pub fn grid_of(&self, state: CellState) -> BitGrid {
        let width = self.frame.width;
        BitGrid::from_fn(width, self.frame.height, |c, r| {
            self.cells.get(r * width + c) == Some(&state)
        })
    }
}
