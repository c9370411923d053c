//! popup-model
