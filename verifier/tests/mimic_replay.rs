//! A robot with URDF `<mimic>` joints and a Panda-like gripper (a prismatic
//! finger mimicking the other) replays: each mimic joint is a multibody DoF
//! of its own servoed on `m · q_ref + o` of its master
//! (`popup_verifier::coupling`), and the EE follows the plan's rigid FK.

use crate::common;

use common::{ee_of, hold_plan, verify};
use nalgebra::DVector;
use popup_model::kinematics::{forward_kinematics, frame_pose};
use popup_model::planfile::PlanFile;
use popup_model::robot::{load_robot, Data, Model};
use popup_verifier::control::{Reference, Servo};
use popup_verifier::coupling::{CouplingServo, COUPLING_BANDWIDTH_FACTOR};
use popup_verifier::defects::Defects;
use popup_verifier::robot::build::{PRISMATIC_DOF, REVOLUTE_DOF};
use popup_verifier::robot::build_robot;
use popup_verifier::settings::VerifySettings;

fn mimic_arm3() -> Model {
    let p = format!(
        "{}/tests/fixtures/mimic_arm3.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    load_robot(p).expect("fixture mimic_arm3")
}

const Q0: [f64; 3] = [0.0, 0.3, 0.005];

/// From `Q0`, each joint by `AMP` along a raised cosine in 1.5 s, under
/// gravity: the arm swings and the gripper opens 3 cm.
fn plan(model: &Model) -> PlanFile {
    const AMP: [f64; 3] = [0.4, 0.4, 0.03];
    let t_end = 1.5;
    let mut plan = hold_plan(model, &Q0, t_end, [0.0, 0.0, -9.81], 0.0, None);
    let w = std::f64::consts::PI / t_end;
    for s in &mut plan.samples {
        let (p, v) = (0.5 * (1.0 - (w * s.t).cos()), 0.5 * w * (w * s.t).sin());
        s.q = (0..3).map(|i| Q0[i] + AMP[i] * p).collect();
        s.qd = (0..3).map(|i| AMP[i] * v).collect();
        s.ee.position = ee_of(model, &s.q);
    }
    plan
}

#[test]
fn a_plan_of_a_robot_with_mimic_joints_replays_on_the_coupling() {
    let model = mimic_arm3();
    assert_eq!(model.joint_names(), ["j1", "j2", "finger_l"]);
    // The verifier's own FK honours the couplings: it agrees with the model's.
    let q = [0.4, -0.7, 0.02];
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &DVector::from_column_slice(&q));
    for frame in ["ee", "finger_r"] {
        let p_model = frame_pose(&model, &data, frame).expect("frame");
        let f = model.frame(model.frame_id(frame).expect("frame"));
        let poses = popup_verifier::robot::kin::link_poses(
            &model,
            &popup_verifier::robot::kin::nominal_origins(&model),
            &q,
            &nalgebra::Isometry3::identity(),
        );
        let p_verifier = poses[f.body] * f.placement;
        let d = (p_model.to_homogeneous() - p_verifier.to_homogeneous())
            .abs()
            .max();
        assert!(d < 1e-12, "{frame}: {d:e}");
    }

    let plan = plan(&model);
    let mut s = VerifySettings::default();
    s.convergence.check = false;
    // The built robot: one SimJoint per coordinate, one SimMimic per mimic
    // joint (body order), started on its coupling, gains 5× the drives'
    // bandwidth.
    let sim = build_robot(&model, &plan, None, &Defects::default(), &s).expect("build");
    assert_eq!(sim.joints.len(), 3);
    assert_eq!(sim.joints[2].dof_axis, PRISMATIC_DOF);
    let names: Vec<&str> = sim.mimics.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["j3", "finger_r", "flap"]);
    let dofs: Vec<usize> = sim.mimics.iter().map(|m| m.dof_axis).collect();
    assert_eq!(dofs, [REVOLUTE_DOF, PRISMATIC_DOF, REVOLUTE_DOF]);
    let start = CouplingServo::positions(&sim);
    let expect = [-0.5 * Q0[1] + 0.1, -Q0[2], 2.0 * Q0[0]];
    for (a, b) in start.iter().zip(expect) {
        assert!((a - b).abs() < 1e-12, "{start:?} vs {expect:?}");
    }
    let servo = Servo::new(&sim, &s.control);
    let w = 2.0 * std::f64::consts::PI * s.control.bandwidth_hz * COUPLING_BANDWIDTH_FACTOR;
    for (m, g) in sim.mimics.iter().zip(&servo.coupling.gains) {
        assert!(
            (g.kp - m.inertia * w * w).abs() <= 1e-9 * g.kp,
            "{}",
            m.name
        );
        assert_eq!(g.ki, 0.0);
    }

    let out = verify(&model, plan, Defects::default(), s);
    let r = &out.report;
    let track = r.margins.max_tracking_error.as_ref().expect("tracking");
    let ee = r.margins.max_ee_error.as_ref().expect("ee error");
    // At the end (holding): the EE against the rigid FK at the measured
    // coordinates, with every mimic joint at m·q + o — a rigid robot's
    // only difference is the couplings' error.
    let coupled = r
        .margins
        .final_ee_flex_offset
        .as_ref()
        .expect("final offset");
    let commanded = r
        .margins
        .final_ee_offset_from_commanded
        .as_ref()
        .expect("final commanded");
    eprintln!(
        "mimic_arm3: max tracking error {:.3e} ({} at {:.3} s), max EE error {:.3e} m; \
         final EE vs rigid FK at measured q {:.3e} m, vs commanded {:.3e} m; {} violations",
        track.value,
        track.at,
        track.t,
        ee.value,
        coupled.value,
        commanded.value,
        r.violations.len()
    );
    assert!(track.value < 5e-3, "tracking {track:?}");
    assert!(ee.value < 3e-3, "EE error {ee:?}");
    // The couplings follow the master's set point, not its measured
    // position (`coupling` module): the EE is then off the rigid FK at the
    // measured q by about |m|·(the master's tracking error)·lever.
    assert!(coupled.value < 1e-3, "couplings at the end {coupled:?}");
    assert!(
        commanded.value < 3e-3,
        "EE vs commanded at the end {commanded:?}"
    );
}

/// The couplings stepped by hand with the servo: every mimic joint stays
/// within a fraction of a milliradian (a tenth of a millimetre for the
/// finger) of `m · q_ref + o` through the motion.
#[test]
fn mimic_joints_track_their_masters_set_points() {
    let model = mimic_arm3();
    let plan = plan(&model);
    let s = VerifySettings::default();
    let mut sim = build_robot(&model, &plan, None, &Defects::default(), &s).expect("build");
    let mut servo = Servo::new(&sim, &s.control);
    let reference = Reference::from_plan(&plan);
    let dt = s.dt;
    let steps = (reference.end() / dt).ceil() as usize;
    let mut worst_ref = vec![0.0_f64; sim.mimics.len()];
    let mut worst_meas = vec![0.0_f64; sim.mimics.len()];
    let mut finger = 0.0_f64;
    for step in 0..steps {
        let sp = reference.at((step + 1) as f64 * dt);
        let (q, qd) = sim.joint_state();
        for (_, b) in sim.world.bodies.iter_mut() {
            b.reset_forces(false);
            b.reset_torques(false);
        }
        servo.apply(&mut sim, &sp, &q, &qd, dt, &[]).expect("apply");
        sim.world.step();
        if step == 0 {
            sim.reset_dof_parameters().expect("dofs");
        }
        let (q1, qd1) = sim.joint_state();
        servo.record(&sim, &q1, &qd1);
        finger = finger.max((q1[2] - sp.q[2]).abs());
        let theta = CouplingServo::positions(&sim);
        for (k, (m, th)) in sim.mimics.iter().zip(theta).enumerate() {
            let (target, _) = CouplingServo::target(m, &sp);
            worst_ref[k] = worst_ref[k].max((th - target).abs());
            let coupled = m.multiplier * q1[m.q_index] + m.offset;
            worst_meas[k] = worst_meas[k].max((th - coupled).abs());
        }
    }
    let show = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.2e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (by_ref, by_meas) = (show(&worst_ref), show(&worst_meas));
    eprintln!(
        "mimic_arm3: couplings (j3, finger_r, flap) vs m·q_ref + o [{by_ref}], \
         vs m·q_measured + o [{by_meas}]; finger_l tracking {finger:.2e} m \
         ({steps} steps of {dt} s)"
    );
    assert!(worst_ref[0] < 5e-4 && worst_ref[2] < 5e-4, "{worst_ref:?}");
    assert!(worst_ref[1] < 1e-4, "finger_r {:e} m", worst_ref[1]);
}
