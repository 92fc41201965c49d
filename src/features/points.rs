use crate::frame::LaserScan;
use crate::geom::Pose2;

/// The returns of one scan as points, in scan order, with the beam each came from and the point
/// the scan was taken from.
///
/// Both extractors work on this, so they can be run in any frame: [`ScanPoints::from_scan`] gives
/// the laser frame (viewpoint at the origin), [`ScanPoints::transformed`] moves everything rigidly.
/// The viewpoint is what tells a concave corner from a convex one.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScanPoints {
    pub points_m: Vec<[f64; 2]>,
    /// Beam index of each point; a jump of more than one means no-returns lay between.
    pub beams: Vec<usize>,
    pub viewpoint_m: [f64; 2],
}

impl ScanPoints {
    /// The returns of `scan` in the laser frame. No-returns (see [`LaserScan::is_return`]) and
    /// points that are not finite (a scan with non-finite angles) are left out.
    pub fn from_scan(scan: &LaserScan) -> Self {
        let mut points = Self {
            points_m: Vec::with_capacity(scan.ranges_m.len()),
            beams: Vec::with_capacity(scan.ranges_m.len()),
            viewpoint_m: [0.0, 0.0],
        };
        for (beam, &range_m) in scan.ranges_m.iter().enumerate() {
            if !scan.is_return(range_m) {
                continue;
            }
            let (sin, cos) = scan.beam_angle_rad(beam).sin_cos();
            let point = [range_m * cos, range_m * sin];
            if point[0].is_finite() && point[1].is_finite() {
                points.points_m.push(point);
                points.beams.push(beam);
            }
        }
        points
    }

    /// The same points and viewpoint, mapped by `parent_from_self`.
    pub fn transformed(&self, parent_from_self: &Pose2) -> Self {
        Self {
            points_m: self
                .points_m
                .iter()
                .map(|&p| parent_from_self.transform_point(p))
                .collect(),
            beams: self.beams.clone(),
            viewpoint_m: parent_from_self.transform_point(self.viewpoint_m),
        }
    }

    pub fn len(&self) -> usize {
        self.points_m.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points_m.is_empty()
    }

    /// Whether points `i − 1` and `i` are neighbours: adjacent beams (no no-return between them)
    /// no farther apart than `max_gap_m` (ε_d, eq. 4). ε_d applies raw, as in the paper: on a wall
    /// seen at a grazing angle the spacing grows as range · beam step / cos(incidence), so such a
    /// wall breaks into pieces once its spacing passes ε_d.
    pub(crate) fn joined(&self, i: usize, max_gap_m: f64) -> bool {
        match (
            self.beams.get(i.wrapping_sub(1)),
            self.beams.get(i),
            self.points_m.get(i.wrapping_sub(1)),
            self.points_m.get(i),
        ) {
            (Some(&b0), Some(&b1), Some(p0), Some(p1)) => {
                b1 == b0 + 1 && distance(*p0, *p1) <= max_gap_m
            }
            _ => false,
        }
    }
}

#[cfg(test)]
impl ScanPoints {
    /// Points a scan from the origin saw, one a beam: the unit tests' scans.
    pub(crate) fn seen_from_origin(points_m: Vec<[f64; 2]>) -> Self {
        Self {
            beams: (0..points_m.len()).collect(),
            points_m,
            viewpoint_m: [0.0, 0.0],
        }
    }
}

pub(crate) use crate::geom::point_distance as distance;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_returns_are_left_out_and_break_adjacency() {
        let scan = LaserScan {
            start_angle_rad: 0.0,
            angle_step_rad: 0.01,
            max_range_m: 8.0,
            ranges_m: vec![1.0, 1.0, f64::NAN, 1.0, -1.0, 9.0, 1.0, 1.0],
            robot_from_laser: Pose2::IDENTITY,
        };
        let points = ScanPoints::from_scan(&scan);
        assert_eq!(points.beams, vec![0, 1, 3, 6, 7]);
        assert!(points.joined(1, 1.0));
        assert!(!points.joined(2, 1.0));
        assert!(!points.joined(0, 1.0));
        assert!(points.joined(4, 1.0));
        assert!(!points.joined(4, 0.001));
    }
}
