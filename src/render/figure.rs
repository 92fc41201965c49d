//! The map figure as plain data (what the paper's Figs. 10-13 show): the occupancy raster, true
//! walls, the topological graph with nodes by kind, corners, the robot's path and pose, window
//! seams, a reference grid and an optional baseline graph. [`MapFigure::scene`] lays it out.

use crate::features::{Corner, CornerKind};
use crate::geom::{CellState, Pose2, RasterFrame};
use crate::thinning::BitGrid;
use crate::topology::{Graph, NodeKind};

use super::colour::{self, Rgb};

/// What a marked point of a graph stands for; drawn in a shape and colour of its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum MarkKind {
    Junction,
    End,
    /// An end next to unknown space: an exit, not a defect.
    FrontierEnd,
    /// A feature node (a corner or line landmark placed on an edge).
    Feature,
    Isolated,
    /// The node placed on a ring without a junction.
    Ring,
}

impl MarkKind {
    pub const ALL: [MarkKind; 6] = [
        MarkKind::Junction,
        MarkKind::End,
        MarkKind::FrontierEnd,
        MarkKind::Feature,
        MarkKind::Isolated,
        MarkKind::Ring,
    ];

    pub fn of_node(kind: NodeKind) -> Self {
        match kind {
            NodeKind::Junction => MarkKind::Junction,
            NodeKind::End => MarkKind::End,
            NodeKind::Isolated => MarkKind::Isolated,
            NodeKind::Ring => MarkKind::Ring,
        }
    }

    pub fn colour(self) -> Rgb {
        match self {
            MarkKind::Junction => colour::JUNCTION,
            MarkKind::End => colour::END,
            MarkKind::FrontierEnd => colour::FRONTIER_END,
            MarkKind::Feature => colour::FEATURE,
            MarkKind::Isolated => colour::ISOLATED,
            MarkKind::Ring => colour::RING,
        }
    }

    /// The legend's word for it (also the MCAP entity id prefix).
    pub fn label(self) -> &'static str {
        match self {
            MarkKind::Junction => "junction",
            MarkKind::End => "end",
            MarkKind::FrontierEnd => "frontier end",
            MarkKind::Feature => "feature",
            MarkKind::Isolated => "isolated",
            MarkKind::Ring => "ring",
        }
    }
}

/// A marked point in world metres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mark {
    pub position_m: [f64; 2],
    pub kind: MarkKind,
}

/// A graph as drawn: edges as world polylines and its nodes (or any other points) as marks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GraphLayer {
    pub edges_m: Vec<Vec<[f64; 2]>>,
    pub marks: Vec<Mark>,
}

impl GraphLayer {
    /// Edges as their simplified polylines, nodes marked by their kind. Re-kind marks afterwards
    /// (frontier ends, feature nodes) by editing `marks`, which keeps the graph's node order.
    pub fn from_graph(graph: &Graph) -> Self {
        Self {
            edges_m: graph.edges.iter().map(|e| e.polyline_m.clone()).collect(),
            marks: graph
                .nodes
                .iter()
                .map(|n| Mark {
                    position_m: n.position_m,
                    kind: MarkKind::of_node(n.kind),
                })
                .collect(),
        }
    }
}

/// A corner C(x, y, α): drawn as a dot with a tick along α (into free space).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CornerMark {
    pub position_m: [f64; 2],
    pub alpha_rad: f64,
    pub kind: CornerKind,
}

impl From<&Corner> for CornerMark {
    fn from(corner: &Corner) -> Self {
        Self {
            position_m: corner.point_m(),
            alpha_rad: corner.alpha_rad,
            kind: corner.kind,
        }
    }
}

/// An occupancy raster: cells row-major in image order over `frame`.
#[derive(Clone, Debug, PartialEq)]
pub struct MapRaster {
    pub frame: RasterFrame,
    pub cells: Vec<CellState>,
}

impl MapRaster {
    /// From the grid's free and occupied rasters (both covering `frame`); every other cell is
    /// unknown.
    pub fn from_bitgrids(frame: RasterFrame, free: &BitGrid, occupied: &BitGrid) -> Self {
        let cells = (0..frame.height)
            .flat_map(|row| (0..frame.width).map(move |col| (col, row)))
            .map(|(col, row)| {
                if occupied.get(col, row) {
                    CellState::Occupied
                } else if free.get(col, row) {
                    CellState::Free
                } else {
                    CellState::Unknown
                }
            })
            .collect();
        Self { frame, cells }
    }

    /// Lower-left and upper-right corners of the raster (m).
    pub fn bounds_m(&self) -> [[f64; 2]; 2] {
        let f = &self.frame;
        [
            f.origin_m,
            [
                f.origin_m[0] + f.width as f64 * f.resolution_m,
                f.origin_m[1] + f.height as f64 * f.resolution_m,
            ],
        ]
    }
}

/// A baseline graph drawn over the map in [`colour::OVERLAY`], named in the legend.
#[derive(Clone, Debug, PartialEq)]
pub struct Overlay {
    /// `gvg`, `grid_gvd`, `pruned`, …
    pub name: String,
    pub graph: GraphLayer,
}

/// Everything a map figure shows. Empty parts are simply not drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct MapFigure {
    pub title: String,
    pub raster: Option<MapRaster>,
    /// True walls as segments (m), where the world is known.
    pub walls_m: Vec<[[f64; 2]; 2]>,
    pub graph: GraphLayer,
    pub overlay: Option<Overlay>,
    pub corners: Vec<CornerMark>,
    /// The robot's positions, in order (m).
    pub trajectory_m: Vec<[f64; 2]>,
    /// The final pose: drawn as a circle with its heading.
    pub world_from_robot: Option<Pose2>,
    /// Radius of the robot's circle (m; default 0.25, a Pioneer 2 DX).
    pub robot_radius_m: f64,
    /// Window seams lie on multiples of this (m; default none).
    pub seam_spacing_m: Option<f64>,
    /// The dashed reference grid's spacing (m; default 1, as in the paper).
    pub reference_grid_m: Option<f64>,
}

impl Default for MapFigure {
    fn default() -> Self {
        Self {
            title: String::new(),
            raster: None,
            walls_m: Vec::new(),
            graph: GraphLayer::default(),
            overlay: None,
            corners: Vec::new(),
            trajectory_m: Vec::new(),
            world_from_robot: None,
            robot_radius_m: 0.25,
            seam_spacing_m: None,
            reference_grid_m: Some(1.0),
        }
    }
}

impl MapFigure {
    /// The smallest box holding everything drawn, as [lower-left, upper-right] (m); `None` for
    /// an empty figure.
    pub fn bounds_m(&self) -> Option<[[f64; 2]; 2]> {
        let mut points: Vec<[f64; 2]> = Vec::new();
        if let Some(raster) = &self.raster {
            points.extend(raster.bounds_m());
        }
        points.extend(self.walls_m.iter().flatten());
        let layers = std::iter::once(&self.graph).chain(self.overlay.iter().map(|o| &o.graph));
        for layer in layers {
            points.extend(layer.edges_m.iter().flatten());
            points.extend(layer.marks.iter().map(|m| m.position_m));
        }
        points.extend(self.corners.iter().map(|c| c.position_m));
        points.extend(&self.trajectory_m);
        if let Some(pose) = self.world_from_robot {
            let r = self.robot_radius_m;
            points.extend([[pose.x - r, pose.y - r], [pose.x + r, pose.y + r]]);
        }
        let finite = points
            .into_iter()
            .filter(|p| p[0].is_finite() && p[1].is_finite());
        finite.fold(None, |acc, p| {
            let [lo, hi] = acc.unwrap_or([p, p]);
            Some([
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            ])
        })
    }
}
