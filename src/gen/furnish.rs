//! Furniture (axis-aligned boxes) and pillars (discs) in the rooms, clear of the tour, the walls,
//! the indents and each other, so the free space between them is at least a robot wide.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::indent::indent_footprint;
use super::layout::cm;
use super::plan::{Furniture, Indent, Pillar, Room};
use super::OUTER_WALL_THICKNESS_M;

/// Free gap kept between furniture and walls, indents and other furniture (metres).
const GAP_M: f64 = 0.5;
/// Free gap kept between furniture and the tour's segments (metres): half the robot's diagonal
/// and room for the follower's overshoot at turns.
const TOUR_GAP_M: f64 = 0.7;
/// Floor area per piece of furniture (square metres).
const AREA_PER_PIECE_M2: f64 = 12.0;
const MAX_PIECES: usize = 5;
/// Rooms at least this large may have a pillar (square metres).
const PILLAR_AREA_M2: f64 = 25.0;
const TRIES: usize = 20;

/// A kind of furniture: its name and the ranges of its two sides (metres).
struct Kind {
    name: &'static str,
    long_m: (f64, f64),
    short_m: (f64, f64),
}

const KINDS: [Kind; 3] = [
    Kind {
        name: "desk",
        long_m: (1.2, 1.8),
        short_m: (0.6, 0.8),
    },
    Kind {
        name: "cabinet",
        long_m: (0.8, 1.4),
        short_m: (0.4, 0.6),
    },
    Kind {
        name: "table",
        long_m: (0.8, 1.2),
        short_m: (0.8, 1.2),
    },
];

fn overlaps(a: [f64; 4], b: [f64; 4], gap: f64) -> bool {
    a[0] - gap < b[2] && b[0] < a[2] + gap && a[1] - gap < b[3] && b[1] < a[3] + gap
}

/// Furniture and pillars of every room.
pub(super) fn furnish(
    rooms: &[Room],
    room_paths: &[Vec<[[f64; 2]; 2]>],
    indents: &[Indent],
    rng: &mut ChaCha8Rng,
) -> (Vec<Furniture>, Vec<Pillar>) {
    let mut furniture = Vec::new();
    let mut pillars = Vec::new();
    let footprints: Vec<[f64; 4]> = indents.iter().map(indent_footprint).collect();
    for (r, room) in rooms.iter().enumerate() {
        let Some(mut space) = RoomSpace::of(room, room_paths.get(r), &footprints) else {
            continue;
        };
        let [x0, y0, x1, y1] = room.rect_m;
        let area = (x1 - x0) * (y1 - y0);
        let pieces = ((area / AREA_PER_PIECE_M2) as usize).min(MAX_PIECES);
        for piece in 0..pieces {
            furniture.extend(space.furniture(r, piece, rng));
        }
        if area >= PILLAR_AREA_M2 && rng.random::<f64>() < 0.5 {
            pillars.extend(space.pillar(r, rng));
        }
    }
    (furniture, pillars)
}

/// Where a room can still take furniture: inside its walls with a gap, off its tour and clear
/// of what it holds (indents, placed pieces).
struct RoomSpace {
    /// The room's inside less the gap to the walls: `[x0, y0, x1, y1]` (metres).
    inner_m: [f64; 4],
    /// Bounding boxes of the tour's segments through the room.
    path_m: Vec<[f64; 4]>,
    /// Boxes already taken.
    taken_m: Vec<[f64; 4]>,
}

impl RoomSpace {
    /// The room's space, or `None` when the gaps leave it none.
    fn of(room: &Room, path: Option<&Vec<[[f64; 2]; 2]>>, footprints: &[[f64; 4]]) -> Option<Self> {
        // Wall faces are at most the outer wall's half thickness inside the centre lines.
        let inset = OUTER_WALL_THICKNESS_M / 2.0 + GAP_M;
        let [x0, y0, x1, y1] = room.rect_m;
        let inner = [x0 + inset, y0 + inset, x1 - inset, y1 - inset];
        if inner[2] <= inner[0] || inner[3] <= inner[1] {
            return None;
        }
        let taken_m: Vec<[f64; 4]> = footprints
            .iter()
            .copied()
            .filter(|f| overlaps(*f, room.rect_m, 0.0))
            .collect();
        let path_m: Vec<[f64; 4]> = path.map_or(Vec::new(), |p| {
            p.iter()
                .map(|[a, b]| {
                    [
                        a[0].min(b[0]),
                        a[1].min(b[1]),
                        a[0].max(b[0]),
                        a[1].max(b[1]),
                    ]
                })
                .collect()
        });
        Some(Self {
            inner_m: inner,
            path_m,
            taken_m,
        })
    }

    /// Whether `rect` lies inside, clear of the tour and of what is taken.
    fn free(&self, rect: [f64; 4]) -> bool {
        let inner = self.inner_m;
        rect[0] >= inner[0]
            && rect[1] >= inner[1]
            && rect[2] <= inner[2]
            && rect[3] <= inner[3]
            && !self.path_m.iter().any(|p| overlaps(rect, *p, TOUR_GAP_M))
            && !self.taken_m.iter().any(|t| overlaps(rect, *t, GAP_M))
    }

    /// Draws up to `TRIES` centres and takes the first whose box of half sides `half_m` is free.
    fn place(&mut self, half_m: [f64; 2], rng: &mut ChaCha8Rng) -> Option<[f64; 2]> {
        let inner = self.inner_m;
        for _ in 0..TRIES {
            let cx = cm(rng.random_range(inner[0]..=inner[2]));
            let cy = cm(rng.random_range(inner[1]..=inner[3]));
            let rect = [
                cx - half_m[0],
                cy - half_m[1],
                cx + half_m[0],
                cy + half_m[1],
            ];
            if self.free(rect) {
                self.taken_m.push(rect);
                return Some([cx, cy]);
            }
        }
        None
    }

    /// A piece of a random kind and size, placed if a free spot turns up.
    fn furniture(&mut self, room: usize, piece: usize, rng: &mut ChaCha8Rng) -> Option<Furniture> {
        let kind = &KINDS[rng.random_range(0..KINDS.len())];
        let (name, a, b) = (kind.name, kind.long_m, kind.short_m);
        let mut size = [
            cm(rng.random_range(a.0..=a.1)),
            cm(rng.random_range(b.0..=b.1)),
        ];
        if rng.random::<bool>() {
            size.swap(0, 1);
        }
        let center_m = self.place([size[0] / 2.0, size[1] / 2.0], rng)?;
        Some(Furniture {
            name: format!("{name}_{room}_{piece}"),
            room,
            center_m,
            size_m: size,
        })
    }

    /// A pillar of a random radius, placed if a free spot turns up.
    fn pillar(&mut self, room: usize, rng: &mut ChaCha8Rng) -> Option<Pillar> {
        let radius = cm(rng.random_range(0.15..=0.3));
        let center_m = self.place([radius, radius], rng)?;
        Some(Pillar {
            name: format!("pillar_{room}"),
            room,
            center_m,
            radius_m: radius,
        })
    }
}
