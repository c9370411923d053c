//! popup-planner

pub mod collision;
pub mod rrt;
