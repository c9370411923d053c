//! RRT-Connect driven by the collision world: a planar 2R arm must fold past a thin plate.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use popup_planner::collision::{CollisionWorld, MotionError, Shape};
use popup_planner::rrt::{plan, try_plan, JointBounds, RrtError, RrtSettings};

fn rot_z(a: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a),
    )
}

/// Planar 2R arm with 1 m links in the z = 0 plane.
fn fk(q: &[f64]) -> Vec<Isometry3<f64>> {
    let l0 = rot_z(q[0]);
    let l1 = l0 * Isometry3::translation(1.0, 0.0, 0.0) * rot_z(q[1]);
    vec![l0, l1]
}

/// Per-joint bounds on point displacement (m/rad): joint 0 moves points up to the tip
/// (2 m + half the link width), joint 1 up to 1 m + half width.
const RADII: [f64; 2] = [2.03, 1.03];

fn world() -> CollisionWorld {
    let mut w = CollisionWorld::new(0.01).unwrap();
    let link = Shape::Box {
        size: [1.0, 0.05, 0.05],
    };
    for i in 0..2 {
        w.add_link_shape(
            i,
            &format!("link{i}"),
            &link,
            Isometry3::translation(0.5, 0.0, 0.0),
        )
        .unwrap();
    }
    w.allow_adjacent(&[None, Some(0)]);
    // a 10 mm plate standing across the arm's sweep at x = 1.5
    w.add_static(
        "plate",
        &Shape::Box {
            size: [0.01, 0.4, 0.5],
        },
        Isometry3::translation(1.5, 0.0, 0.0),
    )
    .unwrap();
    w
}

#[test]
fn arm_folds_past_a_thin_plate_and_the_path_rechecks_free() {
    let w = world();
    let (start, goal) = ([-0.6, 0.0], [0.6, 0.0]);
    let free = |q: &[f64]| !w.check(&fk(q)).unwrap().in_collision;
    assert!(free(&start) && free(&goal));
    let straight = w.check_motion(fk, &start, &goal, &RADII).unwrap();
    assert!(!straight.free, "the straight sweep must hit the plate");
    assert_eq!(straight.closest.as_ref().unwrap().b, "plate");

    let settings = RrtSettings {
        max_iterations: 3000,
        step: 0.2,
        seed: 11,
        shortcut_attempts: 100,
        smoothing_passes: 2,
    };
    let bounds = JointBounds {
        lower: vec![-3.0, -2.8],
        upper: vec![3.0, 2.8],
    };
    let motion = |a: &[f64], b: &[f64]| w.check_motion(fk, a, b, &RADII).unwrap().free;
    let path = plan(&start, &goal, &bounds, &settings, free, motion).expect("path");
    assert!(path.iterations > 0);
    // independent re-check at a uniform 1 mrad resolution
    for seg in path.waypoints.windows(2) {
        let n = ((seg[1][0] - seg[0][0])
            .abs()
            .max((seg[1][1] - seg[0][1]).abs())
            / 1e-3)
            .ceil() as usize;
        for k in 0..=n {
            let t = k as f64 / n.max(1) as f64;
            let q = [
                seg[0][0] + t * (seg[1][0] - seg[0][0]),
                seg[0][1] + t * (seg[1][1] - seg[0][1]),
            ];
            let r = w.check(&fk(&q)).unwrap();
            assert!(r.min_distance > 0.0, "collision at {q:?}: {r:?}");
        }
    }
    // the arm had to fold: somewhere the elbow bends by more than 1 rad
    assert!(
        path.waypoints.iter().any(|q| q[1].abs() > 1.0),
        "{:?}",
        path.waypoints
    );
}

#[test]
fn check_errors_surface_through_try_plan() {
    let w = world();
    let bounds = JointBounds {
        lower: vec![-3.0, -2.8],
        upper: vec![3.0, 2.8],
    };
    let settings = RrtSettings {
        max_iterations: 50,
        ..Default::default()
    };
    // a wrong radius vector (one value for two joints) is a motion-check error
    let bad_radii = [2.03];
    let r = try_plan(
        &[-0.6, 0.0],
        &[0.6, 0.0],
        &bounds,
        &settings,
        |q| {
            w.check(&fk(q))
                .map(|r| !r.in_collision)
                .map_err(|e| e.to_string())
        },
        |a, b| {
            w.check_motion(fk, a, b, &bad_radii)
                .map(|m| m.free)
                .map_err(|e| e.to_string())
        },
    );
    match r {
        Err(RrtError::Check { message }) => {
            assert!(message.contains("radius bounds 1"), "{message}")
        }
        other => panic!("{other:?}"),
    }
    // with the right radii the same call plans
    let ok = try_plan(
        &[-0.6, 0.0],
        &[0.6, 0.0],
        &bounds,
        &RrtSettings {
            max_iterations: 3000,
            step: 0.2,
            seed: 11,
            ..Default::default()
        },
        |q| {
            w.check(&fk(q))
                .map(|r| !r.in_collision)
                .map_err(MotionError::from)
        },
        |a, b| w.check_motion(fk, a, b, &RADII).map(|m| m.free),
    );
    assert!(ok.is_ok(), "{ok:?}");
}
