//! The kinematics a path resolver needs from a robot model.

use nalgebra::{DVector, Isometry3, Matrix6xX};

/// Forward kinematics, geometric Jacobian and joint limits of a serial arm.
///
/// Implemented by the real robot model (popup-model) at integration time and by
/// small hand-written arms in the tests. All quantities are in the robot **base
/// frame**, SI units, radians (metres for prismatic joints).
pub trait Kinematics {
    /// Number of actuated joints `n` (the length of every `q`).
    fn dof(&self) -> usize;

    /// Pose of the end-effector frame in the base frame, `T_base_ee(q)`.
    fn ee_pose(&self, q: &DVector<f64>) -> Isometry3<f64>;

    /// 6×n geometric Jacobian of the end-effector in the base frame.
    ///
    /// Row order: rows 0..3 are the **linear** velocity of the EE frame origin,
    /// rows 3..6 the **angular** velocity of the EE frame, both expressed in the
    /// base frame: `[v; ω] = J(q) q̇`.
    fn ee_jacobian(&self, q: &DVector<f64>) -> Matrix6xX<f64>;

    /// Lower joint limits (length `n`; `-inf` for an unbounded joint).
    fn lower(&self) -> &DVector<f64>;

    /// Upper joint limits (length `n`; `+inf` for an unbounded joint).
    fn upper(&self) -> &DVector<f64>;
}
