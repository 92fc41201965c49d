//! A scan as the fan of its beams: which places its beams reached. A likelihood field knows
//! only where returns were, so a return where no keyframe looked scores as a miss, like one in
//! space seen free, and a pose that moves it onto a mapped wall wins.

use crate::geom::wrap_angle;

/// A scan's returns by bearing from its laser (world frame).
#[derive(Clone, Debug, PartialEq)]
pub struct Fan {
    origin: [f64; 2],
    /// `(bearing, range)` by bearing, in (−π, π].
    beams: Vec<(f64, f64)>,
}

/// Neighbouring returns farther apart than this in bearing leave the space between them
/// unlooked at (the beams between returned nothing): 5°, wider than the gap that thinning to
/// 5 cm leaves between returns 1 m away.
const MAX_GAP_RAD: f64 = 5.0 * std::f64::consts::PI / 180.0;

impl Fan {
    pub fn new(origin: [f64; 2], returns: impl Iterator<Item = [f64; 2]>) -> Self {
        let mut beams: Vec<(f64, f64)> = returns
            .map(|p| {
                let (dx, dy) = (p[0] - origin[0], p[1] - origin[1]);
                (dy.atan2(dx), dx.hypot(dy))
            })
            .collect();
        beams.sort_by(|a, b| a.0.total_cmp(&b.0));
        Self { origin, beams }
    }

    /// Whether a beam of the fan reached `p` (world), or to within `tolerance_m` of it: the
    /// farther of the two returns either side of its bearing, if they are near enough in
    /// bearing to have been one sweep's neighbours; `None` where no beam returned that way.
    pub fn reached(&self, p: [f64; 2], tolerance_m: f64) -> Option<bool> {
        let (dx, dy) = (p[0] - self.origin[0], p[1] - self.origin[1]);
        let bearing = dy.atan2(dx);
        let n = self.beams.len();
        if n < 2 {
            return None;
        }
        // Round the circle: a fan facing −x has its returns either side of ±π.
        let after = self.beams.partition_point(|b| b.0 < bearing);
        let (left, right) = (self.beams[(after + n - 1) % n], self.beams[after % n]);
        (wrap_angle(right.0 - left.0).abs() <= MAX_GAP_RAD)
            .then(|| dx.hypot(dy) <= left.1.max(right.1) + tolerance_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fan from the origin over a wall at x = 2, returns every 0.1 m from y −1 to 1.
    fn wall_fan() -> Fan {
        let returns = (-10..=10).map(|i| [2.0, f64::from(i) * 0.1]);
        Fan::new([0.0, 0.0], returns)
    }

    #[test]
    fn a_point_short_of_the_wall_or_on_it_was_reached_and_one_past_it_was_not() {
        let fan = wall_fan();
        assert_eq!(fan.reached([1.0, 0.05], 0.0), Some(true));
        assert_eq!(fan.reached([2.0, 0.05], 0.0), Some(true));
        assert_eq!(fan.reached([2.5, 0.05], 0.1), Some(false));
        assert_eq!(fan.reached([2.5, 0.05], 0.6), Some(true));
    }

    #[test]
    fn where_no_beam_returned_the_fan_says_nothing() {
        let fan = wall_fan();
        // Past the wall's end (bearing beyond the last return), and behind the laser.
        assert_eq!(fan.reached([2.0, 3.0], 0.0), None);
        assert_eq!(fan.reached([-1.0, 0.0], 0.0), None);
        // Between two returns 10° apart: beams between them returned nothing.
        let sparse = Fan::new([0.0, 0.0], [[2.0, -0.18], [2.0, 0.18]].into_iter());
        assert_eq!(sparse.reached([1.0, 0.0], 0.0), None);
    }

    #[test]
    fn a_fan_facing_back_across_the_bearings_seam_reaches_as_one_facing_forward() {
        let west = Fan::new([0.0, 0.0], (-10..=10).map(|i| [-2.0, f64::from(i) * 0.1]));
        assert_eq!(west.reached([-1.0, 0.0], 0.0), Some(true));
        assert_eq!(west.reached([-2.5, -0.01], 0.1), Some(false));
        assert_eq!(west.reached([1.0, 0.0], 0.0), None);
    }
}
