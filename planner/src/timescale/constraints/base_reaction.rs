//! The reaction wrench of the arm on its spacecraft bus, held by station keeping.
//!
//! With the base held (thrusters under a station-keeping controller), the wrench the
//! arm exerts on the bus is minus the RNEA root wrench, affine in (a, b) like every
//! section wrench: w = W_a a + W_b b + W_c ([`StageLoads::root`], base axes, moment
//! about the base origin). The attitude of the bus answers to the torque about its
//! centre of mass c, so the torque is moved there: T_c = T_o − c × F (c in the base
//! frame). Two cones per grid point, one per constraint value:
//!
//! - `base_force`: ‖F‖ ≤ F_allow,
//! - `base_torque`: ‖T_c‖ ≤ T_allow,
//!
//! with the allowances from [`station_keeping_allowance`]: the thruster authority, and
//! what keeps a PD of bandwidth ω on the composite it moves (bus and locked arm, mass m,
//! inertia I about the system COM; the verifier's station keeping is sized so) within
//! the scene's drift tolerances. A quasi-static reaction leaves a position error
//! F/(m ω²) and an attitude error ≈ I⁻¹T/ω², at most ‖T‖/(I_min ω²); the allowance
//! keeps the fraction [`STATION_KEEPING_FRACTION`] of the tolerance for them, the rest
//! for the dynamic response (the thruster lag, a reaction that changes, the arm's
//! compliance, the composite moving away from the start configuration it is taken at).
use nalgebra::{Vector3, Vector6};

use crate::timescale::constraint::Constraint;
use crate::timescale::form::{ConeRow, PointRows};
use crate::timescale::path::{Needs, PathPoint};

/// Fraction of the station-keeping drift tolerance a quasi-static reaction may use.
pub const STATION_KEEPING_FRACTION: f64 = 0.5;

/// Which part of the reaction is bounded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseReactionPart {
    /// ‖F‖, N.
    Force,
    /// ‖T_c‖ about the bus COM, N·m.
    Torque,
}

/// One cone per grid point on the force or the torque of the arm's reaction on its bus.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseReaction {
    pub part: BaseReactionPart,
    /// m, the bus centre of mass in the robot base frame (the torque is about it).
    pub about: Vector3<f64>,
    /// N (force) or N·m (torque), > 0.
    pub bound: f64,
}

impl BaseReaction {
    pub fn force(bound: f64) -> Self {
        Self {
            part: BaseReactionPart::Force,
            about: Vector3::zeros(),
            bound,
        }
    }

    pub fn torque(about: Vector3<f64>, bound: f64) -> Self {
        Self {
            part: BaseReactionPart::Torque,
            about,
            bound,
        }
    }
}

/// `[T_c; F]` of a `[T_o; F]` wrench moved from the base origin to `c`.
pub fn about_point(w: &Vector6<f64>, c: &Vector3<f64>) -> Vector6<f64> {
    let f = Vector3::new(w[3], w[4], w[5]);
    let t = Vector3::new(w[0], w[1], w[2]) - c.cross(&f);
    Vector6::new(t.x, t.y, t.z, f.x, f.y, f.z)
}

/// The station-keeping allowances `(force N, torque N·m)`: the smaller of the thruster
/// authority and `STATION_KEEPING_FRACTION · m ω² · tol_position` (force),
/// `STATION_KEEPING_FRACTION · I_min ω² · tol_attitude` (torque), with ω = 2π·bandwidth.
/// Also returns which of the two sets each: `true` = the drift tolerance.
pub fn station_keeping_allowance(
    mass: f64,
    min_inertia: f64,
    omega: f64,
    thruster_force: f64,
    thruster_torque: f64,
    position_tolerance: f64,
    attitude_tolerance: f64,
) -> ((f64, bool), (f64, bool)) {
    let drift_f = STATION_KEEPING_FRACTION * mass * omega * omega * position_tolerance;
    let drift_t = STATION_KEEPING_FRACTION * min_inertia * omega * omega * attitude_tolerance;
    (
        (thruster_force.min(drift_f), drift_f < thruster_force),
        (thruster_torque.min(drift_t), drift_t < thruster_torque),
    )
}

impl Constraint for BaseReaction {
    fn name(&self) -> &str {
        match self.part {
            BaseReactionPart::Force => "base_force",
            BaseReactionPart::Torque => "base_torque",
        }
    }
    fn needs(&self) -> Needs {
        Needs {
            loads: true,
            ee: false,
        }
    }
    fn emit(&self, pt: &PathPoint, source: u32, rows: &mut PointRows) {
        let Some(loads) = &pt.loads else { return };
        // The reaction is minus the root wrench: the same norm.
        let (w, select): ([Vector6<f64>; 3], [usize; 3]) = match self.part {
            BaseReactionPart::Force => (loads.root, [3, 4, 5]),
            BaseReactionPart::Torque => {
                (loads.root.map(|w| about_point(&w, &self.about)), [0, 1, 2])
            }
        };
        rows.cones
            .push(ConeRow::from_selector(&select, &w, self.bound, source, 0));
    }
    fn check(&self, _: usize, _: Option<usize>) -> Result<(), String> {
        if !(self.bound.is_finite() && self.bound > 0.0) {
            return Err(format!(
                "{}: bound {} is not a finite value > 0",
                self.name(),
                self.bound
            ));
        }
        if !self.about.iter().all(|x| x.is_finite()) {
            return Err(format!(
                "{}: point {:?} is not finite",
                self.name(),
                self.about
            ));
        }
        Ok(())
    }
}
