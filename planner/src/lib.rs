//! popup-planner

pub mod collision;
