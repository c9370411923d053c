//! The joint path seen by the time scaling, and its geometry at one point.
use nalgebra::DVector;

use super::dynamics::{FrameDerivs, PathDynamics, StageLoads};
use crate::spline::CubicSpline;

/// A geometric joint path q(s) with two derivatives.
pub trait JointPath: Sync {
    /// Length of q.
    fn ndof(&self) -> usize;
    /// (q, q′, q″) at s, written into the given vectors (of length `ndof`).
    fn eval_into(
        &self,
        s: f64,
        q: &mut DVector<f64>,
        dq: &mut DVector<f64>,
        ddq: &mut DVector<f64>,
    );
}

impl JointPath for CubicSpline {
    fn ndof(&self) -> usize {
        self.dim()
    }
    fn eval_into(
        &self,
        s: f64,
        q: &mut DVector<f64>,
        dq: &mut DVector<f64>,
        ddq: &mut DVector<f64>,
    ) {
        CubicSpline::eval_into(self, s, q, dq, ddq)
    }
}

/// What a constraint needs beyond q, q′, q″.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Needs {
    /// Joint torques / section wrenches ([`StageLoads`]).
    pub loads: bool,
    /// End-effector derivatives ([`FrameDerivs`]).
    pub ee: bool,
}

impl Needs {
    /// Union of two needs.
    pub fn or(self, other: Needs) -> Needs {
        Needs {
            loads: self.loads || other.loads,
            ee: self.ee || other.ee,
        }
    }
}

/// Path geometry at one grid point (or sample).
#[derive(Debug, Clone, PartialEq)]
pub struct PathPoint {
    pub s: f64,
    pub q: DVector<f64>,
    pub dq: DVector<f64>,
    pub ddq: DVector<f64>,
    /// Present when some constraint needs loads.
    pub loads: Option<StageLoads>,
    /// Present when some constraint needs end-effector derivatives.
    pub ee: Option<FrameDerivs>,
}

impl PathPoint {
    /// Evaluate the path (and the dynamics, as `needs` asks) at s.
    pub fn evaluate(
        path: &dyn JointPath,
        dynamics: Option<&dyn PathDynamics>,
        needs: Needs,
        s: f64,
    ) -> Self {
        let n = path.ndof();
        let mut pt = Self {
            s,
            q: DVector::zeros(n),
            dq: DVector::zeros(n),
            ddq: DVector::zeros(n),
            loads: None,
            ee: None,
        };
        pt.evaluate_into(path, dynamics, needs, s);
        pt
    }

    /// [`PathPoint::evaluate`] into this point (its joint vectors of length
    /// `path.ndof()` are reused).
    pub fn evaluate_into(
        &mut self,
        path: &dyn JointPath,
        dynamics: Option<&dyn PathDynamics>,
        needs: Needs,
        s: f64,
    ) {
        self.s = s;
        path.eval_into(s, &mut self.q, &mut self.dq, &mut self.ddq);
        let (q, dq, ddq) = (&self.q, &self.dq, &self.ddq);
        match (needs.loads, dynamics, &mut self.loads) {
            (true, Some(d), Some(loads)) => d.loads_into(q, dq, ddq, loads),
            (true, Some(d), None) => self.loads = Some(d.loads(q, dq, ddq)),
            _ => self.loads = None,
        }
        self.ee = match (needs.ee, dynamics) {
            (true, Some(d)) => Some(d.ee(q, dq, ddq)),
            _ => None,
        };
    }
}
