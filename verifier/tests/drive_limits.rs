//! The drives as built (issue 11, fault 1): the torque a joint applies never
//! exceeds its peak, whatever the plan asks; and the servo gains come from
//! the drive's own (motor-side) inertia, not from a payload.

use crate::common;

use common::{motion_plan, robot, verify};
use popup_verifier::defects::Defects;
use popup_verifier::settings::VerifySettings;

fn no_convergence_check() -> VerifySettings {
    let mut s = VerifySettings::default();
    s.convergence.check = false;
    s
}

/// Regression: with gains sized on a heavy payload the loop saturated on
/// µrad errors, applied a constant peak torque per step and reported up to
/// 2.35× the peak (debris_transport). A plan far too fast for the drives
/// must now saturate at exactly the peak, never above.
#[test]
fn reported_torque_never_exceeds_the_peak_on_a_plan_too_fast_for_the_drives() {
    let (_, model) = robot("popup_space7");
    let q0 = vec![0.0, 0.5, 0.0, 1.0, 0.0, 0.0, 0.0];
    // 0.5 rad on every joint in 2 s, in orbit: the shoulder (~1.7e3 kg m^2)
    // would need ~1000 N m, its drive peaks at 180 N m. The distributed links
    // are linear springs, so nothing but the drive limits the torque.
    let plan = motion_plan(&model, &q0, 0.5, 2.0, [0.0; 3], 50_000.0);
    let mut s = no_convergence_check();
    s.control.bandwidth_hz = 100.0;
    s.n_segments = 3;
    let out = verify(&model, plan, Defects::default(), s);
    let r = &out.report;
    let m = r.margins.max_torque_ratio.as_ref().expect("torque margin");
    // It did saturate (the case is meaningful) ...
    assert!(
        r.violations
            .iter()
            .any(|v| v.kind == popup_verifier::report::ViolationKind::TorqueSaturation),
        "expected a saturation episode, got {:?}",
        r.violations
    );
    // ... and the torque simulated and reported is at most the peak.
    assert!(
        m.value <= 1.0 + 1e-9,
        "torque {} x peak at {}",
        m.value,
        m.at
    );
    assert!(
        m.value > 0.999,
        "the loop saturated, so the peak is reached: {}",
        m.value
    );
}

/// The servo's gains are sized on the reflected rotor inertia J_r·N²
/// (sidecar `rotor_inertia` × `gear_ratio`²): K_p = J ω², K_d = 2ζJω.
#[test]
fn servo_gains_come_from_the_reflected_rotor_inertia() {
    let (_, model) = robot("popup_space7");
    let q0 = vec![0.0; model.nq()];
    let plan = common::hold_plan(&model, &q0, 0.1, [0.0; 3], 50_000.0, None);
    let s = VerifySettings::default();
    let sim = popup_verifier::robot::build_robot(&model, &plan, None, &Defects::default(), &s)
        .expect("build");
    let servo = popup_verifier::control::Servo::new(&sim, &s.control);
    let w = 2.0 * std::f64::consts::PI * s.control.bandwidth_hz;
    for j in &sim.joints {
        let a = &model.joints()[j.q_index].actuator;
        let jr = a.rotor_inertia * a.gear_ratio * a.gear_ratio;
        assert!(
            jr > 0.0,
            "{}: the shipped sidecar states a rotor inertia",
            j.name
        );
        assert!((j.armature - jr).abs() <= 1e-12 * jr);
        let g = servo.gains[j.q_index];
        assert!(
            (g.kp - jr * w * w).abs() <= 1e-9 * g.kp,
            "{}: kp {}",
            j.name,
            g.kp
        );
        assert!(
            (g.kd - 2.0 * s.control.damping_ratio * jr * w).abs() <= 1e-9 * g.kd,
            "{}: kd {}",
            j.name,
            g.kd
        );
        assert!(j.load_inertia >= jr, "{}: load {}", j.name, j.load_inertia);
        // The pitch joints carry the stretched arm: a load far beyond the drive's own.
        if j.name == "joint2" || j.name == "joint4" {
            assert!(
                j.load_inertia > 10.0 * jr,
                "{}: load {}",
                j.name,
                j.load_inertia
            );
        }
    }
}
