//! Running a scenario: simulate, map every scan, compare with batch thinning, judge the checks.

use std::borrow::Cow;
use std::time::Instant;

use super::check::{Check, GraphKind, Metric};
use super::graphs::{Claims, GraphMeasures, RunGraphs};
use super::report::{
    peak_rss_mib, tenths_p50, BatchShift, BesideRun, PaperClaims, Report, RunFacts, ShiftStability,
    StabilityReport, Timing,
};
use super::shift::{shift_beside, MovedRun};
use super::{PoseSourceSpec, Scenario, ScenarioError};
use crate::features::{FeatureMetrics, FeatureReport, FeatureRun};
use crate::grid::{known_on, unknown_on, LocalRaster, OccupancyGrid};
use crate::hybrid::hybrid_map;
use crate::io::graph_json::GraphJson;
use crate::localization::{settle, LocalizationReport, LocalizationTally, PoseEstimator};
use crate::mapping::{
    map_frames, GraphSummary, IncrementalVsBatch, MapRun, Mapper, MemoryReport, Placed,
    TopologyReport,
};
use crate::record::mcap_out::McapOutError;
use crate::record::{hybrid_marks, RecordOptions, Recorded, Recording};
use crate::render::CornerMark;
use crate::sim::{SimEvent, Simulation};
use crate::thinning::BitGrid;
use crate::topology::Graph;
use crate::truth::{
    loop_around_object, min_clearance_m, prune_indent_branches, stability, StabilityStep,
    TruthError,
};
use crate::world::World;

/// How a run differs from its scenario file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunOptions {
    /// Moves the world and the start by this much, metres.
    pub shift_m: [f64; 2],
    /// What to record besides the report; `None` records nothing (the suite's tests).
    pub record: Option<RecordOptions>,
}

/// Everything a run produced.
pub struct RunOutput {
    pub report: Report,
    /// The incremental global graph, and each node's stable id.
    pub graph: Graph,
    pub node_ids: Vec<u32>,
    /// `graph` as graph.json has it: stable ids and the feature nodes of confirmed landmarks.
    pub graph_json: GraphJson,
    /// Thinning of the final full grid, once.
    pub batch: Graph,
    /// The graphs measured side by side; `None` when nothing was mapped.
    pub graphs: Option<RunGraphs>,
    /// The final grid with every window (no eviction); `None` when nothing was mapped.
    pub raster: Option<LocalRaster>,
    /// The figure, animation and MCAP recording, when asked for.
    pub recorded: Option<Recorded>,
    /// Each scan's mapping time, ms (wall-clock), for the timing plot.
    pub scan_ms: Vec<f64>,
    /// The poses the scans were inserted at: poses.txt.
    pub localization: LocalizationTally,
}

/// The metrics of a mapping against its batch thinning and of its memory, for the run's own
/// mapping and for those beside it; `None` for any other metric, or a ratio to an empty grid.
pub fn mapping_metric(
    metric: Metric,
    versus: &IncrementalVsBatch,
    memory: &MemoryReport,
) -> Option<f64> {
    let of_full = |bytes: usize| {
        (memory.grid_bytes_full > 0).then(|| bytes as f64 / memory.grid_bytes_full as f64)
    };
    match metric {
        Metric::HausdorffToBatchM => Some(versus.hausdorff_m),
        Metric::CycleRankEqualsBatch => Some(f64::from(u8::from(versus.cycle_rank_equal))),
        Metric::TopologyToGridRatio => of_full(memory.topology_bytes),
        Metric::KeptToGridRatio => of_full(memory.kept_bytes),
        _ => None,
    }
}

/// Runs a scenario to its end: map the simulated frames (with the modes beside and the flicker
/// tracked as it goes), draw and measure the graphs, judge the checks, report and record.
/// Errors are the scenario's (a start pose in collision).
pub fn run_scenario(scenario: &Scenario, options: &RunOptions) -> Result<RunOutput, ScenarioError> {
    let started = Instant::now();
    let world = shifted_world(scenario, options);
    let mut sim = start_simulation(scenario, options, &world)?;
    let mut recording = start_recording(scenario, options, &world)?;
    let Mapped {
        map,
        features,
        localization: tally,
        flicker,
        beside,
    } = map_simulation(scenario, &world, &mut sim, &mut recording)?;
    let stats = sim.stats().clone();
    let pose_source = scenario.spec.pose_source.name();
    let localization = tally.report(pose_source, scenario.localization.correctors());
    let drawn = Drawn::new(scenario, &world, &map)?;
    let mut stability = flicker.report();
    (stability.shift, stability.shift_batch) = shift_stability(scenario, options, &map)?;
    let timing = timing_of(&map, stats.sim_time_s, started);
    let hybrid = hybrid_map(&map.graph, &map.node_ids, &features.confirmed_landmarks());
    let measured = Measured {
        scenario,
        world: &world,
        claims: drawn.claims.as_ref(),
        graphs: drawn.graphs.as_ref(),
        stability,
        snapshots: &flicker.snapshots,
        versus: &map.incremental_vs_batch,
        memory: &map.memory,
        topology: &map.topology,
        timing: &timing,
        features: features.metrics(Some(hybrid.feature_node_count())),
        feature_report: features.report(),
        localization: &localization,
    };
    let checks: Vec<_> = (scenario.checks.iter())
        .map(|check| check.judge(measured.measure(check)))
        .collect();
    let report = Report {
        scenario: scenario.path.display().to_string(),
        seed: scenario.config.seed,
        passed: checks.iter().all(|c| c.passed),
        checks,
        stability: measured.stability,
        features: measured.feature_report.clone(),
        localization: localization.clone(),
        timing,
        memory: map.memory,
        incremental_vs_batch: map.incremental_vs_batch,
        growth: map.growth,
        graph: map.summary,
        topology: map.topology.clone(),
        evicted_cells_beside: beside,
        paper_claims: drawn.claims.as_ref().map(PaperClaims::of),
        claims: drawn.claims,
        graph_measures: drawn.measures,
        run: RunFacts {
            pose_source: scenario.spec.pose_source.name(),
            shift_m: options.shift_m,
            collisions: stats.collisions,
            distance_m: stats.distance_m,
        },
    };
    let overlay = (options.record.as_ref())
        .and_then(|r| r.overlay)
        .and_then(|kind| drawn.graphs.as_ref()?.get(kind));
    let marks = hybrid_marks(&features, &hybrid);
    let recorded =
        (recording.map(|r| finish_recording(scenario, r, &map, overlay, marks))).transpose()?;
    Ok(RunOutput {
        report,
        graph: map.graph,
        node_ids: map.node_ids,
        graph_json: GraphJson::from_hybrid(&hybrid),
        batch: map.batch,
        graphs: drawn.graphs,
        raster: map.raster,
        recorded,
        scan_ms: map.scan_ms,
        localization: tally,
    })
}

/// The simulation of the scenario's robot, its start and drive shifted with the world.
fn start_simulation(
    scenario: &Scenario,
    options: &RunOptions,
    world: &World,
) -> Result<Simulation, ScenarioError> {
    let mut config = scenario.config.clone();
    config.start.x += options.shift_m[0];
    config.start.y += options.shift_m[1];
    config.drive = config.drive.translated(options.shift_m);
    Simulation::new(world, config).map_err(|source| ScenarioError::Start {
        path: scenario.path.clone(),
        source,
    })
}

/// The recording asked for, drawn over the world's walls with the grid's window seams.
fn start_recording(
    scenario: &Scenario,
    options: &RunOptions,
    world: &World,
) -> Result<Option<Recording>, ScenarioError> {
    let Some(record) = &options.record else {
        return Ok(None);
    };
    let walls: Vec<[[f64; 2]; 2]> = world.wall_segments().iter().map(|s| [s.a, s.b]).collect();
    let seam_m = scenario.mapping.grid.geometry.window_m();
    Recording::new(record.clone(), walls, seam_m)
        .map(Some)
        .map_err(|source| record_error(scenario, source))
}

/// The run's timing: per-scan figures of the mapping, the simulated and the wall-clock time.
fn timing_of(map: &MapRun, sim_time_s: f64, started: Instant) -> Timing {
    let (first_tenth, last_tenth) = tenths_p50(&map.scan_ms);
    Timing {
        scans: map.scan_timing.scans,
        per_scan_ms_p50: map.scan_timing.per_scan_ms_p50,
        per_scan_ms_p99: map.scan_timing.per_scan_ms_p99,
        per_scan_ms_p50_first_tenth: first_tenth,
        per_scan_ms_p50_last_tenth: last_tenth,
        sim_time_s,
        wall_time_s: started.elapsed().as_secs_f64(),
        peak_rss_mib: peak_rss_mib(),
    }
}

/// The final figure and the recording's end: the map with `overlay` drawn over it, the
/// confirmed corners and the feature nodes (`marks`).
fn finish_recording(
    scenario: &Scenario,
    recording: Recording,
    map: &MapRun,
    overlay: Option<&Graph>,
    (corners, feature_nodes_m): (Vec<CornerMark>, Vec<[f64; 2]>),
) -> Result<Recorded, ScenarioError> {
    (recording.finish(
        scenario.path.display().to_string(),
        &map.graph,
        &map.full_grid,
        map.raster.as_ref(),
        overlay,
        corners,
        &feature_nodes_m,
    ))
    .map_err(|source| record_error(scenario, source))
}

/// What mapping a simulation gave: the map, the features over it, the flicker tracked and the
/// modes mapped beside.
struct Mapped<'a> {
    map: MapRun,
    features: FeatureRun,
    localization: LocalizationTally,
    flicker: FlickerTracker<'a>,
    beside: Vec<BesideRun>,
}

/// Maps every scan of `sim` at the scenario's pose source, with the features, the recording,
/// the mappers beside and the flicker fed scan by scan.
fn map_simulation<'a>(
    scenario: &'a Scenario,
    world: &World,
    sim: &mut Simulation,
    recording: &mut Option<Recording>,
) -> Result<Mapped<'a>, ScenarioError> {
    let mut features = FeatureRun::new(&scenario.features, &scenario.landmarks);
    let mut beside = mappers_beside(scenario);
    let mut flicker = FlickerTracker::new(scenario);
    let pose_source = scenario.spec.pose_source;
    let mut estimator = (pose_source == PoseSourceSpec::Slam)
        .then(|| PoseEstimator::new(scenario.localization.clone(), scenario.features));
    let mut localization = LocalizationTally::default();
    // Loop closure moves the poses after their scans went in: the map follows them.
    let following = (estimator.as_ref()).is_some_and(|e| e.loops().is_some());
    // The features are observed as each pose is known: the corner corrector reads the
    // landmarks of the scans before.
    let frames = sim.by_ref().filter_map(|event| match event {
        SimEvent::Scan { frame, .. } => {
            let estimate =
                (estimator.as_mut()).map(|e| e.estimate(&frame, features.landmark_store()));
            let world_from_robot = match (pose_source, estimate) {
                (_, Some(estimate)) => estimate.pose,
                (PoseSourceSpec::Odometry | PoseSourceSpec::Slam, None) => frame.odom,
                (PoseSourceSpec::Truth, None) => frame.truth.unwrap_or(frame.odom),
            };
            localization.add(frame.stamp(), &world_from_robot, estimate, frame.truth);
            features.observe(&frame, &world_from_robot, Some(world));
            let moved = (estimator.as_ref())
                .zip(estimate)
                .and_then(|(e, s)| e.moved(&s));
            Some(Ok(Placed {
                frame,
                pose: world_from_robot,
                moved,
            }))
        }
        _ => None,
    });
    let map = map_frames(
        frames,
        scenario.mapping.clone(),
        following,
        |frame, world_from_robot, mapper, full_grid| {
            for other in &mut beside {
                other.process(frame, *world_from_robot);
            }
            if let Some(recording) = recording {
                recording
                    .on_scan(frame, world_from_robot, full_grid, || mapper.graph())
                    .map_err(|source| record_error(scenario, source))?;
            }
            flicker.after_scan(frame.time_s, mapper, full_grid)
        },
    )?;
    // The mappers beside and the flicker keep what they saw online.
    let fresh = FeatureRun::new(&scenario.features, &scenario.landmarks);
    let (map, features) = settle(
        estimator.as_ref(),
        &mut localization,
        (fresh, Some(world)),
        (map, features),
    );
    let beside = beside_runs(&beside, &map.batch);
    Ok(Mapped {
        map,
        features,
        localization,
        flicker,
        beside,
    })
}

/// The four graphs of a run's end, their claim counts and measures; `None` when nothing was
/// mapped.
struct Drawn {
    graphs: Option<RunGraphs>,
    claims: Option<Claims>,
    measures: Option<GraphMeasures>,
}

impl Drawn {
    fn new(scenario: &Scenario, world: &World, map: &MapRun) -> Result<Self, ScenarioError> {
        let truth_error = |source| truth_error(scenario, source);
        let Some(raster) = &map.raster else {
            return Ok(Self {
                graphs: None,
                claims: None,
                measures: None,
            });
        };
        let graphs = RunGraphs::new(
            map.graph.clone(),
            &map.full_grid,
            raster,
            world,
            &scenario.claims,
            &scenario.gvg,
        )
        .map_err(truth_error)?;
        let claims = graphs.claims(&scenario.claims).map_err(truth_error)?;
        let measures = graphs.measures(&scenario.claims).map_err(truth_error)?;
        Ok(Self {
            graphs: Some(graphs),
            claims: Some(claims),
            measures: Some(measures),
        })
    }
}

/// `stability.shift` and `stability.shift_batch`: with `shift_beside`, the scenario run again in
/// the moved world and compared with `map`.
fn shift_stability(
    scenario: &Scenario,
    options: &RunOptions,
    map: &MapRun,
) -> Result<(Option<ShiftStability>, Option<BatchShift>), ScenarioError> {
    let shift = shift_beside(scenario, options.shift_m, map, |moved, shift_m| {
        let options = RunOptions {
            shift_m,
            ..RunOptions::default()
        };
        let run = run_scenario(moved, &options)?;
        Ok(MovedRun {
            graph: run.graph,
            batch: run.batch,
            raster: run.raster,
        })
    })?;
    let (shift, batch) = shift.unzip();
    Ok((shift, batch.flatten()))
}

fn truth_error(scenario: &Scenario, source: TruthError) -> ScenarioError {
    ScenarioError::Truth {
        path: scenario.path.clone(),
        section: "claims",
        source,
    }
}

fn record_error(scenario: &Scenario, source: McapOutError) -> ScenarioError {
    ScenarioError::Record {
        path: scenario.path.clone(),
        source,
    }
}

/// The scenario's world, moved by `--shift`.
fn shifted_world<'a>(scenario: &'a Scenario, options: &RunOptions) -> Cow<'a, World> {
    if options.shift_m == [0.0, 0.0] {
        Cow::Borrowed(&scenario.world)
    } else {
        Cow::Owned(scenario.world.translated(options.shift_m))
    }
}

/// A mapper for each of the scenario's `evicted_cells_beside`, fed the run's frames.
fn mappers_beside(scenario: &Scenario) -> Vec<Mapper> {
    (scenario.spec.evicted_cells_beside.iter())
        .map(|&evicted_cells| {
            let mut config = scenario.mapping.clone();
            config.grid.evicted_cells = evicted_cells;
            config.grid.settings.evicted_cells = evicted_cells;
            Mapper::new(config)
        })
        .collect()
}

/// What the mappers beside the run made, against the run's own batch thinning.
fn beside_runs(beside: &[Mapper], batch: &Graph) -> Vec<BesideRun> {
    (beside.iter())
        .map(|other| {
            let graph = other.graph();
            BesideRun {
                evicted_cells: other.config().grid.evicted_cells,
                memory: other.memory(),
                incremental_vs_batch: IncrementalVsBatch::compare(&graph, batch)
                    .under(&other.config().grid),
                graph: GraphSummary::of(&graph),
            }
        })
        .collect()
}

/// The global graph every `snapshot_every_scans` scans: the snapshots change-following reads,
/// and node appearances and disappearances between consecutive ones, raw and pruned.
struct FlickerTracker<'a> {
    scenario: &'a Scenario,
    scans: usize,
    /// Only the last snapshot is kept whole (flicker compares consecutive ones) and, of the
    /// others, what change-following reads: memory stays bounded over long runs.
    snapshots: Vec<Snapshot>,
    /// The last snapshot, raw and pruned, with its known cells.
    previous: Option<(Graph, Graph, Option<BitGrid>)>,
    /// `[raw, pruned]` × `[appearances, disappearances]`.
    counts: [[usize; 2]; 2],
}

impl<'a> FlickerTracker<'a> {
    fn new(scenario: &'a Scenario) -> Self {
        Self {
            scenario,
            scans: 0,
            snapshots: Vec::new(),
            previous: None,
            counts: [[0; 2]; 2],
        }
    }

    /// Counts a scan just mapped; on a snapshot's scan, compares the graph with the last one.
    fn after_scan(
        &mut self,
        time_s: f64,
        mapper: &Mapper,
        full_grid: &OccupancyGrid,
    ) -> Result<(), ScenarioError> {
        self.scans += 1;
        let every = self.scenario.spec.snapshot_every_scans;
        if every == 0 || !self.scans.is_multiple_of(every) {
            return Ok(());
        }
        let truth_error = |source| truth_error(self.scenario, source);
        let graph = mapper.graph();
        let known = known_on(mapper.grid(), &graph.frame);
        // Pruned as the reported pruned graph is: frontier by the full grid's unknown
        // cells, not by the windows the mapper dropped.
        let unknown = unknown_on(full_grid, &graph.frame);
        let pruned = prune_indent_branches(&graph, &self.scenario.claims, unknown.as_ref())
            .map_err(truth_error)?;
        if let Some((last, last_pruned, last_known)) = &self.previous {
            for (graph_index, before, now) in [(0, last, &graph), (1, last_pruned, &pruned)] {
                let steps = [
                    StabilityStep {
                        graph: before,
                        known: last_known.as_ref(),
                    },
                    StabilityStep {
                        graph: now,
                        known: known.as_ref(),
                    },
                ];
                let tolerance_m = self.scenario.spec.stability_tolerance_m;
                let step = stability(&steps, tolerance_m).map_err(truth_error)?;
                self.counts[graph_index][0] += step.appearances;
                self.counts[graph_index][1] += step.disappearances;
            }
        }
        self.snapshots.push(Snapshot {
            scans: self.scans,
            time_s,
            cycle_rank: graph.cycle_rank(),
        });
        self.previous = Some((graph, pruned, known));
        Ok(())
    }

    fn report(&self) -> StabilityReport {
        StabilityReport {
            snapshot_every_scans: self.scenario.spec.snapshot_every_scans,
            snapshots: self.snapshots.len(),
            appearances: self.counts[0][0],
            disappearances: self.counts[0][1],
            pruned_appearances: self.counts[1][0],
            pruned_disappearances: self.counts[1][1],
            shift: None,
            shift_batch: None,
        }
    }
}

/// Everything a check can measure, once the run is over.
struct Measured<'a> {
    scenario: &'a Scenario,
    world: &'a World,
    claims: Option<&'a Claims>,
    graphs: Option<&'a RunGraphs>,
    stability: StabilityReport,
    snapshots: &'a [Snapshot],
    versus: &'a IncrementalVsBatch,
    memory: &'a MemoryReport,
    topology: &'a TopologyReport,
    timing: &'a Timing,
    features: FeatureMetrics,
    feature_report: FeatureReport,
    localization: &'a LocalizationReport,
}

impl Measured<'_> {
    /// What `check` measures; `None` where it was not measured.
    fn measure(&self, check: &Check) -> Option<f64> {
        match check.graph {
            Some(kind) => self.on_graph(check, kind),
            None => mapping_metric(check.metric, self.versus, self.memory)
                .or_else(|| self.on_run(check)),
        }
    }

    fn on_graph(&self, check: &Check, kind: GraphKind) -> Option<f64> {
        let count = |n: usize| Some(n as f64);
        let claim = self.claims?.get(kind)?;
        let graph = self.graphs?.get(kind)?;
        let stability = &self.stability;
        match check.metric {
            Metric::BoundaryEdges => count(claim.boundary_edges),
            Metric::WeakMeetPoints => count(claim.weak_meet_points),
            Metric::IndentMeetPoints => count(claim.indent_meet_points),
            Metric::FrontierEndPoints => count(claim.frontier_end_points),
            Metric::Junctions => count(claim.junctions),
            Metric::EndPoints => count(graph.degrees().iter().filter(|&&d| d == 1).count()),
            Metric::Cycles | Metric::CycleRank => count(claim.cycles),
            Metric::LoopAround => {
                let name = check.object.as_deref()?;
                let around = loop_around_object(graph, self.world, name).ok()?;
                Some(f64::from(u8::from(around.is_some())))
            }
            Metric::MinClearanceM => Some(min_clearance_m(graph)).filter(|c| c.is_finite()),
            // The baselines are drawn once, from the run's end (their checks are refused).
            Metric::Flicker if stability.snapshots > 1 => match kind {
                GraphKind::Thinning => count(stability.appearances + stability.disappearances),
                GraphKind::Pruned => {
                    count(stability.pruned_appearances + stability.pruned_disappearances)
                }
                GraphKind::Gvg | GraphKind::GridGvd => None,
            },
            Metric::JunctionPrecision | Metric::JunctionRecall | Metric::HausdorffM => {
                let versus = (self.graphs?)
                    .versus(kind, check.reference?, &self.scenario.claims)
                    .ok()??;
                match check.metric {
                    Metric::JunctionPrecision => Some(versus.junction_precision),
                    Metric::JunctionRecall => Some(versus.junction_recall),
                    _ => versus.hausdorff_m,
                }
            }
            _ => None,
        }
    }

    fn on_run(&self, check: &Check) -> Option<f64> {
        let landmarks = &self.feature_report.corners.landmarks;
        match check.metric {
            Metric::PerScanMsP50 => Some(self.timing.per_scan_ms_p50),
            Metric::PerScanMsP99 => Some(self.timing.per_scan_ms_p99),
            Metric::CornerPrecision => self.features.corner_precision,
            Metric::CornerRecall => self.features.corner_recall,
            Metric::LandmarkDuplicates => self.features.landmark_duplicates,
            Metric::FeatureNodes => self.features.feature_nodes,
            Metric::LandmarkPositionErrorM => landmarks.mean_position_error_m,
            Metric::LandmarkOrientationErrorDeg => landmarks.mean_orientation_error_deg,
            Metric::FeatureScansPerS => self.feature_report.features.scans_per_s,
            Metric::ArtefactHoles => Some(self.topology.holes.unknown_only as f64),
            Metric::ShiftJunctionsMatched => {
                (self.stability.shift).map(|s| s.junctions_matched_both_ways())
            }
            Metric::ShiftCountChange => self.stability.shift.map(|s| s.count_change()),
            Metric::ShiftOpenedJunctionsMatched => (self.stability.shift_batch)
                .map(|s| s.open_free_space.junctions_matched_both_ways()),
            Metric::ShiftOpenedCountChange => {
                (self.stability.shift_batch).map(|s| s.open_free_space.count_change())
            }
            Metric::AteM => self.localization.ate_m,
            Metric::AteDeg => self.localization.ate_deg,
            Metric::ScansToFollowChange => {
                let object = (self.world.movables.iter())
                    .find(|m| Some(&m.name) == check.object.as_ref())?;
                let active = object.motion.active_interval_s()?;
                scans_to_follow_change(self.snapshots, active).map(|n| n as f64)
            }
            _ => None,
        }
    }
}

/// The global graph every `snapshot_every_scans` scans, as change-following reads it.
struct Snapshot {
    /// Scans mapped so far.
    scans: usize,
    time_s: f64,
    cycle_rank: usize,
}

/// See [`Metric::ScansToFollowChange`]: scans from the first snapshot after the motion ends to
/// the first snapshot after its start from which the cycle rank stays changed.
fn scans_to_follow_change(snapshots: &[Snapshot], (start_s, end_s): (f64, f64)) -> Option<usize> {
    let before = snapshots.iter().rfind(|s| s.time_s <= start_s)?.cycle_rank;
    let mut follows = None;
    for (i, s) in snapshots
        .iter()
        .enumerate()
        .filter(|(_, s)| s.time_s > start_s)
    {
        match (s.cycle_rank != before, follows) {
            (true, None) => follows = Some(i),
            (false, _) => follows = None,
            (true, Some(_)) => {}
        }
    }
    let shown = &snapshots[follows?];
    let ended_at = snapshots.iter().find(|s| s.time_s >= end_s)?.scans;
    Some(shown.scans.saturating_sub(ended_at))
}
