//! The flexible verification model: inflatable links lumped into rigid
//! segments joined by spring–damper virtual joints in a rapier multibody.
//!
//! - [`section`] — closed forms (tube section, lumped stiffness, Euler–Bernoulli).
//! - [`spec`] — link specs and settings ([`FlexLinkSpec`], [`PrbmSpec`], [`FlexSettings`]).
//! - [`build`] — attach a link after a rigid parent ([`attach_flexible_link`], [`attach_prbm_link`]).
//! - [`link`] — the built link ([`FlexLink`]): per-step spring update and load readout.
//! - [`modal`] — natural frequencies K φ = ω² M φ of a built multibody (time-step choice).
//! - [`monitor`] — worst M/M_w and M/M_c per link, with time and place.
//! - [`arm`] — a 7-joint two-link test chain (bench/test fixture).
//! - [`error`] — [`FlexError`].

pub mod arm;
pub mod build;
pub mod error;
pub mod link;
pub mod modal;
pub mod monitor;
pub mod section;
pub mod spec;

pub use build::{attach_flexible_link, attach_prbm_link, Attachment};
pub use error::FlexError;
pub use link::{FlexLink, SectionAxis, SpringLaw, StationLoad};
pub use monitor::{LinkLimits, LoadMonitor, LoadPeak};
pub use spec::{
    BendAxis, FlexLinkSpec, FlexSettings, PrbmPlacement, PrbmSpec, RootStub, StiffnessPoint,
    StiffnessTable, VirtualJointKind,
};
