//! Topological stability over a run: how often nodes of already-seen space appear and vanish.

use super::claims::check_size;
use super::matching::greedy_match;
use super::TruthError;
use crate::thinning::BitGrid;
use crate::topology::Graph;

/// One step of a run: the graph after it, and which cells of the graph's frame are known (seen
/// free or occupied; `None`: all of them).
#[derive(Clone, Copy, Debug)]
pub struct StabilityStep<'a> {
    pub graph: &'a Graph,
    pub known: Option<&'a BitGrid>,
}

/// Flicker counts over a run, and per step (the first step has none).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Stability {
    pub appearances: usize,
    pub disappearances: usize,
    /// (appearances, disappearances) at each step, index 0 being the first step.
    pub per_step: Vec<(usize, usize)>,
}

impl Stability {
    /// Appearances and disappearances together.
    pub fn flicker(&self) -> usize {
        self.appearances + self.disappearances
    }
}

/// Node flicker over `steps`. Only topological nodes count: end points (degree 1) and junctions
/// (degree ≥ 3); a node of one kind is matched only to one of the same kind. Between consecutive
/// steps, nodes are matched one-to-one, greedily by distance, within `tolerance_m`. Then at step t:
/// - an **appearance** is a node of step t with no match in step t − 1 at a place that was
///   already known at step t − 1 (new space growing a node is not flicker);
/// - a **disappearance** is a node of step t − 1 with no match in step t at a place that is known
///   at step t (a node leaving the map's window is not flicker either).
///
/// A place is known at a step when it lies in that step's frame and its cell is known there.
pub fn stability(steps: &[StabilityStep], tolerance_m: f64) -> Result<Stability, TruthError> {
    for step in steps {
        if let Some(known) = step.known {
            check_size("known", known, step.graph)?;
        }
    }
    let mut out = Stability {
        per_step: vec![(0, 0)],
        ..Stability::default()
    };
    if steps.is_empty() {
        out.per_step.clear();
        return Ok(out);
    }
    for pair in steps.windows(2) {
        let (before, after) = (&pair[0], &pair[1]);
        let mut counts = (0, 0);
        for junction in [false, true] {
            let (a, b) = (
                topological(before.graph, junction),
                topological(after.graph, junction),
            );
            let matched = greedy_match(&a, &b, tolerance_m)?;
            let (mut seen_a, mut seen_b) = (vec![false; a.len()], vec![false; b.len()]);
            for &(i, j, _) in &matched {
                seen_a[i] = true;
                seen_b[j] = true;
            }
            counts.0 += b
                .iter()
                .zip(&seen_b)
                .filter(|&(&p, &m)| !m && known_at(before, p))
                .count();
            counts.1 += a
                .iter()
                .zip(&seen_a)
                .filter(|&(&p, &m)| !m && known_at(after, p))
                .count();
        }
        out.appearances += counts.0;
        out.disappearances += counts.1;
        out.per_step.push(counts);
    }
    Ok(out)
}

/// Positions of the end points (`junction` false) or junctions (true) of `graph`.
fn topological(graph: &Graph, junction: bool) -> Vec<[f64; 2]> {
    graph
        .degrees()
        .into_iter()
        .zip(&graph.nodes)
        .filter(|&(d, _)| if junction { d >= 3 } else { d == 1 })
        .map(|(_, n)| n.position_m)
        .collect()
}

fn known_at(step: &StabilityStep, p: [f64; 2]) -> bool {
    match step.graph.frame.cell_of_world(p) {
        None => false,
        Some((col, row)) => step.known.is_none_or(|k| k.get(col, row)),
    }
}
