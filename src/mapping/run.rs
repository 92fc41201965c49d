//! The frame-consuming loop shared by `thinmap run` (simulated frames) and `thinmap replay`
//! (frames read from a log): map every frame, keep a full grid for the batch comparison, and
//! measure what the reports give.

use super::batch::{batch_graph, batch_graph_of, full_raster};
use super::{
    GraphSummary, GrowthCounts, IncrementalVsBatch, Mapper, MappingConfig, MemoryReport,
    ScanTiming, StageTimes, TopologyReport,
};
use crate::frame::SensorFrame;
use crate::geom::Pose2;
use crate::grid::{LocalRaster, OccupancyGrid};
use crate::topology::Graph;

/// What mapping a stream of frames produced.
#[derive(Clone, Debug)]
pub struct MapRun {
    /// The incremental global graph, and each node's stable id (in `graph.nodes` order).
    pub graph: Graph,
    pub node_ids: Vec<u32>,
    /// Thinning of the final full grid, once.
    pub batch: Graph,
    pub scan_timing: ScanTiming,
    /// Where the per-scan time went, stage by stage.
    pub stage_ms: StageTimes,
    /// Each scan's insert + thin + graph + merge time, in order, ms (wall-clock).
    pub scan_ms: Vec<f64>,
    pub memory: MemoryReport,
    pub incremental_vs_batch: IncrementalVsBatch,
    /// How often the zone and the margin grew.
    pub growth: GrowthCounts,
    pub summary: GraphSummary,
    /// Every scan inserted, nothing evicted, and its raster (`None` when nothing was mapped).
    pub full_grid: OccupancyGrid,
    pub raster: Option<LocalRaster>,
    pub topology: TopologyReport,
}

/// Maps every frame at its `world_from_robot` pose, in order, and calls `after_scan` after each
/// (to record, score or snapshot: it sees the mapper and the full grid). The stream or the hook
/// may fail (a log's malformed line): the first error ends the run and is returned.
pub fn map_frames<E>(
    frames: impl IntoIterator<Item = Result<(SensorFrame, Pose2), E>>,
    config: MappingConfig,
    mut after_scan: impl FnMut(&SensorFrame, &Pose2, &Mapper, &OccupancyGrid) -> Result<(), E>,
) -> Result<MapRun, E> {
    // The batch comparison needs every cell of the final map, which the mapper may have dropped.
    let mut full_config = config.grid.clone();
    full_config.evict_far_windows = false;
    // The raw grid, rays alone, shows what the free wedge did; without it the full grid is raw.
    let mut raw_grid = full_config.free_wedge.then(|| {
        let mut raw_config = full_config.clone();
        raw_config.free_wedge = false;
        OccupancyGrid::new(raw_config)
    });
    let mut full_grid = OccupancyGrid::new(full_config);
    let (free_wedge, limits) = (config.grid.free_wedge, config.hole_limits);
    let mut mapper = Mapper::new(config);
    let mut stage_times = Vec::new();
    let mut growth = GrowthCounts::default();
    for item in frames {
        let (frame, world_from_robot) = item?;
        let s = mapper.process(&frame, world_from_robot);
        stage_times.push([s.insert_time, s.thin_time, s.graph_time, s.merge_time]);
        growth.add([s.zone_growths, s.margin_growths, s.rethinnings]);
        full_grid.insert_scan(&world_from_robot, &frame.scan);
        if let Some(raw) = raw_grid.as_mut() {
            raw.insert_scan(&world_from_robot, &frame.scan);
        }
        after_scan(&frame, &world_from_robot, &mapper, &full_grid)?;
    }
    let (graph, node_ids) = mapper.graph_with_ids();
    let raster = full_raster(&full_grid);
    let batch = raster.as_ref().map_or_else(
        || batch_graph(&full_grid, limits),
        |r| batch_graph_of(r, limits),
    );
    let raw_raster = raw_grid.as_ref().and_then(full_raster);
    Ok(MapRun {
        scan_timing: ScanTiming::of(mapper.scan_times()),
        stage_ms: StageTimes::mean_of(stage_times),
        scan_ms: (mapper.scan_times().iter())
            .map(|t| t.as_secs_f64() * 1e3)
            .collect(),
        memory: mapper.memory(),
        incremental_vs_batch: IncrementalVsBatch::compare(&graph, &batch)
            .under(&mapper.config().grid),
        growth,
        summary: GraphSummary::of(&graph),
        topology: TopologyReport::of(
            raw_raster.as_ref().or(raster.as_ref()),
            raster.as_ref(),
            free_wedge,
            limits,
        ),
        graph,
        node_ids,
        batch,
        full_grid,
        raster,
    })
}
