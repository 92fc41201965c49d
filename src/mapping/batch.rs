//! The batch baseline: thinning a whole grid once, to compare the incremental map against.

use crate::geom::RasterFrame;
use crate::grid::{prepare_for_thinning, CellRect, HoleLimits, LocalRaster, OccupancyGrid};
use crate::thinning::Thinner;
use crate::topology::{extract_graph, ClearanceMap, Graph};

/// The cells of every window of `grid` that holds its cells, as one raster; `None` while the
/// grid is empty.
pub fn full_raster(grid: &OccupancyGrid) -> Option<LocalRaster> {
    let geometry = grid.geometry();
    let mut bounds: Option<CellRect> = None;
    for info in grid.windows().into_iter().filter(|w| w.has_grid) {
        let window = geometry.cells_of(info.key);
        let rect = bounds.get_or_insert(window);
        rect.include(window.min);
        rect.include(window.max);
    }
    // Windows are bounded by the world's extent limit, so the region fits MAX_RASTER_CELLS.
    grid.region(bounds?.min, bounds?.max).ok()
}

/// Runs the free-space stages of `holes` on a raster (opening, closing holes), thins it at once and extracts its
/// graph.
pub fn batch_graph_of(raster: &LocalRaster, holes: HoleLimits) -> Graph {
    let mut skeleton = raster.free.clone();
    prepare_for_thinning(&mut skeleton, &raster.occupied, holes);
    Thinner::new().thin_in_place(&mut skeleton);
    let clearance = ClearanceMap::from_obstacles(&raster.occupied, raster.frame.resolution_m);
    extract_graph(&skeleton, &raster.frame, &clearance)
}

/// Runs the free-space stages of `holes` on the free space of every window of `grid`, thins it
/// at once and extracts its graph.
pub fn batch_graph(grid: &OccupancyGrid, holes: HoleLimits) -> Graph {
    match full_raster(grid) {
        Some(raster) => batch_graph_of(&raster, holes),
        None => Graph {
            frame: RasterFrame {
                width: 0,
                height: 0,
                resolution_m: grid.geometry().cell_m(),
                origin_m: [0.0, 0.0],
            },
            nodes: Vec::new(),
            edges: Vec::new(),
        },
    }
}
