//! The LMS200's errors: Gaussian and range-proportional noise, a per-run bias, angular jitter,
//! dropouts and mixed pixels at depth edges.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use super::settings::{in_range, SettingsError};

/// Laser noise settings; the defaults follow the LMS200's data sheet (mm mode: ±15 mm
/// systematic, 5 mm statistical error).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct LaserNoiseSpec {
    /// All noise on or off; off gives exact ranges (default: true).
    pub enabled: bool,
    /// Standard deviation of the Gaussian range error, metres (default: 0.005).
    pub range_sigma_m: f64,
    /// Standard deviation that grows with range, metres per metre of range (default: 0.0005).
    pub range_proportional_sigma: f64,
    /// Systematic range bias, metres, fixed for the run; absent: drawn once per run, uniformly
    /// within ±`bias_limit_m` (default: absent).
    pub bias_m: Option<f64>,
    /// Bound of the drawn bias, metres (default: 0.015).
    pub bias_limit_m: f64,
    /// Standard deviation of the beam direction's error, degrees (default: 0.01).
    pub angle_sigma_deg: f64,
    /// Probability that a beam returns nothing (reported at the maximum range) (default: 0.001).
    pub dropout_probability: f64,
    /// Probability that a beam at a depth edge returns a range between the two surfaces
    /// (default: 0.3).
    pub mixed_pixel_probability: f64,
    /// Range jump between neighbouring beams that counts as a depth edge, metres (default: 0.2).
    pub depth_edge_m: f64,
}

impl Default for LaserNoiseSpec {
    fn default() -> Self {
        Self {
            enabled: true,
            range_sigma_m: 0.005,
            range_proportional_sigma: 0.0005,
            bias_m: None,
            bias_limit_m: 0.015,
            angle_sigma_deg: 0.01,
            dropout_probability: 0.001,
            mixed_pixel_probability: 0.3,
            depth_edge_m: 0.2,
        }
    }
}

/// Validated laser noise; `bias_m` is `None` until drawn for a run.
#[derive(Clone, Debug, PartialEq)]
pub struct LaserNoise {
    pub enabled: bool,
    pub range_sigma_m: f64,
    pub range_proportional_sigma: f64,
    pub bias_m: Option<f64>,
    pub bias_limit_m: f64,
    pub angle_sigma_rad: f64,
    pub dropout_probability: f64,
    pub mixed_pixel_probability: f64,
    pub depth_edge_m: f64,
}

impl TryFrom<&LaserNoiseSpec> for LaserNoise {
    type Error = SettingsError;

    fn try_from(s: &LaserNoiseSpec) -> Result<Self, SettingsError> {
        Ok(LaserNoise {
            enabled: s.enabled,
            range_sigma_m: in_range("laser.noise.range_sigma_m", s.range_sigma_m, 0.0, 1.0)?,
            range_proportional_sigma: in_range(
                "laser.noise.range_proportional_sigma",
                s.range_proportional_sigma,
                0.0,
                0.1,
            )?,
            bias_m: s
                .bias_m
                .map(|b| in_range("laser.noise.bias_m", b, -0.5, 0.5))
                .transpose()?,
            bias_limit_m: in_range("laser.noise.bias_limit_m", s.bias_limit_m, 0.0, 0.5)?,
            angle_sigma_rad: in_range("laser.noise.angle_sigma_deg", s.angle_sigma_deg, 0.0, 5.0)?
                .to_radians(),
            dropout_probability: in_range(
                "laser.noise.dropout_probability",
                s.dropout_probability,
                0.0,
                1.0,
            )?,
            mixed_pixel_probability: in_range(
                "laser.noise.mixed_pixel_probability",
                s.mixed_pixel_probability,
                0.0,
                1.0,
            )?,
            depth_edge_m: in_range("laser.noise.depth_edge_m", s.depth_edge_m, 0.0, 100.0)?,
        })
    }
}

fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    rng.sample::<f64, _>(StandardNormal)
}

impl LaserNoise {
    /// The run's bias: the set one, or one drawn within the limit.
    pub fn draw_bias(&self, rng: &mut ChaCha8Rng) -> f64 {
        match self.bias_m {
            Some(b) => b,
            None if self.bias_limit_m > 0.0 => {
                rng.random_range(-self.bias_limit_m..=self.bias_limit_m)
            }
            None => 0.0,
        }
    }

    /// The error of one beam's direction, radians.
    pub fn angle_error_rad(&self, rng: &mut ChaCha8Rng) -> f64 {
        if self.enabled && self.angle_sigma_rad > 0.0 {
            self.angle_sigma_rad * gaussian(rng)
        } else {
            0.0
        }
    }

    /// Turns true ranges (`max_range_m` for no return) into measured ones, in place.
    ///
    /// A mixed pixel is a beam that passes a nearer surface's edge: its footprint falls partly on
    /// that edge, so it returns a range between the edge's (the neighbouring beam's true range)
    /// and its own. Only a beam whose neighbour is nearer by more than `depth_edge_m` mixes, and
    /// only with that neighbour's true range: the point then lies in the free space between the
    /// two surfaces, as the LMS200's phantom points do, and never behind a surface. (Mixing with a
    /// neighbour's measured range would, after a dropout, put the point past the wall.)
    pub fn apply(&self, ranges_m: &mut [f64], max_range_m: f64, bias_m: f64, rng: &mut ChaCha8Rng) {
        if !self.enabled {
            return;
        }
        let truths = ranges_m.to_vec();
        for (i, r) in ranges_m.iter_mut().enumerate() {
            let truth = truths[i];
            if truth >= max_range_m {
                continue;
            }
            let sigma = self
                .range_sigma_m
                .hypot(self.range_proportional_sigma * truth);
            let mut measured = truth + bias_m + sigma * gaussian(rng);
            let neighbours = [i.checked_sub(1), Some(i + 1)];
            let nearer_edge = neighbours
                .into_iter()
                .flatten()
                .filter_map(|j| truths.get(j).copied())
                .filter(|&t| t < max_range_m && truth - t > self.depth_edge_m)
                .reduce(f64::min);
            if let Some(edge_m) = nearer_edge {
                if rng.random_bool(self.mixed_pixel_probability) {
                    let f: f64 = rng.random();
                    measured = edge_m + f * (measured - edge_m);
                }
            }
            if rng.random_bool(self.dropout_probability) {
                measured = max_range_m;
            }
            *r = measured.clamp(0.0, max_range_m);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A near edge (2 m) beside a far wall (5 m), with dropouts: no measured range lies behind
    /// the beam's own surface, and mixed pixels lie between the two.
    #[test]
    fn mixed_pixels_lie_between_the_edge_and_the_surface_never_behind_it() {
        let spec = LaserNoiseSpec {
            mixed_pixel_probability: 1.0,
            dropout_probability: 0.3,
            range_sigma_m: 0.0,
            range_proportional_sigma: 0.0,
            bias_m: Some(0.0),
            ..LaserNoiseSpec::default()
        };
        let noise = LaserNoise::try_from(&spec).unwrap();
        let mut rng = crate::sim::rng::stream(3, "test");
        let truths: Vec<f64> = (0..400)
            .map(|i| if i % 8 < 4 { 2.0 } else { 5.0 })
            .collect();
        let mut mixed = 0;
        for _ in 0..20 {
            let mut ranges = truths.clone();
            noise.apply(&mut ranges, 8.0, 0.0, &mut rng);
            for (r, t) in ranges.iter().zip(&truths) {
                if *r < 8.0 {
                    assert!(*r <= t + 1e-9, "{r} behind the surface at {t}");
                    assert!(*r >= 2.0 - 1e-9, "{r} before the nearer edge");
                    mixed += usize::from(*r < t - 1e-9);
                }
            }
        }
        assert!(mixed > 0, "far beams beside the edge mix");
    }
}
