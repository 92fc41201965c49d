//! Scan-to-map matching against a local map of recent scans: a correlative search around the
//! prior (Olson 2009) on a coarse likelihood field, then Gauss-Newton on a fine one (the
//! refinement of Kohlbrecher et al. 2011, on a likelihood field instead of occupancy).
//!
//! No kept crate does this for a 2D scan against a grid: the ICP crates seen (`kiss-icp` ports,
//! `icp`, `rusty-icp`) match point clouds to point clouds, and nalgebra gives the 3 × 3 solve.

use nalgebra::{Matrix3, Vector3};

use super::fan::Fan;
use super::field::{bounds_of, LikelihoodField};
use super::settings::MatcherParams;
use crate::geom::{wrap_angle, Pose2};

/// A scan kept to match against: where it was taken and its returns in the robot's frame (a
/// loop closure moves the pose, not the returns).
#[derive(Clone, Debug)]
pub struct Keyframe {
    pub pose: Pose2,
    pub points: Vec<[f64; 2]>,
    /// Where the laser sat, in the robot's frame: its beams start there.
    pub sensor: [f64; 2],
}

impl Keyframe {
    /// Its beams, in the world.
    fn fan(&self) -> Fan {
        let returns = self.points.iter().map(|&p| self.pose.transform_point(p));
        Fan::new(self.pose.transform_point(self.sensor), returns)
    }

    /// Its returns in the world, as segments of no length (what a field is drawn from).
    fn world_segments(&self) -> impl Iterator<Item = [[f64; 2]; 2]> + '_ {
        (self.points.iter()).map(|&p| {
            let world = self.pose.transform_point(p);
            [world, world]
        })
    }
}

/// The keyframes matched against, in the world, and their two likelihood fields: the most
/// recent, and older ones taken near the current pose (a place seen again).
#[derive(Clone, Debug)]
pub struct LocalMap {
    keyframes: Vec<Keyframe>,
    last_keyframe: Option<Pose2>,
    coarse: LikelihoodField,
    fine: LikelihoodField,
    /// The beams of the keyframes the fields hold, where the overlap rule is on (empty
    /// otherwise: every return is then matched).
    fans: Vec<Fan>,
    /// Keyframes drawn into the fields since they were last built afresh.
    drawn_since_built: usize,
}

/// Metres of room the fields are built with around their keyframes, for those drawn in before
/// the next rebuild.
const ROOM_M: f64 = 2.0;

impl LocalMap {
    pub fn new(params: &MatcherParams) -> Self {
        Self {
            keyframes: Vec::new(),
            last_keyframe: None,
            coarse: LikelihoodField::of_points(&[], params.coarse_cell_m, params.coarse_sigma_m),
            fine: LikelihoodField::of_points(&[], params.fine_cell_m, params.fine_sigma_m),
            fans: Vec::new(),
            drawn_since_built: 0,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.keyframes.is_empty()
    }

    /// Every keyframe so far, in the order taken.
    pub fn keyframes(&self) -> &[Keyframe] {
        &self.keyframes
    }

    /// Moves every keyframe to `poses` (one each, in order: a pose graph's solution) and builds
    /// the fields afresh around the last.
    pub fn repose(&mut self, poses: &[Pose2], params: &MatcherParams) {
        debug_assert_eq!(poses.len(), self.keyframes.len());
        for (keyframe, pose) in self.keyframes.iter_mut().zip(poses) {
            keyframe.pose = *pose;
        }
        self.last_keyframe = self.keyframes.last().map(|k| k.pose);
        if let Some(last) = self.last_keyframe {
            self.rebuild(&last, params);
        }
    }

    /// A map of `keyframes` alone, the fields fitted to them: a submap a loop is closed against.
    pub fn of_keyframes<'a>(
        keyframes: impl Iterator<Item = &'a Keyframe>,
        params: &MatcherParams,
    ) -> Self {
        let keyframes: Vec<&Keyframe> = keyframes.collect();
        let all: Vec<_> = (keyframes.iter())
            .flat_map(|k| k.world_segments())
            .collect();
        let mut map = Self::fitted_to(&all, params);
        if params.overlap_tolerance_m.is_some() {
            map.fans = keyframes.iter().map(|k| k.fan()).collect();
        }
        map
    }

    /// A map of every scan given, each `(world_from_robot, returns in the robot frame)`: the
    /// whole map a scan with no pose is relocalized in.
    pub fn of_scans(scans: &[(Pose2, Vec<[f64; 2]>)], params: &MatcherParams) -> Self {
        let all: Vec<_> = (scans.iter())
            .flat_map(|(pose, points)| points.iter().map(|&p| pose.transform_point(p)))
            .map(|p| [p, p])
            .collect();
        Self::fitted_to(&all, params)
    }

    /// A map of no keyframes whose fields are fitted to `segments` (world).
    fn fitted_to(segments: &[[[f64; 2]; 2]], params: &MatcherParams) -> Self {
        Self {
            keyframes: Vec::new(),
            last_keyframe: None,
            coarse: LikelihoodField::of_segments(
                segments,
                params.coarse_cell_m,
                params.coarse_sigma_m,
            ),
            fine: LikelihoodField::of_segments(segments, params.fine_cell_m, params.fine_sigma_m),
            fans: Vec::new(),
            drawn_since_built: 0,
        }
    }

    /// Of `points` (robot frame) at `pose`, those that the keyframes in the fields saw too: a
    /// beam of one of them reached the point (to within `tolerance_m`), or none of them
    /// returned from that way at all. A point beyond every beam that looked its way lies where
    /// the fields know nothing, which they score as free: moving it onto a mapped wall would
    /// win, and a robot driving on sees such a strip ahead at every scan.
    pub fn seen(&self, points: &[[f64; 2]], pose: &Pose2, tolerance_m: f64) -> Vec<[f64; 2]> {
        (points.iter())
            .filter(|&&p| {
                let world = pose.transform_point(p);
                let mut looked = (self.fans.iter())
                    .filter_map(|fan| fan.reached(world, tolerance_m))
                    .peekable();
                looked.peek().is_none() || looked.any(|reached| reached)
            })
            .copied()
            .collect()
    }

    /// The corners of the region the fields cover, metres.
    pub fn extent(&self) -> ([f64; 2], [f64; 2]) {
        self.coarse.extent()
    }

    /// The mean coarse-field value of `points` (robot frame) at `pose`, from the cells alone:
    /// a cheap score to rank many candidate poses by.
    pub fn coarse_score(&self, points: &[[f64; 2]], pose: &Pose2) -> f64 {
        let sum: f64 = (points.iter())
            .map(|&p| {
                let (ix, iy) = self.coarse.cell_of(pose.transform_point(p));
                self.coarse.cell_value(ix, iy)
            })
            .sum();
        sum / points.len().max(1) as f64
    }

    /// Adds the scan at `world_from_robot`, its laser at `sensor` (robot frame), as a keyframe
    /// when it has moved or turned far enough from the last one (the first always is). Every
    /// `rebuild_every` keyframes (or sooner, when one falls outside the fields) the fields are
    /// built afresh from the latest `keyframes` and the older ones near the new one; in between
    /// a keyframe is drawn into them, so they hold up to `rebuild_every − 1` more. Returns
    /// whether it was added.
    pub fn add_if_keyframe(
        &mut self,
        world_from_robot: &Pose2,
        points_robot: &[[f64; 2]],
        sensor: [f64; 2],
        params: &MatcherParams,
    ) -> bool {
        if let Some(last) = &self.last_keyframe {
            let moved = last.inverse().compose(world_from_robot);
            if moved.x.hypot(moved.y) < params.keyframe_distance_m
                && moved.theta.abs() < params.keyframe_angle_rad
            {
                return false;
            }
        }
        if points_robot.is_empty() {
            return false;
        }
        let keyframe = Keyframe {
            pose: *world_from_robot,
            points: points_robot.to_vec(),
            sensor,
        };
        let segments: Vec<_> = keyframe.world_segments().collect();
        let fits = bounds_of(&segments)
            .is_some_and(|(lo, hi)| self.fine.covers(lo, hi) && self.coarse.covers(lo, hi));
        let draw = fits && self.drawn_since_built + 1 < params.rebuild_every;
        self.keyframes.push(keyframe);
        self.last_keyframe = Some(*world_from_robot);
        if draw {
            self.coarse.draw(&segments);
            self.fine.draw(&segments);
            if params.overlap_tolerance_m.is_some() {
                self.fans.extend(self.keyframes.last().map(Keyframe::fan));
            }
            self.drawn_since_built += 1;
        } else {
            self.rebuild(world_from_robot, params);
        }
        true
    }

    /// Builds the fields afresh from the latest `keyframes` and the older ones near `around`.
    fn rebuild(&mut self, around: &Pose2, params: &MatcherParams) {
        self.drawn_since_built = 0;
        let recent_from = self.keyframes.len().saturating_sub(params.keyframes);
        let mut near: Vec<(f64, usize)> = (self.keyframes[..recent_from].iter().enumerate())
            .map(|(i, k)| ((k.pose.x - around.x).hypot(k.pose.y - around.y), i))
            .filter(|(d, _)| *d <= params.revisit_radius_m)
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        near.truncate(params.revisit_keyframes);
        let chosen: Vec<usize> = (near.iter().map(|&(_, i)| i))
            .chain(recent_from..self.keyframes.len())
            .collect();
        let all: Vec<_> = (chosen.iter())
            .flat_map(|&i| self.keyframes[i].world_segments())
            .collect();
        // Only the overlap rule reads them.
        self.fans = match params.overlap_tolerance_m {
            Some(_) => chosen.iter().map(|&i| self.keyframes[i].fan()).collect(),
            None => Vec::new(),
        };
        let (coarse, fine) = (
            (params.coarse_cell_m, params.coarse_sigma_m),
            (params.fine_cell_m, params.fine_sigma_m),
        );
        self.coarse = LikelihoodField::with_margin(&all, coarse.0, coarse.1, ROOM_M);
        self.fine = LikelihoodField::with_margin(&all, fine.0, fine.1, ROOM_M);
    }
}

/// The outcome of matching one scan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScanMatch {
    /// The matched pose, `world_from_robot`.
    pub pose: Pose2,
    /// The mean fine field at the scan's points there, in [0, 1].
    pub score: f64,
    /// Whether the score reached `min_score`: only then does the match replace the prior.
    pub accepted: bool,
}

/// How firmly a match holds, which a loop needs to know and the next scan does not.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Uniqueness {
    /// How well the returns fix the position there: the smaller over the larger eigenvalue of
    /// the fine field's Gauss-Newton information in x and y, in [0, 1]. Near 0 the scan slides
    /// along one direction (a bare corridor), 1 where it is held equally every way.
    pub constraint_ratio: f64,
    /// The best fine score of a rival pose at least [`AMBIGUOUS_M`] from the match over the
    /// match's, in [0, 1] (0 when there was none in the search). Near 1 another place matches
    /// about as well: along a corridor, or in a room like another.
    pub ambiguity: f64,
}

/// How far a rival pose must lie from the correlative search's pick to count against it:
/// twice the coarse field's spread, beyond which one place's walls no longer score for the
/// other's.
pub const AMBIGUOUS_M: f64 = 0.3;

/// Points at least `spacing_m` apart, the first of each square of that side kept: near walls,
/// where beams crowd, would otherwise outweigh far ones.
pub fn thinned_points(points: &[[f64; 2]], spacing_m: f64) -> Vec<[f64; 2]> {
    let mut seen = std::collections::HashSet::new();
    (points.iter())
        .filter(|p| {
            let key = (
                (p[0] / spacing_m).floor() as i64,
                (p[1] / spacing_m).floor() as i64,
            );
            seen.insert(key)
        })
        .copied()
        .collect()
}

/// Matches `points_robot` (the scan's returns in the robot's frame, thinned) against `map`
/// from the prior `world_from_robot`.
pub fn match_scan(
    map: &LocalMap,
    points_robot: &[[f64; 2]],
    prior: &Pose2,
    params: &MatcherParams,
) -> ScanMatch {
    let start = correlative_search(&map.coarse, points_robot, prior, params).best;
    // The coarse field's slopes are gentle: pulled to the prior, it would give back much of
    // what the search found; the fine field's are steep, and only where it has none (along a
    // bare corridor) does the prior win.
    let coarse = refine(&map.coarse, points_robot, &start, &start, params);
    let pose = refine(&map.fine, points_robot, &coarse, prior, params);
    let score = mean_value(&map.fine, points_robot, &pose);
    ScanMatch {
        pose,
        score,
        accepted: score >= params.min_score && points_robot.len() >= params.min_points,
    }
}

/// Rival peaks of the correlative search refined beside its pick.
const RIVALS: usize = 3;

/// [`match_scan`], and how unique the match is: the search's best rival peaks away from its
/// pick are refined as the pick is, and the best of their fine scores over the pick's is the
/// match's [`Uniqueness::ambiguity`].
pub fn match_scan_unique(
    map: &LocalMap,
    points_robot: &[[f64; 2]],
    prior: &Pose2,
    params: &MatcherParams,
) -> (ScanMatch, Uniqueness) {
    let search = correlative_search(&map.coarse, points_robot, prior, params);
    let place = |start: &Pose2| {
        let coarse = refine(&map.coarse, points_robot, start, start, params);
        let pose = refine(&map.fine, points_robot, &coarse, &coarse, params);
        (pose, mean_value(&map.fine, points_robot, &pose))
    };
    let (pose, score) = place(&search.best);
    let rival = (search.rivals(RIVALS).iter())
        .map(|start| place(start).1)
        .fold(0.0, f64::max);
    let found = ScanMatch {
        pose,
        score,
        accepted: score >= params.min_score && points_robot.len() >= params.min_points,
    };
    let uniqueness = Uniqueness {
        constraint_ratio: constraint_ratio(&map.fine, points_robot, &pose),
        ambiguity: match score > 0.0 {
            true => (rival / score).min(1.0),
            false => 1.0,
        },
    };
    (found, uniqueness)
}

/// See [`Uniqueness::constraint_ratio`].
fn constraint_ratio(field: &LikelihoodField, points: &[[f64; 2]], pose: &Pose2) -> f64 {
    let (mut xx, mut xy, mut yy) = (0.0, 0.0, 0.0);
    for &p in points {
        let (_, [gx, gy]) = field.value_and_gradient(pose.transform_point(p));
        (xx, xy, yy) = (xx + gx * gx, xy + gx * gy, yy + gy * gy);
    }
    let (mean, half_gap) = ((xx + yy) / 2.0, ((xx - yy) / 2.0).hypot(xy));
    if mean + half_gap <= 0.0 {
        return 0.0;
    }
    ((mean - half_gap) / (mean + half_gap)).max(0.0)
}

fn mean_value(field: &LikelihoodField, points: &[[f64; 2]], pose: &Pose2) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let sum: f64 = (points.iter())
        .map(|&p| field.value_and_gradient(pose.transform_point(p)).0)
        .sum();
    sum / points.len() as f64
}

/// The best pose of a grid around the prior, one coarse cell apart in x and y and
/// `search_step_rad` in θ, by the sum of the coarse field's cells at the points; ties go to the
/// pose nearest the prior, and every score is weighed by how far it lies from the prior, so a
/// corridor, which matches equally well along its length, keeps the odometry's position there.
fn correlative_search(
    field: &LikelihoodField,
    points: &[[f64; 2]],
    prior: &Pose2,
    params: &MatcherParams,
) -> Search {
    let cell_m = field.cell_m();
    let steps_xy = (params.search_m / cell_m).round() as isize;
    let steps_theta = (params.search_rad / params.search_step_rad).round() as isize;
    let n = points.len().max(1) as f64;
    let mut best = (f64::NEG_INFINITY, *prior);
    let mut cells = Vec::with_capacity(points.len());
    let side = (2 * steps_xy + 1) as usize;
    let mut by_offset = vec![(f64::NEG_INFINITY, *prior); side * side];
    for k in -steps_theta..=steps_theta {
        let dtheta = k as f64 * params.search_step_rad;
        let rotated = Pose2::new(prior.x, prior.y, prior.theta + dtheta);
        cells.clear();
        cells.extend((points.iter()).map(|&p| field.cell_of(rotated.transform_point(p))));
        for dy in -steps_xy..=steps_xy {
            for dx in -steps_xy..=steps_xy {
                let sum: f64 = (cells.iter())
                    .map(|&(ix, iy)| field.cell_value(ix + dx, iy + dy))
                    .sum();
                let (tx, ty) = (dx as f64 * cell_m, dy as f64 * cell_m);
                let penalty = params.search_penalty
                    * ((tx * tx + ty * ty) / (params.search_m * params.search_m)
                        + (dtheta / params.search_rad).powi(2));
                let score = sum / n - penalty;
                let pose = Pose2::new(prior.x + tx, prior.y + ty, rotated.theta);
                let at = (dy + steps_xy) as usize * side + (dx + steps_xy) as usize;
                if score > by_offset[at].0 {
                    by_offset[at] = (score, pose);
                }
                if score > best.0 {
                    best = (score, pose);
                }
            }
        }
    }
    Search {
        best: best.1,
        side,
        by_offset,
    }
}

/// What the correlative search saw: its pick, and the best pose and score of each offset in
/// x and y (over θ), row by row.
struct Search {
    best: Pose2,
    side: usize,
    by_offset: Vec<(f64, Pose2)>,
}

impl Search {
    /// The offsets' local maxima (each at least as good as its 3 × 3 neighbours: a plateau,
    /// as along a corridor, is all peaks) at least [`AMBIGUOUS_M`] from the pick, the `count`
    /// best first.
    fn rivals(&self, count: usize) -> Vec<Pose2> {
        let side = self.side as isize;
        let score = |x: isize, y: isize| match (0..side).contains(&x) && (0..side).contains(&y) {
            true => self.by_offset[(y * side + x) as usize].0,
            false => f64::NEG_INFINITY,
        };
        let mut peaks: Vec<(f64, Pose2)> = (0..side * side)
            .filter_map(|at| {
                let (x, y) = (at % side, at / side);
                let (here, pose) = self.by_offset[at as usize];
                let far = (pose.x - self.best.x).hypot(pose.y - self.best.y) >= AMBIGUOUS_M;
                let peak = (-1..=1)
                    .flat_map(|dy| (-1..=1).map(move |dx| (dx, dy)))
                    .all(|(dx, dy)| score(x + dx, y + dy) <= here);
                (far && peak && here.is_finite()).then_some((here, pose))
            })
            .collect();
        peaks.sort_by(|a, b| b.0.total_cmp(&a.0));
        peaks
            .into_iter()
            .take(count)
            .map(|(_, pose)| pose)
            .collect()
    }
}

/// A point's residual √(1 − M) and its gradient, from the field's value M and slope there:
/// squared and summed, the cost is the mean likelihood that the correlative search ranks by and
/// the score reports. (1 − M)², the usual form, is flat to fourth order at a peak (M ≈ 1 −
/// d²/2σ²), so any pull to the prior, however weak, moved the match a fixed share of the
/// prior's error: 0.57° of a prior 4.1° off in the basin test.
fn residual_of((m, [gx, gy]): (f64, [f64; 2])) -> (f64, [f64; 2]) {
    let r = (1.0 - m).max(0.0).sqrt();
    // On a return (M → 1) the slope of √(1 − M) is unbounded: capped where d ≈ σ/14.
    let k = -0.5 / r.max(MIN_RESIDUAL);
    (r, [k * gx, k * gy])
}

const MIN_RESIDUAL: f64 = 0.05;

/// Gauss-Newton on mean (1 − M(T·p)) + the pull back to `anchor`, from `start`. On the fine
/// field the anchor is the prior, as Cartographer's Ceres matcher pulls to its pose
/// prediction: where the scan says nothing (along a bare corridor) the odometry's increment
/// stands, instead of the search's pick among cells that match about as well, a step of a
/// cell at random.
fn refine(
    field: &LikelihoodField,
    points: &[[f64; 2]],
    start: &Pose2,
    anchor: &Pose2,
    params: &MatcherParams,
) -> Pose2 {
    let n = points.len().max(1) as f64;
    let weights = Vector3::new(
        params.anchor_weight_xy,
        params.anchor_weight_xy,
        params.anchor_weight_theta,
    );
    let offset = |pose: &Pose2| {
        Vector3::new(
            anchor.x - pose.x,
            anchor.y - pose.y,
            wrap_angle(anchor.theta - pose.theta),
        )
    };
    let cost = |pose: &Pose2| {
        let residual: f64 = (points.iter())
            .map(|&p| {
                residual_of(field.value_and_gradient(pose.transform_point(p)))
                    .0
                    .powi(2)
            })
            .sum();
        let o = offset(pose);
        residual / n + o.component_mul(&o).dot(&weights)
    };
    let mut pose = *start;
    let mut current = cost(&pose);
    for _ in 0..params.iterations {
        let (sin, cos) = pose.theta.sin_cos();
        let mut h = Matrix3::zeros();
        let mut g = Vector3::zeros();
        for &[px, py] in points {
            let world = pose.transform_point([px, py]);
            let (r, [gx, gy]) = residual_of(field.value_and_gradient(world));
            // d(world)/dθ.
            let (wx, wy) = (-sin * px - cos * py, cos * px - sin * py);
            let j = Vector3::new(gx, gy, gx * wx + gy * wy);
            h += j * j.transpose() / n;
            g -= j * r / n;
        }
        h += Matrix3::from_diagonal(&weights);
        g += offset(&pose).component_mul(&weights);
        let Some(mut step) = h.lu().solve(&g) else {
            break;
        };
        // A bilinear field is only piecewise smooth: a full step can overshoot into flat
        // cells and back again. Halve it until the cost falls, or stop.
        let mut next = None;
        for _ in 0..6 {
            let trial = Pose2::new(
                pose.x + step.x,
                pose.y + step.y,
                wrap_angle(pose.theta + step.z),
            );
            let trial_cost = cost(&trial);
            if trial_cost < current {
                next = Some((trial, trial_cost));
                break;
            }
            step *= 0.5;
        }
        let Some((trial, trial_cost)) = next else {
            break;
        };
        pose = trial;
        current = trial_cost;
        if step.x.hypot(step.y) < 1e-4 && step.z.abs() < 1e-5 {
            break;
        }
    }
    pose
}
