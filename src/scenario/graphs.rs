//! The four graphs a run measures side by side (thinning, pruned, gvg, grid_gvd) and their claim
//! counts, all from the run's final state.

use serde::Serialize;

use super::GraphKind;
use crate::grid::{LocalRaster, OccupancyGrid};
use crate::thinning::BitGrid;
use crate::topology::Graph;
use crate::truth::{
    grid_gvd, hausdorff_m, match_junctions, min_clearance_m, prune_indent_branches, ClaimCounts,
    ClaimSettings, GvgSettings, TruthError,
};
use crate::world::World;

/// The graphs of one run.
pub struct RunGraphs {
    /// The incremental global thinning graph: the paper's method, raw.
    pub thinning: Graph,
    /// `thinning` after the indent-pruning stage.
    pub pruned: Graph,
    /// The exact GVG of the world's static walls, on the batch raster; `None` when the walls do
    /// not make a Voronoi input (`gvg_error` says why).
    pub gvg: Option<Graph>,
    pub gvg_error: Option<String>,
    /// The brushfire GVD of the final grid's free space.
    pub grid_gvd: Graph,
    /// Unknown cells on the thinning graph's frame, for frontier end points.
    unknown_on_thinning: Option<BitGrid>,
    unknown_on_batch: BitGrid,
}

/// `claims` in report.json: the claim counts of each graph (`gvg` null without a GVG).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Claims {
    pub thinning: ClaimCounts,
    pub pruned: ClaimCounts,
    pub gvg: Option<ClaimCounts>,
    pub grid_gvd: ClaimCounts,
}

impl RunGraphs {
    /// Builds the baselines around `thinning`. `full_grid` holds every cell of the run (no
    /// eviction) and `batch` is its raster, the frame the baselines are drawn on.
    pub fn new(
        thinning: Graph,
        full_grid: &OccupancyGrid,
        batch: &LocalRaster,
        world: &World,
        claims: &ClaimSettings,
        gvg: &GvgSettings,
    ) -> Result<Self, TruthError> {
        let unknown_on_thinning = crate::grid::unknown_on(full_grid, &thinning.frame);
        let pruned = prune_indent_branches(&thinning, claims, unknown_on_thinning.as_ref())?;
        let (gvg, gvg_error) = match world.gvg(&batch.frame, gvg) {
            Ok(graph) => (Some(graph), None),
            Err(e) => (None, Some(e.to_string())),
        };
        // The GVD sees what thinning sees: every cell that is not free is an obstacle.
        let mut obstacles = batch.free.clone();
        obstacles.invert();
        let grid_gvd = grid_gvd(&obstacles, &batch.frame)?.graph;
        Ok(Self {
            thinning,
            pruned,
            gvg,
            gvg_error,
            grid_gvd,
            unknown_on_thinning,
            unknown_on_batch: batch.unknown.clone(),
        })
    }

    pub fn get(&self, kind: GraphKind) -> Option<&Graph> {
        match kind {
            GraphKind::Thinning => Some(&self.thinning),
            GraphKind::Pruned => Some(&self.pruned),
            GraphKind::Gvg => self.gvg.as_ref(),
            GraphKind::GridGvd => Some(&self.grid_gvd),
        }
    }

    /// Claim counts of every graph. The GVG is of the true walls, so it has no frontier.
    pub fn claims(&self, settings: &ClaimSettings) -> Result<Claims, TruthError> {
        let thinning_unknown = self.unknown_on_thinning.as_ref();
        Ok(Claims {
            thinning: ClaimCounts::of(&self.thinning, settings, thinning_unknown)?,
            pruned: ClaimCounts::of(&self.pruned, settings, thinning_unknown)?,
            gvg: match &self.gvg {
                Some(g) => Some(ClaimCounts::of(g, settings, None)?),
                None => None,
            },
            grid_gvd: ClaimCounts::of(&self.grid_gvd, settings, Some(&self.unknown_on_batch))?,
        })
    }
}

/// `graph_measures` in report.json: what each graph measures that is not a count (`gvg` null
/// without a GVG).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GraphMeasures {
    pub thinning: GraphMeasure,
    pub pruned: GraphMeasure,
    pub gvg: Option<GraphMeasure>,
    pub grid_gvd: GraphMeasure,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GraphMeasure {
    /// The smallest clearance on the graph, m (null for an empty graph).
    pub min_clearance_m: Option<f64>,
    /// The graph against the GVG of the true walls (null for the GVG, or without one).
    pub versus_gvg: Option<Versus>,
}

/// A graph against a reference graph.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Versus {
    /// Of the graph's junctions, the share matched one to one to the reference's within
    /// `claims.junction_tolerance_m` (1 when it has none).
    pub junction_precision: f64,
    /// Of the reference's junctions, the share matched (1 when it has none).
    pub junction_recall: f64,
    /// Hausdorff distance between the two drawings, m (null when one is empty).
    pub hausdorff_m: Option<f64>,
}

impl RunGraphs {
    /// `kind` against `reference`; `None` when either graph is missing.
    pub fn versus(
        &self,
        kind: GraphKind,
        reference: GraphKind,
        settings: &ClaimSettings,
    ) -> Result<Option<Versus>, TruthError> {
        let (Some(graph), Some(reference)) = (self.get(kind), self.get(reference)) else {
            return Ok(None);
        };
        let matched = match_junctions(graph, reference, settings.junction_tolerance_m())?;
        // Sampled every half cell: within a quarter cell of the continuous distance.
        let distance = hausdorff_m(graph, reference, graph.frame.resolution_m / 2.0)?;
        Ok(Some(Versus {
            junction_precision: matched.precision,
            junction_recall: matched.recall,
            hausdorff_m: Some(distance.symmetric_m()).filter(|d| d.is_finite()),
        }))
    }

    /// Every graph's measures.
    pub fn measures(&self, settings: &ClaimSettings) -> Result<GraphMeasures, TruthError> {
        let measure = |kind: GraphKind, graph: &Graph| -> Result<GraphMeasure, TruthError> {
            Ok(GraphMeasure {
                min_clearance_m: Some(min_clearance_m(graph)).filter(|c| c.is_finite()),
                versus_gvg: match kind {
                    GraphKind::Gvg => None,
                    _ => self.versus(kind, GraphKind::Gvg, settings)?,
                },
            })
        };
        Ok(GraphMeasures {
            thinning: measure(GraphKind::Thinning, &self.thinning)?,
            pruned: measure(GraphKind::Pruned, &self.pruned)?,
            gvg: match &self.gvg {
                Some(gvg) => Some(measure(GraphKind::Gvg, gvg)?),
                None => None,
            },
            grid_gvd: measure(GraphKind::GridGvd, &self.grid_gvd)?,
        })
    }
}

impl Claims {
    pub fn get(&self, kind: GraphKind) -> Option<&ClaimCounts> {
        match kind {
            GraphKind::Thinning => Some(&self.thinning),
            GraphKind::Pruned => Some(&self.pruned),
            GraphKind::Gvg => self.gvg.as_ref(),
            GraphKind::GridGvd => Some(&self.grid_gvd),
        }
    }
}
