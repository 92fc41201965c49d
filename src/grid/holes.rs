//! Holes of the free space: what makes the skeleton's cycles.
//!
//! Free space is thinned as 8-connected cells, so its dual, the non-free cells (occupied or
//! unknown), is read 4-connected: a *hole* is a 4-connected component of non-free cells that
//! does not touch the raster's border (cells beyond it are unknown, so a component that reaches
//! it is the outside, not a hole). Each hole of a free component is one cycle of its skeleton.
//! An *artefact hole* holds no occupied cell: the laser never saw anything there, so the loop
//! around it is made by the sensor model (cells between two beams never crossed), not by the
//! building.

use serde::Serialize;

use crate::thinning::BitGrid;

/// The holes of a raster's free space.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Holes {
    pub total: usize,
    /// Holes holding at least one occupied cell: something was seen there.
    pub with_occupied: usize,
    /// Artefact holes: unknown cells only.
    pub unknown_only: usize,
}

impl Holes {
    /// The holes among `components`, by kind.
    fn count<'a>(components: impl Iterator<Item = &'a Component>) -> Self {
        components.fold(Self::default(), |mut found, c| {
            found.total += 1;
            if c.seen {
                found.with_occupied += 1;
            } else {
                found.unknown_only += 1;
            }
            found
        })
    }
}

/// The free-space stages before thinning, in cells: the opening's radius, and the largest hole
/// side each closing stage closes; `None` turns a stage off.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct HoleLimits {
    /// `open_free_space`: free space is opened by a square of `2·radius + 1` cells a side
    /// ([`super::open`]) before any hole is closed.
    pub open_radius: Option<usize>,
    /// Artefact holes (unknown cells only) whose bounding box is at most this many cells a side.
    pub unknown_only: Option<usize>,
    /// Holes holding an occupied cell (a chair leg, a stray hit, and the unknown cells behind
    /// it) whose bounding box is at most this many cells a side.
    pub with_occupied: Option<usize>,
}

/// A maximal run of non-free cells in one row: columns `start..end`.
#[derive(Clone, Copy, Debug)]
struct Run {
    row: usize,
    start: usize,
    end: usize,
}

/// One 4-connected component of non-free cells.
#[derive(Clone, Copy, Debug)]
struct Component {
    cols: (usize, usize),
    rows: (usize, usize),
    bounded: bool,
    seen: bool,
}

impl Component {
    fn side(&self) -> usize {
        (self.cols.1 - self.cols.0).max(self.rows.1 - self.rows.0) + 1
    }
}

/// The non-free cells of a raster as row runs, each with the component it belongs to.
/// Runs are linked through a union–find where they share a column with a run of the row
/// above, so the cost follows the number of runs, not of cells.
struct Labels {
    runs: Vec<Run>,
    parent: Vec<usize>,
}

impl Labels {
    fn of(free: &BitGrid) -> Self {
        let mut labels = Self {
            runs: Vec::new(),
            parent: Vec::new(),
        };
        let mut above = 0..0;
        for row in 0..free.height() {
            let first = labels.runs.len();
            push_non_free_runs(free, row, &mut labels.runs);
            labels.parent.extend(first..labels.runs.len());
            let here = first..labels.runs.len();
            let (mut i, mut j) = (above.start, here.start);
            while i < above.end && j < here.end {
                let (a, b) = (labels.runs[i], labels.runs[j]);
                if a.start < b.end && b.start < a.end {
                    labels.union(i, j);
                }
                if a.end <= b.end {
                    i += 1;
                } else {
                    j += 1;
                }
            }
            above = here;
        }
        labels
    }

    fn root(&mut self, mut i: usize) -> usize {
        while self.parent[i] != i {
            self.parent[i] = self.parent[self.parent[i]];
            i = self.parent[i];
        }
        i
    }

    fn union(&mut self, a: usize, b: usize) {
        let (a, b) = (self.root(a), self.root(b));
        // The lower index as root: components come out in the order of their first run.
        self.parent[a.max(b)] = a.min(b);
    }

    /// Each run's component index, and the components.
    fn components(&mut self, occupied: &BitGrid) -> (Vec<usize>, Vec<Component>) {
        let (width, height) = (occupied.width(), occupied.height());
        let mut index_of_root = vec![usize::MAX; self.runs.len()];
        let mut of_run = Vec::with_capacity(self.runs.len());
        let mut components: Vec<Component> = Vec::new();
        for i in 0..self.runs.len() {
            let run = self.runs[i];
            let root = self.root(i);
            if index_of_root[root] == usize::MAX {
                index_of_root[root] = components.len();
                components.push(Component {
                    cols: (run.start, run.end - 1),
                    rows: (run.row, run.row),
                    bounded: true,
                    seen: false,
                });
            }
            let c = &mut components[index_of_root[root]];
            c.cols = (c.cols.0.min(run.start), c.cols.1.max(run.end - 1));
            c.rows.1 = run.row;
            c.bounded &= run.start > 0 && run.end < width && run.row > 0 && run.row + 1 < height;
            c.seen |= any_set(occupied, run);
            of_run.push(index_of_root[root]);
        }
        (of_run, components)
    }
}

/// Appends the runs of clear cells of `free`'s `row`, left to right.
fn push_non_free_runs(free: &BitGrid, row: usize, runs: &mut Vec<Run>) {
    let width = free.width();
    let mut open: Option<usize> = None;
    for (w, &word) in free.row_words(row).iter().enumerate() {
        let base = 64 * w;
        let valid = (width - base).min(64);
        let mut non_free = !word
            & if valid == 64 {
                u64::MAX
            } else {
                (1 << valid) - 1
            };
        let mut at = 0;
        while at < valid {
            if open.is_none() {
                if non_free == 0 {
                    break;
                }
                let skip = non_free.trailing_zeros() as usize;
                at += skip;
                non_free >>= skip;
                open = Some(base + at);
            }
            let len = (!non_free).trailing_zeros() as usize;
            let len = len.min(valid - at);
            at += len;
            non_free = non_free.checked_shr(len as u32).unwrap_or(0);
            if at < valid {
                runs.push(Run {
                    row,
                    start: open.take().unwrap_or(base),
                    end: base + at,
                });
            }
        }
    }
    if let Some(start) = open {
        runs.push(Run {
            row,
            start,
            end: width,
        });
    }
}

/// Each word of `run`'s row that it covers, with the mask of its columns there.
fn run_words(run: Run) -> impl Iterator<Item = (usize, u64)> {
    (run.start / 64..=(run.end - 1) / 64).map(move |w| {
        let lo = run.start.max(64 * w) - 64 * w;
        let hi = (run.end - 1).min(64 * w + 63) - 64 * w;
        (w, (u64::MAX >> (63 - hi)) & (u64::MAX << lo))
    })
}

/// Whether `grid` has a set cell in `run`.
fn any_set(grid: &BitGrid, run: Run) -> bool {
    let words = grid.row_words(run.row);
    run_words(run).any(|(w, mask)| words[w] & mask != 0)
}

/// The holes of `free` (a cell is non-free where its bit is clear), with `occupied` telling
/// which non-free cells were seen. Both rasters have the same size.
pub fn holes(free: &BitGrid, occupied: &BitGrid) -> Holes {
    let (_, components) = Labels::of(free).components(occupied);
    Holes::count(components.iter().filter(|c| c.bounded))
}

/// Makes free every hole of `free` within `limits`, and returns how many of each kind it
/// closed. A hole is decided by its own cells alone, so a raster that holds a hole whole and
/// away from its border decides it as any larger raster would.
pub fn close_holes(free: &mut BitGrid, occupied: &BitGrid, limits: HoleLimits) -> Holes {
    let mut labels = Labels::of(free);
    let (of_run, components) = labels.components(occupied);
    let closes = |c: &Component| {
        let limit = if c.seen {
            limits.with_occupied
        } else {
            limits.unknown_only
        };
        c.bounded && limit.is_some_and(|side| c.side() <= side)
    };
    for (run, &component) in labels.runs.iter().zip(&of_run) {
        if closes(&components[component]) {
            let words = free.row_words_mut(run.row);
            for (w, mask) in run_words(*run) {
                words[w] |= mask;
            }
        }
    }
    Holes::count(components.iter().filter(|c| closes(c)))
}

/// The free-space stages in pipeline order on `free`, in place: the opening, then the hole
/// closings. Every path that thins a grid's free space (the mapper's regions, the batch,
/// `thinmap thin` and `thinmap graph` of a map.yaml) goes through here, so they all thin the
/// same cells. Returns the holes closed.
pub fn prepare_for_thinning(free: &mut BitGrid, occupied: &BitGrid, limits: HoleLimits) -> Holes {
    if let Some(radius) = limits.open_radius {
        *free = super::open(free, radius);
    }
    close_holes(free, occupied, limits)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// `.` free, `#` occupied, `?` unknown.
    fn holes_of(art: &str) -> Holes {
        holes(
            &BitGrid::from_ascii(art, "."),
            &BitGrid::from_ascii(art, "#"),
        )
    }

    #[test]
    fn a_pillar_in_a_room_is_a_hole_that_was_seen() {
        let art = "\
            ?????\n\
            ?...?\n\
            ?.#.?\n\
            ?...?\n\
            ?????\n";
        let found = holes_of(art);
        assert_eq!(
            found,
            Holes {
                total: 1,
                with_occupied: 1,
                unknown_only: 0
            }
        );
    }

    #[test]
    fn an_unseen_island_is_an_artefact_hole() {
        let art = "\
            ######\n\
            #....#\n\
            #.??.#\n\
            #....#\n\
            ######\n";
        let found = holes_of(art);
        assert_eq!((found.total, found.unknown_only), (1, 1));
    }

    #[test]
    fn what_reaches_the_border_is_the_outside() {
        let art = "\
            #..?..\n\
            #.??..\n\
            #.....\n";
        assert_eq!(holes_of(art).total, 0);
    }

    #[test]
    fn non_free_cells_touching_only_at_a_corner_are_two_holes() {
        // Free space is 8-connected, so it passes between two diagonal cells.
        let art = "\
            ......\n\
            .#....\n\
            ..?...\n\
            ......\n";
        let found = holes_of(art);
        assert_eq!(found.total, 2);
        assert_eq!(found.with_occupied, 1);
    }

    /// 8-connected components of the set cells, counted apart from the flood fill above.
    fn components_8(grid: &BitGrid) -> usize {
        let (w, h) = (grid.width(), grid.height());
        let mut label = vec![usize::MAX; w * h];
        let mut count = 0;
        for start in 0..w * h {
            if !grid.get(start % w, start / w) || label[start] != usize::MAX {
                continue;
            }
            let mut queue = std::collections::VecDeque::from([start]);
            label[start] = count;
            while let Some(i) = queue.pop_front() {
                let (c, r) = ((i % w) as isize, (i / w) as isize);
                for (dc, dr) in crate::geom::NEIGHBOURS {
                    let (nc, nr) = (c + dc as isize, r + dr as isize);
                    if nc >= 0 && nr >= 0 && (nc as usize) < w && (nr as usize) < h {
                        let j = nr as usize * w + nc as usize;
                        if grid.get(nc as usize, nr as usize) && label[j] == usize::MAX {
                            label[j] = count;
                            queue.push_back(j);
                        }
                    }
                }
            }
            count += 1;
        }
        count
    }

    /// The Euler number of the set cells with 8-connectivity, from 2 × 2 windows alone (Gray's
    /// bit quads, on the raster padded with clear cells): components minus holes.
    fn euler_8(grid: &BitGrid) -> i64 {
        let (w, h) = (grid.width() as isize, grid.height() as isize);
        let at = |c: isize, r: isize| c >= 0 && r >= 0 && c < w && r < h && grid.get_signed(c, r);
        let (mut q1, mut q3, mut qd) = (0i64, 0i64, 0i64);
        for r in -1..h {
            for c in -1..w {
                let quad = [at(c, r), at(c + 1, r), at(c, r + 1), at(c + 1, r + 1)];
                match quad.iter().filter(|&&b| b).count() {
                    1 => q1 += 1,
                    3 => q3 += 1,
                    2 if quad[0] == quad[3] => qd += 1,
                    _ => {}
                }
            }
        }
        (q1 - q3 - 2 * qd) / 4
    }

    #[test]
    fn a_stray_hit_closes_and_a_pillar_stays() {
        let art = "\
            ?????????????\n\
            ?...........?\n\
            ?.#....###..?\n\
            ?......###..?\n\
            ?..?...###..?\n\
            ?...........?\n\
            ?????????????\n";
        let mut free = BitGrid::from_ascii(art, ".");
        let occupied = BitGrid::from_ascii(art, "#");
        let limits = HoleLimits {
            unknown_only: Some(1),
            with_occupied: Some(2),
            open_radius: None,
        };
        let closed = close_holes(&mut free, &occupied, limits);
        assert_eq!((closed.with_occupied, closed.unknown_only), (1, 1));
        assert!(free.get(2, 2) && free.get(3, 4) && !free.get(7, 3));
        assert_eq!(holes(&free, &occupied).total, 1);
    }

    proptest! {
        /// Holes = 8-components of free space − its Euler number, which two independent counts
        /// give; artefact holes and seen holes part them.
        #[test]
        fn holes_are_components_less_the_euler_number(
            w in 1usize..14,
            h in 1usize..14,
            cells in proptest::collection::vec(0u8..3, 14 * 14),
        ) {
            let free = BitGrid::from_fn(w, h, |c, r| cells[r * 14 + c] == 0);
            let occupied = BitGrid::from_fn(w, h, |c, r| cells[r * 14 + c] == 1);
            let found = holes(&free, &occupied);
            prop_assert_eq!(found.total, found.with_occupied + found.unknown_only);
            let expected = components_8(&free) as i64 - euler_8(&free);
            prop_assert_eq!(found.total as i64, expected);
        }

        /// Closing removes exactly the holes it counts, of each kind, and only frees cells.
        #[test]
        fn closing_removes_the_holes_it_counts(
            w in 1usize..14,
            h in 1usize..14,
            cells in proptest::collection::vec(0u8..3, 14 * 14),
            unknown_only in proptest::option::of(1usize..6),
            with_occupied in proptest::option::of(1usize..6),
        ) {
            let free = BitGrid::from_fn(w, h, |c, r| cells[r * 14 + c] == 0);
            let occupied = BitGrid::from_fn(w, h, |c, r| cells[r * 14 + c] == 1);
            let limits = HoleLimits { unknown_only, with_occupied, open_radius: None };
            let mut closed_free = free.clone();
            let closed = close_holes(&mut closed_free, &occupied, limits);
            let (before, after) = (holes(&free, &occupied), holes(&closed_free, &occupied));
            prop_assert_eq!(after.with_occupied, before.with_occupied - closed.with_occupied);
            prop_assert_eq!(after.unknown_only, before.unknown_only - closed.unknown_only);
            for (c, r) in free.iter_ones() {
                prop_assert!(closed_free.get(c, r));
            }
            if unknown_only.is_none() && with_occupied.is_none() {
                prop_assert_eq!(&closed_free, &free);
            }
        }

        /// A crop decides the holes it holds as the whole raster does: beyond the largest
        /// closed side and the opening's reach (twice its radius) from the crop's border, both
        /// open and close the same cells (what lets the mapper run the stages in the region it
        /// thins).
        #[test]
        fn a_crop_prepares_what_the_whole_prepares_away_from_its_border(
            cells in proptest::collection::vec(0u8..3, 20 * 20),
            side in 1usize..4,
            radius in proptest::option::of(1usize..3),
            crop in (0usize..5, 0usize..5, 10usize..15, 10usize..15),
        ) {
            // Mostly free, so that the opening keeps some of it.
            let state = |c: usize, r: usize| cells[r * 20 + c] % 3;
            let whole_free = BitGrid::from_fn(20, 20, |c, r| state(c, r) != 1 || (c + r) % 2 == 0);
            let whole_occupied = BitGrid::from_fn(20, 20, |c, r| !whole_free.get(c, r) && state(c, r) == 1);
            let (x0, y0, cw, ch) = crop;
            let mut crop_free = BitGrid::from_fn(cw, ch, |c, r| whole_free.get(x0 + c, y0 + r));
            let crop_occupied = BitGrid::from_fn(cw, ch, |c, r| whole_occupied.get(x0 + c, y0 + r));
            let limits = HoleLimits {
                unknown_only: Some(side),
                with_occupied: Some(side),
                open_radius: radius,
            };
            let mut whole_prepared = whole_free.clone();
            prepare_for_thinning(&mut whole_prepared, &whole_occupied, limits);
            prepare_for_thinning(&mut crop_free, &crop_occupied, limits);
            let inset = side + 2 * radius.unwrap_or(0);
            for r in inset..ch.saturating_sub(inset) {
                for c in inset..cw.saturating_sub(inset) {
                    prop_assert_eq!(crop_free.get(c, r), whole_prepared.get(x0 + c, y0 + r), "({}, {})", c, r);
                }
            }
        }
    }
}
