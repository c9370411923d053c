//! `popup-mutate`: the CLI-level mutation campaign of issue 13.
//!
//! For each case it mutates a seed input (scene, URDF, sidecar, plan, path
//! CSV, defect file, campaign spec, verifier settings or campaign shard), runs
//! the release `popup` binary on it as a child process with a wall-clock
//! timeout and an address-space limit, and classifies the result:
//!
//! - `ok`: exit 0, 1 or 2 (success, verification FAIL, clean error),
//! - `panic`: exit 101 or `panicked at` on stderr,
//! - `abort`: ended by a signal (6 = allocation failure, 9 = out of memory),
//! - `hang`: still running at the timeout (killed),
//! - `other`: any other exit code.
//!
//! Seeded and deterministic: case `i` depends only on the seed and `i`
//! (`--only i` replays it). Writes `summary.txt`, `summary.json` and
//! `cases.tsv` to the output folder, and each non-ok case's input, command and
//! stderr under `findings/<class>/`.
//!
//! ```text
//! popup-mutate [--popup BIN] [--cases N] [--seed S] [--kinds k1,k2,..]
//!              [--timeout SECS] [--mem-gib G] [--out DIR] [--start I] [--only I]
//! ```

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs;
use std::io::Write as _;
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::time::{Duration, Instant};

use popup_fuzz::{mutate, Rng};

/// The CLI-level kinds (the in-process `shard_arg` is covered by `shard`'s
/// merge and the campaign's own parsing).
const KINDS: &[&str] = &[
    "scene",
    "urdf",
    "sidecar",
    "plan",
    "path_csv",
    "defects",
    "campaign_spec",
    "settings",
    "shard",
];

const CLASSES: &[&str] = &["ok", "panic", "abort", "hang", "other"];

struct Args {
    popup: PathBuf,
    cases: u64,
    seed: u64,
    kinds: Vec<String>,
    timeout: f64,
    mem_gib: f64,
    out: PathBuf,
    start: u64,
    only: Option<u64>,
}

fn usage() -> &'static str {
    "usage: popup-mutate [--popup BIN] [--cases N] [--seed S] [--kinds k1,k2,..] [--timeout SECS] [--mem-gib G] [--out DIR] [--start I] [--only I]"
}

fn parse_args() -> Result<Args, String> {
    let repo = popup_fuzz::targets::repo_dir();
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo.join("target"));
    let mut a = Args {
        popup: target.join("release/popup"),
        cases: 1000,
        seed: 13,
        kinds: KINDS.iter().map(|s| s.to_string()).collect(),
        timeout: 20.0,
        mem_gib: 3.0,
        out: PathBuf::new(),
        start: 0,
        only: None,
    };
    let mut out = None;
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut val = || {
            it.next()
                .ok_or(format!("{flag}: missing value; {}", usage()))
        };
        let num = |v: String| -> Result<f64, String> {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x >= 0.0)
                .ok_or(format!("{flag} {v}: expected a number >= 0"))
        };
        match flag.as_str() {
            "--popup" => a.popup = PathBuf::from(val()?),
            "--cases" => a.cases = num(val()?)? as u64,
            "--seed" => a.seed = num(val()?)? as u64,
            "--timeout" => a.timeout = num(val()?)?,
            "--mem-gib" => a.mem_gib = num(val()?)?,
            "--start" => a.start = num(val()?)? as u64,
            "--only" => a.only = Some(num(val()?)? as u64),
            "--out" => out = Some(PathBuf::from(val()?)),
            "--kinds" => {
                a.kinds = val()?.split(',').map(|s| s.trim().to_string()).collect();
                if let Some(k) = a.kinds.iter().find(|k| !KINDS.contains(&k.as_str())) {
                    return Err(format!("--kinds: unknown kind `{k}`; expected {KINDS:?}"));
                }
            }
            "-h" | "--help" => return Err(usage().into()),
            _ => return Err(format!("unknown argument `{flag}`; {}", usage())),
        }
    }
    a.out = out.unwrap_or_else(|| repo.join(format!("outputs/mutate_seed{}", a.seed)));
    if !a.popup.is_file() {
        return Err(format!(
            "{}: no popup binary; build it (cargo build --release) or pass --popup",
            a.popup.display()
        ));
    }
    Ok(a)
}

/// The fixed inputs the mutated ones sit beside (under `OUT/work/`).
struct Work {
    dir: PathBuf,
    repo: PathBuf,
}

impl Work {
    fn p(&self, rel: &str) -> PathBuf {
        self.dir.join(rel)
    }
}

fn run_quiet(popup: &Path, args: &[&str]) -> Result<(), String> {
    let o = Command::new(popup)
        .args(args)
        .output()
        .map_err(|e| format!("{}: {e}", popup.display()))?;
    if o.status.success() {
        Ok(())
    } else {
        Err(format!(
            "setup `popup {}` failed: {}",
            args.join(" "),
            String::from_utf8_lossy(&o.stderr)
        ))
    }
}

fn setup(a: &Args) -> Result<Work, String> {
    let repo = popup_fuzz::targets::repo_dir();
    let dir = a.out.join("work");
    let _ = fs::remove_dir_all(&dir);
    let w = Work { dir, repo };
    let io = |e: std::io::Error| e.to_string();
    for d in [
        "urdf",
        "urdf_m",
        "scenes/campaigns",
        "scenes/defects",
        "out",
    ] {
        fs::create_dir_all(w.p(d)).map_err(io)?;
    }
    for f in [
        "urdf/popup_prototype.urdf",
        "urdf/popup_prototype.toml",
        "scenes/lab_target_a.toml",
        "scenes/lab_target_b.toml",
        "scenes/campaigns/lab_target_a.toml",
        "scenes/campaigns/verify_fast.toml",
        // Named by lab A's `[verification] required_defects`.
        "scenes/defects/misalign_j3_4deg.toml",
        "scenes/defects/underpressure_third.toml",
    ] {
        fs::copy(w.repo.join(f), w.p(f)).map_err(|e| format!("{f}: {e}"))?;
    }
    // A 4 Hz copy of scene A: small plan files (verification interpolates).
    let a_text = fs::read_to_string(w.p("scenes/lab_target_a.toml")).map_err(io)?;
    fs::write(
        w.p("scenes/lab_a_4hz.toml"),
        a_text.replace("rate = 100.0", "rate = 4.0"),
    )
    .map_err(io)?;
    // The robot files beside which a mutated URDF or sidecar is written.
    fs::copy(
        w.p("urdf/popup_prototype.urdf"),
        w.p("urdf_m/popup_prototype.urdf"),
    )
    .map_err(io)?;
    fs::copy(
        w.p("urdf/popup_prototype.toml"),
        w.p("urdf_m/popup_prototype.toml"),
    )
    .map_err(io)?;
    fs::write(
        w.p("scenes/robot_case.toml"),
        a_text.replace(
            "../urdf/popup_prototype.urdf",
            "../urdf_m/popup_prototype.urdf",
        ),
    )
    .map_err(io)?;
    let s = |p: PathBuf| p.to_string_lossy().to_string();
    eprintln!(
        "popup-mutate: setup: base plan and shards in {}",
        w.dir.display()
    );
    run_quiet(
        &a.popup,
        &[
            "plan",
            &s(w.p("scenes/lab_a_4hz.toml")),
            "-o",
            &s(w.p("base_a")),
        ],
    )?;
    for i in 1..=2 {
        run_quiet(
            &a.popup,
            &[
                "campaign",
                &s(w.p("scenes/lab_a_4hz.toml")),
                "--samples",
                "2",
                "--seed",
                "1",
                "--defects-spec",
                &s(w.p("scenes/campaigns/lab_target_a.toml")),
                "--settings",
                &s(w.p("scenes/campaigns/verify_fast.toml")),
                "--shard",
                &format!("{i}/2"),
                "-o",
                &s(w.p(&format!("shard{i}"))),
            ],
        )?;
    }
    fs::create_dir_all(w.p("shard_m")).map_err(io)?;
    Ok(w)
}

/// Drop a JSON file's `content_sha256` line (a mutated file would only be
/// refused as edited; without the key it is checked like an older file).
fn strip_hash(text: &str) -> String {
    text.lines()
        .filter(|l| !l.trim_start().starts_with("\"content_sha256\""))
        .map(|l| format!("{l}\n"))
        .collect::<String>()
        .replace("],\n}", "]\n}")
        .replace("},\n}", "}\n}")
}

/// One case: the seed file, the mutated input's path and the command.
struct Case {
    seed_file: String,
    input_path: PathBuf,
    input: Vec<u8>,
    args: Vec<String>,
}

fn read(p: &Path) -> Vec<u8> {
    fs::read(p).unwrap_or_default()
}

fn build_case(kind: &str, w: &Work, rng: &mut Rng) -> Case {
    let s = |p: PathBuf| p.to_string_lossy().to_string();
    let out = w.p("out");
    let repo = |f: &str| w.repo.join(f);
    let fast = s(w.p("scenes/campaigns/verify_fast.toml"));
    let base_plan = s(w.p("base_a/plan.json"));
    let (seed_file, base, input_path, args): (String, Vec<u8>, PathBuf, Vec<String>) = match kind {
        "scene" => {
            let f = *rng.pick(&["scenes/lab_target_a.toml", "scenes/lab_target_b.toml"]);
            let p = w.p("scenes/case.toml");
            let mut args = vec![
                "plan".into(),
                s(p.clone()),
                "-o".into(),
                s(out.join("plan")),
            ];
            if rng.chance(0.5) {
                args.push("--no-flex-check".into());
            }
            (f.into(), read(&w.p(f)), p, args)
        }
        "urdf" | "sidecar" => {
            let ext = if kind == "urdf" { "urdf" } else { "toml" };
            let f = format!("urdf/popup_prototype.{ext}");
            let p = w.p(&format!("urdf_m/popup_prototype.{ext}"));
            let args = if rng.chance(0.5) {
                vec![
                    "plan".into(),
                    s(w.p("scenes/robot_case.toml")),
                    "-o".into(),
                    s(out.join("plan")),
                ]
            } else {
                vec![
                    "retime".into(),
                    s(repo("scenes/paths/prototype_q0_to_a.csv")),
                    "--robot".into(),
                    s(w.p("urdf_m/popup_prototype.urdf")),
                    "--grid".into(),
                    "200".into(),
                    "-o".into(),
                    s(out.join("retimed.json")),
                ]
            };
            let base = read(&w.p(&f));
            (f, base, p, args)
        }
        "plan" => {
            let p = w.p("base_a/case_plan.json");
            let args: Vec<String> = match rng.below(3) {
                0 => vec![
                    "verify".into(),
                    s(p.clone()),
                    "--settings".into(),
                    fast.clone(),
                    "--force".into(),
                    "-o".into(),
                    s(out.join("verify")),
                ],
                // --unverified: the mutated plan is the input under test, not the gate.
                1 => vec![
                    "export".into(),
                    "--unverified".into(),
                    s(p.clone()),
                    "-o".into(),
                    s(out.join("e.csv")),
                ],
                _ => vec![
                    "export".into(),
                    "--unverified".into(),
                    s(p.clone()),
                    "--motor".into(),
                    "--rate".into(),
                    "50".into(),
                    "-o".into(),
                    s(out.join("e.json")),
                ],
            };
            let text = String::from_utf8_lossy(&read(&w.p("base_a/plan.json"))).to_string();
            (
                "base_a/plan.json".into(),
                strip_hash(&text).into_bytes(),
                p,
                args,
            )
        }
        "path_csv" => {
            let p = w.p("out_case.csv");
            if rng.chance(0.6) {
                let mut args = vec![
                    "retime".into(),
                    s(p.clone()),
                    "--robot".into(),
                    s(w.p("urdf/popup_prototype.urdf")),
                    "--grid".into(),
                    "200".into(),
                    "-o".into(),
                    s(out.join("retimed.json")),
                ];
                if rng.chance(0.5) {
                    args.push("--no-flex-check".into());
                }
                let f = "scenes/paths/prototype_q0_to_a.csv";
                (f.into(), read(&repo(f)), p, args)
            } else {
                let f = *rng.pick(&[
                    "scenes/paths/prototype_q0_to_a.csv",
                    "scenes/paths/space7_sweep.csv",
                ]);
                let args = vec![
                    "retime".into(),
                    s(p.clone()),
                    "--vmax".into(),
                    "1".into(),
                    "--amax".into(),
                    "2".into(),
                    "-o".into(),
                    s(out.join("retimed.csv")),
                ];
                (f.into(), read(&repo(f)), p, args)
            }
        }
        "defects" => {
            let f = *rng.pick(&[
                "scenes/defects/underpressure_third.toml",
                "scenes/defects/misalign_j3_4deg.toml",
            ]);
            let p = w.p("scenes/defects/case.toml");
            let args = vec![
                "verify".into(),
                base_plan.clone(),
                "--defects".into(),
                s(p.clone()),
                "--settings".into(),
                fast.clone(),
                "--no-capture".into(),
                "-o".into(),
                s(out.join("verify")),
            ];
            (f.into(), read(&repo(f)), p, args)
        }
        "settings" => {
            let (f, base) = if rng.chance(0.5) {
                let f = "scenes/campaigns/verify_fast.toml";
                (f.to_string(), read(&repo(f)))
            } else {
                // Every key, as a campaign writes them.
                (
                    "shard1/settings.toml".to_string(),
                    read(&w.p("shard1/settings.toml")),
                )
            };
            let p = w.p("case_settings.toml");
            let args = vec![
                "verify".into(),
                base_plan.clone(),
                "--settings".into(),
                s(p.clone()),
                "-o".into(),
                s(out.join("verify")),
            ];
            (f, base, p, args)
        }
        "campaign_spec" => {
            let f = "scenes/campaigns/lab_target_a.toml";
            let p = w.p("scenes/campaigns/case_spec.toml");
            let args = vec![
                "campaign".into(),
                s(w.p("scenes/lab_a_4hz.toml")),
                "--samples".into(),
                "1".into(),
                "--seed".into(),
                "7".into(),
                "--defects-spec".into(),
                s(p.clone()),
                "--settings".into(),
                fast.clone(),
                "-o".into(),
                s(out.join("campaign")),
            ];
            (f.into(), read(&repo(f)), p, args)
        }
        _ => {
            // shard
            let i = 1 + rng.below(2);
            let f = format!("shard{i}/campaign.json");
            let other = w.p(&format!("shard{}", 3 - i));
            let p = w.p("shard_m/campaign.json");
            let args = vec![
                "campaign".into(),
                "merge".into(),
                s(w.p("shard_m")),
                s(other),
                "-o".into(),
                s(out.join("merged")),
            ];
            let text = String::from_utf8_lossy(&read(&w.p(&f))).to_string();
            (f, strip_hash(&text).into_bytes(), p, args)
        }
    };
    let input = mutate(&base, rng);
    Case {
        seed_file,
        input_path,
        input,
        args,
    }
}

/// How a child process ended.
struct Ran {
    class: &'static str,
    detail: String,
    wall: f64,
    stderr: Vec<u8>,
}

fn run_case(popup: &Path, args: &[String], timeout: f64, mem_gib: f64, stderr_file: &Path) -> Ran {
    let t0 = Instant::now();
    let err = match fs::File::create(stderr_file) {
        Ok(f) => f,
        Err(e) => {
            return Ran {
                class: "other",
                detail: format!("cannot create {}: {e}", stderr_file.display()),
                wall: 0.0,
                stderr: Vec::new(),
            }
        }
    };
    let limit = (mem_gib * (1u64 << 30) as f64) as libc::rlim_t;
    let mut cmd = Command::new(popup);
    cmd.args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(err)
        .env("RAYON_NUM_THREADS", "1")
        .process_group(0);
    // SAFETY: setrlimit is async-signal-safe; nothing else runs in the hook.
    unsafe {
        cmd.pre_exec(move || {
            let r = libc::rlimit {
                rlim_cur: limit,
                rlim_max: limit,
            };
            if libc::setrlimit(libc::RLIMIT_AS, &r) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let mut child = match cmd.spawn() {
        Ok(c) => c,
        Err(e) => {
            return Ran {
                class: "other",
                detail: format!("spawn: {e}"),
                wall: 0.0,
                stderr: Vec::new(),
            }
        }
    };
    let deadline = Duration::from_secs_f64(timeout);
    let status = loop {
        match child.try_wait() {
            Ok(Some(st)) => break Some(st),
            Ok(None) if t0.elapsed() >= deadline => {
                // SAFETY: kill(2) on the child's own process group.
                unsafe {
                    libc::kill(-(child.id() as i32), libc::SIGKILL);
                }
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(5)),
            Err(_) => break None,
        }
    };
    let wall = t0.elapsed().as_secs_f64();
    let stderr = fs::read(stderr_file).unwrap_or_default();
    let panicked = String::from_utf8_lossy(&stderr).contains("panicked at");
    let (class, detail) = match status {
        None => ("hang", format!("killed after {timeout} s")),
        Some(st) => match (st.code(), st.signal()) {
            (Some(101), _) => ("panic", "exit 101".to_string()),
            (Some(c), _) if panicked => ("panic", format!("exit {c}, panicked at")),
            (Some(c @ 0..=2), _) => ("ok", format!("exit {c}")),
            (Some(c), _) => ("other", format!("exit {c}")),
            (None, Some(sig)) => ("abort", format!("signal {sig}")),
            (None, None) => ("other", "no exit code".into()),
        },
    };
    Ran {
        class,
        detail,
        wall,
        stderr,
    }
}

fn main() -> ExitCode {
    let a = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("popup-mutate: {e}");
            return ExitCode::from(2);
        }
    };
    if let Err(e) = fs::create_dir_all(&a.out) {
        eprintln!("popup-mutate: {}: {e}", a.out.display());
        return ExitCode::from(2);
    }
    let w = match setup(&a) {
        Ok(w) => w,
        Err(e) => {
            eprintln!("popup-mutate: {e}");
            return ExitCode::from(2);
        }
    };
    let t_start = Instant::now();
    let mut counts: BTreeMap<String, BTreeMap<&str, u64>> = BTreeMap::new();
    let mut walls: BTreeMap<String, f64> = BTreeMap::new();
    let mut tsv = fs::File::create(a.out.join("cases.tsv")).ok();
    if let Some(f) = tsv.as_mut() {
        let _ = writeln!(f, "index\tkind\tseed_file\tclass\tdetail\twall_s\tcommand");
    }
    let range: Vec<u64> = match a.only {
        Some(i) => vec![i],
        None => (a.start..a.start + a.cases).collect(),
    };
    let stderr_file = w.p("stderr.txt");
    let mut last = Instant::now();
    for (done, &i) in range.iter().enumerate() {
        let kind = a.kinds[(i % a.kinds.len() as u64) as usize].clone();
        let mut rng = Rng::for_case(a.seed, i);
        let case = build_case(&kind, &w, &mut rng);
        let _ = fs::remove_dir_all(w.p("out"));
        let _ = fs::create_dir_all(w.p("out"));
        // Each case mutates one file of the work folder; the file is put back
        // afterwards, so the next case (of another kind) starts from the
        // pristine inputs. (Before: a mutated URDF stayed for the next
        // sidecar case, e.g. seed 7 cases 9919 -> 9920.)
        let pristine = fs::read(&case.input_path).ok();
        if let Err(e) = fs::write(&case.input_path, &case.input) {
            eprintln!("popup-mutate: {}: {e}", case.input_path.display());
            return ExitCode::from(2);
        }
        let ran = run_case(&a.popup, &case.args, a.timeout, a.mem_gib, &stderr_file);
        let restored = match &pristine {
            Some(bytes) => fs::write(&case.input_path, bytes),
            None => fs::remove_file(&case.input_path),
        };
        if let Err(e) = restored {
            eprintln!(
                "popup-mutate: cannot restore {}: {e}",
                case.input_path.display()
            );
            return ExitCode::from(2);
        }
        *counts
            .entry(kind.clone())
            .or_default()
            .entry(ran.class)
            .or_default() += 1;
        *walls.entry(kind.clone()).or_default() += ran.wall;
        let command = format!("popup {}", case.args.join(" "));
        if let Some(f) = tsv.as_mut() {
            let _ = writeln!(
                f,
                "{i}\t{kind}\t{}\t{}\t{}\t{:.3}\t{command}",
                case.seed_file, ran.class, ran.detail, ran.wall
            );
        }
        if ran.class != "ok" {
            let dir = a
                .out
                .join("findings")
                .join(ran.class)
                .join(format!("{kind}-{i}"));
            let _ = fs::create_dir_all(&dir);
            let name = case
                .input_path
                .file_name()
                .map(|n| n.to_string_lossy().to_string())
                .unwrap_or_else(|| "input".into());
            let _ = fs::write(dir.join(name), &case.input);
            let _ = fs::write(dir.join("stderr.txt"), &ran.stderr);
            let _ = fs::write(
                dir.join("case.txt"),
                format!(
                    "case {i} (seed {}), kind {kind}, mutated from {}\n{}: {:.2} s\n{command}\n",
                    a.seed, case.seed_file, ran.detail, ran.wall
                ),
            );
            eprintln!(
                "popup-mutate: case {i} {kind}: {} ({}) -> {}",
                ran.class,
                ran.detail,
                dir.display()
            );
        }
        if last.elapsed().as_secs_f64() > 60.0 || done + 1 == range.len() {
            last = Instant::now();
            eprintln!(
                "popup-mutate: {}/{} cases, {:.0} s",
                done + 1,
                range.len(),
                t_start.elapsed().as_secs_f64()
            );
            write_summary(
                &a,
                &counts,
                &walls,
                t_start.elapsed().as_secs_f64(),
                done + 1,
            );
        }
    }
    let _ = fs::remove_dir_all(w.p("out"));
    let total = t_start.elapsed().as_secs_f64();
    let text = write_summary(&a, &counts, &walls, total, range.len());
    print!("{text}");
    let bad: u64 = counts
        .values()
        .flat_map(|m| m.iter())
        .filter(|(c, _)| **c != "ok")
        .map(|(_, n)| n)
        .sum();
    if bad == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

fn write_summary(
    a: &Args,
    counts: &BTreeMap<String, BTreeMap<&str, u64>>,
    walls: &BTreeMap<String, f64>,
    total: f64,
    done: usize,
) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "popup-mutate: {done} cases, seed {}, timeout {} s, memory limit {} GiB, wall {total:.0} s",
        a.seed, a.timeout, a.mem_gib
    );
    let _ = write!(t, "{:<14}", "kind");
    for c in CLASSES {
        let _ = write!(t, "{c:>8}");
    }
    let _ = writeln!(t, "{:>8}{:>10}", "total", "wall_s");
    let mut sum: BTreeMap<&str, u64> = BTreeMap::new();
    let mut json_kinds = serde_json::Map::new();
    for (kind, m) in counts {
        let _ = write!(t, "{kind:<14}");
        let mut n = 0;
        let mut jm = serde_json::Map::new();
        for c in CLASSES {
            let v = m.get(c).copied().unwrap_or(0);
            n += v;
            *sum.entry(c).or_default() += v;
            jm.insert(c.to_string(), v.into());
            let _ = write!(t, "{v:>8}");
        }
        let wall = walls.get(kind).copied().unwrap_or(0.0);
        jm.insert("wall_s".into(), serde_json::json!(wall));
        json_kinds.insert(kind.clone(), jm.into());
        let _ = writeln!(t, "{n:>8}{wall:>10.0}");
    }
    let _ = write!(t, "{:<14}", "all");
    let mut n = 0;
    for c in CLASSES {
        let v = sum.get(c).copied().unwrap_or(0);
        n += v;
        let _ = write!(t, "{v:>8}");
    }
    let _ = writeln!(t, "{n:>8}{total:>10.0}");
    let _ = fs::write(a.out.join("summary.txt"), &t);
    let j = serde_json::json!({
        "cases": done,
        "seed": a.seed,
        "start": a.start,
        "timeout_s": a.timeout,
        "mem_gib": a.mem_gib,
        "wall_s": total,
        "kinds": json_kinds,
    });
    let _ = fs::write(
        a.out.join("summary.json"),
        serde_json::to_string_pretty(&j).unwrap_or_default(),
    );
    t
}
