//! popup-verifier
