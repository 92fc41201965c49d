use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use thinmap::grid::EvictedCells;
use thinmap::io::carmen_read::{LogOptions, LogSettings, PoseSource};
use thinmap::io::rosbag::BagTopics;
use thinmap::localization::{
    Corrector, LocalizationParams, LocalizationSettings, LoopDetector, Relations,
};
use thinmap::mapping::{MappingConfig, MappingSettings};
use thinmap::out_of_range::{Located, OutOfRange};
use thinmap::record::RecordOptions;
use thinmap::replay::{
    default_mapping_settings, load_mapping_settings, replay_reader, with_overrides, LogRead,
    LogReader, ReplayReport,
};
use thinmap::ron_file::{implicit_some, RonFile};

use super::out_dir::OutDir;

#[derive(Debug, clap::Args)]
pub struct ReplayArgs {
    /// The CARMEN log, plain or gzip-compressed (told by its content), or a ROS 2 bag: a
    /// rosbag2 folder or its metadata.yaml, an `.mcap` or a `.db3` file.
    pub log: PathBuf,
    /// A bag's `sensor_msgs/msg/LaserScan` topic, where it has more than one.
    #[arg(long, value_name = "TOPIC")]
    pub scan_topic: Option<String>,
    /// A bag's `nav_msgs/msg/Odometry` topic, where it has more than one (without one, the
    /// pose is `/tf`'s `odom → base_link`).
    #[arg(long, value_name = "TOPIC")]
    pub odom_topic: Option<String>,
    /// Output folder for report.json and graph.json (default: out/<log name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Which pose places each scan: `logged` (the scan line's pose, SLAM-corrected in a
    /// corrected log; a simulated log's TRUEPOS), `odometry` (the ODOM stream at the scan's
    /// time, else the scan line's odometry fields) or `slam` (estimated online from the
    /// odometry and the scans by the `--correctors`).
    #[arg(long, value_enum, default_value = "logged")]
    pub poses: Poses,
    /// With `--poses slam`: a RON file of the estimator's settings, a scenario's
    /// `localization` section (`LocalizationSettings`; missing fields take their defaults).
    /// `--correctors`, `--loop-closure` and `--loop-detectors` override it.
    #[arg(long, value_name = "FILE.ron")]
    pub localization: Option<PathBuf>,
    /// With `--poses slam`: the correctors applied to the odometry prior, comma-separated:
    /// `scan_matching`, `corners`, or `none` for the scan line's odometry alone (default:
    /// `scan_matching`, the best of `thinmap study localization`).
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub correctors: Option<Vec<CorrectorArg>>,
    /// With `--poses slam`: a pose graph of the keyframes under the front end, its loops
    /// closed and solved; poses.txt then holds the last solve's poses and loops.txt the loops
    /// (default: true; it needs the `scan_matching` corrector).
    #[arg(long, value_name = "BOOL", action = clap::ArgAction::Set)]
    pub loop_closure: Option<bool>,
    /// With loop closure: the loop detectors, comma-separated: `scan_to_submap` (a correlative
    /// search against older keyframes near the pose), `corners` (the keyframe's corners paired
    /// with older ones) (default: `scan_to_submap`).
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    pub loop_detectors: Option<Vec<LoopDetectorArg>>,
    /// Scores the poses the scans were inserted at against a relations file (Kümmerle et al.
    /// 2009: `t1 t2 x y z roll pitch yaw` per line, timestamps as in the log) into report.json's
    /// `localization.relations`.
    #[arg(long, value_name = "FILE")]
    pub relations: Option<PathBuf>,
    /// Degrees: the first beam's angle for FLASER lines of 180 or 360 readings over 180°, which
    /// leave it open (181 and 361 readings always span -90..+90) (default: -90, CARMEN's own
    /// reader's choice, which fits the Intel corrected poses best).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub first_beam_angle: Option<f64>,
    /// Metres: readings at or beyond this are no-returns (they clear free space up to the grid's
    /// `no_return_clear_m` and mark nothing); the log's own maximum applies where shorter.
    /// Overrides the settings file; the keep radius grows to match
    /// (default: 20, see `thinmap::replay::DEFAULT_MAX_RANGE_M`).
    #[arg(long, value_name = "M")]
    pub max_range: Option<f64>,
    /// Metres: the side of a grid cell; overrides the settings file (default: 0.1).
    #[arg(long, value_name = "M")]
    pub cell_size: Option<f64>,
    /// A RON file of mapping settings: a scenario's `mapping` section (`MappingSettings`), whose
    /// missing fields take the scenario defaults, but for the maximum range: 20 m unless the
    /// file sets `grid.max_range_m` (default: the scenario defaults with a 20 m maximum range).
    #[arg(long, value_name = "FILE.ron")]
    pub settings: Option<PathBuf>,
    /// Skip malformed lines and count them in report.json (`log.skipped_malformed`) instead of
    /// stopping at the first with its file and line number.
    #[arg(long)]
    pub lenient: bool,
    /// Writes build.gif, the animation of the incremental build, with a frame every K scans.
    #[arg(long, value_name = "K", value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub frames: Option<u64>,
    /// Skips run.mcap.
    #[arg(long)]
    pub no_mcap: bool,
    /// Writes nothing: maps the log with each way of evicting far windows (`forget`,
    /// `run_length`, the default, `states`) and keeping every window, twice each (in order,
    /// then in reverse), and prints for each its faster round's per-scan p50 and p99 (insert +
    /// thin + graph + merge) and incremental = batch with both rounds' p50, then each mode's
    /// p50 over `states`' from the same sitting.
    #[arg(long)]
    pub bench: bool,
    /// Draws map.png and map.svg at PX pixels a grid cell (default: at least one pixel a cell
    /// on maps up to 4000 cells across, at most 1600 px a side otherwise; at most 16,384 px).
    #[arg(long, value_name = "PX", value_parser = super::run::parse_px_per_cell)]
    pub px_per_cell: Option<f64>,
}

/// `--poses`, as the command line spells it.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Poses {
    Logged,
    Odometry,
    Slam,
}

/// `--correctors`, as the command line spells them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
#[value(rename_all = "snake_case")]
pub enum CorrectorArg {
    ScanMatching,
    Corners,
    None,
}

/// `--loop-detectors`, as the command line spells them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
#[value(rename_all = "snake_case")]
pub enum LoopDetectorArg {
    ScanToSubmap,
    Corners,
}

/// The estimator's settings: `--localization`'s file or the defaults, with the command line's
/// correctors and loop closure over them. A value out of range names the file's line.
fn localization_params(args: &ReplayArgs) -> anyhow::Result<LocalizationParams> {
    let file = args
        .localization
        .as_deref()
        .map(RonFile::read)
        .transpose()?;
    let mut settings: LocalizationSettings = match &file {
        Some(file) => file.parse(&implicit_some())?,
        None => LocalizationSettings::default(),
    };
    if let Some(correctors) = &args.correctors {
        settings.correctors = (correctors.iter())
            .filter_map(|c| match c {
                CorrectorArg::ScanMatching => Some(Corrector::ScanMatching),
                CorrectorArg::Corners => Some(Corrector::Corners),
                CorrectorArg::None => None,
            })
            .collect();
    }
    if let Some(on) = args.loop_closure {
        settings.loop_closure = on;
    }
    if let Some(detectors) = &args.loop_detectors {
        settings.loops.detectors = (detectors.iter())
            .map(|d| match d {
                LoopDetectorArg::ScanToSubmap => LoopDetector::ScanToSubmap,
                LoopDetectorArg::Corners => LoopDetector::Corners,
            })
            .collect();
    }
    LocalizationParams::try_from(&settings).map_err(|error| {
        let at = Located {
            path: args
                .localization
                .clone()
                .unwrap_or_else(|| "--localization".into()),
            line: file.as_ref().and_then(|f| f.line_of(&error.field)),
        };
        anyhow::Error::new(BadSetting { at, error })
    })
}

/// A setting of `--localization` or `--settings` out of range, at its line.
#[derive(Debug, thiserror::Error)]
#[error("{at}: {error}")]
struct BadSetting {
    at: Located,
    error: OutOfRange,
}

pub fn run(args: ReplayArgs) -> anyhow::Result<ExitCode> {
    let log_settings = LogSettings {
        poses: match args.poses {
            Poses::Logged => PoseSource::Logged,
            Poses::Odometry => PoseSource::Odometry,
            Poses::Slam => PoseSource::Slam,
        },
        first_beam_angle_deg: args
            .first_beam_angle
            .unwrap_or(LogSettings::default().first_beam_angle_deg),
        lenient: args.lenient,
        ..LogSettings::default()
    };
    let options = LogOptions::try_from(log_settings).context("--first-beam-angle")?;
    let mapping = match &args.settings {
        Some(path) => with_overrides(load_mapping_settings(path)?, args.max_range, args.cell_size),
        None => with_overrides(default_mapping_settings(), args.max_range, args.cell_size),
    };
    let localization = localization_params(&args)?;
    // Read first: a malformed file stops the replay before it starts.
    let relations = args.relations.as_deref().map(Relations::read).transpose()?;
    let topics = BagTopics {
        scan: args.scan_topic.clone(),
        odom: args.odom_topic.clone(),
    };
    if args.bench {
        return bench((&args.log, &topics), options, mapping, &localization);
    }
    let mapping = MappingConfig::try_from(mapping).map_err(|error| {
        // A value the file wrote is named at its line; others came from the flags or defaults.
        let written = (args.settings.as_ref()).and_then(|path| {
            let line = RonFile::read(path).ok()?.line_of(&error.field)?;
            Some(Located {
                path: path.clone(),
                line: Some(line),
            })
        });
        match written {
            Some(at) => anyhow::Error::new(BadSetting { at, error }),
            None => anyhow::Error::new(error)
                .context("mapping settings (--settings, --max-range, --cell-size)"),
        }
    })?;
    let rooms = mapping.rooms.then_some(mapping.room_settings);
    let out_path = args.out.unwrap_or_else(|| default_out(&args.log));
    let out = OutDir::prepare(&out_path)?;

    let record = RecordOptions {
        mcap: !args.no_mcap,
        frames_every_scans: args.frames.map(|k| k as usize),
        ..RecordOptions::default()
    };
    let started = Instant::now();
    let reader = LogReader::open(&args.log, options, &topics)?;
    let mut output = replay_reader(
        (&args.log, reader, started),
        options,
        mapping,
        &localization,
        Some(record),
    )?;
    if let Some(relations) = &relations {
        let score = relations.score(&output.localization.timed_poses());
        output.report.localization.relations = Some(score);
    }
    let limits = super::run::figure_limits(args.px_per_cell);
    let graph_json = match &rooms {
        Some(settings) => super::rooms::rooms_beside(
            &out,
            &output.graph_json,
            output.map.raster.as_ref(),
            settings,
        )?,
        None => output.graph_json.clone(),
    };
    super::run::write_outputs(
        &out,
        &graph_json,
        output.recorded.as_ref().map(|r| (r, &limits)),
        output.map.raster.as_ref(),
        &output.map.scan_ms,
        &output.localization,
        &output.report,
    )?;

    say_summary(&args.log, &output.report);
    say!("wrote {}", out.path().display());
    Ok(ExitCode::SUCCESS)
}

/// The replay's timing, graph, the law incremental = batch, skipped lines and relations'
/// score, a line each.
fn say_summary(log: &Path, r: &ReplayReport) {
    let (t, g) = (&r.timing, &r.graph);
    let factor = t
        .real_time_factor
        .map_or("unknown (no log duration)".to_owned(), |f| {
            format!("{f:.0}×")
        });
    say!(
        "{}: {} scans in {:.2} s; per scan p50 {:.3} ms, p99 {:.3} ms; real-time factor {factor}",
        log.display(),
        t.scans,
        t.wall_time_s,
        t.per_scan_ms_p50,
        t.per_scan_ms_p99,
    );
    say!(
        "graph: {} nodes ({} junctions, {} end points), {} edges, {} cycles",
        g.nodes,
        g.junctions,
        g.end_points,
        g.edges,
        g.cycles
    );
    let law = &r.incremental_vs_batch;
    // Why a failed law may fail: the eviction mode by design, or growth stopped at a cap.
    let why = match (law.holds(), law.why_not_exact) {
        (false, Some(why)) => format!("; {why}"),
        _ => String::new(),
    };
    let capped = match r.growth.scans_capped {
        0 => String::new(),
        1 => "; 1 scan stopped growing its zone or margin at a cap".to_owned(),
        n => format!("; {n} scans stopped growing their zone or margin at a cap"),
    };
    say!(
        "incremental = batch: {} (cycle rank equal: {}, Hausdorff {:.2} m){why}{capped}",
        if law.holds() { "holds" } else { "FAILS" },
        law.cycle_rank_equal,
        law.hausdorff_m,
    );
    match &r.log.read {
        LogRead::Carmen(read) if read.malformed_lines > 0 => say!(
            "skipped {} malformed lines (the first on line {})",
            read.malformed_lines,
            read.first_malformed_line.unwrap_or(0)
        ),
        LogRead::Bag(read) => say!(
            "bag: scans from {}, poses from {}, laser frame {:?}; {} scans without a pose skipped, {} readings discarded",
            read.scan_topic,
            read.poses_from,
            read.laser_frame,
            read.scans_without_pose,
            read.readings_discarded
        ),
        LogRead::Carmen(_) => {}
    }
    if let Some(score) = &r.localization.relations {
        say!(
            "relations: {} used, {} missing; translation {} m, rotation {}°",
            score.used,
            score.missing,
            score
                .translation_m_mean
                .map_or("-".into(), |m| format!("{m:.3}")),
            score
                .rotation_deg_mean
                .map_or("-".into(), |d| format!("{d:.2}"))
        );
    }
}

/// `--bench`: the log mapped with each eviction mode and without eviction, one line each. The
/// modes run twice, in order and then in reverse, and each line gives its mode's faster round:
/// the first mapping of a sitting runs cold (clock ramping up, pages faulted in) and the
/// machine drifts, and neither should fall on one mode alone.
fn bench(
    (log, topics): (&Path, &BagTopics),
    options: LogOptions,
    mapping: MappingSettings,
    localization: &LocalizationParams,
) -> anyhow::Result<ExitCode> {
    let modes = [
        ("forget", Some(EvictedCells::Forget)),
        ("run_length", Some(EvictedCells::RunLength)),
        ("states", Some(EvictedCells::States)),
        ("keep_all", None),
    ];
    let map_with = |evicted: Option<EvictedCells>| -> anyhow::Result<_> {
        let mut settings = mapping.clone();
        match evicted {
            Some(evicted) => settings.grid.evicted_cells = evicted,
            None => settings.grid.evict_far_windows = false,
        }
        let config = MappingConfig::try_from(settings)
            .context("mapping settings (--settings, --max-range, --cell-size)")?;
        let reader = LogReader::open(log, options, topics)?;
        let replayed = replay_reader(
            (log, reader, Instant::now()),
            options,
            config,
            localization,
            None,
        );
        Ok(replayed?.report)
    };
    let mut rounds: Vec<Vec<_>> = vec![Vec::new(); modes.len()];
    let order = (0..modes.len()).chain((0..modes.len()).rev());
    for i in order {
        rounds[i].push(map_with(modes[i].1)?);
    }
    let mut p50_ms = Vec::new();
    for ((name, _), reports) in modes.iter().zip(&rounds) {
        let report = (reports.iter())
            .min_by(|a, b| {
                a.timing
                    .per_scan_ms_p50
                    .total_cmp(&b.timing.per_scan_ms_p50)
            })
            .expect("two rounds");
        let (t, v) = (&report.timing, &report.incremental_vs_batch);
        let stage = &t.stages;
        let round_p50s: Vec<_> = (reports.iter())
            .map(|r| format!("{:.3}", r.timing.per_scan_ms_p50))
            .collect();
        say!(
            "replay_bench evicted_cells={name} scans={} per_scan_ms_p50={:.3} per_scan_ms_p99={:.3} insert_ms={:.3} thin_ms={:.3} graph_ms={:.3} merge_ms={:.3} cycle_rank_equal={} hausdorff_to_batch_m={:.2} zone_grown={} margin_grown={} extra_thinnings={} rounds_p50={}",
            t.scans,
            t.per_scan_ms_p50,
            t.per_scan_ms_p99,
            stage.insert_ms,
            stage.thin_ms,
            stage.graph_ms,
            stage.merge_ms,
            v.cycle_rank_equal,
            v.hausdorff_m,
            report.growth.scans_zone_grown,
            report.growth.scans_margin_grown,
            report.growth.extra_thinnings,
            round_p50s.join("/")
        );
        p50_ms.push((name, t.per_scan_ms_p50));
    }
    let states_ms = (p50_ms.iter())
        .find(|(name, _)| **name == "states")
        .map_or(f64::NAN, |(_, ms)| *ms);
    for (name, ms) in &p50_ms {
        say!(
            "replay_bench p50_over_states evicted_cells={name} ratio={:.2}",
            ms / states_ms
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// `out/<log name without .gz, .log, .clf, .mcap, .db3>` (a bag's metadata.yaml: its folder's).
fn default_out(log: &Path) -> PathBuf {
    let named = match log.parent() {
        Some(folder) if log.file_name().is_some_and(|n| n == "metadata.yaml") => folder,
        _ => log,
    };
    let name = named
        .file_name()
        .map_or_else(|| "replay".into(), |s| s.to_string_lossy().into_owned());
    let mut stem = name.as_str();
    for ext in [".gz", ".log", ".clf", ".mcap", ".db3"] {
        stem = stem.strip_suffix(ext).unwrap_or(stem);
    }
    PathBuf::from("out").join(if stem.is_empty() { "replay" } else { stem })
}
