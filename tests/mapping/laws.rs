//! The merge laws, checked after every scan.

use std::collections::{BTreeMap, BTreeSet};

use thinmap::grid::{CellIndex, CellRect};
use thinmap::mapping::{GraphSummary, Mapper, ScanStats};
use thinmap::thinning::BitGrid;
use thinmap::topology::{extract_graph, ClearanceMap, Graph, NodeKind};

/// The laws of the merged global graph:
/// - every edge's endpoints exist, node ids are unique;
/// - every skeleton cell is in exactly one node or edge (no duplicated nodes, no doubled or
///   dangling edges, nothing left untraced);
/// - the graph is the one `extract_graph` draws from the global skeleton (same node kinds,
///   edges and cycle rank).
pub fn assert_merge_laws(mapper: &Mapper) {
    let (graph, ids) = mapper.graph_with_ids();
    let unique: BTreeSet<u32> = ids.iter().copied().collect();
    assert_eq!(unique.len(), ids.len(), "node ids are unique");
    for edge in &graph.edges {
        assert!(
            graph.node(edge.from).is_some() && graph.node(edge.to).is_some(),
            "edge {edge:?} has both endpoints"
        );
    }
    let mut owner = BTreeMap::new();
    for node in &graph.nodes {
        for &cell in &node.cells {
            assert!(
                owner.insert(cell, ()).is_none(),
                "cell {cell:?} in two elements"
            );
        }
    }
    for edge in &graph.edges {
        for &cell in &edge.cells {
            assert!(
                owner.insert(cell, ()).is_none(),
                "cell {cell:?} in two elements"
            );
        }
    }
    let Some((skeleton, _)) = mapper.skeleton() else {
        assert!(graph.nodes.is_empty() && graph.edges.is_empty());
        return;
    };
    assert_eq!(
        owner.len(),
        skeleton.count_ones(),
        "every skeleton cell is traced once"
    );
    let batch = extract_graph(
        &skeleton,
        &graph.frame,
        &ClearanceMap::from_obstacles(&BitGrid::new(skeleton.width(), skeleton.height()), 0.1),
    );
    assert_eq!(GraphSummary::of(&graph), GraphSummary::of(&batch));
    for kind in [NodeKind::Isolated, NodeKind::Ring] {
        assert_eq!(graph.count_kind(kind), batch.count_kind(kind), "{kind:?}");
    }
    assert_eq!(edge_shapes(&graph), edge_shapes(&batch), "the same edges");
}

/// Each edge as the sorted set of its cells and its end cells' anchors, for comparing graphs
/// whose ids differ.
fn edge_shapes(graph: &Graph) -> Vec<Vec<(u32, u32)>> {
    let mut shapes: Vec<Vec<(u32, u32)>> = graph
        .edges
        .iter()
        .map(|e| {
            let anchor = |id| {
                graph
                    .node(id)
                    .map_or((0, 0), |n| (n.cells[0].row, n.cells[0].col))
            };
            let mut cells: Vec<(u32, u32)> = e.cells.iter().map(|c| (c.row, c.col)).collect();
            cells.sort_unstable();
            let mut ends = [anchor(e.from), anchor(e.to)];
            ends.sort_unstable();
            cells.extend(ends);
            cells
        })
        .collect();
    shapes.sort_unstable();
    shapes
}

/// Every node as (id, cells).
pub fn snapshot(mapper: &Mapper) -> BTreeMap<u32, Vec<CellIndex>> {
    mapper
        .nodes()
        .into_iter()
        .map(|n| (n.id, n.cells.to_vec()))
        .collect()
}

/// Nodes wholly outside the scan's dirty rectangle keep their id and cells.
pub fn assert_ids_stable(
    before: &BTreeMap<u32, Vec<CellIndex>>,
    mapper: &Mapper,
    stats: &ScanStats,
) {
    let after = snapshot(mapper);
    let Some(dirty) = stats.dirty else {
        assert_eq!(&after, before);
        return;
    };
    let outside = |cells: &[CellIndex]| cells.iter().all(|&c| !dirty.contains(c));
    for (id, cells) in before {
        if outside(cells) {
            assert_eq!(
                after.get(id),
                Some(cells),
                "node {id} far from the scan kept its id"
            );
        }
    }
}

/// The skeleton cells per column inside `band` (the most of any column).
pub fn max_cells_per_column(mapper: &Mapper, band: CellRect) -> usize {
    let Some((skeleton, rect)) = mapper.skeleton() else {
        return 0;
    };
    let mut per_column = BTreeMap::new();
    for (col, row) in skeleton.iter_ones() {
        let cell = CellIndex::new(rect.min.x + col as i64, rect.max.y - row as i64);
        if band.contains(cell) {
            *per_column.entry(cell.x).or_insert(0usize) += 1;
        }
    }
    per_column.values().copied().max().unwrap_or(0)
}
