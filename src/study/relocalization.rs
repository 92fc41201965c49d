//! Relocalization from corners (part of `thinmap study localization`): a map built from a
//! corrected log's scans but every `k`-th, and each scan held out relocalized in it with no pose,
//! from its corners against the map's landmarks and, as the baseline, by a brute-force search
//! of the whole map; a success lands within 0.3 m and 5° of the log's pose.

use std::path::PathBuf;
use std::time::Instant;

use crate::features::{Extractor, FeatureParams, FeatureRun, LandmarkParams, ScanPoints};
use crate::frame::SensorFrame;
use crate::geom::{wrap_angle, Pose2};
use crate::io::carmen_read::{read_log, CarmenError, LogOptions, PoseSource};
use crate::localization::{
    relocalize_by_corners, relocalize_by_search, thinned_points, LocalMap, MatcherParams,
    MatcherSettings, Relocalization,
};
use crate::replay::DEFAULT_MAX_RANGE_M;

/// A success lands this close to the log's pose.
pub const RELOCALIZED_M: f64 = 0.3;
pub const RELOCALIZED_DEG: f64 = 5.0;

/// What to relocalize.
#[derive(Clone, Debug, PartialEq)]
pub struct RelocalizationStudy {
    /// A log with corrected poses: the map and the truth.
    pub log: PathBuf,
    /// Every this-many-th scan is held out of the map and relocalized (at least 2).
    pub hold_out_every: u64,
    /// The baseline's grid: metres and degrees apart.
    pub search_step_m: f64,
    pub search_step_deg: f64,
}

/// One method over the held-out scans.
#[derive(Clone, Debug, PartialEq)]
pub struct RelocalizationResult {
    pub method: &'static str,
    pub scans: usize,
    /// Scans the method gave a pose for (corners: those holding a corner of a mapped kind).
    pub answered: usize,
    /// …within 0.3 m and 5° of the log's pose.
    pub succeeded: usize,
    /// Wall-clock time per scan, ms: mean and median.
    pub ms_mean: f64,
    pub ms_p50: f64,
}

impl RelocalizationResult {
    pub fn success_rate(&self) -> f64 {
        self.succeeded as f64 / self.scans.max(1) as f64
    }
}

/// The scan's returns in the robot frame, out to the replay's range, thinned as the matcher
/// thins them.
fn robot_points(frame: &SensorFrame, params: &MatcherParams) -> Vec<[f64; 2]> {
    let laser = frame.scan.robot_from_laser;
    let points: Vec<_> = (ScanPoints::from_scan(&frame.scan).points_m.iter())
        .filter(|p| p[0].hypot(p[1]) <= DEFAULT_MAX_RANGE_M)
        .map(|&p| laser.transform_point(p))
        .collect();
    thinned_points(&points, params.point_spacing_m)
}

fn near(found: Option<Relocalization>, truth: &Pose2) -> bool {
    found.is_some_and(|f| {
        (f.pose.x - truth.x).hypot(f.pose.y - truth.y) <= RELOCALIZED_M
            && wrap_angle(f.pose.theta - truth.theta).to_degrees().abs() <= RELOCALIZED_DEG
    })
}

/// Runs both methods on every held-out scan: the corners' result first, then the baseline's.
pub fn run_relocalization_study(
    study: &RelocalizationStudy,
) -> Result<[RelocalizationResult; 2], CarmenError> {
    let log = read_log(&study.log, LogOptions::default())?;
    let params = MatcherParams::try_from(&MatcherSettings::default()).expect("default settings");
    let features = FeatureParams::default();
    let every = study.hold_out_every.max(2) as usize;
    let mut landmarks = FeatureRun::new(&features, &LandmarkParams::default());
    let mut scans = Vec::new();
    let mut held_out = Vec::new();
    for (i, frame) in log.frames.iter().enumerate() {
        let pose = PoseSource::Logged.world_from_robot(frame);
        if i % every == 0 {
            held_out.push((frame, pose));
        } else {
            landmarks.observe(frame, &pose, None);
            scans.push((pose, robot_points(frame, &params)));
        }
    }
    let map = LocalMap::of_scans(&scans, &params);
    let confirmed = landmarks.confirmed_landmarks();
    let mut results = [("corners", Vec::new(), 0, 0), ("search", Vec::new(), 0, 0)];
    for (frame, truth) in held_out {
        let points = robot_points(frame, &params);
        let laser = frame.scan.robot_from_laser;
        for (k, (_, times, answered, succeeded)) in results.iter_mut().enumerate() {
            let started = Instant::now();
            let found = if k == 0 {
                let corners: Vec<_> = (Extractor::Paper.extract(&frame.scan, &features).corners)
                    .iter()
                    .map(|c| c.transformed(&laser))
                    .collect();
                relocalize_by_corners(&map, &confirmed, &corners, &points, &params)
            } else {
                let step_rad = study.search_step_deg.to_radians();
                relocalize_by_search(&map, &points, study.search_step_m, step_rad, &params)
            };
            times.push(started.elapsed().as_secs_f64() * 1e3);
            *answered += usize::from(found.is_some());
            *succeeded += usize::from(near(found, &truth));
        }
    }
    Ok(results.map(|(method, mut times, answered, succeeded)| {
        let scans = times.len();
        times.sort_by(f64::total_cmp);
        RelocalizationResult {
            method,
            scans,
            answered,
            succeeded,
            ms_mean: times.iter().sum::<f64>() / scans.max(1) as f64,
            ms_p50: times.get(scans / 2).copied().unwrap_or(0.0),
        }
    }))
}
