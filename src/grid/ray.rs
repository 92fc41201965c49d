use super::CellIndex;

/// The cells a segment passes through, in order, by exact grid traversal (Amanatides & Woo, 1987).
///
/// Coordinates are in cells: cell `(i, j)` covers `[i, i+1) × [j, j+1)`. The walk starts in the
/// cell containing `start`, ends in the cell containing `end`, and steps one axis at a time, so
/// consecutive cells share an edge. It visits every cell whose interior the segment crosses, and
/// only cells the closed segment touches: where it passes exactly through a corner it steps x
/// first, and a segment lying exactly on a cell edge walks the cells above or right of it (the
/// cells its points belong to).
///
/// The number of steps on each axis is fixed up front from the two end cells, so rounding in the
/// crossing parameters can change the order of steps near a corner but never where the walk ends.
#[derive(Clone, Debug)]
pub struct CellRay {
    cell: [i64; 2],
    step: [i64; 2],
    /// Steps left on each axis.
    remaining: [u64; 2],
    /// Segment parameter (0 at `start`, 1 at `end`) of the next cell boundary on each axis;
    /// infinite once an axis has no steps left, so the other one is taken.
    t_next: [f64; 2],
    /// Parameter advance per cell on each axis.
    t_delta: [f64; 2],
    /// Cells still to come, including the current one.
    left: u64,
}

impl CellRay {
    /// `start` and `end` must be finite, well inside the i64 range.
    pub fn new(start: [f64; 2], end: [f64; 2]) -> Self {
        let mut ray = Self {
            cell: [0; 2],
            step: [0; 2],
            remaining: [0; 2],
            t_next: [f64::INFINITY; 2],
            t_delta: [f64::INFINITY; 2],
            left: 1,
        };
        for axis in 0..2 {
            let first = start[axis].floor();
            let last = end[axis].floor();
            let delta = end[axis] - start[axis];
            ray.cell[axis] = first as i64;
            ray.remaining[axis] = (last as i64).abs_diff(first as i64);
            ray.left += ray.remaining[axis];
            if last > first {
                ray.step[axis] = 1;
                ray.t_delta[axis] = 1.0 / delta;
                ray.t_next[axis] = (first + 1.0 - start[axis]) / delta;
            } else if last < first {
                ray.step[axis] = -1;
                ray.t_delta[axis] = -1.0 / delta;
                ray.t_next[axis] = (start[axis] - first) / -delta;
            }
        }
        ray
    }

    /// The cell the walk is in now (the first cell before any step).
    pub fn cell(&self) -> CellIndex {
        CellIndex::new(self.cell[0], self.cell[1])
    }

    /// Steps to the next cell; returns the axis stepped (0 = x, 1 = y). Call only while cells
    /// are left after the current one. The choice of axis is a comparison, not a branch: for
    /// beams at a slant it would be mispredicted half the time.
    #[inline]
    fn advance(&mut self) -> usize {
        // Ties (a corner) step x first.
        let axis = usize::from(self.t_next[1] < self.t_next[0]);
        self.cell[axis] += self.step[axis];
        self.remaining[axis] -= 1;
        self.t_next[axis] = if self.remaining[axis] == 0 {
            f64::INFINITY
        } else {
            self.t_next[axis] + self.t_delta[axis]
        };
        self.left -= 1;
        axis
    }

    /// Visits the walk as offsets into a row-major raster in which the first cell is at `first`
    /// and a step of +1 along x or y moves the offset by `strides[0]` or `strides[1]`; returns
    /// the last offset. The caller keeps every cell of the walk inside the raster.
    #[inline]
    pub(crate) fn walk_offsets(
        self,
        first: usize,
        strides: [isize; 2],
        mut visit: impl FnMut(usize),
    ) -> usize {
        // The same walk as `advance`, in scalars and selects, without tracking the cell.
        let [d0, d1] = [
            strides[0] * self.step[0] as isize,
            strides[1] * self.step[1] as isize,
        ];
        let [mut t0, mut t1] = self.t_next;
        let [dt0, dt1] = self.t_delta;
        let [mut r0, mut r1] = self.remaining;
        let mut offset = first;
        visit(offset);
        for _ in 1..self.left {
            let step_y = t1 < t0;
            offset = offset.wrapping_add_signed(if step_y { d1 } else { d0 });
            r0 -= u64::from(!step_y);
            r1 -= u64::from(step_y);
            let next0 = if r0 == 0 { f64::INFINITY } else { t0 + dt0 };
            let next1 = if r1 == 0 { f64::INFINITY } else { t1 + dt1 };
            t0 = if step_y { t0 } else { next0 };
            t1 = if step_y { next1 } else { t1 };
            visit(offset);
        }
        offset
    }
}

impl Iterator for CellRay {
    type Item = CellIndex;

    #[inline]
    fn next(&mut self) -> Option<CellIndex> {
        match self.left {
            0 => None,
            1 => {
                self.left = 0;
                Some(self.cell())
            }
            _ => {
                let current = self.cell();
                self.advance();
                Some(current)
            }
        }
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        (self.left as usize, Some(self.left as usize))
    }
}

impl ExactSizeIterator for CellRay {}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(start: [f64; 2], end: [f64; 2]) -> Vec<(i64, i64)> {
        CellRay::new(start, end).map(|c| (c.x, c.y)).collect()
    }

    #[test]
    fn walks_a_shallow_segment_to_an_edge() {
        // Ends exactly on the edge y = 2: the end cell is the one above it.
        assert_eq!(
            cells([0.5, 0.5], [3.5, 2.0]),
            vec![(0, 0), (1, 0), (1, 1), (2, 1), (3, 1), (3, 2)]
        );
    }

    #[test]
    fn corner_crossings_step_x_first() {
        assert_eq!(cells([0.5, 0.5], [1.5, 1.5]), vec![(0, 0), (1, 0), (1, 1)]);
        assert_eq!(
            cells([0.0, 0.0], [-2.0, -2.0]),
            vec![(0, 0), (-1, 0), (-1, -1), (-2, -1), (-2, -2)]
        );
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        /// The scalar walk insertion uses visits the cells the iterator yields.
        #[test]
        fn offsets_follow_the_cells(
            start in (0.0f64..1.0, 0.0f64..1.0),
            end in (-40i32..40, -40i32..40, 0u8..5),
        ) {
            // Ends on quarter cells half of the time, to hit edges and corners.
            let quarter = end.2 < 2;
            let end = if quarter {
                [f64::from(end.0) / 4.0, f64::from(end.1) / 4.0]
            } else {
                [f64::from(end.0) + 0.37, f64::from(end.1) - 0.61]
            };
            let start = [start.0, start.1];
            let (width, first) = (100i64, 50 * 100 + 50);
            let mut offsets = Vec::new();
            let last = CellRay::new(start, end)
                .walk_offsets(first as usize, [1, width as isize], |o| offsets.push(o));
            let expected: Vec<usize> = CellRay::new(start, end)
                .map(|c| (first + c.y * width + c.x) as usize)
                .collect();
            proptest::prop_assert_eq!(Some(&last), expected.last());
            proptest::prop_assert_eq!(offsets, expected);
        }
    }

    #[test]
    fn a_point_is_one_cell() {
        assert_eq!(cells([-0.5, 2.25], [-0.5, 2.25]), vec![(-1, 2)]);
        assert_eq!(CellRay::new([0.1, 0.1], [0.9, 0.2]).len(), 1);
        assert_eq!(CellRay::new([0.5, 0.5], [3.5, 2.0]).len(), 6);
    }
}
