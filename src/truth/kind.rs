//! Which graph: the four a run draws and measures side by side.

use serde::{Deserialize, Serialize};

/// The graphs a run measures, side by side.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GraphKind {
    /// The incremental thinning graph, raw: the paper's method.
    Thinning,
    /// The thinning graph after the optional pruning stage.
    Pruned,
    /// The generalized Voronoi graph of the world's true geometry.
    Gvg,
    /// A brushfire GVD on the final occupancy grid.
    GridGvd,
}

impl GraphKind {
    pub const ALL: [GraphKind; 4] = [Self::Thinning, Self::Pruned, Self::Gvg, Self::GridGvd];

    pub fn name(self) -> &'static str {
        match self {
            Self::Thinning => "thinning",
            Self::Pruned => "pruned",
            Self::Gvg => "gvg",
            Self::GridGvd => "grid_gvd",
        }
    }
}
