//! Local to global: every scan updates the grid, the free space around the robot is thinned,
//! and the result replaces the global skeleton and graph in a zone around the scan.
//!
//! # Design
//!
//! The global map is a **skeleton** and the **graph** traced on it; the graph is always the one
//! `topology::extract_graph` would draw from that skeleton (the same link rule, junction
//! clusters and rings), so it has no duplicated nodes, no dangling or doubled edges by
//! construction. Per scan:
//!
//! 1. *insert*: the scan goes into the [`OccupancyGrid`](crate::grid::OccupancyGrid), which
//!    reports the rectangle of cells it touched (within the laser's reach);
//! 2. *thin*: the **zone** is that rectangle grown by `influence_m` (a change of free space
//!    moves the skeleton up to about the local clearance away); the **region** is the zone grown
//!    by `margin_m`, and its free space is thinned with the reusable
//!    [`Thinner`](crate::thinning::Thinner). Only the zone is kept: the margin absorbs the
//!    branches the region's border would create or cut. Both adapt to wide halls: a side's
//!    margin grows while a skeleton cell of the zone is nearer that border than to any cell not
//!    free, the zone while the new skeleton differs from the stored one just outside it, up to
//!    `margin_max_m` and `influence_max_m`, and thinning is redone;
//! 3. *graph*: clearance over the region, and a dense raster of the patched global skeleton
//!    over the region (the old skeleton outside the zone, the new one inside);
//! 4. *merge*: the zone's cells in the per-window skeleton store are replaced; every node with
//!    a cell within three cells of the zone (the **dirty** rectangle; links depend on 3 × 3
//!    neighbourhoods, found through a per-window index of node cells) is removed, and nodes are
//!    derived again from the dirty rectangle's cells; every chain through it is walked out to
//!    its nodes, and one that closes without meeting any is a ring and gets a node. A
//!    re-derived node takes over the id of a removed one of the same kind at the same anchor
//!    cell (else the nearest within `id_match_radius_m`), so ids are stable wherever nothing
//!    changed. Edges are not stored: an edge is the skeleton chain between two node cells, so
//!    the skeleton and the nodes determine them, and reading the graph traces them.
//!
//! Storage survives the grid's eviction: a window's skeleton cells, each with a clearance in
//! half cells and, where windows forget their cells, a free radius in quarter cells, are packed
//! as chain codes (a few bits a cell: a thin line's next cell is mostly one step on the way it
//! went, with the values it had; the grid takes 2 bytes every cell), read through a small
//! cache of decoded windows; a node is its kind, by id, and its cells in a per-window index.
//! As a window drops its grid (forgotten, the default, the paper's way), each of its skeleton
//! cells gets its free radius: the distance to the nearest cell that was not free.
//! When the robot comes back (the scan's thinned region reaches the window, touched or not), the
//! window starts from unknown cells seeded with the union of those open discs, free space the old
//! grid had seen, so the scans of the revisit add to what was known instead of thinning a wedge
//! of it, and a corridor is neither cut nor laid twice.
//! A window that kept its cells run-length coded (`evicted_cells: run_length`) reads and comes
//! back as it was, one that kept their states (`evicted_cells: states`) with each cell at its
//! state's clamp, so none of that applies (and the store keeps no free radii).
//!
//! Per-scan cost depends on the region (the laser's reach) and on the length of the chains
//! through the dirty rectangle (each is walked out to its nodes), not on the size of the map.

mod batch;
mod chain_code;
mod export;
mod global_graph;
mod mapper;
mod rebuild;
mod report;
mod retrace;
mod run;
mod settings;
mod skeleton_store;
mod tracer;
mod view;

pub use batch::{batch_graph, batch_graph_of, full_raster};
pub use global_graph::GlobalNode;
pub use mapper::{LocalPatch, Mapper, ScanStats};
pub use rebuild::Rebuild;
pub use report::{
    hausdorff_m, GraphSummary, GrowthCounts, IncrementalVsBatch, MemoryReport, ScanTiming,
    StageTimes, TopologyParts, TopologyReport,
};
pub use run::{map_frames, MapRun, Moved, Placed};
pub use settings::{
    HoleSettings, MappingConfig, MappingSettings, MappingSettingsError, RoomSettings,
};
pub use skeleton_store::MAX_STORE_WINDOW_CELLS;
pub use tracer::MergeStats;
