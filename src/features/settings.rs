use serde::{Deserialize, Serialize};

/// Feature-extraction settings as written in a scenario file: angles in degrees, lengths in metres.
///
/// The Greek letters are the paper's (Section III, equations 1-8). [`FeatureParams`] is the
/// validated form, with angles in radians.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FeatureSettings {
    /// n of eq. (2): the slope of a point is compared with the mean of the previous n − 1 slopes
    /// of its segment; at least 2, at most 64 (default: 5).
    pub slope_window: usize,
    /// ε_s of eq. (3), degrees: a point starts a new segment when its slope differs from the running
    /// mean by more than this; in (0, 180) (default: 45).
    pub slope_tolerance_deg: f64,
    /// ε_d of eq. (4), metres: consecutive points farther apart than this are in different
    /// segments, for both extractors; positive (default: 0.25).
    pub point_gap_m: f64,
    /// ε_cd of eq. (5), metres: the facing endpoints of two lines forming a corner are closer than
    /// this; positive (default: 0.2).
    pub corner_gap_m: f64,
    /// ε_cs of eq. (6), degrees: the two lines of a corner are 90° apart within this; in (0, 45)
    /// (default: 10).
    pub corner_angle_tolerance_deg: f64,
    /// The fewest points a line is fitted to; at least 2 (default: 6).
    pub min_line_points: usize,
    /// The shortest line kept (distance between its endpoints), metres; at least 0 (default: 0.3).
    pub min_line_length_m: f64,
    /// Split-and-merge: a run of points is split at its farthest point from the chord when that
    /// distance exceeds this, metres; positive (default: 0.05).
    pub split_distance_m: f64,
    /// Split-and-merge: neighbouring lines are merged when one line fits all their points within
    /// this, metres; positive (default: 0.05).
    pub merge_distance_m: f64,
    /// Where a corner's point is put (default: `midpoint`, the paper's eq. 7).
    pub corner_point: CornerPoint,
}

/// Where a corner's point lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CornerPoint {
    /// The midpoint of the two facing endpoints: the paper's eq. (7). It lies inside the corner,
    /// since neither endpoint reaches the vertex: as far from it as half their gap.
    Midpoint,
    /// The intersection of the two fitted (infinite) lines: the vertex itself on clean data.
    Intersection,
}

impl Default for FeatureSettings {
    fn default() -> Self {
        Self {
            slope_window: 5,
            slope_tolerance_deg: 45.0,
            point_gap_m: 0.25,
            corner_gap_m: 0.2,
            corner_angle_tolerance_deg: 10.0,
            min_line_points: 6,
            min_line_length_m: 0.3,
            split_distance_m: 0.05,
            merge_distance_m: 0.05,
            corner_point: CornerPoint::Midpoint,
        }
    }
}

/// Validated feature settings, angles in radians. Built from [`FeatureSettings`] by `TryFrom`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FeatureParams {
    pub slope_window: usize,
    pub slope_tolerance_rad: f64,
    pub point_gap_m: f64,
    pub corner_gap_m: f64,
    pub corner_angle_tolerance_rad: f64,
    pub min_line_points: usize,
    pub min_line_length_m: f64,
    pub split_distance_m: f64,
    pub merge_distance_m: f64,
    pub corner_point: CornerPoint,
}

impl Default for FeatureParams {
    fn default() -> Self {
        // The defaults are inside every bound, so this cannot fail; spelled out to avoid an unwrap.
        let s = FeatureSettings::default();
        Self {
            slope_window: s.slope_window,
            slope_tolerance_rad: s.slope_tolerance_deg.to_radians(),
            point_gap_m: s.point_gap_m,
            corner_gap_m: s.corner_gap_m,
            corner_angle_tolerance_rad: s.corner_angle_tolerance_deg.to_radians(),
            min_line_points: s.min_line_points,
            min_line_length_m: s.min_line_length_m,
            split_distance_m: s.split_distance_m,
            merge_distance_m: s.merge_distance_m,
            corner_point: s.corner_point,
        }
    }
}

/// A feature setting outside its bounds: the crate's one range error.
pub type FeatureSettingsError = crate::out_of_range::OutOfRange;

/// A real setting outside `expected` (`> 0`, `in (0, 45)`).
pub(crate) fn real_error(field: &str, value: f64, expected: &str) -> FeatureSettingsError {
    FeatureSettingsError::new(field, value, format!("a finite number {expected}"))
}

/// A count outside `expected` (`>= 2`).
pub(crate) fn count_error(field: &str, value: usize, expected: &str) -> FeatureSettingsError {
    FeatureSettingsError::new(field, value as f64, format!("a count {expected}"))
}

fn real(
    field: &'static str,
    value: f64,
    expected: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, FeatureSettingsError> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(real_error(field, value, expected))
    }
}

fn count(
    field: &'static str,
    value: usize,
    expected: &'static str,
    ok: impl Fn(usize) -> bool,
) -> Result<usize, FeatureSettingsError> {
    if ok(value) {
        Ok(value)
    } else {
        Err(count_error(field, value, expected))
    }
}

impl TryFrom<FeatureSettings> for FeatureParams {
    type Error = FeatureSettingsError;

    fn try_from(s: FeatureSettings) -> Result<Self, Self::Error> {
        let positive = |v: f64| v > 0.0;
        Ok(Self {
            slope_window: count("slope_window", s.slope_window, "in [2, 64]", |v| {
                (2..=64).contains(&v)
            })?,
            slope_tolerance_rad: real(
                "slope_tolerance_deg",
                s.slope_tolerance_deg,
                "in (0, 180)",
                |v| v > 0.0 && v < 180.0,
            )?
            .to_radians(),
            point_gap_m: real("point_gap_m", s.point_gap_m, "> 0", positive)?,
            corner_gap_m: real("corner_gap_m", s.corner_gap_m, "> 0", positive)?,
            corner_angle_tolerance_rad: real(
                "corner_angle_tolerance_deg",
                s.corner_angle_tolerance_deg,
                "in (0, 45)",
                |v| v > 0.0 && v < 45.0,
            )?
            .to_radians(),
            min_line_points: count("min_line_points", s.min_line_points, ">= 2", |v| v >= 2)?,
            min_line_length_m: real("min_line_length_m", s.min_line_length_m, ">= 0", |v| {
                v >= 0.0
            })?,
            split_distance_m: real("split_distance_m", s.split_distance_m, "> 0", positive)?,
            merge_distance_m: real("merge_distance_m", s.merge_distance_m, "> 0", positive)?,
            corner_point: s.corner_point,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_to_the_default_params() {
        assert_eq!(
            FeatureParams::try_from(FeatureSettings::default()),
            Ok(FeatureParams::default())
        );
    }

    #[test]
    fn errors_name_the_field_and_the_bound() {
        let bad = FeatureSettings {
            corner_angle_tolerance_deg: 60.0,
            ..Default::default()
        };
        let err = FeatureParams::try_from(bad).unwrap_err();
        assert_eq!(
            err.to_string(),
            "corner_angle_tolerance_deg = 60: expected a finite number in (0, 45)"
        );
        let bad = FeatureSettings {
            slope_window: 1,
            ..Default::default()
        };
        assert!(matches!(
            FeatureParams::try_from(bad),
            Err(e) if e.field == "slope_window" && e.value == 1.0
        ));
        let bad = FeatureSettings {
            point_gap_m: f64::NAN,
            ..Default::default()
        };
        assert!(FeatureParams::try_from(bad).is_err());
    }

    #[test]
    fn reads_degrees_from_ron_and_rejects_unknown_fields() {
        let s: FeatureSettings =
            ron::from_str("(slope_tolerance_deg: 60.0, corner_point: intersection)").unwrap();
        let p = FeatureParams::try_from(s).unwrap();
        assert!((p.slope_tolerance_rad - std::f64::consts::FRAC_PI_3).abs() < 1e-12);
        assert_eq!(p.corner_point, CornerPoint::Intersection);
        assert_eq!(p.min_line_points, 6);
        assert!(ron::from_str::<FeatureSettings>("(epsilon_s: 3.0)").is_err());
    }
}
