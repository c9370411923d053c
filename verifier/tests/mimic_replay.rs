//! A robot with URDF `<mimic>` joints replays: each mimic joint is a
//! multibody DoF of its own servoed on `m · q_ref + o` of its master
//! (`popup_verifier::coupling`), and the EE follows the plan's rigid FK.

mod common;

use common::{motion_plan, verify};
use nalgebra::DVector;
use popup_model::kinematics::{forward_kinematics, frame_pose};
use popup_model::robot::{load_robot, Data, Model};
use popup_verifier::control::{Reference, Servo};
use popup_verifier::coupling::{CouplingServo, COUPLING_BANDWIDTH_FACTOR};
use popup_verifier::defects::Defects;
use popup_verifier::robot::build_robot;
use popup_verifier::settings::VerifySettings;

fn mimic_arm3() -> Model {
    let p = format!(
        "{}/tests/fixtures/mimic_arm3.urdf",
        env!("CARGO_MANIFEST_DIR")
    );
    load_robot(p).expect("fixture mimic_arm3")
}

#[test]
fn a_plan_of_a_robot_with_mimic_joints_replays_on_the_coupling() {
    let model = mimic_arm3();
    assert_eq!(model.nq(), 2);
    // The verifier's own FK honours the couplings: it agrees with the model's.
    let q = [0.4, -0.7];
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &DVector::from_column_slice(&q));
    let ee_model = frame_pose(&model, &data, "ee")
        .expect("ee")
        .translation
        .vector;
    let ee_verifier = common::ee_of(&model, &q);
    for k in 0..3 {
        assert!(
            (ee_model[k] - ee_verifier[k]).abs() < 1e-12,
            "{ee_model} vs {ee_verifier:?}"
        );
    }

    let q0 = [0.0, 0.3];
    let plan = motion_plan(&model, &q0, 0.4, 1.5, [0.0, 0.0, -9.81], 0.0);
    let mut s = VerifySettings::default();
    s.convergence.check = false;
    // The built robot: one SimJoint per coordinate, one SimMimic per mimic
    // joint, started on its coupling, gains 5× the drives' bandwidth.
    let sim = build_robot(&model, &plan, None, &Defects::default(), &s).expect("build");
    assert_eq!(sim.joints.len(), 2);
    let names: Vec<&str> = sim.mimics.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["j3", "flap"]);
    let start = CouplingServo::positions(&sim);
    assert!((start[0] - (-0.5 * 0.3 + 0.1)).abs() < 1e-12, "{start:?}");
    assert!(start[1].abs() < 1e-12, "{start:?}");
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
        "mimic_arm3: max tracking error {:.3e} rad ({} at {:.3} s), max EE error {:.3e} m; \
         final EE vs rigid FK at measured q {:.3e} m, vs commanded {:.3e} m",
        track.value, track.at, track.t, ee.value, coupled.value, commanded.value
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
/// within a fraction of a milliradian of `m · q_ref + o` through the motion.
#[test]
fn mimic_joints_track_their_masters_set_points() {
    let model = mimic_arm3();
    let plan = motion_plan(&model, &[0.0, 0.3], 0.4, 1.5, [0.0, 0.0, -9.81], 0.0);
    let s = VerifySettings::default();
    let mut sim = build_robot(&model, &plan, None, &Defects::default(), &s).expect("build");
    let mut servo = Servo::new(&sim, &s.control);
    let reference = Reference::from_plan(&plan);
    let dt = s.dt;
    let steps = (reference.end() / dt).ceil() as usize;
    let (mut worst_ref, mut worst_meas) = (0.0_f64, 0.0_f64);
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
        let theta = CouplingServo::positions(&sim);
        for (m, th) in sim.mimics.iter().zip(theta) {
            let (target, _) = CouplingServo::target(m, &sp);
            worst_ref = worst_ref.max((th - target).abs());
            worst_meas = worst_meas.max((th - (m.multiplier * q1[m.q_index] + m.offset)).abs());
        }
    }
    eprintln!(
        "mimic_arm3: couplings vs m·q_ref + o {worst_ref:.3e} rad, vs m·q_measured + o {worst_meas:.3e} rad ({steps} steps of {dt} s)"
    );
    assert!(worst_ref < 5e-4, "couplings vs set point {worst_ref:e}");
}
