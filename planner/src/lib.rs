//! popup-planner

pub mod path;
