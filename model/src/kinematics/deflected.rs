//! Elastostatic deflection of the inflatable links and the kinematics of the
//! deflected arm (thesis Sec. 4.1.2, Eqs. 4.9–4.10, Fig. 4.2).
//!
//! Each inflatable link bends under the wrench its root section transmits
//! (RNEA: gravity, payload and the quasi-static inertial loads of the motion).
//! The deflection is a small rotation θ of everything distal of the link's
//! flexible part, in the root section frame (x along the tube):
//!
//! - **PRBM** (the sidecar has a `stiffness_table`): one virtual joint per
//!   bending axis at the hinge l₁ from the root ([`PRBM_TABLE_HINGE`], where
//!   the measured tables refer to, Sec. 3.1.1), stiffness k(p) interpolated in
//!   the table. The moment about the hinge is M_h = M₀ − l₁ e_x × F, and the
//!   spring holds it: θ = −P M_h / k (P: the bending components). The distal
//!   part turns by θ about the hinge point.
//! - **Beam** (no table): Euler–Bernoulli with E_p I₀ (Eq. 2.26) under the
//!   root wrench, M(x) = M₀ − x e_x × F: the slope θ(x) = −∫₀ˣ P M(s) ds / EI
//!   and the tip offset δ = ∫₀ᴸ θ(s) × e_x ds; the distal part moves with
//!   the tube tip (rotated by θ(L), displaced by δ).
//!
//! [`deflected_poses`] applies these to the rigid forward kinematics: a
//! body whose parent is an inflatable link, and every frame on an inflatable
//! link beyond its root, is placed through the link's deformation.

use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::beam::cantilever::bending_rigidity;
use crate::dynamics::rnea::{rnea_with_external, ExternalWrench};
use crate::robot::{Data, FrameId, Model, StiffnessPoint};

use super::forward::joint_local_pose;

/// m, where the measured PRBM stiffness tables put the hinge (Sec. 3.1.1:
/// l₁ = 30 mm from the root face); the verifier's default `prbm_hinge`.
pub const PRBM_TABLE_HINGE: f64 = 0.03;

/// How one inflatable link deforms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinkCompliance {
    /// One rotational spring per bending axis at `hinge` from the root.
    Prbm { hinge: f64, stiffness: f64 },
    /// A uniform Euler–Bernoulli beam of `length` with rigidity `ei`.
    Beam { length: f64, ei: f64 },
}

/// k(p) of a stiffness table, piecewise linear, clamped at the ends.
pub fn table_stiffness(table: &[StiffnessPoint], pressure: f64) -> Option<f64> {
    let first = table.first()?;
    let last = table.last()?;
    if pressure <= first.pressure {
        return Some(first.stiffness);
    }
    if pressure >= last.pressure {
        return Some(last.stiffness);
    }
    table.windows(2).find_map(|w| {
        let (a, b) = (&w[0], &w[1]);
        (pressure >= a.pressure && pressure <= b.pressure).then(|| {
            let u = (pressure - a.pressure) / (b.pressure - a.pressure);
            a.stiffness + u * (b.stiffness - a.stiffness)
        })
    })
}

/// The compliance of every inflatable link of `model` at `pressures` (Pa,
/// one per [`Model::inflatables`] entry).
pub fn compliances(model: &Model, pressures: &[f64]) -> Vec<LinkCompliance> {
    model
        .inflatables()
        .iter()
        .zip(pressures)
        .map(
            |(inf, &p)| match table_stiffness(&inf.params.stiffness_table, p) {
                Some(k) => LinkCompliance::Prbm {
                    hinge: PRBM_TABLE_HINGE.min(0.5 * inf.params.free_length),
                    stiffness: k,
                },
                None => {
                    let ei = inf
                        .tube()
                        .map(|t| bending_rigidity(&t, p))
                        .unwrap_or(f64::INFINITY);
                    LinkCompliance::Beam {
                        length: inf.params.free_length,
                        ei,
                    }
                }
            },
        )
        .collect()
}

/// The deformation of a link whose root section transmits `[moment; force]`
/// (section frame, moment about the root): an isometry of the section frame
/// applied to everything distal (see the module documentation).
pub fn deformation(
    c: &LinkCompliance,
    moment: &Vector3<f64>,
    force: &Vector3<f64>,
) -> Isometry3<f64> {
    let ex = Vector3::x();
    let bending = |m: Vector3<f64>| Vector3::new(0.0, m.y, m.z);
    match *c {
        LinkCompliance::Prbm { hinge, stiffness } => {
            let m_h = moment - (ex * hinge).cross(force);
            let theta = -bending(m_h) / stiffness;
            let h = Translation3::from(ex * hinge);
            h * UnitQuaternion::from_scaled_axis(theta) * h.inverse()
        }
        LinkCompliance::Beam { length, ei } => {
            if !(ei.is_finite() && ei > 0.0) {
                return Isometry3::identity();
            }
            // θ(x) = −(P M₀ x − P (e_x × F) x²/2) / EI, δ = ∫ θ × e_x.
            let a = bending(*moment);
            let b = bending(ex.cross(force));
            let theta = |x: f64| -(a * x - b * (0.5 * x * x)) / ei;
            let th_l = theta(length);
            // ∫₀ᴸ θ dx = −(a L²/2 − b L³/6)/EI
            let int = -(a * (0.5 * length * length) - b * (length.powi(3) / 6.0)) / ei;
            let delta = int.cross(&ex);
            let tip = Translation3::from(ex * length);
            Translation3::from(delta) * tip * UnitQuaternion::from_scaled_axis(th_l) * tip.inverse()
        }
    }
}

/// The loads the deflection is computed from: motion, gravity, and
/// wrenches the environment applies (the thesis' f_e on the EE).
#[derive(Clone, Copy, Debug)]
pub struct LinkLoads<'a> {
    pub qd: &'a DVector<f64>,
    pub qdd: &'a DVector<f64>,
    /// m/s², base frame.
    pub gravity: &'a Vector3<f64>,
    pub external: &'a [ExternalWrench],
}

/// World poses of the bodies and of `frame` for the deflected arm at `q`,
/// with the link loads of (q, q̇, q̈), gravity and the external wrenches
/// (RNEA on `data`). Returns (body poses, frame pose, per-link deformation
/// angles |θ| in rad).
pub fn deflected_poses(
    model: &Model,
    data: &mut Data,
    compliance: &[LinkCompliance],
    q: &DVector<f64>,
    loads: &LinkLoads,
    frame: FrameId,
) -> (Vec<Isometry3<f64>>, Isometry3<f64>, Vec<f64>) {
    rnea_with_external(
        model,
        data,
        q,
        loads.qd,
        loads.qdd,
        loads.gravity,
        loads.external,
    );
    // Body → (deformation in the body frame, root offset along the axis).
    let mut body_def: Vec<Option<(Isometry3<f64>, f64)>> = vec![None; model.nbodies()];
    let mut angles = Vec::with_capacity(model.inflatables().len());
    for (i, inf) in model.inflatables().iter().enumerate() {
        let root_section = inf
            .sections
            .iter()
            .copied()
            .find(|&s| model.sections()[s].offset == 0.0);
        let (Some(s), Some(c)) = (root_section, compliance.get(i)) else {
            angles.push(0.0);
            continue;
        };
        let w = &data.loads.sections[s];
        let d_sec = deformation(c, &w.moment(), &w.force);
        angles.push(d_sec.rotation.angle());
        let placement = model.sections()[s].placement;
        let d_body = placement * d_sec * placement.inverse();
        let root_x = inf.root.dot(&inf.axis);
        body_def[inf.body] = Some((d_body, root_x));
    }
    let beyond = |b: usize, p: &Vector3<f64>| -> Isometry3<f64> {
        match (
            &body_def[b],
            model.inflatables().iter().find(|i| i.body == b),
        ) {
            (Some((d, root_x)), Some(inf)) if p.dot(&inf.axis) > *root_x + 1e-9 => *d,
            _ => Isometry3::identity(),
        }
    };
    let mut poses: Vec<Isometry3<f64>> = Vec::with_capacity(model.nbodies());
    for body in model.bodies() {
        let pose = match body.parent {
            Some(p) => {
                let local = joint_local_pose(body, q);
                poses[p] * beyond(p, &body.joint.origin.translation.vector) * local
            }
            None => Isometry3::identity(),
        };
        poses.push(pose);
    }
    let f = model.frame(frame);
    let frame_pose = poses[f.body] * beyond(f.body, &f.placement.translation.vector) * f.placement;
    (poses, frame_pose, angles)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_prbm_hinge_turns_a_tip_load_into_the_thesis_deflection() {
        // Fig. 4.3 case: k = 173 N·m/rad. A 10 N tip force along −z on a
        // 0.6 m link (hinge at 0.03 m): moment about the hinge 10·0.57 N·m;
        // the tip drops by 0.57 · θ with θ = 5.7/173 rad.
        let c = LinkCompliance::Prbm {
            hinge: 0.03,
            stiffness: 173.0,
        };
        // The root transmits what holds the load: force +10 z on the distal
        // part, moment about the root −(0.6 e_x × −10 e_z) = −6 e_y.
        let force = Vector3::new(0.0, 0.0, 10.0);
        let moment = Vector3::new(0.0, -6.0, 0.0);
        let d = deformation(&c, &moment, &force);
        let tip = d * nalgebra::Point3::new(0.6, 0.0, 0.0);
        let theta: f64 = 0.57 * 10.0 / 173.0;
        assert!(
            (tip.z + 0.57 * theta.sin()).abs() < 1e-12,
            "tip z {}",
            tip.z
        );
        assert!(tip.z < 0.0, "the tip drops under its load");
    }

    #[test]
    fn a_beam_tip_load_gives_the_cantilever_closed_forms() {
        // F L³/(3EI) and F L²/(2EI) at the tip of a cantilever.
        let (l, ei, f) = (0.6, 400.0, 5.0);
        let c = LinkCompliance::Beam { length: l, ei };
        let force = Vector3::new(0.0, 0.0, f);
        let moment = -(Vector3::x() * l).cross(&-force);
        let d = deformation(&c, &moment, &force);
        let tip = d * nalgebra::Point3::new(l, 0.0, 0.0);
        let w = f * l.powi(3) / (3.0 * ei);
        assert!((tip.z + w).abs() < 1e-3 * w, "tip {} vs {}", tip.z, -w);
        let slope = f * l * l / (2.0 * ei);
        assert!((d.rotation.angle() - slope).abs() < 1e-9);
    }

    #[test]
    fn stiffness_tables_interpolate_and_clamp() {
        let t = [
            StiffnessPoint {
                pressure: 10e3,
                stiffness: 100.0,
                damping: 0.0,
            },
            StiffnessPoint {
                pressure: 20e3,
                stiffness: 200.0,
                damping: 0.0,
            },
        ];
        assert_eq!(table_stiffness(&t, 15e3), Some(150.0));
        assert_eq!(table_stiffness(&t, 1e3), Some(100.0));
        assert_eq!(table_stiffness(&t, 1e6), Some(200.0));
        assert_eq!(table_stiffness(&[], 1e3), None);
    }
}
