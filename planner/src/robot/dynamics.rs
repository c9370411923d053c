//! [`PathDynamics`] of a popup-model robot: joint torques and section wrenches
//! affine in (s̈, ṡ²) from popup-model's RNEA, and the EE path derivatives.

use std::sync::{Mutex, TryLockError};

use nalgebra::{DVector, Vector3};
use popup_model::dynamics::{affine_loads, affine_loads_into};
use popup_model::kinematics::frame_path_derivatives;
use popup_model::robot::{Data, FrameId, Model};

use crate::timescale::{FrameDerivs, PathDynamics, StageLoads};

/// A robot model (with its payloads attached), a gravity vector in the base
/// frame and the EE frame whose speed and acceleration are limited.
///
/// Runs on the model with its fixed links merged into their carriers
/// ([`Model::with_fixed_bodies_merged`]: the same torques, section wrenches
/// and frame motion, up to rounding, from fewer bodies; 14 → 8 on the
/// space arm).
///
/// Holds one workspace per thread that may call it at once (the time
/// scaling evaluates grid points on the threads of rayon's pool), so that
/// callers on different threads do not wait for each other.
pub struct RobotDynamics {
    /// The merged model (the same `q`, sections and frame ids).
    model: Model,
    ee: FrameId,
    gravity: Vector3<f64>,
    data: Vec<Mutex<Data>>,
}

impl RobotDynamics {
    pub fn new(model: &Model, ee: FrameId, gravity: Vector3<f64>) -> Self {
        let workspaces = rayon::current_num_threads().max(1) + 1;
        let model = model.with_fixed_bodies_merged();
        Self {
            ee,
            gravity,
            data: (0..workspaces)
                .map(|_| Mutex::new(Data::new(&model)))
                .collect(),
            model,
        }
    }

    fn with_data<T>(&self, f: impl FnOnce(&mut Data) -> T) -> T {
        // A free workspace, else wait for the first. Every algorithm rewrites
        // the workspace, so a poisoned lock is harmless (and which one is
        // used does not change a result).
        let mut guard = self
            .data
            .iter()
            .find_map(|m| match m.try_lock() {
                Ok(g) => Some(g),
                Err(TryLockError::Poisoned(e)) => Some(e.into_inner()),
                Err(TryLockError::WouldBlock) => None,
            })
            .unwrap_or_else(|| self.data[0].lock().unwrap_or_else(|e| e.into_inner()));
        f(&mut guard)
    }
}

impl PathDynamics for RobotDynamics {
    fn ndof(&self) -> usize {
        self.model.nq()
    }

    fn loads(&self, q: &DVector<f64>, dq: &DVector<f64>, ddq: &DVector<f64>) -> StageLoads {
        let l = self.with_data(|data| affine_loads(&self.model, data, q, dq, ddq, &self.gravity));
        StageLoads {
            tau: l.tau,
            sections: l.sections,
            root: l.root,
        }
    }

    fn loads_into(
        &self,
        q: &DVector<f64>,
        dq: &DVector<f64>,
        ddq: &DVector<f64>,
        out: &mut StageLoads,
    ) {
        self.with_data(|data| {
            affine_loads_into(
                &self.model,
                data,
                (q, dq, ddq),
                &self.gravity,
                (&mut out.tau, &mut out.sections, &mut out.root),
            )
        })
    }

    fn ee(&self, q: &DVector<f64>, dq: &DVector<f64>, ddq: &DVector<f64>) -> FrameDerivs {
        let (p1, p2, w1, w2) =
            self.with_data(|data| frame_path_derivatives(&self.model, data, self.ee, q, dq, ddq));
        FrameDerivs { p1, p2, w1, w2 }
    }
}
