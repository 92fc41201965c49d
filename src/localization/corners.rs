//! The paper's corners as landmarks: an extended Kalman update of the robot's pose from the
//! scan's corners, each associated with a confirmed landmark of the hybrid map.
//!
//! A corner C(x, y, α) fixes all three degrees of freedom at once (its orientation gives the
//! heading), so one corner seen again corrects the pose; the landmarks are the map's, fused from
//! the poses this estimator gave, and are taken as known (EKF localization, not EKF-SLAM).

use nalgebra::{Matrix3, Vector3};

use super::settings::CornerParams;
use crate::features::{Corner, Landmark, LandmarkStore};
use crate::geom::{wrap_angle, Pose2};

/// What the corner update did to one scan.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CornerUpdate {
    /// Corners the scan held.
    pub seen: usize,
    /// Corners associated with a landmark and used.
    pub used: usize,
}

/// The landmark's position and α in the frame of `world_from_robot` (the measurement the
/// robot would make of it), and the Jacobian of that with respect to the pose (x, y, θ).
fn predicted(world_from_robot: &Pose2, landmark: &Landmark) -> (Vector3<f64>, Matrix3<f64>) {
    let (s, c) = world_from_robot.theta.sin_cos();
    let (dx, dy) = (
        landmark.x_m - world_from_robot.x,
        landmark.y_m - world_from_robot.y,
    );
    let h = Vector3::new(
        c * dx + s * dy,
        -s * dx + c * dy,
        wrap_angle(landmark.alpha_rad - world_from_robot.theta),
    );
    #[rustfmt::skip]
    let jacobian = Matrix3::new(
        -c, -s, -s * dx + c * dy,
        s, -c, -c * dx - s * dy,
        0.0, 0.0, -1.0,
    );
    (h, jacobian)
}

fn innovation(measured: &Corner, h: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        measured.x_m - h.x,
        measured.y_m - h.y,
        wrap_angle(measured.alpha_rad - h.z),
    )
}

/// The corner's measurement noise: its own spread and the landmark's scatter beside the
/// settings' floor.
fn noise(corner: &Corner, landmark: &Landmark, params: &CornerParams) -> Matrix3<f64> {
    let scatter = 0.5 * (landmark.covariance_m2[0][0] + landmark.covariance_m2[1][1]);
    let position = params.position_sigma_m.powi(2) + corner.spread_m.powi(2) + scatter;
    Matrix3::from_diagonal(&Vector3::new(
        position,
        position,
        params.angle_sigma_rad.powi(2),
    ))
}

/// Corrects `pose` and its `covariance` from `corners_robot` (the scan's corners in the robot
/// frame). Each corner is paired with the confirmed landmark of its kind nearest by Mahalanobis
/// distance within the gate; a landmark claimed by two corners goes to the nearer. Updates
/// are applied one corner at a time.
pub fn correct_with_corners(
    pose: &mut Pose2,
    covariance: &mut Matrix3<f64>,
    corners_robot: &[Corner],
    landmarks: &LandmarkStore,
    params: &CornerParams,
) -> CornerUpdate {
    let mut pairs: Vec<(f64, usize, &Landmark)> = Vec::new();
    for (i, corner) in corners_robot.iter().enumerate() {
        let world = corner.transformed(pose);
        let best = (landmarks.confirmed())
            .filter(|l| l.kind == corner.kind)
            .filter(|l| (l.x_m - world.x_m).hypot(l.y_m - world.y_m) <= params.max_distance_m)
            .filter_map(|l| {
                let (h, jacobian) = predicted(pose, l);
                let nu = innovation(corner, &h);
                let s = jacobian * *covariance * jacobian.transpose() + noise(corner, l, params);
                let d2 = (nu.transpose() * s.try_inverse()? * nu).x;
                (d2 <= params.gate_chi2).then_some((d2, l))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.id.cmp(&b.1.id)));
        if let Some((d2, landmark)) = best {
            pairs.push((d2, i, landmark));
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut claimed = Vec::new();
    let mut used = 0;
    for (_, i, landmark) in pairs {
        if claimed.contains(&landmark.id) {
            continue;
        }
        claimed.push(landmark.id);
        let corner = &corners_robot[i];
        let (h, jacobian) = predicted(pose, landmark);
        let nu = innovation(corner, &h);
        let s = jacobian * *covariance * jacobian.transpose() + noise(corner, landmark, params);
        let Some(s_inv) = s.try_inverse() else {
            continue;
        };
        let gain = *covariance * jacobian.transpose() * s_inv;
        let step = gain * nu;
        *pose = Pose2::new(
            pose.x + step.x,
            pose.y + step.y,
            wrap_angle(pose.theta + step.z),
        );
        *covariance = (Matrix3::identity() - gain * jacobian) * *covariance;
        // Keep it symmetric against rounding.
        *covariance = 0.5 * (*covariance + covariance.transpose());
        used += 1;
    }
    CornerUpdate {
        seen: corners_robot.len(),
        used,
    }
}
