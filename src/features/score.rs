//! Scores of one scan's features against the truth it sees: lines by Nguyen et al.'s TruePos and
//! FalsePos, corners by precision and recall.

use super::visible::{TrueCorner, VisibleTruth};
use super::{Corner, Line};
use crate::geom::wrap_angle;

/// Corners match within this distance (metres)…
pub const CORNER_GATE_M: f64 = 0.10;
/// …and this difference of α, with the same kind (5°).
pub const CORNER_GATE_RAD: f64 = 5.0 * std::f64::consts::PI / 180.0;
/// Lines match when their infinite lines are this close (distance of the extracted segment's
/// midpoint from the true line, metres)…
pub const LINE_GATE_M: f64 = 0.10;
/// …this parallel (modulo π, 5°)…
pub const LINE_GATE_RAD: f64 = 5.0 * std::f64::consts::PI / 180.0;
/// …and overlap, projected on the true line, by at least this share of the shorter of the two.
pub const LINE_MIN_OVERLAP: f64 = 0.5;

/// Sums of corner matches over scans.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CornerTally {
    pub extracted: usize,
    /// Extracted corners matched to a true corner.
    pub matched: usize,
    pub visible: usize,
    /// Visible true corners matched.
    pub visible_matched: usize,
    pub position_error_sum_m: f64,
    pub orientation_error_sum_rad: f64,
}

impl CornerTally {
    /// Matched / extracted, None with nothing extracted.
    pub fn precision(&self) -> Option<f64> {
        ratio(self.matched, self.extracted)
    }

    /// Visible matched / visible, None with nothing visible.
    pub fn recall(&self) -> Option<f64> {
        ratio(self.visible_matched, self.visible)
    }

    pub fn mean_position_error_m(&self) -> Option<f64> {
        (self.matched > 0).then(|| self.position_error_sum_m / self.matched as f64)
    }

    pub fn mean_orientation_error_rad(&self) -> Option<f64> {
        (self.matched > 0).then(|| self.orientation_error_sum_rad / self.matched as f64)
    }
}

/// Sums of line matches over scans.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LineTally {
    pub extracted: usize,
    pub extracted_matched: usize,
    /// Visible true walls long enough for a line ([`super::visible::VisibleWall::is_line`]).
    pub true_lines: usize,
    pub true_matched: usize,
}

impl LineTally {
    /// Nguyen et al.'s TruePos: matched true lines / true lines.
    pub fn true_pos(&self) -> Option<f64> {
        ratio(self.true_matched, self.true_lines)
    }

    /// Nguyen et al.'s FalsePos: unmatched extracted lines / extracted lines.
    pub fn false_pos(&self) -> Option<f64> {
        ratio(self.extracted - self.extracted_matched, self.extracted)
    }
}

fn ratio(a: usize, b: usize) -> Option<f64> {
    (b > 0).then(|| a as f64 / b as f64)
}

/// Greedy one-to-one matching, cheapest pair first: `cost(i, j)` is None where `i` and `j` may
/// not match. Returns `(i, j)` pairs. Ties go to the lower indices, so it is deterministic.
fn match_greedy(
    left: usize,
    right: usize,
    cost: impl Fn(usize, usize) -> Option<f64>,
) -> Vec<(usize, usize)> {
    let mut pairs: Vec<(f64, usize, usize)> = (0..left)
        .flat_map(|i| (0..right).map(move |j| (i, j)))
        .filter_map(|(i, j)| cost(i, j).map(|c| (c, i, j)))
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    let (mut used_left, mut used_right) = (vec![false; left], vec![false; right]);
    let mut out = Vec::new();
    for (_, i, j) in pairs {
        if !used_left[i] && !used_right[j] {
            used_left[i] = true;
            used_right[j] = true;
            out.push((i, j));
        }
    }
    out
}

/// The distance and α difference of a corner from a true one, if within the gates and the kind.
pub fn corner_errors(corner: &Corner, truth: &TrueCorner) -> Option<(f64, f64)> {
    let d = super::points::distance(corner.point_m(), truth.point_m);
    let a = wrap_angle(corner.alpha_rad - truth.alpha_rad).abs();
    (corner.kind == truth.kind && d <= CORNER_GATE_M && a <= CORNER_GATE_RAD).then_some((d, a))
}

/// Matches `corners` (world frame) one-to-one to the true right-angle corners, and adds to `tally`.
///
/// Precision counts an extracted corner as true when it matches any true corner; recall asks how
/// many of the corners the scan clearly sees (`seen`) were found. So a corner found from a little
/// farther than [`super::visible::CORNER_REACH_M`] is not a false positive.
pub fn score_corners(
    corners: &[Corner],
    truth: &[TrueCorner],
    seen: &VisibleTruth,
    tally: &mut CornerTally,
) {
    let pairs = match_greedy(corners.len(), truth.len(), |i, j| {
        corner_errors(&corners[i], &truth[j]).map(|(d, a)| d / CORNER_GATE_M + a / CORNER_GATE_RAD)
    });
    tally.extracted += corners.len();
    tally.matched += pairs.len();
    tally.visible += seen.corners.len();
    for (i, j) in pairs {
        if let Some((d, a)) = corner_errors(&corners[i], &truth[j]) {
            tally.position_error_sum_m += d;
            tally.orientation_error_sum_rad += a;
        }
        if seen.corners.contains(&j) {
            tally.visible_matched += 1;
        }
    }
}

/// Matches `lines` (world frame) one-to-one to the true walls the scan hits, and adds to `tally`.
/// As for corners, an extracted line may match any wall stretch the beams hit; TruePos counts only
/// the stretches long enough for a line.
pub fn score_lines(lines: &[Line], seen: &VisibleTruth, tally: &mut LineTally) {
    let pairs = match_greedy(lines.len(), seen.walls.len(), |i, j| {
        let w = &seen.walls[j];
        line_cost(&lines[i], w.start_m, w.end_m)
    });
    tally.extracted += lines.len();
    tally.extracted_matched += pairs.len();
    tally.true_lines += seen.walls.iter().filter(|w| w.is_line).count();
    tally.true_matched += pairs.iter().filter(|(_, j)| seen.walls[*j].is_line).count();
}

/// Gated cost of matching `line` to the true stretch from `a` to `b`.
fn line_cost(line: &Line, a: [f64; 2], b: [f64; 2]) -> Option<f64> {
    let e = [b[0] - a[0], b[1] - a[1]];
    let true_len = e[0].hypot(e[1]);
    if true_len <= 0.0 {
        return None;
    }
    let u = [e[0] / true_len, e[1] / true_len];
    let d = line.direction();
    let angle = (u[0] * d[1] - u[1] * d[0])
        .abs()
        .atan2((u[0] * d[0] + u[1] * d[1]).abs());
    let mid = [
        0.5 * (line.start_m[0] + line.end_m[0]),
        0.5 * (line.start_m[1] + line.end_m[1]),
    ];
    let offset = (u[0] * (mid[1] - a[1]) - u[1] * (mid[0] - a[0])).abs();
    let along = |p: [f64; 2]| u[0] * (p[0] - a[0]) + u[1] * (p[1] - a[1]);
    let (s0, s1) = (along(line.start_m), along(line.end_m));
    let overlap = (s0.max(s1).min(true_len) - s0.min(s1).max(0.0)).max(0.0);
    let shorter = line.length_m().min(true_len);
    (angle <= LINE_GATE_RAD && offset <= LINE_GATE_M && overlap >= LINE_MIN_OVERLAP * shorter)
        .then(|| offset / LINE_GATE_M + angle / LINE_GATE_RAD)
}
