//! popup-model: robot model from URDF + inflatable-link data, kinematics,
//! inverse dynamics with section wrenches, inflatable-beam physics.
//!
//! Conventions (robot part):
//! - SI units, radians. Base frame = the root link's frame (fixed base);
//!   gravity and all world quantities are given in it.
//! - URDF: child frame = joint frame moved by the joint,
//!   `parent_T_child = origin(xyz, rpy) · motion(axis, q)`, rpy fixed-axis
//!   `R = Rz(yaw) Ry(pitch) Rx(roll)`.
//! - `q` order: actuated joints (revolute, continuous, prismatic) in URDF
//!   document order of the `<joint>` elements ([`robot::Model::joint_names`]).
//! - Spatial vectors and Jacobian rows: `[angular; linear]` (Featherstone).
//! - Section wrench: the wrench the proximal side exerts on everything distal
//!   of the cut, `[moment; force]` in the section frame (x along the tube;
//!   torsion about x, bending about y and z). A horizontal cantilever along
//!   +x under gravity −z has `bending_y = −m g L` at its root.
//!
//! Modules: [`allocator`] (a popup process's malloc policy), [`spatial`] (6-D algebra), [`robot`] (model + data),
//! [`kinematics`], [`dynamics`], [`beam`] (closed-form inflatable-beam physics),
//! [`camera`] (pinhole visibility), [`planfile`] (the plan file shared by planner and verifier), [`scene`] (scene files), [`trapezoid`] (the thesis' trapezoidal velocity law), [`bounds`] (the ranges of user-given quantities), [`pneumatic`] (the pneumatic line of Fig. 2.2 as an ODE), [`deployment`] (deployment and withdrawal sequences, the mission's gas account, M_w during inflation).

pub mod allocator;
pub mod beam;
pub mod bounds;
pub mod camera;
pub mod deployment;
pub mod dynamics;
pub mod kinematics;
pub mod mesh;
pub mod planfile;
pub mod pneumatic;
pub mod robot;
pub mod scene;
pub mod spatial;
pub mod trapezoid;
pub mod waypoints;
