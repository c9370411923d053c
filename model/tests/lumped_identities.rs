//! [`Model::with_fixed_bodies_merged`]: the same loads, frames and sections
//! from fewer bodies, on the space arm (with a payload), the 7-DOF fixture
//! (sections on a body fixed to its housing, one with a proximal wall) and
//! the mimic arm.

use nalgebra::{DVector, Isometry3, Vector3, Vector6};
use popup_model::dynamics::{affine_loads, crba, rnea};
use popup_model::kinematics::{forward_kinematics, frame_path_derivatives, frame_pose_by_id};
use popup_model::robot::{
    load_robot, Data, FrameId, JointKind, Model, Payload, Sidecar, SourceFiles,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn robot(path: &str) -> Model {
    let p = format!("{}/{path}", env!("CARGO_MANIFEST_DIR"));
    load_robot(&p).unwrap_or_else(|e| panic!("{p} must load: {e}"))
}

fn space_arm() -> Model {
    let mut m = robot("../urdf/popup_space7.urdf");
    // On a merged frame's link: the gripper carries ee and camera.
    m.attach_payload(
        "gripper_link",
        &Payload::point(1000.0, Vector3::new(0.0, 0.0, 0.25)),
    )
    .expect("payload");
    m
}

/// A tube fixed to its mount, with a section at its root and one along it,
/// and a second arm on a moving joint of the mount itself (outside the
/// tube's subtree: not distal of its cuts), a plate fixed to the tube's tip
/// and a hand on a moving joint of the tube.
fn branched() -> Model {
    let inertial = |m: f64, x: f64| {
        format!(
            r#"<inertial><origin xyz="{x} 0.01 -0.02"/><mass value="{m}"/><inertia ixx="0.002" ixy="0.0001" ixz="0" iyy="0.01" iyz="0" izz="0.012"/></inertial>"#
        )
    };
    let joint = |name: &str, kind: &str, parent: &str, child: &str, xyz: &str, rpy: &str| {
        format!(
            r#"<joint name="{name}" type="{kind}"><origin xyz="{xyz}" rpy="{rpy}"/><parent link="{parent}"/><child link="{child}"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>"#
        )
    };
    let xml = format!(
        r#"<robot name="branched"><link name="base"/>
<link name="mount">{}</link><link name="boom">{}</link><link name="pan_arm">{}</link>
<link name="plate">{}</link><link name="hand">{}</link>
{}{}{}{}{}</robot>"#,
        inertial(1.5, 0.05),
        inertial(0.8, 0.4),
        inertial(2.0, 0.2),
        inertial(0.3, 0.02),
        inertial(0.6, 0.1),
        joint("yaw", "revolute", "base", "mount", "0 0 0.1", "0 0 0"),
        joint(
            "mount_to_boom",
            "fixed",
            "mount",
            "boom",
            "0.1 0 0.05",
            "0.2 -0.1 0.3"
        ),
        joint("pan", "revolute", "mount", "pan_arm", "0 0.1 0", "0 0.4 0"),
        joint("tip", "fixed", "boom", "plate", "0.8 0 0", "0 0 0.5"),
        joint("wrist", "revolute", "plate", "hand", "0.05 0 0", "0.1 0 0"),
    );
    let urdf = urdf_rs::read_from_string(&xml).expect("branched URDF parses");
    let sidecar = Sidecar::from_toml_str(
        r#"
[robot]
name = "branched"
damping_beta = 0.05
[[inflatable]]
link = "boom"
radius = 0.05
thickness = 0.0005
free_length = 0.8
axis = [1.0, 0.0, 0.0]
root = [0.0, 0.0, 0.0]
e_x = 400e6
e_theta = 400e6
nu_xtheta = 0.2
shear_modulus = 166.7e6
density = 1400.0
nominal_pressure = 60000.0
[[inflatable.section]]
name = "boom_root"
offset = 0.0
[[inflatable.section]]
name = "boom_mid"
offset = 0.4
"#,
        "branched.toml".as_ref(),
    )
    .expect("sidecar parses");
    Model::from_parts(&urdf, &sidecar, &SourceFiles::in_memory()).expect("branched model")
}

fn models() -> Vec<(&'static str, Model)> {
    vec![
        ("branched", branched()),
        ("space arm", space_arm()),
        ("arm7", robot("tests/fixtures/arm7.urdf")),
        ("mimic arm", robot("tests/fixtures/mimic_arm.urdf")),
        ("prototype", robot("../urdf/popup_prototype.urdf")),
    ]
}

fn random(n: usize, rng: &mut ChaCha8Rng, scale: f64) -> DVector<f64> {
    DVector::from_iterator(n, (0..n).map(|_| rng.gen_range(-scale..scale)))
}

/// |a − b| within `tol` of the larger of 1 and the largest entry of `a`.
fn assert_close(what: &str, a: &[f64], b: &[f64], tol: f64) {
    let scale = a.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * scale,
            "{what}[{i}]: {x} (all bodies) vs {y} (merged), scale {scale}"
        );
    }
}

fn assert_pose(what: &str, a: &Isometry3<f64>, b: &Isometry3<f64>) {
    assert!(
        (a.translation.vector - b.translation.vector).norm() <= 1e-12,
        "{what}: {a} vs {b}"
    );
    assert!(
        a.rotation.angle_to(&b.rotation) <= 1e-12,
        "{what}: {a} vs {b}"
    );
}

#[test]
fn space_arm_merges_its_six_fixed_links_into_four_carriers() {
    let m = space_arm();
    let l = m.with_fixed_bodies_merged();
    assert_eq!((m.nbodies(), l.nbodies()), (14, 8));
    assert_eq!(l.nq(), m.nq());
    assert_eq!(l.sections().len(), m.sections().len());
    assert_eq!(l.frames().len(), m.frames().len());
    assert!(l.bodies()[1..]
        .iter()
        .all(|b| b.joint.kind != JointKind::Fixed));
    // The total mass is kept, and where it is.
    let total = |m: &Model| m.bodies().iter().map(|b| b.inertia.mass).sum::<f64>();
    assert!((total(&m) - total(&l)).abs() <= 1e-12 * total(&m));
    // A body that merges nothing is the same bit for bit.
    let yaw = |m: &Model| m.bodies()[m.body_index("shoulder_yaw_link").unwrap()].clone();
    assert_eq!(yaw(&m), yaw(&l));
    // The section of link1 is on its carrier, the mount, and the mount's
    // own inertia is proximal of the root cut.
    let mount = m.body_index("link1_mount").unwrap();
    let s = &l.sections()[l.section_index("link1_root").unwrap()];
    assert_eq!(l.bodies()[s.body].name, "link1_mount");
    assert!((s.proximal.mass - m.bodies()[mount].inertia.mass).abs() <= 1e-12);
    // Index spaces mean the same: joints and frames on their carriers.
    for (j, (a, b)) in m.joints().iter().zip(l.joints()).enumerate() {
        assert_eq!(
            m.bodies()[a.body].name,
            l.bodies()[b.body].name,
            "joint {j}"
        );
    }
}

#[test]
fn a_tube_whose_mount_carries_another_moving_branch_stays_a_body() {
    let m = branched();
    let l = m.with_fixed_bodies_merged();
    let names: Vec<&str> = l.bodies().iter().map(|b| b.name.as_str()).collect();
    // The plate joins the tube; the tube does not join its mount, whose
    // other branch (pan) is not distal of the tube's cuts.
    assert_eq!(names, ["base", "mount", "boom", "hand", "pan_arm"]);
    let s = &l.sections()[l.section_index("boom_mid").unwrap()];
    assert_eq!(l.bodies()[s.body].name, "boom");
}

#[test]
fn merged_models_give_the_same_rnea_loads_with_and_without_gravity() {
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    for (name, m) in models() {
        let l = m.with_fixed_bodies_merged();
        assert!(l.nbodies() < m.nbodies(), "{name} has fixed links");
        let (mut dm, mut dl) = (Data::new(&m), Data::new(&l));
        for gravity in [Vector3::zeros(), Vector3::new(0.3, -1.2, -9.81)] {
            for trial in 0..8 {
                let q = random(m.nq(), &mut rng, 2.0);
                let qd = random(m.nq(), &mut rng, 1.5);
                let qdd = random(m.nq(), &mut rng, 3.0);
                let a = rnea(&m, &mut dm, &q, &qd, &qdd, &gravity).clone();
                let b = rnea(&l, &mut dl, &q, &qd, &qdd, &gravity).clone();
                let what = format!("{name} trial {trial} g {gravity:?}");
                assert_close(
                    &format!("{what} tau"),
                    a.tau.as_slice(),
                    b.tau.as_slice(),
                    1e-11,
                );
                assert_close(
                    &format!("{what} root"),
                    a.root.as_slice(),
                    b.root.as_slice(),
                    1e-11,
                );
                for (k, (sa, sb)) in a.sections.iter().zip(&b.sections).enumerate() {
                    let (va, vb): (Vector6<f64>, Vector6<f64>) = (sa.to_vector(), sb.to_vector());
                    assert_close(
                        &format!("{what} section {k}"),
                        va.as_slice(),
                        vb.as_slice(),
                        1e-11,
                    );
                }
                let (ma, mb) = (crba(&m, &mut dm, &q).clone(), crba(&l, &mut dl, &q).clone());
                assert_close(&format!("{what} M"), ma.as_slice(), mb.as_slice(), 1e-11);
                let (fa, fb) = (
                    affine_loads(&m, &mut dm, &q, &qd, &qdd, &gravity),
                    affine_loads(&l, &mut dl, &q, &qd, &qdd, &gravity),
                );
                for c in 0..3 {
                    assert_close(
                        &format!("{what} affine tau {c}"),
                        fa.tau[c].as_slice(),
                        fb.tau[c].as_slice(),
                        1e-11,
                    );
                    for (k, (sa, sb)) in fa.sections.iter().zip(&fb.sections).enumerate() {
                        assert_close(
                            &format!("{what} affine section {k} {c}"),
                            sa[c].as_slice(),
                            sb[c].as_slice(),
                            1e-11,
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn merged_models_place_every_frame_and_section_where_it_was() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for (name, m) in models() {
        let l = m.with_fixed_bodies_merged();
        let (mut dm, mut dl) = (Data::new(&m), Data::new(&l));
        for _ in 0..4 {
            let q = random(m.nq(), &mut rng, 2.0);
            forward_kinematics(&m, &mut dm, &q);
            forward_kinematics(&l, &mut dl, &q);
            for (i, f) in m.frames().iter().enumerate() {
                assert_eq!(f.name, l.frames()[i].name);
                assert_pose(
                    &format!("{name} frame {}", f.name),
                    &frame_pose_by_id(&m, &dm, FrameId(i)),
                    &frame_pose_by_id(&l, &dl, FrameId(i)),
                );
            }
            for (k, s) in m.sections().iter().enumerate() {
                assert_pose(
                    &format!("{name} section {}", s.name),
                    &dm.section_pose[k],
                    &dl.section_pose[k],
                );
            }
            let (qd, qdd) = (random(m.nq(), &mut rng, 1.0), random(m.nq(), &mut rng, 1.0));
            for i in 0..m.frames().len() {
                let a = frame_path_derivatives(&m, &mut dm, FrameId(i), &q, &qd, &qdd);
                let b = frame_path_derivatives(&l, &mut dl, FrameId(i), &q, &qd, &qdd);
                for (va, vb) in [(a.0, b.0), (a.1, b.1), (a.2, b.2), (a.3, b.3)] {
                    assert_close(
                        &format!("{name} frame {i} derivatives"),
                        va.as_slice(),
                        vb.as_slice(),
                        1e-11,
                    );
                }
            }
        }
    }
}

#[test]
fn a_payload_on_a_merged_link_is_where_it_was() {
    let mut m = space_arm();
    let on_camera = Payload {
        mass: 2.0,
        com: Vector3::new(0.03, -0.02, 0.05),
        inertia: nalgebra::Matrix3::new(0.01, 0.001, 0.0, 0.001, 0.02, 0.0, 0.0, 0.0, 0.015),
    };
    m.attach_payload("camera", &on_camera).expect("payload");
    let l = m.with_fixed_bodies_merged();
    let (pm, pl) = (m.payloads().last().unwrap(), l.payloads().last().unwrap());
    assert_eq!(l.bodies()[pl.0].name, "gripper_link");
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (mut dm, mut dl) = (Data::new(&m), Data::new(&l));
    let q = random(m.nq(), &mut rng, 2.0);
    forward_kinematics(&m, &mut dm, &q);
    forward_kinematics(&l, &mut dl, &q);
    let (wm, wl) = (dm.body_pose[pm.0], dl.body_pose[pl.0]);
    let com = |w: &Isometry3<f64>, p: &Payload| (w * nalgebra::Point3::from(p.com)).coords;
    assert!((com(&wm, &pm.1) - com(&wl, &pl.1)).norm() <= 1e-12);
    let rot = |w: &Isometry3<f64>, p: &Payload| {
        let r = w.rotation.to_rotation_matrix().into_inner();
        r * p.inertia * r.transpose()
    };
    assert!((rot(&wm, &pm.1) - rot(&wl, &pl.1)).norm() <= 1e-12);
    assert_eq!(pl.1.mass, 2.0);
}
