//! Curve pieces between vertices → a [`Graph`]: vertices of degree ≠ 2 become nodes, chains of
//! pieces through degree-2 vertices become edges, a closed chain with no node gets a ring node.

use super::parabola::Site;
use crate::geom::{polyline_length_m, resample, RasterFrame};
use crate::topology::{Cell, Edge, EdgeId, Graph, Node, NodeId, NodeKind};

/// One curve of the diagram: its two vertices, its shape from `ends[0]` to `ends[1]`, and the
/// site it keeps its distance to (so clearance along it is exact).
pub(super) struct Piece {
    pub ends: [usize; 2],
    pub points: Vec<[f64; 2]>,
    pub site: Site,
}

/// An edge as walked: the pieces in order, each with whether it runs backwards.
struct Chain {
    from: usize,
    to: usize,
    pieces: Vec<(usize, bool)>,
}

/// The graph of `pieces` over vertices at `positions` (world metres), placed on `frame`. Node ids
/// follow image order of their positions (top row first, then x); edges run from the lower id,
/// sorted by (from, to, polyline). Node and edge cells are the cells of `frame` their points fall
/// in (edges sampled every half cell), without the cells of the edge's own nodes.
pub(super) fn graph_of_pieces(
    positions: &[[f64; 2]],
    pieces: &[Piece],
    frame: &RasterFrame,
) -> Graph {
    let mut incident: Vec<Vec<(usize, bool)>> = vec![Vec::new(); positions.len()];
    for (p, piece) in pieces.iter().enumerate() {
        incident[piece.ends[0]].push((p, false));
        incident[piece.ends[1]].push((p, true));
    }
    let key = |v: usize| (-positions[v][1], positions[v][0], v);
    let order = |a: &usize, b: &usize| {
        let (ka, kb) = (key(*a), key(*b));
        ka.0.total_cmp(&kb.0)
            .then(ka.1.total_cmp(&kb.1))
            .then(ka.2.cmp(&kb.2))
    };
    let mut node_vertices: Vec<usize> = (0..positions.len())
        .filter(|&v| !incident[v].is_empty() && incident[v].len() != 2)
        .collect();
    let mut kinds: Vec<NodeKind> = Vec::new();
    let mut is_node = vec![false; positions.len()];
    for &v in &node_vertices {
        is_node[v] = true;
    }
    let mut used = vec![false; pieces.len()];
    let mut chains = Vec::new();
    for &v in &node_vertices {
        for &(p, backwards) in &incident[v] {
            if !used[p] {
                chains.push(walk(
                    v, p, backwards, pieces, &incident, &is_node, &mut used,
                ));
            }
        }
    }
    kinds.extend(node_vertices.iter().map(|&v| match incident[v].len() {
        1 => NodeKind::End,
        _ => NodeKind::Junction,
    }));
    // Rings with no node: one ring node at the ring's first vertex in image order.
    for p in 0..pieces.len() {
        if used[p] {
            continue;
        }
        let mut ring = Vec::new();
        let (mut piece, mut at) = (p, pieces[p].ends[1]);
        loop {
            ring.push(at);
            let Some(&(next, backwards)) = incident[at].iter().find(|&&(q, _)| q != piece) else {
                break; // a one-piece ring: both incidences are `piece`
            };
            if next == p {
                break;
            }
            piece = next;
            at = pieces[next].ends[usize::from(!backwards)];
        }
        let Some(start) = ring.iter().copied().min_by(order) else {
            continue;
        };
        is_node[start] = true;
        node_vertices.push(start);
        kinds.push(NodeKind::Ring);
        let (q, backwards) = incident[start][0];
        chains.push(walk(
            start, q, backwards, pieces, &incident, &is_node, &mut used,
        ));
    }
    assemble(
        positions,
        pieces,
        &node_vertices,
        &kinds,
        chains,
        frame,
        order,
    )
}

fn walk(
    start: usize,
    first: usize,
    first_backwards: bool,
    pieces: &[Piece],
    incident: &[Vec<(usize, bool)>],
    is_node: &[bool],
    used: &mut [bool],
) -> Chain {
    let mut chain = vec![(first, first_backwards)];
    used[first] = true;
    let end_of = |p: usize, backwards: bool| pieces[p].ends[usize::from(!backwards)];
    let mut at = end_of(first, first_backwards);
    let mut came_by = first;
    while !is_node[at] {
        let Some(&(next, backwards)) = incident[at]
            .iter()
            .find(|&&(q, _)| q != came_by && !used[q])
        else {
            break;
        };
        used[next] = true;
        chain.push((next, backwards));
        came_by = next;
        at = end_of(next, backwards);
    }
    Chain {
        from: start,
        to: at,
        pieces: chain,
    }
}

/// A chain ready to be an edge: (from id, to id, polyline, pieces in order).
type Oriented = (u32, u32, Vec<[f64; 2]>, Vec<(usize, bool)>);

/// The graph: the nodes in image order, then the chains as edges, sorted.
fn assemble(
    positions: &[[f64; 2]],
    pieces: &[Piece],
    node_vertices: &[usize],
    kinds: &[NodeKind],
    chains: Vec<Chain>,
    frame: &RasterFrame,
    order: impl Fn(&usize, &usize) -> std::cmp::Ordering,
) -> Graph {
    let mut ranked: Vec<usize> = (0..node_vertices.len()).collect();
    ranked.sort_by(|&a, &b| order(&node_vertices[a], &node_vertices[b]));
    let mut id_of_vertex = vec![u32::MAX; positions.len()];
    let mut nodes = Vec::with_capacity(ranked.len());
    for (id, &k) in ranked.iter().enumerate() {
        let v = node_vertices[k];
        id_of_vertex[v] = id as u32;
        nodes.push(node_at(id, v, kinds[k], positions, pieces, &chains, frame));
    }
    let edges = oriented(chains, &id_of_vertex, pieces)
        .into_iter()
        .enumerate()
        .map(|(id, chain)| edge_of(id, chain, &nodes, pieces, frame))
        .collect();
    Graph {
        frame: *frame,
        nodes,
        edges,
    }
}

/// Node `id` at vertex `v`: its clearance is its distance to the nearest site of a piece ending
/// there.
fn node_at(
    id: usize,
    v: usize,
    kind: NodeKind,
    positions: &[[f64; 2]],
    pieces: &[Piece],
    chains: &[Chain],
    frame: &RasterFrame,
) -> Node {
    let position_m = positions[v];
    let clearance_m = chains
        .iter()
        .flat_map(|c| c.pieces.iter())
        .filter(|&&(p, _)| pieces[p].ends.contains(&v))
        .map(|&(p, _)| pieces[p].site.distance_m(position_m))
        .fold(f64::INFINITY, f64::min);
    Node {
        id: NodeId(id as u32),
        kind,
        position_m,
        clearance_m,
        cells: cell_of(frame, position_m).into_iter().collect(),
    }
}

/// The chains from their lower node id (a loop: from its lexicographically smaller direction),
/// sorted by (from, to, polyline).
fn oriented(chains: Vec<Chain>, id_of_vertex: &[u32], pieces: &[Piece]) -> Vec<Oriented> {
    let mut oriented: Vec<Oriented> = chains
        .into_iter()
        .map(|chain| {
            let (from, to) = (id_of_vertex[chain.from], id_of_vertex[chain.to]);
            let points = chain_points(pieces, &chain.pieces);
            let reversed: Vec<[f64; 2]> = points.iter().rev().copied().collect();
            let flip = from > to || (from == to && lexicographic(&reversed, &points).is_lt());
            if flip {
                let back = chain.pieces.iter().rev().map(|&(p, b)| (p, !b)).collect();
                (to, from, reversed, back)
            } else {
                (from, to, points, chain.pieces)
            }
        })
        .collect();
    oriented.sort_by(|a, b| {
        a.0.cmp(&b.0)
            .then(a.1.cmp(&b.1))
            .then(lexicographic(&a.2, &b.2))
    });
    oriented
}

/// Edge `id` of an oriented chain: its pieces sampled every half cell give its clearance (with
/// its nodes') and its cells, less its nodes' cells.
fn edge_of(
    id: usize,
    (from, to, polyline_m, chain): Oriented,
    nodes: &[Node],
    pieces: &[Piece],
    frame: &RasterFrame,
) -> Edge {
    let step_m = frame.resolution_m / 2.0;
    let (start, end) = (&nodes[from as usize], &nodes[to as usize]);
    let mut samples = vec![start.clearance_m, end.clearance_m];
    let mut cells: Vec<Cell> = Vec::new();
    for &(p, backwards) in &chain {
        let piece = &pieces[p];
        for point in resample(&oriented_points(piece, backwards), step_m) {
            samples.push(piece.site.distance_m(point));
            if let Some(cell) = cell_of(frame, point) {
                if cells.last() != Some(&cell) {
                    cells.push(cell);
                }
            }
        }
    }
    cells.retain(|c| !start.cells.contains(c) && !end.cells.contains(c));
    Edge::measured(
        EdgeId(id as u32),
        (NodeId(from), NodeId(to)),
        cells,
        polyline_length_m(&polyline_m),
        polyline_m,
        &samples,
    )
}

/// The cell of `frame` a world point falls in.
fn cell_of(frame: &RasterFrame, p: [f64; 2]) -> Option<Cell> {
    frame.cell_of_world(p).map(|(c, r)| Cell::new(c, r))
}

fn oriented_points(piece: &Piece, backwards: bool) -> Vec<[f64; 2]> {
    if backwards {
        piece.points.iter().rev().copied().collect()
    } else {
        piece.points.clone()
    }
}

fn chain_points(pieces: &[Piece], chain: &[(usize, bool)]) -> Vec<[f64; 2]> {
    let mut points: Vec<[f64; 2]> = Vec::new();
    for &(p, backwards) in chain {
        for point in oriented_points(&pieces[p], backwards) {
            if points.last() != Some(&point) {
                points.push(point);
            }
        }
    }
    points
}

fn lexicographic(a: &[[f64; 2]], b: &[[f64; 2]]) -> std::cmp::Ordering {
    for (p, q) in a.iter().zip(b) {
        let c = p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1]));
        if c.is_ne() {
            return c;
        }
    }
    a.len().cmp(&b.len())
}
