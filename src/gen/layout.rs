//! The corridor layout: horizontal corridors with bands of rooms on both sides, joined at their
//! ends (and every ~45 m) by vertical corridors into rings.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::plan::{Axis, Corridor, Junction, JunctionKind};
use super::settings::{GenSettings, MIN_ROOM_DEPTH_M, MIN_ROOM_WIDTH_M};

/// Room bands are about this deep when the floor leaves the choice (metres).
const TARGET_ROOM_DEPTH_M: f64 = 5.0;
/// Longest stretch of rooms between two vertical corridors (metres).
const MAX_SEGMENT_M: f64 = 45.0;

/// A band of rooms along one side of a horizontal corridor.
#[derive(Clone, Debug)]
pub(super) struct Band {
    /// The horizontal corridor it opens onto (index into the corridors).
    pub corridor: usize,
    /// Where its walls run along x (centre lines).
    pub extent: [f64; 2],
    /// Where its rooms may have doors and dividers along x (inside `extent`, away from the
    /// corners of the corridor ring).
    pub span: [f64; 2],
    /// The corridor-side wall's centre line.
    pub wall_y: f64,
    /// The other long side: the outer wall or the wall shared with the band behind.
    pub back_y: f64,
    /// +1 when the band lies above its corridor (y grows from the corridor into the rooms).
    pub side: f64,
}

/// The corridors and bands of a floor, before rooms.
#[derive(Clone, Debug)]
pub(super) struct Layout {
    pub corridors: Vec<Corridor>,
    /// Indices of the horizontal corridors, bottom to top.
    pub horizontal: Vec<usize>,
    /// Indices of the vertical corridors, left to right (none with one horizontal corridor).
    pub vertical: Vec<usize>,
    pub bands: Vec<Band>,
    pub junctions: Vec<Junction>,
    /// Blocks of back-to-back bands between two horizontal corridors and two vertical ones:
    /// their rectangle and the y of the back wall between the two bands.
    pub blocks: Vec<([f64; 4], f64)>,
}

pub(super) fn cm(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

/// Lays out a floor: its horizontal corridors, the vertical ones joining them into rings, the
/// junctions where they meet and the bands of rooms along them.
pub(super) fn layout(s: &GenSettings, rng: &mut ChaCha8Rng) -> Layout {
    let m = horizontal_count(s);
    let depths_m = band_depths_m(s, m, rng);
    let (ys, mids) = corridor_ys_m(&depths_m, s.corridor_width_m);
    let xs = vertical_xs_m(s, m, rng);
    let mut corridors = Vec::new();
    let horizontal = push_horizontal(&mut corridors, &ys, s);
    let vertical = push_vertical(&mut corridors, &xs, &ys, s.corridor_width_m);
    let junctions = corridor_junctions(&xs, &ys, s.corridor_width_m);
    let (bands, blocks) = bands_and_blocks(s, &horizontal, &xs, &ys, &mids);
    Layout {
        corridors,
        horizontal,
        vertical,
        bands,
        junctions,
        blocks,
    }
}

/// How many horizontal corridors fit the floor's height, each with a band of rooms on both sides.
fn horizontal_count(s: &GenSettings) -> usize {
    let (w, h, c) = (s.width_m(), s.height_m(), s.corridor_width_m);
    let unit = 2.0 * TARGET_ROOM_DEPTH_M + c;
    let mut m = ((h / unit).floor() as usize).max(1);
    // A ring needs vertical corridors at both ends with rooms between them.
    if w - 2.0 * c < MIN_ROOM_WIDTH_M {
        m = 1;
    }
    while m > 1 && (2 * m) as f64 * MIN_ROOM_DEPTH_M + m as f64 * c > h {
        m -= 1;
    }
    m
}

/// The depths of the bands, two per horizontal corridor, bottom to top: the minimum plus a
/// random share of what is left.
fn band_depths_m(s: &GenSettings, m: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let (h, c) = (s.height_m(), s.corridor_width_m);
    let extra = (h - m as f64 * c - (2 * m) as f64 * MIN_ROOM_DEPTH_M).max(0.0);
    let weights: Vec<f64> = (0..2 * m).map(|_| rng.random_range(0.6..1.4)).collect();
    let total: f64 = weights.iter().sum();
    weights
        .iter()
        .map(|wt| MIN_ROOM_DEPTH_M + extra * wt / total)
        .collect()
}

/// Where the horizontal corridors start in y and where the back walls between them run.
///
/// Corridor k spans y ∈ [ys[k], ys[k] + c]; the back wall between corridors k and k + 1 is at
/// mids[k]. The band above the last corridor takes what is left of the height.
fn corridor_ys_m(depths_m: &[f64], c: f64) -> (Vec<f64>, Vec<f64>) {
    let m = depths_m.len() / 2;
    let mut ys = Vec::with_capacity(m);
    let mut mids = Vec::with_capacity(m.saturating_sub(1));
    let mut y = 0.0;
    for k in 0..m {
        if k > 0 {
            y += depths_m[2 * k - 1];
            mids.push(cm(y));
        }
        y += depths_m[2 * k];
        ys.push(cm(y));
        y += c;
    }
    (ys, mids)
}

/// Where the vertical corridors start in x: at both ends and every ~45 m, only when there are
/// horizontal corridors to join.
fn vertical_xs_m(s: &GenSettings, m: usize, rng: &mut ChaCha8Rng) -> Vec<f64> {
    let (w, c) = (s.width_m(), s.corridor_width_m);
    let mut xs: Vec<f64> = Vec::new();
    if m > 1 {
        let inner = w - 2.0 * c;
        let mid_count = (inner / MAX_SEGMENT_M).floor() as usize;
        xs.push(0.0);
        let seg = inner / (mid_count + 1) as f64;
        for j in 1..=mid_count {
            let jitter = rng.random_range(-seg / 6.0..seg / 6.0);
            xs.push(cm(c + j as f64 * seg - c / 2.0 + jitter));
        }
        xs.push(w - c);
    }
    xs
}

/// Adds the horizontal corridors, full width, and returns their indices.
fn push_horizontal(corridors: &mut Vec<Corridor>, ys: &[f64], s: &GenSettings) -> Vec<usize> {
    let (w, c) = (s.width_m(), s.corridor_width_m);
    let x_ends = [c / 2.0, w - c / 2.0];
    ys.iter()
        .map(|&yk| {
            corridors.push(Corridor {
                axis: Axis::Horizontal,
                rect_m: [0.0, yk, w, yk + c],
                centre_line_m: [[x_ends[0], yk + c / 2.0], [x_ends[1], yk + c / 2.0]],
            });
            corridors.len() - 1
        })
        .collect()
}

/// Adds the vertical corridors, from the first horizontal corridor to the last, and returns
/// their indices.
fn push_vertical(corridors: &mut Vec<Corridor>, xs: &[f64], ys: &[f64], c: f64) -> Vec<usize> {
    let (y_first, y_last) = (ys[0], ys[ys.len() - 1]);
    xs.iter()
        .map(|&xj| {
            corridors.push(Corridor {
                axis: Axis::Vertical,
                rect_m: [xj, y_first, xj + c, y_last + c],
                centre_line_m: [
                    [xj + c / 2.0, y_first + c / 2.0],
                    [xj + c / 2.0, y_last + c / 2.0],
                ],
            });
            corridors.len() - 1
        })
        .collect()
}

/// The crossings of vertical and horizontal corridors where three or four corridors meet.
fn corridor_junctions(xs: &[f64], ys: &[f64], c: f64) -> Vec<Junction> {
    let m = ys.len();
    let mut junctions = Vec::new();
    for (j, &xj) in xs.iter().enumerate() {
        for (k, &yk) in ys.iter().enumerate() {
            let degree = usize::from(j > 0)
                + usize::from(j + 1 < xs.len())
                + usize::from(k > 0)
                + usize::from(k + 1 < m);
            if degree >= 3 {
                junctions.push(Junction {
                    point_m: [xj + c / 2.0, yk + c / 2.0],
                    kind: JunctionKind::Corridors,
                    degree,
                });
            }
        }
    }
    junctions
}

/// The bands of rooms, bottom to top: below the first corridor, back to back in each block
/// between two corridors, above the last; and the blocks.
fn bands_and_blocks(
    s: &GenSettings,
    horizontal: &[usize],
    xs: &[f64],
    ys: &[f64],
    mids: &[f64],
) -> (Vec<Band>, Vec<([f64; 4], f64)>) {
    let (w, h, c) = (s.width_m(), s.height_m(), s.corridor_width_m);
    let m = ys.len();
    let full_span = if m > 1 { [c, w - c] } else { [0.0, w] };
    let mut bands = vec![Band {
        corridor: horizontal[0],
        extent: [0.0, w],
        span: full_span,
        wall_y: ys[0],
        back_y: 0.0,
        side: -1.0,
    }];
    let mut blocks = Vec::new();
    for k in 0..m.saturating_sub(1) {
        for pair in xs.windows(2) {
            let seg = [pair[0] + c, pair[1]];
            blocks.push(([seg[0], ys[k] + c, seg[1], ys[k + 1]], mids[k]));
            bands.push(Band {
                corridor: horizontal[k],
                extent: seg,
                span: seg,
                wall_y: ys[k] + c,
                back_y: mids[k],
                side: 1.0,
            });
            bands.push(Band {
                corridor: horizontal[k + 1],
                extent: seg,
                span: seg,
                wall_y: ys[k + 1],
                back_y: mids[k],
                side: -1.0,
            });
        }
    }
    bands.push(Band {
        corridor: horizontal[m - 1],
        extent: [0.0, w],
        span: full_span,
        wall_y: ys[m - 1] + c,
        back_y: h,
        side: 1.0,
    });
    (bands, blocks)
}
