//! The GVG of the true geometry: the medial axis of free space, from the exact Voronoi diagram
//! of the wall segments (boostvoronoi, a port of Boost.Polygon's sweep line).
//!
//! Kept: the primary, finite Voronoi edges that lie in free space. Dropped: secondary edges (a
//! segment and its own end point: the perpendicular at the end, not part of the medial axis),
//! edges whose middle is not free (inside solids), and, unless turned off, the edges of the
//! unbounded face (outside the building). So the GVG runs into every convex corner of free space
//! (a room's corner: the bisector of its two walls ends there, clearance 0) and grows a meet point
//! at every indent however shallow.
//!
//! The result is a [`Graph`] on the caller's raster frame, built directly from the exact curves
//! rather than by rasterizing them: node positions are Voronoi vertices, clearance is the exact
//! distance to the walls, polylines follow the parabolic arcs within the arc tolerance. A raster
//! would merge or drop the short edges an indent of less than a cell or two grows, which are the
//! artefacts the paper talks about. The metrics read only positions, degrees, clearance and
//! polylines in metres (δ is converted with the frame's cell size), so they compare the GVG and
//! the thinning graph on the same ground. Node and edge cells are the frame cells the curves pass
//! through (unlike a skeleton graph, two edges may share a cell near a junction).

use std::collections::BTreeMap;

use boostvoronoi::prelude::{Builder, CellIndex, Diagram, Edge, SourceCategory};
use boostvoronoi::BvError;

use super::chains::{graph_of_pieces, Piece};
use super::parabola::{parabola_arc, Site};
use super::{GvgSettings, TruthError};
use crate::geom::RasterFrame;
use crate::topology::Graph;
use crate::world::World;

/// Voronoi input units per metre: coordinates are rounded to 0.1 mm integers.
pub const GVG_UNITS_PER_M: f64 = 10_000.0;
/// Largest coordinate the integer input holds with room for the sweep's arithmetic (m).
const MAX_INPUT_M: f64 = 20_000.0;
/// Vertices closer than this are one vertex (m): boostvoronoi leaves zero-length edges where
/// four sites are co-circular.
const SAME_VERTEX_M: f64 = 1e-9;

/// The GVG of `segments` (wall segments in world metres, meeting only at their end points),
/// keeping edges whose middle `is_free`, as a [`Graph`] on `frame` (see the module doc).
pub fn gvg_of_segments(
    segments: &[[[f64; 2]; 2]],
    is_free: impl Fn([f64; 2]) -> bool,
    frame: &RasterFrame,
    settings: &GvgSettings,
) -> Result<Graph, TruthError> {
    let lines = quantize(segments)?;
    check_meet_only_at_ends(&lines)?;
    let failed = |source: BvError| TruthError::Voronoi {
        segments: lines.len(),
        source,
    };
    let diagram = Builder::<i32>::default()
        .with_segments(lines.iter())
        .and_then(Builder::build)
        .map_err(failed)?;
    let (positions, pieces) = pieces_of(&diagram, &lines, is_free, settings).map_err(failed)?;
    Ok(graph_of_pieces(&positions, &pieces, frame))
}

impl World {
    /// The GVG of this world's static walls ([`World::wall_segments`]) on `frame`: free space is
    /// what no static solid covers. Movable objects are neither walls nor solids here, as
    /// `wall_segments` leaves them out; a GVG of the world at some time would add their outlines.
    pub fn gvg(&self, frame: &RasterFrame, settings: &GvgSettings) -> Result<Graph, TruthError> {
        let segments: Vec<[[f64; 2]; 2]> =
            self.wall_segments().iter().map(|s| [s.a, s.b]).collect();
        let is_free = |p| !self.solids.iter().any(|s| s.contains(p));
        gvg_of_segments(&segments, is_free, frame, settings)
    }
}

/// Rounds to integer units, drops segments that collapse to a point, and duplicates.
fn quantize(segments: &[[[f64; 2]; 2]]) -> Result<Vec<[i32; 4]>, TruthError> {
    let mut lines = Vec::with_capacity(segments.len());
    for (segment, s) in segments.iter().enumerate() {
        let mut q = [0i32; 4];
        for (k, value_m) in [s[0][0], s[0][1], s[1][0], s[1][1]].into_iter().enumerate() {
            if !(value_m.is_finite() && value_m.abs() <= MAX_INPUT_M) {
                return Err(TruthError::Coordinate {
                    segment,
                    value_m,
                    bound_m: MAX_INPUT_M,
                });
            }
            q[k] = (value_m * GVG_UNITS_PER_M).round() as i32;
        }
        if q[..2] != q[2..] {
            // One direction per segment, so reversed duplicates meet in the dedup.
            lines.push(if (q[0], q[1]) <= (q[2], q[3]) {
                q
            } else {
                [q[2], q[3], q[0], q[1]]
            });
        }
    }
    lines.sort_unstable();
    lines.dedup();
    Ok(merge_collinear(lines))
}

/// Side of the buckets that find segments near each other, input units (1 m).
const BUCKET_UNITS: i64 = GVG_UNITS_PER_M as i64;

/// Refuses segments that overlap or cross other than at a shared end point. boostvoronoi does
/// not check this, and on such input its answer is not only wrong but varies from call to call
/// (its beach line is a randomized skip list): an error is the only deterministic answer.
fn check_meet_only_at_ends(lines: &[[i32; 4]]) -> Result<(), TruthError> {
    let mut buckets: BTreeMap<(i64, i64), Vec<usize>> = BTreeMap::new();
    for (i, l) in lines.iter().enumerate() {
        let b = |v: i32| i64::from(v).div_euclid(BUCKET_UNITS);
        for x in b(l[0].min(l[2]))..=b(l[0].max(l[2])) {
            for y in b(l[1].min(l[3]))..=b(l[1].max(l[3])) {
                buckets.entry((x, y)).or_default().push(i);
            }
        }
    }
    for members in buckets.values() {
        for (k, &i) in members.iter().enumerate() {
            for &j in &members[k + 1..] {
                if improper_contact(&lines[i], &lines[j]) {
                    let metres = |l: &[i32; 4]| l.map(|v| f64::from(v) / GVG_UNITS_PER_M);
                    return Err(TruthError::Overlap {
                        a: metres(&lines[i]),
                        b: metres(&lines[j]),
                    });
                }
            }
        }
    }
    Ok(())
}

/// Whether two segments share any point but a common end point (exact, in integers).
fn improper_contact(s: &[i32; 4], t: &[i32; 4]) -> bool {
    let p = |l: &[i32; 4], k: usize| [i64::from(l[2 * k]), i64::from(l[2 * k + 1])];
    let (a, b, c, d) = (p(s, 0), p(s, 1), p(t, 0), p(t, 1));
    let side = |o: [i64; 2], q: [i64; 2], r: [i64; 2]| {
        ((q[0] - o[0]) * (r[1] - o[1]) - (q[1] - o[1]) * (r[0] - o[0])).signum()
    };
    let on = |q: [i64; 2], e0: [i64; 2], e1: [i64; 2]| {
        side(e0, e1, q) == 0
            && (e0[0].min(e1[0])..=e0[0].max(e1[0])).contains(&q[0])
            && (e0[1].min(e1[1])..=e0[1].max(e1[1])).contains(&q[1])
    };
    let crossing = side(a, b, c) * side(a, b, d) < 0 && side(c, d, a) * side(c, d, b) < 0;
    let touching = [(c, a, b), (d, a, b), (a, c, d), (b, c, d)]
        .into_iter()
        .any(|(q, e0, e1)| on(q, e0, e1) && q != e0 && q != e1);
    crossing || touching
}

/// Joins segments that continue each other in a straight line through a point no other segment
/// touches. Outlines of merged solids are cut wherever solids meet, and the bisector of two
/// collinear pieces is the perpendicular at their common point: a Voronoi edge from the middle
/// of a flat wall that the medial axis does not have.
fn merge_collinear(lines: Vec<[i32; 4]>) -> Vec<[i32; 4]> {
    let ends = |l: &[i32; 4]| [(l[0], l[1]), (l[2], l[3])];
    let mut at: BTreeMap<(i32, i32), Vec<usize>> = BTreeMap::new();
    for (i, l) in lines.iter().enumerate() {
        for p in ends(l) {
            at.entry(p).or_default().push(i);
        }
    }
    let far_end = |i: usize, p: (i32, i32)| {
        let [a, b] = ends(&lines[i]);
        if a == p {
            b
        } else {
            a
        }
    };
    let is_joint = |p: (i32, i32), members: &[usize]| {
        let [s, t] = members else { return false };
        let (q, r) = (far_end(*s, p), far_end(*t, p));
        let (u, v) = (
            [i64::from(q.0 - p.0), i64::from(q.1 - p.1)],
            [i64::from(r.0 - p.0), i64::from(r.1 - p.1)],
        );
        u[0] * v[1] - u[1] * v[0] == 0 && u[0] * v[0] + u[1] * v[1] < 0
    };
    let joints: std::collections::BTreeSet<(i32, i32)> = at
        .iter()
        .filter(|(p, m)| is_joint(**p, m))
        .map(|(p, _)| *p)
        .collect();
    let mut used = vec![false; lines.len()];
    let mut out = Vec::with_capacity(lines.len());
    for start in 0..lines.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        // Walk both ways through joints to the chain's two ends.
        let mut tips = ends(&lines[start]);
        for tip in &mut tips {
            let mut came_by = start;
            while joints.contains(tip) {
                let Some(&next) = at[tip].iter().find(|&&j| j != came_by) else {
                    break;
                };
                if used[next] {
                    break;
                }
                used[next] = true;
                *tip = far_end(next, *tip);
                came_by = next;
            }
        }
        let [a, b] = tips;
        out.push(if a <= b {
            [a.0, a.1, b.0, b.1]
        } else {
            [b.0, b.1, a.0, a.1]
        });
    }
    out.sort_unstable();
    out
}

/// The diagram's vertices (world metres; those closer than [`SAME_VERTEX_M`] are one) and the
/// pieces of the edges kept (see the module doc).
fn pieces_of(
    diagram: &Diagram,
    lines: &[[i32; 4]],
    is_free: impl Fn([f64; 2]) -> bool,
    settings: &GvgSettings,
) -> Result<(Vec<[f64; 2]>, Vec<Piece>), BvError> {
    let vertices = diagram.vertices();
    let mut positions: Vec<[f64; 2]> = vertices
        .iter()
        .map(|v| [v.x() / GVG_UNITS_PER_M, v.y() / GVG_UNITS_PER_M])
        .collect();
    let mut ends = Vec::with_capacity(diagram.edges().len());
    for edge in diagram.edges() {
        ends.push((edge.vertex0(), diagram.edge_get_vertex1(edge.id())?));
    }
    let exterior = if settings.drop_unbounded_face() {
        unbounded_face(diagram, &ends)?
    } else {
        vec![false; vertices.len()]
    };
    let mut same = UnionFind::new(vertices.len());
    let mut pieces = Vec::new();
    for (edge, &(v0, v1)) in diagram.edges().iter().zip(&ends) {
        let twin = edge.twin()?;
        let (Some(v0), Some(v1)) = (v0, v1) else {
            continue; // infinite: outside any enclosed space
        };
        let (v0, v1) = (v0.usize(), v1.usize());
        if twin.usize() < edge.id().usize() {
            continue;
        }
        let (p0, p1) = (positions[v0], positions[v1]);
        if (p0[0] - p1[0]).hypot(p0[1] - p1[1]) < SAME_VERTEX_M {
            same.union(v0, v1);
            continue;
        }
        if !edge.is_primary() || exterior[v0] || exterior[v1] {
            continue;
        }
        let between = ([v0, v1], [p0, p1]);
        pieces.extend(piece_of(diagram, lines, edge, between, &is_free, settings)?);
    }
    for piece in &mut pieces {
        piece.ends = piece.ends.map(|v| same.root(v));
    }
    for v in 0..positions.len() {
        positions[v] = positions[same.root(v)];
    }
    Ok((positions, pieces))
}

/// The piece a primary, finite edge makes between its vertices `ends` (indices, positions): a
/// parabolic arc within the arc tolerance where a point site faces a segment, else a straight
/// line. `None` when a side is no input line's or the middle is not free.
fn piece_of(
    diagram: &Diagram,
    lines: &[[i32; 4]],
    edge: &Edge,
    (ends, [p0, p1]): ([usize; 2], [[f64; 2]; 2]),
    is_free: &impl Fn([f64; 2]) -> bool,
    settings: &GvgSettings,
) -> Result<Option<Piece>, BvError> {
    let (Some(own), Some(other)) = (
        site_of(diagram, lines, edge.cell()?)?,
        site_of(diagram, lines, diagram.edge_get_cell(edge.twin()?)?)?,
    ) else {
        return Ok(None);
    };
    let points = match (own, other) {
        (Site::Point(focus), Site::Segment(a, b)) | (Site::Segment(a, b), Site::Point(focus))
            if edge.is_curved() =>
        {
            parabola_arc(focus, a, b, p0, p1, settings.arc_tolerance_m())
        }
        _ => vec![p0, p1],
    };
    if !is_free(middle(&points)) {
        return Ok(None);
    }
    Ok(Some(Piece {
        ends,
        points,
        site: own,
    }))
}

/// The site of a cell (world metres): an input line, or one of its end points; `None` for a
/// cell of no input line.
fn site_of(
    diagram: &Diagram,
    lines: &[[i32; 4]],
    cell_id: CellIndex,
) -> Result<Option<Site>, BvError> {
    let metres = |v: i32| f64::from(v) / GVG_UNITS_PER_M;
    let cell = diagram.cell(cell_id)?;
    let Some(l) = lines.get(cell.source_index().usize()) else {
        return Ok(None);
    };
    let (a, b) = ([metres(l[0]), metres(l[1])], [metres(l[2]), metres(l[3])]);
    Ok(Some(match cell.source_category() {
        SourceCategory::SegmentStart | SourceCategory::SinglePoint => Site::Point(a),
        SourceCategory::SegmentEnd => Site::Point(b),
        SourceCategory::Segment => Site::Segment(a, b),
    }))
}

/// The middle of a polyline by vertex count (inside the face the curve lies in: a Voronoi edge
/// never crosses a site).
fn middle(points: &[[f64; 2]]) -> [f64; 2] {
    let k = points.len() / 2;
    match (points.get(k.saturating_sub(1)), points.get(k)) {
        (Some(a), Some(b)) if points.len().is_multiple_of(2) => {
            [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0]
        }
        (_, Some(b)) => *b,
        _ => [f64::NAN, f64::NAN],
    }
}

/// Vertices of the unbounded face: reachable from an infinite edge through vertices that are not
/// input points. A vertex off the sites lies strictly inside one face and edges never cross
/// sites, so the flood stays in the face it starts in.
fn unbounded_face(
    diagram: &Diagram,
    ends: &[(
        Option<boostvoronoi::prelude::VertexIndex>,
        Option<boostvoronoi::prelude::VertexIndex>,
    )],
) -> Result<Vec<bool>, BvError> {
    let n = diagram.vertices().len();
    let mut out_edges: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut stack = Vec::new();
    for &(v0, v1) in ends {
        match (v0, v1) {
            (Some(a), Some(b)) => out_edges[a.usize()].push(b.usize()),
            (Some(a), None) => stack.push(a.usize()),
            _ => {}
        }
    }
    let is_site = |v: usize| diagram.vertices().get(v).is_none_or(|x| x.is_site_point());
    let mut exterior = vec![false; n];
    while let Some(v) = stack.pop() {
        if exterior[v] || is_site(v) {
            continue;
        }
        exterior[v] = true;
        stack.extend(out_edges[v].iter().copied().filter(|&w| !exterior[w]));
    }
    Ok(exterior)
}

struct UnionFind {
    parent: Vec<usize>,
}

impl UnionFind {
    fn new(n: usize) -> Self {
        Self {
            parent: (0..n).collect(),
        }
    }

    fn root(&mut self, mut v: usize) -> usize {
        while self.parent[v] != v {
            self.parent[v] = self.parent[self.parent[v]];
            v = self.parent[v];
        }
        v
    }

    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.root(a), self.root(b));
        if ra != rb {
            self.parent[ra.max(rb)] = ra.min(rb);
        }
    }
}
