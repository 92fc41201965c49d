//! Replaying a CARMEN log or a ROS 2 bag: its scans, as
//! [`SensorFrame`]s, through the same mapping loop as `thinmap run`
//! ([`map_frames`]), and a report of what it took.
//!
//! The log is streamed: one line (one message) is read at a time and each scan is mapped as it
//! comes, so a long log needs no more memory than its map and, for a bag, its odometry.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::features::{FeatureParams, FeatureReport, FeatureRun, LandmarkParams};
use crate::frame::SensorFrame;
use crate::hybrid::{hybrid_map, HybridMap};
use crate::io::carmen_read::{CarmenError, CarmenReader, LogOptions, LogSummary, PoseSource};
use crate::io::graph_json::GraphJson;
use crate::io::rosbag::{is_bag, BagError, BagReader, BagSummary, BagTopics};
use crate::localization::{
    settle, LocalizationParams, LocalizationReport, LocalizationTally, PoseEstimator,
    RelationsScore,
};
use crate::mapping::{
    map_frames, GraphSummary, GrowthCounts, IncrementalVsBatch, MapRun, MappingConfig,
    MappingSettings, MemoryReport, Placed, StageTimes, TopologyReport,
};
use crate::record::mcap_out::McapOutError;
use crate::record::{hybrid_marks, RecordOptions, Recorded, Recording};
use crate::ron_file::RonFileError;

/// Metres: the default longest range mapped (`--max-range`); longer readings are no-returns.
/// The LMS200 logs write no-returns at 81.83 or 81.91 m and read up to about 50 m, but beyond
/// 20 m the Intel log's readings are few (0.2 %) and mostly spurious, and at 1° steps their
/// beams are more than three 10 cm cells apart, too sparse to close a wall; every metre of
/// range also grows the square thinned around each scan. 20 m covers the longest corridor of
/// either building from its middle.
pub const DEFAULT_MAX_RANGE_M: f64 = 20.0;

/// The mapping settings a replay starts from without a settings file: the scenario defaults
/// (0.1 m cells in 10 m windows) with [`DEFAULT_MAX_RANGE_M`], and a keep radius that covers
/// the region thinned around each scan.
pub fn default_mapping_settings() -> MappingSettings {
    with_overrides(MappingSettings::default(), Some(DEFAULT_MAX_RANGE_M), None)
}

/// `settings` with the command line's maximum range and cell size where given. The grid's
/// `keep_radius_m` is then raised, where smaller, to the reach the mapper needs for that range
/// (√2 · (max_range_m + influence_max_m + margin_max_m): the zone and margin grown to their
/// caps), so a longer range is never refused for it and a grown region keeps its grid.
pub fn with_overrides(
    mut settings: MappingSettings,
    max_range_m: Option<f64>,
    cell_m: Option<f64>,
) -> MappingSettings {
    if let Some(m) = max_range_m {
        settings.grid.max_range_m = m;
    }
    if let Some(m) = cell_m {
        settings.grid.cell_m = m;
    }
    let reach_m = std::f64::consts::SQRT_2 * settings.largest_region_half_side_m();
    if reach_m.is_finite() && settings.grid.keep_radius_m < reach_m {
        settings.grid.keep_radius_m = reach_m;
    }
    settings
}

/// Reads a RON file holding [`MappingSettings`] (every field optional), with the scenario files'
/// RON options and error messages. A file that leaves `grid.max_range_m` out maps to
/// [`DEFAULT_MAX_RANGE_M`], as a replay without a file does: the scenarios' 8 m is the simulated
/// laser's range, and a file that only turns a stage off must not shorten a log's.
pub fn load_mapping_settings(path: &Path) -> Result<MappingSettings, RonFileError> {
    /// The one field whose default differs for a log, read apart from the rest.
    #[derive(Default, Deserialize)]
    struct Probe {
        #[serde(default)]
        grid: GridProbe,
    }
    #[derive(Default, Deserialize)]
    struct GridProbe {
        max_range_m: Option<f64>,
    }
    let file = crate::ron_file::RonFile::read(path)?;
    let options = crate::ron_file::implicit_some();
    let mut settings: MappingSettings = file.parse(&options)?;
    let probe: Probe = file.parse(&options)?;
    if probe.grid.max_range_m.is_none() {
        settings.grid.max_range_m = DEFAULT_MAX_RANGE_M;
    }
    Ok(settings)
}

/// `report.json` of a replay: deterministic for a log and its settings except `timing`.
#[derive(Clone, Debug, Serialize)]
pub struct ReplayReport {
    pub log: LogFacts,
    pub replay: ReplayFacts,
    /// Wall-clock figures: the only part that differs between two replays of one log.
    pub timing: ReplayTiming,
    pub memory: MemoryReport,
    pub incremental_vs_batch: IncrementalVsBatch,
    /// How often the adaptive zone and margin grew (see `MappingSettings::influence_max_m`).
    pub growth: GrowthCounts,
    pub graph: GraphSummary,
    /// The holes of the free space thinned (raw and after the stages that clean it).
    pub topology: TopologyReport,
    /// `corners`, `lines` and `features` as in a run's report; with no truth, only the
    /// landmarks' count and the extractors' speed (wall-clock, like `timing`).
    #[serde(flatten)]
    pub features: FeatureReport,
    /// The poses the scans were inserted at: the estimator's record with `--poses slam`, and
    /// with `--relations` their errors against them.
    pub localization: ReplayLocalization,
    /// The mapping settings used, after the command line's overrides.
    pub settings: MappingSettings,
}

/// `localization` of a replay: a run's, with the relations' score where asked for.
#[derive(Clone, Debug, Serialize)]
pub struct ReplayLocalization {
    #[serde(flatten)]
    pub estimate: LocalizationReport,
    /// The poses scored against a relations file (`--relations`), Kümmerle et al. 2009.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relations: Option<RelationsScore>,
}

/// What the reader saw in the log.
#[derive(Clone, Debug, Serialize)]
pub struct LogFacts {
    pub path: String,
    #[serde(flatten)]
    pub read: LogRead,
}

/// A CARMEN log's line counts, or a bag's topics and frames.
#[derive(Clone, Debug, Serialize)]
#[serde(untagged)]
pub enum LogRead {
    Carmen(LogSummary),
    Bag(BagSummary),
}

impl LogRead {
    /// Seconds from the first scan to the last, where positive.
    pub fn duration_s(&self) -> Option<f64> {
        match self {
            LogRead::Carmen(summary) => summary.duration_s(),
            LogRead::Bag(summary) => summary.duration_s(),
        }
    }
}

/// The frames of a CARMEN log or of a bag (told apart by [`is_bag`]).
pub enum LogReader<'a> {
    Carmen(Box<CarmenReader<'a>>),
    Bag(Box<BagReader>),
}

impl LogReader<'_> {
    /// Opens `path`; `topics` picks a bag's topics (a CARMEN log has none).
    pub fn open(path: &Path, options: LogOptions, topics: &BagTopics) -> Result<Self, ReplayError> {
        Ok(match is_bag(path) {
            true => LogReader::Bag(Box::new(BagReader::open(path, options, topics)?)),
            false => LogReader::Carmen(Box::new(CarmenReader::open(path, options)?)),
        })
    }

    /// What was read; complete once every frame has been taken.
    pub fn into_summary(self) -> LogRead {
        match self {
            LogReader::Carmen(reader) => LogRead::Carmen(reader.into_summary()),
            LogReader::Bag(reader) => LogRead::Bag(reader.into_summary()),
        }
    }
}

impl Iterator for LogReader<'_> {
    type Item = Result<SensorFrame, ReplayError>;

    fn next(&mut self) -> Option<Self::Item> {
        match self {
            LogReader::Carmen(reader) => Some(reader.next()?.map_err(ReplayError::from)),
            LogReader::Bag(reader) => Some(reader.next()?.map_err(ReplayError::from)),
        }
    }
}

/// How the log was read.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ReplayFacts {
    pub poses: PoseSource,
    /// The first beam's angle for FLASER lines of 180 or 360 readings, degrees.
    pub first_beam_angle_deg: f64,
    /// The longest range mapped, metres: the settings' (`grid.max_range_m`); a scan's own
    /// maximum applies where shorter.
    pub max_range_m: f64,
    pub lenient: bool,
}

impl ReplayFacts {
    fn of(options: &LogOptions, settings: &MappingSettings) -> Self {
        Self {
            poses: options.poses,
            // Rounded to 1e-9° so that −90° reads back as written, not as −90.00000000000001.
            first_beam_angle_deg: (options.first_beam_angle_rad.to_degrees() * 1e9).round() / 1e9,
            max_range_m: settings.grid.max_range_m,
            lenient: options.lenient,
        }
    }
}

/// Wall-clock figures of a replay.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ReplayTiming {
    /// Scans mapped.
    pub scans: usize,
    /// Median insert + thin + graph + merge time of one scan, milliseconds.
    pub per_scan_ms_p50: f64,
    /// 99th percentile of the same, milliseconds.
    pub per_scan_ms_p99: f64,
    /// Each stage's mean per scan: where the time goes.
    pub stages: StageTimes,
    /// From the first scan's timestamp to the last's, seconds; null when that is not positive
    /// (corrected logs may carry only zeros).
    pub log_duration_s: Option<f64>,
    /// Reading, mapping and the batch comparison together, seconds.
    pub wall_time_s: f64,
    /// `log_duration_s / wall_time_s`: how much faster than the robot the replay ran; null
    /// where either is unknown or zero.
    pub real_time_factor: Option<f64>,
}

impl ReplayTiming {
    fn of(map: &MapRun, log_duration_s: Option<f64>, wall_time_s: f64) -> Self {
        Self {
            scans: map.scan_timing.scans,
            per_scan_ms_p50: map.scan_timing.per_scan_ms_p50,
            per_scan_ms_p99: map.scan_timing.per_scan_ms_p99,
            stages: map.stage_ms,
            log_duration_s,
            wall_time_s,
            real_time_factor: log_duration_s
                .filter(|_| wall_time_s > 0.0)
                .map(|d| d / wall_time_s),
        }
    }
}

/// Everything a replay produced.
pub struct ReplayOutput {
    pub report: ReplayReport,
    pub map: MapRun,
    /// Each scan's timestamp and the pose it was inserted at, in order: poses.txt.
    pub localization: LocalizationTally,
    /// `map.graph` as graph.json has it: stable ids and feature nodes.
    pub graph_json: GraphJson,
    /// The figure and the MCAP recording, when asked for.
    pub recorded: Option<Recorded>,
}

/// Why a replay stopped.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    #[error(transparent)]
    Log(#[from] CarmenError),
    #[error(transparent)]
    Bag(#[from] BagError),
    #[error("{}: recording the replay", path.display())]
    Record { path: PathBuf, source: McapOutError },
}

/// The final figure and the recording's end: the map with the confirmed corners and the
/// feature nodes (no overlay: a log has no truth to draw).
fn finish_recording(
    path: &Path,
    recording: Recording,
    map: &MapRun,
    features: &FeatureRun,
    hybrid: &HybridMap,
) -> Result<Recorded, ReplayError> {
    let (corners, feature_nodes_m) = hybrid_marks(features, hybrid);
    let finished = recording.finish(
        path.display().to_string(),
        &map.graph,
        &map.full_grid,
        map.raster.as_ref(),
        None,
        corners,
        &feature_nodes_m,
    );
    finished.map_err(|source| ReplayError::Record {
        path: path.to_owned(),
        source,
    })
}

impl ReplayReport {
    /// The report of a replay of `path` that read `summary` and mapped `map` with `features`.
    fn of(
        path: &Path,
        summary: LogRead,
        (options, settings): (&LogOptions, MappingSettings),
        timing: ReplayTiming,
        map: &MapRun,
        features: &FeatureRun,
        estimate: LocalizationReport,
    ) -> Self {
        ReplayReport {
            log: LogFacts {
                path: path.display().to_string(),
                read: summary,
            },
            replay: ReplayFacts::of(options, &settings),
            timing,
            memory: map.memory,
            incremental_vs_batch: map.incremental_vs_batch,
            growth: map.growth,
            graph: map.summary,
            topology: map.topology.clone(),
            features: features.report(),
            localization: ReplayLocalization {
                estimate,
                relations: None,
            },
            settings,
        }
    }
}

/// Replays the log or bag at `path` (a bag's topics picked automatically): every scan is mapped
/// at the pose `options.poses` picks. With `record`, also draws the final map (no true walls:
/// real data has none) and records the run for Foxglove.
pub fn replay_log(
    path: &Path,
    options: LogOptions,
    mapping: MappingConfig,
    localization: &LocalizationParams,
    record: Option<RecordOptions>,
) -> Result<ReplayOutput, ReplayError> {
    let started = Instant::now();
    let reader = LogReader::open(path, options, &BagTopics::default())?;
    replay_reader(
        (path, reader, started),
        options,
        mapping,
        localization,
        record,
    )
}

/// [`replay_log`] of a reader opened at `started` (reading a bag's poses is part of its time).
pub fn replay_reader(
    (path, mut reader, started): (&Path, LogReader, Instant),
    options: LogOptions,
    mapping: MappingConfig,
    localization: &LocalizationParams,
    record: Option<RecordOptions>,
) -> Result<ReplayOutput, ReplayError> {
    let settings = mapping.settings();
    let record_error = |source| ReplayError::Record {
        path: path.to_owned(),
        source,
    };
    let seam_m = mapping.grid.geometry.window_m();
    let mut recording = match record {
        Some(record) => Some(Recording::new(record, Vec::new(), seam_m).map_err(record_error)?),
        None => None,
    };
    // Corners need no truth: real data gets landmarks and feature nodes too, unscored.
    let mut features = FeatureRun::new(&FeatureParams::default(), &LandmarkParams::default());
    let poses = options.poses;
    let mut estimator = (poses == PoseSource::Slam)
        .then(|| PoseEstimator::new(localization.clone(), FeatureParams::default()));
    let mut tally = LocalizationTally::default();
    // Loop closure moves the poses after their scans went in: the map follows them.
    let following = (estimator.as_ref()).is_some_and(|e| e.loops().is_some());
    // The features are observed as each pose is known: the corner corrector reads the
    // landmarks of the scans before.
    let frames = reader.by_ref().map(|frame| {
        frame.map(|frame| {
            let estimate =
                (estimator.as_mut()).map(|e| e.estimate(&frame, features.landmark_store()));
            let world_from_robot =
                estimate.map_or_else(|| poses.world_from_robot(&frame), |e| e.pose);
            tally.add(frame.stamp(), &world_from_robot, estimate, frame.truth);
            features.observe(&frame, &world_from_robot, None);
            let moved = (estimator.as_ref())
                .zip(estimate)
                .and_then(|(e, s)| e.moved(&s));
            Placed {
                frame,
                pose: world_from_robot,
                moved,
            }
        })
    });
    let map = map_frames(
        frames,
        mapping.clone(),
        following,
        |frame, world_from_robot, mapper, full_grid| match &mut recording {
            Some(recording) => recording
                .on_scan(frame, world_from_robot, full_grid, || mapper.graph())
                .map_err(record_error),
            None => Ok(()),
        },
    )?;
    let fresh = FeatureRun::new(&FeatureParams::default(), &LandmarkParams::default());
    let (map, features) = settle(
        estimator.as_ref(),
        &mut tally,
        (fresh, None),
        (map, features),
    );
    let hybrid = hybrid_map(&map.graph, &map.node_ids, &features.confirmed_landmarks());
    let graph_json = GraphJson::from_hybrid(&hybrid);
    let recorded = match recording {
        Some(recording) => Some(finish_recording(path, recording, &map, &features, &hybrid)?),
        None => None,
    };
    let summary = reader.into_summary();
    let timing = ReplayTiming::of(&map, summary.duration_s(), started.elapsed().as_secs_f64());
    let estimate = tally.report(poses.name(), localization.correctors());
    let report = ReplayReport::of(
        path,
        summary,
        (&options, settings),
        timing,
        &map,
        &features,
        estimate,
    );
    Ok(ReplayOutput {
        report,
        map,
        localization: tally,
        graph_json,
        recorded,
    })
}
