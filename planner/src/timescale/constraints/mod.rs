//! The constraint types, one per file.
//!
//! | type | rows |
//! |---|---|
//! | [`JointVelocity`] | b·q′ᵢ² ≤ vᵢ² (bound on b) |
//! | [`JointAcceleration`] | −αᵢ ≤ q′ᵢa + q″ᵢb ≤ αᵢ |
//! | [`JointTorque`] | −τᵢ ≤ τ_a a + τ_b b + τ_c ≤ τᵢ (rated or peak) |
//! | [`EeSpeed`] | b‖p′‖² ≤ v0², b‖ω′‖² ≤ ω0² |
//! | [`EeAcceleration`] | ‖p′a + p″b‖ ≤ a0, ‖ω′a + ω″b‖ ≤ α0 (cones) |
//! | [`Wrinkling`] | ‖P(W_a a + W_b b + W_c)‖ ≤ M_allow per section (cones) |
//! | [`BaseReaction`] | ‖F‖ ≤ F_allow, ‖T_o − c×F‖ ≤ T_allow of the root wrench (cones) |
//! | [`PseudoJerk`] | \|a_{k+1} − a_k\| ≤ j·Δs (between stages) |
pub mod base_reaction;
pub mod ee_acceleration;
pub mod ee_speed;
pub mod joint_acceleration;
pub mod joint_torque;
pub mod joint_velocity;
pub mod pseudo_jerk;
pub mod wrinkling;

pub use base_reaction::{BaseReaction, BaseReactionPart};
pub use ee_acceleration::EeAcceleration;
pub use ee_speed::EeSpeed;
pub use joint_acceleration::JointAcceleration;
pub use joint_torque::{JointTorque, TorqueRating};
pub use joint_velocity::JointVelocity;
pub use pseudo_jerk::PseudoJerk;
pub use wrinkling::{Wrinkling, BENDING_COMPONENTS};

/// Check a per-joint limit vector: right length, positive and finite-or-∞.
pub(crate) fn check_limits(what: &str, limits: &[f64], ndof: usize) -> Result<(), String> {
    if limits.len() != ndof {
        return Err(format!(
            "{what}: {} limits given for {ndof} joints",
            limits.len()
        ));
    }
    if let Some((i, v)) = limits
        .iter()
        .enumerate()
        .find(|(_, v)| v.is_nan() || **v <= 0.0)
    {
        return Err(format!("{what}: limit of joint {i} is {v}, expected > 0"));
    }
    Ok(())
}
