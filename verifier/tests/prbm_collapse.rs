//! PRBM with a saturating spring (Fig. 3.15): below M_c the link is linear,
//! beyond M_c the deflection runs away while the joint moment stays at M_c.

use popup_verifier::flex::{
    attach_prbm_link, Attachment, FlexLink, PrbmPlacement, PrbmSpec, RootStub, StiffnessPoint,
    StiffnessTable,
};
use rapier3d_f64::math::{Pose, Vector};
use rapier3d_f64::prelude::*;

/// Link v2-like PRBM: L = 0.6 m, l1 = 30 mm, k and c from a Table 3.2-style
/// table at 30 kPa, M_c = 12 N·m (Wielgosz at 30 kPa, Sec. 3.1).
const MC: f64 = 12.0;

thread_local! {
    /// Fold angle of the last `settle_along` (angle between tip and root axes).
    static FOLD: std::cell::Cell<f64> = const { std::cell::Cell::new(0.0) };
}

fn spec() -> PrbmSpec {
    let table = StiffnessTable {
        points: vec![
            StiffnessPoint {
                pressure: 10e3,
                stiffness: 296.0,
                damping: 0.557,
            },
            StiffnessPoint {
                pressure: 20e3,
                stiffness: 346.0,
                damping: 0.547,
            },
            StiffnessPoint {
                pressure: 30e3,
                stiffness: 348.0,
                damping: 0.463,
            },
        ],
    };
    let mut s = PrbmSpec::from_table(
        "link2",
        0.6,
        0.055,
        0.3,
        PrbmPlacement::At(0.03),
        &table,
        30e3,
        Some(MC),
    )
    .expect("spec");
    s.tip_mass = 0.5;
    s
}

/// Settled joint deflection and spring moment about z under a tip force
/// F ŷ kept at the (moving) tip point.
fn settle(force: f64) -> (f64, f64, FlexLink) {
    let (d, m, link) = settle_along(Vector::new(0.0, force, 0.0));
    assert!(d[1].abs() < 1e-9, "out-of-plane deflection {d:?}");
    (d[2], m[2], link)
}

/// Settled [x, y, z] deflections and moments under a tip force `force`
/// kept at the (moving) tip point.
fn settle_along(force: Vector) -> ([f64; 3], [f64; 3], FlexLink) {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = 2e-3;
    world.integration_parameters.num_solver_iterations = 1;
    let base = world.bodies.insert(RigidBodyBuilder::fixed());
    let at = Attachment {
        parent: base,
        root_in_parent: Pose::IDENTITY,
    };
    let link = attach_prbm_link(
        &mut world.bodies,
        &mut world.multibody_joints,
        at,
        &spec(),
        RootStub::OwnBody,
    )
    .expect("build");
    world.step();
    for _ in 0..2000 {
        let tip = (*world.bodies[link.tip_body()].position() * link.tip_in_body).translation;
        let b = &mut world.bodies[link.tip_body()];
        b.reset_forces(true);
        b.reset_torques(true);
        b.add_force_at_point(force, tip, true);
        link.prepare_step(&mut world.multibody_joints).unwrap();
        world.step();
    }
    let loads = link.loads(&world.multibody_joints).unwrap();
    assert_eq!(loads.len(), 1);
    let axis = link.tip_pose(&world.bodies).unwrap().rotation * Vector::X;
    FOLD.with(|c| c.set(axis.x.clamp(-1.0, 1.0).acos()));
    (loads[0].deflection, loads[0].moment, link)
}

#[test]
fn below_collapse_the_prbm_link_is_linear() {
    let s = spec();
    let l2 = s.length - s.l1();
    let f = 0.8 * MC / l2;
    let (delta, m, _) = settle(f);
    // Small-angle statics: k δ = F l2 cos δ.
    let want = f * l2 * delta.cos() / s.stiffness;
    println!("linear: δ = {delta:.5} rad (want {want:.5}), M = {m:.4} N·m");
    assert!(((delta - want) / want).abs() < 1e-3, "{delta} vs {want}");
    assert!(((-m - s.stiffness * delta) / m).abs() < 1e-3);
}

#[test]
fn beyond_collapse_deflection_runs_away_at_constant_moment() {
    let s = spec();
    let l2 = s.length - s.l1();
    let f = 1.2 * MC / l2;
    let (delta, m, _) = settle(f);
    let delta_c = MC / s.stiffness;
    // The linear spring would stop at 1.2 δ_c; saturated, the link folds until
    // the load's lever arm has shrunk to M_c: F l2 cos δ = M_c.
    let want = (MC / (f * l2)).acos();
    println!(
        "collapse: δ = {delta:.4} rad = {:.1} δ_c (linear would be {:.4}), equilibrium {want:.4}, M = {m:.4} N·m",
        delta / delta_c,
        1.2 * delta_c
    );
    assert!(
        delta > 10.0 * delta_c,
        "no runaway: δ = {delta}, δ_c = {delta_c}"
    );
    assert!((delta - want).abs() < 0.02 * want, "{delta} vs {want}");
    assert!((m.abs() - MC).abs() < 0.01 * MC, "moment {m} not at M_c");
}

/// The L/3 PRBM with k = 4EI/(3L) (Sec. 2.4.1) reproduces the Euler–Bernoulli
/// tip deflection F L³/(3EI) and tip rotation F L²/(2EI) of the 4 m tube.
#[test]
fn third_length_prbm_matches_euler_bernoulli_tip() {
    use popup_verifier::flex::section::{
        cantilever_tip_deflection, cantilever_tip_rotation, prbm_third_length_stiffness,
        tube_area_moment, tube_mass_per_length,
    };
    let (l, r, t) = (4.0, 0.085, 0.002);
    let ei = 75e9 * tube_area_moment(r, t);
    let spec = PrbmSpec {
        name: "tube".into(),
        length: l,
        radius: r,
        mass_per_length: tube_mass_per_length(r, t, 1400.0),
        tip_mass: 0.0,
        placement: PrbmPlacement::ThirdLength,
        stiffness: prbm_third_length_stiffness(ei, l),
        damping: 0.02 * prbm_third_length_stiffness(ei, l),
        collapse_moment: None,
    };
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = 0.01;
    world.integration_parameters.num_solver_iterations = 1;
    let base = world.bodies.insert(RigidBodyBuilder::fixed());
    let at = Attachment {
        parent: base,
        root_in_parent: Pose::IDENTITY,
    };
    let link = attach_prbm_link(
        &mut world.bodies,
        &mut world.multibody_joints,
        at,
        &spec,
        RootStub::OwnBody,
    )
    .unwrap();
    world.step();
    let f = 100.0;
    for _ in 0..150 {
        let tip = (*world.bodies[link.tip_body()].position() * link.tip_in_body).translation;
        let b = &mut world.bodies[link.tip_body()];
        b.reset_forces(true);
        b.reset_torques(true);
        b.add_force_at_point(Vector::new(0.0, f, 0.0), tip, true);
        world.step();
    }
    let tip = *world.bodies[link.tip_body()].position() * link.tip_in_body;
    let ev = tip.translation.y / cantilever_tip_deflection(f, l, ei) - 1.0;
    let er = tip.rotation.to_scaled_axis().z / cantilever_tip_rotation(f, l, ei) - 1.0;
    println!(
        "L/3 PRBM: tip deflection err {:+.3}%, rotation err {:+.3}%",
        100.0 * ev,
        100.0 * er
    );
    assert!(ev.abs() < 0.01 && er.abs() < 0.01, "{ev} {er}");
}

/// Regression: saturating each bending axis on its own let a 45° load carry
/// √2 M_c; the collapse moment bounds the bending moment vector instead.
#[test]
fn oblique_overload_collapses_at_the_moment_magnitude() {
    let s = spec();
    let l2 = s.length - s.l1();
    let f = 1.2 * MC / l2;
    let dir = Vector::new(0.0, 1.0, 1.0).normalize();
    let (d, m, _) = settle_along(dir * f);
    // The fold angle is the angle between the distal body's axis and the root's
    // (the two revolute angles compose as Euler angles, not as a vector).
    let delta = FOLD.with(|c| c.get());
    let moment = m[1].hypot(m[2]);
    let want = (MC / (f * l2)).acos();
    println!("oblique collapse: δ = {delta:.4} rad (equilibrium {want:.4}), |M| = {moment:.4} N·m");
    assert!(delta > 10.0 * MC / s.stiffness, "no runaway: {d:?}");
    // Within 15 %: at a ~30° oblique fold the y-then-z revolute pair's locked
    // (third) axis leans off the tube axis and carries part of the load
    // moment as a constraint reaction, so the fold stops short of the ideal
    // (measured 0.526 vs 0.586 rad). In-plane folds are exact (test above).
    assert!((delta - want).abs() < 0.15 * want, "{delta} vs {want}");
    assert!((moment - MC).abs() < 0.01 * MC, "|M| = {moment}");
    // Bends toward the load: about −y about as much as about +z (the Euler
    // composition of the pair skews it by ~5 % at this fold).
    assert!((d[1] + d[2]).abs() < 0.1 * delta, "{d:?}");
}
