//! Natural frequencies of a built multibody about its current configuration:
//! the undamped generalized eigenproblem `K φ = ω² M φ`.
//!
//! `M = Σᵢ Jᵢᵀ diag(mᵢ 1, I_w,i) Jᵢ` from rapier's body Jacobians (the
//! generalized velocities → each body's centre-of-mass velocity and angular
//! velocity) and mass properties; `K` is diagonal, the joint springs rapier
//! integrates (virtual-joint bending/torsion springs, and the servo loops'
//! K_p when they are set). The geometric stiffness of preloads is left out
//! (zero gravity, or small next to the springs). Modes are sorted by
//! frequency; rigid-body modes of a free base come out at ~0 Hz.
//!
//! Uses: the first flexible mode of the arm the replay simulates, to choose
//! and check the time step (rapier's implicit springs shift a mode's
//! frequency by ≈ −(ωh)²/3, `shared/notes/rapier-flexible.md`).

use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Vector3};
use rapier3d_f64::prelude::*;

/// One mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mode {
    /// Undamped natural frequency, Hz.
    pub frequency: f64,
    /// Share of the mode's strain energy stored in the flexible-link springs
    /// (the rest in the servo springs), 0..1.
    pub flex_energy: f64,
}

/// The modes of the multibody containing `joint`. `flexible(body)`: whether the
/// DoFs of the joint whose child is `body` are virtual-joint springs. `None`
/// if the multibody is not found or its mass matrix is not positive definite
/// (before rapier's first step).
pub fn modes(
    bodies: &RigidBodySet,
    joints: &MultibodyJointSet,
    joint: MultibodyJointHandle,
    flexible: &dyn Fn(RigidBodyHandle) -> bool,
) -> Option<Vec<Mode>> {
    let (mb, _) = joints.get(joint)?;
    let n = mb.ndofs();
    let m = mass_matrix(bodies, mb)?;
    let mut k = DVector::<f64>::zeros(n);
    let mut flex = vec![false; n];
    for link in mb.links() {
        let locked = link.joint.data.locked_axes;
        let mut dof = link.assembly_id();
        for axis in 0..6 {
            if locked.contains(JointAxesMask::from_bits_truncate(1 << axis)) {
                continue;
            }
            if dof >= n {
                return None;
            }
            k[dof] = link.joint.spring(axis).0;
            flex[dof] = flexible(link.rigid_body_handle());
            dof += 1;
        }
    }
    let l = m.cholesky()?.l();
    let li = l.clone().try_inverse()?;
    let a = &li * DMatrix::from_diagonal(&k) * li.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let shapes = li.transpose() * &eig.eigenvectors;
    let mut out: Vec<Mode> = (0..n)
        .map(|c| {
            let lam = eig.eigenvalues[c].max(0.0);
            let phi = shapes.column(c);
            let (mut ef, mut et) = (0.0, 0.0);
            for d in 0..n {
                let e = k[d] * phi[d] * phi[d];
                et += e;
                if flex[d] {
                    ef += e;
                }
            }
            Mode {
                frequency: lam.sqrt() / (2.0 * std::f64::consts::PI),
                flex_energy: if et > 0.0 { ef / et } else { 0.0 },
            }
        })
        .collect();
    out.sort_by(|a, b| a.frequency.total_cmp(&b.frequency));
    Some(out)
}

/// The generalized mass matrix of `mb` in its current configuration,
/// `M = Σᵢ Jᵢᵀ diag(mᵢ 1₃, I_w,i) Jᵢ` over its links, from rapier's body
/// Jacobians (generalized velocities → centre-of-mass linear and angular
/// velocity) and world-frame inertias, with full `ndofs × ndofs` products.
/// Independent of rapier's own assembly, so it also checks it. `None` if a
/// link's body is missing.
pub fn mass_matrix(bodies: &RigidBodySet, mb: &Multibody) -> Option<DMatrix<f64>> {
    let n = mb.ndofs();
    let mut m = DMatrix::<f64>::zeros(n, n);
    for (i, link) in mb.links().enumerate() {
        let rb = bodies.get(link.rigid_body_handle())?;
        let mp = &rb.mass_properties().local_mprops;
        let rot = rb.position().rotation * mp.principal_inertia_local_frame;
        let pi = mp.principal_inertia();
        let mut iw = Matrix3::zeros();
        for c in 0..3 {
            let e = Vector3::ith(c, 1.0);
            let el = rot.inverse() * rapier3d_f64::math::Vector::new(e.x, e.y, e.z);
            let col = rot * (pi * el);
            iw.set_column(c, &Vector3::new(col.x, col.y, col.z));
        }
        let mut mi = Matrix6::zeros();
        for d in 0..3 {
            mi[(d, d)] = rb.mass();
        }
        mi.fixed_view_mut::<3, 3>(3, 3).copy_from(&iw);
        let j = mb.body_jacobian(i);
        m += j.transpose() * mi * j;
    }
    Some(m)
}

/// The lowest mode with at least half its strain energy in the flexible links
/// and a frequency above `floor` Hz (skips rigid-body modes of a free base).
pub fn first_bending(modes: &[Mode], floor: f64) -> Option<Mode> {
    modes
        .iter()
        .copied()
        .find(|m| m.frequency > floor && m.flex_energy >= 0.5)
}

/// The frequency error of rapier's implicit spring integration at step h for
/// a mode of frequency f: ≈ −(2π f h)²/3 (measured, `shared/notes`).
pub fn implicit_frequency_error(f: f64, h: f64) -> f64 {
    let wh = 2.0 * std::f64::consts::PI * f * h;
    -wh * wh / 3.0
}

/// The largest step with |frequency error| ≤ `tol` for a mode of frequency f.
pub fn step_for(f: f64, tol: f64) -> f64 {
    (3.0 * tol).sqrt() / (2.0 * std::f64::consts::PI * f)
}
