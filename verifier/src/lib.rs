//! popup-verifier: rapier flexible multibody replay with defects, monitors, reports.

pub mod flex;
