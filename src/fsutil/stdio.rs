//! Standard output and error that a closed pipe cannot crash.
//!
//! Rust ignores SIGPIPE, so a write to a closed pipe returns `BrokenPipe`,
//! and `print!` panics on it (exit 101, and the files the command had still
//! to write never appear). Everything popup prints goes through [`out`] and
//! [`err`] instead: a closed stream is remembered and further text to it is
//! dropped, while the command finishes its work and exits with its own code.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);
static STDERR_CLOSED: AtomicBool = AtomicBool::new(false);
static STDOUT_RESERVED: AtomicBool = AtomicBool::new(false);

/// Write `text` to standard output (to standard error once standard output
/// is [`reserve`]d for data); nothing if the reader has gone.
pub fn out(text: &str) {
    if STDOUT_RESERVED.load(Ordering::Relaxed) {
        return err(text);
    }
    write_to(&mut std::io::stdout().lock(), text, &STDOUT_CLOSED);
}

/// Keep standard output for the data of `-o -`: from now on the command's
/// messages ([`out`]) go to standard error.
pub fn reserve() {
    STDOUT_RESERVED.store(true, Ordering::Relaxed);
}

/// Write the data of `-o -` to standard output; a closed pipe ends it quietly.
pub fn data(bytes: &[u8]) -> std::io::Result<()> {
    let mut w = std::io::stdout().lock();
    match w.write_all(bytes).and_then(|_| w.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        r => r,
    }
}

/// Write `text` to standard error; nothing if the reader has gone.
pub fn err(text: &str) {
    write_to(&mut std::io::stderr().lock(), text, &STDERR_CLOSED);
}

fn write_to(w: &mut impl Write, text: &str, closed: &AtomicBool) {
    if closed.load(Ordering::Relaxed) {
        return;
    }
    if w.write_all(text.as_bytes())
        .and_then(|_| w.flush())
        .is_err()
    {
        // A closed pipe, a full disk behind a redirect: the stream is gone
        // for this run; what the command writes to files is unaffected.
        closed.store(true, Ordering::Relaxed);
    }
}

/// `print!` that ends quietly on a closed pipe.
macro_rules! out {
    ($($arg:tt)*) => { $crate::fsutil::stdio::out(&format!($($arg)*)) };
}

/// `println!` that ends quietly on a closed pipe.
macro_rules! outln {
    () => { $crate::fsutil::stdio::out("\n") };
    ($($arg:tt)*) => { $crate::fsutil::stdio::out(&format!("{}\n", format_args!($($arg)*))) };
}

/// `eprintln!` that ends quietly on a closed pipe.
macro_rules! errln {
    ($($arg:tt)*) => { $crate::fsutil::stdio::err(&format!("{}\n", format_args!($($arg)*))) };
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Closed;
    impl Write for Closed {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::ErrorKind::BrokenPipe.into())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn broken_pipe_is_remembered_not_a_panic() {
        let flag = AtomicBool::new(false);
        write_to(&mut Closed, "x", &flag);
        assert!(flag.load(Ordering::Relaxed));
        let mut v: Vec<u8> = Vec::new();
        write_to(&mut v, "y", &flag);
        assert!(v.is_empty(), "a closed stream stays closed");
        let open = AtomicBool::new(false);
        write_to(&mut v, "z", &open);
        assert_eq!(v, b"z");
    }
}
