//! The base-reaction constraint (`base_force`, `base_torque`) against closed forms: a
//! two-link planar arm with point masses, stretched along x, whose root wrench is the
//! Newton–Euler of its tip mass, moved about a bus COM behind the base.

use nalgebra::{DVector, Vector3};
use popup_planner::timescale::closed_form::TwoLinkArm;
use popup_planner::timescale::constraints::base_reaction::{
    about_point, station_keeping_allowance, STATION_KEEPING_FRACTION,
};
use popup_planner::timescale::*;

/// q(s) = s·[Δ, 0]: q′ = [Δ, 0], q″ = 0.
struct Line(f64);

impl JointPath for Line {
    fn ndof(&self) -> usize {
        2
    }
    fn eval_into(
        &self,
        s: f64,
        q: &mut DVector<f64>,
        dq: &mut DVector<f64>,
        ddq: &mut DVector<f64>,
    ) {
        q[0] = s * self.0;
        q[1] = 0.0;
        dq[0] = self.0;
        dq[1] = 0.0;
        ddq.fill(0.0);
    }
}

fn rows_at(c: &dyn Constraint, arm: &TwoLinkArm, path: &Line, s: f64) -> PointRows {
    let pt = PathPoint::evaluate(path, Some(arm), c.needs(), s);
    let mut rows = PointRows::default();
    c.emit(&pt, 0, &mut rows);
    rows
}

#[test]
fn rows_match_the_closed_form_of_a_tip_mass() {
    // only the tip mass (m1 = 0), stretched along x: total length L
    let (m, l1, l2) = (1000.0, 4.0, 4.0);
    let arm = TwoLinkArm {
        m1: 0.0,
        m2: m,
        l1,
        l2,
        gravity: 0.0,
    };
    let big_l = l1 + l2;
    let delta = 0.3;
    let path = Line(delta);
    // the bus COM e = 1.5 m behind the base along −x: lever L + e for the tangential force
    let e = 1.5;
    let c = Vector3::new(-e, 0.0, 0.0);
    let torque = BaseReaction::torque(c, 10.0);
    let force = BaseReaction::force(10.0);
    assert_eq!(torque.name(), "base_torque");
    assert_eq!(force.name(), "base_force");
    for (a, b) in [(0.01, 0.0), (0.0, 0.02), (-0.004, 0.05)] {
        let rt = rows_at(&torque, &arm, &path, 0.0);
        let rf = rows_at(&force, &arm, &path, 0.0);
        assert_eq!((rt.cones.len(), rf.cones.len()), (1, 1));
        // at q = 0: q̈1 = Δ a gives the tip a tangential acceleration Δ a L (+y), q̇1² = Δ² b
        // a centripetal one Δ² b L (−x). Torque about c: only the tangential force, lever
        // L + e: |T| = m (Δ a L)(L + e) = m·a_tip·d.
        let a_tip = delta * a * big_l;
        let want_t = m * a_tip.abs() * (big_l + e);
        let want_f = m * big_l * (delta * delta * a * a + delta.powi(4) * b * b).sqrt();
        let got_t = rt.cones[0].norm(a, b);
        let got_f = rf.cones[0].norm(a, b);
        assert!(
            (got_t - want_t).abs() <= 1e-9 * want_t.max(1.0),
            "a {a} b {b}: torque {got_t} vs {want_t}"
        );
        assert!(
            (got_f - want_f).abs() <= 1e-9 * want_f.max(1.0),
            "a {a} b {b}: force {got_f} vs {want_f}"
        );
        assert_eq!(rt.cones[0].bound, 10.0);
    }
}

#[test]
fn torque_moves_to_the_point_by_minus_c_cross_f() {
    let w = nalgebra::Vector6::new(1.0, 2.0, 3.0, 0.0, 5.0, 0.0);
    let c = Vector3::new(-2.0, 0.0, 0.0);
    let moved = about_point(&w, &c);
    // T_c = T_o − c × F = (1, 2, 3) − (−2, 0, 0) × (0, 5, 0) = (1, 2, 3 + 10)
    assert_eq!(moved, nalgebra::Vector6::new(1.0, 2.0, 13.0, 0.0, 5.0, 0.0));
}

#[test]
fn allowance_is_the_smaller_of_authority_and_drift() {
    let w = 2.0 * std::f64::consts::PI * 0.1;
    let ((f, f_drift), (t, t_drift)) =
        station_keeping_allowance(1500.0, 1000.0, w, 44.0, 44.0, 0.1, 0.0349);
    let drift_f = STATION_KEEPING_FRACTION * 1500.0 * w * w * 0.1;
    let drift_t = STATION_KEEPING_FRACTION * 1000.0 * w * w * 0.0349;
    assert!((f - drift_f).abs() < 1e-12 && f_drift, "{f}");
    assert!((t - drift_t).abs() < 1e-12 && t_drift, "{t}");
    // a stiff loop: the thrusters set it
    let ((f, f_drift), _) =
        station_keeping_allowance(1500.0, 1000.0, 10.0 * w, 44.0, 44.0, 0.1, 0.0349);
    assert!(f == 44.0 && !f_drift);
    assert!(BaseReaction::force(0.0).check(2, None).is_err());
}

#[test]
fn a_tight_bus_slows_the_motion_and_binds() {
    // time-optimal rest-to-rest on the line with and without the reaction bound
    let arm = TwoLinkArm {
        m1: 0.0,
        m2: 100.0,
        l1: 1.0,
        l2: 1.0,
        gravity: 0.0,
    };
    let path = CubicSpline2::line(0.5);
    let grid = uniform_grid(0.0, 1.0, 60);
    let base: Vec<Box<dyn Constraint>> = vec![
        Box::new(JointVelocity::new(vec![1.0, 1.0])),
        Box::new(JointAcceleration::new(vec![0.5, 0.5])),
    ];
    let free = time_scale(
        &path.0,
        Some(&arm),
        &base,
        &grid,
        &TimeScalingSettings::default(),
    )
    .unwrap();
    let mut held = base;
    held.push(Box::new(BaseReaction::torque(Vector3::zeros(), 5.0)));
    let slow = time_scale(
        &path.0,
        Some(&arm),
        &held,
        &grid,
        &TimeScalingSettings::default(),
    )
    .unwrap();
    assert!(free.is_optimal() && slow.is_optimal());
    // the free plan peaks at τ = m L² q̈ = 100·4·0.5 = 200 N·m; with 5 N·m it takes longer
    assert!(
        slow.duration > 3.0 * free.duration,
        "{} vs {}",
        slow.duration,
        free.duration
    );
}

struct CubicSpline2(popup_planner::spline::CubicSpline);

impl CubicSpline2 {
    fn line(len: f64) -> Self {
        let pts: Vec<DVector<f64>> = (0..5)
            .map(|i| DVector::from_vec(vec![len * i as f64 / 4.0, 0.0]))
            .collect();
        Self(popup_planner::spline::CubicSpline::not_a_knot_uniform(&pts).unwrap())
    }
}
