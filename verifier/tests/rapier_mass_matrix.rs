//! Regression tests for the patch to rapier's multibody mass-matrix assembly
//! (`vendor/README.md`): rapier now assembles each link's `Jᵀ M J` only over
//! the DoFs of the link and its ancestors. Checked on a branched, free-floating
//! tree with spherical, revolute and fixed joints in a generic moving pose:
//! - the mass matrix rapier factorises equals the verifier's own full-width
//!   `Σ Jᵢᵀ Mᵢ Jᵢ` (`flex::modal::mass_matrix`);
//! - both augmented matrices (the plain one, and the one with the implicit
//!   gyroscopic and Coriolis terms) equal upstream rapier's assembly, which the
//!   vendored copy keeps behind a test hook;
//! - with no external force, the total linear momentum of the free tree drifts
//!   only as rapier's first-order integration does (halving the step halves
//!   it), the "open risk" of `shared/notes/rapier-flexible.md`.

use nalgebra::DVector;
use popup_verifier::flex::modal::mass_matrix;
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::prelude::*;

/// A 4-level tree on a free root: root → (spherical chain of 4 with a fixed
/// link in the middle) and root → revolute → spherical (a second branch, so
/// assembly ids of one branch sit between those of another's ancestors).
/// Returns the world and a joint handle of the multibody.
fn branched_tree() -> (PhysicsWorld, MultibodyJointHandle, Vec<RigidBodyHandle>) {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    let body = |m: f64, i: [f64; 3], com: [f64; 3]| {
        RigidBodyBuilder::dynamic()
            .additional_mass_properties(MassProperties::new(
                Vector::new(com[0], com[1], com[2]),
                m,
                Vector::new(i[0], i[1], i[2]),
            ))
            .can_sleep(false)
    };
    let root = world
        .bodies
        .insert(body(50.0, [8.0, 6.0, 5.0], [0.1, -0.05, 0.02]));
    let mut bodies = vec![root];
    let mut parent = root;
    let mut last = None;
    for k in 0..5 {
        let b = world.bodies.insert(body(
            2.0 + k as f64,
            [0.3, 0.2 + 0.05 * k as f64, 0.25],
            [0.2, 0.01 * k as f64, -0.02],
        ));
        let frame1 = Pose::from_parts(
            Vector::new(0.4, 0.05 * k as f64, 0.0),
            Rotation::from_scaled_axis(Vector::new(0.1, 0.2 * k as f64, -0.15)),
        );
        let h = if k == 2 {
            let j = FixedJointBuilder::new().local_frame1(frame1).build();
            world.multibody_joints.insert(parent, b, j, true)
        } else {
            let mut j = SphericalJointBuilder::new().build();
            j.data.local_frame1 = frame1;
            world.multibody_joints.insert(parent, b, j, true)
        };
        last = h;
        bodies.push(b);
        parent = b;
    }
    let b1 = world
        .bodies
        .insert(body(4.0, [0.5, 0.4, 0.3], [0.0, 0.3, 0.0]));
    let j = RevoluteJointBuilder::new(Vector::new(0.0, 0.0, 1.0))
        .local_anchor1(Vector::new(0.0, 0.5, 0.0))
        .build();
    world.multibody_joints.insert(root, b1, j, true);
    let b2 = world
        .bodies
        .insert(body(1.5, [0.1, 0.2, 0.15], [0.0, 0.2, 0.05]));
    let mut j = SphericalJointBuilder::new().build();
    j.data.local_frame1 = Pose::from_parts(
        Vector::new(0.0, 0.6, 0.0),
        Rotation::from_scaled_axis(Vector::new(-0.3, 0.0, 0.4)),
    );
    world.multibody_joints.insert(b1, b2, j, true);
    bodies.extend([b1, b2]);
    (world, last.expect("multibody joint"), bodies)
}

/// Gives every DoF a distinct velocity and steps, so the pose is generic.
fn spin_up(world: &mut PhysicsWorld, joint: MultibodyJointHandle) {
    world.step(); // the free root becomes a 6-DoF joint
    let (mb, _) = world.multibody_joints.get_mut(joint).expect("multibody");
    let n = mb.ndofs();
    for d in 0..n {
        mb.damping_mut()[d] = 0.0;
    }
    let v = DVector::from_fn(n, |d, _| 0.3 * ((d as f64 * 1.7).sin() + 0.2));
    mb.generalized_velocity_mut().copy_from(&v);
    for _ in 0..25 {
        world.step();
    }
}

#[test]
fn restricted_mass_matrix_assembly_equals_the_full_jt_m_j_sum() {
    let (mut world, joint, _) = branched_tree();
    spin_up(&mut world, joint);
    let (mb, _) = world.multibody_joints.get_mut(joint).expect("multibody");
    let n = mb.ndofs();
    assert_eq!(n, 6 + 4 * 3 + 1 + 3, "tree DoFs");
    // Reassembles M (dt = 0: no damping or spring terms) and factorises it.
    let _ = mb.dof_inverse_inertia(&world.bodies);
    let (mb, _) = world.multibody_joints.get(joint).expect("multibody");
    let m = mass_matrix(&world.bodies, mb).expect("mass matrix");
    let mut worst = 0.0f64;
    for c in 0..n {
        // x = M⁻¹_rapier (M_full e_c) must be e_c.
        let mut x = m.column(c).into_owned();
        assert!(mb.inv_augmented_mass().solve_mut(&mut x), "singular");
        let mut e = DVector::zeros(n);
        e[c] = 1.0;
        worst = worst.max((x - e).amax());
    }
    println!(
        "max |M_rapier⁻¹ M_full − 1| = {worst:.2e}, max |M| = {:.1}",
        m.amax()
    );
    assert!(worst < 1e-9, "rapier's mass matrix differs: {worst:e}");
    // The two branches couple through the free root.
    assert!(
        m[(0, n - 1)].abs() + m[(3, n - 1)].abs() > 1e-3,
        "no coupling"
    );
}

#[test]
fn patched_augmented_mass_matrices_equal_upstream_rapier_s() {
    let (mut world, joint, _) = branched_tree();
    spin_up(&mut world, joint);
    let dt = world.integration_parameters.dt;
    let (mb, _) = world.multibody_joints.get_mut(joint).expect("multibody");
    // Springs and damping on every DoF, so the implicit diagonal terms are in.
    for d in 0..mb.ndofs() {
        mb.damping_mut()[d] = 0.5 + 0.1 * d as f64;
    }
    let (aug_up, acc_up) = mb.popup_assembled_mass_matrices(dt, &mut world.bodies, true);
    let (aug, acc) = mb.popup_assembled_mass_matrices(dt, &mut world.bodies, false);
    let rel = |a: &nalgebra::DMatrix<f64>, b: &nalgebra::DMatrix<f64>| (a - b).amax() / b.amax();
    let (ea, ec) = (rel(&aug, &aug_up), rel(&acc, &acc_up));
    // The accelerated matrix carries the gyroscopic and Coriolis terms: it must
    // differ from the plain one, and equally in both assemblies.
    let gyro = rel(&acc_up, &aug_up);
    println!("patched vs upstream: augmented {ea:.1e}, accelerated {ec:.1e}; Coriolis/gyro share {gyro:.1e}");
    assert!(
        gyro > 1e-6,
        "no velocity-dependent terms in the test state: {gyro:e}"
    );
    assert!(ea < 1e-13 && ec < 1e-13, "assembly differs: {ea:e} {ec:e}");
}

#[test]
fn free_tree_momentum_drift_is_first_order_in_the_step() {
    // The drift of rapier's linearised integration is first order in the step:
    // halving the step halves it. A wrong Coriolis/gyroscopic block would leave
    // a drift that does not vanish with the step.
    let drift = |dt: f64| {
        let (mut world, joint, bodies) = branched_tree();
        world.integration_parameters.dt = dt;
        spin_up(&mut world, joint);
        let momentum = |w: &PhysicsWorld| {
            bodies.iter().fold(Vector::ZERO, |p, &h| {
                let rb = &w.bodies[h];
                p + rb.linvel() * rb.mass()
            })
        };
        let scale: f64 = bodies
            .iter()
            .map(|&h| world.bodies[h].linvel().length() * world.bodies[h].mass())
            .sum();
        let p0 = momentum(&world);
        let steps = (4.0 / dt).round() as usize;
        for _ in 0..steps {
            world.step();
        }
        let d = (momentum(&world) - p0).length() / scale;
        println!(
            "dt {dt:.5} s: relative momentum drift over 4 s {d:.3e} (Σ|m v| {scale:.1} kg·m/s)"
        );
        d
    };
    let d: Vec<f64> = [1.0 / 60.0, 1.0 / 120.0, 1.0 / 240.0]
        .iter()
        .map(|&h| drift(h))
        .collect();
    for w in d.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!((0.8..1.2).contains(&order), "drift order {order:.2}: {d:?}");
    }
    assert!(d[2] < 1e-3, "drift {:e} at the smallest step", d[2]);
}
