//! The `popup` command line: one file per subcommand.
//!
//! | subcommand | file |
//! |---|---|
//! | `popup plan` | [`plan`] — plan a scene: trajectory, plan.json, CSV, plots |
//! | `popup size` | [`size`] — inflatable-link design helpers |

use anyhow::Result;
use clap::{Parser, Subcommand};
use std::process::ExitCode;

pub mod plan;
pub mod robot_tube;
pub mod size;

/// Plan and verify motions of robot arms with inflatable links.
#[derive(Debug, Parser)]
#[command(name = "popup", version, about, long_about = None, allow_negative_numbers = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

// Parsed once per run: the size difference between the variants does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Plan a scene: collision-free, time-optimal trajectory under the wrinkling limits.
    Plan(plan::PlanArgs),
    /// Wrinkling/collapse moments, allowed loads, stiffness, frequency and gas budget of a tube.
    Size(size::SizeArgs),
}

/// Run a parsed command line; the exit code on success, an error otherwise (exit 2).
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Plan(args) => plan::run(&args),
        Command::Size(args) => size::run(&args),
    }
}
