//! `popup`: plan and verify motions of robot arms with inflatable links.
//!
//! Exit codes: 0 success (or PASS), 1 a verification FAIL, 2 bad input or an error.

#[macro_use]
mod fsutil;
mod cli;
mod plot;
mod progress;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    // Freed memory stays in the process for the next problem (a time
    // scaling's stages are ~3 MB; fresh pages cost as much as building them).
    popup_model::allocator::retain_freed_memory();
    // The main thread is one of rayon's threads (worker 0, beside
    // RAYON_NUM_THREADS − 1 spawned, all cores by default): a parallel
    // section it starts runs on it at once and ends without waking it, the
    // other workers joining as they wake (the space arm's time scaling: 90th
    // percentile of 400 runs 2.3 -> 1.6-1.8 ms). Fails only if a pool exists.
    let _ = rayon::ThreadPoolBuilder::new()
        .use_current_thread()
        .build_global();
    let args = match cli::Cli::try_parse() {
        Ok(a) => a,
        Err(e) if !e.use_stderr() => {
            // --help, --version: the text as clap writes it, exit 0.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) if e.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            // `popup` alone: the help, as a start; exit 2 (nothing was run).
            let _ = e.print();
            return ExitCode::from(2);
        }
        Err(e) => {
            errln!("popup: {}", usage_line(&e.render().to_string()));
            return ExitCode::from(2);
        }
    };
    match cli::run(args) {
        Ok(code) => code,
        Err(err) => {
            errln!("popup: error: {}", one_line(&err));
            ExitCode::from(2)
        }
    }
}

/// clap's multi-line usage error on one line: the error, its tip and the
/// usage, e.g. `error: unexpected argument '--x' found (tip: ...; usage: popup
/// plan [OPTIONS] <SCENE>; more with --help)`.
fn usage_line(text: &str) -> String {
    let mut error = Vec::new();
    let mut rest = Vec::new();
    let mut in_error = true;
    for line in text.lines().map(str::trim) {
        if line.is_empty() {
            in_error = false;
            continue;
        }
        if line.starts_with("For more information") {
            continue;
        }
        if in_error {
            error.push(line.to_string());
        } else if let Some(u) = line.strip_prefix("Usage:") {
            rest.push(format!("usage:{u}"));
        } else {
            rest.push(line.to_string());
        }
    }
    rest.push("more with --help".into());
    fsutil::escaped(&format!("{} ({})", error.join(" "), rest.join("; ")))
}

/// The chain of causes on one line, outermost first; a cause whose text the
/// message before it already contains (errors that print their source) is
/// skipped. Line breaks become spaces, other control characters (echoed from
/// file names, keys or joint names of the input) are escaped.
fn one_line(err: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in err.chain() {
        let text = cause.to_string();
        if line.contains(&text) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(&text);
    }
    fsutil::escaped(&line.replace('\n', " "))
}
