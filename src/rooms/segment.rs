//! Rooms: free space cut along the doors and labelled; regions smaller than a room given to the
//! rooms around them.

use std::collections::VecDeque;

use super::doors::distance;
use super::Door;
use crate::geom::RasterFrame;
use crate::grid::CellRay;
use crate::thinning::BitGrid;

/// A label a cell (image order): 0 for no room, else 1..=count, numbered in the order of each
/// room's first cell.
pub fn label_rooms(
    free: &BitGrid,
    doors: &[Door],
    frame: &RasterFrame,
    min_room_cells: usize,
) -> (Vec<u32>, usize) {
    let (w, h) = (frame.width, frame.height);
    let mut open = free.clone();
    for door in doors {
        let in_cells = |p: [f64; 2]| {
            [
                (p[0] - frame.origin_m[0]) / frame.resolution_m,
                (p[1] - frame.origin_m[1]) / frame.resolution_m,
            ]
        };
        for cell in CellRay::new(in_cells(door.ends_m[0]), in_cells(door.ends_m[1])) {
            let inside =
                cell.x >= 0 && cell.y >= 0 && (cell.x as usize) < w && (cell.y as usize) < h;
            if inside {
                open.set(cell.x as usize, h - 1 - cell.y as usize, false);
            }
        }
    }
    let (mut labels, count) = components(&open, w, h);
    let sizes = sizes_of(&labels, count);
    for l in labels.iter_mut() {
        if sizes[*l as usize] < min_room_cells {
            *l = 0;
        }
    }
    grow_into(&mut labels, free, w, h);
    // Free cells no room reached are a region with no room beside it: a room of its own if
    // it is a room's size, else none (a pixel left free inside drawn furniture).
    let mut rest = free.clone();
    for (i, &l) in labels.iter().enumerate() {
        if l != 0 {
            rest.set(i % w, i / w, false);
        }
    }
    let (extra, extra_count) = components(&rest, w, h);
    let extra_sizes = sizes_of(&extra, extra_count);
    let base = count as u32;
    for (l, e) in labels.iter_mut().zip(extra) {
        if e != 0 && extra_sizes[e as usize] >= min_room_cells {
            *l = base + e;
        }
    }
    renumber(&mut labels)
}

/// The cells of each label 0..=count.
fn sizes_of(labels: &[u32], count: usize) -> Vec<usize> {
    let mut sizes = vec![0usize; count + 1];
    for &l in labels {
        sizes[l as usize] += 1;
    }
    sizes
}

/// 4-connected components of `cells`, labelled from 1 in row-major order.
fn components(cells: &BitGrid, w: usize, h: usize) -> (Vec<u32>, usize) {
    let mut labels = vec![0u32; w * h];
    let mut next = 0;
    let mut stack = Vec::new();
    for (col, row) in cells.iter_ones() {
        if labels[row * w + col] != 0 {
            continue;
        }
        next += 1;
        labels[row * w + col] = next;
        stack.push((col, row));
        while let Some((c, r)) = stack.pop() {
            for (nc, nr) in around(c, r, w, h) {
                if cells.get(nc, nr) && labels[nr * w + nc] == 0 {
                    labels[nr * w + nc] = next;
                    stack.push((nc, nr));
                }
            }
        }
    }
    (labels, next as usize)
}

/// Breadth-first from every labelled cell at once into the free cells without a label.
fn grow_into(labels: &mut [u32], free: &BitGrid, w: usize, h: usize) {
    let mut queue: VecDeque<usize> = (0..labels.len()).filter(|&i| labels[i] != 0).collect();
    while let Some(i) = queue.pop_front() {
        for (nc, nr) in around(i % w, i / w, w, h) {
            let j = nr * w + nc;
            if free.get(nc, nr) && labels[j] == 0 {
                labels[j] = labels[i];
                queue.push_back(j);
            }
        }
    }
}

fn around(c: usize, r: usize, w: usize, h: usize) -> impl Iterator<Item = (usize, usize)> {
    [
        (c.wrapping_sub(1), r),
        (c + 1, r),
        (c, r.wrapping_sub(1)),
        (c, r + 1),
    ]
    .into_iter()
    .filter(move |&(nc, nr)| nc < w && nr < h)
}

/// Labels 1..=N in the order of their first cell.
fn renumber(labels: &mut [u32]) -> (Vec<u32>, usize) {
    let mut map = std::collections::BTreeMap::new();
    for l in labels.iter_mut().filter(|l| **l != 0) {
        let next = map.len() as u32 + 1;
        *l = *map.entry(*l).or_insert(next);
    }
    (labels.to_vec(), map.len())
}

/// The rooms either side of a door: along its normal from its middle, the label of the last
/// room cell before a wall, at most half the door's width out (and at least two cells), so
/// that a sliver between two cuts of one doorway reads as the rooms beyond it.
pub(super) fn door_sides(labels: &[u32], frame: &RasterFrame, door: &Door) -> [u32; 2] {
    let [a, b] = door.ends_m;
    let length = distance(a, b).max(1e-9);
    let normal = [-(b[1] - a[1]) / length, (b[0] - a[0]) / length];
    let steps = ((door.width_m / 2.0 / frame.resolution_m).round() as usize).max(2);
    let label_at = |sign: f64| {
        let mut found = 0;
        for k in 1..=steps {
            let out = sign * k as f64 * frame.resolution_m;
            let p = [
                door.at_m[0] + out * normal[0],
                door.at_m[1] + out * normal[1],
            ];
            match frame
                .cell_of_world(p)
                .map(|(c, r)| labels[r * frame.width + c])
            {
                Some(l) if l != 0 => found = l,
                _ => break,
            }
        }
        found
    };
    [label_at(-1.0), label_at(1.0)]
}
