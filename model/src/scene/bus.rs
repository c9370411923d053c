//! The spacecraft bus the robot is mounted on: its mass properties and its station
//! keeping (keys of the `[[body]]` with `role = "spacecraft_bus"` that `robot.mounted_on`
//! names).
//!
//! The verifier floats that bus (free base held by a PD through lagged thrusters) and the
//! planner bounds the reaction wrench the arm puts on it; both read these keys and
//! nothing else, so no bus number is hidden in either. On the mounted bus the keys
//! `mass`, `inertia` and `[body.station_keeping]` are required (there is no defensible
//! default for a spacecraft); `com` defaults to the body frame origin.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use serde::{Deserialize, Serialize};

use super::body::{Body, BodyRole};
use super::check::Checker;
use super::payload::check_inertia;

/// `[body.station_keeping]`: how the bus holds its pose against the arm's reaction.
///
/// The controller is a PD per axis of bandwidth ω = 2π·`bandwidth` on the bus mass and
/// inertia (K_p = m ω², K_d = 2 m ω; attitude with the inertia tensor), through thrusters
/// with a first-order lag, saturated at the authority. A quasi-static reaction force F
/// then leaves a position error ≈ F/(m ω²), a torque T an attitude error ≈ T/(I ω²).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StationKeeping {
    /// N > 0, the largest force magnitude the thrusters apply, in any direction.
    pub thruster_force: f64,
    /// N·m > 0, the largest torque magnitude the thrusters apply, about any axis.
    pub thruster_torque: f64,
    /// Hz > 0, closed-loop bandwidth of the position and attitude loops.
    pub bandwidth: f64,
    /// s >= 0, first-order thruster time constant τ_s (thesis Sec. 4.3.2: 50 ms);
    /// must be < 1/(π·bandwidth), beyond which the PD with the lag is unstable.
    pub thruster_lag: f64,
    /// m > 0, largest admissible position drift of the bus (the verifier's monitor).
    pub position_tolerance: f64,
    /// rad in (0, π], largest admissible attitude drift of the bus.
    pub attitude_tolerance: f64,
}

impl StationKeeping {
    /// rad/s, ω = 2π·bandwidth.
    pub fn omega(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.bandwidth
    }

    /// Range checks, with `key` the path of the table.
    pub fn validate(&self, key: &str, c: &mut Checker) {
        c.positive(&format!("{key}.thruster_force"), self.thruster_force, "N");
        c.positive(
            &format!("{key}.thruster_torque"),
            self.thruster_torque,
            "N*m",
        );
        let bw_ok = c.positive(&format!("{key}.bandwidth"), self.bandwidth, "Hz");
        if c.non_negative(&format!("{key}.thruster_lag"), self.thruster_lag, "s") && bw_ok {
            let max = 1.0 / (std::f64::consts::PI * self.bandwidth);
            if self.thruster_lag >= max {
                c.fail(
                    &format!("{key}.thruster_lag"),
                    self.thruster_lag,
                    format!(
                        "a lag < 1/(pi*bandwidth) = {max:.4} s (s): a PD of bandwidth \
                         {} Hz through a slower thruster lag is unstable",
                        self.bandwidth
                    ),
                );
            }
        }
        c.positive(
            &format!("{key}.position_tolerance"),
            self.position_tolerance,
            "m",
        );
        c.within_open_low(
            &format!("{key}.attitude_tolerance"),
            self.attitude_tolerance,
            0.0,
            std::f64::consts::PI,
            "rad",
        );
    }
}

/// The mounted spacecraft bus, resolved from its `[[body]]` (see [`super::Scene::bus`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Bus {
    /// Body name.
    pub name: String,
    /// World pose of the body frame.
    pub pose: Isometry3<f64>,
    /// kg.
    pub mass: f64,
    /// m, centre of mass in the body frame.
    pub com: Vector3<f64>,
    /// kg·m², about the COM in body axes.
    pub inertia: Matrix3<f64>,
    /// Station keeping.
    pub station_keeping: StationKeeping,
}

impl Bus {
    /// World position of the centre of mass.
    pub fn com_world(&self) -> Vector3<f64> {
        (self.pose * Point3::from(self.com)).coords
    }

    /// kg·m², inertia about the COM in world axes.
    pub fn inertia_world(&self) -> Matrix3<f64> {
        let r = self.pose.rotation.to_rotation_matrix();
        r.matrix() * self.inertia * r.matrix().transpose()
    }

    /// kg·m², the smallest principal moment.
    pub fn min_principal_inertia(&self) -> f64 {
        nalgebra::SymmetricEigen::new(self.inertia)
            .eigenvalues
            .min()
            .max(0.0)
    }
}

/// The mass-property and station-keeping keys of one body.
pub(crate) fn validate_body(k: &str, b: &Body, mounted: bool, c: &mut Checker) {
    let is_bus = b.role == BodyRole::SpacecraftBus;
    if !is_bus {
        for (set, key) in [
            (b.mass.is_some(), "mass"),
            (b.com.is_some(), "com"),
            (b.inertia.is_some(), "inertia"),
            (b.station_keeping.is_some(), "station_keeping"),
        ] {
            if set {
                c.fail(
                    &format!("{k}.{key}"),
                    format!("a value on a {:?} body", b.role),
                    "no such key: mass properties and station keeping belong to a \
                     role = \"spacecraft_bus\" body",
                );
            }
        }
        return;
    }
    match b.mass {
        Some(m) => {
            c.positive(&format!("{k}.mass"), m, "kg");
        }
        None if mounted => c.fail(
            &format!("{k}.mass"),
            "missing",
            "the mass of the spacecraft bus the robot is mounted on, kg > 0",
        ),
        None => {}
    }
    if let Some(com) = &b.com {
        c.position(&format!("{k}.com"), com);
    }
    match &b.inertia {
        Some(i) if c.finite_all(&format!("{k}.inertia"), i, "kg*m^2") => {
            if let Err(why) = check_inertia(&inertia_matrix(i)) {
                c.fail(
                    &format!("{k}.inertia"),
                    format!("{i:?} ({why})"),
                    "a physical inertia [ixx, iyy, izz, ixy, ixz, iyz] about the COM: \
                         principal moments > 0 with each <= the sum of the other two",
                );
            } else if nalgebra::SymmetricEigen::new(inertia_matrix(i))
                .eigenvalues
                .min()
                <= 0.0
            {
                c.fail(
                    &format!("{k}.inertia"),
                    format!("{i:?}"),
                    "principal moments > 0 (a spacecraft is not a rod)",
                );
            }
        }
        Some(_) => {}
        None if mounted => c.fail(
            &format!("{k}.inertia"),
            "missing",
            "the inertia of the bus about its COM, kg*m^2 [ixx, iyy, izz, ixy, ixz, iyz]",
        ),
        None => {}
    }
    match &b.station_keeping {
        Some(sk) => sk.validate(&format!("{k}.station_keeping"), c),
        None if mounted => c.fail(
            &format!("{k}.station_keeping"),
            "missing",
            "a [body.station_keeping] table (thruster_force N, thruster_torque N*m, \
             bandwidth Hz, thruster_lag s, position_tolerance m, attitude_tolerance rad)",
        ),
        None => {}
    }
}

/// `[ixx, iyy, izz, ixy, ixz, iyz]` as a matrix.
pub fn inertia_matrix(i: &[f64; 6]) -> Matrix3<f64> {
    let [ixx, iyy, izz, ixy, ixz, iyz] = *i;
    Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
}

/// The resolved bus of a validated body (None when a required key is absent).
pub(crate) fn resolve(b: &Body) -> Option<Bus> {
    Some(Bus {
        name: b.name.clone(),
        pose: b.pose.to_isometry(),
        mass: b.mass?,
        com: Vector3::from(b.com.unwrap_or_default()),
        inertia: inertia_matrix(b.inertia.as_ref()?),
        station_keeping: b.station_keeping?,
    })
}
