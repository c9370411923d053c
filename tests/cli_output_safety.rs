//! End-to-end regression tests of issue 13's output safety: `-o -` is
//! standard output, a closed pipe ends quietly and the files still appear, a
//! path that is not a regular file is written in place (never renamed over),
//! a command's folder appears whole or not at all, leftovers of killed runs
//! are cleaned, and checks that need no planning come before it.

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use common::{json, root, run};

fn tmp(name: &str) -> PathBuf {
    common::tmp("cli-output", name)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The names in `dir`, sorted.
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The joint-limit retime of the README (fast, no robot).
fn sweep(extra: &[&str]) -> Vec<String> {
    let mut a: Vec<String> = [
        "retime",
        "scenes/paths/space7_sweep.csv",
        "--vmax",
        "0.05",
        "--amax",
        "0.02",
        "--solver",
        "ra",
        "--rate",
        "50",
    ]
    .iter()
    .map(|x| x.to_string())
    .collect();
    a.extend(extra.iter().map(|x| x.to_string()));
    a
}

/// `popup` with [`sweep`]'s arguments and `extra`.
fn run_sweep(extra: &[&str]) -> (i32, String, String) {
    let args = sweep(extra);
    run(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

/// `popup campaign` on lab target A (2 samples, seed 1) with `spec`, into `out`.
fn campaign(spec: &Path, out: &Path, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec![
        "campaign",
        "scenes/lab_target_a.toml",
        "--samples",
        "2",
        "--seed",
        "1",
        "--defects-spec",
        s(spec),
        "-o",
        s(out),
    ];
    args.extend_from_slice(extra);
    run(&args)
}

/// Regression: `popup retime … -o FILE | head -1` panicked ("Broken pipe",
/// exit 101) and never wrote FILE.
#[test]
fn a_closed_pipe_ends_quietly_and_the_file_is_still_written() {
    let d = tmp("pipe");
    let file = d.join("t.csv");
    let mut child = Command::new(env!("CARGO_BIN_EXE_popup"))
        .args(sweep(&["-o", s(&file)]))
        .current_dir(root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away before popup prints
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(0), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(file.is_file(), "the output file was not written");
    assert!(std::fs::read_to_string(&file).unwrap().starts_with("t [s]"));
}

/// Regression: `-o -` wrote a file named `-`.
#[test]
fn dash_is_standard_output_and_the_messages_go_to_stderr() {
    let (code, out, err) = run_sweep(&["-o", "-"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("only JSON on stdout");
    assert_eq!(v["joint_names"].as_array().unwrap().len(), 7);
    assert!(err.contains("status    optimal"), "{err}");
    assert!(!root().join("-").exists(), "a file named `-` was written");
    let (code, _, err) = run_sweep(&["-o", "-", "--json"]);
    assert_eq!(code, 2);
    assert!(err.contains("both write to standard output"), "{err}");
}

/// Regression: `export -o /dev/stdout` (as root) replaced the link with a
/// regular file. A FIFO stands for it here: written in place, still a FIFO.
#[test]
fn a_fifo_is_written_in_place_not_renamed_over() {
    let d = tmp("fifo");
    let plan = d.join("plan.csv");
    let fifo = d.join("out.pipe");
    let ok = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(ok.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let (code, _, err) = run_sweep(&["-o", s(&fifo)]);
    // A path without the .csv extension is the JSON trajectory.
    assert_eq!(code, 0, "{err}");
    let text = reader.join().unwrap();
    assert!(
        text.trim_start().starts_with('{'),
        "{}",
        &text[..40.min(text.len())]
    );
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
    assert!(!plan.exists());
    assert_eq!(names(&d), vec!["out.pipe"], "no temporary file left");
}

/// Regression: 16 of 180 SIGKILLed runs left `.NAME.tmp-PID` files that later
/// runs never cleaned.
#[test]
fn a_killed_runs_temporary_files_are_removed_by_the_next_run() {
    let d = tmp("stale");
    let file = d.join("t.csv");
    // PIDs above Linux's pid_max (2^22) are never alive.
    std::fs::write(d.join(".t.csv.tmp-4194305"), b"partial").unwrap();
    std::fs::write(d.join(".t.csv.tmp-4194306-3"), b"partial").unwrap();
    std::fs::write(d.join("notes.txt"), b"the user's").unwrap();
    let (code, _, err) = run_sweep(&["-o", s(&file)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(names(&d), vec!["notes.txt", "t.csv"]);
}

/// Regression: a campaign spec naming an unknown joint failed after planning
/// and left DIR/plan/ behind; a `--junit` path that is a directory failed
/// after the other files were written. Both are refused before planning now,
/// and nothing is written.
#[test]
fn campaign_refuses_a_bad_spec_and_a_bad_junit_path_before_planning() {
    let d = tmp("campaign");
    let spec = d.join("spec.toml");
    std::fs::write(
        &spec,
        "[[encoder_offset]]\njoint = \"joint9\"\noffset = 0.001\n",
    )
    .unwrap();
    let out = d.join("camp");
    let t0 = std::time::Instant::now();
    let (code, _, err) = campaign(&spec, &out, &[]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("encoder_offset[0].joint") && err.contains("joint9"),
        "{err}"
    );
    assert!(!out.exists(), "left {:?}", names(&d));
    std::fs::write(&spec, "pressure_scale = 1.0\n").unwrap();
    let (code, _, err) = campaign(&spec, &out, &["--junit", s(&d)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("is a directory"), "{err}");
    assert!(!out.exists(), "left {:?}", names(&d));
    // Planning the lab scene alone takes seconds: both ended before it.
    assert!(t0.elapsed().as_secs_f64() < 20.0, "{:?}", t0.elapsed());
    assert_eq!(names(&d), vec!["spec.toml"]);
}

/// Regression: reading /dev/zero as a shard used ~2 GB before its error.
#[test]
fn merge_refuses_a_device_as_a_shard_at_once() {
    let d = tmp("zero");
    let (code, _, err) = run(&["campaign", "merge", "/dev/zero", "-o", s(&d.join("m"))]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("/dev/zero") && err.contains("not a regular file"),
        "{err}"
    );
    assert!(!d.join("m").exists());
}

/// Regression: `--defects 'a.toml+'` reported an empty file name.
#[test]
fn an_empty_member_of_a_defect_set_is_named() {
    let d = tmp("plus");
    let (code, _, err) = run(&[
        "verify",
        "no-such-plan.json",
        "--defects",
        "scenes/defects/underpressure_third.toml+",
        "-o",
        s(&d.join("v")),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("file 2 of the set is empty") && err.contains("FILE+FILE"),
        "{err}"
    );
}

/// Regression: the argument parser's errors took 3–8 lines.
#[test]
fn argument_errors_are_one_line_with_the_usage() {
    for args in [
        vec!["plan", "--bogus"],
        vec!["retime"],
        vec!["size", "--pressure", "abc"],
        vec!["plna"],
    ] {
        let (code, out, err) = run(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(out.is_empty(), "{args:?}: {out}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("popup: error: "), "{args:?}: {err}");
        assert!(err.contains("--help"), "{args:?}: {err}");
    }
    let (code, out, _) = run(&["plan", "--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("Usage: popup plan"), "{out}");
}

/// Regression: a path CSV whose header names the joints in another order was
/// mapped by column position.
#[test]
fn a_path_header_maps_the_columns_by_joint_name() {
    let d = tmp("header");
    let ordered =
        std::fs::read_to_string(root().join("scenes/paths/prototype_q0_to_a.csv")).unwrap();
    let mut lines = ordered.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(lines.next(), Some("joint1,joint2,joint3"));
    let mut swapped = String::from("joint3,joint1,joint2\n");
    for l in lines {
        let c: Vec<&str> = l.split(',').collect();
        swapped.push_str(&format!("{},{},{}\n", c[2], c[0], c[1]));
    }
    let file = d.join("swapped.csv");
    std::fs::write(&file, swapped).unwrap();
    let base = [
        "--robot",
        "urdf/popup_prototype.urdf",
        "--payload",
        "2",
        "--gravity",
        "0,0,-9.81",
        "--grid",
        "100",
        "--solver",
        "ra",
        "--json",
    ];
    let a = {
        let mut v = vec!["retime", "scenes/paths/prototype_q0_to_a.csv"];
        v.extend(base);
        run(&v)
    };
    let b = {
        let mut v = vec!["retime", s(&file)];
        v.extend(base);
        run(&v)
    };
    assert_eq!(a.0, 0, "{}", a.2);
    assert_eq!(b.0, 0, "{}", b.2);
    let (ja, jb): (serde_json::Value, serde_json::Value) = (
        serde_json::from_str(&a.1).unwrap(),
        serde_json::from_str(&b.1).unwrap(),
    );
    assert_eq!(
        ja["duration"], jb["duration"],
        "the same path, the same duration"
    );
    // A header naming some joints and something else is refused.
    std::fs::write(&file, "joint1,joint2,elbow\n0,0,0\n0.1,0.1,0.1\n").unwrap();
    let mut v = vec!["retime", s(&file)];
    v.extend(base);
    let (code, _, err) = run(&v);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("joint3") && err.contains("swapped.csv"),
        "{err}"
    );
}

/// A failed plan leaves no folder and no staging folder; a second plan into
/// the folder of the first keeps the first's `verify/` reports beside it.
#[test]
fn plan_output_appears_whole_or_not_at_all() {
    let d = tmp("plan");
    let bad = common::edited_scene(&d, "lab_target_a", "popup_prototype", |t| {
        t.replace("safety_factor = 1.0 ", "safety_factor = 500.0 ")
    });
    let out = d.join("out");
    let (code, _, err) = run(&["plan", s(&bad), "-o", s(&out), "--no-flex-check"]);
    assert_eq!(code, 2, "{err}");
    assert!(!out.exists());
    assert!(
        names(&d).iter().all(|n| !n.contains(".tmp-")),
        "{:?}",
        names(&d)
    );
    let (code, _, err) = run(&[
        "plan",
        "scenes/lab_target_a.toml",
        "-o",
        s(&out),
        "--no-flex-check",
    ]);
    assert_eq!(code, 0, "{err}");
    std::fs::create_dir_all(out.join("verify")).unwrap();
    std::fs::write(out.join("verify/report.json"), b"{}").unwrap();
    let first = json(&out.join("plan.json"));
    let (code, _, err) = run(&[
        "plan",
        "scenes/lab_target_a.toml",
        "-o",
        s(&out),
        "--no-flex-check",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(json(&out.join("plan.json")), first, "deterministic");
    assert!(out.join("verify/report.json").is_file());
    assert!(
        names(&d).iter().all(|n| !n.starts_with('.')),
        "{:?}",
        names(&d)
    );
}
