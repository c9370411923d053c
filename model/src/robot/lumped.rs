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
    /// Kept as they were, but for rounding (so a joint, section or frame
    /// index, and `q`, mean the same in both models; body indices do not):
    /// - `q`, the actuated joints, the inflatables and the sections in their
    ///   order; every frame (of a merged link too) at its index, re-expressed
    ///   on its carrier: the poses of frames and sections, the joint
    ///   torques, the root wrench and every section's wrench are those of
    ///   this model, up to rounding.
    /// - A section on a merged body keeps its cut: what its carrier's
    ///   wrench counts and is proximal of the cut (the carrier and the
    ///   merged bodies outside the section body's subtree) is added to its
    ///   [`Section::proximal`](super::Section::proximal). Where the carrier
    ///   also carries a moving branch outside that body's subtree (whose
    ///   wrench the carrier's counts, but which is not distal of the cut),
    ///   the body with the section stays a body of its own.
    /// - A body that merges nothing, on a parent that merged into no
    ///   other, keeps its inertia, joint and sections bit for bit.
    ///
    /// The payloads are those attached now (re-expressed on their
    /// carriers; the sections' proximal parts count them): attach or
    /// clear payloads on this model, then merge. Bodies are named for
    /// their carriers; a merged link is found by its frame, not by
    /// [`Model::body_index`].
    pub fn with_fixed_bodies_merged(&self) -> Model {
        let nb = self.bodies.len();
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
        // A body carrying a section stays a carrier where its would-be
        // carrier also carries a moving branch outside the section body's
        // subtree: that branch's wrench is in the carrier's, and is not
        // distal of the cut. Each pass makes one more such body a carrier.
        let mut own_carrier = vec![false; nb];
        let (carrier, in_carrier) = loop {
            let (carrier, in_carrier) = self.carriers(&own_carrier);
            let stays = self.sections.iter().map(|s| s.body).find(|&b| {
                let c = carrier[b];
                b != c
                    && (0..nb).any(|k| {
                        let branch_of_c = self.bodies[k].parent.is_some_and(|p| carrier[p] == c);
                        carrier[k] == k && branch_of_c && !in_subtree(k, b)
                    })
            });
            match stays {
                Some(b) => own_carrier[b] = true,
                None => break (carrier, in_carrier),
            }
        };
        let mut new_index = vec![usize::MAX; nb];
        let kept: Vec<usize> = (0..nb).filter(|&b| carrier[b] == b).collect();
        for (i, &b) in kept.iter().enumerate() {
            new_index[b] = i;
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
        for inf in out
            .inflatables
            .iter_mut()
            .filter(|i| carrier[i.body] != i.body)
        {
            inf.axis = in_carrier[inf.body] * inf.axis;
            inf.root = (in_carrier[inf.body] * Point3::from(inf.root)).coords;
        }
        for f in out.frames.iter_mut().filter(|f| carrier[f.body] != f.body) {
            f.placement = in_carrier[f.body] * f.placement;
        }
        for (b, p) in out.payloads.iter_mut().filter(|(b, _)| carrier[*b] != *b) {
            let i = on_carrier(*b, &p.spatial_inertia());
            *p = Payload {
                mass: i.mass,
                com: i.com,
                inertia: i.inertia_com,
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

    /// The carrier of each body (itself where it is the root, on a moving
    /// joint or `own[b]`; else its parent's) and its pose in the carrier's
    /// frame.
    fn carriers(&self, own: &[bool]) -> (Vec<usize>, Vec<Isometry3<f64>>) {
        let nb = self.bodies.len();
        let mut carrier = vec![0usize; nb];
        let mut in_carrier = vec![Isometry3::identity(); nb];
        for (b, body) in self.bodies.iter().enumerate() {
            match body.parent {
                Some(p) if body.joint.kind == JointKind::Fixed && !own[b] => {
                    carrier[b] = carrier[p];
                    in_carrier[b] = in_carrier[p] * body.joint.origin;
                }
                _ => carrier[b] = b,
            }
        }
        (carrier, in_carrier)
    }
}
