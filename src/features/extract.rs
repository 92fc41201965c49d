use std::ops::Range;

use serde::{Deserialize, Serialize};

use super::{
    find_corners, segment_by_slope, split_and_merge, Corner, FeatureParams, Line, ScanPoints,
};
use crate::frame::LaserScan;

/// Which line extractor to run; both share the line fit and the corner rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Extractor {
    /// The paper's slope segmentation (eqs. 1-4).
    Paper,
    /// The split-and-merge baseline.
    SplitMerge,
}

/// What one scan yields, in the frame of the points it was extracted from (the laser frame for
/// [`Extractor::extract`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ScanFeatures {
    /// In scan order.
    pub lines: Vec<Line>,
    /// In scan order; `Corner::lines` index into `lines`.
    pub corners: Vec<Corner>,
}

impl Extractor {
    /// Lines and corners of `scan`, in the laser frame. Never panics: no-returns, NaN and negative
    /// readings are skipped, and a scan with too few points left gives nothing.
    pub fn extract(self, scan: &LaserScan, params: &FeatureParams) -> ScanFeatures {
        self.extract_points(&ScanPoints::from_scan(scan), params)
    }

    /// Lines and corners of `points`, in their frame.
    pub fn extract_points(self, points: &ScanPoints, params: &FeatureParams) -> ScanFeatures {
        let segments = match self {
            Extractor::Paper => segment_by_slope(points, params),
            Extractor::SplitMerge => split_and_merge(points, params),
        };
        let lines = fit_lines(points, &segments, params);
        let corners = find_corners(&lines, points.viewpoint_m, params);
        ScanFeatures { lines, corners }
    }
}

/// A total-least-squares line per segment, keeping those with at least `min_line_points` points
/// and at least `min_line_length_m` between their endpoints.
pub fn fit_lines(
    points: &ScanPoints,
    segments: &[Range<usize>],
    params: &FeatureParams,
) -> Vec<Line> {
    segments
        .iter()
        .filter(|s| s.len() >= params.min_line_points)
        .filter_map(|s| {
            let first_beam = *points.beams.get(s.start)?;
            let last_beam = *points.beams.get(s.end.checked_sub(1)?)?;
            Line::fit(points.points_m.get(s.clone())?, first_beam, last_beam)
        })
        .filter(|line| line.length_m() >= params.min_line_length_m)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_below_the_minimum_points_or_length_are_dropped() {
        // Three runs on the wall x = 2: 6 points over 0.5 m, 5 points over 0.4 m, 6 over 0.25 m.
        let ys = (0..6).map(|i| 0.1 * i as f64);
        let ys = ys.chain((0..5).map(|i| 1.0 + 0.1 * i as f64));
        let ys = ys.chain((0..6).map(|i| 2.0 + 0.05 * i as f64));
        let points_m: Vec<[f64; 2]> = ys.map(|y| [2.0, y]).collect();
        let points = ScanPoints {
            beams: (0..points_m.len()).collect(),
            points_m,
            viewpoint_m: [0.0, 0.0],
        };
        let params = FeatureParams::default();
        let lines = fit_lines(&points, &[0..6, 6..11, 11..17], &params);
        assert_eq!(lines.len(), 1);
        assert_eq!((lines[0].first_beam, lines[0].last_beam), (0, 5));
        let papers = Extractor::Paper.extract_points(&points, &params);
        assert_eq!(papers.lines, lines);
    }
}
