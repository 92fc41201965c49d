//! Indents (the paper's Fig. 7): rectangular recesses in the corridor walls of rooms, of depths
//! drawn from the settings, away from doors and dividers.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::layout::{cm, Layout};
use super::plan::{Door, Indent, Room};
use super::settings::GenSettings;
use super::WALL_THICKNESS_M;

/// Free width of an indent, metres.
const WIDTH_RANGE_M: (f64, f64) = (0.4, 1.2);
/// An indent's outside keeps this far from dividers, doors' jambs and other indents (metres).
const CLEARANCE_M: f64 = 0.4;
/// The tour's lane runs along a room's middle: an indent keeps this far from it (metres).
const LANE_CLEARANCE_M: f64 = 0.8;
/// Tries per wanted indent before giving up on it.
const TRIES: usize = 8;

/// The indents of every room's corridor wall.
pub(super) fn place_indents(
    layout: &Layout,
    rooms: &[Room],
    room_bands: &[usize],
    doors: &[Door],
    s: &GenSettings,
    rng: &mut ChaCha8Rng,
) -> Vec<Indent> {
    let t = WALL_THICKNESS_M;
    let mut out = Vec::new();
    if s.indent_depths_m.is_empty() {
        return out;
    }
    for (room, &band) in rooms.iter().zip(room_bands) {
        let Some(band) = layout.bands.get(band) else {
            continue;
        };
        let lo = room.rect_m[0].max(band.span[0]) + CLEARANCE_M + t / 2.0;
        let hi = room.rect_m[2].min(band.span[1]) - CLEARANCE_M - t / 2.0;
        if hi <= lo {
            continue;
        }
        let max_depth = (room.rect_m[3] - room.rect_m[1]) / 2.0 - LANE_CLEARANCE_M;
        // Taken stretches along x: door gaps with their clearance, then accepted indents.
        let mut taken: Vec<[f64; 2]> = room
            .doors
            .iter()
            .filter_map(|&d| doors.get(d))
            .map(|d| {
                let half = d.width_m / 2.0 + CLEARANCE_M;
                [d.center_m[0] - half, d.center_m[0] + half]
            })
            .collect();
        let wanted = ((hi - lo) / s.indent_spacing_m + rng.random::<f64>()).floor() as usize;
        for _ in 0..wanted {
            for _ in 0..TRIES {
                let k = rng.random_range(0..s.indent_depths_m.len());
                let depth = s.indent_depths_m[k];
                let width = cm(rng.random_range(WIDTH_RANGE_M.0..=WIDTH_RANGE_M.1));
                let half_outside = width / 2.0 + t;
                if depth > max_depth || hi - lo < 2.0 * half_outside {
                    continue;
                }
                let x = cm(rng.random_range(lo + half_outside..=hi - half_outside));
                let stretch = [x - half_outside, x + half_outside];
                let clear = taken
                    .iter()
                    .all(|r| stretch[1] + CLEARANCE_M <= r[0] || stretch[0] - CLEARANCE_M >= r[1]);
                if !clear {
                    continue;
                }
                taken.push(stretch);
                out.push(Indent {
                    corridor: room.corridor,
                    mouth_center_m: [x, band.wall_y - band.side * t / 2.0],
                    depth_m: depth,
                    width_m: width,
                    into_wall: [0.0, band.side],
                });
                break;
            }
        }
    }
    out
}

/// The part of a room an indent takes: [min x, min y, max x, max y], walls included.
pub(super) fn indent_footprint(indent: &Indent) -> [f64; 4] {
    let t = WALL_THICKNESS_M;
    let [x, y_face] = indent.mouth_center_m;
    let side = indent.into_wall[1];
    let half = indent.width_m / 2.0 + t;
    let y_wall = y_face + side * t / 2.0;
    let y_far = y_wall + side * (indent.depth_m + t / 2.0);
    [x - half, y_wall.min(y_far), x + half, y_wall.max(y_far)]
}
