//! Metric features of one scan: the paper's slope segmentation, total-least-squares lines and
//! right-angle corners (Section III, eqs. 1-8), and a split-and-merge baseline; over a run, their
//! scores against the truth each scan sees and the corner landmarks.

mod corner;
mod extract;
mod landmark;
mod line;
mod points;
mod run;
mod score;
mod segment;
mod settings;
mod split_merge;
mod visible;

pub use corner::{find_corners, Corner, CornerKind};
pub use extract::{fit_lines, Extractor, ScanFeatures};
pub use landmark::{Landmark, LandmarkParams, LandmarkSettings, LandmarkStore};
pub use line::Line;
pub use points::ScanPoints;
pub use run::{
    CornerScanReport, CornersReport, FeatureMetrics, FeatureReport, FeatureRun, LandmarkReport,
    LineReport, LinesReport, SpeedReport,
};
pub use score::{
    score_corners, score_lines, CornerTally, LineTally, CORNER_GATE_M, CORNER_GATE_RAD,
    LINE_GATE_M, LINE_GATE_RAD, LINE_MIN_OVERLAP,
};
pub use segment::segment_by_slope;
pub use settings::{CornerPoint, FeatureParams, FeatureSettings, FeatureSettingsError};
pub use split_merge::split_and_merge;
pub use visible::{
    FeatureTruth, TrueCorner, VisibleTruth, VisibleWall, CORNER_REACH_M, RIGHT_ANGLE_TOLERANCE_RAD,
};
