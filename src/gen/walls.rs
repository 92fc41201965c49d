//! The walls of a floor: the outer ring, the corridor walls (broken by doors, bent by indents),
//! the walls of the blocks between corridors and the room dividers.
//!
//! Interior walls run along centre lines; where a wall ends on another it is carried on by half a
//! thickness so their union has clean right-angle corners. At doors it stops at the jamb, so the
//! gap is the door's width exactly.

use super::layout::{Band, Layout};
use super::plan::{Door, Indent, Room, Wall};
use super::{OUTER_WALL_THICKNESS_M, WALL_THICKNESS_M};

/// Every wall of the floor, in a fixed order: outer, corridor sides, blocks, dividers.
pub(super) fn build_walls(
    layout: &Layout,
    size_m: [f64; 2],
    rooms: &[Room],
    room_bands: &[usize],
    doors: &[Door],
    indents: &[Indent],
) -> Vec<Wall> {
    let [w, h] = size_m;
    let mut walls = vec![Wall {
        name: "outer".into(),
        points_m: vec![[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]],
        thickness_m: OUTER_WALL_THICKNESS_M,
        closed: true,
    }];
    for band in &layout.bands {
        corridor_side(&mut walls, band, doors, indents);
    }
    let t = WALL_THICKNESS_M;
    for (rect, back_y) in &layout.blocks {
        let [x0, y0, x1, y1] = *rect;
        walls.push(plain(vec![[x0, y0 - t / 2.0], [x0, y1 + t / 2.0]]));
        walls.push(plain(vec![[x1, y0 - t / 2.0], [x1, y1 + t / 2.0]]));
        walls.push(plain(vec![
            [x0 - t / 2.0, *back_y],
            [x1 + t / 2.0, *back_y],
        ]));
    }
    // A divider on the right of every room that has a neighbour in its band.
    for (i, room) in rooms.iter().enumerate() {
        let next_in_band = room_bands.get(i + 1) == room_bands.get(i);
        if i + 1 < rooms.len() && next_in_band {
            let [_, y0, x1, y1] = room.rect_m;
            walls.push(plain(vec![[x1, y0 - t / 2.0], [x1, y1 + t / 2.0]]));
        }
    }
    walls
}

/// An interior wall, unnamed, along `points_m`.
fn plain(points_m: Vec<[f64; 2]>) -> Wall {
    Wall {
        name: String::new(),
        points_m,
        thickness_m: WALL_THICKNESS_M,
        closed: false,
    }
}

/// The corridor-side wall of a band: a wall from door to door, bent around the indents between.
fn corridor_side(walls: &mut Vec<Wall>, band: &Band, doors: &[Door], indents: &[Indent]) {
    let t = WALL_THICKNESS_M;
    let (y, side) = (band.wall_y, band.side);
    let within = |x: f64| x > band.extent[0] && x < band.extent[1];
    let on_wall = |v: f64| (v - y).abs() < 1e-9;
    // Doors and indents along this wall, in x order: (x, Some(door) | None for an indent).
    let mut features: Vec<(f64, Option<&Door>, Option<&Indent>)> = doors
        .iter()
        .filter(|d| on_wall(d.center_m[1]) && d.into_room[1] == side && within(d.center_m[0]))
        .map(|d| (d.center_m[0], Some(d), None))
        .chain(
            indents
                .iter()
                .filter(|i| {
                    i.into_wall[1] == side
                        && on_wall(i.mouth_center_m[1] + side * t / 2.0)
                        && within(i.mouth_center_m[0])
                })
                .map(|i| (i.mouth_center_m[0], None, Some(i))),
        )
        .collect();
    features.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut points = vec![[band.extent[0] - t / 2.0, y]];
    for (x, door, indent) in features {
        if let Some(d) = door {
            points.push([x - d.width_m / 2.0, y]);
            walls.push(plain(std::mem::take(&mut points)));
            points.push([x + d.width_m / 2.0, y]);
        } else if let Some(i) = indent {
            let half = i.width_m / 2.0 + t / 2.0;
            let far = y + side * i.depth_m;
            points.extend([
                [x - half, y],
                [x - half, far],
                [x + half, far],
                [x + half, y],
            ]);
        }
    }
    points.push([band.extent[1] + t / 2.0, y]);
    walls.push(plain(points));
}
