//! Corner landmarks: each scan's corners placed in the world, associated with the landmarks seen
//! before and fused into them.

use serde::{Deserialize, Serialize};

use super::settings::{count_error, real_error};
use super::{Corner, CornerKind, FeatureSettingsError};
use crate::geom::wrap_angle;

/// Landmark settings as written in a scenario file: angles in degrees, lengths in metres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LandmarkSettings {
    /// A corner joins the nearest landmark of its kind within this distance, metres: wider than a
    /// corner's scatter between scans (a few cm with LMS200 noise and the midpoint rule), narrower
    /// than half the distance between two corners of one kind; positive (default: 0.3).
    pub association_distance_m: f64,
    /// …whose α differs by less than this, degrees; in (0, 90) (default: 15).
    pub association_angle_deg: f64,
    /// A landmark is confirmed, and gets a feature node, once seen this often; at least 1
    /// (default: 3).
    pub confirm_observations: u32,
    /// The scatter of a corner point that its samples do not explain (range noise, the fit),
    /// metres: an observation weighs 1 / (this² + spread²), where the spread is how far its point
    /// may lie from the vertex for want of samples (see `Corner::spread_m`), so corners seen
    /// with a tight gap count more than corners seen from afar; at least 1e-6 (default: 0.01,
    /// about the LMS200's range noise).
    pub position_noise_m: f64,
}

impl Default for LandmarkSettings {
    fn default() -> Self {
        Self {
            association_distance_m: 0.3,
            association_angle_deg: 15.0,
            confirm_observations: 3,
            position_noise_m: 0.01,
        }
    }
}

/// Validated landmark settings, angles in radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LandmarkParams {
    pub association_distance_m: f64,
    pub association_angle_rad: f64,
    pub confirm_observations: u32,
    pub position_noise_m: f64,
}

impl Default for LandmarkParams {
    fn default() -> Self {
        let s = LandmarkSettings::default();
        Self {
            association_distance_m: s.association_distance_m,
            association_angle_rad: s.association_angle_deg.to_radians(),
            confirm_observations: s.confirm_observations,
            position_noise_m: s.position_noise_m,
        }
    }
}

impl TryFrom<LandmarkSettings> for LandmarkParams {
    type Error = FeatureSettingsError;

    fn try_from(s: LandmarkSettings) -> Result<Self, Self::Error> {
        let real = |field, value: f64, expected, ok: bool| {
            if value.is_finite() && ok {
                Ok(value)
            } else {
                Err(real_error(field, value, expected))
            }
        };
        let d = s.association_distance_m;
        let a = s.association_angle_deg;
        let noise = s.position_noise_m;
        if s.confirm_observations == 0 {
            return Err(count_error("confirm_observations", 0, ">= 1"));
        }
        Ok(Self {
            association_distance_m: real("association_distance_m", d, "> 0", d > 0.0)?,
            association_angle_rad: real(
                "association_angle_deg",
                a,
                "in (0, 90)",
                a > 0.0 && a < 90.0,
            )?
            .to_radians(),
            confirm_observations: s.confirm_observations,
            position_noise_m: real("position_noise_m", noise, ">= 1e-6", noise >= 1e-6)?,
        })
    }
}

/// A corner seen in one or more scans, in the world frame: the running weighted mean of its
/// observations, each weighted by the inverse of its expected squared error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Landmark {
    /// Order of creation, from 0.
    pub id: u32,
    pub kind: CornerKind,
    pub observations: u32,
    pub x_m: f64,
    pub y_m: f64,
    /// Circular mean of the observations' α, in (−π, π].
    pub alpha_rad: f64,
    /// Weighted sample covariance of the observed positions, m² (zero after one observation).
    pub covariance_m2: [[f64; 2]; 2],
    /// Sum of the observations' unit α vectors, for the circular mean.
    alpha_sum: [f64; 2],
    /// Sum of the observations' weights.
    weight_sum: f64,
    /// Weighted sums of squared deviations (xx, xy, yy), West's update.
    scatter_m2: [f64; 3],
}

/// An observation's weight: the inverse of its expected squared distance from the vertex
/// (`noise_m` is at least a micron and the spread finite, so it is finite and positive).
fn weight(corner: &Corner, noise_m: f64) -> f64 {
    1.0 / (noise_m * noise_m + corner.spread_m * corner.spread_m)
}

impl Landmark {
    fn new(id: u32, corner: &Corner, noise_m: f64) -> Landmark {
        let (sin, cos) = corner.alpha_rad.sin_cos();
        Landmark {
            id,
            kind: corner.kind,
            observations: 1,
            x_m: corner.x_m,
            y_m: corner.y_m,
            alpha_rad: wrap_angle(corner.alpha_rad),
            covariance_m2: [[0.0; 2]; 2],
            alpha_sum: [cos, sin],
            weight_sum: weight(corner, noise_m),
            scatter_m2: [0.0; 3],
        }
    }

    pub fn point_m(&self) -> [f64; 2] {
        [self.x_m, self.y_m]
    }

    /// Adds one observation (West's weighted form of Welford's update, so the mean and
    /// covariance need no stored list).
    fn fuse(&mut self, corner: &Corner, noise_m: f64) {
        self.observations += 1;
        let n = f64::from(self.observations);
        let w = weight(corner, noise_m);
        self.weight_sum += w;
        let share = w / self.weight_sum;
        let (dx, dy) = (corner.x_m - self.x_m, corner.y_m - self.y_m);
        self.x_m += dx * share;
        self.y_m += dy * share;
        let (ex, ey) = (corner.x_m - self.x_m, corner.y_m - self.y_m);
        self.scatter_m2[0] += w * dx * ex;
        self.scatter_m2[1] += w * dx * ey;
        self.scatter_m2[2] += w * dy * ey;
        // Bessel's correction in the observation count.
        let s = n / ((n - 1.0) * self.weight_sum);
        self.covariance_m2 = [
            [self.scatter_m2[0] * s, self.scatter_m2[1] * s],
            [self.scatter_m2[1] * s, self.scatter_m2[2] * s],
        ];
        let (sin, cos) = corner.alpha_rad.sin_cos();
        self.alpha_sum = [self.alpha_sum[0] + cos, self.alpha_sum[1] + sin];
        // Opposite α cannot both pass the angle gate, so the sum never vanishes.
        self.alpha_rad = self.alpha_sum[1].atan2(self.alpha_sum[0]);
    }
}

/// The landmarks of a run, in order of creation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LandmarkStore {
    params: LandmarkParams,
    landmarks: Vec<Landmark>,
}

impl LandmarkStore {
    pub fn new(params: LandmarkParams) -> Self {
        Self {
            params,
            landmarks: Vec::new(),
        }
    }

    pub fn params(&self) -> &LandmarkParams {
        &self.params
    }

    /// Every landmark, confirmed or not, in id order.
    pub fn all(&self) -> &[Landmark] {
        &self.landmarks
    }

    /// The landmarks seen at least `confirm_observations` times, in id order.
    pub fn confirmed(&self) -> impl Iterator<Item = &Landmark> {
        let k = self.params.confirm_observations;
        self.landmarks.iter().filter(move |l| l.observations >= k)
    }

    /// Fuses `corner` (world frame) into the nearest landmark of its kind within both gates, or
    /// starts a new one. Returns the landmark's id. Corners that are not finite are ignored.
    pub fn observe(&mut self, corner: &Corner) -> Option<u32> {
        let finite = [corner.x_m, corner.y_m, corner.alpha_rad, corner.spread_m];
        if !finite.iter().all(|v| v.is_finite()) {
            return None;
        }
        let nearest = self
            .landmarks
            .iter_mut()
            .filter(|l| l.kind == corner.kind)
            .filter(|l| {
                wrap_angle(l.alpha_rad - corner.alpha_rad).abs() < self.params.association_angle_rad
            })
            .map(|l| {
                let d = (l.x_m - corner.x_m).hypot(l.y_m - corner.y_m);
                (d, l)
            })
            .filter(|(d, _)| *d < self.params.association_distance_m)
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((_, landmark)) = nearest {
            landmark.fuse(corner, self.params.position_noise_m);
            return Some(landmark.id);
        }
        let id = self.landmarks.len() as u32;
        self.landmarks
            .push(Landmark::new(id, corner, self.params.position_noise_m));
        Some(id)
    }
}
