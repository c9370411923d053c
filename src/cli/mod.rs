//! The `popup` command line: one file per subcommand.
//!
//! | subcommand | file |
//! |---|---|
//! | `popup size` | [`size`] — inflatable-link design helpers |
//! | `popup verify` | [`verify`] — replay plans in the flexible model with defects |

use anyhow::Result;
use clap::{Parser, Subcommand};
use std::process::ExitCode;

pub mod robot_tube;
pub mod size;
pub mod verify;

/// Plan and verify motions of robot arms with inflatable links.
#[derive(Debug, Parser)]
#[command(name = "popup", version, about, long_about = None, allow_negative_numbers = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Wrinkling/collapse moments, allowed loads, stiffness, frequency and gas budget of a tube.
    Size(size::SizeArgs),
    /// Replay plans in the flexible rapier model (defects, monitors, report).
    Verify(verify::VerifyArgs),
}

/// Run a parsed command line; the exit code on success, an error otherwise (exit 2).
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Size(args) => size::run(&args),
        Command::Verify(args) => verify::run(&args),
    }
}
