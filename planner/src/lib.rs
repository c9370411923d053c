//! popup-planner
