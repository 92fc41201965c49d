//! The tour: from the start on the first corridor's centre line, along every horizontal
//! corridor in turn (a snake, changing corridors by the vertical ones at the ends), into every
//! room through a door, along the room's middle and out again.

use super::layout::Layout;
use super::plan::{Door, Room};

/// How far short of a room's end wall its lane stops (metres).
const LANE_END_M: f64 = 1.0;

/// The start pose, the waypoints, each room's first waypoint and each room's own path (the
/// segments inside it, from its corridor's centre line on), for the furniture to keep clear of.
pub(super) struct Tour {
    pub start: [f64; 3],
    pub waypoints: Vec<[f64; 2]>,
    pub room_visits: Vec<usize>,
    pub room_paths: Vec<Vec<[[f64; 2]; 2]>>,
}

impl Tour {
    fn push(&mut self, p: [f64; 2]) {
        let last = self
            .waypoints
            .last()
            .copied()
            .unwrap_or([self.start[0], self.start[1]]);
        if last != p {
            self.waypoints.push(p);
        }
    }

    /// Into room `i` by the door at `entry` from the centre line at `yc`, along its middle and out
    /// by the door at `exit` (or, with one door, to the far end of its lane and back).
    fn visit(&mut self, i: usize, r: &Room, entry: f64, exit: f64, yc: f64) {
        let ym = (r.rect_m[1] + r.rect_m[3]) / 2.0;
        self.push([entry, yc]);
        self.push([entry, ym]);
        self.room_visits[i] = self.waypoints.len() - 1;
        let mut path = vec![[[entry, yc], [entry, ym]]];
        if exit != entry {
            self.push([exit, ym]);
            self.push([exit, yc]);
            path.push([[entry, ym], [exit, ym]]);
            path.push([[exit, ym], [exit, yc]]);
        } else {
            let (x0, x1) = (r.rect_m[0] + LANE_END_M, r.rect_m[2] - LANE_END_M);
            let far = if entry - x0 > x1 - entry { x0 } else { x1 };
            if (far - entry).abs() > 0.3 {
                self.push([far, ym]);
                self.push([entry, ym]);
                path.push([[entry, ym], [far, ym]]);
            }
            self.push([entry, yc]);
        }
        self.room_paths[i] = path;
    }
}

/// The tour of the floor: along each horizontal corridor in turn (every other one backwards),
/// visiting its rooms in the order of travel.
pub(super) fn build_tour(
    layout: &Layout,
    size_m: [f64; 2],
    corridor_width_m: f64,
    rooms: &[Room],
    doors: &[Door],
) -> Tour {
    let c = corridor_width_m;
    let centre_y = |k: usize| {
        layout
            .horizontal
            .get(k)
            .and_then(|&i| layout.corridors.get(i))
            .map_or(0.0, |cor| cor.centre_line_m[0][1])
    };
    let mut tour = Tour {
        start: [c / 2.0, centre_y(0), 0.0],
        waypoints: Vec::new(),
        room_visits: vec![0; rooms.len()],
        room_paths: vec![Vec::new(); rooms.len()],
    };
    for (k, &corridor) in layout.horizontal.iter().enumerate() {
        let dir = if k % 2 == 0 { 1.0 } else { -1.0 };
        let yc = centre_y(k);
        for (i, entry, exit) in visits_along(corridor, dir, rooms, doors) {
            tour.visit(i, &rooms[i], entry, exit, yc);
        }
        if k + 1 < layout.horizontal.len() {
            let x_end = if dir > 0.0 {
                size_m[0] - c / 2.0
            } else {
                c / 2.0
            };
            tour.push([x_end, yc]);
            tour.push([x_end, centre_y(k + 1)]);
        }
    }
    tour
}

/// The rooms on `corridor` with their entry and exit doors' x, in the order of travel (`dir`
/// +1 along x, -1 against).
fn visits_along(
    corridor: usize,
    dir: f64,
    rooms: &[Room],
    doors: &[Door],
) -> Vec<(usize, f64, f64)> {
    let door_x = |d: usize| doors.get(d).map_or(0.0, |d| d.center_m[0]);
    let mut visits: Vec<(usize, f64, f64)> = rooms
        .iter()
        .enumerate()
        .filter(|(_, r)| r.corridor == corridor && !r.doors.is_empty())
        .map(|(i, r)| {
            let xs: Vec<f64> = r.doors.iter().map(|&d| door_x(d)).collect();
            let (lo, hi) = xs
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            if dir > 0.0 {
                (i, lo, hi)
            } else {
                (i, hi, lo)
            }
        })
        .collect();
    visits.sort_by(|a, b| (dir * a.1).total_cmp(&(dir * b.1)).then(a.0.cmp(&b.0)));
    visits
}
