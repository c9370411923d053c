//! The planner's view of a popup-model robot: the traits of the path and
//! time-scaling modules implemented for [`popup_model::robot::Model`].
//!
//! - [`kinematics`] — [`crate::path::Kinematics`] for an EE frame.
//! - [`dynamics`] — [`crate::timescale::PathDynamics`] (torques, section wrenches, EE).

pub mod dynamics;
pub mod kinematics;

pub use dynamics::RobotDynamics;
pub use kinematics::RobotKinematics;
