//! What a run records besides its report: the MCAP recording for Foxglove, the build animation's
//! frames and the trajectory, taken scan by scan; and the final figure. Simulated and replayed
//! runs share it.

pub mod mcap_out;

use std::io::Cursor;

use crate::features::FeatureRun;
use crate::frame::SensorFrame;
use crate::geom::{Pose2, RasterFrame};
use crate::grid::{LocalRaster, OccupancyGrid};
use crate::hybrid::{HybridKind, HybridMap};
use crate::render::{
    BuildAnimation, CornerMark, GraphLayer, MapFigure, MapRaster, Mark, MarkKind, Overlay,
};
use crate::topology::Graph;
use crate::truth::frontier_end_points;
use mcap_out::{McapOutError, RunRecorder, WORLD_FRAME};

use crate::grid::unknown_on;
use crate::truth::GraphKind;

/// Maps up to this many cells go to `/map` at the full rate.
const MAP_CELLS_AT_FULL_RATE: usize = 50_000;

/// What to record, beyond the report and graph.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordOptions {
    /// Write `run.mcap`'s messages (default: on).
    pub mcap: bool,
    /// `/topology` every this many scans, and `/map` as often while the map holds at most
    /// 50,000 cells, proportionally less often beyond (a large floor's grid is megabytes);
    /// `/scan` and `/tf` go every scan (default 25).
    pub mcap_map_every_scans: usize,
    /// A build-animation frame every this many scans (`--frames K`; default: none).
    pub frames_every_scans: Option<usize>,
    /// A baseline drawn over the final figure (`--overlay`; default: none).
    pub overlay: Option<GraphKind>,
}

impl Default for RecordOptions {
    fn default() -> Self {
        Self {
            mcap: true,
            mcap_map_every_scans: 25,
            frames_every_scans: None,
            overlay: None,
        }
    }
}

/// Records a run as it goes.
pub struct Recording {
    options: RecordOptions,
    mcap: Option<RunRecorder<Cursor<Vec<u8>>>>,
    animation: Option<BuildAnimation>,
    trajectory: Vec<[f64; 2]>,
    last_pose: Option<Pose2>,
    last_time_s: f64,
    scans: usize,
    next_map_scan: usize,
    walls_m: Vec<[[f64; 2]; 2]>,
    seam_spacing_m: f64,
}

/// The recorded outputs of a finished run.
pub struct Recorded {
    /// `run.mcap`, when recorded.
    pub mcap: Option<Vec<u8>>,
    /// The build animation, when `--frames` asked for one.
    pub animation: Option<BuildAnimation>,
    /// The final map figure.
    pub figure: MapFigure,
}

impl Recording {
    /// `walls_m`: the true walls to draw (none for real data); `seam_spacing_m`: the grid's
    /// window size.
    pub fn new(
        options: RecordOptions,
        walls_m: Vec<[[f64; 2]; 2]>,
        seam_spacing_m: f64,
    ) -> Result<Self, McapOutError> {
        let mcap = match options.mcap {
            true => Some(RunRecorder::new(Cursor::new(Vec::new()))?),
            false => None,
        };
        Ok(Self {
            animation: options.frames_every_scans.map(BuildAnimation::new),
            options,
            mcap,
            trajectory: Vec::new(),
            last_pose: None,
            last_time_s: 0.0,
            scans: 0,
            next_map_scan: 0,
            walls_m,
            seam_spacing_m,
        })
    }

    /// After the mapper took `frame` at `world_from_robot`: `grid` is the full grid (nothing
    /// evicted) and `graph` gives the current global graph, built only when a message or a frame
    /// needs it.
    pub fn on_scan(
        &mut self,
        frame: &SensorFrame,
        world_from_robot: &Pose2,
        grid: &OccupancyGrid,
        graph: impl Fn() -> Graph,
    ) -> Result<(), McapOutError> {
        let index = self.scans;
        self.scans += 1;
        self.trajectory
            .push([world_from_robot.x, world_from_robot.y]);
        self.last_pose = Some(*world_from_robot);
        self.last_time_s = frame.time_s;
        let every = self.options.mcap_map_every_scans.max(1);
        let want_map = index.is_multiple_of(every);
        let want_frame = self.animation.as_ref().is_some_and(|a| a.wants(index));
        let current = (want_frame || (want_map && self.mcap.is_some())).then(|| {
            let graph = graph();
            let raster = crate::mapping::full_raster(grid);
            (graph, raster)
        });
        if let Some(mcap) = &mut self.mcap {
            let t = frame.time_s;
            mcap.tf(t, WORLD_FRAME, "robot", world_from_robot)?;
            if let Some(truth) = &frame.truth {
                mcap.tf(t, WORLD_FRAME, "robot_true", truth)?;
            }
            mcap.scan(t, "robot", &frame.scan.robot_from_laser, &frame.scan)?;
            if let (true, Some((graph, raster))) = (want_map, &current) {
                if let Some(raster) = raster.as_ref().filter(|_| index >= self.next_map_scan) {
                    let map = map_raster(raster);
                    let cells = map.frame.width * map.frame.height;
                    self.next_map_scan = index + every * cells.div_ceil(MAP_CELLS_AT_FULL_RATE);
                    mcap.map(t, &map)?;
                }
                mcap.topology(t, &layer(graph, Some(grid)), &[])?;
            }
        }
        let for_frame = current.filter(|_| want_frame);
        if let (Some(animation), Some((graph, raster))) = (&mut self.animation, for_frame) {
            let figure = MapFigure {
                title: format!("scan {}", index + 1),
                raster: raster.as_ref().map(map_raster),
                walls_m: self.walls_m.clone(),
                graph: layer(&graph, Some(grid)),
                trajectory_m: self.trajectory.clone(),
                world_from_robot: Some(*world_from_robot),
                seam_spacing_m: Some(self.seam_spacing_m),
                ..MapFigure::default()
            };
            animation.push(figure);
        }
        Ok(())
    }

    /// The final figure and the recordings. `graph` is the final global graph, `raster` the full
    /// final grid, `overlay` the baseline graph chosen by `--overlay`, `corners` the confirmed
    /// landmarks and `feature_nodes_m` where their feature nodes sit on the graph's edges.
    #[allow(clippy::too_many_arguments)]
    pub fn finish(
        self,
        title: String,
        graph: &Graph,
        grid: &OccupancyGrid,
        raster: Option<&LocalRaster>,
        overlay: Option<&Graph>,
        corners: Vec<CornerMark>,
        feature_nodes_m: &[[f64; 2]],
    ) -> Result<Recorded, McapOutError> {
        let mut graph_layer = layer(graph, Some(grid));
        graph_layer
            .marks
            .extend(feature_nodes_m.iter().map(|&position_m| Mark {
                position_m,
                kind: MarkKind::Feature,
            }));
        let figure = MapFigure {
            title,
            raster: raster.map(map_raster),
            walls_m: self.walls_m,
            graph: graph_layer,
            corners,
            overlay: self.options.overlay.zip(overlay).map(|(kind, g)| Overlay {
                name: kind.name().to_owned(),
                graph: GraphLayer::from_graph(g),
            }),
            trajectory_m: self.trajectory,
            world_from_robot: self.last_pose,
            seam_spacing_m: Some(self.seam_spacing_m),
            ..MapFigure::default()
        };
        let mcap = match self.mcap {
            Some(mut mcap) => {
                let t = self.last_time_s;
                if let Some(raster) = raster {
                    mcap.map(t, &map_raster(raster))?;
                }
                mcap.topology(t, &figure.graph, &figure.corners)?;
                Some(mcap.finish()?.into_inner())
            }
            None => None,
        };
        let mut animation = self.animation;
        if let Some(animation) = &mut animation {
            animation.push(figure.clone());
        }
        Ok(Recorded {
            mcap,
            animation,
            figure,
        })
    }
}

/// The raster cropped to its known cells and a margin of 10 cells: whole windows would frame a
/// small room in metres of unknown.
fn map_raster(raster: &LocalRaster) -> MapRaster {
    const MARGIN: usize = 10;
    let full = MapRaster::from_bitgrids(raster.frame, &raster.free, &raster.occupied);
    let f = raster.frame;
    let known = raster.free.iter_ones().chain(raster.occupied.iter_ones());
    let Some([c0, r0, c1, r1]) = known.fold(None, |acc: Option<[usize; 4]>, (c, r)| {
        let [a, b, x, y] = acc.unwrap_or([c, r, c, r]);
        Some([a.min(c), b.min(r), x.max(c), y.max(r)])
    }) else {
        return full;
    };
    let (c0, r0) = (c0.saturating_sub(MARGIN), r0.saturating_sub(MARGIN));
    let (c1, r1) = (
        (c1 + MARGIN).min(f.width - 1),
        (r1 + MARGIN).min(f.height - 1),
    );
    let frame = RasterFrame {
        width: c1 - c0 + 1,
        height: r1 - r0 + 1,
        resolution_m: f.resolution_m,
        // The bottom row kept is r1.
        origin_m: [
            f.origin_m[0] + c0 as f64 * f.resolution_m,
            f.row_bottom_y_m(r1),
        ],
    };
    let cells = (r0..=r1)
        .flat_map(|row| (c0..=c1).map(move |col| (col, row)))
        .map(|(col, row)| full.cells[row * f.width + col])
        .collect();
    MapRaster { frame, cells }
}

/// What the figure draws of the hybrid map: the confirmed landmarks as corners, and where their
/// feature nodes sit in `graph_json`.
pub fn hybrid_marks(features: &FeatureRun, hybrid: &HybridMap) -> (Vec<CornerMark>, Vec<[f64; 2]>) {
    let corners = features
        .confirmed_landmarks()
        .iter()
        .map(|l| CornerMark {
            position_m: [l.x_m, l.y_m],
            alpha_rad: l.alpha_rad,
            kind: l.kind,
        })
        .collect();
    let feature_nodes_m = (hybrid.nodes.iter())
        .filter(|n| matches!(n.kind, HybridKind::Feature(_)))
        .map(|n| n.position_m)
        .collect();
    (corners, feature_nodes_m)
}

/// The graph as drawn, its end points next to unknown space marked as frontier ends.
fn layer(graph: &Graph, grid: Option<&OccupancyGrid>) -> GraphLayer {
    let mut layer = GraphLayer::from_graph(graph);
    let unknown = grid.and_then(|g| unknown_on(g, &graph.frame));
    if let Ok(frontier) = frontier_end_points(graph, unknown.as_ref()) {
        for node in frontier {
            if let Some(mark) = layer.marks.get_mut(node.0 as usize) {
                mark.kind = MarkKind::FrontierEnd;
            }
        }
    }
    layer
}
