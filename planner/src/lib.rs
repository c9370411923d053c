//! popup-planner

pub mod path;
pub mod robot;
