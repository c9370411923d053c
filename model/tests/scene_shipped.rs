//! The shipped scenes load, validate and say what the thesis says.

use std::path::PathBuf;

use nalgebra::{Point3, Vector3};
use popup_model::scene::{
    BodyRole, FormulationName, Goal, GoalFrame, PayloadPhase, Scene, ShapeSpec, SolverName,
};

fn scene_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../scenes")
        .join(name)
}

fn load(name: &str) -> Scene {
    match Scene::load(scene_path(name)) {
        Ok(s) => s,
        Err(e) => panic!("{name} does not load:\n{e}"),
    }
}

const SHIPPED: [&str; 5] = [
    "lab_target_a.toml",
    "lab_target_b.toml",
    "debris_capture.toml",
    "debris_capture_array.toml",
    "debris_transport.toml",
];

#[test]
fn every_shipped_scene_loads_and_resolves_the_urdf_beside_the_scenes_dir() {
    for name in SHIPPED {
        let s = load(name);
        let urdf_dir = scene_path(name).parent().unwrap().join("../urdf");
        assert_eq!(s.robot.urdf.parent().unwrap(), urdf_dir, "{name}");
        assert_eq!(s.robot.sidecar().extension().unwrap(), "toml");
        assert_eq!(s.robot.sidecar().file_stem(), s.robot.urdf.file_stem());
        assert!(
            s.name.len() > 3 && name.starts_with(&s.name),
            "{name}: name {}",
            s.name
        );
    }
}

#[test]
fn lab_scenes_match_sec_4_2() {
    for (name, target) in [
        ("lab_target_a.toml", [-0.8, 0.8, 0.4]),
        ("lab_target_b.toml", [-0.8, 0.8, 1.0]),
    ] {
        let s = load(name);
        assert_eq!(
            s.robot.urdf.file_name().unwrap(),
            "popup_prototype.urdf",
            "{name}"
        );
        assert_eq!(s.environment.gravity, [0.0, 0.0, -9.81]);
        assert_eq!(s.inflation.as_ref().unwrap().pressure, 60_000.0);
        assert_eq!(s.inflation.as_ref().unwrap().pressure_of("link2"), 60_000.0);
        let deg: Vec<f64> = s.task.q0.iter().map(|q| q.to_degrees()).collect();
        for (d, e) in deg.iter().zip([0.0, 60.0, -120.0]) {
            assert!((d - e).abs() < 1e-9, "{name}: q0 {deg:?}");
        }
        match &s.task.goal {
            Goal::Position { xyz, frame } => {
                assert_eq!(*xyz, target);
                assert_eq!(*frame, GoalFrame::Base);
                // base = world in the lab scenes
                let w = s.world_from(*frame) * nalgebra::Point3::from(*xyz);
                assert_eq!(w.coords.as_slice(), &target);
            }
            g => panic!("{name}: goal {g:?}"),
        }
        let p = s.payload.as_ref().expect("2 kg payload");
        assert_eq!(p.mass, 2.0);
        assert_eq!(p.held_from, PayloadPhase::Start);
        assert_eq!(s.limits.ee.v0, Some(0.1));
        assert_eq!(s.limits.ee.a0, Some(0.05));
        assert_eq!(s.wrinkling.formulation, FormulationName::Wielgosz);
        assert_eq!(s.planner.solver, SolverName::Auto);
    }
}

#[test]
fn debris_capture_uses_thesis_limits_and_ends_in_front_of_the_handle() {
    let s = load("debris_capture.toml");
    assert_eq!(s.robot.urdf.file_name().unwrap(), "popup_space7.urdf");
    assert_eq!(s.environment.gravity, [0.0; 3]);
    assert_eq!(s.inflation.as_ref().unwrap().pressure, 50_000.0);
    assert_eq!(s.task.q0.len(), 7);
    let e = &s.limits.ee;
    assert_eq!(
        (e.a0, e.v0, e.alpha0, e.omega0),
        (Some(0.001), Some(0.01), Some(0.001), Some(0.01))
    );
    assert!(s.payload.is_none());
    let (grasp, pre) = s.task.goal.grasp_poses(&s.bodies).expect("grasp goal");
    // the handle faces the chaser: approach along +x world, handover standoff 1.0 m
    let z_ee = grasp.rotation * Vector3::z();
    assert!((z_ee - Vector3::x()).norm() < 1e-12, "EE z at grasp {z_ee}");
    assert!((grasp.translation.vector - Vector3::new(4.65, 0.0, 4.0)).norm() < 1e-12);
    assert!((pre.translation.vector - Vector3::new(3.65, 0.0, 4.0)).norm() < 1e-12);
    // the camera looks along EE z at the handle from 1.0 m: the bar (along the
    // grasp frame y, i.e. camera y) inside the 45 deg vertical field of view
    let Goal::Grasp {
        camera: Some(cam), ..
    } = &s.task.goal
    else {
        panic!("camera expected")
    };
    let half_bar = 0.2_f64; // m, half the handle length
    assert!((half_bar / 1.0f64).atan() < cam.fov_y / 2.0);
    assert!(cam.max_range > 1.0);
    // the pre-grasp point is outside every body (with the planner clearance)
    for b in &s.bodies {
        let local = b.pose.to_isometry().inverse() * Point3::from(pre.translation.vector);
        if let ShapeSpec::Box { size } = b.shape {
            let outside = (0..3).any(|i| local[i].abs() > size[i] / 2.0 + s.planner.clearance);
            assert!(outside, "pre-grasp inside {}", b.name);
        }
    }
}

/// Does the segment p0-p1 cross the (axis-aligned in its frame) box of `size`?
fn segment_hits_box(p0: Point3<f64>, p1: Point3<f64>, size: [f64; 3]) -> bool {
    (0..=1000).any(|i| {
        let t = i as f64 / 1000.0;
        let p = p0 + (p1 - p0) * t;
        (0..3).all(|k| p[k].abs() <= size[k] / 2.0)
    })
}

#[test]
fn debris_capture_array_puts_a_solar_array_across_the_straight_approach() {
    let s = load("debris_capture_array.toml");
    let plain = load("debris_capture.toml");
    assert_eq!(s.task, plain.task);
    let array = s
        .bodies
        .iter()
        .find(|b| b.name == "debris_array")
        .expect("debris_array");
    assert_eq!(array.role, BodyRole::SolarArray);
    let ShapeSpec::Box { size } = array.shape else {
        panic!("box expected")
    };
    // documented EE start (IK of q0 on the real layout) and the pre-grasp point
    let (_, pre) = s.task.goal.grasp_poses(&s.bodies).unwrap();
    let inv = array.pose.to_isometry().inverse();
    let start = inv * Point3::new(2.98, 0.0, 5.67);
    let goal = inv * Point3::from(pre.translation.vector);
    assert!(segment_hits_box(start, goal, size));
    // ... and the same approach is free in the plain capture scene
    for b in &plain.bodies {
        let ShapeSpec::Box { size } = b.shape else {
            continue;
        };
        let inv = b.pose.to_isometry().inverse();
        let (a, c) = (
            inv * Point3::new(2.98, 0.0, 5.67),
            inv * Point3::from(pre.translation.vector),
        );
        assert!(!segment_hits_box(a, c, size), "{} blocks", b.name);
    }
    // the array is the thinnest body
    let thinnest = s
        .bodies
        .iter()
        .filter_map(|b| b.shape.thickness().map(|t| (t, &b.name)))
        .fold(
            (f64::INFINITY, &s.name),
            |a, b| if b.0 < a.0 { b } else { a },
        );
    assert_eq!(thinnest.1, "debris_array");
}

#[test]
fn debris_transport_carries_1000_kg_with_wrinkling_binding_margin() {
    let s = load("debris_transport.toml");
    let p = s.payload.as_ref().expect("payload");
    assert_eq!(p.mass, 1000.0);
    assert_eq!(p.held_from, PayloadPhase::Start);
    let carried: Vec<&str> = p.carried_bodies.iter().map(String::as_str).collect();
    assert_eq!(carried, ["debris", "handle"]);
    let statics: Vec<&str> = s.static_bodies().map(|b| b.name.as_str()).collect();
    assert!(!statics.contains(&"debris") && statics.contains(&"chaser_bus"));
    let moving: Vec<&str> = s.carried_bodies().map(|b| b.name.as_str()).collect();
    assert_eq!(moving, ["debris", "handle"]);
    // no linear EE limits: the wrinkling cone alone protects the links (and sets the pace)
    assert_eq!((s.limits.ee.v0, s.limits.ee.a0), (None, None));
    // goal orientation equals the grasp orientation (pure translation of the debris)
    let Goal::Pose { pose, .. } = &s.task.goal else {
        panic!("pose goal")
    };
    let r = pose.to_isometry().rotation;
    assert!((r * Vector3::z() - Vector3::x()).norm() < 1e-12);
    assert!((r * Vector3::x() + Vector3::z()).norm() < 1e-12);
}

#[test]
fn the_reference_block_of_scenes_readme_is_a_valid_scene() {
    let readme = std::fs::read_to_string(scene_path("README.md")).unwrap();
    let start = readme.find("```toml\n").expect("toml block") + "```toml\n".len();
    let len = readme[start..].find("```").unwrap();
    let block = &readme[start..start + len];
    let s = match Scene::parse(block, &scene_path("README.md")) {
        Ok(s) => s,
        Err(e) => panic!("README reference block:\n{e}"),
    };
    assert_eq!(s.limits.joint.overrides.len(), 1);
    assert_eq!(s.limits.pseudo_jerk, Some(5.0));
    assert_eq!(s.inflation.as_ref().unwrap().pressure_of("link1"), 55000.0);
    assert_eq!(s.inflation.as_ref().unwrap().pressure_of("link2"), 50000.0);
}

#[test]
fn debris_scenes_state_their_bus_explicitly() {
    for name in [
        "debris_capture.toml",
        "debris_capture_array.toml",
        "debris_transport.toml",
    ] {
        let s = load(name);
        let bus = s.bus().unwrap_or_else(|| panic!("{name}: no bus"));
        assert_eq!(bus.name, "chaser_bus");
        assert_eq!(bus.mass, 1500.0, "{name}");
        let sk = &bus.station_keeping;
        // the one number the thesis gives: tau_s = 50 ms (Sec. 4.3.2)
        assert_eq!(sk.thruster_lag, 0.05, "{name}");
        assert!((sk.attitude_tolerance - 2f64.to_radians()).abs() < 1e-12);
    }
    // the lab scenes are fixed-base
    assert!(load("lab_target_a.toml").bus().is_none());
}

/// The `[deployment]` lines of the README's reference block (commented out there: the block
/// has per-link pressures) parse with strict keys and are the defaults they claim.
#[test]
fn the_readme_deployment_reference_is_the_defaults() {
    use popup_model::scene::DeploymentSpec;
    let readme = std::fs::read_to_string(scene_path("README.md")).unwrap();
    let start = readme.find("# [deployment]").expect("deployment block");
    let len = readme[start..].find("```").unwrap();
    let text: String = readme[start..start + len]
        .lines()
        .map(|l| l.strip_prefix("# ").unwrap_or(l))
        .map(|l| format!("{l}\n"))
        .collect();
    let table: toml::Table = toml::from_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let spec: DeploymentSpec = table["deployment"].clone().try_into().unwrap();
    let mut expected = DeploymentSpec::default();
    expected.pneumatic.regulator.pressure = Some(60000.0);
    assert_eq!(spec.sequence, expected.sequence);
    assert_eq!(spec.gas, expected.gas);
    assert_eq!(spec.mission, expected.mission);
    assert_eq!(spec.pneumatic, expected.pneumatic);
    assert!((spec.unroll_angle - expected.unroll_angle).abs() < 1e-4);
}
