//! `popup sidecar init ROBOT.urdf`: a commented sidecar beside a URDF.

use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand};
use popup_model::robot::{load_robot, read_urdf, sidecar_template};
use std::path::PathBuf;
use std::process::ExitCode;

use crate::fsutil::write_atomic;

#[derive(Debug, Args)]
pub struct SidecarArgs {
    #[command(subcommand)]
    pub command: SidecarCommand,
}

#[derive(Debug, Subcommand)]
pub enum SidecarCommand {
    /// Write `<stem>.toml` beside ROBOT.urdf: its joints with the URDF
    /// efforts, the keys a URDF cannot give commented (urdf/SIDECAR.md).
    Init {
        /// The URDF.
        urdf: PathBuf,
        /// Write here instead of beside the URDF (`-` for standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Replace an existing file.
        #[arg(long)]
        force: bool,
    },
}

pub fn run(args: &SidecarArgs) -> Result<ExitCode> {
    let SidecarCommand::Init {
        urdf,
        output,
        force,
    } = &args.command;
    let robot = read_urdf(urdf)?;
    let name = urdf.file_name().map_or_else(
        || urdf.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let text = sidecar_template(&robot, &name);
    let out = output
        .clone()
        .unwrap_or_else(|| urdf.with_extension("toml"));
    if out.as_os_str() == "-" {
        out!("{text}");
        return Ok(ExitCode::SUCCESS);
    }
    if out.exists() && !force {
        bail!(
            "{}: exists; expected a new file (--force replaces it)",
            out.display()
        );
    }
    write_atomic(&out, text.as_bytes())?;
    // What was written loads with the URDF (when it sits beside it).
    if out == urdf.with_extension("toml") {
        load_robot(urdf).with_context(|| format!("{}: the template", out.display()))?;
    }
    errln!("popup sidecar: wrote {}", out.display());
    Ok(ExitCode::SUCCESS)
}
