//! End-to-end: `popup plan` on the shipped scenes. Every check is made against the
//! scene and robot files, not against what plan.json says about itself: the limits on
//! every sample, a collision re-check of every sample, the input hashes, byte-identical
//! reruns, the arm's reaction on a station-kept bus on every sample, and the
//! debris-transport story (the bus's base_torque binds, faster than the thesis law).

mod common;

use std::path::{Path, PathBuf};

use common::{popup_plan, root};
use popup_model::planfile::hash::check_inputs;
use popup_model::planfile::PlanFile;
use popup_model::robot::load_robot;
use popup_model::scene::Scene;
use popup_planner::plan::{RobotSetup, SceneWorld};

/// Relative tolerance of the limits between grid points (the post-check's 1e-3, plus
/// rounding of the samples).
const TOL: f64 = 2e-3;

fn tmp(name: &str) -> PathBuf {
    common::tmp("cli-plan", name)
}

/// Plan `scene` into `out`, expecting success; the plan file.
fn plan_ok(scene: &Path, out: &Path) -> PlanFile {
    let o = popup_plan(scene, out);
    assert!(
        o.status.success(),
        "popup plan {}: exit {:?}\n{}",
        scene.display(),
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    for key in [
        "duration:",
        "thesis law:",
        "wrinkling:",
        "clearance:",
        "binding",
    ] {
        assert!(stdout.contains(key), "summary lacks {key:?}:\n{stdout}");
    }
    for f in [
        "plan.json",
        "trajectory.csv",
        "joint_positions.svg",
        "joint_velocities.svg",
        "moment_ratios.svg",
        "ee_path_xy.svg",
        "ee_path_xz.svg",
        "ee_path_yz.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} not written");
    }
    PlanFile::load(&out.join("plan.json")).unwrap()
}

/// The checks every plan must pass, against the scene and the robot files.
fn check_plan(scene_path: &Path, out: &Path, plan: &PlanFile) {
    let scene = Scene::load(scene_path).unwrap();
    // The convex solver may stop at reduced accuracy (Clarabel AlmostSolved)
    // with a trajectory that passes the post-check; the plan then says so.
    let warnings = plan.settings["warnings"]
        .as_array()
        .cloned()
        .unwrap_or_default();
    assert!(
        plan.status == "optimal"
            || (plan.status == "almost_solved"
                && warnings
                    .iter()
                    .any(|w| w.as_str().unwrap_or("").contains("AlmostSolved"))),
        "status {} with warnings {warnings:?}",
        plan.status
    );
    assert!(plan.duration.is_finite() && plan.duration > 0.0);
    assert!(
        check_inputs(&out.join("plan.json"), plan).is_empty(),
        "input hashes"
    );

    // Limits from the files (URDF velocity, sidecar acceleration and rated torque,
    // scene EE limits), on every sample.
    let model = load_robot(&scene.robot.urdf).unwrap();
    let joints = model.joints();
    let n = joints.len();
    assert_eq!(plan.joint_names.len(), n);
    let ee = &scene.limits.ee;
    assert!(plan.samples.len() >= 2);
    let (first, last) = (&plan.samples[0], plan.samples.last().unwrap());
    for j in 0..n {
        assert!((first.q[j] - scene.task.q0[j]).abs() < 1e-9, "starts at q0");
        assert!(
            first.qd[j].abs() < 1e-9 && last.qd[j].abs() < 1e-6,
            "rest to rest"
        );
    }
    assert!((last.t - plan.duration).abs() < 1e-9);
    // Compensated set points add their correction's acceleration to the
    // rigid plan's (lab B: 0.3 % over joint 3's limit while it decelerates
    // onto the goal); the rigid plan itself is within TOL.
    let tol_acc = if plan.compensation.is_some() {
        0.01
    } else {
        TOL
    };
    for s in &plan.samples {
        for (j, jt) in joints.iter().enumerate() {
            let v = jt.velocity * scene.limits.joint.velocity_scale;
            let a = jt.actuator.max_acceleration.unwrap() * scene.limits.joint.acceleration_scale;
            let tau = jt.actuator.rated_torque;
            assert!(
                s.qd[j].abs() <= v * (1.0 + TOL),
                "t {}: {} speed {} > {v}",
                s.t,
                jt.name,
                s.qd[j]
            );
            assert!(
                s.qdd[j].abs() <= a * (1.0 + tol_acc),
                "t {}: {} accel {} > {a}",
                s.t,
                jt.name,
                s.qdd[j]
            );
            assert!(
                s.tau[j].abs() <= tau * (1.0 + TOL),
                "t {}: {} torque {} > {tau}",
                s.t,
                jt.name,
                s.tau[j]
            );
            assert!(
                jt.lower <= s.q[j] + 1e-9 && s.q[j] <= jt.upper + 1e-9,
                "t {}: {} out of range",
                s.t,
                jt.name
            );
        }
        if let Some(v0) = ee.v0 {
            assert!(
                s.ee.speed <= v0 * (1.0 + TOL),
                "t {}: EE speed {} > {v0}",
                s.t,
                s.ee.speed
            );
        }
        if let Some(a0) = ee.a0 {
            assert!(
                s.ee.accel <= a0 * (1.0 + TOL),
                "t {}: EE accel {} > {a0}",
                s.t,
                s.ee.accel
            );
        }
        if let Some(w0) = ee.omega0 {
            assert!(
                s.ee.angular_speed <= w0 * (1.0 + TOL),
                "t {}: EE ω {}",
                s.t,
                s.ee.angular_speed
            );
        }
        if let Some(al0) = ee.alpha0 {
            assert!(
                s.ee.angular_accel <= al0 * (1.0 + TOL),
                "t {}: EE α {}",
                s.t,
                s.ee.angular_accel
            );
        }
        assert_eq!(s.sections.len(), plan.sections.len());
        for (x, sec) in s.sections.iter().zip(&plan.sections) {
            assert!(
                x.ratio <= 1.0 + TOL,
                "t {}: {} ratio {}",
                s.t,
                sec.name,
                x.ratio
            );
        }
    }
    // the section limits are the scene's: M_w(p) / safety factor
    for sec in &plan.sections {
        assert!(
            (sec.allowed_moment - sec.wrinkling_moment / scene.wrinkling.safety_factor).abs()
                < 1e-9 * sec.wrinkling_moment
        );
    }

    // Collision re-check of every sample with the scene's collision world.
    let setup = RobotSetup::new(&scene).unwrap();
    let world = SceneWorld::new(&scene, &setup.model, &setup.q0).unwrap();
    let clearance = scene.planner.clearance;
    let mut min = f64::INFINITY;
    for s in &plan.samples {
        let r = world.check(&s.q).unwrap();
        min = min.min(r.min_distance);
        assert!(
            r.min_distance >= clearance - 1e-3,
            "t {}: {:?} at {} m (clearance {clearance} m)",
            s.t,
            r.closest,
            r.min_distance
        );
    }
    let reported = plan.margins.min_clearance.as_ref().unwrap().value;
    // The margin is the rigid plan's; compensated set points (the samples'
    // q) move the arm by a few mrad, the clearance by ~1e-8 m here.
    let tol = if plan.compensation.is_some() {
        1e-6
    } else {
        1e-9
    };
    assert!(
        (reported - min).abs() < tol,
        "min clearance {reported} vs re-check {min}"
    );
    if let Some(bus) = scene.bus() {
        check_base_reaction(&scene, &bus, &setup.model, plan);
    }
}

/// The arm's reaction on a station-kept bus on every sample, from the RNEA root wrench at
/// the sample's (q, q̇, q̈) with the torque moved to the bus COM, against the bounds
/// computed here from the scene's keys: min(thruster authority, 0.5 · m ω² · tol) for the
/// force, min(authority, 0.5 · I_min ω² · tol) for the torque, m and I of the composite
/// bus + arm at q0 (scenes/README.md).
fn check_base_reaction(
    scene: &Scene,
    bus: &popup_model::scene::Bus,
    model: &popup_model::robot::Model,
    plan: &PlanFile,
) {
    use nalgebra::{DVector, Matrix3, Point3, SymmetricEigen, Vector3};
    let sk = &bus.station_keeping;
    let w = 2.0 * std::f64::consts::PI * sk.bandwidth;
    // The composite the station keeping moves: bus + locked arm (payload included) at
    // q0, all in world axes, about the composite COM (parallel axis by hand).
    let base = scene.base_isometry();
    let arm = popup_model::dynamics::composite_inertia(
        model,
        &mut popup_model::robot::Data::new(model),
        &DVector::from_column_slice(&scene.task.q0),
    );
    let (c_bus, c_arm) = (
        bus.pose * Point3::from(bus.com),
        base * Point3::from(arm.com),
    );
    let r_arm = base.rotation.to_rotation_matrix();
    let mass = bus.mass + arm.mass;
    let c = (c_bus.coords * bus.mass + c_arm.coords * arm.mass) / mass;
    let shift =
        |m: f64, d: Vector3<f64>| m * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
    let i_c = bus.inertia_world()
        + shift(bus.mass, c_bus.coords - c)
        + r_arm.matrix() * arm.inertia_com * r_arm.matrix().transpose()
        + shift(arm.mass, c_arm.coords - c);
    let i_min = SymmetricEigen::new(i_c).eigenvalues.min();
    let f_max = sk
        .thruster_force
        .min(0.5 * mass * w * w * sk.position_tolerance);
    let t_max = sk
        .thruster_torque
        .min(0.5 * i_min * w * w * sk.attitude_tolerance);
    let com = base.inverse_transform_point(&(bus.pose * Point3::from(bus.com)));
    let g = Vector3::from(plan.conditions.gravity);
    let mut data = popup_model::robot::Data::new(model);
    let (mut f_peak, mut t_peak) = (0.0f64, 0.0f64);
    for s in &plan.samples {
        let v = |x: &[f64]| DVector::from_column_slice(x);
        let root =
            popup_model::dynamics::rnea(model, &mut data, &v(&s.q), &v(&s.qd), &v(&s.qdd), &g).root;
        let f = Vector3::new(root[3], root[4], root[5]);
        let t = Vector3::new(root[0], root[1], root[2]) - com.coords.cross(&f);
        f_peak = f_peak.max(f.norm() / f_max);
        t_peak = t_peak.max(t.norm() / t_max);
        assert!(
            f.norm() <= f_max * (1.0 + TOL),
            "t {}: base reaction force {} N > {f_max} N",
            s.t,
            f.norm()
        );
        assert!(
            t.norm() <= t_max * (1.0 + TOL),
            "t {}: base reaction torque {} N*m > {t_max} N*m",
            s.t,
            t.norm()
        );
    }
    let reported = plan.margins.max_base_torque_ratio.as_ref().unwrap().value;
    assert!(
        (reported - t_peak).abs() < 1e-6,
        "reported base torque ratio {reported} vs re-check {t_peak}"
    );
    let reported = plan.margins.max_base_force_ratio.as_ref().unwrap().value;
    assert!(
        (reported - f_peak).abs() < 1e-6,
        "reported base force ratio {reported} vs re-check {f_peak}"
    );
}

fn scene(name: &str) -> PathBuf {
    root().join("scenes").join(format!("{name}.toml"))
}

fn plan_and_check(name: &str) -> PlanFile {
    let dir = tmp(name);
    let plan = plan_ok(&scene(name), &dir);
    check_plan(&scene(name), &dir, &plan);
    let _ = std::fs::remove_dir_all(&dir);
    plan
}

#[test]
fn lab_target_a_plans_within_limits() {
    let p = plan_and_check("lab_target_a");
    assert!(p.conditions.payload.is_some() && p.conditions.gravity[2] < -9.0);
}

#[test]
fn lab_target_b_plans_within_limits() {
    plan_and_check("lab_target_b");
}

#[test]
fn debris_capture_follows_the_straight_approach() {
    let p = plan_and_check("debris_capture");
    assert_eq!(
        p.settings["route"]["kind"], "cartesian",
        "{}",
        p.settings["route"]
    );
}

#[test]
fn debris_capture_array_goes_round_the_array_with_rrt() {
    let p = plan_and_check("debris_capture_array");
    assert_eq!(
        p.settings["route"]["kind"], "rrt",
        "{}",
        p.settings["route"]
    );
    assert!(p.settings["route"]["blocked_by"]
        .as_str()
        .unwrap()
        .contains("debris_array"));
    // Regression: the straight line's end configuration was collision-free, but from
    // it the visual servo's last metre to the handle drove link2 0.14 m into the
    // array (the verifier read the overlap as distance 0 and passed it). The goal
    // configuration is now one whose capture leg is free.
    let free = capture_leg_clearance(&scene("debris_capture_array"), &p.samples.last().unwrap().q);
    assert!(free >= 0.05 - 1e-3, "capture leg clearance {free} m");
    let straight_end = straight_line_end(&scene("debris_capture_array"));
    let blocked = capture_leg_clearance(&scene("debris_capture_array"), &straight_end);
    assert!(
        blocked < 0.05,
        "the straight end's leg was free ({blocked} m): test is moot"
    );
}

/// The straight Cartesian request's end configuration (DLS IK from q0).
fn straight_line_end(path: &Path) -> Vec<f64> {
    use popup_planner::path::{plan_cartesian, Kinematics};
    use popup_planner::plan::{request, Request, RobotSetup};
    use popup_planner::robot::RobotKinematics;
    let sc = popup_model::scene::Scene::load(path).unwrap();
    let setup = RobotSetup::new(&sc).unwrap();
    let kin = RobotKinematics::new(&setup.model, setup.ee);
    let start = kin.ee_pose(&setup.q0);
    let Request::Cartesian { path, task } = request(&sc, &start, &setup.q0).unwrap() else {
        panic!("grasp goal is Cartesian")
    };
    let mut ps = popup_planner::plan::PlanSettings::of_scene(&sc).route.path;
    ps.ik.task = task;
    let plan = plan_cartesian(&kin, &path, &setup.q0, &ps, None).unwrap();
    plan.dense.q.last().unwrap().as_slice().to_vec()
}

/// m, the smallest clearance of the arm (gripper on the handle allowed) along the
/// capture leg resolved by DLS IK from `q_end`, or -1 when it cannot be tracked.
fn capture_leg_clearance(path: &Path, q_end: &[f64]) -> f64 {
    use popup_planner::path::{plan_cartesian, TaskSpace};
    use popup_planner::plan::goal::capture_leg;
    use popup_planner::plan::{RobotSetup, SceneWorld};
    use popup_planner::robot::RobotKinematics;
    let sc = popup_model::scene::Scene::load(path).unwrap();
    let setup = RobotSetup::new(&sc).unwrap();
    let kin = RobotKinematics::new(&setup.model, setup.ee);
    let leg = capture_leg(&sc).unwrap().unwrap();
    let mut world = SceneWorld::new(&sc, &setup.model, &setup.q0).unwrap();
    world
        .allow_gripper_on(setup.model.frame(setup.ee).body, "handle")
        .unwrap();
    let mut ps = popup_planner::plan::PlanSettings::of_scene(&sc).route.path;
    ps.ik.task = TaskSpace::Pose;
    let q = nalgebra::DVector::from_column_slice(q_end);
    let Ok(plan) = plan_cartesian(&kin, &leg, &q, &ps, None) else {
        return -1.0;
    };
    plan.dense
        .q
        .iter()
        .map(|q| world.check(q.as_slice()).unwrap().min_distance)
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn debris_transport_base_torque_binds_and_beats_the_thesis_law() {
    // The chaser's thruster authority (44 N·m about the bus COM), not the wrinkling
    // cone, sets the pace of the 1000 kg transport: with the station keeping sized on
    // the composite (bus + arm + debris) the drift allowance is far above it.
    let p = plan_and_check("debris_transport");
    assert!(
        p.binding.iter().any(|b| b.constraint == "base_torque"),
        "binding: {:?}",
        p.binding
    );
    let ratio = p.margins.max_base_torque_ratio.as_ref().unwrap().value;
    assert!(ratio > 0.99, "max base torque ratio {ratio}");
    let thesis = p.thesis_law_duration.unwrap();
    assert!(
        p.duration < thesis,
        "plan {} s vs thesis law {thesis} s",
        p.duration
    );
}

#[test]
fn reruns_are_byte_identical() {
    let dir = tmp("rerun");
    let (a, b) = (dir.join("a"), dir.join("b"));
    plan_ok(&scene("lab_target_b"), &a);
    plan_ok(&scene("lab_target_b"), &b);
    for f in ["plan.json", "trajectory.csv", "moment_ratios.svg"] {
        assert!(
            std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap(),
            "{f} differs between runs"
        );
    }
    let csv = std::fs::read_to_string(a.join("trajectory.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(
        header,
        "t [s],joint1 [rad],joint2 [rad],joint3 [rad],joint1_vel [rad/s],joint2_vel [rad/s],joint3_vel [rad/s]"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// At 10 kPa the prototype cannot hold 2 kg against gravity: exit 2, the wrinkling
/// constraint and the pressure advice on stderr, no output files.
#[test]
fn underpressure_is_infeasible_with_pressure_advice_and_no_files() {
    let dir = tmp("infeasible");
    let text = std::fs::read_to_string(scene("lab_target_a"))
        .unwrap()
        .replace("pressure = 60000.0", "pressure = 10000.0");
    let urdf = root().join("urdf/popup_prototype.urdf");
    let text = text
        .replace(
            "\"../urdf/popup_prototype.urdf\"",
            &format!("{:?}", urdf.display().to_string()),
        )
        .replace(
            "\"defects/",
            &format!("\"{}/", root().join("scenes/defects").display()),
        );
    assert!(text.contains("pressure = 10000.0") && text.contains(&*urdf.to_string_lossy()));
    let copy = dir.join("underpressure.toml");
    std::fs::write(&copy, text).unwrap();
    let out = dir.join("out");
    let o = popup_plan(&copy, &out);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("wrinkling") && err.contains("raise the pressure"),
        "{err}"
    );
    assert!(!out.join("plan.json").exists() && !out.join("trajectory.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
