//! The global map as a [`Graph`] on one raster, the form every later stage reads.

use crate::geom::RasterFrame;
use crate::grid::{CellIndex, CellRect};
use crate::thinning::BitGrid;
use crate::topology::{
    chain_edge, links_beyond_spanning_tree, listed_backwards, Graph, Node, NodeId,
    POLYLINE_TOLERANCE_CELLS,
};

use super::global_graph::{GlobalGraph, GlobalNode};
use super::skeleton_store::SkeletonStore;
use super::view::SkeletonView;
use crate::geom::row_major_key;

/// The global graph on the raster that bounds its skeleton, plus each node's stable id (by
/// index). Nodes are in the order of their stable ids; edges are oriented and sorted as
/// `extract_graph` does (from the lower id, by (from, to, cells)).
pub(crate) fn export(graph: &GlobalGraph, store: &SkeletonStore) -> (Graph, Vec<u32>) {
    let geometry = graph.geometry;
    let cell_m = geometry.cell_m();
    let all = store.all_cells();
    let Some(&first) = all.first() else {
        let frame = RasterFrame {
            width: 0,
            height: 0,
            resolution_m: cell_m,
            origin_m: [0.0, 0.0],
        };
        return (
            Graph {
                frame,
                nodes: Vec::new(),
                edges: Vec::new(),
            },
            Vec::new(),
        );
    };
    let mut bounds = CellRect::of_cell(first);
    for &cell in &all {
        bounds.include(cell);
    }
    let frame = RasterFrame {
        width: bounds.width() as usize,
        height: bounds.height() as usize,
        resolution_m: cell_m,
        origin_m: [bounds.min.x as f64 * cell_m, bounds.min.y as f64 * cell_m],
    };
    let global_nodes = graph.nodes();
    let stable_ids: Vec<u32> = global_nodes.iter().map(|n| n.id).collect();
    let nodes: Vec<Node> = global_nodes
        .iter()
        .enumerate()
        .map(|(i, n)| Node {
            id: NodeId(i as u32),
            kind: n.kind,
            position_m: n.position_m(&geometry),
            clearance_m: n.clearance_m(&geometry, store),
            cells: n.cells.iter().map(|&c| bounds.raster_cell(c)).collect(),
        })
        .collect();
    // No chain is longer than the skeleton.
    let oriented = oriented_chains(graph, store, &global_nodes, &stable_ids, all.len() + 1);
    let tolerance_m = POLYLINE_TOLERANCE_CELLS * cell_m;
    let clearance = |c: CellIndex| store.clearance_m(c).unwrap_or(f64::NAN);
    let edges = oriented
        .into_iter()
        .enumerate()
        .map(|(id, (from, to, _, path))| {
            let inner = &path[1..path.len() - 1];
            chain_edge(
                id,
                (&nodes[from as usize], &nodes[to as usize]),
                path.iter().map(|&c| geometry.cell_center(c)),
                inner.iter().map(|&c| clearance(c)),
                inner.iter().map(|&c| bounds.raster_cell(c)).collect(),
                tolerance_m,
            )
        })
        .collect();
    (
        Graph {
            frame,
            nodes,
            edges,
        },
        stable_ids,
    )
}

/// A chain between two nodes as the export lists it: from and to (dense ids), its cells'
/// row-major keys and its cells.
type OrientedChain = (u32, u32, Vec<(i64, i64)>, Vec<CellIndex>);

/// Every edge, from both of its ends (a link inside a node once): oriented as `extract_graph`
/// orients them, sorted, and deduplicated. Nodes are numbered by their index in `stable_ids`.
fn oriented_chains(
    graph: &GlobalGraph,
    store: &SkeletonStore,
    global_nodes: &[GlobalNode],
    stable_ids: &[u32],
    longest: usize,
) -> Vec<OrientedChain> {
    let empty = BitGrid::new(0, 0);
    let view = SkeletonView {
        dense: &empty,
        rect: CellRect {
            min: CellIndex::new(1, 1),
            max: CellIndex::new(0, 0),
        },
        store,
    };
    let dense_of = |id: u32| stable_ids.binary_search(&id).ok().map(|i| i as u32);
    let mut oriented = Vec::new();
    for (from, node) in global_nodes.iter().enumerate() {
        for mut path in edges_from(graph, &view, node, longest) {
            let last = path[path.len() - 1];
            let Some(to) = graph.node_at(last).and_then(dense_of) else {
                continue;
            };
            let from = from as u32;
            let mut keys: Vec<(i64, i64)> = path.iter().map(|&c| row_major_key(c)).collect();
            if listed_backwards(from, to, &keys) {
                keys.reverse();
                path.reverse();
                oriented.push((to, from, keys, path));
            } else {
                oriented.push((from, to, keys, path));
            }
        }
    }
    oriented.sort_unstable_by(|a, b| (a.0, a.1, &a.2).cmp(&(b.0, b.1, &b.2)));
    oriented.dedup_by(|a, b| (a.0, a.1, &a.2) == (b.0, b.1, &b.2));
    oriented
}

/// The edges that leave `node`, each as its path of cells from a cell of `node` to a node cell:
/// the chain out of each link to a cell that is not the node's, and the links between its own
/// cells beyond a spanning tree of them (self-loops round holes smaller than the node), as
/// `extract_graph` draws them.
/// No walk goes past `longest` cells: one that would is a graph the merge left inconsistent (its
/// repairs count says so), and is dropped rather than followed forever.
fn edges_from(
    graph: &GlobalGraph,
    view: &SkeletonView,
    node: &GlobalNode,
    longest: usize,
) -> Vec<Vec<CellIndex>> {
    let cells = &node.cells;
    let mut paths = Vec::new();
    for &a in cells.iter() {
        for next in view.linked(a) {
            if graph.node_at(next) == Some(node.id) {
                continue;
            }
            let (mut previous, mut current) = (a, next);
            let mut path = vec![a];
            while graph.node_at(current).is_none() && path.len() <= longest {
                path.push(current);
                match view.linked(current).find(|&j| j != previous) {
                    Some(following) => (previous, current) = (current, following),
                    None => break,
                }
            }
            if graph.node_at(current).is_some() {
                path.push(current);
                paths.push(path);
            }
        }
    }
    let local = |c: CellIndex| cells.iter().position(|&m| m == c);
    let inner =
        links_beyond_spanning_tree(cells.len(), |k| view.linked(cells[k]).filter_map(local));
    paths.extend(inner.into_iter().map(|(k, j)| vec![cells[k], cells[j]]));
    paths
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::WindowGeometry;
    use crate::mapping::retrace::retrace;
    use crate::topology::Cell;
    use crate::topology::{extract_graph, ClearanceMap, NodeKind};

    /// Each node as (kind, its cells) and each edge as (its ends' first cells, its cells), sorted:
    /// a graph's shape, whatever its ids.
    type Shape = (Vec<(String, Vec<Cell>)>, Vec<([Cell; 2], Vec<Cell>)>);

    fn shape(graph: &Graph) -> Shape {
        let mut nodes: Vec<(String, Vec<Cell>)> = (graph.nodes.iter())
            .map(|n| (format!("{:?}", n.kind), n.cells.clone()))
            .collect();
        nodes.sort();
        let mut edges: Vec<([Cell; 2], Vec<Cell>)> = (graph.edges.iter())
            .map(|e| {
                let first = |id: NodeId| graph.nodes[id.0 as usize].cells[0];
                let mut ends = [first(e.from), first(e.to)];
                ends.sort();
                let mut cells = e.cells.clone();
                cells.sort();
                (ends, cells)
            })
            .collect();
        edges.sort();
        (nodes, edges)
    }

    #[test]
    fn the_traced_edges_are_those_extract_graph_draws() {
        // Windows of 10 cells, so lines cross seams: a ring with no junction, junctions linked
        // to each other directly, a loop from a junction back to itself, a junction of eight
        // cells round a hole (links inside it beyond a spanning tree are self-loops), a full
        // 2 × 2 block, spurs, and a lone cell.
        let art = [
            "................................",
            ".#####.........#................",
            ".#...#.........#................",
            ".#...#......####.....#..........",
            ".#####.........#.....#..........",
            "...............#....###.........",
            "......#........#.....#..........",
            ".....###.......#.....#.....#....",
            "......#.........#.........###...",
            "......#..........#......###.###.",
            "......####.......##.......###...",
            "......#..#........#........#....",
            "......####........#.............",
            "..................#.............",
            "..#...............#...##........",
            "..................#...##........",
            "................................",
        ];
        let (width, height) = (art[0].len(), art.len());
        let mut skeleton = BitGrid::new(width, height);
        for (row, line) in art.iter().enumerate() {
            for (col, c) in line.chars().enumerate() {
                skeleton.set(col, row, c == '#');
            }
        }
        let rect = CellRect {
            min: CellIndex::new(0, 0),
            max: CellIndex::new(width as i64 - 1, height as i64 - 1),
        };
        let geometry = WindowGeometry::new(0.1, 10);
        let mut store = SkeletonStore::new(geometry, false);
        store.replace_zone(rect, rect, &skeleton, |_, _| Some(9));
        let mut graph = GlobalGraph::new(geometry);
        let view = SkeletonView {
            dense: &skeleton,
            rect,
            store: &store,
        };
        let stats = retrace(&mut graph, rect, &view, &store, 0.3);
        assert_eq!(stats.repairs, 0);
        let (ours, _) = export(&graph, &store);
        // Thinned once, on the raster the export chose: the skeleton's bounding box.
        let frame = ours.frame;
        let (min_x, min_y) = (
            (frame.origin_m[0] / 0.1).round() as usize,
            (frame.origin_m[1] / 0.1).round() as usize,
        );
        let top_row = height - (min_y + frame.height);
        let mut cropped = BitGrid::new(frame.width, frame.height);
        for (col, row) in skeleton.iter_ones() {
            cropped.set(col - min_x, row - top_row, true);
        }
        let no_walls = ClearanceMap::from_obstacles(&BitGrid::new(frame.width, frame.height), 0.1);
        let theirs = extract_graph(&cropped, &frame, &no_walls);
        assert_eq!(shape(&ours), shape(&theirs));
        // What the picture holds, so that the comparison covers it.
        for kind in [NodeKind::Ring, NodeKind::Isolated] {
            assert_eq!(ours.count_kind(kind), 1, "{kind:?}");
        }
        assert!(
            ours.nodes.iter().any(|n| n.cells.len() == 8),
            "the junction round a hole"
        );
        let loops = |inner: bool| {
            (ours.edges.iter()).any(|e| e.from == e.to && e.cells.is_empty() != inner)
        };
        assert!(
            loops(true) && loops(false),
            "a loop by a chain and one inside a junction"
        );
        let direct = (ours.edges.iter()).any(|e| e.from != e.to && e.cells.is_empty());
        assert!(direct, "a direct link");
    }
}
