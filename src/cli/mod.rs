//! The `popup` command line: one file per subcommand.
//!
//! | subcommand | file |
//! |---|---|
//! | `popup plan` | [`plan`] — plan a scene: trajectory, plan.json, CSV, plots |
//! | `popup size` | [`size`] — inflatable-link design helpers |
//! | `popup retime` | [`retime`] — time-optimal scaling of a joint path |
//! | `popup export` | [`export`] — the joint trajectory the prototype uploads |
//! | `popup bench` | [`bench`] — timing figures on this machine |
//! | `popup verify` | [`verify`] — replay plans in the flexible model with defects |
//! | `popup campaign` | [`campaign`] — Monte-Carlo defect campaigns, shards, merge, JUnit |
//! | `popup robust` | [`robust`] — a plan robust to the defects: plan–campaign rounds to a target pass rate |
//! | `popup tradeoff` | [`tradeoff`] — pressure against duration, moment ratios and gas |
//! | `popup view` | [`view`] — a self-contained 3-D replay of a plan and its verify runs (HTML) |
//!
//! Beside them: [`bench_verify`] (`popup bench --verify`),
//! [`bench_toppra`] (`popup bench --toppra`),
//! [`cpu_steal`] (the host's CPU steal during a measurement).

use anyhow::Result;
use clap::{Parser, Subcommand};
use std::process::ExitCode;

pub mod bench;
pub mod bench_campaign;
pub mod bench_toppra;
pub mod bench_verify;
pub mod campaign;
pub mod cpu_steal;
pub mod estimate;
pub mod export;
pub mod export_format;
pub mod export_gate;
pub mod export_mcap;
pub mod plan;
pub mod plan_plots;
pub mod retime;
pub mod robust;
pub mod sidecar;
pub mod size;
pub mod tradeoff;
pub mod verify;
pub mod view;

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
    /// A robot's sidecar: `popup sidecar init ROBOT.urdf` writes a commented template.
    Sidecar(sidecar::SidecarArgs),
    /// Time-optimal scaling of a joint path (CSV waypoints) under joint, torque and wrinkling limits.
    Retime(retime::RetimeArgs),
    /// The joint trajectory for upload (verified plans only): CSV, JSON, ROS 2 YAML or MCAP.
    Export(export::ExportArgs),
    /// External load, deflected EE and wrinkling alarm from a log of motor positions and torques.
    Estimate(estimate::EstimateArgs),
    /// Timing figures of time scaling, planning and verification (run with --release).
    Bench(bench::BenchArgs),
    /// Replay plans in the flexible rapier model (defects, monitors, report).
    Verify(verify::VerifyArgs),
    /// Monte-Carlo campaign: plan once, verify N defect samples in parallel (or `merge` shards).
    Campaign(campaign::CampaignArgs),
    /// A plan robust to a campaign's defects: plan-campaign rounds until the pass rate reaches a target.
    Robust(robust::RobustArgs),
    /// Trade study: for each pressure the plan's duration, moment ratios and gas; the lowest feasible pressure.
    Tradeoff(tradeoff::TradeoffArgs),
    /// A 3-D replay of a plan (and its verify runs) in one self-contained HTML file.
    View(view::ViewArgs),
}

/// Run a parsed command line; the exit code on success, an error otherwise (exit 2).
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Plan(args) => plan::run(&args),
        Command::Size(args) => size::run(&args),
        Command::Sidecar(args) => sidecar::run(&args),
        Command::Retime(args) => retime::run(&args),
        Command::Export(args) => export::run(&args),
        Command::Estimate(args) => estimate::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Verify(args) => verify::run(&args),
        Command::Campaign(args) => campaign::run(&args),
        Command::Robust(args) => robust::run(&args),
        Command::Tradeoff(args) => tradeoff::run(&args),
        Command::View(args) => view::run(&args),
    }
}
