//! The optima a graph's routes are measured against, on the drivable cells: A* with eight
//! neighbours (no corner cut past a blocked cell), and Lazy Theta* (Nash, Koenig and Tovey
//! 2010), any-angle, so that a ratio is not flattered by the grid's zig-zags.

use std::collections::BinaryHeap;

use super::{NavSpace, Queued};

/// Which grid search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GridSearchKind {
    AStar,
    ThetaStar,
}

/// A shortest path on the grid: length (m) and the cells expanded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GridPath {
    pub length_m: f64,
    pub expanded: usize,
}

/// Scratch space for repeated searches on one map: nothing is cleared between queries, a
/// generation stamp says which entries are current.
pub struct GridSearch<'a> {
    space: &'a NavSpace,
    cost: Vec<f64>,
    parent: Vec<u32>,
    stamp: Vec<u32>,
    closed: Vec<u32>,
    generation: u32,
    /// 4-connected components of the drivable cells (0 = not drivable): the reachable pairs.
    component: Vec<u32>,
}

impl<'a> GridSearch<'a> {
    pub fn new(space: &'a NavSpace) -> Self {
        let cells = space.frame().width * space.frame().height;
        Self {
            component: components(space),
            space,
            cost: vec![0.0; cells],
            parent: vec![0; cells],
            stamp: vec![0; cells],
            closed: vec![0; cells],
            generation: 0,
        }
    }

    /// Whether a robot at one drivable cell can drive to the other.
    pub fn connected(&self, a: (usize, usize), b: (usize, usize)) -> bool {
        let w = self.space.frame().width;
        let (ca, cb) = (self.component[a.1 * w + a.0], self.component[b.1 * w + b.0]);
        ca != 0 && ca == cb
    }

    /// The shortest path between two cells' centres; `None` if either is not drivable or they
    /// are not connected.
    pub fn shortest(
        &mut self,
        kind: GridSearchKind,
        from: (usize, usize),
        to: (usize, usize),
    ) -> Option<GridPath> {
        if !self.connected(from, to) {
            return None;
        }
        self.generation += 1;
        let w = self.space.frame().width;
        let (start, goal) = (from.1 * w + from.0, to.1 * w + to.0);
        let res = self.space.frame().resolution_m;
        let heuristic = |i: usize| octile_or_euclid(kind, i, goal, w) * res;
        self.open(start, 0.0, start);
        let mut queue = BinaryHeap::new();
        queue.push(Queued(heuristic(start), start));
        let mut expanded = 0;
        while let Some(Queued(_, i)) = queue.pop() {
            if self.closed[i] == self.generation {
                continue;
            }
            if kind == GridSearchKind::ThetaStar {
                self.settle_lazily(i, w);
            }
            if i == goal {
                return Some(GridPath {
                    length_m: self.cost[i] * res,
                    expanded,
                });
            }
            self.closed[i] = self.generation;
            expanded += 1;
            let mut around = [(0, 0.0); 8];
            let mut count = 0;
            for neighbour in self.neighbours(i, w) {
                around[count] = neighbour;
                count += 1;
            }
            for &(j, step) in &around[..count] {
                if self.closed[j] == self.generation {
                    continue;
                }
                // Lazy Theta*: assume the parent sees j; checked when j is expanded.
                let (base, via) = match kind {
                    GridSearchKind::AStar => (i, i),
                    GridSearchKind::ThetaStar => (self.parent[i] as usize, self.parent[i] as usize),
                };
                let reached = match kind {
                    GridSearchKind::AStar => self.cost[i] + step,
                    GridSearchKind::ThetaStar => self.cost[base] + cells_apart(base, j, w),
                };
                if self.stamp[j] != self.generation || reached < self.cost[j] {
                    self.open(j, reached, via);
                    queue.push(Queued(reached + heuristic(j), j));
                }
            }
        }
        None
    }

    fn open(&mut self, i: usize, cost: f64, parent: usize) {
        self.stamp[i] = self.generation;
        self.cost[i] = cost;
        self.parent[i] = parent as u32;
    }

    /// Lazy Theta*'s check: if the parent does not see the cell, the best expanded neighbour
    /// becomes its parent.
    fn settle_lazily(&mut self, i: usize, w: usize) {
        let parent = self.parent[i] as usize;
        if parent == i || self.sees_cells(parent, i, w) {
            return;
        }
        let mut best = (f64::INFINITY, parent);
        for (j, step) in self.neighbours(i, w) {
            if self.closed[j] == self.generation && self.cost[j] + step < best.0 {
                best = (self.cost[j] + step, j);
            }
        }
        self.cost[i] = best.0;
        self.parent[i] = best.1 as u32;
    }

    fn sees_cells(&self, a: usize, b: usize, w: usize) -> bool {
        let f = self.space.frame();
        let centre = |i: usize| f.cell_center_in_world(i % w, i / w);
        self.space.sees(centre(a), centre(b))
    }

    /// Drivable neighbours and the step's length in cells; a diagonal needs both cells beside it.
    fn neighbours(&self, i: usize, w: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let h = self.space.frame().height;
        let (col, row) = ((i % w) as isize, (i / w) as isize);
        let drivable = self.space.drivable();
        let ok = move |c: isize, r: isize| {
            c >= 0 && r >= 0 && (c as usize) < w && (r as usize) < h && drivable.get_signed(c, r)
        };
        const STEPS: [(isize, isize); 8] = [
            (1, 0),
            (-1, 0),
            (0, 1),
            (0, -1),
            (1, 1),
            (1, -1),
            (-1, 1),
            (-1, -1),
        ];
        STEPS.into_iter().filter_map(move |(dc, dr)| {
            let (c, r) = (col + dc, row + dr);
            let diagonal = dc != 0 && dr != 0;
            let clear = ok(c, r) && (!diagonal || (ok(col + dc, row) && ok(col, row + dr)));
            clear.then(|| {
                let step = if diagonal {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                };
                (r as usize * w + c as usize, step)
            })
        })
    }
}

fn cells_apart(a: usize, b: usize, w: usize) -> f64 {
    let (dc, dr) = (
        (a % w).abs_diff(b % w) as f64,
        (a / w).abs_diff(b / w) as f64,
    );
    dc.hypot(dr)
}

/// A*'s octile distance (exact on an empty 8-neighbour grid) or Theta*'s straight line.
fn octile_or_euclid(kind: GridSearchKind, a: usize, b: usize, w: usize) -> f64 {
    let (dc, dr) = (
        (a % w).abs_diff(b % w) as f64,
        (a / w).abs_diff(b / w) as f64,
    );
    match kind {
        GridSearchKind::AStar => dc.max(dr) + (std::f64::consts::SQRT_2 - 1.0) * dc.min(dr),
        GridSearchKind::ThetaStar => dc.hypot(dr),
    }
}

/// 4-connected components of the drivable cells, labelled from 1.
fn components(space: &NavSpace) -> Vec<u32> {
    let (w, h) = (space.frame().width, space.frame().height);
    let drivable = space.drivable();
    let mut label = vec![0u32; w * h];
    let mut next = 0;
    let mut stack = Vec::new();
    for (col, row) in drivable.iter_ones() {
        if label[row * w + col] != 0 {
            continue;
        }
        next += 1;
        label[row * w + col] = next;
        stack.push((col, row));
        while let Some((c, r)) = stack.pop() {
            let around = [
                (c.wrapping_sub(1), r),
                (c + 1, r),
                (c, r.wrapping_sub(1)),
                (c, r + 1),
            ];
            for (nc, nr) in around {
                if nc < w && nr < h && drivable.get(nc, nr) && label[nr * w + nc] == 0 {
                    label[nr * w + nc] = next;
                    stack.push((nc, nr));
                }
            }
        }
    }
    label
}
