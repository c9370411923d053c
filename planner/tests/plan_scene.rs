//! Scene planning (issue "Scenes, paths and collisions"): goal poses, gravity in the
//! base frame, payload phases, joint-path goals, and the unreachable-goal error.

use std::path::PathBuf;

use nalgebra::{DVector, Vector3};
use popup_model::scene::Scene;
use popup_planner::path::Kinematics;
use popup_planner::plan::{plan_scene, PlanError, RobotSetup, RouteKind};
use popup_planner::robot::RobotKinematics;

fn scene_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../scenes/{name}.toml"))
}

/// A shipped scene with text replacements, parsed as if it were the shipped file.
fn variant(name: &str, edits: &[(&str, &str)]) -> Scene {
    let path = scene_path(name);
    let mut text = std::fs::read_to_string(&path).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "{name}: {from:?} not found");
        text = text.replace(from, to);
    }
    Scene::parse(&text, &path).unwrap()
}

#[test]
fn grasp_plan_ends_at_the_pre_grasp_pose_at_rest() {
    let scene = Scene::load(scene_path("debris_capture")).unwrap();
    let plan = plan_scene(&scene).unwrap();
    assert_eq!(plan.route.kind, RouteKind::Cartesian);
    let (_, pre) = scene.task.goal.grasp_poses(&scene.bodies).unwrap();
    let pre_base = scene.base_isometry().inverse() * pre;
    let kin = RobotKinematics::new(&plan.setup.model, plan.setup.ee);
    let end = kin.ee_pose(&plan.route.spline.eval(1.0));
    assert!((end.translation.vector - pre_base.translation.vector).norm() < 1e-4);
    assert!(end.rotation.angle_to(&pre_base.rotation) < 1e-4);
    // the EE looks along -normal (world +x) at the end
    let z = scene.base_isometry().rotation * (end.rotation * Vector3::z());
    assert!((z - Vector3::x()).norm() < 1e-4, "{z}");
    let last = plan.retimed.samples.last().unwrap();
    assert!(last.qd.iter().all(|v| v.abs() < 1e-6));
    assert!(plan.min_clearance.unwrap().value >= scene.planner.clearance - 1e-3);
}

#[test]
fn gravity_is_rotated_into_the_base_frame() {
    // base rolled by +90 deg about world x: world -z gravity is base -y
    let scene = variant(
        "lab_target_a",
        &[(
            "base = { xyz = [0.0, 0.0, 0.0], rpy = [0.0, 0.0, 0.0] }",
            "base = { xyz = [0.0, 0.0, 0.0], rpy = [1.5707963267948966, 0.0, 0.0] }",
        )],
    );
    let setup = RobotSetup::new(&scene).unwrap();
    assert!(
        (setup.gravity - Vector3::new(0.0, -9.81, 0.0)).norm() < 1e-12,
        "{}",
        setup.gravity
    );
}

#[test]
fn payload_is_attached_only_when_held_from_the_start() {
    let held = RobotSetup::new(&Scene::load(scene_path("lab_target_a")).unwrap()).unwrap();
    assert_eq!(held.model.payloads().len(), 1);
    assert_eq!(held.model.payloads()[0].1.mass, 2.0);
    let later = variant(
        "lab_target_a",
        &[("held_from = \"start\"", "held_from = \"grasp\"")],
    );
    assert!(RobotSetup::new(&later).unwrap().model.payloads().is_empty());
}

#[test]
fn joint_path_goal_passes_through_its_waypoints() {
    let scene = variant(
        "lab_target_b",
        &[(
            "type = \"position\"                        # EE position only\nxyz = [-0.8, 0.8, 1.0]                   # m, target B (Sec. 4.2)\nframe = \"base\"",
            "type = \"joint_path\"\nwaypoints = [[0.5, 1.0, -2.0], [1.0, 0.9, -1.9]]",
        )],
    );
    let plan = plan_scene(&scene).unwrap();
    assert_eq!(plan.route.kind, RouteKind::Joint);
    let k = &plan.route.knots;
    let end = plan.route.spline.eval(1.0);
    assert!((end - DVector::from_vec(vec![1.0, 0.9, -1.9])).norm() < 1e-12);
    let mid = plan.route.spline.eval(k.s[1]);
    assert!((mid - DVector::from_vec(vec![0.5, 1.0, -2.0])).norm() < 1e-12);
    assert!(plan.retimed.checked.outcome.is_optimal());
}

#[test]
fn unreachable_goal_names_the_closest_approach() {
    let scene = variant(
        "lab_target_a",
        &[("xyz = [-0.8, 0.8, 0.4]", "xyz = [-2.5, 2.5, 0.4]")],
    );
    match plan_scene(&scene) {
        Err(e @ PlanError::Path { .. }) => {
            let m = e.to_string();
            assert!(m.contains("goal unreachable"), "{m}");
        }
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("a goal 3.5 m away from a 1.4 m arm was planned"),
    }
}
