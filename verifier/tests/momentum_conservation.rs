//! Momentum bookkeeping of the free-floating replay (issue 11): with the base
//! thrusters off and no external wrench, a flexible space arm moving on its
//! spacecraft conserves linear and angular momentum within the documented,
//! first-order-in-dt bound of `popup_verifier::momentum`; an external torque
//! that is not booked as impulse is caught by the monitor at the default
//! `momentum_drift` tolerance.

use crate::common;

use common::*;
use nalgebra::Vector3;
use popup_model::scene::StationKeeping;
use popup_verifier::control::{Reference, Servo};
use popup_verifier::defects::Defects;
use popup_verifier::momentum::{momentum, Drift, MomentumMonitor, DRIFT_PER_STEP};
use popup_verifier::robot::build_robot;
use popup_verifier::robot::kin::{to_na, to_vec};
use popup_verifier::settings::{Tolerances, VerifySettings};

const Q0_DEG: [f64; 7] = [0.0, 30.0, 0.0, 60.0, 0.0, 30.0, 0.0];
/// Joint swing, rad, and its duration, s: fast enough to make the links
/// vibrate and to turn the base.
const AMP: f64 = 0.1;
const T_MOVE: f64 = 1.0;

fn q0() -> Vec<f64> {
    Q0_DEG.iter().map(|d| d.to_radians()).collect()
}

/// Free base on a study bus (500 kg, a 2 m cube's inertia, at the robot base),
/// thrusters off (a 1e-9 Hz loop has zero gains), step `dt` as given.
fn settings(dt: f64) -> VerifySettings {
    let mut s = VerifySettings {
        n_segments: 4,
        dt,
        max_bending_frequency_error: 0.0,
        settle_time: 0.3,
        preroll_time: 0.0,
        ..VerifySettings::default()
    };
    s.base.free = Some(true);
    s.base.mass = Some(500.0);
    let i = 500.0 * 8.0 / 12.0;
    s.base.inertia = Some([i, i, i, 0.0, 0.0, 0.0]);
    s.base.station_keeping = Some(StationKeeping {
        thruster_force: 1.0,
        thruster_torque: 1.0,
        bandwidth: 1e-9,
        thruster_lag: 0.0,
        position_tolerance: 1e3,
        attitude_tolerance: 3.0,
    });
    s
}

/// The replay's reported (linear, angular) momentum drift at step `dt`.
fn replay_drift(dt: f64) -> (f64, f64) {
    let (_, model) = robot("popup_space7");
    let plan = motion_plan(&model, &q0(), AMP, T_MOVE, [0.0; 3], 50e3);
    let out = verify(&model, plan, Defects::default(), settings(dt));
    let m = &out.report.margins;
    assert!(out.report.free_base);
    let lin = m
        .linear_momentum_drift
        .as_ref()
        .expect("linear drift")
        .value;
    let ang = m
        .angular_momentum_drift
        .as_ref()
        .expect("angular drift")
        .value;
    println!("dt {dt:e}: linear {lin:.3e} angular {ang:.3e}");
    (lin, ang)
}

#[test]
fn free_base_momentum_is_conserved_to_the_first_order_bound() {
    let (dt1, dt2) = (2e-3, 1e-3);
    let (l1, a1) = replay_drift(dt1);
    let (l2, a2) = replay_drift(dt2);
    let tol = Tolerances::default().momentum_drift;
    for (d, dt, what) in [
        (l1, dt1, "linear"),
        (a1, dt1, "angular"),
        (l2, dt2, "linear"),
        (a2, dt2, "angular"),
    ] {
        assert!(d.is_finite(), "{what} drift {d}");
        assert!(
            d < DRIFT_PER_STEP * dt,
            "{what} drift {d:.3e} at dt {dt:e} above the bound {:.3e}",
            DRIFT_PER_STEP * dt
        );
        assert!(
            d < 0.25 * tol,
            "{what} drift {d:.3e} not far below the tolerance {tol}"
        );
    }
    // First order: halving the step about halves the drift — down to a
    // step-independent floor: the drives' armature (reflected rotor inertia
    // J_r·N², rapier's per-DoF armature) is generalized inertia with no body
    // behind it, so the bodies' momentum misses the rotors' share (measured
    // 4.7e-5 angular at both steps here, ~400x below the tolerance).
    const ARMATURE_FLOOR: f64 = 1e-4;
    let first_order = |d1: f64, d2: f64| d2 < 0.7 * d1 || d1.max(d2) < ARMATURE_FLOOR;
    assert!(first_order(a1, a2), "angular drift {a1:.3e} -> {a2:.3e}");
    assert!(first_order(l1, l2), "linear drift {l1:.3e} -> {l2:.3e}");
}

/// The replay's loop, reduced: servo, links, an external torque `leak` (N·m,
/// world) on the base, booked as impulse or not. Returns the worst drift.
fn run_with_base_torque(leak: Vector3<f64>, booked: bool) -> Drift {
    let dt = 2e-3;
    let s = settings(dt);
    let (_, model) = robot("popup_space7");
    let plan = motion_plan(&model, &q0(), AMP, T_MOVE, [0.0; 3], 50e3);
    let mut sim = build_robot(&model, &plan, None, &Defects::default(), &s).expect("build");
    let mut servo = Servo::new(&sim, &s.control);
    let reference = Reference::from_plan(&plan);
    let mut mon = MomentumMonitor::default();
    let mut worst = Drift::default();
    let steps = ((T_MOVE + 0.3) / dt).round() as usize;
    for step in 0..steps {
        let t = (step + 1) as f64 * dt;
        let (q, qd) = sim.joint_state();
        for (_, b) in sim.world.bodies.iter_mut() {
            b.reset_forces(false);
            b.reset_torques(false);
        }
        servo
            .apply(&mut sim, &reference.at(t), &q, &qd, dt, &[])
            .unwrap();
        let b = &mut sim.world.bodies[sim.base];
        let c = to_na(b.center_of_mass());
        b.add_torque(to_vec(&leak), true);
        if booked {
            mon.book(Vector3::zeros(), c, leak, dt);
        }
        for l in &sim.links {
            l.flex
                .prepare_step(&mut sim.world.multibody_joints)
                .expect("links");
        }
        sim.world.step();
        if step == 0 {
            sim.reset_dof_parameters().expect("dofs");
            continue;
        }
        let d = mon.check(&momentum(&sim, &[]));
        assert!(d.meaningful || step < 10);
        worst.linear = worst.linear.max(d.linear);
        worst.angular = worst.angular.max(d.angular);
    }
    println!("leak {leak:?} booked {booked}: {worst:?}");
    worst
}

#[test]
fn unbooked_base_torque_is_detected_at_the_default_tolerance() {
    let tol = Tolerances::default().momentum_drift;
    // 5 N·m for 1.3 s: 6.5 N·m·s, a few per cent of the part sum S_L.
    let leak = Vector3::new(0.0, 5.0, 0.0);
    let booked = run_with_base_torque(leak, true);
    for d in [booked.angular, booked.linear] {
        assert!(
            d < DRIFT_PER_STEP * 2e-3 && d < 0.5 * tol,
            "booked: {booked:?}"
        );
    }
    let leaked = run_with_base_torque(leak, false);
    assert!(leaked.angular > tol, "leak not detected: {leaked:?}");
    // A pure couple: the linear bookkeeping is untouched.
    assert!(leaked.linear < 0.5 * tol, "leaked: {leaked:?}");
}
