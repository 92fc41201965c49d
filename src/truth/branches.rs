//! Dead-end branches: what hangs off a junction and leads nowhere.

use crate::topology::{EdgeId, Graph, NodeId};

/// A part of the graph that hangs off `junction` by one `edge` and leads nowhere: removing that
/// edge cuts it off (the edge is a bridge), and it holds no cycle (it is a tree). Its `ends` are
/// its end points (degree 1), the tips of the branch.
#[derive(Clone, Debug, PartialEq)]
pub struct DeadEndBranch {
    pub junction: NodeId,
    pub edge: EdgeId,
    /// The branch's nodes other than the junction, ascending.
    pub nodes: Vec<NodeId>,
    /// The branch's end points, ascending.
    pub ends: Vec<NodeId>,
}

/// For each node, its incident edges with the node at their other end (a self-loop once).
pub(super) fn incidence(graph: &Graph) -> Vec<Vec<(EdgeId, NodeId)>> {
    let mut incident = vec![Vec::new(); graph.nodes.len()];
    for edge in &graph.edges {
        let (a, b) = (edge.from.0 as usize, edge.to.0 as usize);
        if a >= incident.len() || b >= incident.len() {
            continue;
        }
        incident[a].push((edge.id, edge.to));
        if a != b {
            incident[b].push((edge.id, edge.from));
        }
    }
    incident
}

/// The dead-end branches at `junction`, one per incident edge that starts one, by edge id.
pub fn dead_end_branches(graph: &Graph, junction: NodeId) -> Vec<DeadEndBranch> {
    let incident = incidence(graph);
    let degrees = graph.degrees();
    branches_at(&incident, &degrees, junction)
}

pub(super) fn branches_at(
    incident: &[Vec<(EdgeId, NodeId)>],
    degrees: &[usize],
    junction: NodeId,
) -> Vec<DeadEndBranch> {
    let Some(around) = incident.get(junction.0 as usize) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for &(edge, first) in around {
        if first == junction {
            continue; // a self-loop is a cycle, not a branch
        }
        if let Some(nodes) = tree_beyond(incident, junction, edge, first) {
            let ends = nodes
                .iter()
                .copied()
                .filter(|n| degrees.get(n.0 as usize) == Some(&1))
                .collect();
            out.push(DeadEndBranch {
                junction,
                edge,
                nodes,
                ends,
            });
        }
    }
    out.sort_by_key(|b| b.edge);
    out
}

/// The nodes reached from `first` without `edge` and without `junction`, if that part is a tree
/// hanging off `edge` alone; `None` as soon as it reaches the junction again or closes a cycle.
fn tree_beyond(
    incident: &[Vec<(EdgeId, NodeId)>],
    junction: NodeId,
    edge: EdgeId,
    first: NodeId,
) -> Option<Vec<NodeId>> {
    let mut seen = std::collections::BTreeSet::from([first]);
    // (node, the edge it was entered by): in a tree every other edge leads to an unseen node.
    let mut stack = vec![(first, edge)];
    while let Some((node, entered_by)) = stack.pop() {
        for &(e, next) in incident.get(node.0 as usize)? {
            if e == entered_by {
                continue;
            }
            if next == junction || next == node || !seen.insert(next) {
                return None;
            }
            stack.push((next, e));
        }
    }
    Some(seen.into_iter().collect())
}
