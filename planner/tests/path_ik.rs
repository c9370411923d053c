//! Differential IK along Cartesian paths, pose goals and knot decimation, on a
//! planar 3-link arm and a 7-DOF redundant arm with hand-written kinematics.

use nalgebra::{DVector, Isometry3, Matrix6xX, Translation3, UnitQuaternion, Vector3};
use popup_planner::path::{
    approach_line, approach_pose, decimate, limit_distance, max_deviation, plan_cartesian,
    resolve_path, solve_pose, tracking_error, CartesianPath, DecimationSettings, IkSettings,
    Kinematics, PathError, PathSettings, TaskSpace,
};

/// Serial chain of revolute joints: joint i sits at `origin[i]` (in the frame
/// of joint i−1, after its rotation) and turns about `axis[i]`; the EE is at
/// `ee` in the last joint frame.
struct Chain {
    origin: Vec<Vector3<f64>>,
    axis: Vec<Vector3<f64>>,
    ee: Vector3<f64>,
    lower: DVector<f64>,
    upper: DVector<f64>,
}

impl Chain {
    /// Joint frames (after rotation) in the base frame, and the EE pose.
    fn frames(&self, q: &DVector<f64>) -> (Vec<Isometry3<f64>>, Isometry3<f64>) {
        let mut t = Isometry3::identity();
        let mut out = Vec::new();
        for i in 0..self.origin.len() {
            let rot = UnitQuaternion::from_scaled_axis(self.axis[i] * q[i]);
            t *= Isometry3::from_parts(Translation3::from(self.origin[i]), rot);
            out.push(t);
        }
        let ee = t * Isometry3::translation(self.ee.x, self.ee.y, self.ee.z);
        (out, ee)
    }

    fn planar() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        Chain {
            origin: vec![
                Vector3::zeros(),
                Vector3::new(0.5, 0.0, 0.0),
                Vector3::new(0.4, 0.0, 0.0),
            ],
            axis: vec![Vector3::z(); 3],
            ee: Vector3::new(0.3, 0.0, 0.0),
            lower: DVector::from_element(3, -170.0 * deg),
            upper: DVector::from_element(3, 170.0 * deg),
        }
    }

    /// The 7-DOF space arm layout of Sec. 4.3.2: a 3-axis shoulder, an elbow and
    /// a 3-axis wrist, two 4 m links.
    fn space() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        Chain {
            origin: vec![
                Vector3::zeros(),
                Vector3::zeros(),
                Vector3::zeros(),
                Vector3::new(0.0, 0.0, 4.0),
                Vector3::new(0.0, 0.0, 4.0),
                Vector3::zeros(),
                Vector3::zeros(),
            ],
            axis: vec![
                Vector3::z(),
                Vector3::y(),
                Vector3::z(),
                Vector3::y(),
                Vector3::z(),
                Vector3::y(),
                Vector3::z(),
            ],
            ee: Vector3::new(0.0, 0.0, 0.3),
            lower: DVector::from_element(7, -170.0 * deg),
            upper: DVector::from_element(7, 170.0 * deg),
        }
    }

    /// An SRS arm laid out like the KUKA iiwa (axes z y z y z y z), with its limits.
    fn seven() -> Self {
        let deg = std::f64::consts::PI / 180.0;
        let lim = [170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 175.0];
        Chain {
            origin: vec![
                Vector3::zeros(),
                Vector3::new(0.0, 0.0, 0.34),
                Vector3::new(0.0, 0.0, 0.2),
                Vector3::new(0.0, 0.0, 0.2),
                Vector3::new(0.0, 0.0, 0.2),
                Vector3::new(0.0, 0.0, 0.2),
                Vector3::zeros(),
            ],
            axis: vec![
                Vector3::z(),
                Vector3::y(),
                Vector3::z(),
                -Vector3::y(),
                Vector3::z(),
                Vector3::y(),
                Vector3::z(),
            ],
            ee: Vector3::new(0.0, 0.0, 0.126),
            lower: DVector::from_iterator(7, lim.iter().map(|l| -l * deg)),
            upper: DVector::from_iterator(7, lim.iter().map(|l| l * deg)),
        }
    }
}

impl Kinematics for Chain {
    fn dof(&self) -> usize {
        self.origin.len()
    }
    fn ee_pose(&self, q: &DVector<f64>) -> Isometry3<f64> {
        self.frames(q).1
    }
    /// Analytic geometric Jacobian, rows [v; ω]: column i = [z_i × (p_e − p_i); z_i].
    fn ee_jacobian(&self, q: &DVector<f64>) -> Matrix6xX<f64> {
        let (frames, ee) = self.frames(q);
        let pe = ee.translation.vector;
        let mut j = Matrix6xX::zeros(self.dof());
        for (i, f) in frames.iter().enumerate() {
            let z = f.rotation * self.axis[i];
            let v = z.cross(&(pe - f.translation.vector));
            for r in 0..3 {
                j[(r, i)] = v[r];
                j[(r + 3, i)] = z[r];
            }
        }
        j
    }
    fn lower(&self) -> &DVector<f64> {
        &self.lower
    }
    fn upper(&self) -> &DVector<f64> {
        &self.upper
    }
}

fn q7() -> DVector<f64> {
    DVector::from_vec(vec![0.2, 0.6, 0.3, 1.4, 0.2, -0.9, 0.1])
}

fn q3() -> DVector<f64> {
    DVector::from_vec(vec![0.3, 0.8, 0.6])
}

fn moved(x: &Isometry3<f64>, dp: [f64; 3], rot: Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(x.translation.vector + Vector3::new(dp[0], dp[1], dp[2])),
        UnitQuaternion::from_scaled_axis(rot) * x.rotation,
    )
}

#[test]
fn test_arm_jacobians_match_finite_differences() {
    for (arm, q) in [(Chain::planar(), q3()), (Chain::seven(), q7())] {
        let j = arm.ee_jacobian(&q);
        let h = 1e-6;
        for i in 0..arm.dof() {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[i] += h;
            qm[i] -= h;
            let (xp, xm) = (arm.ee_pose(&qp), arm.ee_pose(&qm));
            let v = (xp.translation.vector - xm.translation.vector) / (2.0 * h);
            let w = (xp.rotation * xm.rotation.inverse()).scaled_axis() / (2.0 * h);
            for r in 0..3 {
                assert!((j[(r, i)] - v[r]).abs() < 1e-8, "linear row {r} col {i}");
                assert!(
                    (j[(r + 3, i)] - w[r]).abs() < 1e-8,
                    "angular row {r} col {i}"
                );
            }
        }
    }
    // planar FK in closed form: x = Σ l_k cos(θ_1 + … + θ_k)
    let q = q3();
    let (a1, a2, a3) = (q[0], q[0] + q[1], q[0] + q[1] + q[2]);
    let x = 0.5 * a1.cos() + 0.4 * a2.cos() + 0.3 * a3.cos();
    let y = 0.5 * a1.sin() + 0.4 * a2.sin() + 0.3 * a3.sin();
    let ee = Chain::planar().ee_pose(&q);
    assert!((ee.translation.vector - Vector3::new(x, y, 0.0)).norm() < 1e-14);
    assert!((ee.rotation.angle() - a3).abs() < 1e-14);
}

#[test]
fn planar_arm_tracks_a_straight_line_with_in_plane_rotation() {
    let arm = Chain::planar();
    let start = arm.ee_pose(&q3());
    let end = moved(&start, [-0.2, 0.15, 0.0], Vector3::z() * 0.4);
    let path = CartesianPath::line(&start, &end).unwrap();
    let plan = plan_cartesian(&arm, &path, &q3(), &PathSettings::default(), None).unwrap();
    let (ep, eo) = tracking_error(&arm, &path, &plan.dense);
    assert!(
        ep < 1e-5 && eo < 1e-5,
        "dense tracking {ep:e} m, {eo:e} rad"
    );
    // the knot interpolant, checked against the straight line at every dense sample
    assert!(
        plan.position_deviation < 1e-4,
        "{:e} m",
        plan.position_deviation
    );
    assert!(
        plan.orientation_deviation < 1e-4,
        "{:e} rad",
        plan.orientation_deviation
    );
    let last = plan.knots.q.last().unwrap();
    let e = arm.ee_pose(last);
    assert!((e.translation.vector - end.translation.vector).norm() < 1e-5);
    // the line is straight between samples too: check at midpoints of the dense samples
    let c = popup_planner::path::NotAKnotCubic::new(&plan.knots.s, &plan.knots.q).unwrap();
    for w in plan.dense.s.windows(2) {
        let s = 0.5 * (w[0] + w[1]);
        let d =
            (arm.ee_pose(&c.eval(s)).translation.vector - path.pose(s).translation.vector).norm();
        assert!(d < 1e-4, "off the line by {d:e} m at s = {s}");
    }
}

#[test]
fn seven_dof_arm_follows_the_orientation_slerp() {
    let arm = Chain::seven();
    let start = arm.ee_pose(&q7());
    let end = moved(&start, [0.1, -0.15, 0.05], Vector3::new(0.3, -0.2, 0.5));
    let path = CartesianPath::line(&start, &end).unwrap();
    let dense = resolve_path(&arm, &path, &q7(), &IkSettings::default(), None).unwrap();
    for (s, q) in dense.s.iter().zip(&dense.q) {
        let x = arm.ee_pose(q);
        // independent reference: nalgebra's quaternion slerp and the linear position
        let r = start.rotation.slerp(&end.rotation, *s);
        assert!(x.rotation.angle_to(&r) < 1e-4, "orientation off at s = {s}");
        let p = start.translation.vector.lerp(&end.translation.vector, *s);
        assert!(
            (x.translation.vector - p).norm() < 1e-4,
            "position off at s = {s}"
        );
    }
    let e = arm.ee_pose(dense.q.last().unwrap());
    assert!(e.rotation.angle_to(&end.rotation) < 1e-5);
}

#[test]
fn joint_limits_are_respected_by_clamping() {
    // position-only task: the planar arm is redundant by one
    let settings = IkSettings {
        task: TaskSpace::Position,
        limit_gain: 0.0,
        ..IkSettings::default()
    };
    let mut arm = Chain::planar();
    let start = arm.ee_pose(&q3());
    let end = moved(&start, [-0.5, -0.3, 0.0], Vector3::zeros());
    let path = CartesianPath::line(&start, &end).unwrap();
    let free = resolve_path(&arm, &path, &q3(), &settings, None).unwrap();
    // the joint that moves farthest without limits, and its extreme value
    let q0 = q3();
    let (joint, extreme) = (0..3)
        .flat_map(|i| free.q.iter().map(move |q| (i, q[i])))
        .max_by(|a, b| (a.1 - q0[a.0]).abs().total_cmp(&(b.1 - q0[b.0]).abs()))
        .unwrap();
    assert!(
        (extreme - q0[joint]).abs() > 0.2,
        "path should move joint {joint} a lot: {extreme}"
    );
    // a limit on that joint halfway to where it would go
    let bound = 0.5 * (extreme + q0[joint]);
    if extreme > q0[joint] {
        arm.upper[joint] = bound;
    } else {
        arm.lower[joint] = bound;
    }
    for gain in [0.0, 1.0] {
        let s = IkSettings {
            limit_gain: gain,
            ..settings.clone()
        };
        let dense = resolve_path(&arm, &path, &q3(), &s, None).unwrap();
        for q in &dense.q {
            for i in 0..3 {
                assert!(
                    q[i] >= arm.lower[i] && q[i] <= arm.upper[i],
                    "joint {i} = {} out of limits",
                    q[i]
                );
            }
        }
        let (ep, _) = tracking_error(&arm, &path, &dense);
        assert!(ep < 1e-4, "tracking {ep:e} m with limit gain {gain}");
        if gain == 0.0 {
            let closest = dense
                .q
                .iter()
                .map(|q| (q[joint] - bound).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                closest < 1e-12,
                "the limit of joint {joint} should be active: {closest:e} from {bound}"
            );
        }
    }
}

#[test]
fn unreachable_path_reports_closest_approach() {
    let arm = Chain::planar(); // reach 1.2 m
    let q = q3();
    let start = arm.ee_pose(&q);
    let p0 = start.translation.vector;
    let target = Vector3::new(1.6, 0.9, 0.0);
    let end = Isometry3::from_parts(Translation3::from(target), start.rotation);
    let path = CartesianPath::line(&start, &end).unwrap();
    let settings = IkSettings {
        task: TaskSpace::Position,
        ..IkSettings::default()
    };
    let err = resolve_path(&arm, &path, &q, &settings, None).unwrap_err();
    // where the line leaves the 1.2 m disc
    let d = target - p0;
    let (a, b, c) = (d.dot(&d), 2.0 * p0.dot(&d), p0.dot(&p0) - 1.44);
    let s_exit = (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    match err {
        PathError::Unreachable {
            fraction,
            reached_fraction,
            position_error,
            q,
            ..
        } => {
            assert!(reached_fraction < fraction && fraction < 1.0);
            assert!(
                fraction > s_exit - 0.05 && fraction < s_exit + 0.02,
                "failed at s = {fraction}, line leaves the workspace at {s_exit}"
            );
            // the reported closest approach is the real error of the reported q
            let real = (path.pose(fraction).translation.vector
                - arm.ee_pose(&q).translation.vector)
                .norm();
            assert!((real - position_error).abs() < 1e-12);
            assert!(position_error > settings.position_tolerance);
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn unreachable_pose_goal_stops_at_the_workspace_boundary() {
    let arm = Chain::planar();
    let target = Isometry3::translation(1.6, 1.2, 0.0); // 2 m from the base
    let settings = IkSettings {
        task: TaskSpace::Position,
        ..IkSettings::default()
    };
    match solve_pose(&arm, &target, &q3(), &settings, None) {
        Err(PathError::Unreachable {
            fraction,
            position_error,
            q,
            ..
        }) => {
            assert_eq!(fraction, 1.0);
            // fully stretched toward the target: 2.0 − 1.2 m away
            assert!(
                (position_error - 0.8).abs() < 1e-3,
                "closest approach {position_error}"
            );
            let reach = arm.ee_pose(&q).translation.vector.norm();
            assert!((reach - 1.2).abs() < 1e-3, "reach {reach}");
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn null_space_objective_moves_away_from_joint_limits() {
    let arm = Chain::seven();
    // start with joint 5 close to its upper limit (170°)
    let mut q0 = q7();
    q0[4] = 2.7;
    let start = arm.ee_pose(&q0);
    let end = moved(&start, [-0.1, 0.1, 0.1], Vector3::zeros());
    let path = CartesianPath::line(&start, &end).unwrap();
    let run = |gain: f64| {
        let s = IkSettings {
            limit_gain: gain,
            ..IkSettings::default()
        };
        let dense = resolve_path(&arm, &path, &q0, &s, None).unwrap();
        let (ep, eo) = tracking_error(&arm, &path, &dense);
        assert!(
            ep < 1e-4 && eo < 1e-4,
            "tracking {ep:e}, {eo:e} with gain {gain}"
        );
        limit_distance(dense.q.last().unwrap(), arm.lower(), arm.upper())
    };
    let without = run(0.0);
    let with = run(IkSettings::default().limit_gain);
    let initial = limit_distance(&q0, arm.lower(), arm.upper());
    assert!(
        with > without + 0.03,
        "limit distance with {with} vs without {without}"
    );
    assert!(with > initial, "with {with} vs initial {initial}");
}

#[test]
fn user_gradient_drives_the_self_motion() {
    let arm = Chain::seven();
    let start = arm.ee_pose(&q7());
    let end = moved(&start, [0.05, 0.1, -0.05], Vector3::zeros());
    let path = CartesianPath::line(&start, &end).unwrap();
    let s = IkSettings {
        limit_gain: 0.0,
        ..IkSettings::default()
    };
    // "increase joint 5" objective (joint 5 takes part in the self-motion here)
    let grad = |q: &DVector<f64>| {
        let mut g = DVector::zeros(q.len());
        g[4] = 1.0;
        g
    };
    let plain = resolve_path(&arm, &path, &q7(), &s, None).unwrap();
    let pushed = resolve_path(&arm, &path, &q7(), &s, Some(&grad)).unwrap();
    let (a, b) = (plain.q.last().unwrap()[4], pushed.q.last().unwrap()[4]);
    assert!(b > a + 0.02, "joint 5: {b} with objective vs {a} without");
    let (ep, eo) = tracking_error(&arm, &path, &pushed);
    assert!(ep < 1e-4 && eo < 1e-4);
}

#[test]
fn decimated_knots_stay_within_tolerance_of_the_dense_solution() {
    let arm = Chain::seven();
    let start = arm.ee_pose(&q7());
    let mid = moved(&start, [0.15, 0.0, -0.05], Vector3::new(0.0, 0.0, 0.3));
    let end = moved(&mid, [0.0, 0.2, 0.1], Vector3::new(0.2, 0.0, 0.0));
    let path = CartesianPath::through(&[start, mid, end], 1.0).unwrap();
    let settings = PathSettings::default();
    let plan = plan_cartesian(&arm, &path, &q7(), &settings, None).unwrap();
    let tol = settings.decimation.tolerance;
    let n = plan.knots.len();
    assert!(
        n >= settings.decimation.min_knots && n <= settings.decimation.max_knots,
        "{n} knots"
    );
    assert!(
        n < plan.dense.len(),
        "no decimation: {n} of {}",
        plan.dense.len()
    );
    assert_eq!(plan.knots.s[0], 0.0);
    assert_eq!(*plan.knots.s.last().unwrap(), 1.0);
    // knots are dense samples, and the corner waypoint is one of them
    for (s, q) in plan.knots.s.iter().zip(&plan.knots.q) {
        let j = plan
            .dense
            .s
            .iter()
            .position(|x| x == s)
            .expect("knot not a dense sample");
        assert_eq!(&plan.dense.q[j], q);
    }
    assert!(plan.knots.s.contains(&path.waypoint_fractions()[1]));
    let dev = max_deviation(&plan.knots, &plan.dense).unwrap();
    assert!(dev <= tol, "deviation {dev:e} > {tol:e}");
    assert_eq!(dev, plan.joint_deviation);
    // a tighter tolerance needs more knots; too few knots is an error
    let tight = DecimationSettings {
        tolerance: tol / 20.0,
        max_knots: 200,
        ..settings.decimation.clone()
    };
    let more = decimate(&plan.dense, path.waypoint_fractions(), &tight).unwrap();
    assert!(more.knots.len() > n, "{} vs {n}", more.knots.len());
    assert!(more.max_deviation <= tol / 20.0);
    let starved = DecimationSettings {
        tolerance: 1e-9,
        min_knots: 4,
        max_knots: 6,
    };
    assert!(matches!(
        decimate(&plan.dense, &[], &starved),
        Err(PathError::DecimationFailed { knots: 6, .. })
    ));
}

#[test]
fn grasp_with_standoff_then_straight_approach() {
    let arm = Chain::seven();
    let q0 = q7();
    let here = arm.ee_pose(&q0);
    // a handle 0.25 m ahead along the current EE z axis, outward normal toward the arm
    let z = here.rotation * Vector3::z();
    let grasp = Isometry3::from_parts(
        Translation3::from(here.translation.vector + z * 0.25 + Vector3::new(0.05, -0.05, 0.0)),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 0.0, 0.3)) * here.rotation,
    );
    let normal = -z;
    let pre = approach_pose(&grasp, 0.1, &normal).unwrap();
    let sol = solve_pose(&arm, &pre, &q0, &IkSettings::default(), None).unwrap();
    assert!(sol.position_error < 1e-5 && sol.orientation_error < 1e-5);
    let x = arm.ee_pose(&sol.q);
    assert!((x.translation.vector - pre.translation.vector).norm() < 1e-5);
    // final approach: along the EE z axis onto the handle
    let line = approach_line(&grasp, 0.1, &normal).unwrap();
    let dense = resolve_path(&arm, &line, &sol.q, &IkSettings::default(), None).unwrap();
    let tip = arm.ee_pose(dense.q.last().unwrap());
    assert!((tip.translation.vector - grasp.translation.vector).norm() < 1e-5);
    let dir = tip.rotation * Vector3::z();
    assert!((dir - z).norm() < 1e-4, "EE z must point toward the handle");
}

#[test]
fn bad_starts_are_rejected() {
    let arm = Chain::seven();
    let start = arm.ee_pose(&q7());
    let end = moved(&start, [0.1, 0.0, 0.0], Vector3::zeros());
    let path = CartesianPath::line(&start, &end).unwrap();
    let s = IkSettings::default();
    let short = DVector::zeros(3);
    assert!(matches!(
        resolve_path(&arm, &path, &short, &s, None),
        Err(PathError::DimensionMismatch {
            what: "q_start",
            expected: 7,
            found: 3
        })
    ));
    let mut out = q7();
    out[1] = 3.0;
    assert!(matches!(
        resolve_path(&arm, &path, &out, &s, None),
        Err(PathError::StartOutsideLimits { joint: 1, .. })
    ));
    let mut off = q7();
    off[0] += 0.3;
    assert!(matches!(
        resolve_path(&arm, &path, &off, &s, None),
        Err(PathError::StartNotOnPath { .. })
    ));
    let bad = IkSettings {
        max_joint_step: -1.0,
        ..IkSettings::default()
    };
    assert!(matches!(
        resolve_path(&arm, &path, &q7(), &bad, None),
        Err(PathError::InvalidSettings {
            field: "ik.max_joint_step",
            ..
        })
    ));
    let wrong_grad = |_: &DVector<f64>| DVector::zeros(2);
    assert!(matches!(
        resolve_path(&arm, &path, &q7(), &s, Some(&wrong_grad)),
        Err(PathError::DimensionMismatch {
            what: "objective gradient",
            ..
        })
    ));
}

#[test]
fn pose_goal_out_of_iterations_is_not_converged() {
    let arm = Chain::seven();
    let here = arm.ee_pose(&q7());
    let target = moved(&here, [0.2, 0.0, 0.0], Vector3::zeros());
    let settings = IkSettings {
        max_iterations: 5,
        ..IkSettings::default()
    };
    match solve_pose(&arm, &target, &q7(), &settings, None) {
        Err(PathError::NotConverged {
            iterations,
            position_error,
            q,
            ..
        }) => {
            assert_eq!(iterations, 5);
            // five clamped steps of 5 mm toward a target 0.2 m away
            assert!(
                (position_error - (0.2 - 5.0 * 0.005)).abs() < 2e-3,
                "{position_error}"
            );
            let real = (arm.ee_pose(&q).translation.vector - target.translation.vector).norm();
            assert!((real - position_error).abs() < 1e-12);
        }
        other => panic!("unexpected {other:?}"),
    }
    // with enough iterations the same goal is reached
    let ok = solve_pose(&arm, &target, &q7(), &IkSettings::default(), None).unwrap();
    assert!(ok.position_error < 1e-5 && ok.orientation_error < 1e-5);
}

#[test]
fn tracks_to_the_edge_of_the_workspace_near_the_stretched_singularity() {
    // radially out to 0.5 mm inside the 1.2 m reach of the planar arm, where the
    // radial singular value goes to zero and the damping is active
    let arm = Chain::planar();
    let q = DVector::from_vec(vec![0.4, 0.5, 0.5]);
    let start = arm.ee_pose(&q);
    let p0 = start.translation.vector;
    let end = Isometry3::from_parts(Translation3::from(p0.normalize() * 1.1995), start.rotation);
    let path = CartesianPath::line(&start, &end).unwrap();
    let settings = IkSettings {
        task: TaskSpace::Position,
        ..IkSettings::default()
    };
    let dense = resolve_path(&arm, &path, &q, &settings, None).unwrap();
    let (ep, _) = tracking_error(&arm, &path, &dense);
    assert!(ep < 1e-4, "tracking {ep:e} m");
    // the end is next to the singularity: the two outer joints nearly straight
    let last = dense.q.last().unwrap();
    assert!(last[1].abs() < 0.08 && last[2].abs() < 0.08, "{last}");
}

#[test]
fn inverted_joint_limits_are_reported_by_joint() {
    let mut arm = Chain::planar();
    arm.lower[2] = 1.0;
    arm.upper[2] = -1.0;
    let start = arm.ee_pose(&q3());
    let target = moved(&start, [0.01, 0.0, 0.0], Vector3::zeros());
    assert!(matches!(
        solve_pose(&arm, &target, &q3(), &IkSettings::default(), None),
        Err(PathError::InvalidLimits { joint: 2, .. })
    ));
}

#[test]
fn space_arm_scale_line_with_defaults_is_tracked_and_deterministic() {
    let arm = Chain::space();
    let q0 = DVector::from_vec(vec![0.1, 0.5, 0.2, 1.2, -0.3, 0.7, 0.2]);
    let start = arm.ee_pose(&q0);
    let end = moved(&start, [0.6, -0.5, 0.4], Vector3::new(0.0, 0.2, 0.3));
    let path = CartesianPath::line(&start, &end).unwrap();
    let plan = plan_cartesian(&arm, &path, &q0, &PathSettings::default(), None).unwrap();
    let (ep, eo) = tracking_error(&arm, &path, &plan.dense);
    assert!(ep < 1e-4 && eo < 1e-4, "{ep:e} m, {eo:e} rad");
    assert!(plan.knots.len() <= PathSettings::default().decimation.max_knots);
    // a joint tolerance of 1e-4 rad on 4 m links keeps the EE within about a millimetre
    assert!(
        plan.position_deviation < 2e-3,
        "{:e} m",
        plan.position_deviation
    );
    let again = plan_cartesian(&arm, &path, &q0, &PathSettings::default(), None).unwrap();
    assert_eq!(plan, again);
}
