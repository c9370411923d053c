//! End-to-end: a planned shipped scene goes through `popup verify` — the clean
//! lab plan passes, the under-pressured replay fails with a wrinkling violation,
//! and an edited scene is refused unless `--force`.

mod common;

use common::{json, plan_scene, popup, report, root, text};

#[test]
fn lab_plan_passes_fails_underpressured_and_refuses_an_edited_scene() {
    let work = common::tmp("cli-pv", "lab");
    // A copy of the scene beside the repository's robots, so it can be edited.
    let scene = root()
        .join("scenes")
        .join(format!("lab_target_a.pv-{}.toml", std::process::id()));
    std::fs::copy(root().join("scenes/lab_target_a.toml"), &scene).unwrap();
    let plan = plan_scene(&scene, &work.join("plan"));

    let v = work.join("nominal");
    let out = popup(&["verify", plan.to_str().unwrap(), "-o", v.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    let r = json(&v.join("report.json"));
    assert_eq!(r["verdict"], "pass");

    let u = work.join("under");
    let out = popup(&[
        "verify",
        plan.to_str().unwrap(),
        "--defects",
        "scenes/defects/underpressure_third.toml",
        "-o",
        u.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let r = report(&u);
    assert_eq!(r["verdict"], "fail");
    let violations = r["violations"].as_array().unwrap();
    assert!(
        violations
            .iter()
            .any(|x| x["kind"] == "wrinkling" && x["at"] == "link2"),
        "{violations:?}"
    );

    // Edit the scene: the plan's recorded hash no longer matches.
    let mut edited = std::fs::read_to_string(&scene).unwrap();
    edited.push_str("\n# edited after planning\n");
    std::fs::write(&scene, edited).unwrap();
    let out = popup(&[
        "verify",
        plan.to_str().unwrap(),
        "-o",
        work.join("edited").to_str().unwrap(),
    ]);
    let _ = std::fs::remove_file(&scene);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(String::from_utf8_lossy(&out.stderr).contains("lab_target_a.pv-"));
}
