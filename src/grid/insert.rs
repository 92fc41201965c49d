//! Scan insertion: mark every beam's cells in a scratch raster, then apply each cell once.

use std::collections::HashMap;

use crate::frame::LaserScan;
use crate::geom::Pose2;

use super::occupancy_grid::ScanScratch;
use super::window::Window;
use super::{CellIndex, CellRay, CellRect, GridConfig, OccupancyGrid, WindowKey};

/// What one scan changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct InsertStats {
    /// Beams that ended in a hit.
    pub beams_returned: usize,
    /// Beams with no return: they cleared up to `no_return_clear_m` and marked nothing.
    pub beams_no_return: usize,
    /// Beams carrying no information: NaN or negative ranges, non-finite angles, or every beam
    /// of a scan whose pose is not finite.
    pub beams_ignored: usize,
    /// Cells that took a hit.
    pub cells_hit: usize,
    /// Cells that took a miss (and no hit from any beam of the scan).
    pub cells_missed: usize,
    /// The rectangle of cells updated, `None` when nothing was.
    pub touched: Option<CellRect>,
    /// Windows that dropped their cells after the insertion.
    pub windows_dropped: usize,
}

const MISS: u8 = 1;
const HIT: u8 = 2;
/// The cell was occupied before this scan: a no-return beam stops there.
const BLOCKS: u8 = 4;

/// Positions farther from the origin than this many cells are rejected: far beyond any map, and
/// well inside the range where `f64` cell coordinates still have sub-cell precision.
const MAX_COORDINATE_CELLS: f64 = 1e12;

impl OccupancyGrid {
    /// Inserts one scan taken at `world_from_robot`.
    ///
    /// Each beam is walked cell by cell from the laser to its end: traversed cells take a miss,
    /// the end cell of a return takes a hit. Within one scan every cell is updated at most once,
    /// and a hit wins: a cell hit by any beam takes no miss from another. A range at or beyond the
    /// maximum (the scan's or `max_range_m`, whichever is shorter, infinity included) is a
    /// no-return: it clears `no_return_clear_m` (at most that maximum) and marks nothing. NaN and
    /// negative ranges are ignored: they are read errors, not evidence of free space.
    ///
    /// Beams are walked relative to the laser's cell, so the cells a scan touches shift exactly
    /// with the world, wherever the robot is. With `evict_far_windows` the windows beyond
    /// `keep_radius_m` of the robot drop their cells afterwards.
    pub fn insert_scan(&mut self, world_from_robot: &Pose2, scan: &LaserScan) -> InsertStats {
        let mut stats = InsertStats::default();
        let world_from_laser = world_from_robot.compose(&scan.robot_from_laser);
        let cell_m = self.config.geometry.cell_m();
        let laser_in_cells = [world_from_laser.x / cell_m, world_from_laser.y / cell_m];
        if !world_from_laser.is_finite()
            || laser_in_cells
                .iter()
                .any(|c| c.abs() > MAX_COORDINATE_CELLS)
        {
            stats.beams_ignored = scan.ranges_m.len();
            return stats;
        }
        let base_f = [laser_in_cells[0].floor(), laser_in_cells[1].floor()];
        let start = [laser_in_cells[0] - base_f[0], laser_in_cells[1] - base_f[1]];
        let base = CellIndex::new(base_f[0] as i64, base_f[1] as i64);

        let bounds = collect_ends(
            &self.config,
            &world_from_laser,
            scan,
            start,
            &mut self.scratch,
            &mut stats,
        );
        if let Some(local) = bounds {
            // The blocking test below reads the cells before they are written.
            self.restore_over(CellRect {
                min: CellIndex::new(base.x + local.min.x, base.y + local.min.y),
                max: CellIndex::new(base.x + local.max.x, base.y + local.max.y),
            });
            mark(&mut self.scratch, start, local, |flags| {
                if self.config.no_return_stops_at_occupied {
                    flag_occupied(&self.config, &self.windows, flags, base, local);
                }
            });
            let (hits, misses) = apply(
                &self.config,
                &mut self.windows,
                &self.scratch.flags,
                base,
                local,
            );
            stats.cells_hit = hits;
            stats.cells_missed = misses;
            stats.touched = Some(CellRect {
                min: CellIndex::new(base.x + local.min.x, base.y + local.min.y),
                max: CellIndex::new(base.x + local.max.x, base.y + local.max.y),
            });
        }
        if self.config.evict_far_windows {
            let keep_radius_m = self.config.keep_radius_m;
            stats.windows_dropped =
                self.evict_far_from(world_from_robot.translation(), keep_radius_m);
        }
        stats
    }
}

/// Fills `scratch.ends` and counts beams; returns the rectangle of end cells and the laser's
/// cell (relative to the laser's cell), which holds every cell the beams traverse.
fn collect_ends(
    config: &GridConfig,
    world_from_laser: &Pose2,
    scan: &LaserScan,
    start: [f64; 2],
    scratch: &mut ScanScratch,
    stats: &mut InsertStats,
) -> Option<CellRect> {
    let cell_m = config.geometry.cell_m();
    let max_range_m = config.max_range_m.min(scan.max_range_m);
    scratch.ends.clear();
    let mut bounds: Option<CellRect> = None;
    for (i, &range_m) in scan.ranges_m.iter().enumerate() {
        let angle_rad = world_from_laser.theta + scan.beam_angle_rad(i);
        if range_m.is_nan() || range_m < 0.0 || !angle_rad.is_finite() {
            stats.beams_ignored += 1;
            continue;
        }
        let (length_m, hit) = if range_m < max_range_m {
            stats.beams_returned += 1;
            (range_m, true)
        } else {
            stats.beams_no_return += 1;
            // Never clear farther than the sensor could have seen.
            (config.no_return_clear_m.min(max_range_m), false)
        };
        if !hit && length_m == 0.0 {
            continue;
        }
        let (sin, cos) = angle_rad.sin_cos();
        let length_cells = length_m / cell_m;
        let end = [start[0] + cos * length_cells, start[1] + sin * length_cells];
        let end_cell = CellIndex::new(end[0].floor() as i64, end[1].floor() as i64);
        bounds
            .get_or_insert_with(|| CellRect::of_cell(CellIndex::new(0, 0)))
            .include(end_cell);
        scratch.ends.push((end, hit));
    }
    bounds
}

/// Walks every beam, flagging traversed cells as missed and the end cells of returns as hit.
///
/// Returns are walked first, then no-returns, which stop at the first cell flagged `BLOCKS`
/// (by `flag_blocking`, from the map before this scan) or hit by this scan: a beam that met
/// nothing cannot have passed a wall it would have returned from, so a dropout in front of a
/// known wall does not clear the unknown space behind it.
fn mark(
    scratch: &mut ScanScratch,
    start: [f64; 2],
    local: CellRect,
    flag_blocking: impl FnOnce(&mut [u8]),
) {
    let width = local.width() as usize;
    let cells = width * local.height() as usize;
    scratch.flags.clear();
    scratch.flags.resize(cells, 0);
    flag_blocking(&mut scratch.flags);
    // The laser's cell, (0, 0) in `local`'s frame; every walk starts there.
    let first = (-local.min.y) as usize * width + (-local.min.x) as usize;
    let strides = [1, width as isize];
    let flags = &mut scratch.flags;
    for &(end, _) in scratch.ends.iter().filter(|(_, hit)| *hit) {
        // In bounds: a beam's cells lie between its first and last cell, both in `local`.
        let last = CellRay::new(start, end).walk_offsets(first, strides, |offset| {
            if let Some(flag) = flags.get_mut(offset) {
                *flag |= MISS;
            }
        });
        if let Some(flag) = flags.get_mut(last) {
            *flag |= HIT;
        }
    }
    for &(end, _) in scratch.ends.iter().filter(|(_, hit)| !*hit) {
        let mut blocked = false;
        CellRay::new(start, end).walk_offsets(first, strides, |offset| {
            if let Some(flag) = flags.get_mut(offset) {
                blocked |= *flag & (BLOCKS | HIT) != 0;
                if !blocked {
                    *flag |= MISS;
                }
            }
        });
    }
}

/// Flags the cells of `local` that the map holds occupied before this scan.
fn flag_occupied(
    config: &GridConfig,
    windows: &HashMap<WindowKey, Window>,
    flags: &mut [u8],
    base: CellIndex,
    local: CellRect,
) {
    let geometry = &config.geometry;
    let width = local.width() as usize;
    for (row, row_flags) in flags.chunks_exact_mut(width).enumerate() {
        let row_first = CellIndex::new(base.x + local.min.x, base.y + local.min.y + row as i64);
        for (col, span, first) in geometry.row_spans(row_first, width) {
            if let Some(cells) = windows
                .get(&geometry.window_of(first))
                .and_then(|w| w.cells())
            {
                let offset = geometry.offset_in_window(first);
                for (flag, &value) in row_flags[col..col + span]
                    .iter_mut()
                    .zip(&cells[offset..offset + span])
                {
                    if config.model.state(value) == crate::geom::CellState::Occupied {
                        *flag |= BLOCKS;
                    }
                }
            }
        }
    }
}

/// Applies the flags to the windows, one window span of a row at a time, so each window is looked
/// up once per row rather than once per cell. Returns the counts of cells hit and missed.
fn apply(
    config: &GridConfig,
    windows: &mut HashMap<WindowKey, Window>,
    flags: &[u8],
    base: CellIndex,
    local: CellRect,
) -> (usize, usize) {
    let geometry = &config.geometry;
    let model = &config.model;
    let width = local.width() as usize;
    let (mut hits, mut misses) = (0, 0);
    for (row, row_flags) in flags.chunks_exact(width).enumerate() {
        let row_first = CellIndex::new(base.x + local.min.x, base.y + local.min.y + row as i64);
        for (col, span, first) in geometry.row_spans(row_first, width) {
            let span_flags = &row_flags[col..col + span];
            if span_flags.iter().any(|&f| f != 0) {
                let key = geometry.window_of(first);
                let offset = geometry.offset_in_window(first);
                let cells = windows
                    .entry(key)
                    .or_insert_with(Window::new)
                    .cells_mut(geometry.cells_per_window());
                for (value, &flag) in cells[offset..offset + span].iter_mut().zip(span_flags) {
                    if flag & HIT != 0 {
                        *value = model.update(*value, model.hit);
                        hits += 1;
                    } else if flag & MISS != 0 {
                        *value = model.update(*value, model.miss);
                        misses += 1;
                    }
                }
            }
        }
    }
    (hits, misses)
}
