//! Junction matching against a reference graph: one-to-one, greedy by distance.

use super::claims::junctions;
use super::TruthError;
use crate::out_of_range::OutOfRange;
use crate::topology::{Graph, NodeId};

/// The pairs (graph junction, reference junction, distance in m) and the rates.
#[derive(Clone, Debug, PartialEq)]
pub struct JunctionMatch {
    pub pairs: Vec<(NodeId, NodeId, f64)>,
    pub graph_junctions: usize,
    pub reference_junctions: usize,
    /// Matched / graph junctions (1 when the graph has none: nothing it claims is wrong).
    pub precision: f64,
    /// Matched / reference junctions (1 when the reference has none: nothing is missed).
    pub recall: f64,
}

/// Matches the junctions (degree ≥ 3) of `graph` to those of `reference`: all pairs within
/// `tolerance_m`, taken in order of distance (ties by ids), each junction at most once.
pub fn match_junctions(
    graph: &Graph,
    reference: &Graph,
    tolerance_m: f64,
) -> Result<JunctionMatch, TruthError> {
    let (ours, theirs) = (junctions(graph), junctions(reference));
    let position = |g: &Graph, ids: &[NodeId]| -> Vec<[f64; 2]> {
        ids.iter()
            .map(|n| g.nodes[n.0 as usize].position_m)
            .collect()
    };
    let pairs: Vec<(NodeId, NodeId, f64)> = greedy_match(
        &position(graph, &ours),
        &position(reference, &theirs),
        tolerance_m,
    )?
    .into_iter()
    .map(|(a, b, d)| (ours[a], theirs[b], d))
    .collect();
    let rate = |n: usize| {
        if n == 0 {
            1.0
        } else {
            pairs.len() as f64 / n as f64
        }
    };
    Ok(JunctionMatch {
        precision: rate(ours.len()),
        recall: rate(theirs.len()),
        graph_junctions: ours.len(),
        reference_junctions: theirs.len(),
        pairs,
    })
}

/// One-to-one greedy matching of points `a` to points `b` within `tolerance_m`: candidate pairs
/// in order of (distance, index in a, index in b), each point used once. Pairs are found through
/// buckets of the tolerance's size, so large point sets stay fast.
pub fn greedy_match(
    a: &[[f64; 2]],
    b: &[[f64; 2]],
    tolerance_m: f64,
) -> Result<Vec<(usize, usize, f64)>, TruthError> {
    if !(tolerance_m.is_finite() && tolerance_m > 0.0) {
        return Err(TruthError::Setting(OutOfRange::new(
            "tolerance_m",
            tolerance_m,
            "a finite number > 0",
        )));
    }
    let key = |p: [f64; 2]| {
        (
            (p[0] / tolerance_m).floor() as i64,
            (p[1] / tolerance_m).floor() as i64,
        )
    };
    let mut buckets: std::collections::BTreeMap<(i64, i64), Vec<usize>> = Default::default();
    for (j, &q) in b.iter().enumerate() {
        buckets.entry(key(q)).or_default().push(j);
    }
    let mut candidates = Vec::new();
    for (i, &p) in a.iter().enumerate() {
        let (kx, ky) = key(p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for &j in buckets.get(&(kx + dx, ky + dy)).into_iter().flatten() {
                    let d = (p[0] - b[j][0]).hypot(p[1] - b[j][1]);
                    if d <= tolerance_m {
                        candidates.push((d, i, j));
                    }
                }
            }
        }
    }
    candidates.sort_by(|x, y| x.0.total_cmp(&y.0).then((x.1, x.2).cmp(&(y.1, y.2))));
    let (mut used_a, mut used_b) = (vec![false; a.len()], vec![false; b.len()]);
    let mut pairs = Vec::new();
    for (d, i, j) in candidates {
        if !used_a[i] && !used_b[j] {
            used_a[i] = true;
            used_b[j] = true;
            pairs.push((i, j, d));
        }
    }
    Ok(pairs)
}
