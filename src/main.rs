//! `popup`: plan and verify motions of robot arms with inflatable links.
//!
//! Exit codes: 0 success (or PASS), 1 a verification FAIL, 2 bad input or an error.

mod cli;
mod flex_check;
mod fsutil;
mod plot;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(code) => code,
        Err(err) => {
            eprintln!("popup: error: {}", one_line(&err));
            ExitCode::from(2)
        }
    }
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
