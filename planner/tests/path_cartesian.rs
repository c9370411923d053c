//! Cartesian paths: straight line + slerp, uniform in arc length and angle.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use popup_planner::path::{displacement, CartesianPath, PathError};

fn pose(p: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

#[test]
fn single_segment_is_a_line_and_a_slerp() {
    let a = pose([0.1, -0.2, 0.3], [0.1, 0.2, 0.3]);
    let b = pose([0.6, 0.4, -0.1], [-0.4, 0.5, 1.2]);
    let path = CartesianPath::line(&a, &b).unwrap();
    for k in 0..=20 {
        let s = k as f64 / 20.0;
        let x = path.pose(s);
        let p = a.translation.vector * (1.0 - s) + b.translation.vector * s;
        assert!(
            (x.translation.vector - p).norm() < 1e-14,
            "position at s = {s}"
        );
        // independent reference: nalgebra's slerp
        let r = a.rotation.slerp(&b.rotation, s);
        assert!(x.rotation.angle_to(&r) < 1e-12, "orientation at s = {s}");
    }
    assert!(path.pose(0.0).rotation.angle_to(&a.rotation) < 1e-14);
    assert!(path.pose(1.0).rotation.angle_to(&b.rotation) < 1e-12);
    assert!((path.pose(1.0).translation.vector - b.translation.vector).norm() < 1e-14);
}

#[test]
fn parameter_is_uniform_in_length_and_angle() {
    let a = pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]);
    let b = pose([0.3, 0.0, 0.4], [0.0, 0.0, 0.9]);
    let path = CartesianPath::line(&a, &b).unwrap();
    let d = 0.5;
    let phi = 0.9;
    for k in 0..=10 {
        let s = k as f64 / 10.0;
        let x = path.pose(s);
        assert!(((x.translation.vector - a.translation.vector).norm() - s * d).abs() < 1e-14);
        assert!((x.rotation.angle_to(&a.rotation) - s * phi).abs() < 1e-12);
    }
    assert!((path.weighted_length() - d.hypot(phi)).abs() < 1e-14);
}

#[test]
fn waypoint_fractions_follow_weighted_segment_lengths() {
    let rho = 0.5;
    let w = [
        pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
        pose([0.3, 0.0, 0.0], [0.0, 0.0, 0.0]), // 0.3 m, no rotation
        pose([0.3, 0.0, 0.0], [0.0, 0.0, 0.8]), // pure rotation: ρφ = 0.4
        pose([0.3, 0.4, 0.0], [0.0, 0.0, 0.8]), // 0.4 m
    ];
    let path = CartesianPath::through(&w, rho).unwrap();
    let f = path.waypoint_fractions();
    let total = 0.3 + 0.4 + 0.4;
    assert!((f[1] - 0.3 / total).abs() < 1e-14);
    assert!((f[2] - 0.7 / total).abs() < 1e-14);
    assert_eq!(f[3], 1.0);
    assert!((path.position_length() - 0.7).abs() < 1e-14);
    assert!((path.total_angle() - 0.8).abs() < 1e-12);
    // midway through the pure rotation: position fixed, half the angle
    let mid = path.pose(0.5 * (f[1] + f[2]));
    assert!((mid.translation.vector - Vector3::new(0.3, 0.0, 0.0)).norm() < 1e-14);
    assert!((mid.rotation.angle() - 0.4).abs() < 1e-12);
    for (i, wp) in w.iter().enumerate() {
        let x = path.pose(f[i]);
        assert!((x.translation.vector - wp.translation.vector).norm() < 1e-14);
        assert!(x.rotation.angle_to(&wp.rotation) < 1e-12);
    }
}

#[test]
fn step_fractions_bound_every_step_and_keep_waypoints() {
    let w = [
        pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
        pose([0.1, 0.05, 0.0], [0.3, 0.0, 0.0]),
        pose([0.1, 0.3, 0.2], [0.3, 0.0, 0.1]),
    ];
    let path = CartesianPath::through(&w, 1.0).unwrap();
    let (ml, ma) = (0.004, 0.01);
    let s = path.step_fractions(ml, ma);
    assert_eq!(s[0], 0.0);
    assert_eq!(*s.last().unwrap(), 1.0);
    for f in path.waypoint_fractions() {
        assert!(s.contains(f), "waypoint fraction {f} missing");
    }
    for pair in s.windows(2) {
        assert!(pair[1] > pair[0]);
        let (dp, dphi) = displacement(&path.pose(pair[0]), &path.pose(pair[1]));
        assert!(dp.norm() <= ml * (1.0 + 1e-9), "step {}", dp.norm());
        assert!(dphi.norm() <= ma * (1.0 + 1e-9), "turn {}", dphi.norm());
    }
}

#[test]
fn bad_waypoints_are_reported_with_their_index() {
    let a = pose([0.0, 0.0, 0.0], [0.0, 0.0, 0.0]);
    let b = pose([0.1, 0.0, 0.0], [0.0, 0.0, 0.0]);
    assert_eq!(
        CartesianPath::through(&[a], 1.0),
        Err(PathError::TooFewWaypoints { found: 1 })
    );
    assert_eq!(
        CartesianPath::through(&[a, b, b], 1.0),
        Err(PathError::CoincidentWaypoints { index: 1 })
    );
    assert!(matches!(
        CartesianPath::through(&[a, b], 0.0),
        Err(PathError::InvalidArgument {
            name: "rotation_length",
            ..
        })
    ));
    let nan = Isometry3::translation(f64::NAN, 0.0, 0.0);
    assert!(matches!(
        CartesianPath::through(&[a, nan], 1.0),
        Err(PathError::NonFinite { .. })
    ));
}
