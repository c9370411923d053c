//! popup-model

pub mod scene;
