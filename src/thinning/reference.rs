//! Zhang-Suen thinning as the paper states it, cell by cell: the oracle for the fast version.

use super::BitGrid;

/// Thins the set cells of `grid` to a skeleton by the paper's two steps (conditions ①-④),
/// repeated until a full pass removes nothing.
///
/// Neighbours are numbered as in the paper's Fig. 2: p2 is the cell above (row − 1), then
/// clockwise p3 … p9. Each step first marks every cell that meets its conditions, then removes
/// them all at once, as Zhang and Suen (and OpenCV) do.
pub fn thin_reference(grid: &BitGrid) -> BitGrid {
    let mut grid = grid.clone();
    loop {
        let removed_1 = sub_iteration(&mut grid, Step::One);
        let removed_2 = sub_iteration(&mut grid, Step::Two);
        if removed_1 + removed_2 == 0 {
            return grid;
        }
    }
}

#[derive(Clone, Copy)]
enum Step {
    One,
    Two,
}

fn sub_iteration(grid: &mut BitGrid, step: Step) -> usize {
    let mut marked = Vec::new();
    for (col, row) in grid.iter_ones() {
        let (c, r) = (col as isize, row as isize);
        let p = |dc: isize, dr: isize| grid.get_signed(c + dc, r + dr) as u8;
        // p2 … p9, clockwise from north.
        let n = [
            p(0, -1),
            p(1, -1),
            p(1, 0),
            p(1, 1),
            p(0, 1),
            p(-1, 1),
            p(-1, 0),
            p(-1, -1),
        ];
        let [p2, _p3, p4, _p5, p6, _p7, p8, _p9] = n;
        let count: u8 = n.iter().sum();
        let transitions = (0..8).filter(|&i| n[i] == 0 && n[(i + 1) % 8] == 1).count();
        let (c3, c4) = match step {
            Step::One => (p2 * p4 * p6, p4 * p6 * p8),
            Step::Two => (p2 * p4 * p8, p2 * p6 * p8),
        };
        if (2..=6).contains(&count) && transitions == 1 && c3 == 0 && c4 == 0 {
            marked.push((col, row));
        }
    }
    for &(col, row) in &marked {
        grid.set(col, row, false);
    }
    marked.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thick_bar_thins_to_a_line() {
        // Checked against OpenCV's ximgproc::thinning: the asymmetric steps leave the line
        // one cell short on the right.
        let bar = BitGrid::from_ascii(
            "
            .........
            .#######.
            .#######.
            .#######.
            .........
            ",
            "#",
        );
        let skeleton = thin_reference(&bar);
        assert_eq!(
            skeleton.to_ascii('o', '.'),
            ".........\n.........\n..oooo...\n.........\n.........\n"
        );
    }

    #[test]
    fn two_by_two_square_vanishes() {
        let square = BitGrid::from_ascii("....\n.##.\n.##.\n....", "#");
        assert_eq!(thin_reference(&square).count_ones(), 0);
    }
}
