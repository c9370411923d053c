//! Spatial (6-D) vector algebra after Featherstone, *Rigid Body Dynamics
//! Algorithms* (2008), ch. 2.
//!
//! Ordering convention: every 6-vector is `[angular; linear]`.
//! A motion vector is `[ω; v]` (v: velocity of the point at the frame origin),
//! a force vector is `[n; f]` (n: moment about the frame origin).
//!
//! - [`cross`] — the motion and force cross products `×` and `×*`.
//! - [`transform`] — Plücker transforms between frames.
//! - [`inertia`] — rigid-body spatial inertia.

pub mod cross;
pub mod inertia;
pub mod transform;

pub use cross::{angular, cross_force, cross_motion, linear, skew, spatial};
pub use inertia::SpatialInertia;
pub use transform::SpatialTransform;
