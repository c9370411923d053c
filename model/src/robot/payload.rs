//! Payloads rigidly attached to a link (grasped objects, tools).

use nalgebra::{Matrix3, Vector3};

use crate::spatial::SpatialInertia;

use super::check::inertia_problem;
use super::error::RobotError;
use super::model::Model;

/// A rigid payload: mass, centre of mass and rotational inertia about the
/// COM, both in the frame of the link it is attached to.
#[derive(Clone, Debug, PartialEq)]
pub struct Payload {
    /// kg.
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub com: Vector3<f64>,
    /// Rotational inertia about the COM, link axes, kg·m².
    pub inertia: Matrix3<f64>,
}

impl Payload {
    /// A point mass at `com`.
    pub fn point(mass: f64, com: Vector3<f64>) -> Self {
        Self {
            mass,
            com,
            inertia: Matrix3::zeros(),
        }
    }

    /// Why this payload is not physical, if it is not.
    pub fn problem(&self) -> Option<String> {
        if self.com.iter().any(|v| !v.is_finite()) {
            return Some("expected a finite centre of mass".into());
        }
        inertia_problem(self.mass, &self.inertia)
    }

    /// The payload's spatial inertia in the link frame.
    pub fn spatial_inertia(&self) -> SpatialInertia {
        SpatialInertia::new(self.mass, self.com, self.inertia)
    }
}

impl Model {
    /// Attach a payload rigidly to `link` (typically the end effector).
    /// Payloads accumulate; see [`Model::clear_payloads`].
    pub fn attach_payload(&mut self, link: &str, payload: &Payload) -> Result<(), RobotError> {
        let body = self.require_body(link)?;
        if let Some(reason) = payload.problem() {
            return Err(RobotError::InvalidPayload {
                robot: self.name.clone(),
                link: link.to_string(),
                reason,
            });
        }
        let b = &mut self.bodies[body];
        b.inertia = b.inertia.combined(&payload.spatial_inertia());
        self.payloads.push((body, payload.clone()));
        Ok(())
    }

    /// Remove all payloads (bodies get back their URDF inertia).
    pub fn clear_payloads(&mut self) {
        for b in &mut self.bodies {
            b.inertia = b.link_inertia;
        }
        self.payloads.clear();
    }
}
