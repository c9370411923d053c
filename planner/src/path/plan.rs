//! Cartesian path → decimated joint knots, in one call.

use nalgebra::DVector;

use super::cartesian::CartesianPath;
use super::cubic::NotAKnotCubic;
use super::decimate::decimate;
use super::error::PathError;
use super::ik::Gradient;
use super::joint_path::JointPath;
use super::kinematics::Kinematics;
use super::pose_error::PoseError;
use super::resolve::resolve_path;
use super::settings::PathSettings;

/// A Cartesian path resolved into joint space.
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianPlan {
    /// The knots to hand to the time scaling (joint waypoints + their `s`).
    pub knots: JointPath,
    /// The dense DLS solution the knots were chosen from.
    pub dense: JointPath,
    /// Largest joint deviation of the not-a-knot cubic through the knots from
    /// the dense solution, rad.
    pub joint_deviation: f64,
    /// Largest EE position deviation of that cubic from the Cartesian path at
    /// the dense samples, m.
    pub position_deviation: f64,
    /// Largest EE rotation deviation of that cubic from the path, rad.
    pub orientation_deviation: f64,
}

/// Resolve `path` from `q_start` ([`resolve_path`]) and decimate the result
/// ([`decimate`], the waypoints are always knots).
pub fn plan_cartesian<K: Kinematics + ?Sized>(
    kin: &K,
    path: &CartesianPath,
    q_start: &DVector<f64>,
    settings: &PathSettings,
    objective: Option<Gradient>,
) -> Result<CartesianPlan, PathError> {
    settings.validate()?;
    let dense = resolve_path(kin, path, q_start, &settings.ik, objective)?;
    let dec = decimate(&dense, path.waypoint_fractions(), &settings.decimation)?;
    let c = NotAKnotCubic::new(&dec.knots.s, &dec.knots.q)
        .ok_or(PathError::NonFinite { what: "knots" })?;
    let (mut dp, mut da) = (0.0f64, 0.0f64);
    for &s in &dense.s {
        let e = PoseError::between(&path.pose(s), &kin.ee_pose(&c.eval(s)));
        dp = dp.max(e.distance());
        da = da.max(e.angle);
    }
    Ok(CartesianPlan {
        knots: dec.knots,
        dense,
        joint_deviation: dec.max_deviation,
        position_deviation: dp,
        orientation_deviation: da,
    })
}
