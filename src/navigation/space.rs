//! Where the robot can be: the map's free cells whose clearance is at least its radius (the
//! configuration space), and the straight lines it can drive through them.

use crate::geom::RasterFrame;
use crate::grid::CellRay;
use crate::thinning::BitGrid;
use crate::topology::ClearanceMap;

/// A Pioneer 2 DX's radius, the figures' robot (m).
pub const PIONEER_RADIUS_M: f64 = 0.25;

/// The map as a robot of `radius_m` sees it.
#[derive(Clone, Debug)]
pub struct NavSpace {
    frame: RasterFrame,
    clearance: ClearanceMap,
    radius_m: f64,
    /// Free cells whose centre is at least `radius_m` from every occupied cell's centre. Unknown
    /// cells are never drivable, though they do not limit clearance (the GUIDE's clearance).
    drivable: BitGrid,
}

impl NavSpace {
    /// `free` and `occupied` cover `frame`; the rest is unknown.
    pub fn new(frame: RasterFrame, free: &BitGrid, occupied: &BitGrid, radius_m: f64) -> Self {
        let clearance = ClearanceMap::from_obstacles(occupied, frame.resolution_m);
        let drivable = BitGrid::from_fn(frame.width, frame.height, |col, row| {
            free.get(col, row) && clearance.clearance_m(col, row) >= radius_m
        });
        Self {
            frame,
            clearance,
            radius_m,
            drivable,
        }
    }

    pub fn frame(&self) -> &RasterFrame {
        &self.frame
    }

    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }

    pub fn drivable(&self) -> &BitGrid {
        &self.drivable
    }

    /// Clearance of the cell holding `point_m` (m): 0 outside the map.
    pub fn clearance_at(&self, point_m: [f64; 2]) -> f64 {
        match self.frame.cell_of_world(point_m) {
            Some((col, row)) => self.clearance.clearance_m(col, row),
            None => 0.0,
        }
    }

    pub fn clearance_of_cell(&self, col: usize, row: usize) -> f64 {
        self.clearance.clearance_m(col, row)
    }

    /// Whether the robot can stand at `point_m`.
    pub fn is_drivable(&self, point_m: [f64; 2]) -> bool {
        self.frame
            .cell_of_world(point_m)
            .is_some_and(|(col, row)| self.drivable.get(col, row))
    }

    /// Whether every cell the segment from `a_m` to `b_m` crosses is drivable: the robot drives
    /// it straight without coming nearer than its radius to an occupied cell.
    pub fn sees(&self, a_m: [f64; 2], b_m: [f64; 2]) -> bool {
        self.cells_along(a_m, b_m, |col, row| self.drivable.get(col, row))
    }

    /// The smallest clearance over the cells a polyline crosses (m; infinite for no cell).
    pub fn min_clearance_along(&self, polyline_m: &[[f64; 2]]) -> f64 {
        let mut lowest = f64::INFINITY;
        for pair in polyline_m.windows(2) {
            self.cells_along(pair[0], pair[1], |col, row| {
                lowest = lowest.min(self.clearance.clearance_m(col, row));
                true
            });
        }
        lowest
    }

    /// Walks the cells from `a_m` to `b_m` while `visit` says go on; false if it stopped or the
    /// segment leaves the map.
    fn cells_along(
        &self,
        a_m: [f64; 2],
        b_m: [f64; 2],
        mut visit: impl FnMut(usize, usize) -> bool,
    ) -> bool {
        let f = &self.frame;
        let in_cells = |p: [f64; 2]| {
            [
                (p[0] - f.origin_m[0]) / f.resolution_m,
                (p[1] - f.origin_m[1]) / f.resolution_m,
            ]
        };
        let (a, b) = (in_cells(a_m), in_cells(b_m));
        let inside = |p: [f64; 2]| {
            p[0] >= 0.0 && p[1] >= 0.0 && p[0] < f.width as f64 && p[1] < f.height as f64
        };
        if !(inside(a) && inside(b)) {
            return false;
        }
        CellRay::new(a, b).all(|cell| {
            // Both ends are inside, so every cell between them is too.
            let (col, row) = (cell.x as usize, f.height - 1 - cell.y as usize);
            visit(col, row)
        })
    }
}
