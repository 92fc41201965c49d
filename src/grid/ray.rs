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
    /// Segment parameter (0 at `start`, 1 at `end`) of the next cell boundary on each axis.
    t_next: [f64; 2],
    /// Parameter advance per cell on each axis.
    t_delta: [f64; 2],
    done: bool,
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
            done: false,
        };
        for axis in 0..2 {
            let first = start[axis].floor();
            let last = end[axis].floor();
            let delta = end[axis] - start[axis];
            ray.cell[axis] = first as i64;
            ray.remaining[axis] = (last as i64).abs_diff(first as i64);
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

    /// Cells still to come, including the current one.
    pub fn len(&self) -> usize {
        if self.done {
            0
        } else {
            (self.remaining[0] + self.remaining[1] + 1) as usize
        }
    }

    pub fn is_empty(&self) -> bool {
        self.done
    }
}

impl Iterator for CellRay {
    type Item = CellIndex;

    #[inline]
    fn next(&mut self) -> Option<CellIndex> {
        if self.done {
            return None;
        }
        let current = CellIndex::new(self.cell[0], self.cell[1]);
        let axis = match self.remaining {
            [0, 0] => {
                self.done = true;
                return Some(current);
            }
            [0, _] => 1,
            [_, 0] => 0,
            // Ties (a corner) step x first.
            _ => usize::from(self.t_next[1] < self.t_next[0]),
        };
        self.cell[axis] += self.step[axis];
        self.remaining[axis] -= 1;
        self.t_next[axis] += self.t_delta[axis];
        Some(current)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        (self.len(), Some(self.len()))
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

    #[test]
    fn a_point_is_one_cell() {
        assert_eq!(cells([-0.5, 2.25], [-0.5, 2.25]), vec![(-1, 2)]);
        assert_eq!(CellRay::new([0.1, 0.1], [0.9, 0.2]).len(), 1);
    }
}
