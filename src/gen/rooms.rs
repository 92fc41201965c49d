//! Rooms along the bands, and their doors.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::layout::{cm, Layout};
use super::plan::{Door, Junction, JunctionKind, Room};
use super::settings::{GenSettings, MIN_ROOM_WIDTH_M};
use super::GenError;

/// Rooms are about this wide when the count is not given (metres).
const TARGET_ROOM_WIDTH_M: f64 = 5.0;
/// A door's jamb keeps this far from a divider's centre line (metres).
const JAMB_MARGIN_M: f64 = 0.5;
/// Rooms at least this wide may get a second door (metres).
const TWO_DOOR_WIDTH_M: f64 = 6.0;
/// Chance that such a room gets a second door.
const TWO_DOOR_CHANCE: f64 = 0.3;

/// How many rooms each band holds: as asked (spread over the bands by length) or ~5 m wide.
pub(super) fn room_counts(layout: &Layout, s: &GenSettings) -> Result<Vec<usize>, GenError> {
    let lengths: Vec<f64> = layout.bands.iter().map(|b| b.span[1] - b.span[0]).collect();
    let caps: Vec<usize> = lengths
        .iter()
        .map(|l| ((l / MIN_ROOM_WIDTH_M).floor() as usize).max(1))
        .collect();
    let Some(wanted) = s.rooms else {
        return Ok(lengths
            .iter()
            .zip(&caps)
            .map(|(l, &cap)| ((l / TARGET_ROOM_WIDTH_M).round() as usize).clamp(1, cap))
            .collect());
    };
    let (min, max) = (lengths.len(), caps.iter().sum::<usize>());
    if wanted < min || wanted > max {
        return Err(GenError::Rooms {
            rooms: wanted,
            min,
            max,
            width_m: s.width_m(),
            height_m: s.height_m(),
            min_room_width_m: MIN_ROOM_WIDTH_M,
        });
    }
    // Largest remainders: each band its share of `wanted` by length, within [1, cap].
    let total: f64 = lengths.iter().sum();
    let ideal: Vec<f64> = lengths.iter().map(|l| wanted as f64 * l / total).collect();
    let mut counts: Vec<usize> = ideal
        .iter()
        .zip(&caps)
        .map(|(i, &cap)| (i.floor() as usize).clamp(1, cap))
        .collect();
    while counts.iter().sum::<usize>() != wanted {
        let grow = counts.iter().sum::<usize>() < wanted;
        let pick = (0..counts.len())
            .filter(|&i| {
                if grow {
                    counts[i] < caps[i]
                } else {
                    counts[i] > 1
                }
            })
            .max_by(|&a, &b| {
                let key = |i: usize| {
                    let r = ideal[i] - counts[i] as f64;
                    if grow {
                        r
                    } else {
                        -r
                    }
                };
                key(a).total_cmp(&key(b)).then(b.cmp(&a))
            });
        match pick {
            Some(i) if grow => counts[i] += 1,
            Some(i) => counts[i] -= 1,
            // Unreachable: `wanted` lies within [bands, Σ caps].
            None => break,
        }
    }
    Ok(counts)
}

/// The rooms of every band with their doors, and the junctions the doors make.
pub(super) fn place_rooms(
    layout: &Layout,
    counts: &[usize],
    s: &GenSettings,
    rng: &mut ChaCha8Rng,
) -> Placed {
    let dw = s.door_width_m;
    let mut rooms = Vec::new();
    let mut room_bands = Vec::new();
    let mut doors = Vec::new();
    for (band_index, (band, &n)) in layout.bands.iter().zip(counts).enumerate() {
        let [a, b] = band.span;
        let weights: Vec<f64> = (0..n).map(|_| rng.random_range(0.75..1.25)).collect();
        let total: f64 = weights.iter().sum();
        let mut cuts = vec![a];
        let mut acc = 0.0;
        for wt in &weights[..n - 1] {
            acc += wt;
            cuts.push(cm(a + (b - a) * acc / total));
        }
        cuts.push(b);
        if cuts.windows(2).any(|p| p[1] - p[0] < MIN_ROOM_WIDTH_M) {
            cuts = (0..=n)
                .map(|i| cm(a + (b - a) * i as f64 / n as f64))
                .collect();
            cuts[n] = b;
        }
        let (y0, y1) = (band.wall_y.min(band.back_y), band.wall_y.max(band.back_y));
        for (i, pair) in cuts.windows(2).enumerate() {
            let (x0, x1) = (pair[0], pair[1]);
            // The first and last rooms of a full-width band reach the outer wall.
            let rx0 = if i == 0 { band.extent[0] } else { x0 };
            let rx1 = if i + 1 == n { band.extent[1] } else { x1 };
            let (lo, hi) = (x0 + JAMB_MARGIN_M + dw / 2.0, x1 - JAMB_MARGIN_M - dw / 2.0);
            let width = x1 - x0;
            let two = width >= TWO_DOOR_WIDTH_M && rng.random::<f64>() < TWO_DOOR_CHANCE;
            let xs = if two {
                vec![
                    cm(rng.random_range(lo..=x0 + width / 3.0)),
                    cm(rng.random_range(x1 - width / 3.0..=hi)),
                ]
            } else {
                vec![cm(rng.random_range(lo..=hi))]
            };
            let room = rooms.len();
            let ids = xs
                .iter()
                .map(|&x| {
                    doors.push(Door {
                        room,
                        corridor: band.corridor,
                        center_m: [x, band.wall_y],
                        width_m: dw,
                        into_room: [0.0, band.side],
                    });
                    doors.len() - 1
                })
                .collect();
            room_bands.push(band_index);
            rooms.push(Room {
                rect_m: [rx0, y0, rx1, y1],
                corridor: band.corridor,
                doors: ids,
            });
        }
    }
    ensure_a_loop(layout, &mut rooms, &mut doors, dw);
    let junctions = door_junctions(layout, &doors);
    Placed {
        rooms,
        room_bands,
        doors,
        junctions,
    }
}

/// Rooms, the band each lies in, doors and the doors' junctions.
pub(super) struct Placed {
    pub rooms: Vec<Room>,
    pub room_bands: Vec<usize>,
    pub doors: Vec<Door>,
    pub junctions: Vec<Junction>,
}

/// Where doors' branches leave their corridors' centre lines: degree 3, or 4 where doors on
/// opposite sides face each other within half a door's width (one crossing, not two close tees).
fn door_junctions(layout: &Layout, doors: &[Door]) -> Vec<Junction> {
    let mut order: Vec<&Door> = doors.iter().collect();
    order.sort_by(|a, b| {
        a.corridor
            .cmp(&b.corridor)
            .then(a.center_m[0].total_cmp(&b.center_m[0]))
    });
    let mut out: Vec<(usize, f64, Junction)> = Vec::new();
    for d in order {
        let x = d.center_m[0];
        if let Some((corridor, side, j)) = out.last_mut() {
            let facing = *corridor == d.corridor && *side != d.into_room[1];
            if facing && j.degree == 3 && (x - j.point_m[0]).abs() < d.width_m / 2.0 {
                j.point_m[0] = (j.point_m[0] + x) / 2.0;
                j.degree = 4;
                continue;
            }
        }
        let y = layout
            .corridors
            .get(d.corridor)
            .map_or(d.center_m[1], |c| c.centre_line_m[0][1]);
        out.push((
            d.corridor,
            d.into_room[1],
            Junction {
                point_m: [x, y],
                kind: JunctionKind::Door,
                degree: 3,
            },
        ));
    }
    out.into_iter().map(|(_, _, j)| j).collect()
}

/// Without a ring of corridors, the widest room that can take two doors gets a second one.
fn ensure_a_loop(layout: &Layout, rooms: &mut [Room], doors: &mut Vec<Door>, dw: f64) {
    if !layout.vertical.is_empty() || rooms.iter().any(|r| r.doors.len() > 1) {
        return;
    }
    let widest = rooms
        .iter()
        .enumerate()
        .max_by(|a, b| {
            let w = |r: &Room| r.rect_m[2] - r.rect_m[0];
            w(a.1).total_cmp(&w(b.1)).then(b.0.cmp(&a.0))
        })
        .map(|(i, _)| i);
    let Some(i) = widest else { return };
    let Some(&first) = rooms[i].doors.first() else {
        return;
    };
    let [x0, _, x1, _] = rooms[i].rect_m;
    let margin = JAMB_MARGIN_M + dw / 2.0;
    // Both doors move to the ends of the room, at least a door and a half apart.
    let (left, right) = (cm(x0 + margin), cm(x1 - margin));
    if right - left < 2.5 * dw {
        return;
    }
    doors[first].center_m[0] = left;
    let mut second = doors[first].clone();
    second.center_m[0] = right;
    doors.push(second);
    let id = doors.len() - 1;
    // Doors of a room are kept in x order, as the tour reads them.
    rooms[i].doors.push(id);
}
