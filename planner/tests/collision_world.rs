//! Collision world: distances against closed forms, pair filtering, motion checks.

use std::path::PathBuf;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use popup_model::scene::{Scene, ShapeSpec};
use popup_planner::collision::{CollisionWorld, Shape};

fn at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::translation(x, y, z)
}

fn unit_box() -> Shape {
    Shape::Box {
        size: [1.0, 1.0, 1.0],
    }
}

/// One robot "link" 0 carrying `shape` at its origin.
fn world_with_link(shape: &Shape, clearance: f64) -> CollisionWorld {
    let mut w = CollisionWorld::new(clearance).unwrap();
    w.add_link_shape(0, "link0", shape, Isometry3::identity())
        .unwrap();
    w
}

#[test]
fn boxes_and_spheres_at_known_distances() {
    let mut w = world_with_link(&unit_box(), 0.0);
    w.add_static("box_x3", &unit_box(), at(3.0, 0.0, 0.0))
        .unwrap();
    w.add_static("ball_z4", &Shape::Sphere { radius: 0.5 }, at(0.0, 0.0, 4.0))
        .unwrap();
    let r = w.check(&[Isometry3::identity()]).unwrap();
    assert!((r.min_distance - 2.0).abs() < 1e-9, "{r:?}");
    let pair = r.closest.unwrap();
    assert_eq!((pair.a.as_str(), pair.b.as_str()), ("link0", "box_x3"));
    assert!(!r.in_collision);
    // move the link up by 2 m: the ball is now 1.0 away, the box's edge farther
    let r = w.check(&[at(0.0, 0.0, 2.0)]).unwrap();
    assert!((r.min_distance - 1.0).abs() < 1e-9, "{r:?}");
    assert_eq!(r.closest.unwrap().b, "ball_z4");
    // a link box turned 45° about z reaches √2/2 from its centre
    let rot = Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4),
    );
    let r = w.check(&[rot]).unwrap();
    let expected = 3.0 - 0.5 - 0.5_f64.sqrt();
    assert!(
        (r.min_distance - expected).abs() < 1e-9,
        "{r:?} vs {expected}"
    );
}

#[test]
fn penetration_is_negative_and_clearance_counts_as_collision() {
    let mut w = world_with_link(&unit_box(), 0.02);
    w.add_static("overlap", &unit_box(), at(0.8, 0.0, 0.0))
        .unwrap();
    let r = w.check(&[Isometry3::identity()]).unwrap();
    assert!((r.min_distance + 0.2).abs() < 1e-6, "{r:?}");
    assert!(r.in_collision);
    // 10 mm gap with a 20 mm clearance: in collision; 30 mm gap: free
    let r = w.check(&[at(-0.21, 0.0, 0.0)]).unwrap();
    assert!(
        (r.min_distance - 0.01).abs() < 1e-9 && r.in_collision,
        "{r:?}"
    );
    let r = w.check(&[at(-0.23, 0.0, 0.0)]).unwrap();
    assert!(
        (r.min_distance - 0.03).abs() < 1e-9 && !r.in_collision,
        "{r:?}"
    );
}

#[test]
fn cylinders_and_capsules_lie_along_local_z() {
    let cyl = Shape::Cylinder {
        radius: 0.1,
        length: 2.0,
    };
    let mut w = world_with_link(&cyl, 0.0);
    w.add_static(
        "ball_top",
        &Shape::Sphere { radius: 0.1 },
        at(0.0, 0.0, 1.5),
    )
    .unwrap();
    w.add_static(
        "ball_side",
        &Shape::Sphere { radius: 0.1 },
        at(0.0, 0.9, 0.0),
    )
    .unwrap();
    let r = w.check(&[Isometry3::identity()]).unwrap();
    // top: 1.5 - 1.0 - 0.1 = 0.4; side: 0.9 - 0.1 - 0.1 = 0.7 (a y-axis cylinder would
    // give 1.3 and 0.0)
    assert!((r.min_distance - 0.4).abs() < 1e-9, "{r:?}");
    assert_eq!(r.closest.unwrap().b, "ball_top");

    let cap = Shape::Capsule {
        radius: 0.1,
        length: 1.0,
    };
    let mut w = world_with_link(&cap, 0.0);
    w.add_static("ball", &Shape::Sphere { radius: 0.1 }, at(0.0, 0.0, 1.0))
        .unwrap();
    let r = w.check(&[Isometry3::identity()]).unwrap();
    // 1.0 - (0.5 + 0.1) - 0.1
    assert!((r.min_distance - 0.3).abs() < 1e-9, "{r:?}");
}

#[test]
fn self_collision_skips_adjacent_pairs_only() {
    let mut w = CollisionWorld::new(0.0).unwrap();
    for (i, name) in ["l0", "l1", "l2"].into_iter().enumerate() {
        w.add_link_shape(i, name, &unit_box(), Isometry3::identity())
            .unwrap();
    }
    // chain l0 - l1 - l2: allow the two parent-child pairs
    w.allow_adjacent(&[None, Some(0), Some(1)]);
    // l1 overlaps both neighbours; l2 is 3 m from l0
    let poses = [at(0.0, 0.0, 0.0), at(0.9, 0.0, 0.0), at(4.0, 0.0, 0.0)];
    let r = w.check(&poses).unwrap();
    assert!(!r.in_collision, "{r:?}");
    assert!((r.min_distance - 3.0).abs() < 1e-9, "l0-l2 distance: {r:?}");
    // fold l2 back onto l0: a non-adjacent overlap is a collision, named
    let poses = [at(0.0, 0.0, 0.0), at(0.9, 0.0, 0.0), at(0.1, 0.0, 0.0)];
    let r = w.check(&poses).unwrap();
    assert!(r.in_collision);
    let pair = r.closest.unwrap();
    assert_eq!((pair.a.as_str(), pair.b.as_str()), ("l0", "l2"));
}

#[test]
fn base_link_on_its_mount_is_not_checked() {
    let mut w = world_with_link(&unit_box(), 0.02);
    w.add_static("table", &unit_box(), at(0.0, 0.0, -1.0))
        .unwrap();
    assert!(w.check(&[Isometry3::identity()]).unwrap().in_collision);
    w.allow_link_body(0, "table").unwrap();
    let r = w.check(&[Isometry3::identity()]).unwrap();
    assert!(!r.in_collision && r.min_distance.is_infinite(), "{r:?}");
    assert!(w.allow_link_body(0, "chair").is_err());
}

#[test]
fn missing_link_pose_is_an_error_not_a_panic() {
    let mut w = world_with_link(&unit_box(), 0.0);
    w.add_link_shape(3, "l3", &unit_box(), Isometry3::identity())
        .unwrap();
    let e = w.check(&[Isometry3::identity()]).unwrap_err();
    assert!(e.to_string().contains("l3") && e.to_string().contains("link index 3"));
    assert!(CollisionWorld::new(-1.0).is_err());
}

/// Point-like robot: a 10 mm sphere translated along x by the single (prismatic) joint.
fn slider_fk(q: &[f64]) -> Vec<Isometry3<f64>> {
    vec![at(q[0], 0.0, 0.0)]
}

fn thin_plate_world(x: f64, thickness: f64) -> CollisionWorld {
    let mut w = world_with_link(&Shape::Sphere { radius: 0.01 }, 0.0);
    w.add_static(
        "plate",
        &Shape::Box {
            size: [thickness, 2.0, 2.0],
        },
        at(x, 0.0, 0.0),
    )
    .unwrap();
    w
}

#[test]
fn thin_plate_between_two_free_configurations_is_detected() {
    let w = thin_plate_world(0.05, 0.004);
    let (qa, qb) = ([-1.0], [1.0]);
    assert!(!w.check(&slider_fk(&qa)).unwrap().in_collision);
    assert!(!w.check(&slider_fk(&qb)).unwrap().in_collision);
    // the test means something: eleven uniform samples all miss the plate
    for k in 0..=10 {
        let q = [-1.0 + 0.2 * k as f64];
        assert!(
            !w.check(&slider_fk(&q)).unwrap().in_collision,
            "sample {q:?}"
        );
    }
    let m = w.check_motion(slider_fk, &qa, &qb, &[1.0]).unwrap();
    assert!(!m.free, "{m:?}");
    let s = m.first_collision.unwrap();
    // contact starts at x = 0.05 - 0.002 - 0.01 = 0.038; the first check in collision
    // lies between contact and the far side of the swept band (0.038 + 0.004 + 0.02)
    let x = -1.0 + 2.0 * s;
    assert!((0.038 - 1e-9..=0.062).contains(&x), "x = {x}");
    assert_eq!(m.closest.unwrap().b, "plate");
}

#[test]
fn rotating_link_sweeping_through_a_thin_plate_is_detected() {
    // a 2 m bar rotating about z; a 3 mm plate at 90° is met only mid-motion
    let mut w = CollisionWorld::new(0.0).unwrap();
    w.add_link_shape(
        0,
        "bar",
        &Shape::Box {
            size: [2.0, 0.02, 0.02],
        },
        at(1.0, 0.0, 0.0),
    )
    .unwrap();
    w.add_static(
        "plate",
        &Shape::Box {
            size: [0.003, 0.5, 0.5],
        },
        at(0.0, 1.5, 0.0),
    )
    .unwrap();
    let fk = |q: &[f64]| {
        vec![Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q[0]),
        )]
    };
    let (qa, qb) = ([0.0], [std::f64::consts::PI]);
    assert!(!w.check(&fk(&qa)).unwrap().in_collision);
    assert!(!w.check(&fk(&qb)).unwrap().in_collision);
    // radius bound: the bar's far corner is < 2.015 m from the axis
    let m = w.check_motion(fk, &qa, &qb, &[2.015]).unwrap();
    assert!(!m.free, "{m:?}");
    let angle = std::f64::consts::PI * m.first_collision.unwrap();
    assert!(
        (angle - std::f64::consts::FRAC_PI_2).abs() < 0.01,
        "{angle}"
    );
}

#[test]
fn free_motion_is_free_and_uses_few_checks_far_from_obstacles() {
    let w = thin_plate_world(5.0, 0.004);
    let m = w.check_motion(slider_fk, &[-1.0], &[1.0], &[1.0]).unwrap();
    assert!(m.free && m.first_collision.is_none(), "{m:?}");
    // nearest approach at x = 1: 5 - 0.002 - 1 - 0.01
    assert!((m.min_distance - 3.988).abs() < 1e-9, "{m:?}");
    // far from the plate the distance certifies long steps: far fewer than 2 / 0.002
    assert!(m.checks < 20, "{} checks", m.checks);
    // bad inputs are errors
    assert!(w
        .check_motion(slider_fk, &[0.0], &[1.0, 2.0], &[1.0])
        .is_err());
    assert!(w
        .check_motion(slider_fk, &[0.0], &[1.0], &[f64::NAN])
        .is_err());
}

#[test]
fn convex_mesh_from_obj_has_the_right_distance() {
    let dir = std::env::temp_dir().join(format!("popup_collision_obj_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // unit cube corners [0,1]^3 as an OBJ
    let mut obj = String::new();
    for x in [0, 1] {
        for y in [0, 1] {
            for z in [0, 1] {
                obj.push_str(&format!("v {x} {y} {z}\n"));
            }
        }
    }
    obj.push_str("f 1 2 3\n");
    std::fs::write(dir.join("cube.obj"), &obj).unwrap();
    let scene_text = "name = \"m\"\n[robot]\nurdf = \"r.urdf\"\n[environment]\ngravity = [0.0, 0.0, 0.0]\n\
         [inflation]\npressure = 1.0\n[task]\nq0 = [0.0]\n[task.goal]\ntype = \"joint_path\"\nwaypoints = [[1.0]]\n\
         [[body]]\nname = \"rock\"\nrole = \"debris\"\npose = { xyz = [2.0, 0.0, 0.0] }\n\
         shape = { type = \"mesh\", obj = \"cube.obj\", scale = [2.0, 1.0, 1.0] }\n";
    let path = dir.join("scene.toml");
    std::fs::write(&path, scene_text).unwrap();
    let scene = Scene::load(&path).unwrap();
    let mut w = CollisionWorld::from_bodies(scene.static_bodies(), 0.0).unwrap();
    w.add_link_shape(
        0,
        "probe",
        &Shape::Sphere { radius: 0.25 },
        Isometry3::identity(),
    )
    .unwrap();
    // rock spans x in [2, 4], y and z in [0, 1]; probe at (5, 0.5, 0.5): 5 - 4 - 0.25
    let r = w.check(&[at(5.0, 0.5, 0.5)]).unwrap();
    assert!((r.min_distance - 0.75).abs() < 1e-9, "{r:?}");
    // the hull's thickness bound is positive and at most its true width 1
    assert!(w.min_thickness() > 0.0 && w.min_thickness() <= 1.0 + 1e-9);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn shipped_debris_scene_world_leaves_the_pre_grasp_point_free() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/debris_capture_array.toml");
    let scene = Scene::load(&path).unwrap();
    let mut w =
        CollisionWorld::from_bodies(scene.static_bodies(), scene.planner.clearance).unwrap();
    w.add_link_shape(
        0,
        "gripper",
        &Shape::Sphere { radius: 0.05 },
        Isometry3::identity(),
    )
    .unwrap();
    let (_, pre) = scene.task.goal.grasp_poses(&scene.bodies).unwrap();
    let r = w.check(&[pre]).unwrap();
    assert!(!r.in_collision, "{r:?}");
    // nearest: the array wing's underside (z = 4.5 - 0.015) 0.485 m above the
    // pre-grasp point 1.0 m in front of the handle (the handle face is 0.98 m ahead)
    assert!((r.min_distance - (0.485 - 0.05)).abs() < 1e-9, "{r:?}");
    assert_eq!(r.closest.unwrap().b, "debris_array");
    // the thinnest body (30 mm array) sets the motion-check resolution
    let thinnest = scene
        .bodies
        .iter()
        .filter_map(|b| match b.shape {
            ShapeSpec::Box { size } => Some(size.iter().copied().fold(f64::INFINITY, f64::min)),
            _ => None,
        })
        .fold(f64::INFINITY, f64::min);
    assert!((w.min_thickness() - thinnest).abs() < 1e-12);
    // a point inside the array wing (centre [3.975, 0, 4.5], 1.55 × 1.6 × 0.03 m)
    // collides with it
    let p = Point3::new(3.4, 0.0, 4.5);
    let r = w.check(&[Isometry3::translation(p.x, p.y, p.z)]).unwrap();
    assert!(r.in_collision && r.closest.unwrap().b == "debris_array");
}

#[test]
fn serial_radius_bounds_of_a_planar_2r_arm() {
    let mut w = CollisionWorld::new(0.0).unwrap();
    let link = Shape::Box {
        size: [1.0, 0.05, 0.05],
    };
    for i in 0..2 {
        w.add_link_shape(i, &format!("l{i}"), &link, at(0.5, 0.0, 0.0))
            .unwrap();
    }
    let rz = |a: f64| {
        Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a),
        )
    };
    let fk = |q: &[f64]| {
        let l0 = rz(q[0]);
        vec![l0, l0 * at(1.0, 0.0, 0.0) * rz(q[1])]
    };
    // the box's bounding sphere: centre 0.5 from the origin, radius |(0.5, 0.025, 0.025)|
    let extent = 0.5 + (0.25_f64 + 2.0 * 0.025 * 0.025).sqrt();
    assert!((w.link_extent(0) - extent).abs() < 1e-12);
    let r = w.serial_radius_bounds(&fk(&[0.3, -1.1]), &[0, 1]).unwrap();
    assert!((r[0] - (1.0 + extent)).abs() < 1e-12, "{r:?}");
    assert!((r[1] - extent).abs() < 1e-12, "{r:?}");
    // the same at another configuration (only rigid distances enter)
    let r2 = w.serial_radius_bounds(&fk(&[2.0, 0.4]), &[0, 1]).unwrap();
    assert!((r2[0] - r[0]).abs() < 1e-12 && (r2[1] - r[1]).abs() < 1e-12);
    // the bound holds: the far corner of link 1 moves no more than Σ r_j |Δq_j|
    let corner = nalgebra::Point3::new(1.0, 0.025, 0.025);
    let (qa, qb) = ([0.0, 0.0], [0.01, -0.02]);
    let moved = (fk(&qb)[1] * corner - fk(&qa)[1] * corner).norm();
    assert!(moved <= r[0] * 0.01 + r[1] * 0.02);
    assert!(w.serial_radius_bounds(&fk(&[0.0, 0.0]), &[1, 0]).is_err());
}

#[test]
fn carried_debris_moves_with_the_ee_link() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/debris_transport.toml");
    let scene = Scene::load(&path).unwrap();
    let mut w =
        CollisionWorld::from_bodies(scene.static_bodies(), scene.planner.clearance).unwrap();
    assert!(w.statics().iter().all(|s| s.name != "debris"));
    // EE link (index 0 here) at the grasp pose of debris_capture: on the handle, its z
    // axis (approach) along +x world, i.e. the handle frame turned π about its x axis
    let handle = scene.bodies.iter().find(|b| b.name == "handle").unwrap();
    let grasp = handle.pose.to_isometry()
        * Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
        );
    assert!((grasp.rotation * Vector3::z() - Vector3::x()).norm() < 1e-12);
    for b in scene.carried_bodies() {
        w.attach_body(0, b, &grasp).unwrap();
    }
    // at the start the debris is where the scene says: its centre 0.85 m ahead of the EE
    let r = w.check(&[grasp]).unwrap();
    assert!(!r.in_collision, "{r:?}");
    // move the EE 4.5 m towards the bus along -x: the 1.5 m debris cube (centre now at
    // x = 1.0) overlaps the 2 m bus (x <= 1), and the report names it
    let moved = Isometry3::translation(-4.5, 0.0, -2.25) * grasp;
    let r = w.check(&[moved]).unwrap();
    assert!(r.in_collision, "{r:?}");
    assert_eq!(r.closest.unwrap().a, "debris");
}
