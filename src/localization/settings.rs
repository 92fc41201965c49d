//! The pose estimator's settings as a scenario file writes them (`localization`), metres and
//! degrees, and their validated form.

use serde::{Deserialize, Serialize};

use crate::out_of_range::{in_range, OutOfRange};

/// A correction applied to the odometry prior, each switchable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Corrector {
    /// Scan-to-map matching against the recent keyframes.
    ScanMatching,
    /// The paper's corners as landmarks: an EKF update from the corners associated with the
    /// hybrid map's confirmed landmarks.
    Corners,
}

impl Corrector {
    pub fn name(self) -> &'static str {
        match self {
            Corrector::ScanMatching => "scan_matching",
            Corrector::Corners => "corners",
        }
    }
}

/// A way of finding that a place is seen again, each switchable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LoopDetector {
    /// The keyframe matched against a submap of older keyframes near it, by a correlative
    /// search as wide as the pose's uncertainty.
    ScanToSubmap,
    /// The keyframe's corners matched with the older landmarks of their kind near it: the
    /// paper's landmarks as place signatures.
    Corners,
}

impl LoopDetector {
    pub fn name(self) -> &'static str {
        match self {
            LoopDetector::ScanToSubmap => "scan_to_submap",
            LoopDetector::Corners => "corners",
        }
    }
}

/// How `pose_source: slam` estimates each scan's pose.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LocalizationSettings {
    /// The corrections applied after the odometry prior, scan matching first where both are
    /// on; none is odometry alone (default: `[scan_matching]`: the corners added to it do not
    /// help on every case of `thinmap study localization`, see docs/findings.md).
    pub correctors: Vec<Corrector>,
    pub scan_matching: MatcherSettings,
    pub corners: CornerSettings,
    pub motion: MotionSettings,
    /// A pose graph of the keyframes under the front end, closed where a place is seen again
    /// and solved, the poses then moved to its solution (default: true; it needs
    /// `scan_matching`, whose keyframes are its nodes).
    pub loop_closure: bool,
    pub loops: LoopSettings,
}

impl Default for LocalizationSettings {
    fn default() -> Self {
        Self {
            correctors: vec![Corrector::ScanMatching],
            scan_matching: MatcherSettings::default(),
            corners: CornerSettings::default(),
            motion: MotionSettings::default(),
            loop_closure: true,
            loops: LoopSettings::default(),
        }
    }
}

/// Loop detection and its verification.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LoopSettings {
    /// The detectors on (default: `[scan_to_submap]`).
    pub detectors: Vec<LoopDetector>,
    /// A loop is looked for at every this many keyframes; in [1, 1000] (default: 2).
    pub every_keyframes: usize,
    /// Only keyframes at least this far back along the path are a loop's other end, metres: the
    /// nearer ones are the front end's own; in [0, 1e6] (default: 10).
    pub min_path_m: f64,
    /// A submap holds the keyframes this many either side of the candidate; in [0, 1000]
    /// (default: 10).
    pub submap_half_keyframes: usize,
    /// How fast the pose's uncertainty grows along the path since the last closed loop: σ of
    /// position per metre and of heading in degrees per metre (defaults: 0.02, 0.2).
    pub drift_per_m: f64,
    pub drift_deg_per_m: f64,
    /// The search reaches 3 σ from the pose, within these bounds, metres and degrees
    /// (defaults: 0.5 to 3 m, 3 to 15°).
    pub min_radius_m: f64,
    pub max_radius_m: f64,
    pub min_search_deg: f64,
    pub max_search_deg: f64,
    /// A match is a candidate with a mean fine-field value at least this; in [0, 1]
    /// (default: 0.5).
    pub min_score: f64,
    /// …that holds the position in every direction: the matcher's constraint ratio (the
    /// smaller over the larger eigenvalue of its information in x and y) at least this; a
    /// corridor's scan slides along it; in [0, 1] (default: 0.15).
    pub min_constraint_ratio: f64,
    /// …that no pose 0.3 m or more away matches nearly as well: the search's runner-up over
    /// its best at most this; in [0, 1] (default: 0.8).
    pub max_ambiguity: f64,
    /// …and a correction within this squared Mahalanobis distance of the pose's uncertainty (3
    /// degrees of freedom; 11.34 is χ² at 99 %) (default: 11.34).
    pub gate_chi2: f64,
    /// A candidate is accepted once another from one of the next `agree_within` attempts
    /// implies the same correction, within these, metres and degrees (defaults: 3, 0.2, 2).
    pub agree_within: usize,
    pub agree_m: f64,
    pub agree_deg: f64,
    /// A loop constraint's standard deviations, metres and degrees: a loop's match is off by
    /// several centimetres, and by more where the submap's keyframes disagree (defaults: 0.1,
    /// 2).
    pub sigma_xy_m: f64,
    pub sigma_deg: f64,
    /// The front end's step between consecutive keyframes: its standard deviations, metres
    /// and degrees (defaults: 0.03, 1).
    pub step_sigma_xy_m: f64,
    pub step_sigma_deg: f64,
    /// Gauss-Newton iterations per solve; in [1, 1000] (default: 20).
    pub iterations: usize,
    /// The map follows the poses a solve moves: the windows of a scan are rebuilt once one of
    /// its cells lies farther than this from where its pose now puts it; metres, in [0, 10]
    /// (default: 0.1, a cell of the default grid: a cell moved less is where thinning sees it).
    /// After the last scan the map is rebuilt exactly.
    pub rebuild_tolerance_m: f64,
}

impl Default for LoopSettings {
    fn default() -> Self {
        Self {
            detectors: vec![LoopDetector::ScanToSubmap],
            every_keyframes: 2,
            min_path_m: 10.0,
            submap_half_keyframes: 10,
            drift_per_m: 0.02,
            drift_deg_per_m: 0.2,
            min_radius_m: 0.5,
            max_radius_m: 3.0,
            min_search_deg: 3.0,
            max_search_deg: 15.0,
            min_score: 0.5,
            min_constraint_ratio: 0.15,
            max_ambiguity: 0.8,
            gate_chi2: 11.34,
            agree_within: 3,
            agree_m: 0.2,
            agree_deg: 2.0,
            sigma_xy_m: 0.1,
            sigma_deg: 2.0,
            step_sigma_xy_m: 0.03,
            step_sigma_deg: 1.0,
            iterations: 20,
            rebuild_tolerance_m: 0.1,
        }
    }
}

/// The scan matcher.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MatcherSettings {
    /// Keyframes in the local map; in [1, 1000] (default: 30).
    pub keyframes: usize,
    /// Older keyframes taken within this distance of a new keyframe join the local map, the
    /// nearest first, at most `revisit_keyframes` of them: a place seen again is matched
    /// against what was mapped there; metres, in [0, 100] (defaults: 3, 30).
    pub revisit_radius_m: f64,
    pub revisit_keyframes: usize,
    /// The fields are built afresh every this many keyframes, the new ones drawn into them in
    /// between; in [1, 1000] (default: 4).
    pub rebuild_every: usize,
    /// A scan becomes a keyframe once this far from the last, metres; in [0, 10] (default: 0.3).
    pub keyframe_distance_m: f64,
    /// …or turned this far, degrees; in [0, 180] (default: 10).
    pub keyframe_angle_deg: f64,
    /// Returns matched are thinned to one per square of this side, metres; in [0.001, 1]
    /// (default: 0.05).
    pub point_spacing_m: f64,
    /// The coarse field (correlative search): cell and spread, metres (defaults: 0.1, 0.15).
    pub coarse_cell_m: f64,
    pub coarse_sigma_m: f64,
    /// The fine field (Gauss-Newton): cell and spread, metres (defaults: 0.025, 0.05).
    pub fine_cell_m: f64,
    pub fine_sigma_m: f64,
    /// The correlative search reaches this far from the prior in x and y, metres; in [0, 5]
    /// (default: 0.3).
    pub search_m: f64,
    /// …and this far in θ, degrees, in steps of `search_step_deg`; in [0, 180] (defaults: 6,
    /// 1).
    pub search_deg: f64,
    pub search_step_deg: f64,
    /// How much a candidate at the search's edge loses from its mean field value, so that an
    /// ambiguous match stays near the prior; in [0, 1] (default: 0.05).
    pub search_penalty: f64,
    /// Gauss-Newton iterations per field; in [1, 100] (default: 10).
    pub iterations: usize,
    /// Gauss-Newton's pull back to the prior, per m² and per rad² of the mean squared
    /// residual; in [0, 1e6] (defaults: 1, 1).
    pub anchor_weight_xy: f64,
    pub anchor_weight_theta: f64,
    /// A match replaces the prior only with a mean fine-field value at least this; in [0, 1]
    /// (default: 0.3).
    pub min_score: f64,
    /// …and at least this many thinned returns (default: 20).
    pub min_points: usize,
    /// Match only the returns the local map's keyframes saw too (and, closing a loop, those
    /// the submap's saw): a return lying more than this beyond every keyframe beam that
    /// returned from its way is left out, since the fields, which know only where returns
    /// were, score it as one in free space, and a pose that moves it onto a mapped wall wins
    /// (what a robot driving on sees first pulls it back). Metres, in [0, 10], `None` to match
    /// every return (default: 0.1, a coarse cell; at 0 the returns kept flicker with the range
    /// noise, and Freiburg 079 raw loses its pose: docs/findings.md, "The strip a moving robot
    /// sees first").
    pub overlap_tolerance_m: Option<f64>,
    /// The pose's standard deviation after an accepted match, metres and degrees (defaults:
    /// 0.03, 1).
    pub sigma_xy_m: f64,
    pub sigma_deg: f64,
}

impl Default for MatcherSettings {
    fn default() -> Self {
        Self {
            keyframes: 30,
            revisit_radius_m: 3.0,
            revisit_keyframes: 30,
            rebuild_every: 4,
            keyframe_distance_m: 0.3,
            keyframe_angle_deg: 10.0,
            point_spacing_m: 0.05,
            coarse_cell_m: 0.1,
            coarse_sigma_m: 0.15,
            fine_cell_m: 0.025,
            fine_sigma_m: 0.05,
            search_m: 0.3,
            search_deg: 6.0,
            search_step_deg: 1.0,
            search_penalty: 0.05,
            iterations: 10,
            anchor_weight_xy: 1.0,
            anchor_weight_theta: 1.0,
            min_score: 0.3,
            min_points: 20,
            overlap_tolerance_m: Some(0.1),
            sigma_xy_m: 0.03,
            sigma_deg: 1.0,
        }
    }
}

/// The corner corrector: an EKF update of the pose from the scan's corners, each associated
/// with the nearest confirmed landmark of its kind by Mahalanobis distance.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CornerSettings {
    /// A corner's position noise in the robot frame beside its own spread, metres; positive
    /// (default: 0.05).
    pub position_sigma_m: f64,
    /// Its orientation noise, degrees; positive (default: 5).
    pub angle_sigma_deg: f64,
    /// The association gate: squared Mahalanobis distance of the innovation (3 degrees of
    /// freedom; 11.34 is χ² at 99 %); positive (default: 11.34).
    pub gate_chi2: f64,
    /// …and no farther than this in the world, metres, however uncertain the pose; positive
    /// (default: 1).
    pub max_distance_m: f64,
}

impl Default for CornerSettings {
    fn default() -> Self {
        Self {
            position_sigma_m: 0.05,
            angle_sigma_deg: 5.0,
            gate_chi2: 11.34,
            max_distance_m: 1.0,
        }
    }
}

/// How fast the odometry prior's uncertainty grows.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotionSettings {
    /// Translation σ per metre driven; in [0, 10] (default: 0.1).
    pub translation_per_m: f64,
    /// Rotation σ per radian turned; in [0, 10] (default: 0.1).
    pub rotation_per_rad: f64,
    /// Rotation σ per metre driven, degrees; in [0, 180] (default: 2).
    pub rotation_deg_per_m: f64,
}

impl Default for MotionSettings {
    fn default() -> Self {
        Self {
            translation_per_m: 0.1,
            rotation_per_rad: 0.1,
            rotation_deg_per_m: 2.0,
        }
    }
}

/// Validated [`MatcherSettings`], angles in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MatcherParams {
    pub keyframes: usize,
    pub revisit_radius_m: f64,
    pub revisit_keyframes: usize,
    pub rebuild_every: usize,
    pub keyframe_distance_m: f64,
    pub keyframe_angle_rad: f64,
    pub point_spacing_m: f64,
    pub coarse_cell_m: f64,
    pub coarse_sigma_m: f64,
    pub fine_cell_m: f64,
    pub fine_sigma_m: f64,
    pub search_m: f64,
    pub search_rad: f64,
    pub search_step_rad: f64,
    pub search_penalty: f64,
    pub iterations: usize,
    pub anchor_weight_xy: f64,
    pub anchor_weight_theta: f64,
    pub min_score: f64,
    pub min_points: usize,
    pub overlap_tolerance_m: Option<f64>,
    pub sigma_xy_m: f64,
    pub sigma_rad: f64,
}

/// Validated [`CornerSettings`], angles in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CornerParams {
    pub position_sigma_m: f64,
    pub angle_sigma_rad: f64,
    pub gate_chi2: f64,
    pub max_distance_m: f64,
}

/// Validated [`MotionSettings`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionParams {
    pub translation_per_m: f64,
    pub rotation_per_rad: f64,
    pub rotation_rad_per_m: f64,
}

/// Validated [`LoopSettings`], angles in radians.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopParams {
    pub detectors: Vec<LoopDetector>,
    pub every_keyframes: usize,
    pub min_path_m: f64,
    pub submap_half_keyframes: usize,
    pub drift_per_m: f64,
    pub drift_rad_per_m: f64,
    pub min_radius_m: f64,
    pub max_radius_m: f64,
    pub min_search_rad: f64,
    pub max_search_rad: f64,
    pub min_score: f64,
    pub min_constraint_ratio: f64,
    pub max_ambiguity: f64,
    pub gate_chi2: f64,
    pub agree_within: usize,
    pub agree_m: f64,
    pub agree_rad: f64,
    pub sigma_xy_m: f64,
    pub sigma_rad: f64,
    pub step_sigma_xy_m: f64,
    pub step_sigma_rad: f64,
    pub iterations: usize,
    pub rebuild_tolerance_m: f64,
}

impl TryFrom<&LoopSettings> for LoopParams {
    type Error = OutOfRange;

    fn try_from(s: &LoopSettings) -> Result<Self, OutOfRange> {
        let deg = |field, v| in_range(field, v, 0.0, 180.0).map(f64::to_radians);
        let params = Self {
            detectors: s.detectors.clone(),
            every_keyframes: count("every_keyframes", s.every_keyframes, 1, 1000)?,
            min_path_m: in_range("min_path_m", s.min_path_m, 0.0, 1e6)?,
            submap_half_keyframes: count(
                "submap_half_keyframes",
                s.submap_half_keyframes,
                0,
                1000,
            )?,
            drift_per_m: in_range("drift_per_m", s.drift_per_m, 0.0, 10.0)?,
            drift_rad_per_m: deg("drift_deg_per_m", s.drift_deg_per_m)?,
            min_radius_m: in_range("min_radius_m", s.min_radius_m, 0.0, 100.0)?,
            max_radius_m: in_range("max_radius_m", s.max_radius_m, s.min_radius_m, 100.0)?,
            min_search_rad: deg("min_search_deg", s.min_search_deg)?,
            max_search_rad: deg("max_search_deg", s.max_search_deg)?,
            min_score: in_range("min_score", s.min_score, 0.0, 1.0)?,
            min_constraint_ratio: in_range(
                "min_constraint_ratio",
                s.min_constraint_ratio,
                0.0,
                1.0,
            )?,
            max_ambiguity: in_range("max_ambiguity", s.max_ambiguity, 0.0, 1.0)?,
            gate_chi2: in_range("gate_chi2", s.gate_chi2, 1e-6, 1e6)?,
            agree_within: count("agree_within", s.agree_within, 0, 1000)?,
            agree_m: in_range("agree_m", s.agree_m, 0.0, 100.0)?,
            agree_rad: deg("agree_deg", s.agree_deg)?,
            sigma_xy_m: in_range("sigma_xy_m", s.sigma_xy_m, 1e-6, 10.0)?,
            sigma_rad: in_range("sigma_deg", s.sigma_deg, 1e-6, 180.0)?.to_radians(),
            step_sigma_xy_m: in_range("step_sigma_xy_m", s.step_sigma_xy_m, 1e-6, 10.0)?,
            step_sigma_rad: in_range("step_sigma_deg", s.step_sigma_deg, 1e-6, 180.0)?.to_radians(),
            iterations: count("iterations", s.iterations, 1, 1000)?,
            rebuild_tolerance_m: in_range("rebuild_tolerance_m", s.rebuild_tolerance_m, 0.0, 10.0)?,
        };
        in_range("max_search_deg", s.max_search_deg, s.min_search_deg, 180.0)?;
        Ok(params)
    }
}

/// Validated [`LocalizationSettings`].
#[derive(Clone, Debug, PartialEq)]
pub struct LocalizationParams {
    pub scan_matching: Option<MatcherParams>,
    pub corners: Option<CornerParams>,
    pub motion: MotionParams,
    /// Loop closure, where it is on and scan matching gives it keyframes.
    pub loops: Option<LoopParams>,
}

impl Default for LocalizationParams {
    fn default() -> Self {
        Self::try_from(&LocalizationSettings::default()).expect("the defaults are in range")
    }
}

fn count(field: &str, value: usize, min: usize, max: usize) -> Result<usize, OutOfRange> {
    in_range(field, value as f64, min as f64, max as f64).map(|_| value)
}

impl TryFrom<&MatcherSettings> for MatcherParams {
    type Error = OutOfRange;

    fn try_from(s: &MatcherSettings) -> Result<Self, OutOfRange> {
        let cell = |field, v| in_range(field, v, 1e-3, 1.0);
        let params = Self {
            keyframes: count("keyframes", s.keyframes, 1, 1000)?,
            revisit_radius_m: in_range("revisit_radius_m", s.revisit_radius_m, 0.0, 100.0)?,
            revisit_keyframes: count("revisit_keyframes", s.revisit_keyframes, 0, 1000)?,
            rebuild_every: count("rebuild_every", s.rebuild_every, 1, 1000)?,
            keyframe_distance_m: in_range("keyframe_distance_m", s.keyframe_distance_m, 0.0, 10.0)?,
            keyframe_angle_rad: in_range("keyframe_angle_deg", s.keyframe_angle_deg, 0.0, 180.0)?
                .to_radians(),
            point_spacing_m: in_range("point_spacing_m", s.point_spacing_m, 1e-3, 1.0)?,
            coarse_cell_m: cell("coarse_cell_m", s.coarse_cell_m)?,
            coarse_sigma_m: cell("coarse_sigma_m", s.coarse_sigma_m)?,
            fine_cell_m: cell("fine_cell_m", s.fine_cell_m)?,
            fine_sigma_m: cell("fine_sigma_m", s.fine_sigma_m)?,
            search_m: in_range("search_m", s.search_m, 0.0, 5.0)?,
            search_rad: in_range("search_deg", s.search_deg, 0.0, 180.0)?.to_radians(),
            search_step_rad: in_range("search_step_deg", s.search_step_deg, 0.01, 45.0)?
                .to_radians(),
            search_penalty: in_range("search_penalty", s.search_penalty, 0.0, 1.0)?,
            iterations: count("iterations", s.iterations, 1, 100)?,
            anchor_weight_xy: in_range("anchor_weight_xy", s.anchor_weight_xy, 0.0, 1e6)?,
            anchor_weight_theta: in_range("anchor_weight_theta", s.anchor_weight_theta, 0.0, 1e6)?,
            min_score: in_range("min_score", s.min_score, 0.0, 1.0)?,
            min_points: count("min_points", s.min_points, 1, 100_000)?,
            overlap_tolerance_m: (s.overlap_tolerance_m)
                .map(|m| in_range("overlap_tolerance_m", m, 0.0, 10.0))
                .transpose()?,
            sigma_xy_m: in_range("sigma_xy_m", s.sigma_xy_m, 1e-6, 10.0)?,
            sigma_rad: in_range("sigma_deg", s.sigma_deg, 1e-6, 180.0)?.to_radians(),
        };
        Ok(params)
    }
}

impl TryFrom<&CornerSettings> for CornerParams {
    type Error = OutOfRange;

    fn try_from(s: &CornerSettings) -> Result<Self, OutOfRange> {
        Ok(Self {
            position_sigma_m: in_range("position_sigma_m", s.position_sigma_m, 1e-6, 10.0)?,
            angle_sigma_rad: in_range("angle_sigma_deg", s.angle_sigma_deg, 1e-6, 180.0)?
                .to_radians(),
            gate_chi2: in_range("gate_chi2", s.gate_chi2, 1e-6, 1e6)?,
            max_distance_m: in_range("max_distance_m", s.max_distance_m, 1e-6, 100.0)?,
        })
    }
}

impl TryFrom<&MotionSettings> for MotionParams {
    type Error = OutOfRange;

    fn try_from(s: &MotionSettings) -> Result<Self, OutOfRange> {
        Ok(Self {
            translation_per_m: in_range("translation_per_m", s.translation_per_m, 0.0, 10.0)?,
            rotation_per_rad: in_range("rotation_per_rad", s.rotation_per_rad, 0.0, 10.0)?,
            rotation_rad_per_m: in_range("rotation_deg_per_m", s.rotation_deg_per_m, 0.0, 180.0)?
                .to_radians(),
        })
    }
}

impl TryFrom<&LocalizationSettings> for LocalizationParams {
    type Error = OutOfRange;

    fn try_from(s: &LocalizationSettings) -> Result<Self, OutOfRange> {
        let on = |c| s.correctors.contains(&c);
        let scan_matching =
            MatcherParams::try_from(&s.scan_matching).map_err(|e| e.within("scan_matching"))?;
        let corners = CornerParams::try_from(&s.corners).map_err(|e| e.within("corners"))?;
        let loops = LoopParams::try_from(&s.loops).map_err(|e| e.within("loops"))?;
        let matching = on(Corrector::ScanMatching);
        Ok(Self {
            scan_matching: matching.then_some(scan_matching),
            corners: on(Corrector::Corners).then_some(corners),
            motion: MotionParams::try_from(&s.motion).map_err(|e| e.within("motion"))?,
            loops: (matching && s.loop_closure).then_some(loops),
        })
    }
}

impl LocalizationParams {
    /// The correctors on, in the order they run: what report.json names.
    pub fn correctors(&self) -> Vec<Corrector> {
        let mut on = Vec::new();
        if self.scan_matching.is_some() {
            on.push(Corrector::ScanMatching);
        }
        if self.corners.is_some() {
            on.push(Corrector::Corners);
        }
        on
    }
}
