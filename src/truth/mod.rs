//! The truth side of the bench: GVG baselines and the metrics the paper's claims are checked by.
//!
//! Two baselines, both as [`crate::topology::Graph`]s so every metric reads them the way it reads
//! the thinning graph: [`gvg_of_segments`] (the exact generalized Voronoi graph of the true wall
//! segments) and [`grid_gvd`] (a brushfire GVD on the occupancy grid, for real data). The claim
//! metrics ([`ClaimCounts`] and the functions beside it) use the GUIDE's words, defined once here.
//! [`prune_indent_branches`] is the one optional pruning stage, reported beside the raw graph.

mod branches;
mod chains;
mod claims;
mod error;
mod grid_gvd;
mod gvg;
mod hausdorff;
mod kind;
mod matching;
mod parabola;
mod prune;
mod settings;
mod stability;
mod visible;
mod winding;

pub use branches::{dead_end_branches, DeadEndBranch};
pub use claims::{
    boundary_edges, frontier_end_points, indent_meet_points, junctions, min_clearance_m,
    weak_meet_points, ClaimCounts,
};
pub use error::TruthError;
pub use grid_gvd::{grid_gvd, GridGvd};
pub use gvg::{gvg_of_segments, GVG_UNITS_PER_M};
pub use hausdorff::{hausdorff_m, Hausdorff};
pub use kind::GraphKind;
pub use matching::{greedy_match, match_junctions, JunctionMatch};
pub use prune::prune_indent_branches;
pub use settings::{ClaimSettings, ClaimSpec, GvgSettings, GvgSpec};
pub use stability::{stability, Stability, StabilityStep};
pub use visible::true_corners;
pub use winding::{loop_around, loop_around_object, LoopAround};
