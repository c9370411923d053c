//! Kinematics: forward kinematics of bodies, sections and named frames,
//! spatial velocities/accelerations, geometric Jacobians, and the path
//! derivatives of a frame; the deflected arm's kinematics under its link
//! loads ([`deflected`], elastostatic compensation).
//!
//! All world quantities are in the base frame (the root link's frame).
//! Spatial vectors are `[angular; linear]` (see [`crate::spatial`]).

pub mod chain;
pub mod deflected;
pub mod differences;
pub mod forward;
pub mod jacobian;
pub mod motion;
pub mod path;
pub mod smoothing;

pub use chain::chain_length;
pub use differences::central_differences;
pub use forward::{forward_kinematics, frame_pose, frame_pose_by_id, joint_local_pose};
pub use jacobian::{frame_jacobian, ReferenceFrame};
pub use motion::{forward_motion, frame_classical_acceleration, frame_velocity, motion_subspace};
pub use path::frame_path_derivatives;
pub use smoothing::{smootherstep, triple_box};
