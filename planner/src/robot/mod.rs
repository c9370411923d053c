//! The planner's view of a popup-model robot: the traits of the path and
//! time-scaling modules implemented for [`popup_model::robot::Model`].
//!
//! - [`kinematics`] — [`crate::path::Kinematics`] for an EE frame.

pub mod kinematics;

pub use kinematics::RobotKinematics;
