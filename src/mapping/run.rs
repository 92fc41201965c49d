//! The frame-consuming loop shared by `thinmap run` (simulated frames) and `thinmap replay`
//! (frames read from a log): map every frame, keep a full grid for the batch comparison, and
//! measure what the reports give.

use std::time::Instant;

use super::batch::{batch_graph, batch_graph_of, full_raster};
use super::rebuild::{Rebuild, ScanLog};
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
    /// Each time the poses moved and the map followed them, what it rebuilt.
    pub rebuilds: Vec<Rebuild>,
    /// Every frame, where the map follows the poses (else none).
    pub frames: Vec<SensorFrame>,
    /// The mapper's own grid at the end, far windows as their eviction kept them.
    pub grid: OccupancyGrid,
}

/// A frame to map at `pose`, and, where the pose source has just moved the poses of frames
/// mapped before (a loop closed), where they are now.
#[derive(Clone, Debug)]
pub struct Placed {
    pub frame: SensorFrame,
    pub pose: Pose2,
    pub moved: Option<Moved>,
}

/// Every frame's pose now, this one's last, and how far a scan's cells may lie from where its
/// pose now puts them before their windows are rebuilt, metres.
#[derive(Clone, Debug)]
pub struct Moved {
    pub poses: Vec<Pose2>,
    pub tolerance_m: f64,
}

impl From<(SensorFrame, Pose2)> for Placed {
    fn from((frame, pose): (SensorFrame, Pose2)) -> Self {
        Self {
            frame,
            pose,
            moved: None,
        }
    }
}

/// The grids of every scan, nothing evicted, for the batch comparison: the full grid, and,
/// with the free wedge on, one of rays alone, to show what the wedge did (without it the full
/// grid is the raw one).
struct BatchGrids {
    full: OccupancyGrid,
    raw: Option<OccupancyGrid>,
}

impl BatchGrids {
    fn new(config: &MappingConfig) -> Self {
        let mut full = config.grid.clone();
        full.evict_far_windows = false;
        let raw = full.free_wedge.then(|| {
            let mut raw = full.clone();
            raw.free_wedge = false;
            OccupancyGrid::new(raw)
        });
        Self {
            full: OccupancyGrid::new(full),
            raw,
        }
    }

    fn insert(&mut self, world_from_robot: &Pose2, frame: &SensorFrame) {
        self.full.insert_scan(world_from_robot, &frame.scan);
        if let Some(raw) = self.raw.as_mut() {
            raw.insert_scan(world_from_robot, &frame.scan);
        }
    }

    /// Empty grids of the same settings with `frames` inserted, each at its pose.
    fn again<'a>(&self, frames: impl Iterator<Item = (&'a SensorFrame, &'a Pose2)>) -> Self {
        let mut grids = Self {
            full: OccupancyGrid::new(self.full.config().clone()),
            raw: (self.raw.as_ref()).map(|raw| OccupancyGrid::new(raw.config().clone())),
        };
        for (frame, pose) in frames {
            grids.insert(pose, frame);
        }
        grids
    }
}

/// Rebuilds what moving the first scans of `log` to `poses` moves more than `tolerance_m`
/// ([`ScanLog::plan`]), or, without poses, everything if anything is or was off the poses now
/// ([`ScanLog::plan_exact`], tolerance 0).
fn follow(
    mapper: &mut Mapper,
    log: &mut ScanLog,
    poses: Option<&[Pose2]>,
    tolerance_m: f64,
) -> Option<Rebuild> {
    let started = Instant::now();
    let geometry = mapper.config().grid.geometry;
    let plan = match poses {
        Some(poses) => log.plan(poses, tolerance_m, &geometry),
        None => log.plan_exact(&geometry),
    };
    if plan.windows.is_empty() {
        return None;
    }
    // In the middle of a run only the moved scans' cells move; the end writes every scan
    // that reaches a window again, which is exact.
    let moved = (poses.is_some())
        .then(|| mapper.rebuild_moved(&plan.windows, log.moved_of(&plan)))
        .flatten();
    let scans_reinserted = match moved {
        Some(touched) => {
            log.moved(&plan, &touched);
            plan.moved
        }
        None => {
            let touched = mapper.rebuild(&plan.windows, log.scans_of(&plan));
            log.rebuilt(&plan, &touched);
            plan.scans.len()
        }
    };
    Some(Rebuild {
        scan: log.len() - 1,
        tolerance_m,
        moved_scans: plan.moved,
        // The plan's windows that hold cells: some it reaches no scan wrote.
        windows: (plan.windows.iter())
            .filter(|&&key| mapper.grid().window_info(key).is_some())
            .count(),
        scans_reinserted,
        wall_ms: started.elapsed().as_secs_f64() * 1e3,
    })
}

/// Maps every frame at its `world_from_robot` pose, in order, and calls `after_scan` after each
/// (to record, score or snapshot: it sees the mapper and the full grid). The stream or the hook
/// may fail (a log's malformed line): the first error ends the run and is returned.
///
/// With `follow_poses`, every frame is kept, and where a frame comes with poses moved (see
/// [`Placed`]) the map follows them: the windows of the scans that moved are rebuilt, each time
/// reported in [`MapRun::rebuilds`]. After the last frame, if any cell is or was off where its
/// scan's pose put it, every window is rebuilt (tolerance 0), so the map is that of the final
/// poses, and the batch comparison's grid is built again from every frame at its final pose.
pub fn map_frames<E, P: Into<Placed>>(
    frames: impl IntoIterator<Item = Result<P, E>>,
    config: MappingConfig,
    follow_poses: bool,
    mut after_scan: impl FnMut(&SensorFrame, &Pose2, &Mapper, &OccupancyGrid) -> Result<(), E>,
) -> Result<MapRun, E> {
    let mut grids = BatchGrids::new(&config);
    let (free_wedge, limits) = (config.grid.free_wedge, config.hole_limits);
    let mut mapper = Mapper::new(config);
    let mut stage_times = Vec::new();
    let mut growth = GrowthCounts::default();
    let mut log = follow_poses.then(ScanLog::default);
    let mut rebuilds = Vec::new();
    for item in frames {
        let Placed {
            frame,
            pose: world_from_robot,
            moved,
        } = item?.into();
        let s = mapper.process(&frame, world_from_robot);
        stage_times.push([s.insert_time, s.thin_time, s.graph_time, s.merge_time]);
        growth.add([s.zone_growths, s.margin_growths, s.rethinnings], s.capped);
        grids.insert(&world_from_robot, &frame);
        if let Some(log) = log.as_mut() {
            log.push(frame.clone(), world_from_robot, s.insert.touched);
            if let Some(moved) = moved {
                let poses = Some(moved.poses.as_slice());
                rebuilds.extend(follow(&mut mapper, log, poses, moved.tolerance_m));
            }
        }
        after_scan(&frame, &world_from_robot, &mapper, &grids.full)?;
    }
    // Online the cells follow their scans within the tolerance; at the end, exactly, and the
    // batch to compare with is that of the final poses, every scan in.
    if let Some(log) = log.as_mut() {
        rebuilds.extend(follow(&mut mapper, log, None, 0.0));
        if !rebuilds.is_empty() {
            grids = grids.again(log.frames_now());
        }
    }
    let BatchGrids {
        full: full_grid,
        raw: raw_grid,
    } = grids;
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
        rebuilds,
        frames: log.map_or_else(Vec::new, ScanLog::into_frames),
        grid: mapper.into_grid(),
    })
}
