//! The room segmentation benchmark (`thinmap study rooms DIR`): every floor plan of DIR with a
//! `NAME_gt_segmentation.png`, as drawn (`NAME.png`) and furnished (`NAME_furnitures.png`),
//! segmented from the thinning graph and from the grid GVD, scored as Bormann et al. score.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::Serialize;

use crate::geom::RasterFrame;
use crate::io::grey::{read_grey, GreyImage, GreyImageError};
use crate::rooms::{
    score_segmentation, segment_rooms, truth_rooms, RoomGraph, RoomSettings, SegmentationScore,
};
use crate::thinning::BitGrid;
use crate::truth::TruthError;

/// Pixels of this grey or lighter are free (the benchmark's rule).
pub const FREE_GREY: u8 = 250;
/// The benchmark's plans: 0.05 m a pixel.
pub const PLAN_RESOLUTION_M: f64 = 0.05;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RoomsRow {
    pub map: String,
    pub furniture: bool,
    pub graph: RoomGraph,
    pub score: SegmentationScore,
    pub doors: usize,
    /// Wall time of the segmentation alone (the image read and the scoring left out), s.
    pub seconds: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum RoomsStudyError {
    #[error(transparent)]
    Image(#[from] GreyImageError),
    #[error(transparent)]
    Truth(#[from] TruthError),
    #[error("{}: cannot list the folder: {source}", dir.display())]
    List {
        dir: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: no *_gt_segmentation.png here", dir.display())]
    NoMaps { dir: PathBuf },
    #[error(
        "{}: {width} × {height} pixels, but its ground truth {} is {truth_width} × {truth_height}",
        map.display(), truth.display()
    )]
    SizeMismatch {
        map: PathBuf,
        truth: PathBuf,
        width: usize,
        height: usize,
        truth_width: usize,
        truth_height: usize,
    },
    #[error("{}: no free pixel (none of grey {FREE_GREY} or more)", path.display())]
    NoFree { path: PathBuf },
}

/// A plan's free and occupied pixels, its frame at `resolution_m` with the origin at 0, 0.
pub fn plan_cells(
    image: &GreyImage,
    resolution_m: f64,
    path: &Path,
) -> Result<(RasterFrame, BitGrid, BitGrid), RoomsStudyError> {
    let (w, h) = (image.width, image.height);
    let free = BitGrid::from_fn(w, h, |c, r| image.pixels[r * w + c] >= FREE_GREY);
    if free.count_ones() == 0 {
        return Err(RoomsStudyError::NoFree {
            path: path.to_owned(),
        });
    }
    let mut occupied = free.clone();
    occupied.invert();
    let frame = RasterFrame {
        width: w,
        height: h,
        resolution_m,
        origin_m: [0.0, 0.0],
    };
    Ok((frame, free, occupied))
}

/// Every plan of `dir`, both graphs, in name order.
pub fn run_rooms_study(
    dir: &Path,
    settings: &RoomSettings,
) -> Result<Vec<RoomsRow>, RoomsStudyError> {
    let list_error = |source| RoomsStudyError::List {
        dir: dir.to_owned(),
        source,
    };
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map_err(list_error)?
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            name.strip_suffix("_gt_segmentation.png").map(str::to_owned)
        })
        .collect();
    names.sort();
    if names.is_empty() {
        return Err(RoomsStudyError::NoMaps {
            dir: dir.to_owned(),
        });
    }
    let mut rows = Vec::new();
    for name in names {
        let truth_path = dir.join(format!("{name}_gt_segmentation.png"));
        let truth_image = read_grey(&truth_path)?;
        let truth = truth_rooms(&truth_image.pixels, truth_image.width, truth_image.height);
        for furniture in [false, true] {
            let file = match furniture {
                true => format!("{name}_furnitures.png"),
                false => format!("{name}.png"),
            };
            let path = dir.join(file);
            if !path.exists() {
                continue;
            }
            let image = read_grey(&path)?;
            if (image.width, image.height) != (truth_image.width, truth_image.height) {
                return Err(RoomsStudyError::SizeMismatch {
                    map: path,
                    truth: truth_path,
                    width: image.width,
                    height: image.height,
                    truth_width: truth_image.width,
                    truth_height: truth_image.height,
                });
            }
            let (frame, free, occupied) = plan_cells(&image, PLAN_RESOLUTION_M, &path)?;
            for graph in [RoomGraph::Thinning, RoomGraph::GridGvd] {
                let started = Instant::now();
                let rooms = segment_rooms(&free, &occupied, &frame, graph, settings)?;
                let seconds = started.elapsed().as_secs_f64();
                rows.push(RoomsRow {
                    map: name.clone(),
                    furniture,
                    graph,
                    score: score_segmentation(&truth, &rooms.labels),
                    doors: rooms.doors.len(),
                    seconds,
                });
            }
        }
    }
    Ok(rows)
}

/// A table per graph and furniture: each map, then the mean.
pub fn rooms_markdown(rows: &[RoomsRow]) -> String {
    use std::fmt::Write as _;
    let mut text = String::new();
    for graph in [RoomGraph::Thinning, RoomGraph::GridGvd] {
        for furniture in [false, true] {
            let of: Vec<&RoomsRow> = (rows.iter())
                .filter(|r| r.graph == graph && r.furniture == furniture)
                .collect();
            if of.is_empty() {
                continue;
            }
            let _ = writeln!(
                text,
                "**{}, {}**\n\n| map | recall | precision | rooms: truth, found | doors | s |\n|---|---|---|---|---|---|",
                graph.name(),
                if furniture { "with furniture" } else { "without furniture" }
            );
            for r in &of {
                let _ = writeln!(
                    text,
                    "| {} | {:.1} % | {:.1} % | {}, {} | {} | {:.3} |",
                    r.map,
                    100.0 * r.score.recall,
                    100.0 * r.score.precision,
                    r.score.truth_rooms,
                    r.score.found_rooms,
                    r.doors,
                    r.seconds
                );
            }
            let n = of.len() as f64;
            let mean = |f: &dyn Fn(&RoomsRow) -> f64| of.iter().map(|r| f(r)).sum::<f64>() / n;
            let _ = writeln!(
                text,
                "| **mean** | **{:.1} %** | **{:.1} %** | | | {:.3} |\n",
                100.0 * mean(&|r| r.score.recall),
                100.0 * mean(&|r| r.score.precision),
                mean(&|r| r.seconds)
            );
        }
    }
    text
}
