//! The batch baseline: thinning a whole grid once, to compare the incremental map against.

use crate::grid::{CellIndex, CellRect, OccupancyGrid};
use crate::thinning::Thinner;
use crate::topology::{extract_graph, ClearanceMap, Graph};

/// Thins the free space of every window of `grid` at once and extracts its graph.
pub fn batch_graph(grid: &OccupancyGrid) -> Graph {
    let geometry = grid.geometry();
    let n = geometry.window_cells() as i64;
    let mut bounds: Option<CellRect> = None;
    for info in grid.windows().into_iter().filter(|w| w.has_grid) {
        let first = geometry.first_cell(info.key);
        let rect = bounds.get_or_insert(CellRect::of_cell(first));
        rect.include(first);
        rect.include(CellIndex::new(first.x + n - 1, first.y + n - 1));
    }
    let empty = || Graph {
        frame: crate::geom::RasterFrame {
            width: 0,
            height: 0,
            resolution_m: geometry.cell_m(),
            origin_m: [0.0, 0.0],
        },
        nodes: Vec::new(),
        edges: Vec::new(),
    };
    let Some(bounds) = bounds else {
        return empty();
    };
    // Windows are bounded by the world's extent limit, so the region fits MAX_RASTER_CELLS.
    let Ok(raster) = grid.region(bounds.min, bounds.max) else {
        return empty();
    };
    let mut skeleton = raster.free.clone();
    Thinner::new().thin_in_place(&mut skeleton);
    let clearance = ClearanceMap::from_obstacles(&raster.occupied, geometry.cell_m());
    extract_graph(&skeleton, &raster.frame, &clearance)
}
