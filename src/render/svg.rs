//! The `thinmap graph` figure: a map and its topological graph, drawn by the same layer as every
//! map figure (nodes by kind, legend, scale bar, 1 m grid).

use crate::geom::{CellState, RasterFrame};
use crate::topology::{Graph, NodeKind};

use super::{FigureLimits, GraphLayer, MapFigure, MapRaster, RenderError};

/// The figure of `cells` (row-major in image order over `frame`; a missing cell is unknown) and
/// `graph` on them, titled with the graph's counts.
pub fn graph_figure(frame: &RasterFrame, cells: &[CellState], graph: &Graph) -> MapFigure {
    let cells = (0..frame.width * frame.height)
        .map(|i| cells.get(i).copied().unwrap_or(CellState::Unknown))
        .collect();
    MapFigure {
        title: format!(
            "{} nodes ({} junctions, {} ends), {} edges, cycle rank {}",
            graph.nodes.len(),
            graph.count_kind(NodeKind::Junction),
            graph.count_kind(NodeKind::End),
            graph.edges.len(),
            graph.cycle_rank()
        ),
        raster: Some(MapRaster {
            frame: *frame,
            cells,
        }),
        graph: GraphLayer::from_graph(graph),
        ..MapFigure::default()
    }
}

/// [`graph_figure`] as SVG, at the default size limits.
pub fn graph_svg(
    frame: &RasterFrame,
    cells: &[CellState],
    graph: &Graph,
) -> Result<String, RenderError> {
    graph_figure(frame, cells, graph).to_svg(&FigureLimits::default())
}
