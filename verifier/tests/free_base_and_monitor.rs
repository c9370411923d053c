//! A flexible link on a free-floating base keeps its springs and damping when
//! rapier turns the root into a 6-DoF free joint; the load monitor reports
//! the collapse of an overloaded PRBM link with its time and place.

use popup_verifier::flex::{
    attach_flexible_link, attach_prbm_link, Attachment, FlexLinkSpec, FlexSettings, LinkLimits,
    LoadMonitor, PrbmPlacement, PrbmSpec, RootStub,
};
use rapier3d_f64::math::{Pose, Vector};
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::prelude::*;

#[test]
fn free_base_root_keeps_link_springs_and_damping() {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    let base = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                500.0,
                Vector::new(100.0, 100.0, 100.0),
            ))
            .can_sleep(false),
    );
    let mut spec = FlexLinkSpec::tube("link1", 4.0, 0.085, 0.002, 75e9, 75e9 / 2.6, 1400.0);
    spec.beta = 0.01;
    let at = Attachment {
        parent: base,
        root_in_parent: Pose::IDENTITY,
    };
    let link = attach_flexible_link(
        &mut world.bodies,
        &mut world.multibody_joints,
        at,
        &spec,
        &FlexSettings::default(),
    )
    .unwrap();
    world.step();
    // Re-apply after the layout change, as documented, then check every DoF.
    link.apply_parameters(&mut world.multibody_joints).unwrap();
    let kb = spec.ei() / 0.4;
    for st in &link.stations {
        for el in &st.elements {
            let (mb, id) = world.multibody_joints.get(el.handle).unwrap();
            let l = mb.link(id).unwrap();
            assert!(mb.ndofs() >= 6 + 30, "root not free: {} dofs", mb.ndofs());
            for d in &el.dofs {
                let c = mb.damping()[l.assembly_id() + d.local_dof];
                let (k, _) = l.joint.spring(d.spatial);
                assert!(
                    (c - spec.beta * k).abs() < 1e-9 * k,
                    "damping {c} vs {}",
                    spec.beta * k
                );
                if d.spatial > 3 {
                    assert!((k - kb).abs() < 1e-9 * kb);
                }
            }
        }
    }
    // A tip push makes the whole system (base included) move; momentum stays ~0.
    let tip = link.tip_body();
    world.bodies[tip].add_force(Vector::new(0.0, 100.0, 0.0), true);
    world.step();
    world.bodies[tip].reset_forces(true);
    // The impulse F·dt, against which the momentum is checked once the body
    // velocities have been synced (one step later).
    let p0 = Vector::new(0.0, 100.0 * world.integration_parameters.dt, 0.0);
    for _ in 0..200 {
        link.prepare_step(&mut world.multibody_joints).unwrap();
        world.step();
    }
    let p1 = total_momentum(&world);
    println!("free base: impulse {p0:?}, momentum after 0.2 s {p1:?}");
    assert!((p1 - p0).length() < 1e-3 * p0.length(), "{p0:?} -> {p1:?}");
}

fn total_momentum(world: &PhysicsWorld) -> Vector {
    world
        .bodies
        .iter()
        .map(|(_, b)| b.linvel() * b.mass())
        .fold(Vector::ZERO, |a, b| a + b)
}

#[test]
fn monitor_reports_prbm_collapse_time_and_place() {
    let mc = 12.0;
    let spec = PrbmSpec {
        name: "link2".into(),
        length: 0.6,
        radius: 0.055,
        mass_per_length: 0.3,
        tip_mass: 0.5,
        placement: PrbmPlacement::At(0.03),
        stiffness: 348.0,
        damping: 0.463,
        collapse_moment: Some(mc),
    };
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
        &spec,
        RootStub::LeaveToCaller,
    )
    .unwrap();
    let mut mon = LoadMonitor::default();
    let id = mon
        .add_link(
            "link2",
            LinkLimits {
                wrinkling: mc / 2.0,
                collapse: mc,
            },
        )
        .unwrap();
    world.step();
    let f = 1.5 * mc / 0.57;
    for i in 0..500 {
        let tip = (*world.bodies[link.tip_body()].position() * link.tip_in_body).translation;
        let b = &mut world.bodies[link.tip_body()];
        b.reset_forces(true);
        b.reset_torques(true);
        b.add_force_at_point(Vector::new(0.0, 0.0, f), tip, true);
        link.prepare_step(&mut world.multibody_joints).unwrap();
        world.step();
        let loads = link.loads(&world.multibody_joints).unwrap();
        mon.record(id, (i + 1) as f64 * 2e-3, &loads);
    }
    let p = mon.peak(id).unwrap();
    println!("monitor peak: {p:?}");
    assert_eq!(p.x, 0.03);
    // Spring moment saturated at M_c; the damper adds c·q̇ while folding.
    assert!(p.ratio_collapse >= 1.0 && p.ratio_collapse < 1.5, "{p:?}");
    assert!((p.ratio_wrinkling - 2.0 * p.ratio_collapse).abs() < 1e-12);
    assert!(p.time > 0.0 && p.time < 1.0);
}
