//! Metric features of one scan: the paper's slope segmentation, total-least-squares lines and
//! right-angle corners (Section III, eqs. 1-8), and a split-and-merge baseline.

mod corner;
mod extract;
mod line;
mod points;
mod segment;
mod settings;
mod split_merge;

pub use corner::{find_corners, Corner, CornerKind};
pub use extract::{fit_lines, Extractor, ScanFeatures};
pub use line::Line;
pub use points::ScanPoints;
pub use segment::segment_by_slope;
pub use settings::{CornerPoint, FeatureParams, FeatureSettings, FeatureSettingsError};
pub use split_merge::split_and_merge;
