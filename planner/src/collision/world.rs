//! The collision world: static bodies, robot link shapes, self-collision pairs, a
//! clearance margin, and the distance check of one configuration.

use std::collections::BTreeSet;

use nalgebra::Isometry3;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::query;
use popup_model::scene::Body;

use super::convert::to_pose;
use super::shape::{Geometry, Shape, ShapeError};

/// A static body of the world.
#[derive(Debug, Clone)]
pub struct StaticBody {
    /// Unique name (from the scene).
    pub name: String,
    /// World pose of the body frame.
    pub pose: Isometry3<f64>,
    pub(crate) geometry: Geometry,
}

/// One collision shape rigidly attached to a robot link.
#[derive(Debug, Clone)]
pub struct LinkShape {
    /// Index of the link in the pose slice given to [`CollisionWorld::check`].
    pub link: usize,
    /// Link name (for reports).
    pub name: String,
    /// Pose of the shape in the link frame.
    pub local: Isometry3<f64>,
    pub(crate) geometry: Geometry,
}

/// The two closest (or most deeply penetrating) objects.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ClosestPair {
    /// A robot link name.
    pub a: String,
    /// A body name, or another link name for self-collision.
    pub b: String,
}

/// Result of checking one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionReport {
    /// m, signed distance of the closest checked pair: the separation, or minus the
    /// penetration depth; +∞ when nothing is checked.
    pub min_distance: f64,
    /// Which pair it is (None when nothing is checked).
    pub closest: Option<ClosestPair>,
    /// `min_distance < clearance`.
    pub in_collision: bool,
}

/// Why a check cannot run.
#[derive(Debug, thiserror::Error)]
pub enum CollisionError {
    #[error(transparent)]
    Shape(#[from] ShapeError),
    #[error(
        "link shape `{name}` refers to link index {link}, but only {poses} link poses were given"
    )]
    MissingLinkPose {
        name: String,
        link: usize,
        poses: usize,
    },
    #[error("parry cannot compute the distance between `{a}` and `{b}`")]
    Unsupported { a: String, b: String },
    #[error("clearance = {value}: expected a finite number >= 0 (m)")]
    BadClearance { value: f64 },
    #[error("no static body named `{name}` (bodies: {known:?})")]
    UnknownBody { name: String, known: Vec<String> },
}

/// Static bodies + robot link shapes + which pairs are checked.
#[derive(Debug, Clone, Default)]
pub struct CollisionWorld {
    statics: Vec<StaticBody>,
    links: Vec<LinkShape>,
    /// Unordered link-index pairs not checked against each other (adjacent links).
    allowed_link_pairs: BTreeSet<(usize, usize)>,
    /// (link index, static body index) pairs not checked (the base on its mount).
    allowed_link_body: BTreeSet<(usize, usize)>,
    clearance: f64,
}

fn ordered(a: usize, b: usize) -> (usize, usize) {
    (a.min(b), a.max(b))
}

impl CollisionWorld {
    /// An empty world keeping `clearance` (m, >= 0).
    pub fn new(clearance: f64) -> Result<Self, CollisionError> {
        if !(clearance.is_finite() && clearance >= 0.0) {
            return Err(CollisionError::BadClearance { value: clearance });
        }
        Ok(CollisionWorld {
            clearance,
            ..Default::default()
        })
    }

    /// A world holding `bodies` as static bodies (e.g. `scene.static_bodies()`).
    pub fn from_bodies<'a>(
        bodies: impl IntoIterator<Item = &'a Body>,
        clearance: f64,
    ) -> Result<Self, CollisionError> {
        let mut w = CollisionWorld::new(clearance)?;
        for b in bodies {
            let shape = Shape::from_spec(&b.name, &b.shape)?;
            w.add_static(&b.name, &shape, b.pose.to_isometry())?;
        }
        Ok(w)
    }

    /// m, the clearance margin.
    pub fn clearance(&self) -> f64 {
        self.clearance
    }

    /// Static bodies.
    pub fn statics(&self) -> &[StaticBody] {
        &self.statics
    }

    /// Robot link shapes.
    pub fn link_shapes(&self) -> &[LinkShape] {
        &self.links
    }

    /// Add a static body at world pose `pose`.
    pub fn add_static(
        &mut self,
        name: &str,
        shape: &Shape,
        pose: Isometry3<f64>,
    ) -> Result<(), CollisionError> {
        let geometry = shape.geometry(name)?;
        self.statics.push(StaticBody {
            name: name.to_string(),
            pose,
            geometry,
        });
        Ok(())
    }

    /// Attach a shape to robot link `link` (index into the pose slice) at `local`.
    pub fn add_link_shape(
        &mut self,
        link: usize,
        name: &str,
        shape: &Shape,
        local: Isometry3<f64>,
    ) -> Result<(), CollisionError> {
        let geometry = shape.geometry(name)?;
        self.links.push(LinkShape {
            link,
            name: name.to_string(),
            local,
            geometry,
        });
        Ok(())
    }

    /// Attach a scene body carried by the robot (e.g. grasped debris) to link `link`:
    /// it keeps the relative pose it has at the start, where the body is at its scene
    /// pose and the link at `link_pose_at_start`. It is then checked like a link shape
    /// (never against its own link).
    pub fn attach_body(
        &mut self,
        link: usize,
        body: &Body,
        link_pose_at_start: &Isometry3<f64>,
    ) -> Result<(), CollisionError> {
        let shape = Shape::from_spec(&body.name, &body.shape)?;
        let local = link_pose_at_start.inverse() * body.pose.to_isometry();
        self.add_link_shape(link, &body.name, &shape, local)
    }

    /// Do not check links `a` and `b` against each other (e.g. adjacent links).
    pub fn allow_link_pair(&mut self, a: usize, b: usize) {
        self.allowed_link_pairs.insert(ordered(a, b));
    }

    /// Allow every parent-child pair: `parents[i]` is the parent link index of link `i`.
    pub fn allow_adjacent(&mut self, parents: &[Option<usize>]) {
        for (i, p) in parents.iter().enumerate() {
            if let Some(p) = p {
                self.allow_link_pair(i, *p);
            }
        }
    }

    /// Do not check link `link` against the static body `body` (e.g. the base on the
    /// body it is mounted on).
    pub fn allow_link_body(&mut self, link: usize, body: &str) -> Result<(), CollisionError> {
        let idx = self
            .statics
            .iter()
            .position(|s| s.name == body)
            .ok_or_else(|| CollisionError::UnknownBody {
                name: body.to_string(),
                known: self.statics.iter().map(|s| s.name.clone()).collect(),
            })?;
        self.allowed_link_body.insert((link, idx));
        Ok(())
    }

    /// m, the smallest thickness lower bound over all shapes (+∞ if none).
    pub fn min_thickness(&self) -> f64 {
        self.statics
            .iter()
            .map(|s| s.geometry.thickness)
            .chain(self.links.iter().map(|l| l.geometry.thickness))
            .fold(f64::INFINITY, f64::min)
    }

    /// Check one configuration given the world pose of every link.
    pub fn check(&self, link_poses: &[Isometry3<f64>]) -> Result<CollisionReport, CollisionError> {
        let mut world_of = Vec::with_capacity(self.links.len());
        for l in &self.links {
            let pose = link_poses
                .get(l.link)
                .ok_or_else(|| CollisionError::MissingLinkPose {
                    name: l.name.clone(),
                    link: l.link,
                    poses: link_poses.len(),
                })?;
            world_of.push(to_pose(&(pose * l.local * l.geometry.offset)));
        }
        // World AABBs: the distance between two boxes is a lower bound of the
        // distance between the shapes, so a pair whose boxes are already at least
        // `best` apart cannot lower the minimum and is skipped (exact result).
        let link_boxes: Vec<Aabb> = self
            .links
            .iter()
            .zip(&world_of)
            .map(|(l, p)| l.geometry.shape.compute_aabb(p))
            .collect();
        let static_poses: Vec<_> = self
            .statics
            .iter()
            .map(|s| to_pose(&(s.pose * s.geometry.offset)))
            .collect();
        let static_boxes: Vec<Aabb> = self
            .statics
            .iter()
            .zip(&static_poses)
            .map(|(s, p)| s.geometry.shape.compute_aabb(p))
            .collect();
        let mut best = f64::INFINITY;
        let mut pair: Option<(usize, Target)> = None;
        for (i, l) in self.links.iter().enumerate() {
            for (j, s) in self.statics.iter().enumerate() {
                if self.allowed_link_body.contains(&(l.link, j))
                    || aabb_distance(&link_boxes[i], &static_boxes[j]) >= best
                {
                    continue;
                }
                let sp = static_poses[j];
                let d = signed_distance(&world_of[i], &l.geometry, &sp, &s.geometry).ok_or_else(
                    || CollisionError::Unsupported {
                        a: l.name.clone(),
                        b: s.name.clone(),
                    },
                )?;
                if d < best {
                    best = d;
                    pair = Some((i, Target::Body(j)));
                }
            }
            for (k, m) in self.links.iter().enumerate().skip(i + 1) {
                if m.link == l.link
                    || self.allowed_link_pairs.contains(&ordered(l.link, m.link))
                    || aabb_distance(&link_boxes[i], &link_boxes[k]) >= best
                {
                    continue;
                }
                let d = signed_distance(&world_of[i], &l.geometry, &world_of[k], &m.geometry)
                    .ok_or_else(|| CollisionError::Unsupported {
                        a: l.name.clone(),
                        b: m.name.clone(),
                    })?;
                if d < best {
                    best = d;
                    pair = Some((i, Target::Link(k)));
                }
            }
        }
        Ok(CollisionReport {
            min_distance: best,
            closest: pair.map(|(i, t)| ClosestPair {
                a: self.links[i].name.clone(),
                b: match t {
                    Target::Body(j) => self.statics[j].name.clone(),
                    Target::Link(k) => self.links[k].name.clone(),
                },
            }),
            in_collision: best < self.clearance,
        })
    }
}

#[derive(Clone, Copy)]
enum Target {
    Body(usize),
    Link(usize),
}

/// Signed distance: separation, or minus the penetration depth.
/// Euclidean distance between two axis-aligned boxes (0 if they overlap).
fn aabb_distance(a: &Aabb, b: &Aabb) -> f64 {
    let gap = |lo1: f64, hi1: f64, lo2: f64, hi2: f64| (lo2 - hi1).max(lo1 - hi2).max(0.0);
    let dx = gap(a.mins.x, a.maxs.x, b.mins.x, b.maxs.x);
    let dy = gap(a.mins.y, a.maxs.y, b.mins.y, b.maxs.y);
    let dz = gap(a.mins.z, a.maxs.z, b.mins.z, b.maxs.z);
    (dx * dx + dy * dy + dz * dz).sqrt()
}

fn signed_distance(
    p1: &parry3d_f64::math::Pose,
    g1: &Geometry,
    p2: &parry3d_f64::math::Pose,
    g2: &Geometry,
) -> Option<f64> {
    let d = query::distance(p1, &*g1.shape, p2, &*g2.shape)
        .ok()?
        .distance;
    if d > 0.0 {
        return Some(d);
    }
    match query::contact(p1, &*g1.shape, p2, &*g2.shape, 0.0) {
        Ok(Some(c)) => Some(c.dist.min(0.0)),
        Ok(None) => Some(0.0),
        Err(_) => None,
    }
}
