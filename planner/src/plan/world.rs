//! The collision world of a scene: robot links from the URDF collision geometry,
//! self-collision between non-adjacent links, the static scene bodies, the bodies
//! carried with the payload, the clearance margin; forward kinematics of every link in
//! the world frame and the displacement bounds of the dense motion check.

use nalgebra::{DVector, Isometry3};
use popup_model::kinematics::forward_kinematics;
use popup_model::robot::{read_urdf, Data, Model};
use popup_model::scene::Scene;
use std::cell::RefCell;

use super::error::PlanError;
use popup_model::mesh::PackagePaths;

use crate::collision::{link_collision_shapes, CollisionReport, CollisionWorld, MotionReport};

/// A scene's collision world with the robot's kinematics.
pub struct SceneWorld<'m> {
    pub world: CollisionWorld,
    model: &'m Model,
    base: Isometry3<f64>,
    /// m/rad, per joint: bound on the displacement of any robot point per unit joint motion.
    pub radius: Vec<f64>,
    data: RefCell<Data>,
}

impl<'m> SceneWorld<'m> {
    /// Build the world of `scene` for `model` (its bodies = the URDF links), with the
    /// carried bodies attached at their pose relative to the payload link at `q0`.
    pub fn new(scene: &Scene, model: &'m Model, q0: &DVector<f64>) -> Result<Self, PlanError> {
        let mut world =
            CollisionWorld::from_bodies(scene.static_bodies(), scene.planner.clearance)?;
        let urdf = read_urdf(&scene.robot.urdf)?;
        let dir = scene
            .robot
            .urdf
            .parent()
            .map(|p| p.to_path_buf())
            .unwrap_or_default();
        let packages = PackagePaths::from_env(&scene.robot.package_paths);
        for link in &urdf.links {
            let Some(b) = model.body_index(&link.name) else {
                continue;
            };
            for (k, (shape, local)) in link_collision_shapes(link, &dir, &packages)?
                .into_iter()
                .enumerate()
            {
                let name = if k == 0 {
                    link.name.clone()
                } else {
                    format!("{}#{k}", link.name)
                };
                world.add_link_shape(b, &name, &shape, local)?;
            }
        }
        let parents: Vec<Option<usize>> = model.bodies().iter().map(|b| b.parent).collect();
        world.allow_adjacent(&parents);
        if let Some(m) = &scene.robot.mounted_on {
            world.allow_link_body(0, m)?;
        }
        let base = scene.base_isometry();
        let mut data = Data::new(model);
        let poses = link_poses(model, &mut data, &base, q0);
        if let Some(p) = &scene.payload {
            let link = model.body_index(&p.frame).ok_or_else(|| PlanError::Scene {
                file: scene.source.display().to_string(),
                message: format!(
                    "key `payload.frame` = {:?}: expected a URDF link of {}",
                    p.frame,
                    model.name()
                ),
            })?;
            let carried: Vec<_> = scene.carried_bodies().collect();
            for body in &carried {
                world.attach_body(link, body, &poses[link])?;
            }
            if !carried.is_empty() {
                // The gripper holds the carried bodies: the payload link's rigid group
                // (links joined to it by fixed joints) may touch them.
                for other in rigid_group(model, link) {
                    if other != link {
                        world.allow_link_pair(link, other);
                    }
                }
            }
        }
        let joint_child: Vec<usize> = model.joints().iter().map(|j| j.body).collect();
        let radius = world.serial_radius_bounds(&poses, &joint_child)?;
        Ok(SceneWorld {
            world,
            model,
            base,
            radius,
            data: RefCell::new(data),
        })
    }

    /// Let the links rigidly joined to `body` (the gripper) touch the static body
    /// `handle`: the world of the capture leg, which ends on the handle.
    pub fn allow_gripper_on(&mut self, body: usize, handle: &str) -> Result<(), PlanError> {
        for link in rigid_group(self.model, body) {
            self.world.allow_link_body(link, handle)?;
        }
        Ok(())
    }

    /// World pose of every body at `q`.
    pub fn poses(&self, q: &[f64]) -> Vec<Isometry3<f64>> {
        let q = DVector::from_column_slice(q);
        link_poses(self.model, &mut self.data.borrow_mut(), &self.base, &q)
    }

    /// Check one configuration.
    pub fn check(&self, q: &[f64]) -> Result<CollisionReport, PlanError> {
        Ok(self.world.check(&self.poses(q))?)
    }

    /// Dense check of the straight joint-space motion `a -> b`.
    pub fn check_motion(&self, a: &[f64], b: &[f64]) -> Result<MotionReport, PlanError> {
        Ok(self
            .world
            .check_motion(|q| self.poses(q), a, b, &self.radius)?)
    }
}

/// World pose of every body of `model` at `q` (base pose `base`).
pub fn link_poses(
    model: &Model,
    data: &mut Data,
    base: &Isometry3<f64>,
    q: &DVector<f64>,
) -> Vec<Isometry3<f64>> {
    forward_kinematics(model, data, q);
    data.body_pose.iter().map(|p| base * p).collect()
}

/// Bodies rigidly joined to `body` through fixed joints (including itself).
fn rigid_group(model: &Model, body: usize) -> Vec<usize> {
    use popup_model::robot::JointKind;
    let bodies = model.bodies();
    let mut root = body;
    while bodies[root].joint.kind == JointKind::Fixed {
        match bodies[root].parent {
            Some(p) => root = p,
            None => break,
        }
    }
    let mut group = vec![root];
    let mut i = 0;
    while i < group.len() {
        let g = group[i];
        for (c, b) in bodies.iter().enumerate() {
            if b.parent == Some(g) && b.joint.kind == JointKind::Fixed {
                group.push(c);
            }
        }
        i += 1;
    }
    group.sort_unstable();
    group
}
