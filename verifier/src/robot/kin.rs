//! Rigid kinematics of the robot description (the verifier's own forward
//! kinematics over the URDF joint origins and axes; no popup-model algorithm),
//! and conversions nalgebra ↔ rapier math types.

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use popup_model::robot::{JointKind, Model};
use popup_model::spatial::SpatialInertia;
use rapier3d_f64::math::{Pose, Rotation, Vector};
use rapier3d_f64::parry::mass_properties::MassProperties;

/// nalgebra isometry → rapier pose.
pub fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.into_inner();
    Pose::from_parts(
        Vector::new(t.x, t.y, t.z),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w).normalize(),
    )
}

/// rapier pose → nalgebra isometry.
pub fn to_iso(p: &Pose) -> Isometry3<f64> {
    let t = p.translation;
    let r = p.rotation;
    Isometry3::from_parts(
        Translation3::new(t.x, t.y, t.z),
        UnitQuaternion::new_normalize(nalgebra::Quaternion::new(r.w, r.x, r.y, r.z)),
    )
}

/// nalgebra vector → rapier vector.
pub fn to_vec(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// rapier vector → nalgebra vector.
pub fn to_na(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// A spatial inertia in a body frame as rapier mass properties.
pub fn mass_properties(si: &SpatialInertia) -> MassProperties {
    let m: Matrix3<f64> = si.inertia_com;
    let cols = [
        m[(0, 0)],
        m[(1, 0)],
        m[(2, 0)],
        m[(0, 1)],
        m[(1, 1)],
        m[(2, 1)],
        m[(0, 2)],
        m[(1, 2)],
        m[(2, 2)],
    ];
    MassProperties::with_inertia_matrix(
        to_vec(&si.com),
        si.mass,
        rapier3d_f64::math::Matrix::from_cols_array(&cols),
    )
}

/// The joint motion `motion(axis, q)` of a body's joint.
pub fn joint_motion(kind: JointKind, axis: &Vector3<f64>, q: f64) -> Isometry3<f64> {
    match kind {
        JointKind::Revolute | JointKind::Continuous => Isometry3::rotation(axis * q),
        JointKind::Prismatic => Isometry3::translation(axis.x * q, axis.y * q, axis.z * q),
        JointKind::Fixed => Isometry3::identity(),
    }
}

/// World pose of every body's link frame: `T_b = T_parent · origin_b · motion_b(θ_b)`
/// with the given (possibly defect-modified) joint origins; `θ_b` the joint
/// position at `q` (`m · q_J + o` for a mimic joint).
pub fn link_poses(
    model: &Model,
    origins: &[Isometry3<f64>],
    q: &[f64],
    base: &Isometry3<f64>,
) -> Vec<Isometry3<f64>> {
    let mut out: Vec<Isometry3<f64>> = Vec::with_capacity(model.nbodies());
    for (i, b) in model.bodies().iter().enumerate() {
        let parent = match b.parent {
            Some(p) if p < i => out[p],
            _ => *base,
        };
        let qi = b.joint.position(q).unwrap_or(0.0);
        out.push(parent * origins[i] * joint_motion(b.joint.kind, &b.joint.axis, qi));
    }
    out
}

/// The URDF joint origins of the model (no defect).
pub fn nominal_origins(model: &Model) -> Vec<Isometry3<f64>> {
    model.bodies().iter().map(|b| b.joint.origin).collect()
}

/// The inertia each actuated joint drives rigidly (in `q` order; see
/// [`rigid_inertia_about`] for any body's joint): about its axis at `q`,
/// the bodies of its subtree (link inertias plus `extra` per body) that are
/// not a flexible link body (`flexible[b]`) or beyond one, kg·m² (kg for a
/// prismatic joint). This is what a drive's servo feels at its own
/// frequencies: a flexible link decouples the payload beyond it, while a
/// payload held rigidly (e.g. behind the wrist joints) counts.
pub fn rigid_inertia(
    model: &Model,
    origins: &[Isometry3<f64>],
    q: &[f64],
    extra: &[SpatialInertia],
    flexible: &[bool],
) -> Vec<f64> {
    let bodies: Vec<usize> = model.joints().iter().map(|j| j.body).collect();
    rigid_inertia_about(model, origins, q, extra, flexible, &bodies)
}

/// [`rigid_inertia`] about the joints of `bodies` (any movable joints, e.g.
/// mimic joints, which are not in `q`).
pub fn rigid_inertia_about(
    model: &Model,
    origins: &[Isometry3<f64>],
    q: &[f64],
    extra: &[SpatialInertia],
    flexible: &[bool],
    bodies: &[usize],
) -> Vec<f64> {
    let n = model.nbodies();
    let mut behind = vec![false; n];
    for b in 0..n {
        behind[b] = flexible[b] || model.bodies()[b].parent.is_some_and(|p| p < b && behind[p]);
    }
    inertia_about_joints(model, origins, q, extra, &behind, bodies)
}

fn inertia_about_joints(
    model: &Model,
    origins: &[Isometry3<f64>],
    q: &[f64],
    extra: &[SpatialInertia],
    skip: &[bool],
    joint_bodies: &[usize],
) -> Vec<f64> {
    // Sum of m·d⊥² + aᵀ I a over the subtree bodies not skipped.
    let poses = link_poses(model, origins, q, &Isometry3::identity());
    let n = model.nbodies();
    // descendant test: walk up from each body
    let is_desc = |b: usize, anc: usize| {
        let mut c = Some(b);
        while let Some(i) = c {
            if i == anc {
                return true;
            }
            c = model.bodies()[i].parent;
        }
        false
    };
    joint_bodies
        .iter()
        .map(|&jb| {
            let kind = model.bodies()[jb].joint.kind;
            let axis_w = poses[jb].rotation * model.bodies()[jb].joint.axis.into_inner();
            let p_w = poses[jb].translation.vector;
            let mut total = 0.0;
            for b in 0..n {
                if skip[b] || !is_desc(b, jb) {
                    continue;
                }
                let si = model.bodies()[b].link_inertia.combined(&extra[b]);
                if si.mass <= 0.0 {
                    continue;
                }
                if kind == JointKind::Prismatic {
                    total += si.mass;
                    continue;
                }
                let r = poses[b].rotation;
                let c_w = poses[b] * nalgebra::Point3::from(si.com);
                let i_w =
                    r.to_rotation_matrix() * si.inertia_com * r.to_rotation_matrix().transpose();
                let d = c_w.coords - p_w;
                let d_perp = d - axis_w * axis_w.dot(&d);
                total += axis_w.dot(&(i_w * axis_w)) + si.mass * d_perp.norm_squared();
            }
            total
        })
        .collect()
}
