//! Scan insertion: mark every beam's cells in a scratch raster, then apply each cell once.

use std::f64::consts::FRAC_PI_2;

use crate::fast_hash::{FastMap, FastSet};
use crate::frame::LaserScan;
use crate::geom::Pose2;

use super::occupancy_grid::{BeamEnd, ScanScratch};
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
        let mut stats = self.insert_within(world_from_robot, scan, None, Write::Add);
        if self.config.evict_far_windows {
            let keep_radius_m = self.config.keep_radius_m;
            stats.windows_dropped =
                self.evict_far_from(world_from_robot.translation(), keep_radius_m);
        }
        stats
    }

    /// Rebuilds the cells of `windows` from `scans` (every scan that reaches them, in the
    /// order they were first inserted, each at its pose now): the windows start unobserved and
    /// each scan writes only its cells within them, so that a pose moved after its scan went in
    /// (loop closure) moves its cells. What a no-return beam stops at outside the windows is
    /// read as it stands now: rebuilt all together, the windows are the batch's. Nothing is
    /// evicted: no robot moved. Returns each scan's touched rectangle, all of it (none without
    /// windows: nothing is written).
    pub(crate) fn rebuild_windows<'a>(
        &mut self,
        windows: &FastSet<WindowKey>,
        scans: impl IntoIterator<Item = (&'a Pose2, &'a LaserScan)>,
    ) -> Vec<Option<CellRect>> {
        let geometry = self.config.geometry;
        let mut keys: Vec<WindowKey> = windows.iter().copied().collect();
        keys.sort_unstable();
        let Some(&first) = keys.first() else {
            return Vec::new();
        };
        let mut cells = geometry.cells_of(first);
        // A window never written gets its cells as a scan writes it.
        for key in keys {
            let rect = geometry.cells_of(key);
            cells.include(rect.min);
            cells.include(rect.max);
            if let Some(window) = self.windows.get_mut(&key) {
                window.clear(geometry.cells_per_window());
            }
        }
        let within = Within { windows, cells };
        (scans.into_iter())
            .map(|(pose, scan)| (self.insert_within(pose, scan, Some(&within), Write::Add)).touched)
            .collect()
    }

    /// Moves one scan's cells from where the pose `was` put them to where `is` puts them: its
    /// updates taken back at `was`, then made at `is`; the rectangle it touches now. Nothing is
    /// evicted. Not the exact map of the new pose where the cells saturated since (a hit on a
    /// cell at the clamp added nothing, and taking it back takes one away) or the no-return
    /// beams stop at other cells now: what a rebuild of every window, at the end, puts right.
    pub(crate) fn move_scan(
        &mut self,
        was: &Pose2,
        is: &Pose2,
        scan: &LaserScan,
    ) -> Option<CellRect> {
        self.insert_within(was, scan, None, Write::TakeBack);
        self.insert_within(is, scan, None, Write::Add).touched
    }

    /// [`insert_scan`](Self::insert_scan) without the eviction, writing only the cells of
    /// `within` where given.
    fn insert_within(
        &mut self,
        world_from_robot: &Pose2,
        scan: &LaserScan,
        within: Option<&Within>,
        write: Write,
    ) -> InsertStats {
        let mut stats = InsertStats::default();
        let world_from_laser = world_from_robot.compose(&scan.robot_from_laser);
        let Some((base, start)) = self.laser_cell(&world_from_laser) else {
            stats.beams_ignored = scan.ranges_m.len();
            return stats;
        };
        let bounds = collect_ends(
            &self.config,
            &world_from_laser,
            scan,
            start,
            &mut self.scratch,
            &mut stats,
        );
        if let Some(local) = bounds {
            let touched = CellRect {
                min: CellIndex::new(base.x + local.min.x, base.y + local.min.y),
                max: CellIndex::new(base.x + local.max.x, base.y + local.max.y),
            };
            // The blocking test below reads the cells before they are written.
            self.restore_over(touched);
            (stats.cells_hit, stats.cells_missed) =
                self.mark_and_apply(scan, (base, start, local), within, write);
            stats.touched = Some(touched);
        }
        stats
    }

    /// The laser's cell and its position in that cell, cells; `None` for a pose not finite or
    /// beyond [`MAX_COORDINATE_CELLS`].
    fn laser_cell(&self, world_from_laser: &Pose2) -> Option<(CellIndex, [f64; 2])> {
        let cell_m = self.config.geometry.cell_m();
        let laser_in_cells = [world_from_laser.x / cell_m, world_from_laser.y / cell_m];
        let far = (laser_in_cells.iter()).any(|c| c.abs() > MAX_COORDINATE_CELLS);
        if !world_from_laser.is_finite() || far {
            return None;
        }
        let base_f = [laser_in_cells[0].floor(), laser_in_cells[1].floor()];
        let start = [laser_in_cells[0] - base_f[0], laser_in_cells[1] - base_f[1]];
        Some((CellIndex::new(base_f[0] as i64, base_f[1] as i64), start))
    }

    /// Marks the beams collected in the scratch (the laser's cell `base`, its position `start`
    /// in it, the rectangle `local` of their cells relative to it) and applies the marks to the
    /// cells, those of `within` only where given; the counts of cells hit and missed.
    fn mark_and_apply(
        &mut self,
        scan: &LaserScan,
        (base, start, local): (CellIndex, [f64; 2], CellRect),
        within: Option<&Within>,
        write: Write,
    ) -> (usize, usize) {
        let config = &self.config;
        // A wedge is the triangle between two rays, which wider steps do not bound.
        let wedges = config.free_wedge && scan.angle_step_rad.abs() < FRAC_PI_2;
        let marking = Marking {
            stops_at_occupied: config.no_return_stops_at_occupied,
            wedges,
        };
        let geometry = &config.geometry;
        // Cells of `within` only: a walk or a wedge wholly outside it marks nothing kept. A
        // walk's cells lie in the rectangle of its first and last cells (the laser's at the
        // origin), a wedge's in that of its corners.
        let needed = |points: &[[f64; 2]]| {
            within.is_none_or(|w| {
                let mut rect = CellRect::of_cell(base);
                for p in points {
                    let cell = [p[0].floor() as i64, p[1].floor() as i64];
                    rect.include(CellIndex::new(base.x + cell[0], base.y + cell[1]));
                }
                (geometry.windows_over(rect)).any(|key| w.windows.contains(&key))
            })
        };
        // A wedge is filled within the rectangle of `within` only.
        let clip = within.map_or(local, |w| CellRect {
            min: CellIndex::new(
                (w.cells.min.x - base.x).max(local.min.x),
                (w.cells.min.y - base.y).max(local.min.y),
            ),
            max: CellIndex::new(
                (w.cells.max.x - base.x).min(local.max.x),
                (w.cells.max.y - base.y).min(local.max.y),
            ),
        });
        mark(
            &mut self.scratch,
            marking,
            [local, clip],
            (start, needed),
            |flags| {
                if marking.stops_at_occupied || marking.wedges {
                    flag_occupied(config, &self.windows, flags, base, local);
                }
            },
        );
        apply(
            &self.config,
            &mut self.windows,
            &self.scratch.flags,
            (base, local),
            within.map(|w| w.windows),
            write,
        )
    }
}

/// Whether a scan's updates are made or taken back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Write {
    Add,
    TakeBack,
}

/// The windows a rebuild writes, and the rectangle of their cells.
struct Within<'a> {
    windows: &'a FastSet<WindowKey>,
    cells: CellRect,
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
        scratch.ends.push(BeamEnd {
            end,
            hit,
            beam: i,
            length_cells,
        });
    }
    bounds
}

/// What [`mark`] flags beyond the beams' own cells.
#[derive(Clone, Copy, Debug)]
struct Marking {
    /// `no_return_stops_at_occupied`.
    stops_at_occupied: bool,
    /// `free_wedge`, for a scan whose beams are less than a right angle apart.
    wedges: bool,
}

/// Walks every beam, flagging traversed cells as missed and the end cells of returns as hit,
/// then, with `free_wedge`, the wedges between consecutive returns as missed.
///
/// Returns are walked first, then no-returns, which stop at the first cell hit by this scan
/// or, with `no_return_stops_at_occupied`, flagged `BLOCKS` (by `flag_blocking`, from the map
/// before this scan): a beam that met nothing cannot have passed a wall it would have returned
/// from, so a dropout in front of a known wall does not clear the unknown space behind it.
///
/// A walk or a wedge that `needed` refuses (given its end, or its corners, in `local`'s frame)
/// is skipped, but for a return's hit, which may stop a no-return that is needed; a wedge is
/// filled within `clip` (in `local`) only.
fn mark(
    scratch: &mut ScanScratch,
    marking: Marking,
    [local, clip]: [CellRect; 2],
    (start, needed): ([f64; 2], impl Fn(&[[f64; 2]]) -> bool),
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
    for beam in scratch.ends.iter().filter(|b| b.hit) {
        // In bounds: a beam's cells lie between its first and last cell, both in `local`.
        let last = if needed(&[beam.end]) {
            CellRay::new(start, beam.end).walk_offsets(first, strides, |offset| {
                if let Some(flag) = flags.get_mut(offset) {
                    *flag |= MISS;
                }
            })
        } else {
            let (x, y) = (beam.end[0].floor() as isize, beam.end[1].floor() as isize);
            first.wrapping_add_signed(y * strides[1] + x)
        };
        if let Some(flag) = flags.get_mut(last) {
            *flag |= HIT;
        }
    }
    let stops_at = if marking.stops_at_occupied {
        BLOCKS | HIT
    } else {
        HIT
    };
    for beam in (scratch.ends.iter()).filter(|b| !b.hit && needed(&[b.end])) {
        let mut blocked = false;
        CellRay::new(start, beam.end).walk_offsets(first, strides, |offset| {
            if let Some(flag) = flags.get_mut(offset) {
                blocked |= *flag & stops_at != 0;
                if !blocked {
                    *flag |= MISS;
                }
            }
        });
    }
    if marking.wedges {
        for pair in scratch.ends.windows(2) {
            let triangle = wedge(start, &pair[0], &pair[1]).filter(|t| needed(t));
            if let Some(triangle) = triangle {
                fill_triangle(flags, [local, clip], triangle, |flag| {
                    if *flag & (HIT | BLOCKS) == 0 {
                        *flag |= MISS;
                    }
                });
            }
        }
    }
}

/// The free wedge between two consecutive returns `a` and `b`: the triangle from the laser to
/// the points a cell short of the nearer return on both rays (the cells about a return are the
/// wall's, which a ray's own walk decides); `None` when the beams are not neighbours in the
/// scan or the triangle is empty.
fn wedge(start: [f64; 2], a: &BeamEnd, b: &BeamEnd) -> Option<[[f64; 2]; 3]> {
    if !(a.hit && b.hit && b.beam == a.beam + 1) {
        return None;
    }
    let reach = a.length_cells.min(b.length_cells) - 1.0;
    if reach.is_nan() || reach <= 0.0 {
        return None;
    }
    let along = |beam: &BeamEnd| {
        let t = reach / beam.length_cells;
        [
            start[0] + (beam.end[0] - start[0]) * t,
            start[1] + (beam.end[1] - start[1]) * t,
        ]
    };
    Some([start, along(a), along(b)])
}

/// Calls `mark` on the flag of every cell of `clip` (within `local`, which `flags` covers) whose
/// centre lies in `triangle` (corners in `local`'s frame, the laser's cell at the origin), row
/// by row.
fn fill_triangle(
    flags: &mut [u8],
    [local, clip]: [CellRect; 2],
    triangle: [[f64; 2]; 3],
    mut mark: impl FnMut(&mut u8),
) {
    let width = local.width();
    let ys = triangle.map(|p| p[1]);
    let (y_lo, y_hi) = (
        ys.iter().copied().fold(f64::INFINITY, f64::min),
        ys.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    let rows = ((y_lo - 0.5).ceil() as i64).max(clip.min.y)
        ..=((y_hi - 0.5).floor() as i64).min(clip.max.y);
    for y in rows {
        let centre_y = y as f64 + 0.5;
        let (mut x_lo, mut x_hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (p, q) in [(0, 1), (1, 2), (2, 0)].map(|(i, j)| (triangle[i], triangle[j])) {
            let crosses = (p[1] - centre_y) * (q[1] - centre_y) <= 0.0 && p[1] != q[1];
            if crosses {
                let x = p[0] + (centre_y - p[1]) * (q[0] - p[0]) / (q[1] - p[1]);
                x_lo = x_lo.min(x);
                x_hi = x_hi.max(x);
            }
        }
        if x_lo > x_hi {
            continue;
        }
        let row = (y - local.min.y) as usize * width as usize;
        let cols = ((x_lo - 0.5).ceil() as i64).max(clip.min.x)
            ..=((x_hi - 0.5).floor() as i64).min(clip.max.x);
        for x in cols {
            mark(&mut flags[row + (x - local.min.x) as usize]);
        }
    }
}

/// Flags the cells of `local` that the map holds occupied before this scan.
fn flag_occupied(
    config: &GridConfig,
    windows: &FastMap<WindowKey, Window>,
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
                    *flag |= BLOCKS * u8::from(config.model.is_occupied(value));
                }
            }
        }
    }
}

/// Applies the flags to the windows, one window span of a row at a time, so each window is looked
/// up once per row rather than once per cell; only the windows of `within`, where given.
/// Returns the counts of cells hit and missed.
fn apply(
    config: &GridConfig,
    windows: &mut FastMap<WindowKey, Window>,
    flags: &[u8],
    (base, local): (CellIndex, CellRect),
    within: Option<&FastSet<WindowKey>>,
    write: Write,
) -> (usize, usize) {
    let geometry = &config.geometry;
    let model = &config.model;
    let (hit, miss) = match write {
        Write::Add => (model.hit, model.miss),
        Write::TakeBack => (-model.hit, -model.miss),
    };
    let width = local.width() as usize;
    let (mut hits, mut misses) = (0, 0);
    for (row, row_flags) in flags.chunks_exact(width).enumerate() {
        let row_first = CellIndex::new(base.x + local.min.x, base.y + local.min.y + row as i64);
        for (col, span, first) in geometry.row_spans(row_first, width) {
            let span_flags = &row_flags[col..col + span];
            let key = geometry.window_of(first);
            if within.is_none_or(|w| w.contains(&key)) && span_flags.iter().any(|&f| f != 0) {
                let offset = geometry.offset_in_window(first);
                let cells = windows
                    .entry(key)
                    .or_insert_with(Window::new)
                    .cells_mut(geometry.cells_per_window());
                for (value, &flag) in cells[offset..offset + span].iter_mut().zip(span_flags) {
                    if flag & HIT != 0 {
                        *value = model.update(*value, hit);
                        hits += 1;
                    } else if flag & MISS != 0 {
                        *value = model.update(*value, miss);
                        misses += 1;
                    }
                }
            }
        }
    }
    (hits, misses)
}
