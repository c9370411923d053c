//! Inflatable-beam physics of popup (thesis Sec. 2.3, 2.4, 3.1; gas budget Sec. 1.2.1,
//! 3.2.2). Pure functions in SI units; each names its thesis equation.
//!
//! Table of contents:
//! - [`tube`] — wall material [`Wall`] and geometry [`Tube`], validation.
//! - [`section`] — area, second moment (thin wall, as the thesis), polar moment, mass, volume.
//! - [`formulation`] — the collapse-moment [`Formulation`] setting.
//! - [`collapse`] — collapse and wrinkling moments, Eqs. (2.3)–(2.14), (2.35).
//! - [`prestress`] — pre-stressed geometry, Eqs. (2.28)–(2.30).
//! - [`moduli`] — equivalent moduli E_p, G_p, Eqs. (2.18)–(2.19).
//! - [`cantilever`] — tip deflection/rotation and equivalent stiffness, Eqs. (2.17), (2.20)–(2.27).
//! - [`lumped`] — LPM/PRBM stiffness, Eqs. (2.39)–(2.42), the L/3 PRBM, the lumped chain.
//! - [`timoshenko`] — Timoshenko element stiffness, Eqs. (2.45)–(2.46).
//! - [`post_wrinkling`] — Veldman's wrinkle angle, curvature, load–deflection, Eqs. (2.34)–(2.37).
//! - [`dynamics`] — first cantilever frequency, log-decrement damping, Eqs. (3.1), (3.3).
//! - [`gas`] — gas and tank volume per inflation.
//! - [`sizing`] — allowed tip force and payload without wrinkles.
//! - [`error`] — [`BeamError`].

pub mod cantilever;
pub mod collapse;
pub mod dynamics;
pub mod error;
pub mod formulation;
pub mod gas;
pub mod lumped;
pub mod moduli;
pub mod post_wrinkling;
pub mod prestress;
pub mod section;
pub mod sizing;
pub mod timoshenko;
pub mod tube;

pub use collapse::{collapse_moment, wrinkling_moment};
pub use error::BeamError;
pub use formulation::Formulation;
pub use sizing::pressure_for_moment;
pub use tube::{Tube, Wall};
