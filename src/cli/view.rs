//! `popup view PLAN [--report DIR]... [-o FILE.html]`: a self-contained 3-D
//! replay of a plan (and of its `popup verify` runs) in one HTML file that
//! opens offline in a browser.
//!
//! - [`geometry`] — what is drawn: links from the URDF, bodies from the scene.
//! - [`report`] — a verify folder read: report.json and timeseries.csv.
//! - [`data`] — the page's data (poses per frame), built without I/O.
//! - [`html`] — the page: template, vendored three.js and the data.
//! - [`num`] — rounding for small, stable output.

pub mod data;
pub mod geometry;
pub mod html;
pub mod num;
pub mod report;

use anyhow::{bail, Context, Result};
use clap::Args;
use popup_model::planfile::hash::check_inputs;
use popup_model::planfile::{Integrity, PlanFile};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::fsutil::write_output;

/// Write a 3-D replay of a plan (and its verify runs) as one offline HTML page.
#[derive(Debug, Args)]
pub struct ViewArgs {
    /// The plan file (`plan.json` of `popup plan` or `popup retime -o`).
    pub plan: PathBuf,
    /// A folder `popup verify` wrote for this plan (report.json, timeseries.csv):
    /// the simulated arm beside the planned one; repeat for several runs.
    #[arg(long = "report", value_name = "DIR")]
    pub reports: Vec<PathBuf>,
    /// Output file [default: `view.html` beside the plan]; `-` writes to
    /// standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// The output file: `-o`, else `view.html` beside the plan; checked before any work.
fn output_path(args: &ViewArgs) -> Result<PathBuf> {
    let Some(out) = &args.output else {
        return Ok(args.plan.with_file_name("view.html"));
    };
    if out == Path::new("-") {
        crate::fsutil::stdio::reserve();
    }
    crate::fsutil::atomic::check_writable(out)?;
    if let (Ok(a), Ok(b)) = (out.canonicalize(), args.plan.canonicalize()) {
        if a == b {
            bail!(
                "-o {}: that is the plan being viewed; choose another output file",
                out.display()
            );
        }
    }
    Ok(out.clone())
}

pub fn run(args: &ViewArgs) -> Result<ExitCode> {
    let out = output_path(args)?;
    let (plan, integrity) = PlanFile::load_checked(&args.plan)?;
    if integrity == Integrity::Unstamped {
        errln!("{}", super::verify::unstamped_warning("view", &args.plan));
    }
    if plan.samples.is_empty() {
        bail!("{}: the plan has no samples", args.plan.display());
    }
    let mut changed = Vec::new();
    for m in check_inputs(&args.plan, &plan) {
        let line = format!(
            "{}: changed since the plan was made (SHA-256 differs from the plan's record): the drawing may not be the planned robot or scene",
            m.path.display()
        );
        errln!("popup view: warning: {line}");
        changed.push(line);
    }
    let (model, urdf, scene) = popup_verifier::replay::load_inputs(&args.plan, &plan)?;
    if plan.joint_names.len() != model.nq() {
        bail!(
            "{}: {} joints ({}), the robot {} has {} ({})",
            args.plan.display(),
            plan.joint_names.len(),
            plan.joint_names.join(", "),
            model.name(),
            model.nq(),
            model.joint_names().join(", ")
        );
    }
    for (j, name) in plan.joint_names.iter().enumerate() {
        if model.joints().get(j).map(|x| &x.name) != Some(name) {
            bail!(
                "{}: joint {j} is `{name}`, the robot {} has {}",
                args.plan.display(),
                model.name(),
                model.joint_names().join(", ")
            );
        }
    }
    let tube_links: Vec<String> = model
        .inflatables()
        .iter()
        .map(|f| model.bodies()[f.body].name.clone())
        .collect();
    let runs = args
        .reports
        .iter()
        .map(|dir| report::read_run(dir, &plan.name, &plan.joint_names, &tube_links))
        .collect::<Result<Vec<_>>>()?;
    for note in runs.iter().flat_map(|r| &r.notes) {
        errln!("popup view: warning: {note}");
    }
    let urdf_path = PlanFile::resolve(&args.plan, &plan.inputs.urdf);
    let urdf_dir = urdf_path.parent().unwrap_or(Path::new("."));
    let mut view = data::build(&data::Inputs {
        plan: &plan,
        model: &model,
        urdf: &urdf,
        urdf_dir,
        scene: scene.as_ref(),
        runs: &runs,
    })
    .with_context(|| format!("{}: the replay's data", args.plan.display()))?;
    view.notes.extend(changed);
    let page = html::render(&view)?;
    write_output(&out, page.as_bytes())?;
    let line = format!(
        "wrote {} ({} planned frames, {} simulated run(s), {:.1} s, {} kB)",
        out.display(),
        view.planned.t.len(),
        view.runs.len(),
        view.t_end,
        page.len().div_ceil(1000)
    );
    if crate::fsutil::atomic::is_stream(&out) {
        errln!("{line}");
    } else {
        outln!("{line}");
    }
    Ok(ExitCode::SUCCESS)
}
