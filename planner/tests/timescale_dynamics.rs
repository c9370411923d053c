//! The closed-form test systems against textbook formulas, and the rows the
//! dynamic constraints emit.
use nalgebra::DVector;
use popup_planner::timescale::closed_form::{Pendulum, TwoLinkArm};
use popup_planner::timescale::*;

#[test]
fn two_link_newton_euler_equals_lagrangian_m_c_g() {
    let arm = TwoLinkArm {
        m1: 1.3,
        m2: 0.7,
        l1: 0.6,
        l2: 0.45,
        gravity: 9.81,
    };
    let (m1, m2, l1, l2, g) = (arm.m1, arm.m2, arm.l1, arm.l2, arm.gravity);
    let cases: [([f64; 2], [f64; 2], [f64; 2]); 2] = [
        ([0.3, -0.7], [1.1, -0.4], [0.5, 2.0]),
        ([-1.2, 2.1], [-0.3, 0.9], [-1.5, 0.2]),
    ];
    for &(q, v, w) in &cases {
        let (c1, c2, c12, s2) = (q[0].cos(), q[1].cos(), (q[0] + q[1]).cos(), q[1].sin());
        let m11 = m1 * l1 * l1 + m2 * (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * c2);
        let m12 = m2 * (l2 * l2 + l1 * l2 * c2);
        let m22 = m2 * l2 * l2;
        let h = m2 * l1 * l2 * s2;
        let g1 = (m1 + m2) * g * l1 * c1 + m2 * g * l2 * c12;
        let g2 = m2 * g * l2 * c12;
        let tau1 = m11 * w[0] + m12 * w[1] - h * (2.0 * v[0] * v[1] + v[1] * v[1]) + g1;
        let tau2 = m12 * w[0] + m22 * w[1] + h * v[0] * v[0] + g2;
        let got = arm.inverse_dynamics(q, v, w, true).tau;
        assert!(
            (got[0] - tau1).abs() < 1e-12 && (got[1] - tau2).abs() < 1e-12,
            "{got:?} vs {tau1} {tau2}"
        );
    }
}

#[test]
fn stage_loads_are_affine_in_a_and_b() {
    // τ(a, b) = τ_a a + τ_b b + τ_c must equal inverse dynamics at q̇ = q′√b, q̈ = q′a + q″b.
    let arm = TwoLinkArm {
        m1: 1.3,
        m2: 0.7,
        l1: 0.6,
        l2: 0.45,
        gravity: 9.81,
    };
    let q = DVector::from_row_slice(&[0.4, 0.9]);
    let dq = DVector::from_row_slice(&[-0.8, 1.3]);
    let ddq = DVector::from_row_slice(&[2.0, -0.6]);
    let loads = arm.loads(&q, &dq, &ddq);
    for &(a, b) in &[(0.7f64, 2.5f64), (-3.0, 0.1)] {
        let sd = f64::sqrt(b);
        let v = [dq[0] * sd, dq[1] * sd];
        let w = [dq[0] * a + ddq[0] * b, dq[1] * a + ddq[1] * b];
        let id = arm.inverse_dynamics([q[0], q[1]], v, w, true);
        for j in 0..2 {
            let t = loads.tau[0][j] * a + loads.tau[1][j] * b + loads.tau[2][j];
            assert!((t - id.tau[j]).abs() < 1e-12);
            // bending about z at the root of link j+1 is the joint torque
            let sec = loads.sections[j][0] * a + loads.sections[j][1] * b + loads.sections[j][2];
            assert!((sec[2] - id.tau[j]).abs() < 1e-12 && sec[1].abs() < 1e-15);
        }
    }
}

#[test]
fn end_effector_derivatives_match_finite_differences_along_a_path() {
    let arm = TwoLinkArm {
        m1: 1.0,
        m2: 1.0,
        l1: 0.6,
        l2: 0.45,
        gravity: 0.0,
    };
    let path = |s: f64| [0.3 + 0.8 * s - 0.2 * s * s, -0.5 + 1.1 * s * s];
    let d1 = |s: f64| DVector::from_row_slice(&[0.8 - 0.4 * s, 2.2 * s]);
    let d2 = DVector::from_row_slice(&[-0.4, 2.2]);
    let s0 = 0.4;
    let h = 1e-4;
    let q = DVector::from_row_slice(&path(s0));
    let fd = arm.ee(&q, &d1(s0), &d2);
    let tip = |s: f64| arm.tip(path(s));
    let p1 = (tip(s0 + h) - tip(s0 - h)) / (2.0 * h);
    let p2 = (tip(s0 + h) - tip(s0) * 2.0 + tip(s0 - h)) / (h * h);
    assert!((fd.p1.x - p1.x).abs() < 1e-7 && (fd.p1.y - p1.y).abs() < 1e-7);
    assert!((fd.p2.x - p2.x).abs() < 1e-5 && (fd.p2.y - p2.y).abs() < 1e-5);
    // ω = q̇1 + q̇2, ω̇ = q̈1 + q̈2 → w1 = q1′ + q2′, w2 = q1″ + q2″
    assert!((fd.w1.z - (d1(s0)[0] + d1(s0)[1])).abs() < 1e-15);
    assert!((fd.w2.z - 1.8).abs() < 1e-15);
}

#[test]
fn pendulum_rows_are_the_closed_form_torque_and_bending() {
    let pend = Pendulum {
        mass: 2.0,
        length: 0.5,
        gravity: 9.81,
    };
    let q = DVector::from_element(1, 0.3);
    let dq = DVector::from_element(1, 1.5);
    let ddq = DVector::from_element(1, -2.0);
    let pt = PathPoint {
        s: 0.0,
        q: q.clone(),
        dq: dq.clone(),
        ddq: ddq.clone(),
        loads: Some(pend.loads(&q, &dq, &ddq)),
        ee: Some(pend.ee(&q, &dq, &ddq)),
    };
    let mut rows = PointRows::default();
    JointTorque::peak(vec![7.0]).emit(&pt, 3, &mut rows);
    Wrinkling::new(vec![4.0]).emit(&pt, 4, &mut rows);
    EeAcceleration {
        linear: Some(2.0),
        angular: Some(5.0),
    }
    .emit(&pt, 5, &mut rows);
    let (m, l, g) = (2.0, 0.5, 9.81);
    let r = rows.linear[0];
    assert!((r.ca - m * l * l * 1.5).abs() < 1e-12);
    assert!((r.cb - m * l * l * -2.0).abs() < 1e-12);
    assert!((r.c - m * g * l * 0.3f64.cos()).abs() < 1e-12);
    assert_eq!((r.lo, r.hi, r.source), (-7.0, 7.0, 3));
    let (a, b) = (0.4, 1.7);
    let tau = m * l * l * (1.5 * a - 2.0 * b) + m * g * l * 0.3f64.cos();
    assert!((rows.cones[0].norm(a, b) - tau.abs()).abs() < 1e-12);
    // |p̈| of a point on a circle: L·√((q̈)² + (q̇²)²)
    let (qd2, qdd) = (1.5 * 1.5 * b, 1.5 * a - 2.0 * b);
    assert!((rows.cones[1].norm(a, b) - l * (qdd * qdd + qd2 * qd2).sqrt()).abs() < 1e-12);
    assert!((rows.cones[2].norm(a, b) - qdd.abs()).abs() < 1e-12);
    assert_eq!(JointTorque::peak(vec![1.0]).name(), "joint_torque_peak");
}
