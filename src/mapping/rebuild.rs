//! The map following the poses: when the pose source moves the poses of scans already mapped
//! (a loop closed), the windows those scans' cells lie in, where they were and where they are
//! now, are rebuilt from every scan that reaches them at its pose now, and the skeleton and
//! graph are redone over them.

use serde::Serialize;

use crate::fast_hash::FastSet;
use crate::frame::{LaserScan, SensorFrame};
use crate::geom::{wrap_angle, Pose2};
use crate::grid::{CellIndex, CellRect, WindowGeometry, WindowKey};

/// Every frame mapped, the pose its cells were last written at and the cells it touched there,
/// and its pose now (kept only where poses may move).
#[derive(Clone, Debug, Default)]
pub(crate) struct ScanLog {
    frames: Vec<SensorFrame>,
    placed: Vec<Pose2>,
    touched: Vec<Option<CellRect>>,
    now: Vec<Pose2>,
    /// Whether any scan was moved beyond a tolerance yet.
    moved_before: bool,
}

/// What one move of the poses rebuilt, and what it cost.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rebuild {
    /// The scan (its index among those mapped) after which the poses moved.
    pub scan: usize,
    /// The tolerance it was planned with: the loop closer's online; 0 for the last, at the
    /// end, which puts every cell where its scan's final pose puts it.
    pub tolerance_m: f64,
    /// Scans whose cells lay farther than the tolerance from where their pose now puts them.
    pub moved_scans: usize,
    pub windows: usize,
    /// Scans written again: in the middle of a run the moved ones, each taken back where it
    /// was and written where it is; at the end (or where a window forgot its cells) the moved
    /// ones and every other reaching their windows.
    pub scans_reinserted: usize,
    /// Grid, skeleton and graph together, wall-clock.
    pub wall_ms: f64,
}

/// The windows to rebuild and the scans, in order, to write into them.
#[derive(Clone, Debug, Default)]
pub(crate) struct RebuildPlan {
    pub windows: FastSet<WindowKey>,
    pub moved: usize,
    /// Each scan to write, in order, and whether it moved.
    pub scans: Vec<(usize, bool)>,
}

impl RebuildPlan {
    /// The scans of the plan that moved, in order.
    fn moved_scans(&self) -> impl Iterator<Item = usize> + '_ {
        (self.scans.iter()).filter_map(|&(j, moved)| moved.then_some(j))
    }
}

impl ScanLog {
    pub fn push(&mut self, frame: SensorFrame, pose: Pose2, touched: Option<CellRect>) {
        self.frames.push(frame);
        self.placed.push(pose);
        self.touched.push(touched);
        self.now.push(pose);
    }

    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// Each frame and its pose now.
    pub fn frames_now(&self) -> impl Iterator<Item = (&SensorFrame, &Pose2)> {
        self.frames.iter().zip(&self.now)
    }

    /// The frames, for what is built from them again (the hybrid map's landmarks).
    pub fn into_frames(self) -> Vec<SensorFrame> {
        self.frames
    }

    /// Takes the poses now of the first `poses.len()` scans and plans what to rebuild: the
    /// windows of every scan one of whose cells lies more than `tolerance_m` from where its pose
    /// now puts it (both where its cells are and where they go), and every scan reaching them.
    pub fn plan(
        &mut self,
        poses: &[Pose2],
        tolerance_m: f64,
        geometry: &WindowGeometry,
    ) -> RebuildPlan {
        self.plan_windows(poses, tolerance_m, geometry, false)
    }

    /// The last plan, once every scan is in: where any cell lies off where its scan's pose now
    /// puts it, or any was moved before, every window and every scan. A rebuild of some windows
    /// reads the others as they stand (a no-return beam stops at a wall a later scan saw, or
    /// one a scan put where it was not), so only one of all of them, reading the scans before
    /// alone, as the batch does, is exact.
    pub fn plan_exact(&mut self, geometry: &WindowGeometry) -> RebuildPlan {
        let now = self.now.clone();
        let moved_before = self.moved_before;
        self.plan_windows(&now, 0.0, geometry, moved_before)
    }

    fn plan_windows(
        &mut self,
        poses: &[Pose2],
        tolerance_m: f64,
        geometry: &WindowGeometry,
        every_window: bool,
    ) -> RebuildPlan {
        let mut plan = RebuildPlan::default();
        let mut moved = vec![false; self.len()];
        for (i, pose) in poses.iter().enumerate().take(self.len()) {
            self.now[i] = *pose;
            let Some(rect) = self.touched[i] else {
                continue;
            };
            let laser = self.frames[i].scan.robot_from_laser;
            let (was, is) = (self.placed[i].compose(&laser), pose.compose(&laser));
            let reach = reach_m(was.translation(), rect, geometry.cell_m());
            let turn = wrap_angle(is.theta - was.theta).abs();
            let by_m = [is.x - was.x, is.y - was.y];
            if by_m[0].hypot(by_m[1]) + turn * reach > tolerance_m {
                moved[i] = true;
                plan.moved += 1;
                // A cell moves by the laser's shift and at most its turn times its reach (a
                // chord is shorter than its arc), and a cell more for the rounding.
                let grown_m = turn * reach + geometry.cell_m();
                for r in [rect, shifted(rect, by_m, grown_m, geometry)] {
                    plan.windows.extend(geometry.windows_over(r));
                }
            }
        }
        if plan.moved == 0 && !every_window {
            return plan;
        }
        self.moved_before = true;
        if every_window {
            for &rect in self.touched.iter().flatten() {
                plan.windows.extend(geometry.windows_over(rect));
            }
        }
        for (j, touched) in self.touched.iter().enumerate() {
            let meets = touched
                .is_some_and(|r| (geometry.windows_over(r)).any(|key| plan.windows.contains(&key)));
            if meets {
                plan.scans.push((j, moved[j]));
            }
        }
        plan
    }

    /// The scans of `plan`, each at its pose now, to write again.
    pub fn scans_of<'a>(
        &'a self,
        plan: &'a RebuildPlan,
    ) -> impl Iterator<Item = (&'a Pose2, &'a LaserScan)> + 'a {
        (plan.scans.iter()).map(|&(j, _)| (&self.now[j], &self.frames[j].scan))
    }

    /// The moved scans of `plan`: each with the pose its cells were written at, its pose now.
    pub fn moved_of<'a>(
        &'a self,
        plan: &'a RebuildPlan,
    ) -> impl Iterator<Item = (&'a Pose2, &'a Pose2, &'a LaserScan)> + 'a {
        (plan.moved_scans()).map(|j| (&self.placed[j], &self.now[j], &self.frames[j].scan))
    }

    /// Records that the moved scans of `plan` were moved to their poses now, touching
    /// `touched` (one per moved scan): the others were not written.
    pub fn moved(&mut self, plan: &RebuildPlan, touched: &[Option<CellRect>]) {
        for (j, &rect) in plan.moved_scans().zip(touched) {
            self.placed[j] = self.now[j];
            self.touched[j] = rect;
        }
    }

    /// Records that the scans of `plan` were written at their poses now, touching `touched`
    /// (one per scan of the plan): a scan that moved has all its cells there now, its windows
    /// all rebuilt; one that did not keeps the pose it is measured from, and its cells lie
    /// where either pose put them.
    pub fn rebuilt(&mut self, plan: &RebuildPlan, touched: &[Option<CellRect>]) {
        for (&(j, moved), &rect) in plan.scans.iter().zip(touched) {
            if moved {
                self.placed[j] = self.now[j];
                self.touched[j] = rect;
            } else if let (Some(old), Some(new)) = (&mut self.touched[j], rect) {
                old.include(new.min);
                old.include(new.max);
            }
        }
    }
}

/// How far from `point` the farthest corner of the cells of `rect` (each `cell_m` wide) lies,
/// metres: no cell the scan touched is farther from its laser.
fn reach_m(point: [f64; 2], rect: CellRect, cell_m: f64) -> f64 {
    let dx = (point[0] - rect.min.x as f64 * cell_m)
        .abs()
        .max(((rect.max.x + 1) as f64 * cell_m - point[0]).abs());
    let dy = (point[1] - rect.min.y as f64 * cell_m)
        .abs()
        .max(((rect.max.y + 1) as f64 * cell_m - point[1]).abs());
    dx.hypot(dy)
}

/// `rect` moved by `by_m` and grown by `grown_m` on every side, in cells.
fn shifted(rect: CellRect, by_m: [f64; 2], grown_m: f64, geometry: &WindowGeometry) -> CellRect {
    let c = geometry.cell_m();
    let lo = |cell: i64, by: f64| ((cell as f64 * c + by - grown_m) / c).floor() as i64;
    let hi = |cell: i64, by: f64| (((cell + 1) as f64 * c + by + grown_m) / c).ceil() as i64 - 1;
    CellRect {
        min: CellIndex::new(lo(rect.min.x, by_m[0]), lo(rect.min.y, by_m[1])),
        max: CellIndex::new(hi(rect.max.x, by_m[0]), hi(rect.max.y, by_m[1])),
    }
}

/// The cells of each 8-connected group of `windows`, in order of the group's least key: one
/// patch of the skeleton per group, so that no patch checks its border against a neighbour
/// still to be redone.
pub(crate) fn window_groups(
    windows: &FastSet<WindowKey>,
    geometry: &WindowGeometry,
) -> Vec<CellRect> {
    let mut keys: Vec<WindowKey> = windows.iter().copied().collect();
    keys.sort_unstable();
    let mut seen = FastSet::default();
    let mut groups = Vec::new();
    for &start in &keys {
        if !seen.insert(start) {
            continue;
        }
        let mut rect = geometry.cells_of(start);
        let mut stack = vec![start];
        while let Some(key) = stack.pop() {
            let cells = geometry.cells_of(key);
            rect.include(cells.min);
            rect.include(cells.max);
            for (dx, dy) in (-1..=1).flat_map(|dx| (-1..=1).map(move |dy| (dx, dy))) {
                let next = WindowKey {
                    x: key.x + dx,
                    y: key.y + dy,
                };
                if windows.contains(&next) && seen.insert(next) {
                    stack.push(next);
                }
            }
        }
        groups.push(rect);
    }
    groups
}
