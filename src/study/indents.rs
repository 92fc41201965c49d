//! The indent study (the paper's Fig. 7): a straight corridor, 2 m wide, with one rectangular
//! indent in its south wall; for each depth × width, does a graph grow a meet point there?
//!
//! Noise off, the true world is rasterized straight into a grid (free: the cells reachable from
//! the corridor that no solid covers) and thinned at once: the geometry alone decides, with no
//! sensor model in between. Noise on, the robot drives the corridor's length with the default
//! LMS200 noise and the run's incremental thinning graph is read, as `thinmap run` would.
//! The GVG of the true walls is the same either way; it is reported with the noise-off cases.

use std::collections::VecDeque;
use std::path::Path;

use crate::geom::RasterFrame;
use crate::render::IndentSample;
use crate::scenario::{run_scenario, RunOptions, Scenario, ScenarioError, ScenarioSpec, StartSpec};
use crate::sim::{DriveSpec, Waypoint};
use crate::thinning::{BitGrid, Thinner};
use crate::topology::{extract_graph, ClearanceMap, Graph};
use crate::truth::{junctions, prune_indent_branches, ClaimSettings, GvgSettings, TruthError};
use crate::world::{WallSpec, World, WorldError, WorldSpec};

/// Free width of the corridor (m).
pub const CORRIDOR_WIDTH_M: f64 = 2.0;
/// Free length of the corridor (m): long enough that its closed ends' meet points lie farther
/// than a metre from any indent.
pub const CORRIDOR_LENGTH_M: f64 = 10.0;
/// Where every indent starts (m): on the cell lattice, so walls fall on cell borders.
const INDENT_START_M: f64 = 4.5;
/// A junction within this distance (along the corridor) of the indent's sides grew there (m):
/// half the corridor's width, where a branch into the indent meets the corridor's axis.
const NEAR_INDENT_M: f64 = 1.0;
const WALL_THICKNESS_M: f64 = 0.2;
const CELL_M: f64 = 0.1;
const DRIVE_SPEED_M_S: f64 = 0.8;

#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    #[error(
        "indent {depth_m} m deep, {width_m} m wide: depth must be in (0, 3] m, width in (0, 4] m"
    )]
    BadIndent { depth_m: f64, width_m: f64 },
    #[error("indent world")]
    World(#[from] WorldError),
    #[error("indent run")]
    Scenario(#[from] ScenarioError),
    #[error("indent claims")]
    Truth(#[from] TruthError),
}

/// One case: an indent's size and whether the laser is noisy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IndentCase {
    pub depth_m: f64,
    pub width_m: f64,
    pub noise: bool,
}

/// The cases of a study: every depth × width × noise.
#[derive(Clone, Debug, PartialEq)]
pub struct IndentStudy {
    pub depths_m: Vec<f64>,
    pub widths_m: Vec<f64>,
    pub noise: Vec<bool>,
}

impl Default for IndentStudy {
    /// Depths 0.1 to 1.0 m by 0.1, widths 0.3 to 1.5 m by 0.3, noise off and on.
    fn default() -> Self {
        Self {
            depths_m: (1..=10).map(|k| f64::from(k) / 10.0).collect(),
            widths_m: (1..=5).map(|k| f64::from(k) * 0.3).collect(),
            noise: vec![false, true],
        }
    }
}

impl IndentStudy {
    pub fn cases(&self) -> Vec<IndentCase> {
        let mut cases = Vec::new();
        for &noise in &self.noise {
            for &depth_m in &self.depths_m {
                for &width_m in &self.widths_m {
                    cases.push(IndentCase {
                        depth_m,
                        width_m,
                        noise,
                    });
                }
            }
        }
        cases
    }
}

/// What one graph did at one indent.
#[derive(Clone, Debug, PartialEq)]
pub struct IndentResult {
    pub case: IndentCase,
    /// `thinning`, `pruned` or `gvg`.
    pub graph: &'static str,
    /// Junctions within `NEAR_INDENT_M` of the indent's sides.
    pub meet_points: usize,
}

impl IndentResult {
    pub fn grew_meet_point(&self) -> bool {
        self.meet_points > 0
    }

    /// The graph's name with the noise, as the plot's legend shows it.
    pub fn label(&self) -> String {
        if self.case.noise {
            format!("{} (noise)", self.graph)
        } else {
            self.graph.to_owned()
        }
    }

    pub fn sample(&self) -> IndentSample {
        IndentSample {
            depth_cells: self.case.depth_m / CELL_M,
            width_cells: self.case.width_m / CELL_M,
            graph: self.label(),
            grew_meet_point: self.grew_meet_point(),
        }
    }
}

/// The corridor with one indent, as one closed wall whose centre line lies half a thickness
/// outside the free space, so the free space is exactly [0, L] × [0, 2] plus the indent
/// [start, start + width] × [−depth, 0].
pub fn indent_world(depth_m: f64, width_m: f64) -> Result<World, StudyError> {
    if !(depth_m > 0.0 && depth_m <= 3.0 && width_m > 0.0 && width_m <= 4.0) {
        return Err(StudyError::BadIndent { depth_m, width_m });
    }
    let h = WALL_THICKNESS_M / 2.0;
    let (a, b) = (INDENT_START_M, INDENT_START_M + width_m);
    let (l, w) = (CORRIDOR_LENGTH_M, CORRIDOR_WIDTH_M);
    let spec = WorldSpec {
        walls: vec![WallSpec {
            name: "corridor".into(),
            points: vec![
                (-h, -h),
                (a - h, -h),
                (a - h, -depth_m - h),
                (b + h, -depth_m - h),
                (b + h, -h),
                (l + h, -h),
                (l + h, w + h),
                (-h, w + h),
            ],
            thickness: WALL_THICKNESS_M,
            closed: true,
        }],
        ..WorldSpec::default()
    };
    Ok(World::from_spec(&spec, Path::new("indent study"))?)
}

/// Runs every case; results in case order, three graphs (noise off) or two (noise on) each.
pub fn run_indent_study(study: &IndentStudy) -> Result<Vec<IndentResult>, StudyError> {
    let claims = ClaimSettings::default();
    let mut results = Vec::new();
    for case in study.cases() {
        let world = indent_world(case.depth_m, case.width_m)?;
        let near = |graph: &Graph| meet_points_near_indent(graph, case.width_m);
        let result = |graph: &'static str, meet_points: usize| IndentResult {
            case,
            graph,
            meet_points,
        };
        if case.noise {
            let scenario = drive_scenario(world)?;
            let output = run_scenario(&scenario, &RunOptions::default())?;
            if let Some(graphs) = output.graphs {
                results.push(result("thinning", near(&graphs.thinning)));
                results.push(result("pruned", near(&graphs.pruned)));
            }
        } else {
            let (frame, free, occupied) = rasterize(&world, case.depth_m);
            let mut skeleton = free.clone();
            Thinner::new().thin_in_place(&mut skeleton);
            let clearance = ClearanceMap::from_obstacles(&occupied, CELL_M);
            let thinning = extract_graph(&skeleton, &frame, &clearance);
            // Everything was seen: no unknown space, so no branch is an exit.
            let pruned = prune_indent_branches(&thinning, &claims, None)?;
            let gvg = world.gvg(&frame, &GvgSettings::default())?;
            results.push(result("thinning", near(&thinning)));
            results.push(result("pruned", near(&pruned)));
            results.push(result("gvg", near(&gvg)));
        }
    }
    Ok(results)
}

/// The smallest depth at which `graph` grew a meet point at some width, with `noise`.
pub fn smallest_branching_depth(results: &[IndentResult], graph: &str, noise: bool) -> Option<f64> {
    results
        .iter()
        .filter(|r| r.graph == graph && r.case.noise == noise && r.grew_meet_point())
        .map(|r| r.case.depth_m)
        .reduce(f64::min)
}

fn meet_points_near_indent(graph: &Graph, width_m: f64) -> usize {
    let (lo, hi) = (
        INDENT_START_M - NEAR_INDENT_M,
        INDENT_START_M + width_m + NEAR_INDENT_M,
    );
    junctions(graph)
        .iter()
        .map(|n| graph.nodes[n.0 as usize].position_m[0])
        .filter(|x| (lo..=hi).contains(x))
        .count()
}

/// The true world on the cell lattice: free cells are those reachable (4-connected) from the
/// corridor's middle that no solid covers; occupied cells are those a solid covers. The outside
/// of the building is neither, as a robot inside never sees it.
fn rasterize(world: &World, depth_m: f64) -> (RasterFrame, BitGrid, BitGrid) {
    let margin_m = WALL_THICKNESS_M + 0.3;
    let bottom_m = ((-depth_m - margin_m) / CELL_M).floor() * CELL_M;
    let frame = RasterFrame {
        width: ((CORRIDOR_LENGTH_M + 2.0 * margin_m) / CELL_M).round() as usize,
        height: ((CORRIDOR_WIDTH_M + margin_m - bottom_m) / CELL_M).round() as usize,
        resolution_m: CELL_M,
        origin_m: [-margin_m, bottom_m],
    };
    let occupied = BitGrid::from_fn(frame.width, frame.height, |col, row| {
        world.is_inside_solid(frame.cell_center_in_world(col, row))
    });
    let mut free = BitGrid::new(frame.width, frame.height);
    let seed = frame.cell_of_world([1.0, 1.0]);
    let mut queue: VecDeque<(usize, usize)> = seed.into_iter().collect();
    while let Some((col, row)) = queue.pop_front() {
        if free.get(col, row) || occupied.get(col, row) {
            continue;
        }
        free.set(col, row, true);
        let (c, r) = (col as isize, row as isize);
        for (nc, nr) in [(c - 1, r), (c + 1, r), (c, r - 1), (c, r + 1)] {
            let inside =
                nc >= 0 && nr >= 0 && (nc as usize) < frame.width && (nr as usize) < frame.height;
            if inside {
                queue.push_back((nc as usize, nr as usize));
            }
        }
    }
    (frame, free, occupied)
}

/// A drive along the corridor's axis from one end to the other, default LMS200 noise, mapped
/// with the true pose.
fn drive_scenario(world: World) -> Result<Scenario, StudyError> {
    let y = CORRIDOR_WIDTH_M / 2.0;
    let (from, to) = (0.8, CORRIDOR_LENGTH_M - 0.8);
    let spec = ScenarioSpec {
        start: StartSpec {
            x: from,
            y,
            heading_deg: 0.0,
        },
        drive: DriveSpec {
            waypoints: vec![Waypoint {
                x: to,
                y,
                speed_m_s: DRIVE_SPEED_M_S,
            }],
            ..DriveSpec::default()
        },
        duration_s: (to - from) / DRIVE_SPEED_M_S + 2.0,
        seed: 31,
        ..ScenarioSpec::default()
    };
    Ok(Scenario::with_world(
        spec,
        Path::new("indent study"),
        world,
    )?)
}
