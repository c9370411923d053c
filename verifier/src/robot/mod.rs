//! The robot as a rapier multibody.
//!
//! - [`kin`] — the verifier's own rigid forward kinematics, math conversions.
//! - [`build`] — [`build_robot`]: URDF + sidecar description, plan conditions,
//!   defects and settings → [`RobotSim`].

pub mod build;
pub mod kin;

pub use build::{build_robot, check_defect_names, RobotSim, SimJoint, SimLink, SimMimic};
