//! popup-model

pub mod beam;
