//! Identities of the kinematics and dynamics on a 7-DOF fixture arm and a
//! cantilever with a closed-form root moment.

use nalgebra::{DVector, Isometry3, Matrix3, Matrix6xX, Vector3, Vector6};
use popup_model::dynamics::{
    affine_loads, composite_inertia, crba, nonlinear_effects, rnea, rnea_with_external,
    ExternalWrench,
};
use popup_model::kinematics::{
    forward_kinematics, frame_jacobian, frame_path_derivatives, frame_pose, frame_pose_by_id,
    ReferenceFrame,
};
use popup_model::robot::{load_robot, Data, FrameId, Model, Payload, Sidecar, SourceFiles};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const G: f64 = 9.81;

fn fixture(name: &str) -> String {
    format!("{}/tests/fixtures/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn arm7() -> Model {
    match load_robot(fixture("arm7.urdf")) {
        Ok(m) => m,
        Err(e) => panic!("fixture arm7 must load: {e}"),
    }
}

fn random_q(model: &Model, rng: &mut ChaCha8Rng) -> DVector<f64> {
    DVector::from_iterator(
        model.nq(),
        model.joints().iter().map(|j| {
            let lo = j.lower.max(-2.0);
            let hi = j.upper.min(2.0);
            rng.gen_range(lo..hi)
        }),
    )
}

fn random_vec(n: usize, rng: &mut ChaCha8Rng, scale: f64) -> DVector<f64> {
    DVector::from_iterator(n, (0..n).map(|_| rng.gen_range(-scale..scale)))
}

fn gravity() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -G)
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

/// World angular displacement `log(R1 R0ᵀ)`.
fn rot_delta(p1: &Isometry3<f64>, p0: &Isometry3<f64>) -> Vector3<f64> {
    (p1.rotation * p0.rotation.inverse()).scaled_axis()
}

#[test]
fn fixture_structure_and_joint_order() {
    let m = arm7();
    assert_eq!(m.nq(), 7);
    assert_eq!(
        m.joint_names(),
        vec!["j1", "j2", "j3", "j4", "j5", "j6", "j7"]
    );
    assert_eq!(m.nbodies(), 11);
    let names: Vec<&str> = m.sections().iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, vec!["link2_root", "link4_root", "link4_mid"]);
    assert!(m.joints()[2].lower.is_infinite() && m.joints()[2].upper.is_infinite());
    assert_eq!(m.joints()[4].upper, 0.1);
    assert_eq!(m.joints()[0].actuator.peak_torque, 144.0);
    // Bodies are topologically ordered.
    for (i, b) in m.bodies().iter().enumerate() {
        if let Some(p) = b.parent {
            assert!(p < i, "body {} before its parent", b.name);
        }
    }
}

#[test]
fn fk_section_frame_is_root_plus_offset_along_axis() {
    let m = arm7();
    let mut d = Data::new(&m);
    let q = random_q(&m, &mut ChaCha8Rng::seed_from_u64(3));
    forward_kinematics(&m, &mut d, &q);
    let link4 = frame_pose(&m, &d, "link4").expect("link4");
    let mid = frame_pose(&m, &d, "link4_mid").expect("link4_mid");
    // link4 tube axis is its z axis, root at z = 0.02, offset 0.25.
    let expect_origin = link4 * nalgebra::Point3::new(0.0, 0.0, 0.27);
    assert!((mid.translation.vector - expect_origin.coords).norm() < 1e-12);
    let x_sec = mid.rotation * Vector3::x();
    let z_link = link4.rotation * Vector3::z();
    assert!((x_sec - z_link).norm() < 1e-12);
    let k = m.section_index("link4_mid").expect("section");
    assert!((d.section_pose[k].to_homogeneous() - mid.to_homogeneous()).norm() < 1e-12);
    assert!(frame_pose(&m, &d, "no_such_frame").is_err());
}

fn check_jacobian_fd(m: &Model, frame: FrameId, seed: u64) {
    let mut d = Data::new(m);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let h = 1e-6;
    for _ in 0..5 {
        let q = random_q(m, &mut rng);
        let jb = frame_jacobian(m, &mut d, &q, frame, ReferenceFrame::Base);
        let jl = frame_jacobian(m, &mut d, &q, frame, ReferenceFrame::Local);
        forward_kinematics(m, &mut d, &q);
        let pose = frame_pose_by_id(m, &d, frame);
        let mut fd = Matrix6xX::zeros(m.nq());
        for i in 0..m.nq() {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[i] += h;
            qm[i] -= h;
            forward_kinematics(m, &mut d, &qp);
            let pp = frame_pose_by_id(m, &d, frame);
            forward_kinematics(m, &mut d, &qm);
            let pm = frame_pose_by_id(m, &d, frame);
            let w = rot_delta(&pp, &pm) / (2.0 * h);
            let v = (pp.translation.vector - pm.translation.vector) / (2.0 * h);
            fd.fixed_view_mut::<3, 1>(0, i).copy_from(&w);
            fd.fixed_view_mut::<3, 1>(3, i).copy_from(&v);
        }
        assert!(
            (&jb - &fd).amax() < 1e-7,
            "base Jacobian vs FD: {}",
            (&jb - &fd).amax()
        );
        let r = pose.rotation.to_rotation_matrix().into_inner();
        for i in 0..m.nq() {
            let w: Vector3<f64> = jl.fixed_view::<3, 1>(0, i).into();
            let v: Vector3<f64> = jl.fixed_view::<3, 1>(3, i).into();
            let wb: Vector3<f64> = jb.fixed_view::<3, 1>(0, i).into();
            let vb: Vector3<f64> = jb.fixed_view::<3, 1>(3, i).into();
            assert!((r * w - wb).norm() < 1e-12);
            assert!((r * v - vb).norm() < 1e-12);
        }
    }
}

#[test]
fn jacobians_match_finite_differences_of_fk() {
    let m = arm7();
    for (k, name) in ["tool", "link4_mid", "link2_root", "camera", "link5"]
        .iter()
        .enumerate()
    {
        let id = m.frame_id(name).expect("frame");
        check_jacobian_fd(&m, id, 10 + k as u64);
    }
}

#[test]
fn mass_matrix_plus_nonlinear_effects_equals_rnea() {
    let m = arm7();
    let mut d = Data::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    for _ in 0..20 {
        let q = random_q(&m, &mut rng);
        let qd = random_vec(7, &mut rng, 2.0);
        let qdd = random_vec(7, &mut rng, 3.0);
        let mm = crba(&m, &mut d, &q).clone();
        assert!((&mm - mm.transpose()).amax() < 1e-14, "M symmetric");
        assert!(mm.clone().cholesky().is_some(), "M positive definite");
        let h = nonlinear_effects(&m, &mut d, &q, &qd, &gravity());
        let tau = rnea(&m, &mut d, &q, &qd, &qdd, &gravity()).tau.clone();
        let lhs = &mm * &qdd + h;
        for i in 0..7 {
            assert!(
                close(lhs[i], tau[i], 1e-10),
                "joint {i}: {} vs {}",
                lhs[i],
                tau[i]
            );
        }
    }
}

#[test]
fn mass_matrix_columns_are_rnea_of_unit_accelerations() {
    let m = arm7();
    let mut d = Data::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let q = random_q(&m, &mut rng);
    let mm = crba(&m, &mut d, &q).clone();
    let zero = DVector::zeros(7);
    let none = Vector3::zeros();
    for i in 0..7 {
        let mut e = DVector::zeros(7);
        e[i] = 1.0;
        let col = rnea(&m, &mut d, &q, &zero, &e, &none).tau.clone();
        assert!((col - mm.column(i)).amax() < 1e-12);
    }
}

#[test]
fn static_base_reaction_carries_total_weight() {
    let m = arm7();
    let mut d = Data::new(&m);
    let q = random_q(&m, &mut ChaCha8Rng::seed_from_u64(5));
    let zero = DVector::zeros(7);
    rnea(&m, &mut d, &q, &zero, &zero, &gravity());
    let total: f64 = m.bodies().iter().map(|b| b.inertia.mass).sum();
    // Body 0 is the root, its frame the base frame: f[0] is what the world exerts.
    let f = d.f[0];
    assert!((f[5] - total * G).abs() < 1e-10);
    assert!(f[3].abs() < 1e-10 && f[4].abs() < 1e-10);
}

fn cantilever_urdf(link_mass: f64) -> urdf_rs::Robot {
    let xml = format!(
        r#"<robot name="cantilever">
  <link name="base"/>
  <link name="boom">
    <inertial>
      <origin xyz="0.25 0 0"/>
      <mass value="{link_mass}"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="yaw" type="revolute">
    <origin xyz="0 0 0.1"/>
    <parent link="base"/>
    <child link="boom"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
</robot>"#
    );
    urdf_rs::read_from_string(&xml).expect("cantilever URDF parses")
}

fn cantilever_sidecar() -> Sidecar {
    let text = r#"
[robot]
name = "cantilever"
damping_beta = 0.05
[[joint]]
name = "yaw"
rated_torque = 1.0
peak_torque = 2.0
gear_ratio = 1.0
max_acceleration = 1.0
[[inflatable]]
link = "boom"
radius = 0.05
thickness = 0.0005
free_length = 0.5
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
name = "boom_quarter"
offset = 0.125
"#;
    Sidecar::from_toml_str(text, "cantilever.toml".as_ref()).expect("sidecar parses")
}

/// Horizontal boom along its x axis, tip mass m at L = 0.5 under gravity −z.
/// The support holds it with the moment `M_y = −m g L` (the gravity moment
/// about the root is `+m g L` about y), force `+m g` along z.
#[test]
fn cantilever_root_bending_moment_is_m_g_l() {
    let l = 0.5;
    let tip = 2.0;
    let link = 0.6;
    let mut m = Model::from_parts(
        &cantilever_urdf(link),
        &cantilever_sidecar(),
        &SourceFiles::in_memory(),
    )
    .expect("cantilever model");
    m.attach_payload("boom", &Payload::point(tip, Vector3::new(l, 0.0, 0.0)))
        .expect("payload");
    let mut d = Data::new(&m);
    let zero = DVector::zeros(1);
    for yaw in [0.0, 0.7, -2.0] {
        let q = DVector::from_element(1, yaw);
        let loads = rnea(&m, &mut d, &q, &zero, &zero, &gravity()).clone();
        let root = loads.sections[m.section_index("boom_root").expect("root")];
        let expect = -(tip * G * l + link * G * 0.25);
        assert!(
            (root.bending_y - expect).abs() < 1e-12,
            "M_y = {}",
            root.bending_y
        );
        assert!(root.bending_z.abs() < 1e-12 && root.torsion.abs() < 1e-12);
        assert!((root.force.z - (tip + link) * G).abs() < 1e-12);
        assert!(root.force.x.abs() < 1e-12 && root.force.y.abs() < 1e-12);
        assert!((root.bending_magnitude() - expect.abs()).abs() < 1e-12);
        // Gravity about the vertical joint axis gives no torque.
        assert!(loads.tau[0].abs() < 1e-12);
        // Quarter section at d: the tip arm is L − d, the link COM arm
        // 0.25 − d, and the tube wall between root and cut (line density
        // λ = 2πRtρ, COM at d/2) is proximal, so its weight is removed.
        let d_cut = 0.125;
        let lambda = 2.0 * std::f64::consts::PI * 0.05 * 0.0005 * 1400.0;
        let wall = lambda * d_cut;
        let quarter = loads.sections[m.section_index("boom_quarter").expect("quarter")];
        let expect_q = -G * (tip * (l - d_cut) + link * (0.25 - d_cut) + wall * d_cut / 2.0);
        assert!(
            (quarter.bending_y - expect_q).abs() < 1e-12,
            "{}",
            quarter.bending_y
        );
        assert!((quarter.force.z - G * (tip + link - wall)).abs() < 1e-12);
    }
    // Spinning about the vertical axis at ω: centrifugal pull is axial
    // (tension: the support pulls the boom inwards, −x).
    let q = DVector::from_element(1, 0.0);
    let w = 3.0;
    let loads = rnea(
        &m,
        &mut d,
        &q,
        &DVector::from_element(1, w),
        &zero,
        &Vector3::zeros(),
    );
    let root = loads.sections[0];
    let expect = -(tip * l + link * 0.25) * w * w;
    assert!(
        (root.force.x - expect).abs() < 1e-10,
        "axial {}",
        root.force.x
    );
    let quarter = loads.sections[1];
    let wall = 2.0 * std::f64::consts::PI * 0.05 * 0.0005 * 1400.0 * 0.125;
    let expect = -(tip * l + link * 0.25 - wall * 0.0625) * w * w;
    assert!(
        (quarter.force.x - expect).abs() < 1e-10,
        "axial {}",
        quarter.force.x
    );
    // Payload removal restores the link-only moment.
    m.clear_payloads();
    let loads = rnea(&m, &mut d, &q, &zero, &zero, &gravity());
    assert!((loads.sections[0].bending_y + link * G * 0.25).abs() < 1e-12);
}

#[test]
fn jacobian_transpose_statics_with_zero_gravity() {
    let m = arm7();
    let mut d = Data::new(&m);
    let tool = m.frame_id("tool").expect("tool");
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let zero = DVector::zeros(7);
    for _ in 0..5 {
        let q = random_q(&m, &mut rng);
        // The wrench the robot exerts on the environment at the tool frame.
        let w = Vector6::from_iterator((0..6).map(|_| rng.gen_range(-5.0..5.0)));
        let jac = frame_jacobian(&m, &mut d, &q, tool, ReferenceFrame::Base);
        let expect = jac.transpose() * w;
        let ext = [ExternalWrench {
            frame: tool,
            wrench: -w,
        }];
        let tau = rnea_with_external(&m, &mut d, &q, &zero, &zero, &Vector3::zeros(), &ext)
            .tau
            .clone();
        assert!((tau - expect).amax() < 1e-12);
    }
}

#[test]
fn payload_weight_enters_through_point_jacobian() {
    let mut m = arm7();
    let mut d = Data::new(&m);
    let q = random_q(&m, &mut ChaCha8Rng::seed_from_u64(11));
    let zero = DVector::zeros(7);
    let tau0 = rnea(&m, &mut d, &q, &zero, &zero, &gravity()).tau.clone();
    let com = Vector3::new(0.05, 0.01, -0.02);
    let mass = 1.7;
    m.attach_payload(
        "tool",
        &Payload {
            mass,
            com,
            inertia: Matrix3::from_diagonal(&Vector3::new(0.01, 0.012, 0.015)),
        },
    )
    .expect("payload");
    let p = m
        .add_frame(
            "payload_com",
            "tool",
            Isometry3::translation(com.x, com.y, com.z),
        )
        .expect("frame");
    let tau1 = rnea(&m, &mut d, &q, &zero, &zero, &gravity()).tau.clone();
    let jac = frame_jacobian(&m, &mut d, &q, p, ReferenceFrame::Base);
    let f = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, mass * G);
    assert!((tau1 - tau0 - jac.transpose() * f).amax() < 1e-12);
    // Invalid payloads are refused and named.
    let err = m
        .attach_payload("tool", &Payload::point(-1.0, Vector3::zeros()))
        .expect_err("negative mass");
    assert!(err.to_string().contains("tool"));
    assert!(m
        .attach_payload("nope", &Payload::point(1.0, Vector3::zeros()))
        .is_err());
}

#[test]
fn affine_loads_match_direct_rnea_along_a_path() {
    let m = arm7();
    let mut d = Data::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    for _ in 0..20 {
        let q = random_q(&m, &mut rng);
        let q1 = random_vec(7, &mut rng, 1.5);
        let q2 = random_vec(7, &mut rng, 3.0);
        let a = rng.gen_range(-4.0..4.0);
        let b: f64 = rng.gen_range(0.0..3.0);
        let al = affine_loads(&m, &mut d, &q, &q1, &q2, &gravity());
        let qd = &q1 * b.sqrt();
        let qdd = &q1 * a + &q2 * b;
        let direct = rnea(&m, &mut d, &q, &qd, &qdd, &gravity()).clone();
        let tau = al.tau_at(a, b);
        for i in 0..7 {
            assert!(close(tau[i], direct.tau[i], 1e-10), "tau {i}");
        }
        assert_eq!(al.sections.len(), 3);
        for (k, s) in direct.sections.iter().enumerate() {
            let w = al.section_at(k, a, b);
            let dv = s.to_vector();
            for c in 0..6 {
                assert!(close(w[c], dv[c], 1e-10), "section {k} component {c}");
            }
        }
    }
}

#[test]
fn frame_path_derivatives_match_finite_differences() {
    let m = arm7();
    let mut d = Data::new(&m);
    let tool = m.frame_id("tool").expect("tool");
    // q(s) = q0 + c1 s + c2 s² + c3 sin(2s)
    let mut rng = ChaCha8Rng::seed_from_u64(77);
    let q0 = random_q(&m, &mut rng) * 0.5;
    let c1 = random_vec(7, &mut rng, 0.5);
    let c2 = random_vec(7, &mut rng, 0.5);
    let c3 = random_vec(7, &mut rng, 0.2);
    let path = |s: f64| {
        let q = &q0 + &c1 * s + &c2 * (s * s) + &c3 * (2.0 * s).sin();
        let q1 = &c1 + &c2 * (2.0 * s) + &c3 * (2.0 * (2.0 * s).cos());
        let q2 = &c2 * 2.0 - &c3 * (4.0 * (2.0 * s).sin());
        (q, q1, q2)
    };
    let pose_at = |d: &mut Data, s: f64| {
        forward_kinematics(&m, d, &path(s).0);
        frame_pose_by_id(&m, d, tool)
    };
    let h = 1e-4;
    for s in [0.0, 0.13, 0.4] {
        let (q, q1, q2) = path(s);
        let (p1, p2, w1, w2) = frame_path_derivatives(&m, &mut d, tool, &q, &q1, &q2);
        let (pp, p0, pm) = (
            pose_at(&mut d, s + h),
            pose_at(&mut d, s),
            pose_at(&mut d, s - h),
        );
        let fd_p1 = (pp.translation.vector - pm.translation.vector) / (2.0 * h);
        let fd_p2 =
            (pp.translation.vector - 2.0 * p0.translation.vector + pm.translation.vector) / (h * h);
        let fd_w1 = rot_delta(&pp, &pm) / (2.0 * h);
        assert!((p1 - fd_p1).norm() < 1e-7, "p' {}", (p1 - fd_p1).norm());
        assert!((p2 - fd_p2).norm() < 1e-5, "p'' {}", (p2 - fd_p2).norm());
        assert!((w1 - fd_w1).norm() < 1e-7, "w' {}", (w1 - fd_w1).norm());
        // ω″ as the derivative of the analytic ω′ along s.
        let (qa, qa1, qa2) = path(s + h);
        let (_, _, wa, _) = frame_path_derivatives(&m, &mut d, tool, &qa, &qa1, &qa2);
        let (qb, qb1, qb2) = path(s - h);
        let (_, _, wb, _) = frame_path_derivatives(&m, &mut d, tool, &qb, &qb1, &qb2);
        let fd_w2 = (wa - wb) / (2.0 * h);
        assert!((w2 - fd_w2).norm() < 1e-6, "w'' {}", (w2 - fd_w2).norm());
        // The same for p″ via the analytic p′.
        let (pa, _, _, _) = frame_path_derivatives(&m, &mut d, tool, &qa, &qa1, &qa2);
        let (pb, _, _, _) = frame_path_derivatives(&m, &mut d, tool, &qb, &qb1, &qb2);
        assert!((p2 - (pa - pb) / (2.0 * h)).norm() < 1e-6);
    }
}

/// Power balance without gravity: `q̇ᵀτ = dT/dt = q̇ᵀ M q̈ + ½ q̇ᵀ Ṁ q̇`,
/// an independent check of the RNEA velocity-product terms.
#[test]
fn rnea_power_equals_kinetic_energy_rate() {
    let m = arm7();
    let mut d = Data::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let h = 1e-6;
    for _ in 0..10 {
        let q = random_q(&m, &mut rng);
        let qd = random_vec(7, &mut rng, 2.0);
        let qdd = random_vec(7, &mut rng, 3.0);
        let mm = crba(&m, &mut d, &q).clone();
        let mp = crba(&m, &mut d, &(&q + &qd * h)).clone();
        let mn = crba(&m, &mut d, &(&q - &qd * h)).clone();
        let mdot = (mp - mn) / (2.0 * h);
        let tau = rnea(&m, &mut d, &q, &qd, &qdd, &Vector3::zeros())
            .tau
            .clone();
        let power = qd.dot(&tau);
        let rate = qd.dot(&(&mm * &qdd)) + 0.5 * qd.dot(&(&mdot * &qd));
        assert!(
            (power - rate).abs() < 1e-7 * (1.0 + power.abs()),
            "{power} vs {rate}"
        );
    }
}

/// Total momentum `[angular about the base origin; linear]` of the robot in base axes,
/// from the body velocities of `forward_motion` and each body's spatial inertia.
fn total_momentum(
    model: &Model,
    data: &mut Data,
    q: &DVector<f64>,
    qd: &DVector<f64>,
) -> Vector6<f64> {
    let zero = DVector::zeros(model.nq());
    popup_model::kinematics::forward_motion(model, data, q, qd, &zero);
    let mut h = Vector6::zeros();
    for (b, body) in model.bodies().iter().enumerate() {
        let hb = body.inertia.apply(&data.v[b]);
        let pose = data.body_pose[b];
        let l = pose.rotation * Vector3::new(hb[3], hb[4], hb[5]);
        let n =
            pose.rotation * Vector3::new(hb[0], hb[1], hb[2]) + pose.translation.vector.cross(&l);
        h += Vector6::new(n.x, n.y, n.z, l.x, l.y, l.z);
    }
    h
}

/// In zero gravity the root wrench the base applies on the robot is the rate of change of
/// the robot's total momentum (Newton–Euler on the whole robot); here by central
/// differences along q(t) = q + q̇ t + q̈ t²/2, independently of the RNEA backward pass.
#[test]
fn root_wrench_is_the_rate_of_change_of_total_momentum() {
    let mut model = arm7();
    let payload = Payload {
        mass: 50.0,
        com: Vector3::new(0.0, 0.1, 0.3),
        inertia: Matrix3::from_diagonal(&Vector3::new(2.0, 3.0, 4.0)),
    };
    let ee = model.bodies().last().unwrap().name.clone();
    model.attach_payload(&ee, &payload).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut data = Data::new(&model);
    for _ in 0..5 {
        let q = random_q(&model, &mut rng);
        let qd = random_vec(model.nq(), &mut rng, 0.5);
        let qdd = random_vec(model.nq(), &mut rng, 1.0);
        let root = rnea(&model, &mut data, &q, &qd, &qdd, &Vector3::zeros()).root;
        let h = 1e-5;
        let at = |t: f64, data: &mut Data| {
            let qt = &q + &qd * t + &qdd * (0.5 * t * t);
            let vt = &qd + &qdd * t;
            total_momentum(&model, data, &qt, &vt)
        };
        let dh = (at(h, &mut data) - at(-h, &mut data)) / (2.0 * h);
        let err = (root - dh).norm() / dh.norm().max(1.0);
        assert!(err < 1e-6, "root {root:?} vs dh/dt {dh:?} (rel {err:e})");
    }
}

/// A point payload accelerated from rest at a = J_v q̈ (q̇ = 0): its share of the root
/// wrench is F = m·a and, about the base origin, T = p × m·a, of norm m·|a|·d with d the
/// lever of a about the origin (the closed form m·a·d).
#[test]
fn root_wrench_of_an_accelerated_point_mass_is_m_a_d() {
    let arm = arm7();
    let tip = arm.bodies().last().unwrap().name.clone();
    let m = 1000.0;
    let mut model = arm.clone();
    model
        .attach_payload(&tip, &Payload::point(m, Vector3::zeros()))
        .unwrap();
    let fid = model.require_frame(&tip).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let q = random_q(&model, &mut rng);
    let zero = DVector::zeros(model.nq());
    let mut data = Data::new(&model);
    let mut data_arm = Data::new(&arm);
    let jac = frame_jacobian(&model, &mut data, &q, fid, ReferenceFrame::Base);
    let p = frame_pose_by_id(&model, &data, fid).translation.vector;
    for j in 0..model.nq() {
        let mut qdd = DVector::zeros(model.nq());
        qdd[j] = 0.01;
        // the payload's share: the loaded arm minus the bare arm at the same motion
        let w = rnea(&model, &mut data, &q, &zero, &qdd, &Vector3::zeros()).root
            - rnea(&arm, &mut data_arm, &q, &zero, &qdd, &Vector3::zeros()).root;
        let a = Vector3::new(jac[(3, j)], jac[(4, j)], jac[(5, j)]) * qdd[j];
        let f = a * m;
        let t = p.cross(&f);
        let scale = f.norm().max(1e-6);
        assert!(
            (Vector3::new(w[3], w[4], w[5]) - f).norm() <= 1e-9 * scale,
            "joint {j}: force {w:?} vs m a {f:?}"
        );
        assert!(
            (Vector3::new(w[0], w[1], w[2]) - t).norm() <= 1e-9 * t.norm().max(1e-6),
            "joint {j}: torque {w:?} vs p x m a {t:?}"
        );
        if a.norm() > 1e-12 {
            let d = p.cross(&a.normalize()).norm();
            assert!((t.norm() - m * a.norm() * d).abs() <= 1e-9 * t.norm().max(1e-6));
        }
    }
}

/// The locked composite against CRBA and RNEA: its mass and COM carry the root's
/// static load (RNEA root force −m_c g, moment c × (−m_c g) about the base origin),
/// and its inertia without the root body, about the first joint's axis, is the mass
/// matrix's M₀₀ (CRBA: the composite beyond joint 1 seen by that joint).
#[test]
fn composite_inertia_matches_rnea_root_and_crba_first_entry() {
    let mut model = arm7();
    model
        .attach_payload("tool", &Payload::point(4.0, Vector3::new(0.1, 0.0, 0.2)))
        .expect("payload");
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let mut data = Data::new(&model);
    for _ in 0..5 {
        let q = random_q(&model, &mut rng);
        let c = composite_inertia(&model, &mut data, &q);
        let total: f64 = model.bodies().iter().map(|b| b.inertia.mass).sum();
        assert!(close(c.mass, total, 1e-12));
        // static root load
        let zero = DVector::zeros(model.nq());
        rnea(&model, &mut data, &q, &zero, &zero, &gravity());
        let root = data.loads.root;
        let f = -c.mass * gravity();
        let m = c.com.cross(&f);
        for k in 0..3 {
            assert!(close(root[3 + k], f[k], 1e-9), "force {root} vs {f}");
            assert!(close(root[k], m[k], 1e-9), "moment {root} vs {m}");
        }
        // M₀₀ from the composite without the root body, about joint 1's axis
        let crba_00 = crba(&model, &mut data, &q)[(0, 0)];
        forward_kinematics(&model, &mut data, &q);
        let j = model.joints()[0].body;
        let pose = data.body_pose[j];
        let a = pose.rotation * model.bodies()[j].joint.axis.into_inner();
        let p = pose.translation.vector;
        let r = model.bodies()[0].inertia;
        let m_rest = c.mass - r.mass;
        let c_rest = (c.mass * c.com - r.mass * r.com) / m_rest;
        let i_o_rest = c.inertia_origin() - r.inertia_origin();
        let sq = |v: Vector3<f64>| Matrix3::identity() * v.norm_squared() - v * v.transpose();
        let i_p = i_o_rest - m_rest * sq(c_rest) + m_rest * sq(c_rest - p);
        let about_axis = (a.transpose() * i_p * a)[0];
        assert!(
            close(about_axis, crba_00, 1e-9),
            "{about_axis} vs M00 {crba_00}"
        );
    }
}

#[test]
fn affine_loads_in_zero_gravity_match_direct_rnea_and_have_no_constant() {
    let m = arm7();
    let mut d = Data::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(2025);
    let g0 = Vector3::zeros();
    for _ in 0..20 {
        let q = random_q(&m, &mut rng);
        let q1 = random_vec(7, &mut rng, 1.5);
        let q2 = random_vec(7, &mut rng, 3.0);
        let a = rng.gen_range(-4.0..4.0);
        let b: f64 = rng.gen_range(0.0..3.0);
        let al = affine_loads(&m, &mut d, &q, &q1, &q2, &g0);
        assert!(al.tau[2].iter().all(|v| *v == 0.0));
        assert!(al.root[2].iter().all(|v| *v == 0.0));
        assert!(al.sections.iter().all(|s| s[2].iter().all(|v| *v == 0.0)));
        let qd = &q1 * b.sqrt();
        let qdd = &q1 * a + &q2 * b;
        let direct = rnea(&m, &mut d, &q, &qd, &qdd, &g0).clone();
        let tau = al.tau_at(a, b);
        for i in 0..7 {
            assert!(close(tau[i], direct.tau[i], 1e-10), "tau {i}");
        }
        let root = al.root[0] * a + al.root[1] * b + al.root[2];
        for c in 0..6 {
            assert!(close(root[c], direct.root[c], 1e-10), "root {c}");
        }
        assert_eq!(al.sections.len(), 3);
        for (k, s) in direct.sections.iter().enumerate() {
            let w = al.section_at(k, a, b);
            let dv = s.to_vector();
            for c in 0..6 {
                assert!(close(w[c], dv[c], 1e-10), "section {k} component {c}");
            }
        }
    }
}

/// The two passes of `affine_loads` run in one traversal (`pair.rs`): each
/// coefficient is exactly what the RNEA gives on its own, at rest with
/// q̈ = q′ and moving with q̇ = q′, q̈ = q″ (less the gravity pass), with
/// and without gravity — not merely close.
#[test]
fn affine_loads_are_the_rnea_passes_bit_for_bit() {
    let m = arm7();
    let mut d = Data::new(&m);
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    let zero = DVector::zeros(7);
    for g in [Vector3::zeros(), gravity()] {
        for _ in 0..10 {
            let q = random_q(&m, &mut rng);
            let q1 = random_vec(7, &mut rng, 1.5);
            let q2 = random_vec(7, &mut rng, 3.0);
            let al = affine_loads(&m, &mut d, &q, &q1, &q2, &g);
            let c = rnea(&m, &mut d, &q, &zero, &zero, &g).clone();
            let a = rnea(&m, &mut d, &q, &zero, &q1, &g).clone();
            let b = rnea(&m, &mut d, &q, &q1, &q2, &g).clone();
            let less = |x: &DVector<f64>| {
                if g == Vector3::zeros() {
                    x.clone()
                } else {
                    x - &c.tau
                }
            };
            assert_eq!(al.tau[0], less(&a.tau));
            assert_eq!(al.tau[1], less(&b.tau));
            for (k, s) in al.sections.iter().enumerate() {
                let (wa, wb, wc) = (
                    a.sections[k].to_vector(),
                    b.sections[k].to_vector(),
                    c.sections[k].to_vector(),
                );
                let wc = if g == Vector3::zeros() {
                    Vector6::zeros()
                } else {
                    wc
                };
                assert_eq!(s[0], wa - wc, "section {k}");
                assert_eq!(s[1], wb - wc, "section {k}");
                assert_eq!(s[2], wc, "section {k}");
            }
            let rc = if g == Vector3::zeros() {
                Vector6::zeros()
            } else {
                c.root
            };
            assert_eq!(al.root, [a.root - rc, b.root - rc, rc]);
        }
    }
}
