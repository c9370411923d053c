//! The robot with every body on a fixed joint merged into its parent: the
//! same joints, loads and frames from fewer bodies.

use nalgebra::{Isometry3, Point3};

use crate::spatial::SpatialInertia;

use super::model::{JointKind, Model};
use super::payload::Payload;

impl Model {
    /// This model with each body on a fixed joint merged into the nearest
    /// ancestor on a moving joint (or the root): its *carrier*. For inverse
    /// dynamics and kinematics: a fixed joint carries no coordinate, so the
    /// carrier and its merged bodies move as one rigid body, with the sum of
    /// their inertias (Featherstone 2008, Sec. 2.13) in the carrier's frame.
    ///
    /// Kept as they were, but for rounding (so a body, joint, section or
    /// frame index, and `q`, mean the same in both models):
    /// - `q`, the actuated joints, the inflatables and the sections in their
    ///   order; every frame (of a merged link too) at its index, re-expressed
    ///   on its carrier: the poses of frames and sections, the joint
    ///   torques, the root wrench and every section's wrench are those of
    ///   this model, up to rounding.
    /// - A section on a merged body keeps its cut: what its carrier's
    ///   wrench counts and is proximal of the cut (the carrier and the
    ///   merged bodies outside the section body's subtree) is added to its
    ///   [`Section::proximal`](super::Section::proximal).
    /// - A body that merges nothing is unchanged bit for bit (its
    ///   inertia, joint and sections).
    ///
    /// The payloads are those attached now (re-expressed on their
    /// carriers; the sections' proximal parts count them): attach or
    /// clear payloads on this model, then merge. Bodies are named for
    /// their carriers; a merged link is found by its frame, not by
    /// [`Model::body_index`].
    pub fn with_fixed_bodies_merged(&self) -> Model {
        let nb = self.bodies.len();
        // Carrier of each body, and the body's pose in its carrier's frame.
        let mut carrier = vec![0usize; nb];
        let mut in_carrier = vec![Isometry3::identity(); nb];
        let mut new_index = vec![usize::MAX; nb];
        let mut kept = Vec::new();
        for (b, body) in self.bodies.iter().enumerate() {
            match body.parent {
                Some(p) if body.joint.kind == JointKind::Fixed => {
                    carrier[b] = carrier[p];
                    in_carrier[b] = in_carrier[p] * body.joint.origin;
                }
                _ => {
                    carrier[b] = b;
                    new_index[b] = kept.len();
                    kept.push(b);
                }
            }
        }
        let on_carrier = |b: usize, i: &SpatialInertia| i.transformed(&in_carrier[b]);
        let bodies = kept
            .iter()
            .map(|&c| {
                let mut body = self.bodies[c].clone();
                if let Some(p) = body.parent {
                    body.parent = Some(new_index[carrier[p]]);
                    body.joint.origin = in_carrier[p] * body.joint.origin;
                }
                for (g, merged) in self.bodies.iter().enumerate() {
                    if g != c && carrier[g] == c {
                        body.link_inertia = body
                            .link_inertia
                            .combined(&on_carrier(g, &merged.link_inertia));
                        body.inertia = body.inertia.combined(&on_carrier(g, &merged.inertia));
                    }
                }
                body
            })
            .collect();
        let in_subtree = |g: usize, root: usize| {
            let mut b = Some(g);
            while let Some(x) = b {
                if x == root {
                    return true;
                }
                b = self.bodies[x].parent;
            }
            false
        };
        let sections = self
            .sections
            .iter()
            .map(|sec| {
                let (b, c) = (sec.body, carrier[sec.body]);
                let mut s = sec.clone();
                s.body = new_index[c];
                if b != c {
                    s.placement = in_carrier[b] * sec.placement;
                    s.proximal = on_carrier(b, &sec.proximal);
                    for (g, body) in self.bodies.iter().enumerate() {
                        if carrier[g] == c && !in_subtree(g, b) {
                            s.proximal = s.proximal.combined(&on_carrier(g, &body.inertia));
                        }
                    }
                }
                s
            })
            .collect();
        let mut out = Model {
            bodies,
            sections,
            ..self.clone()
        };
        for j in &mut out.joints {
            j.body = new_index[carrier[j.body]];
        }
        let point =
            |b: usize, p: &nalgebra::Vector3<f64>| (in_carrier[b] * Point3::from(*p)).coords;
        for inf in out
            .inflatables
            .iter_mut()
            .filter(|i| carrier[i.body] != i.body)
        {
            inf.axis = in_carrier[inf.body] * inf.axis;
            inf.root = point(inf.body, &inf.root);
        }
        for f in out.frames.iter_mut().filter(|f| carrier[f.body] != f.body) {
            f.placement = in_carrier[f.body] * f.placement;
        }
        for (b, p) in out.payloads.iter_mut().filter(|(b, _)| carrier[*b] != *b) {
            let r = in_carrier[*b].rotation.to_rotation_matrix().into_inner();
            *p = Payload {
                mass: p.mass,
                com: point(*b, &p.com),
                inertia: r * p.inertia * r.transpose(),
            };
        }
        // Indices last (the poses above are looked up by the old ones).
        for inf in &mut out.inflatables {
            inf.body = new_index[carrier[inf.body]];
        }
        for f in &mut out.frames {
            f.body = new_index[carrier[f.body]];
        }
        for (b, _) in &mut out.payloads {
            *b = new_index[carrier[*b]];
        }
        out
    }
}
