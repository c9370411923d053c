//! Progress for long commands: a bar on a terminal, a periodic line on
//! standard error otherwise (CI logs), so a 90-second verify is never silent.
//!
//! A [`Ticker`] polls a status function from its own thread until dropped.
//! Nothing is shown for runs shorter than [`QUIET_FOR`].

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use popup_verifier::progress::{Progress, ProgressSlot};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Status: the fraction done, if known, and a message.
pub type Status = Box<dyn Fn() -> Option<(Option<f64>, String)> + Send>;

/// Runs shorter than this show nothing.
pub const QUIET_FOR: Duration = Duration::from_secs(2);
/// Interval of the line printed when standard error is not a terminal.
pub const LINE_EVERY: Duration = Duration::from_secs(10);

/// Shows progress until dropped.
pub struct Ticker {
    stop: Arc<AtomicBool>,
    handle: Option<JoinHandle<()>>,
}

impl Ticker {
    /// Starts showing `status()` under the name `what` (e.g. "popup verify").
    pub fn start(what: &'static str, status: Status) -> Ticker {
        let stop = Arc::new(AtomicBool::new(false));
        let flag = stop.clone();
        let terminal = std::io::stderr().is_terminal();
        let handle = std::thread::Builder::new()
            .name("progress".into())
            .spawn(move || show(what, status, &flag, terminal))
            .ok();
        Ticker { stop, handle }
    }
}

impl Drop for Ticker {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

/// A command's current stage for its [`Ticker`]: a message and, while a
/// replay runs, that replay's progress.
#[derive(Clone, Default)]
pub struct Stage {
    inner: Arc<Mutex<(String, Option<Arc<Progress>>)>>,
}

impl Stage {
    /// A stage of unknown length (a spinner and the elapsed time).
    pub fn set(&self, message: impl Into<String>) {
        let mut g = self.inner.lock().unwrap_or_else(|e| e.into_inner());
        *g = (message.into(), None);
    }

    /// A replay: its runs report into the slot returned.
    pub fn replay(&self, message: impl Into<String>) -> ProgressSlot {
        let sink = Progress::new();
        let mut g = self.inner.lock().unwrap_or_else(|e| e.into_inner());
        *g = (message.into(), Some(sink.clone()));
        ProgressSlot {
            sink,
            label: "replay".into(),
        }
    }

    /// Shows the stage under `what` until the ticker is dropped.
    pub fn ticker(&self, what: &'static str) -> Ticker {
        let stage = self.clone();
        Ticker::start(
            what,
            Box::new(move || {
                let g = stage.inner.lock().unwrap_or_else(|e| e.into_inner());
                let fraction = g.1.as_ref().and_then(|p| p.fraction()).map(|f| f.0);
                Some((fraction, g.0.clone()))
            }),
        )
    }
}

/// One periodic line: "popup verify: 42 % (…), 30 s".
pub fn line(what: &str, fraction: Option<f64>, message: &str, elapsed: Duration) -> String {
    let done = fraction.map_or(String::new(), |f| {
        format!("{:.0} % ", 100.0 * f.clamp(0.0, 1.0))
    });
    format!(
        "{what}: {done}({message}), {:.0} s elapsed",
        elapsed.as_secs_f64()
    )
}

fn show(what: &'static str, status: Status, stop: &AtomicBool, terminal: bool) {
    let t0 = Instant::now();
    let tick = Duration::from_millis(100);
    let mut bar: Option<ProgressBar> = None;
    let mut last_line = t0;
    while !stop.load(Ordering::Relaxed) {
        std::thread::sleep(tick);
        let elapsed = t0.elapsed();
        if elapsed < QUIET_FOR {
            continue;
        }
        let Some((fraction, message)) = status() else {
            continue;
        };
        if terminal {
            let b = bar.get_or_insert_with(|| new_bar(what, fraction.is_some()));
            if let Some(f) = fraction {
                b.set_position((1000.0 * f.clamp(0.0, 1.0)) as u64);
            } else {
                b.tick();
            }
            b.set_message(message);
        } else if last_line.elapsed() >= LINE_EVERY || last_line == t0 {
            last_line = Instant::now();
            errln!("{}", line(what, fraction, &message, elapsed));
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
}

fn new_bar(what: &str, known: bool) -> ProgressBar {
    let b = if known {
        ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr())
    };
    let template = if known {
        format!("{what}: {{elapsed_precise}} [{{bar:40}}] {{percent}} % {{msg}}")
    } else {
        format!("{what}: {{elapsed_precise}} {{spinner}} {{msg}}")
    };
    if let Ok(style) = ProgressStyle::with_template(&template) {
        b.set_style(style.progress_chars("=> "));
    }
    b
}

/// A [`Stage`] as the library's observer: stages and replays drive the
/// ticker, warnings go to standard error as `warning: …`, notes as
/// `{indent}{note}`.
pub struct StageObserver {
    pub stage: Stage,
    pub indent: &'static str,
}

impl popup_api::Observer for StageObserver {
    fn stage(&self, message: &str) {
        self.stage.set(message);
    }

    fn replay(&self, message: &str) -> Option<ProgressSlot> {
        Some(self.stage.replay(message))
    }

    fn warn(&self, message: &str) {
        errln!("warning: {}", crate::fsutil::escaped(message));
    }

    fn note(&self, message: &str) {
        errln!("{}{}", self.indent, crate::fsutil::escaped(message));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_periodic_line_names_the_share_and_the_time() {
        let l = line(
            "popup verify",
            Some(0.4249),
            "2 replay(s)",
            Duration::from_secs(31),
        );
        assert_eq!(l, "popup verify: 42 % (2 replay(s)), 31 s elapsed");
        let l = line("popup plan", None, "RRT-Connect", Duration::from_secs(5));
        assert_eq!(l, "popup plan: (RRT-Connect), 5 s elapsed");
    }
}
