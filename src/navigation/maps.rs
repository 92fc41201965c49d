//! A finished map as routes are planned on it, from a world's truth or a map image, and the
//! four graphs of the bench drawn on it.

use std::collections::VecDeque;

use serde::Serialize;

use super::NavSpace;
use crate::geom::{CellState, RasterFrame};
use crate::grid::close_holes;
use crate::mapping::HoleSettings;
use crate::thinning::BitGrid;
use crate::topology::{graph_of_free_space, Graph};
use crate::truth::{
    grid_gvd, prune_indent_branches, ClaimSettings, GraphKind, GvgSettings, GvgSpec, TruthError,
};
use crate::world::{World, WorldError};

/// A map: the free space graphs are thinned from and the robot drives on, the occupied cells
/// clearance is measured to, and the walls the exact GVG is drawn from.
#[derive(Clone, Debug)]
pub struct NavMap {
    pub frame: RasterFrame,
    pub free: BitGrid,
    pub occupied: BitGrid,
    /// The true walls of a world, or a map image's occupied cells as rectangles.
    pub walls: World,
    /// How the exact GVG of `walls` is drawn: a map image's walls need not enclose its free
    /// space, so its unbounded face is kept (bounded by the free-space test instead).
    pub gvg: GvgSettings,
}

impl NavMap {
    /// The world's truth on cells of `cell_m`: occupied where a solid (a movable at its pose at
    /// time 0 included) covers a cell's centre, free where none does inside the building (the
    /// cells not connected to the raster's border).
    pub fn of_world(world: &World, cell_m: f64) -> Self {
        const MARGIN_M: f64 = 0.5;
        // A world with no solid has no inside: one cell, neither free nor occupied.
        let [x0, y0, x1, y1] = match world.bounds() {
            b if b.iter().all(|v| v.is_finite()) => b,
            _ => [0.0; 4],
        };
        let origin_m = [
            ((x0 - MARGIN_M) / cell_m).floor() * cell_m,
            ((y0 - MARGIN_M) / cell_m).floor() * cell_m,
        ];
        let frame = RasterFrame {
            width: (((x1 + MARGIN_M - origin_m[0]) / cell_m).ceil() as usize).max(1),
            height: (((y1 + MARGIN_M - origin_m[1]) / cell_m).ceil() as usize).max(1),
            resolution_m: cell_m,
            origin_m,
        };
        let occupied = BitGrid::from_fn(frame.width, frame.height, |col, row| {
            world.is_inside_solid_at(frame.cell_center_in_world(col, row), 0.0)
        });
        let mut free = outside_of(&occupied);
        free.invert();
        for (col, row) in occupied.iter_ones() {
            free.set(col, row, false);
        }
        Self {
            frame,
            free,
            occupied,
            walls: world.clone(),
            gvg: GvgSettings::default(),
        }
    }

    /// A map image's cells (image order over `frame`), its walls the occupied cells merged.
    pub fn of_cells(frame: RasterFrame, cells: &[CellState]) -> Result<Self, WorldError> {
        let grid = |state: CellState| {
            BitGrid::from_fn(frame.width, frame.height, |col, row| {
                cells.get(row * frame.width + col) == Some(&state)
            })
        };
        let occupied_cells: Vec<bool> = cells.iter().map(|&c| c == CellState::Occupied).collect();
        Ok(Self {
            frame,
            free: grid(CellState::Free),
            occupied: grid(CellState::Occupied),
            walls: World::from_occupancy(&frame, &occupied_cells)?,
            gvg: GvgSettings::try_from(GvgSpec {
                drop_unbounded_face: false,
                ..GvgSpec::default()
            })
            .unwrap_or_default(),
        })
    }

    /// Closes the free space's artefact holes (unknown cells only, as a run closes them) but
    /// keeps every hole that holds an occupied cell: a run closes small obstacles too (a chair
    /// leg, a stray return) so that its skeleton runs through them, which a robot cannot.
    pub fn close_artefact_holes(&mut self) {
        let holes = HoleSettings {
            small_obstacle_max_m: None,
            ..HoleSettings::default()
        };
        close_holes(
            &mut self.free,
            &self.occupied,
            holes.limits(self.frame.resolution_m),
        );
    }

    /// Cells neither free nor occupied.
    pub fn unknown(&self) -> BitGrid {
        BitGrid::from_fn(self.frame.width, self.frame.height, |col, row| {
            !self.free.get(col, row) && !self.occupied.get(col, row)
        })
    }

    /// One graph of this map. Thinning is of the free space as it is (a map image's holes are
    /// the caller's to close first); `ThinningDrivable` thins the cells a robot of `radius_m`
    /// can stand on instead.
    pub fn graph(
        &self,
        kind: NavGraph,
        claims: &ClaimSettings,
        radius_m: f64,
    ) -> Result<Graph, TruthError> {
        let thinning =
            |free: &BitGrid| graph_of_free_space(free, &self.occupied, &self.frame).graph;
        let pruned = |graph: Graph| prune_indent_branches(&graph, claims, Some(&self.unknown()));
        match kind {
            NavGraph::Thinning => Ok(thinning(&self.free)),
            NavGraph::Pruned => pruned(thinning(&self.free)),
            NavGraph::PrunedGrown => pruned(thinning(&grow_point_obstacles(&self.free))),
            NavGraph::Gvg => self.walls.gvg(&self.frame, &self.gvg),
            NavGraph::GridGvd => {
                // The GVD sees what thinning sees: every cell that is not free is an obstacle.
                let mut obstacles = self.free.clone();
                obstacles.invert();
                Ok(grid_gvd(&obstacles, &self.frame)?.graph)
            }
            NavGraph::ThinningDrivable => {
                let space = NavSpace::new(self.frame, &self.free, &self.occupied, radius_m);
                Ok(thinning(space.drivable()))
            }
        }
    }
}

/// The graphs a route is planned on: the bench's four ([`GraphKind`]) and one stage of
/// navigation's own, reported beside them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NavGraph {
    Thinning,
    Pruned,
    Gvg,
    GridGvd,
    /// The pruned graph thinned from the free space after [`grow_point_obstacles`]: the
    /// loop round a lone non-free cell runs midway to what is beside it, not a cell from it.
    PrunedGrown,
    /// Zhang-Suen on the drivable cells (free, and the robot's radius from every occupied
    /// cell): the configuration space's skeleton. Plain thinning draws the loop round a
    /// one-cell obstacle as the ring of its eight neighbours, a cell from it.
    ThinningDrivable,
}

impl NavGraph {
    pub const ALL: [NavGraph; 6] = [
        Self::Thinning,
        Self::Pruned,
        Self::PrunedGrown,
        Self::Gvg,
        Self::GridGvd,
        Self::ThinningDrivable,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Self::Thinning => GraphKind::Thinning.name(),
            Self::Pruned => GraphKind::Pruned.name(),
            Self::Gvg => GraphKind::Gvg.name(),
            Self::GridGvd => GraphKind::GridGvd.name(),
            Self::PrunedGrown => "pruned_grown",
            Self::ThinningDrivable => "thinning_drivable",
        }
    }

    /// A route follows the edge's cells, but along the exact GVG's curves.
    pub fn through_cells(self) -> bool {
        self != Self::Gvg
    }
}

/// The named stage `grow_point_obstacles`: every non-free cell with no non-free 4-neighbour
/// (a lone cell: a chair leg, a stray return) takes its four 4-neighbours with it.
///
/// Zhang-Suen never deletes a cell with seven free neighbours, so round a lone cell the eight
/// cells beside it stay while everything else is peeled, and the loop round it runs a cell from
/// it, narrower than any robot. From a plus of five cells it peels as from any wall. Where an
/// arm comes to touch another obstacle the gap between them closes: a gap of one free cell, or of
/// two between two lone cells (0.2 m at 10 cm cells, which no robot passes).
pub fn grow_point_obstacles(free: &BitGrid) -> BitGrid {
    let (width, height) = (free.width() as isize, free.height() as isize);
    // Beyond the raster is not free, so a cell on its border is never lone.
    let non_free = |col: isize, row: isize| !free.get_signed(col, row);
    let arms = |col: isize, row: isize| {
        [
            (col - 1, row),
            (col + 1, row),
            (col, row - 1),
            (col, row + 1),
        ]
    };
    let mut grown = free.clone();
    for row in 0..height {
        for col in 0..width {
            if non_free(col, row) && !arms(col, row).iter().any(|&(c, r)| non_free(c, r)) {
                for (c, r) in arms(col, row) {
                    grown.set(c as usize, r as usize, false);
                }
            }
        }
    }
    grown
}

/// The cells not in `occupied` that are 4-connected to the raster's border.
fn outside_of(occupied: &BitGrid) -> BitGrid {
    let (w, h) = (occupied.width(), occupied.height());
    let mut outside = BitGrid::new(w, h);
    let border = (0..w)
        .flat_map(|c| [(c, 0), (c, h - 1)])
        .chain((0..h).flat_map(|r| [(0, r), (w - 1, r)]));
    let mut queue: VecDeque<(usize, usize)> = border.collect();
    while let Some((col, row)) = queue.pop_front() {
        if outside.get(col, row) || occupied.get(col, row) {
            continue;
        }
        outside.set(col, row, true);
        let around = [
            (col.wrapping_sub(1), row),
            (col + 1, row),
            (col, row.wrapping_sub(1)),
            (col, row + 1),
        ];
        queue.extend(around.into_iter().filter(|&(c, r)| c < w && r < h));
    }
    outside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_world_with_no_solid_has_no_free_cell() {
        let empty = World::new(std::path::PathBuf::from("empty"), Vec::new(), Vec::new());
        let map = NavMap::of_world(&empty, 0.1);
        assert_eq!(map.free.count_ones(), 0);
        assert_eq!(map.occupied.count_ones(), 0);
    }
}
