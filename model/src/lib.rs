//! popup-model: robot model from URDF + inflatable-link data, kinematics,
//! inverse dynamics with section wrenches.

pub mod dynamics;
pub mod kinematics;
pub mod robot;
pub mod spatial;
