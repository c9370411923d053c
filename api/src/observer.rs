//! What a long call tells its caller while it runs: the stage it is in, a
//! replay's progress, warnings and notes. The CLI draws a progress line and
//! prints to standard error; the Python package forwards warnings to
//! `warnings.warn`; [`Silent`] says nothing.

use popup_verifier::progress::ProgressSlot;

/// Receives a call's progress. Every method has a silent default.
pub trait Observer: Sync {
    /// A new stage of unknown length, e.g. "time scaling, round 2".
    fn stage(&self, _message: &str) {}
    /// A flexible-model replay starts: where it reports its simulated time, if wanted.
    fn replay(&self, _message: &str) -> Option<ProgressSlot> {
        None
    }
    /// Something the user should know that does not stop the call.
    fn warn(&self, _message: &str) {}
    /// A line of what was done (a flexible-check round, a shaper, a note on the input).
    fn note(&self, _message: &str) {}
}

/// An observer that discards everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Observer for Silent {}
