//! The four graphs a run measures side by side (thinning, pruned, gvg, grid_gvd) and their claim
//! counts, all from the run's final state.

use serde::Serialize;

use super::GraphKind;
use crate::geom::RasterFrame;
use crate::grid::{CellIndex, LocalRaster, OccupancyGrid};
use crate::thinning::BitGrid;
use crate::topology::Graph;
use crate::truth::{
    grid_gvd, prune_indent_branches, ClaimCounts, ClaimSettings, GvgSettings, TruthError,
};
use crate::world::World;

/// The graphs of one run.
pub struct RunGraphs {
    /// The incremental global thinning graph: the paper's method, raw.
    pub thinning: Graph,
    /// `thinning` after the indent-pruning stage.
    pub pruned: Graph,
    /// The exact GVG of the world's static walls, on the batch raster; `None` when the walls do
    /// not make a Voronoi input (`gvg_error` says why).
    pub gvg: Option<Graph>,
    pub gvg_error: Option<String>,
    /// The brushfire GVD of the final grid's free space.
    pub grid_gvd: Graph,
    /// Unknown cells on the thinning graph's frame, for frontier end points.
    unknown_on_thinning: Option<BitGrid>,
    unknown_on_batch: BitGrid,
}

/// `claims` in report.json: the claim counts of each graph (`gvg` null without a GVG).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Claims {
    pub thinning: ClaimCounts,
    pub pruned: ClaimCounts,
    pub gvg: Option<ClaimCounts>,
    pub grid_gvd: ClaimCounts,
}

impl RunGraphs {
    /// Builds the baselines around `thinning`. `full_grid` holds every cell of the run (no
    /// eviction) and `batch` is its raster, the frame the baselines are drawn on.
    pub fn new(
        thinning: Graph,
        full_grid: &OccupancyGrid,
        batch: &LocalRaster,
        world: &World,
        claims: &ClaimSettings,
        gvg: &GvgSettings,
    ) -> Result<Self, TruthError> {
        let unknown_on_thinning = unknown_on(full_grid, &thinning.frame);
        let pruned = prune_indent_branches(&thinning, claims, unknown_on_thinning.as_ref())?;
        let (gvg, gvg_error) = match world.gvg(&batch.frame, gvg) {
            Ok(graph) => (Some(graph), None),
            Err(e) => (None, Some(e.to_string())),
        };
        // The GVD sees what thinning sees: every cell that is not free is an obstacle.
        let mut obstacles = batch.free.clone();
        obstacles.invert();
        let grid_gvd = grid_gvd(&obstacles, &batch.frame)?.graph;
        Ok(Self {
            thinning,
            pruned,
            gvg,
            gvg_error,
            grid_gvd,
            unknown_on_thinning,
            unknown_on_batch: batch.unknown.clone(),
        })
    }

    pub fn get(&self, kind: GraphKind) -> Option<&Graph> {
        match kind {
            GraphKind::Thinning => Some(&self.thinning),
            GraphKind::Pruned => Some(&self.pruned),
            GraphKind::Gvg => self.gvg.as_ref(),
            GraphKind::GridGvd => Some(&self.grid_gvd),
        }
    }

    /// Claim counts of every graph. The GVG is of the true walls, so it has no frontier.
    pub fn claims(&self, settings: &ClaimSettings) -> Result<Claims, TruthError> {
        let thinning_unknown = self.unknown_on_thinning.as_ref();
        Ok(Claims {
            thinning: ClaimCounts::of(&self.thinning, settings, thinning_unknown)?,
            pruned: ClaimCounts::of(&self.pruned, settings, thinning_unknown)?,
            gvg: match &self.gvg {
                Some(g) => Some(ClaimCounts::of(g, settings, None)?),
                None => None,
            },
            grid_gvd: ClaimCounts::of(&self.grid_gvd, settings, Some(&self.unknown_on_batch))?,
        })
    }
}

impl Claims {
    pub fn get(&self, kind: GraphKind) -> Option<&ClaimCounts> {
        match kind {
            GraphKind::Thinning => Some(&self.thinning),
            GraphKind::Pruned => Some(&self.pruned),
            GraphKind::Gvg => self.gvg.as_ref(),
            GraphKind::GridGvd => Some(&self.grid_gvd),
        }
    }
}

/// The unknown cells of `grid` on `frame` (a frame on the grid's lattice); `None` for an empty
/// frame.
pub fn unknown_on(grid: &OccupancyGrid, frame: &RasterFrame) -> Option<BitGrid> {
    let (min, max) = cells_of(grid, frame)?;
    grid.region(min, max).ok().map(|r| r.unknown)
}

/// The known (free or occupied) cells of `grid` on `frame`.
pub fn known_on(grid: &OccupancyGrid, frame: &RasterFrame) -> Option<BitGrid> {
    let mut known = unknown_on(grid, frame)?;
    known.invert();
    Some(known)
}

fn cells_of(grid: &OccupancyGrid, frame: &RasterFrame) -> Option<(CellIndex, CellIndex)> {
    if frame.width == 0 || frame.height == 0 {
        return None;
    }
    let cell_m = grid.geometry().cell_m();
    let min = CellIndex::new(
        (frame.origin_m[0] / cell_m).round() as i64,
        (frame.origin_m[1] / cell_m).round() as i64,
    );
    let max = CellIndex::new(
        min.x + frame.width as i64 - 1,
        min.y + frame.height as i64 - 1,
    );
    Some((min, max))
}
