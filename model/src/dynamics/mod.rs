//! Rigid-body dynamics with section wrenches.
//!
//! - [`section`] — [`SectionWrench`] and the [`Loads`] output of the RNEA.
//! - [`mod@rnea`] — inverse dynamics: joint torques and section wrenches.
//! - [`mod@crba`] — joint-space mass matrix.
//! - [`nonlinear`] — `h(q, q̇)`.
//! - [`affine`] — loads along a path, affine in `(s̈, ṡ²)` (its two passes
//!   in one traversal: `pair`).
//! - [`composite`] — the locked arm as one rigid body.
//! - [`estimate`] — the external wrench at a frame from measured joint torques.

pub mod affine;
pub mod composite;
pub mod crba;
pub mod estimate;
pub mod nonlinear;
pub(crate) mod pair;
pub mod rnea;
pub mod section;

pub use affine::{affine_loads, affine_loads_into, AffineLoads};
pub use composite::composite_inertia;
pub use crba::crba;
pub use nonlinear::nonlinear_effects;
pub use rnea::{rnea, rnea_with_external, ExternalWrench};
pub use section::{bending_components, Loads, SectionWrench};
