//! The upload gate of `popup export`: a plan is exported only when a PASS
//! report of exactly its bytes exists for the nominal run and for every
//! defect set its scene requires (`[verification] required_defects`).
//!
//! Reports are found beside the plan (`verify/report.json` and
//! `verify/*/report.json`, where `popup verify` writes them) or named with
//! `--report`. A report matches a requirement when its `plan_file_sha256` is
//! the plan file's SHA-256 and its defects are the set's (the same values,
//! wherever the files were given from); it satisfies it when its verdict is
//! pass and it was not forced over changed inputs.

use anyhow::{Context, Result};
use popup_model::planfile::hash::sha256_hex;
use popup_model::planfile::PlanFile;
use popup_model::scene::Scene;
use popup_verifier::defects::Defects;
use popup_verifier::report::Report;
use std::path::{Path, PathBuf};

/// A requirement met: the set and the report that passed it.
#[derive(Debug, Clone, PartialEq)]
pub struct Accepted {
    /// "nominal", or the defect set's name (file stems joined by `+`).
    pub set: String,
    pub report: PathBuf,
    /// SHA-256 of the report file.
    pub sha256: String,
}

/// What the gate found.
#[derive(Debug, Clone, PartialEq)]
pub struct GateResult {
    /// SHA-256 of the plan file.
    pub plan_sha256: String,
    /// Where the requirements come from (the scene file), if not only nominal.
    pub required_by: Option<PathBuf>,
    pub accepted: Vec<Accepted>,
    /// One line per requirement not met: the set, what was found, what to run.
    pub missing: Vec<String>,
}

impl GateResult {
    pub fn passed(&self) -> bool {
        self.missing.is_empty()
    }
}

/// A required verification: its name, its defect files, their combined values.
struct Requirement {
    name: String,
    files: Vec<PathBuf>,
    defects: Defects,
}

/// The defect values without the file names they came from.
fn values(d: &Defects) -> serde_json::Value {
    let mut d = d.clone();
    d.sources.clear();
    serde_json::to_value(d).unwrap_or(serde_json::Value::Null)
}

/// The nominal run, then the scene's required defect sets.
fn requirements(plan_path: &Path, plan: &PlanFile) -> Result<(Vec<Requirement>, Option<PathBuf>)> {
    let mut req = vec![Requirement {
        name: "nominal".into(),
        files: Vec::new(),
        defects: Defects::default(),
    }];
    let Some(h) = &plan.inputs.scene else {
        return Ok((req, None));
    };
    let scene_path = PlanFile::resolve(plan_path, h);
    // Named in messages and commands: the shortest true path.
    let scene_path = std::fs::canonicalize(&scene_path).unwrap_or(scene_path);
    let scene = Scene::load(&scene_path).with_context(|| {
        format!(
            "{}: the scene of {} (its [verification] says which defect sets must pass)",
            scene_path.display(),
            plan_path.display()
        )
    })?;
    let sets = scene.verification.sets(scene.base_dir());
    if sets.is_empty() {
        return Ok((req, None));
    }
    for files in sets {
        let defects = Defects::load(&files).with_context(|| {
            format!("{}: [verification] required_defects", scene_path.display())
        })?;
        let name = popup_verifier::defects::set_name(&files);
        req.push(Requirement {
            name,
            files,
            defects,
        });
    }
    Ok((req, Some(scene_path)))
}

/// The reports beside the plan: `verify/report.json`, `verify/*/report.json`.
fn discovered(plan_path: &Path) -> Vec<PathBuf> {
    let dir = plan_path.parent().unwrap_or(Path::new(".")).join("verify");
    let mut out = Vec::new();
    if dir.join("report.json").is_file() {
        out.push(dir.join("report.json"));
    }
    if let Ok(entries) = std::fs::read_dir(&dir) {
        let mut subs: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path().join("report.json")))
            .filter(|p| p.is_file())
            .collect();
        subs.sort();
        out.extend(subs);
    }
    out
}

/// A report file read: its path, its SHA-256 and its contents.
struct Candidate {
    path: PathBuf,
    sha256: String,
    report: Report,
}

/// The largest report the gate reads.
const MAX_REPORT_BYTES: u64 = 64 << 20;

fn read_report(path: &Path) -> Result<Candidate> {
    let len = std::fs::metadata(path)
        .with_context(|| format!("--report {}: cannot read", path.display()))?
        .len();
    if len > MAX_REPORT_BYTES {
        anyhow::bail!(
            "--report {}: {len} bytes, expected a report.json of popup verify (at most {MAX_REPORT_BYTES} bytes)",
            path.display()
        );
    }
    let bytes =
        std::fs::read(path).with_context(|| format!("--report {}: cannot read", path.display()))?;
    let report: Report = serde_json::from_slice(&bytes).with_context(|| {
        format!(
            "--report {}: not a report.json of popup verify",
            path.display()
        )
    })?;
    Ok(Candidate {
        path: path.to_path_buf(),
        sha256: sha256_hex(&bytes),
        report,
    })
}

/// Checks `plan` (read from `plan_path`) against the reports `given`, or
/// those beside it when none are given. Unreadable reports named with
/// `--report` are errors; discovered ones that do not parse are skipped.
pub fn check(plan_path: &Path, plan: &PlanFile, given: &[PathBuf]) -> Result<GateResult> {
    let plan_sha256 = sha256_hex(
        &std::fs::read(plan_path)
            .with_context(|| format!("cannot read {}", plan_path.display()))?,
    );
    let (reqs, required_by) = requirements(plan_path, plan)?;
    let candidates: Vec<Candidate> = if given.is_empty() {
        discovered(plan_path)
            .iter()
            .filter_map(|p| read_report(p).ok())
            .collect()
    } else {
        given
            .iter()
            .map(|p| read_report(p))
            .collect::<Result<_>>()?
    };
    let mut accepted = Vec::new();
    let mut missing = Vec::new();
    let plan_arg = plan_path.display().to_string();
    for r in &reqs {
        let want = values(&r.defects);
        let same_set: Vec<&Candidate> = candidates
            .iter()
            .filter(|c| values(&c.report.defects) == want)
            .collect();
        let of_plan: Vec<&&Candidate> = same_set
            .iter()
            .filter(|c| c.report.plan_file_sha256.as_deref() == Some(plan_sha256.as_str()))
            .collect();
        if let Some(c) = of_plan
            .iter()
            .find(|c| c.report.passed() && !c.report.forced)
        {
            accepted.push(Accepted {
                set: r.name.clone(),
                report: c.path.clone(),
                sha256: c.sha256.clone(),
            });
            continue;
        }
        let run = if r.files.is_empty() {
            format!("popup verify {plan_arg}")
        } else {
            let files: Vec<String> = r.files.iter().map(|f| f.display().to_string()).collect();
            format!("popup verify {plan_arg} --defects {}", files.join("+"))
        };
        let found = if let Some(c) = of_plan.first() {
            if c.report.forced {
                format!(
                    "{} was forced over changed inputs ({})",
                    c.path.display(),
                    c.report.changed_inputs.join(", ")
                )
            } else {
                format!(
                    "{} says FAIL ({} violation episode(s))",
                    c.path.display(),
                    c.report.violations.len()
                )
            }
        } else if let Some(c) = same_set.first() {
            match &c.report.plan_file_sha256 {
                Some(h) => format!(
                    "{} verified other plan bytes (sha256 {}…, this plan {}…): the plan changed since",
                    c.path.display(),
                    &h[..h.len().min(12)],
                    &plan_sha256[..12]
                ),
                None => format!(
                    "{} records no plan hash (written by an older popup verify)",
                    c.path.display()
                ),
            }
        } else {
            "no report of this set".to_string()
        };
        missing.push(format!("{}: {found}; run `{run}`", r.name));
    }
    Ok(GateResult {
        plan_sha256,
        required_by,
        accepted,
        missing,
    })
}
