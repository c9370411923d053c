//! Plan assembly: from a robot, limits and a joint path to the contents of a
//! plan file (shared by `popup retime` and `popup plan`).
//!
//! - [`limits`] — [`RobotLimits`] and the constraint set they become.
//! - [`retime`] — the checked time scaling of a robot path, samples, bindings,
//!   pressure advice.
//! - [`shape`] — input shaping of a sampled motion (ZV, ZVD) for a quiet end.
//! - [`error`] — [`AssembleError`].

pub mod error;
pub mod limits;
pub mod retime;
pub mod shape;

pub use error::AssembleError;
pub use limits::{constraints, section_limits, BaseReactionLimit, RobotLimits, WrinklingLimit};
pub use retime::{retime, PressureAdvice, RetimeInput, Retimed, BINDING_TOLERANCE};
pub use shape::{Shaper, ShaperKind};
