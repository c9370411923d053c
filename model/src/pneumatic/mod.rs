//! The pneumatic line of Fig. 2.2 (thesis Sec. 2.1.1, 3.2.2) as an ODE: a tank, a pressure
//! reducing valve, two normally closed digital valves per link ("in" Vk_in, "out"
//! Vk_out) and the links. It gives each link's pressure p(t) during an inflation or a
//! deflation, the time to reach a fraction of p_R, and the gas drawn from the tank.
//!
//! Assumptions, each stated in its file: ideal gas; isothermal links and line at
//! `gas.temperature`; tank isothermal or adiabatic ([`TankProcess`]); ideal non-relieving
//! regulator with a dropout ([`Regulator`]); ISO 6358 valve flow ([`Valve`]); a link fills
//! from flat, as a bag at ambient pressure then as the rigid volume π r² L
//! ([`link`]); no line volume, no leaks (leaks are accounted at mission level,
//! [`crate::deployment::mission`]). The tank and gas are [`GasSupply`](crate::beam::gas::GasSupply)
//! of the static budget [`crate::beam::gas`].
//!
//! Table of contents:
//! - [`tank`] — [`TankProcess`], tank pressure of its gas mass.
//! - [`regulator`] — [`Regulator`]: p_R, dropout, outlet pressure.
//! - [`valve`] — [`Valve`]: ISO 6358 mass flow, C and b.
//! - [`link`] — link pressure of its gas mass (bag, then rigid).
//! - [`settings`] — [`LineSettings`], the `[pneumatic]` table.
//! - [`line`](mod@line) — [`Line`], [`LineState`], [`Valves`]: the ODE and its RK4 step.
//! - [`integrate`] — [`advance`] to an event, [`time_to_fill`], [`time_to_vent`].
//! - [`sample`] — [`Sample`], [`Sampler`].
//! - [`error`] — [`PneumaticError`].

pub mod error;
pub mod integrate;
pub mod line;
pub mod link;
pub mod regulator;
pub mod sample;
pub mod settings;
pub mod tank;
pub mod valve;

pub use error::PneumaticError;
pub use integrate::{advance, time_to_fill, time_to_vent, Advance, Until};
pub use line::{Flows, Line, LineState, Valves};
pub use regulator::Regulator;
pub use sample::{Sample, Sampler};
pub use settings::LineSettings;
pub use tank::TankProcess;
pub use valve::Valve;
