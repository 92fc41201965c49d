//! Loop closure under the front end: each keyframe a node of a pose graph, the front end's
//! step between consecutive keyframes a constraint, and a loop wherever a keyframe is found
//! again in a submap of older ones. Two detectors propose loops: a correlative search of the
//! keyframe against the submap as wide as the pose's uncertainty (`scan_to_submap`), and the
//! keyframe's corners paired with the older keyframes' (`corners`, the paper's landmarks as
//! place signatures). Either way the scan matcher then places the keyframe in the submap, and
//! the verifier asks three things before a loop joins the graph: a good match, a correction the
//! pose's uncertainty allows, and a second candidate that implies the same correction.

use std::collections::BTreeMap;
use std::time::Instant;

use serde::Serialize;

use super::matcher::{match_scan_unique, Keyframe, LocalMap};
use super::pose_graph::{Constraint, PoseGraph};
use super::relocalize::pose_putting;
use super::settings::{LoopDetector, LoopParams, MatcherParams};
use crate::features::Corner;
use crate::geom::{wrap_angle, Pose2};

/// What one detector's candidates came to.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct LoopTally {
    /// Candidates the matcher placed in a submap.
    pub proposed: usize,
    /// …that the verifier let into the pose graph.
    pub accepted: usize,
    /// …that it refused: a poor match, one that slides (a corridor) or has a rival nearly as
    /// good, a correction beyond the gate, or no second candidate agreeing.
    pub rejected: usize,
}

/// `report.json`'s `localization.pose_graph`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PoseGraphReport {
    pub nodes: usize,
    pub constraints: usize,
    pub loop_constraints: usize,
    pub solves: usize,
    /// Wall-clock time of every solve together, and of the longest.
    pub solve_ms_total: f64,
    pub solve_ms_max: f64,
    /// Solves that stopped at their iteration cap or failed (the poses then stay).
    pub solves_unconverged: usize,
}

/// A loop a detector found and the matcher placed: keyframe `node` at `pose` in the submap
/// around the older keyframe `other`.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    detector: LoopDetector,
    attempt: usize,
    node: usize,
    other: usize,
    /// `other⁻¹ ∘ node` as matched.
    measured: Pose2,
    /// What the match moves the pose by, in the world: `matched ∘ pose⁻¹`.
    correction: Pose2,
}

/// The pose graph of the keyframes and its loops.
#[derive(Clone, Debug)]
pub struct LoopCloser {
    params: LoopParams,
    matcher: MatcherParams,
    graph: PoseGraph,
    /// Path length at each node.
    path_m: Vec<f64>,
    /// Each node's corners in its robot frame (empty without the corner detector).
    corners: Vec<Vec<Corner>>,
    /// Path length at the last loop accepted: the pose's uncertainty grows from there.
    closed_at_m: f64,
    attempts: usize,
    /// Candidates that passed the match and the gate, waiting for one that agrees.
    pending: Vec<Candidate>,
    tallies: BTreeMap<LoopDetector, LoopTally>,
    solves: Vec<(f64, bool)>,
    /// The loop constraints accepted: `(from, to, measured)`.
    accepted: Vec<(usize, usize, Pose2)>,
}

impl LoopCloser {
    pub fn new(params: LoopParams, matcher: MatcherParams) -> Self {
        let tallies = params
            .detectors
            .iter()
            .map(|&d| (d, LoopTally::default()))
            .collect();
        Self {
            params,
            matcher,
            graph: PoseGraph::new(),
            path_m: Vec::new(),
            corners: Vec::new(),
            closed_at_m: 0.0,
            attempts: 0,
            pending: Vec::new(),
            tallies,
            solves: Vec::new(),
            accepted: Vec::new(),
        }
    }

    /// Whether the corner detector is on: only then are a keyframe's corners wanted.
    pub fn wants_corners(&self) -> bool {
        self.tallies.contains_key(&LoopDetector::Corners)
    }

    /// The keyframe `map` has just taken (its last), with its `corners` in the robot frame:
    /// a node and its constraint, then a loop looked for. Returns the graph's poses, one per
    /// keyframe, when a solve has moved them.
    pub fn on_keyframe(&mut self, map: &LocalMap, corners: Vec<Corner>) -> Option<&[Pose2]> {
        let keyframes = map.keyframes();
        let pose = keyframes.last()?.pose;
        let node = self.graph.add_node(pose);
        debug_assert_eq!(node + 1, keyframes.len());
        let path = match node.checked_sub(1) {
            Some(previous) => {
                let last = self.graph.poses()[previous];
                let step = last.inverse().compose(&pose);
                self.graph.add_constraint(Constraint {
                    from: previous,
                    to: node,
                    measured: step,
                    sigma: [
                        self.params.step_sigma_xy_m,
                        self.params.step_sigma_xy_m,
                        self.params.step_sigma_rad,
                    ],
                    robust: false,
                });
                self.path_m[previous] + step.x.hypot(step.y)
            }
            None => 0.0,
        };
        self.path_m.push(path);
        self.corners.push(corners);
        if !node.is_multiple_of(self.params.every_keyframes) {
            return None;
        }
        self.attempts += 1;
        self.expire_pending();
        let found: Vec<_> = (self.params.detectors.clone().into_iter())
            .filter_map(|detector| self.detect(detector, map, node))
            .collect();
        let mut accepted = false;
        for candidate in found {
            accepted |= self.verify(candidate);
        }
        accepted.then(|| self.solve(path))?
    }

    /// The pose graph's size and its solves so far.
    pub fn graph_report(&self) -> PoseGraphReport {
        let ms: Vec<f64> = self.solves.iter().map(|s| s.0).collect();
        PoseGraphReport {
            nodes: self.graph.poses().len(),
            constraints: self.graph.constraints().len(),
            loop_constraints: (self.graph.constraints().iter())
                .filter(|c| c.robust)
                .count(),
            solves: self.solves.len(),
            solve_ms_total: ms.iter().sum(),
            solve_ms_max: ms.iter().copied().fold(0.0, f64::max),
            solves_unconverged: self.solves.iter().filter(|s| !s.1).count(),
        }
    }

    /// The loop constraints accepted, `(from, to, measured)` between keyframes (`measured` is
    /// `from⁻¹ ∘ to`), in the order accepted.
    pub fn accepted(&self) -> &[(usize, usize, Pose2)] {
        &self.accepted
    }

    pub fn params(&self) -> &LoopParams {
        &self.params
    }

    /// Each detector's candidates, those still waiting for agreement counted as rejected.
    pub fn tallies(&self) -> BTreeMap<LoopDetector, LoopTally> {
        let mut tallies = self.tallies.clone();
        for candidate in &self.pending {
            tallies.entry(candidate.detector).or_default().rejected += 1;
        }
        tallies
    }

    /// σ of position and heading since the last loop accepted.
    fn uncertainty(&self, path_m: f64) -> (f64, f64) {
        let since = (path_m - self.closed_at_m).max(0.0);
        (
            self.params.drift_per_m * since,
            self.params.drift_rad_per_m * since,
        )
    }

    /// The nodes a loop from `node` may close on: far enough back along the path.
    fn older(&self, node: usize) -> usize {
        let limit = self.path_m[node] - self.params.min_path_m;
        self.path_m[..node].partition_point(|&p| p <= limit)
    }

    /// The keyframes around `other`, among the `older` first ones.
    fn submap(&self, keyframes: &[Keyframe], other: usize, older: usize) -> LocalMap {
        let half = self.params.submap_half_keyframes;
        let range = other.saturating_sub(half)..(other + half + 1).min(older);
        LocalMap::of_keyframes(keyframes[range].iter(), &self.matcher)
    }

    fn detect(&mut self, detector: LoopDetector, map: &LocalMap, node: usize) -> Option<Candidate> {
        let keyframes = map.keyframes();
        let older = self.older(node);
        if older == 0 {
            return None;
        }
        let current = &keyframes[node];
        let (sigma_m, sigma_rad) = self.uncertainty(self.path_m[node]);
        let p = &self.params;
        let radius = (3.0 * sigma_m).clamp(p.min_radius_m, p.max_radius_m);
        let (other, prior, search) = match detector {
            LoopDetector::ScanToSubmap => {
                let other = nearest(&keyframes[..older], &current.pose, radius)?;
                let window = (3.0 * sigma_rad).clamp(p.min_search_rad, p.max_search_rad);
                let search = MatcherParams {
                    search_m: radius,
                    search_rad: window,
                    search_penalty: 0.0,
                    ..self.matcher
                };
                (other, current.pose, search)
            }
            LoopDetector::Corners => {
                let (other, prior) = self.constellation(keyframes, node, older, radius)?;
                (other, prior, self.matcher)
            }
        };
        let submap = self.submap(keyframes, other, older);
        // The keyframe's returns the submap never saw would pull the match onto its mapped
        // walls, along a corridor the other way round (the front end's overlap rule).
        let seen = (self.matcher.overlap_tolerance_m)
            .map(|tolerance| submap.seen(&current.points, &prior, tolerance));
        let points = seen.as_deref().unwrap_or(&current.points);
        let (found, unique) = match_scan_unique(&submap, points, &prior, &search);
        let tally = self.tallies.entry(detector).or_default();
        tally.proposed += 1;
        let correction = found.pose.compose(&current.pose.inverse());
        let (sigma_m, sigma_rad) = (
            sigma_m.max(self.params.sigma_xy_m),
            sigma_rad.max(self.params.sigma_rad),
        );
        let distance2 = (correction.x.powi(2) + correction.y.powi(2)) / sigma_m.powi(2)
            + (wrap_angle(correction.theta) / sigma_rad).powi(2);
        let enough = current.points.len() >= self.matcher.min_points;
        let held = unique.constraint_ratio >= self.params.min_constraint_ratio
            && unique.ambiguity <= self.params.max_ambiguity;
        if found.score < self.params.min_score
            || !enough
            || !held
            || distance2 > self.params.gate_chi2
        {
            tally.rejected += 1;
            return None;
        }
        Some(Candidate {
            detector,
            attempt: self.attempts,
            node,
            other,
            measured: keyframes[other].pose.inverse().compose(&found.pose),
            correction,
        })
    }

    /// The pose at which the most of `node`'s corners land on older keyframes' corners of
    /// their kind (at least two of them: one corner fixes a pose, a second confirms it), and
    /// the older keyframe whose corner the first landed on.
    fn constellation(
        &self,
        keyframes: &[Keyframe],
        node: usize,
        older: usize,
        radius: f64,
    ) -> Option<(usize, Pose2)> {
        let pose = keyframes[node].pose;
        let seen = &self.corners[node];
        if seen.len() < 2 {
            return None;
        }
        let old: Vec<(usize, Corner)> = (0..older)
            .filter(|&j| {
                let k = &keyframes[j].pose;
                (k.x - pose.x).hypot(k.y - pose.y) <= radius + self.matcher.revisit_radius_m
            })
            .flat_map(|j| {
                (self.corners[j].iter()).map(move |c| (j, c.transformed(&keyframes[j].pose)))
            })
            .collect();
        let mut best: Option<(usize, usize, Pose2)> = None;
        for corner in seen {
            let here = corner.transformed(&pose);
            for (j, mapped) in &old {
                let near = (here.x_m - mapped.x_m).hypot(here.y_m - mapped.y_m) <= radius;
                if mapped.kind != corner.kind || !near {
                    continue;
                }
                let hypothesis = pose_putting(corner, mapped.point_m(), mapped.alpha_rad);
                let support = (seen.iter())
                    .filter(|c| {
                        let at = c.transformed(&hypothesis);
                        (old.iter()).any(|(_, o)| {
                            o.kind == c.kind
                                && (o.x_m - at.x_m).hypot(o.y_m - at.y_m) <= self.params.agree_m
                        })
                    })
                    .count();
                if support >= 2 && best.is_none_or(|b| support > b.0) {
                    best = Some((support, *j, hypothesis));
                }
            }
        }
        best.map(|(_, j, pose)| (j, pose))
    }

    /// Holds `candidate` until another agrees with it; returns whether a loop was accepted.
    fn verify(&mut self, candidate: Candidate) -> bool {
        let agrees = |other: &Candidate| {
            let d = other.correction.inverse().compose(&candidate.correction);
            other.node != candidate.node
                && d.x.hypot(d.y) <= self.params.agree_m
                && wrap_angle(d.theta).abs() <= self.params.agree_rad
        };
        let Some(at) = self.pending.iter().position(agrees) else {
            self.pending.push(candidate);
            return false;
        };
        let partner = self.pending.remove(at);
        for accepted in [partner, candidate] {
            self.graph.add_constraint(Constraint {
                from: accepted.other,
                to: accepted.node,
                measured: accepted.measured,
                sigma: [
                    self.params.sigma_xy_m,
                    self.params.sigma_xy_m,
                    self.params.sigma_rad,
                ],
                robust: true,
            });
            self.tallies.entry(accepted.detector).or_default().accepted += 1;
            (self.accepted).push((accepted.other, accepted.node, accepted.measured));
        }
        true
    }

    /// Drops the candidates no later attempt can agree with any more, as rejected.
    fn expire_pending(&mut self) {
        let (attempts, within) = (self.attempts, self.params.agree_within);
        let tallies = &mut self.tallies;
        self.pending.retain(|c| {
            let alive = attempts - c.attempt <= within;
            if !alive {
                tallies.entry(c.detector).or_default().rejected += 1;
            }
            alive
        });
    }

    fn solve(&mut self, path_m: f64) -> Option<&[Pose2]> {
        let started = Instant::now();
        let solved = self.graph.optimize(self.params.iterations);
        let ms = started.elapsed().as_secs_f64() * 1e3;
        self.solves
            .push((ms, solved.as_ref().is_ok_and(|s| s.converged)));
        self.closed_at_m = path_m;
        // What still waits was measured against the poses the solve has moved.
        for candidate in self.pending.drain(..) {
            self.tallies.entry(candidate.detector).or_default().rejected += 1;
        }
        solved.is_ok().then(|| self.graph.poses())
    }
}

/// The keyframe nearest `pose` within `radius`, the earliest of equals.
fn nearest(keyframes: &[Keyframe], pose: &Pose2, radius: f64) -> Option<usize> {
    (keyframes.iter().enumerate())
        .map(|(i, k)| ((k.pose.x - pose.x).hypot(k.pose.y - pose.y), i))
        .filter(|(d, _)| *d <= radius)
        .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
        .map(|(_, i)| i)
}
