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

/// The holes of `free` (a cell is non-free where its bit is clear), with `occupied` telling
/// which non-free cells were seen. Both rasters have the same size.
pub fn holes(free: &BitGrid, occupied: &BitGrid) -> Holes {
    let (width, height) = (free.width(), free.height());
    let mut visited = free.clone();
    let mut stack = Vec::new();
    let mut found = Holes::default();
    for start_row in 0..height {
        for start_col in 0..width {
            if visited.get(start_col, start_row) {
                continue;
            }
            visited.set(start_col, start_row, true);
            stack.push((start_col, start_row));
            let (mut bounded, mut seen) = (true, false);
            while let Some((col, row)) = stack.pop() {
                seen |= occupied.get(col, row);
                bounded &= col > 0 && row > 0 && col + 1 < width && row + 1 < height;
                let neighbours = [
                    (col.wrapping_sub(1), row),
                    (col + 1, row),
                    (col, row.wrapping_sub(1)),
                    (col, row + 1),
                ];
                for (c, r) in neighbours {
                    if c < width && r < height && !visited.get(c, r) {
                        visited.set(c, r, true);
                        stack.push((c, r));
                    }
                }
            }
            if bounded {
                found.total += 1;
                if seen {
                    found.with_occupied += 1;
                } else {
                    found.unknown_only += 1;
                }
            }
        }
    }
    found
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
    }
}
