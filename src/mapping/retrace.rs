//! The merge: replace the nodes the global graph had around a patched zone of the skeleton by
//! those of the patched skeleton, walking its chains out to the nodes that did not change.

use std::collections::BTreeMap;

use crate::grid::{CellIndex, CellRect};
use crate::topology::NodeKind;

use super::global_graph::GlobalGraph;
use super::skeleton_store::SkeletonStore;
use super::tracer::{retire, MergeStats, Tracer};
use super::view::SkeletonView;
use crate::fast_hash::FastSet;
use crate::geom::row_major_key;

/// Re-derives the nodes around `dirty`, whose skeleton was just patched. `dirty` must contain the
/// patched zone grown by two cells (a cell's links depend on its 3 × 3 neighbourhood, and a
/// cluster's membership on its cells' links), so that every node wholly outside it is unchanged,
/// and so is every chain of the skeleton outside it. `view` must cover `dirty` densely.
pub(crate) fn retrace(
    graph: &mut GlobalGraph,
    dirty: CellRect,
    view: &SkeletonView,
    store: &SkeletonStore,
    id_match_radius_m: f64,
) -> MergeStats {
    let mut stats = MergeStats::default();
    // 1. The nodes with a cell in the zone go. Edges need nothing: they are the chains between
    // node cells, and those outside the zone did not change.
    let mut doomed = BTreeMap::new();
    for key in store.window_keys_over(dirty) {
        for (cell, n) in graph.node_cells_in(key) {
            if dirty.contains(cell) {
                doomed.entry(n).or_insert(cell);
            }
        }
    }
    let mut retired = Vec::new();
    let mut outside: Vec<CellIndex> = retire(graph, &doomed, &mut retired, &mut stats)
        .into_iter()
        .filter(|&c| !dirty.contains(c))
        .collect();
    outside.sort_unstable_by_key(|&c| row_major_key(c));

    // 2. The nodes of the dirty zone, from the patched skeleton, and of what removed nodes had
    // outside it (a junction whose cells there the zone's own cells do not reach).
    let cells: Vec<CellIndex> = dense_cells_in(view, dirty);
    let mut tracer = Tracer {
        graph,
        view,
        retired,
        id_match_radius_m,
        stats,
        visited: FastSet::default(),
    };
    let mut seen = FastSet::default();
    for &cell in cells.iter().chain(&outside) {
        if tracer.graph.node_at(cell).is_some() {
            continue;
        }
        match view.degree(cell) {
            0 => tracer.add_node(vec![cell], NodeKind::Isolated),
            1 => tracer.add_node(vec![cell], NodeKind::End),
            2 => {}
            _ if !seen.contains(&cell) => tracer.add_junctions(cell, &mut seen),
            _ => {}
        }
    }
    // 3. Every chain through the zone, walked out to its nodes: one that closes on itself
    // without meeting a node is a ring and gets one.
    for &cell in &cells {
        if tracer.graph.node_at(cell).is_none()
            && !tracer.visited.contains(&cell)
            && view.degree(cell) == 2
        {
            tracer.walk_chain(cell);
        }
    }
    tracer.stats
}

/// The skeleton cells of `dirty` in row-major order (top row first), read from the dense raster.
fn dense_cells_in(view: &SkeletonView, dirty: CellRect) -> Vec<CellIndex> {
    let rect = view.rect;
    view.dense
        .iter_ones()
        .map(|(col, row)| rect.cell_at(col, row))
        .filter(|&c| dirty.contains(c))
        .collect()
}
