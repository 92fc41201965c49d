//! Raster maps as worlds: occupied cells merged into rectangles.

use std::path::PathBuf;

use super::{Solid, SolidKind, World, WorldError};
use crate::geom::RasterFrame;

impl World {
    /// A world whose solids are the occupied cells of a raster (image order, row 0 at the top),
    /// merged greedily into maximal rectangles: each unclaimed occupied cell, in row-major order,
    /// grows right as far as it can, then down while the whole span stays occupied and unclaimed.
    /// A 1000 × 1000 map of walls becomes a few thousand colliders, not a million.
    pub fn from_occupancy(frame: &RasterFrame, occupied: &[bool]) -> Result<World, WorldError> {
        let rects = merge_rectangles(frame.width, frame.height, occupied)?;
        let res = frame.resolution_m;
        let solids = rects
            .iter()
            .map(|r| {
                let x0 = frame.origin_m[0] + r.col as f64 * res;
                let y1 = frame.origin_m[1] + (frame.height - r.row) as f64 * res;
                let (w, h) = (r.cols as f64 * res, r.rows as f64 * res);
                let ring = vec![[x0, y1 - h], [x0 + w, y1 - h], [x0 + w, y1], [x0, y1]];
                Solid::polygon(String::new(), SolidKind::Cells, ring)
            })
            .collect();
        Ok(World::new(
            PathBuf::from("occupancy raster"),
            solids,
            Vec::new(),
        ))
    }
}

/// A block of cells: top-left cell (`col`, `row`) and its extent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellRect {
    pub col: usize,
    pub row: usize,
    pub cols: usize,
    pub rows: usize,
}

/// Greedy maximal rectangles covering exactly the occupied cells, without overlap.
pub fn merge_rectangles(
    width: usize,
    height: usize,
    occupied: &[bool],
) -> Result<Vec<CellRect>, WorldError> {
    let expected = width.saturating_mul(height);
    if occupied.len() != expected {
        return Err(WorldError::OccupancySize {
            width,
            height,
            expected,
            found: occupied.len(),
        });
    }
    let mut claimed = vec![false; occupied.len()];
    let free_at = |claimed: &[bool], i: usize| occupied[i] && !claimed[i];
    let mut rects = Vec::new();
    for row in 0..height {
        for col in 0..width {
            if !free_at(&claimed, row * width + col) {
                continue;
            }
            let mut cols = 1;
            while col + cols < width && free_at(&claimed, row * width + col + cols) {
                cols += 1;
            }
            let mut rows = 1;
            while row + rows < height
                && (col..col + cols).all(|c| free_at(&claimed, (row + rows) * width + c))
            {
                rows += 1;
            }
            for r in row..row + rows {
                claimed[r * width + col..r * width + col + cols].fill(true);
            }
            rects.push(CellRect {
                col,
                row,
                cols,
                rows,
            });
        }
    }
    Ok(rects)
}
