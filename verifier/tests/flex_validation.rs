//! Validation of the distributed flexible-link model against Euler–Bernoulli
//! closed forms: a 4 m Vectran tube (r = 85 mm, t = 2 mm, E = 75 GPa,
//! ρ = 1400 kg/m³), cantilevered, gravity-free, n = 10.

use popup_verifier::flex::section::{
    cantilever_first_frequency, cantilever_tip_deflection, cantilever_tip_rotation, shaft_twist,
};
use popup_verifier::flex::{
    attach_flexible_link, Attachment, FlexLink, FlexLinkSpec, FlexSettings, VirtualJointKind,
};
use rapier3d_f64::math::{Pose, Vector};
use rapier3d_f64::prelude::*;

const L: f64 = 4.0;

fn tube() -> FlexLinkSpec {
    FlexLinkSpec::tube("tube", L, 0.085, 0.002, 75e9, 75e9 / 2.6, 1400.0)
}

struct Rig {
    world: PhysicsWorld,
    link: FlexLink,
}

fn rig(joint: VirtualJointKind, beta: f64, dt: f64, substeps: usize) -> Rig {
    rig_n(joint, 10, beta, dt, substeps)
}

fn rig_n(joint: VirtualJointKind, n: usize, beta: f64, dt: f64, substeps: usize) -> Rig {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = dt;
    world.integration_parameters.num_solver_iterations = substeps;
    let base = world.bodies.insert(RigidBodyBuilder::fixed());
    let mut spec = tube();
    spec.beta = beta;
    let settings = FlexSettings {
        joint,
        n_segments: n,
        ..FlexSettings::default()
    };
    let at = Attachment {
        parent: base,
        root_in_parent: Pose::IDENTITY,
    };
    let link = attach_flexible_link(
        &mut world.bodies,
        &mut world.multibody_joints,
        at,
        &spec,
        &settings,
    )
    .expect("build");
    let mut r = Rig { world, link };
    // One unloaded step: rapier computes the bodies' mass properties (and so
    // the centres of mass `add_force_at_point` needs) during the first step.
    r.step();
    r
}

impl Rig {
    fn step(&mut self) {
        self.link
            .prepare_step(&mut self.world.multibody_joints)
            .expect("prepare");
        self.world.step();
    }
    fn tip_pose(&self) -> Pose {
        *self.world.bodies[self.link.tip_body()].position() * self.link.tip_in_body
    }
    fn push_tip(&mut self, force: Vector, torque: Vector) {
        let p = self.tip_pose().translation;
        let b = &mut self.world.bodies[self.link.tip_body()];
        b.add_force_at_point(force, p, true);
        b.add_torque(torque, true);
    }
    fn release(&mut self) {
        let b = &mut self.world.bodies[self.link.tip_body()];
        b.reset_forces(true);
        b.reset_torques(true);
    }
}

fn rel(got: f64, want: f64) -> f64 {
    (got - want) / want
}

/// Static tip response to a tip force along `dir` (y or z) and a torque about x.
fn statics(joint: VirtualJointKind, force: Vector, torque: f64) -> (Vector, Vector) {
    let mut r = rig(joint, 0.02, 0.01, 1);
    r.push_tip(force, Vector::new(torque, 0.0, 0.0));
    for _ in 0..150 {
        r.step();
    }
    let tip = r.tip_pose();
    (tip.translation, tip.rotation.to_scaled_axis())
}

fn check_bending(joint: VirtualJointKind) {
    let spec = tube();
    let f = 100.0;
    let v = cantilever_tip_deflection(f, L, spec.ei());
    let th = cantilever_tip_rotation(f, L, spec.ei());
    // Force along +y: deflection +y, rotation +z.
    let (p, rot) = statics(joint, Vector::new(0.0, f, 0.0), 0.0);
    let (ey, ty) = (rel(p.y, v), rel(rot.z, th));
    // Force along +z: deflection +z, rotation −y.
    let (p, rot) = statics(joint, Vector::new(0.0, 0.0, f), 0.0);
    let (ez, tz) = (rel(p.z, v), rel(-rot.y, th));
    println!(
        "{joint:?}: tip deflection err y {:+.3}% z {:+.3}%, tip rotation err {:+.3}% {:+.3}%",
        100.0 * ey,
        100.0 * ez,
        100.0 * ty,
        100.0 * tz
    );
    for e in [ey, ez, ty, tz] {
        assert!(e.abs() < 0.01, "{joint:?}: relative error {e}");
    }
    // The lumped model's own prediction: deflection −1/(4n²), rotation exact.
    assert!(
        (ey + 0.0025).abs() < 5e-4 && (ez + 0.0025).abs() < 5e-4,
        "{ey} {ez}"
    );
}

fn check_torsion(joint: VirtualJointKind) {
    let spec = tube();
    let t = 200.0;
    let phi = shaft_twist(t, L, spec.gj());
    let (_, rot) = statics(joint, Vector::ZERO, t);
    let e = rel(rot.x, phi);
    println!("{joint:?}: twist err {:+.4}%", 100.0 * e);
    assert!(e.abs() < 0.01, "{joint:?}: twist error {e}");
}

/// First bending frequency from a free vibration: release a static tip
/// deflection and time the upward zero crossings of the tip deflection.
fn first_frequency(joint: VirtualJointKind, along_z: bool) -> f64 {
    first_frequency_with(joint, along_z, 10, 1e-3, 4)
}

fn first_frequency_with(
    joint: VirtualJointKind,
    along_z: bool,
    n: usize,
    dt: f64,
    substeps: usize,
) -> f64 {
    let mut r = rig_n(joint, n, 1e-4, dt, substeps);
    let dir = if along_z { Vector::Z } else { Vector::Y };
    // Quasi-static preload with heavy damping, then switch damping off.
    r.push_tip(dir * 100.0, Vector::ZERO);
    let mut damped = r.link.clone();
    for st in &mut damped.stations {
        for el in &mut st.elements {
            for d in &mut el.dofs {
                d.law.damping = 0.02 * d.law.stiffness;
            }
        }
    }
    damped
        .apply_parameters(&mut r.world.multibody_joints)
        .unwrap();
    for _ in 0..200 {
        r.step();
    }
    r.link
        .apply_parameters(&mut r.world.multibody_joints)
        .unwrap();
    r.release();
    let mut crossings = Vec::new();
    let mut prev = r.tip_pose().translation.dot(dir);
    let mut t = 0.0;
    while t < 0.45 {
        r.step();
        t += dt;
        let y = r.tip_pose().translation.dot(dir);
        if prev < 0.0 && y >= 0.0 {
            crossings.push(t - dt * y / (y - prev));
        }
        prev = y;
    }
    assert!(crossings.len() >= 5, "too few crossings: {crossings:?}");
    let periods = (crossings.len() - 1) as f64;
    periods / (crossings[crossings.len() - 1] - crossings[0])
}

fn check_frequency(joint: VirtualJointKind, along_z: bool) {
    let spec = tube();
    let f_eb = cantilever_first_frequency(spec.ei(), spec.mass_per_length, L);
    let f = first_frequency(joint, along_z);
    let e = rel(f, f_eb);
    println!(
        "{joint:?} ({}): f1 = {f:.4} Hz vs EB {f_eb:.4} Hz, err {:+.3}%",
        if along_z { "xz" } else { "xy" },
        100.0 * e
    );
    assert!(e.abs() < 0.01, "{joint:?}: frequency error {e}");
}

#[test]
fn spherical_matches_euler_bernoulli_bending_both_planes() {
    check_bending(VirtualJointKind::Spherical);
}

#[test]
fn bending_pair_matches_euler_bernoulli_bending_both_planes() {
    check_bending(VirtualJointKind::BendingPair);
}

#[test]
fn cardan_matches_euler_bernoulli_bending_both_planes() {
    check_bending(VirtualJointKind::Cardan);
}

#[test]
fn spherical_matches_shaft_twist() {
    check_torsion(VirtualJointKind::Spherical);
}

#[test]
fn cardan_matches_shaft_twist() {
    check_torsion(VirtualJointKind::Cardan);
}

#[test]
fn bending_pair_first_frequency_both_planes() {
    check_frequency(VirtualJointKind::BendingPair, false);
    check_frequency(VirtualJointKind::BendingPair, true);
}

#[test]
fn spherical_first_frequency() {
    check_frequency(VirtualJointKind::Spherical, false);
    check_frequency(VirtualJointKind::Spherical, true);
}

/// The moments read at the virtual joints equal the beam's M(x) = F (L − x).
#[test]
fn joint_moments_match_tip_load_moment_line() {
    for joint in [VirtualJointKind::Spherical, VirtualJointKind::BendingPair] {
        let mut r = rig(joint, 0.02, 0.01, 1);
        let f = 100.0;
        r.push_tip(Vector::new(0.0, f, 0.0), Vector::ZERO);
        for _ in 0..150 {
            r.step();
        }
        let loads = r.link.loads(&r.world.multibody_joints).unwrap();
        assert_eq!(loads.len(), 10);
        for l in &loads {
            // Proximal on distal: −F (L − x) about z.
            let want = -f * (L - l.x);
            assert!(
                (l.moment[2] - want).abs() < 1e-3 * f * L,
                "{joint:?} x {}: {:?}",
                l.x,
                l.moment
            );
            assert!(l.moment[1].abs() < 1e-6 * f * L);
        }
    }
}

/// Tip twist (sum of the stations' torsion deflections, from log R) after a
/// whirling tip load: the load circles the tube axis, which makes the
/// spherical joints' integrated coordinates drift away from log(R).
fn whirl_twist(resync: bool) -> f64 {
    let dt = 2e-3;
    let mut r = rig(VirtualJointKind::Spherical, 1e-3, dt, 1);
    let (f, w) = (2000.0, 2.0 * std::f64::consts::PI * 2.0);
    let mut worst: f64 = 0.0;
    for i in 0..1500 {
        let t = i as f64 * dt;
        r.release();
        r.push_tip(
            Vector::new(0.0, f * (w * t).cos(), f * (w * t).sin()),
            Vector::ZERO,
        );
        if resync {
            r.step();
        } else {
            r.world.step();
        }
        let twist: f64 = r
            .link
            .loads(&r.world.multibody_joints)
            .unwrap()
            .iter()
            .map(|l| l.deflection[0])
            .sum();
        worst = worst.max(twist.abs());
    }
    worst
}

/// Regression: spherical-joint coordinate drift makes a false twist grow
/// under a whirling load unless the spring rests are re-synchronised.
#[test]
fn spherical_rest_resync_prevents_false_twist_under_whirl() {
    let with = whirl_twist(true);
    let without = whirl_twist(false);
    println!("whirl: max tip twist with resync {with:.3e} rad, without {without:.3e} rad");
    assert!(with < 5e-4, "false twist with resync: {with}");
    assert!(
        without > 10.0 * with,
        "drift not reproduced: {without} vs {with}"
    );
}

/// The bench's fast settings (one substep, dt = 1e-3 and 1.5e-3; n = 10 and
/// n = 5) keep the first-frequency error within 1 %: backward Euler lowers the
/// frequency by ≈ (ωh)²/3, the midpoint lumping raises it (+0.14 % at n = 10,
/// ≈ +0.9 % at n = 5).
#[test]
fn one_substep_settings_keep_first_frequency_within_one_percent() {
    let spec = tube();
    let f_eb = cantilever_first_frequency(spec.ei(), spec.mass_per_length, L);
    use VirtualJointKind::{BendingPair, Spherical};
    for (kind, n, dt) in [
        (BendingPair, 10, 1e-3),
        (BendingPair, 10, 1.5e-3),
        (BendingPair, 5, 1e-3),
        (BendingPair, 5, 1.5e-3),
        (Spherical, 10, 1e-3),
        // the verifier's fixed default before the modal step rule (settings.rs)
        (Spherical, 10, 1.5e-3),
        (Spherical, 5, 1.5e-3),
        (Spherical, 5, 2e-3),
    ] {
        let f = first_frequency_with(kind, false, n, dt, 1);
        let e = rel(f, f_eb);
        println!(
            "{kind:?} n {n} dt {dt} 1 substep: f1 {f:.4} Hz, err {:+.3}%",
            100.0 * e
        );
        assert!(e.abs() < 0.01, "n {n} dt {dt}: {e}");
    }
}

/// Frames: a link whose root frame is rotated and offset in a rotated parent
/// lies along the parent's root x axis, and a load along the section's y
/// axis reads as a negative bending moment about the section z axis.
#[test]
fn rotated_root_frame_places_link_and_reads_section_frame_moments() {
    use rapier3d_f64::math::Rotation;
    for joint in [VirtualJointKind::Spherical, VirtualJointKind::BendingPair] {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::ZERO;
        world.integration_parameters.dt = 0.01;
        world.integration_parameters.num_solver_iterations = 1;
        let parent_pose =
            Pose::from_parts(Vector::new(0.5, -1.0, 2.0), Rotation::from_rotation_x(0.7));
        let base = world
            .bodies
            .insert(RigidBodyBuilder::fixed().pose(parent_pose));
        let root = Pose::from_parts(Vector::new(0.1, 0.2, 0.0), Rotation::from_rotation_z(1.2));
        let mut spec = tube();
        spec.beta = 0.02;
        let settings = FlexSettings {
            joint,
            ..FlexSettings::default()
        };
        let link = attach_flexible_link(
            &mut world.bodies,
            &mut world.multibody_joints,
            Attachment {
                parent: base,
                root_in_parent: root,
            },
            &spec,
            &settings,
        )
        .unwrap();
        world.step();
        let root_world = parent_pose * root;
        let want = root_world.transform_point(Vector::new(L, 0.0, 0.0));
        let tip = link.tip_pose(&world.bodies).unwrap();
        assert!(
            (tip.translation - want).length() < 1e-9,
            "{joint:?}: {:?} vs {want:?}",
            tip.translation
        );
        // Load along the section's +y axis.
        let f = 100.0;
        let dir = root_world.rotation * Vector::Y;
        for _ in 0..150 {
            let p = link.tip_pose(&world.bodies).unwrap().translation;
            let b = &mut world.bodies[link.tip_body()];
            b.reset_forces(true);
            b.reset_torques(true);
            b.add_force_at_point(dir * f, p, true);
            link.prepare_step(&mut world.multibody_joints).unwrap();
            world.step();
        }
        let loads = link.loads(&world.multibody_joints).unwrap();
        let first = loads[0];
        assert!(
            (first.moment[2] + f * (L - first.x)).abs() < 1e-3 * f * L,
            "{joint:?}: {first:?}"
        );
        assert!(first.moment[1].abs() < 1e-6 * f * L && first.moment[0].abs() < 1e-6 * f * L);
        let v = (link.tip_pose(&world.bodies).unwrap().translation - want).dot(dir);
        let e = rel(v, cantilever_tip_deflection(f, L, spec.ei()));
        assert!(e.abs() < 0.01, "{joint:?}: deflection error {e}");
    }
}

/// The modal analysis of the built multibody (`flex::modal`: K φ = ω² M φ with
/// rapier's mass matrix) gives the lumped chain's first bending frequency:
/// Euler–Bernoulli within the 1/(4n²)-order lumping error at n = 10 (the note
/// measured +0.18 % by simulation), twice (two bending planes), independent of dt.
#[test]
fn modal_analysis_first_bending_frequency_matches_euler_bernoulli() {
    use popup_verifier::flex::modal;
    let spec = tube();
    let f_eb = cantilever_first_frequency(spec.ei(), spec.mass_per_length, L);
    let r = rig(VirtualJointKind::Spherical, 0.0, 1e-3, 1);
    let h = r.link.stations[0].elements[0].handle;
    let modes =
        modal::modes(&r.world.bodies, &r.world.multibody_joints, h, &|_| true).expect("modes");
    let first = modal::first_bending(&modes, 1e-3).expect("a bending mode");
    let e = rel(first.frequency, f_eb);
    println!(
        "modal f1 {:.4} Hz vs EB {f_eb:.4} Hz, err {:+.3}%",
        first.frequency,
        100.0 * e
    );
    assert!(e > 0.0 && e < 0.004, "{e}");
    // the second mode is the same bending mode in the other plane
    assert!(rel(modes[1].frequency, first.frequency).abs() < 1e-6);
    // the step for 1 % by the implicit-integration rule reproduces the measured error
    let h1 = modal::step_for(first.frequency, 0.01);
    assert!((modal::implicit_frequency_error(first.frequency, h1) + 0.01).abs() < 1e-12);
}

/// The verifier's step rule (`max_bending_frequency_error` = 1 %): the step
/// `flex::modal::step_for` gives for the modal first frequency keeps the
/// *simulated* first frequency within 1 % of Euler–Bernoulli, and the
/// simulated shift is the predicted −1 % on top of the lumping's +0.18 %.
#[test]
fn modal_step_rule_keeps_the_simulated_first_frequency_within_one_percent() {
    use popup_verifier::flex::modal;
    let spec = tube();
    let f_eb = cantilever_first_frequency(spec.ei(), spec.mass_per_length, L);
    let r = rig(VirtualJointKind::Spherical, 0.0, 1e-3, 1);
    let h = r.link.stations[0].elements[0].handle;
    let modes = modal::modes(&r.world.bodies, &r.world.multibody_joints, h, &|_| true).unwrap();
    let f_modal = modal::first_bending(&modes, 1e-3).unwrap().frequency;
    let dt = modal::step_for(f_modal, 0.01);
    let f = first_frequency_with(VirtualJointKind::Spherical, false, 10, dt, 1);
    let e = rel(f, f_eb);
    let predicted = rel(f_modal, f_eb) + modal::implicit_frequency_error(f_modal, dt);
    println!(
        "dt {:.3} ms: f1 {f:.4} Hz, err {:+.3}% (predicted {:+.3}%)",
        dt * 1e3,
        100.0 * e,
        100.0 * predicted
    );
    assert!(e.abs() < 0.01, "{e}");
    assert!((e - predicted).abs() < 0.002, "{e} vs {predicted}");
}
