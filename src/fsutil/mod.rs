//! What popup writes, and how, so that output cannot hurt.
//!
//! | concept | file |
//! |---|---|
//! | one file, atomically, to a path of any kind (`-` is stdout) | [`atomic`] |
//! | a command's folder of outputs, committed as a whole | [`output_set`] |
//! | leftovers of killed runs (`.NAME.tmp-PID`), cleaned | [`stale`] |
//! | printing that ends quietly on a closed pipe | [`stdio`] |
//! | control characters of the input escaped in messages | [`escape`] |

pub mod atomic;
pub mod escape;
pub mod output_set;
pub mod stale;
#[macro_use]
pub mod stdio;

pub use atomic::{write_atomic, write_output};
pub use escape::escaped;
pub use output_set::OutputSet;
