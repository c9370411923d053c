//! `popup campaign` end to end on the lab prototype (3-DOF, PRBM links: fast),
//! from the handover pose with short settings: a campaign, its shards and
//! their merge give byte-identical campaign.json; same seed → same bytes,
//! another seed → other samples; the worst sample's defect file reproduces
//! its margin through `popup verify`; JUnit output; bad input exits 2.

mod common;

use std::path::{Path, PathBuf};

use common::{json, run};

fn tmp(name: &str) -> PathBuf {
    common::tmp("cli-campaign", name)
}

/// Short verifier settings and a spec wide enough that some samples fail
/// (pressure down to 60 %: the handover pose of the lab plan wrinkles below
/// about 80 %).
fn inputs(dir: &Path) -> (String, String) {
    let settings = dir.join("settings.toml");
    std::fs::write(&settings, "settle_time = 0.3\npreroll_time = 0.5\n").unwrap();
    let spec = dir.join("spec.toml");
    std::fs::write(
        &spec,
        r#"description = "test: pressure drops"
pressure_scale = { uniform = [0.6, 1.2] }
stiffness_scale = { normal = [1.0, 0.1], truncate = [0.8, 1.2] }
[payload]
mass_scale = { uniform = [0.9, 1.1] }
[[encoder_offset]]
joint = "joint2"
offset = 0.001
"#,
    )
    .unwrap();
    (
        settings.to_string_lossy().into_owned(),
        spec.to_string_lossy().into_owned(),
    )
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn campaign(dir: &Path, settings: &str, spec: &str, extra: &[&str]) -> (i32, String, String) {
    campaign_n(dir, settings, spec, 6, extra)
}

#[test]
fn campaign_shards_and_merge_give_identical_summaries() {
    let w = tmp("shards");
    let (settings, spec) = inputs(&w);
    let full = w.join("full");
    let junit = w.join("full.xml");
    let (code, out, err) = campaign(
        &full,
        &settings,
        &spec,
        &["--seed", "1", "--junit", s(&junit)],
    );
    println!("{out}{err}");
    let c = json(&full.join("campaign.json"));
    assert_eq!(c["schema_version"], 1);
    assert_eq!(c["evaluated"], 6);
    let samples = c["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 6);
    let failed = c["failed"].as_u64().unwrap();
    let passed = c["passed"].as_u64().unwrap();
    assert_eq!(passed + failed, 6, "{out}{err}");
    assert_eq!(code, if failed > 0 { 1 } else { 0 }, "{out}{err}");
    // The spec reaches down to 60 % pressure: both verdicts occur with this seed.
    assert!(
        failed >= 1 && passed >= 1,
        "passed {passed}, failed {failed}"
    );
    assert!(c["failures_by_kind"]["wrinkling"].as_u64().unwrap() >= 1);
    // Failing samples are those at low pressure.
    for smp in samples {
        let p = smp["drawn"]["pressure_scale"].as_f64().unwrap();
        assert!((0.6..=1.2).contains(&p));
        if smp["verdict"] == "fail" {
            // Wrinkled, or the capture timed out before the grasp held.
            assert!(
                smp["margins"]["max_moment_ratio"].as_f64().unwrap() >= 1.0
                    || smp["grasped"] == false,
                "{smp}"
            );
        }
        // From the handover: the monitored run is the visual-servo capture only,
        // which ends at the grasp or at the capture timeout (1.5 x the
        // trapezoid-law time + 20 s; the lab arm's PD drives sag at target A,
        // and the capture closes that in ~13-18 s at v0 = 0.1 m/s).
        let t = smp["simulated_time"].as_f64().unwrap();
        assert!(t > 0.0 && t < 25.0, "simulated {t} s");
        if smp["verdict"] == "pass" {
            assert_eq!(smp["grasped"], true, "{smp}");
        }
    }
    let rate = c["pass_rate"].as_f64().unwrap();
    assert!((rate - passed as f64 / 6.0).abs() < 1e-12);
    let ci = c["pass_rate_ci95"].as_array().unwrap();
    assert!(ci[0].as_f64().unwrap() < rate && rate < ci[1].as_f64().unwrap());
    assert!(
        out.contains("pass rate") && out.contains("95 % CI"),
        "{out}"
    );
    for f in [
        "timing.json",
        "hist_max_moment_ratio.svg",
        "hist_ee_error.svg",
        "hist_min_clearance.svg",
        "worst_max_moment_ratio.defects.toml",
        "settings.toml",
        "defects_spec.toml",
        "plan/plan.json",
        "plan/handover_plan.json",
    ] {
        assert!(full.join(f).exists(), "{f} missing");
    }
    let bytes = std::fs::read(full.join("campaign.json")).unwrap();
    assert!(!String::from_utf8_lossy(&bytes).contains("wall"));

    // JUnit: one test case per sample, failures as the summary says.
    let x = std::fs::read_to_string(&junit).unwrap();
    assert!(x.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites "));
    assert!(x.contains("tests=\"6\"") && x.contains(&format!("failures=\"{failed}\"")));
    assert_eq!(x.matches("<testcase ").count(), 6);
    // Failing samples wrinkled or timed out before the grasp held.
    assert_eq!(
        (x.matches("<failure type=\"wrinkling\"").count()
            + x.matches("<failure type=\"grasp\"").count()) as u64,
        failed
    );
    assert!(x.matches("<failure type=\"wrinkling\"").count() >= 1);
    assert!(x.trim_end().ends_with("</testsuites>"));

    // Same seed: the same bytes.
    let again = w.join("again");
    campaign(&again, &settings, &spec, &["--seed", "1"]);
    assert_eq!(std::fs::read(again.join("campaign.json")).unwrap(), bytes);

    // Three shards and their merge: the same bytes (and the same JUnit).
    let mut dirs = Vec::new();
    for i in 1..=3 {
        let d = w.join(format!("shard{i}"));
        let shard = format!("{i}/3");
        let (code, out, err) = campaign(&d, &settings, &spec, &["--seed", "1", "--shard", &shard]);
        assert!(code == 0 || code == 1, "{out}{err}");
        let sc = json(&d.join("campaign.json"));
        assert_eq!(sc["evaluated"], 2);
        assert_eq!(sc["shard"]["index"], i);
        let ix: Vec<u64> = sc["samples"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["index"].as_u64().unwrap())
            .collect();
        assert_eq!(ix, [i - 1, i + 2]);
        dirs.push(d);
    }
    let merged = w.join("merged");
    let mjunit = w.join("merged.xml");
    let (code, out, err) = run(&[
        "campaign",
        "merge",
        s(&dirs[0]),
        s(&dirs[1]),
        s(&dirs[2]),
        "-o",
        s(&merged),
        "--junit",
        s(&mjunit),
    ]);
    assert_eq!(code, if failed > 0 { 1 } else { 0 }, "{out}{err}");
    assert_eq!(
        std::fs::read(merged.join("campaign.json")).unwrap(),
        bytes,
        "merged campaign.json differs from the single run"
    );
    assert_eq!(std::fs::read_to_string(&mjunit).unwrap(), x);
    assert_eq!(
        std::fs::read(merged.join("worst_max_moment_ratio.defects.toml")).unwrap(),
        std::fs::read(full.join("worst_max_moment_ratio.defects.toml")).unwrap()
    );

    // A missing shard: exit 2 naming the missing indices.
    let (code, out, err) = run(&[
        "campaign",
        "merge",
        s(&dirs[0]),
        s(&dirs[2]),
        "-o",
        s(&w.join("broken")),
    ]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("missing 2 sample(s): 1, 4"), "{err}");
    // A shard given twice: duplicates named.
    let (code, _, err) = run(&[
        "campaign",
        "merge",
        s(&dirs[0]),
        s(&dirs[1]),
        s(&dirs[2]),
        s(&dirs[1]),
        "-o",
        s(&w.join("broken")),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("duplicate sample(s): 1, 4"), "{err}");

    // Another seed: other samples.
    let other = w.join("other");
    campaign(&other, &settings, &spec, &["--seed", "2", "--shard", "1/3"]);
    let o = json(&other.join("campaign.json"));
    assert_ne!(o["samples"][0]["seed"], c["samples"][0]["seed"]);
    assert_ne!(
        o["samples"][0]["drawn"]["pressure_scale"],
        c["samples"][0]["drawn"]["pressure_scale"]
    );
    // ... which do not merge with seed 1's shards.
    let (code, _, err) = run(&[
        "campaign",
        "merge",
        s(&other),
        s(&dirs[1]),
        s(&dirs[2]),
        "-o",
        s(&w.join("broken")),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("campaign.seed"), "{err}");

    // The worst sample's defect file reproduces its margin and verdict through popup verify.
    let worst = &c["worst"]["max_moment_ratio"];
    let index = worst["index"].as_u64().unwrap() as usize;
    let repro = w.join("repro");
    let (code, out, err) = run(&[
        "verify",
        s(&full.join("plan/handover_plan.json")),
        "--defects",
        s(&full.join("worst_max_moment_ratio.defects.toml")),
        "--settings",
        s(&full.join("settings.toml")),
        "-o",
        s(&repro),
    ]);
    let verdict = samples[index]["verdict"].as_str().unwrap();
    assert_eq!(code, if verdict == "pass" { 0 } else { 1 }, "{out}{err}");
    let r = json(&repro.join("worst_max_moment_ratio.defects/report.json"));
    assert_eq!(r["verdict"], verdict);
    let got = r["margins"]["max_moment_ratio"]["value"].as_f64().unwrap();
    let want = worst["value"].as_f64().unwrap();
    assert!(
        (got - want).abs() <= 1e-12 * want.abs(),
        "verify gives {got}, the campaign {want}"
    );
    let _ = std::fs::remove_dir_all(&w);
}

#[test]
fn verify_junit_has_one_case_per_plan_and_defect_set() {
    let w = tmp("vjunit");
    let (settings, _) = inputs(&w);
    let plan = w.join("plan");
    let (code, out, err) = run(&["plan", "scenes/lab_target_a.toml", "-o", s(&plan)]);
    assert_eq!(code, 0, "{out}{err}");
    // The handover plan of a 1-sample campaign is enough here, and fast.
    let c = w.join("c");
    let spec = w.join("nominal.toml");
    std::fs::write(&spec, "pressure_scale = 1.0\n").unwrap();
    let (code, out, err) = run(&[
        "campaign",
        "scenes/lab_target_a.toml",
        "--samples",
        "1",
        "--seed",
        "3",
        "--defects-spec",
        s(&spec),
        "--settings",
        &settings,
        "-o",
        s(&c),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let junit = w.join("verify.xml");
    let (code, out, err) = run(&[
        "verify",
        s(&c.join("plan/handover_plan.json")),
        "--settings",
        &settings,
        "--defects",
        "scenes/defects/underpressure_third.toml",
        "--defects",
        s(&spec),
        "-o",
        s(&w.join("v")),
        "--junit",
        s(&junit),
    ]);
    assert_eq!(code, 1, "{out}{err}");
    let x = std::fs::read_to_string(&junit).unwrap();
    assert!(
        x.contains("<testsuites name=\"popup verify\" tests=\"2\" failures=\"1\" errors=\"0\">"),
        "{x}"
    );
    assert!(x.contains(
        "<testcase classname=\"lab_target_a_handover\" name=\"underpressure_third\">\n      <failure type=\"wrinkling\""
    ), "{x}");
    assert!(
        x.contains("<testcase classname=\"lab_target_a_handover\" name=\"nominal\"/>"),
        "{x}"
    );
    let _ = std::fs::remove_dir_all(&w);
}

#[test]
fn bad_input_exits_2_naming_file_and_key() {
    let w = tmp("bad");
    let (settings, _) = inputs(&w);
    let with_spec = |spec_text: &str, extra: &[&str]| {
        let spec = w.join("bad_spec.toml");
        std::fs::write(&spec, spec_text).unwrap();
        let mut args = vec![
            "campaign",
            "scenes/lab_target_a.toml",
            "--samples",
            "2",
            "--seed",
            "1",
            "--defects-spec",
            s(&spec),
            "--settings",
            &settings,
            "-o",
            s(&w),
        ];
        args.extend_from_slice(extra);
        run(&args)
    };
    let (code, _, err) = with_spec("pressure_scale = { uniform = [0.9, 20.0] }\n", &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("bad_spec.toml")
            && err.contains("`pressure_scale`")
            && err.contains("(0, 10]"),
        "{err}"
    );
    let (code, _, err) = with_spec("presure_scale = 1.0\n", &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("bad_spec.toml") && err.contains("presure_scale"),
        "{err}"
    );
    let (code, _, err) = with_spec(
        "[[encoder_offset]]\njoint = \"joint9\"\noffset = { uniform = [0.0, 0.01] }\n",
        &[],
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("joint9") && err.contains("encoder_offset"),
        "{err}"
    );
    let (code, _, err) = with_spec("pressure_scale = 1.0\n", &["--shard", "4/3"]);
    assert_eq!(code, 2);
    assert!(err.contains("--shard `4/3`"), "{err}");
    // Nothing was planned or written for the refused inputs but the plan of the last one.
    assert!(!w.join("campaign.json").exists());
    let _ = std::fs::remove_dir_all(&w);
}

#[test]
fn from_start_replays_the_whole_plan() {
    let w = tmp("start");
    let (settings, _) = inputs(&w);
    let spec = w.join("spec.toml");
    std::fs::write(&spec, "stiffness_scale = { uniform = [0.9, 1.1] }\n").unwrap();
    let dir = w.join("c");
    let (code, out, err) = run(&[
        "campaign",
        "scenes/lab_target_a.toml",
        "--samples",
        "2",
        "--seed",
        "5",
        "--from",
        "start",
        "--defects-spec",
        s(&spec),
        "--settings",
        &settings,
        "-o",
        s(&dir),
    ]);
    assert!(code == 0 || code == 1, "{out}{err}");
    let c = json(&dir.join("campaign.json"));
    assert_eq!(c["campaign"]["from"], "start");
    let plan = json(&dir.join("plan/plan.json"));
    let duration = plan["duration"].as_f64().unwrap();
    assert!(duration > 5.0, "{duration}");
    for smp in c["samples"].as_array().unwrap() {
        // The whole plan, then the capture.
        let t = smp["simulated_time"].as_f64().unwrap();
        assert!(t > duration && t < duration + 20.0, "{t} vs {duration}");
    }
    assert!(!dir.join("plan/handover_plan.json").exists());
    assert!(out.contains("plan/plan.json --defects"), "{out}");
    let _ = std::fs::remove_dir_all(&w);
}

/// Shard files of a 6-sample campaign in 3 shards, built without running it
/// (odd samples fail with a wrinkling episode); their directories.
fn hand_built_shards(w: &Path) -> Vec<PathBuf> {
    use popup_verifier::campaign::summary::ViolationBrief;
    use popup_verifier::campaign::{
        CampaignHeader, CampaignStart, CampaignSummary, SampleRecord, SampleVerdict, Shard,
    };
    let header = CampaignHeader {
        scene: "s".into(),
        scene_sha256: None,
        plan_name: "p".into(),
        plan_sha256: "00".into(),
        from: CampaignStart::Handover,
        capture_mode: popup_verifier::capture::CaptureMode::VisualServo,
        seed: 7,
        n_samples: 6,
        spec: Default::default(),
        settings: Default::default(),
        model: Default::default(),
    };
    (1..=3)
        .map(|i| {
            let sh = Shard { index: i, count: 3 };
            let records = sh
                .indices(6)
                .into_iter()
                .map(|k| {
                    let mut r = SampleRecord::error(k, 7, String::new());
                    r.error = None;
                    r.margins.max_moment_ratio = Some(0.1 + k as f64 / 3.0);
                    r.verdict = if k % 2 == 0 {
                        SampleVerdict::Pass
                    } else {
                        r.violations.push(ViolationBrief {
                            kind: popup_verifier::report::ViolationKind::Wrinkling,
                            at: "link1".into(),
                            t_worst: Some(1.0),
                            value: Some(1.0 + k as f64 / 7.0),
                            limit: Some(1.0),
                        });
                        SampleVerdict::Fail
                    };
                    r
                })
                .collect();
            let s = CampaignSummary::build(header.clone(), Some(sh), records);
            let d = w.join(format!("shard{i}"));
            std::fs::create_dir_all(&d).unwrap();
            std::fs::write(d.join("campaign.json"), s.to_json()).unwrap();
            d
        })
        .collect()
}

/// Issue 13: `popup campaign merge` accepted a shard whose `shard.index` was
/// edited, and a sample verdict edited from pass to fail. Each shard now
/// carries `content_sha256` (written by the shard run); merge recomputes it
/// and refuses a mismatch naming the shard file, and checks every record's
/// verdict against its violations.
#[test]
fn merge_refuses_an_edited_shard_index_or_verdict() {
    let w = tmp("edited-shards");
    let dirs = hand_built_shards(&w);
    let merge = |out: &str| {
        run(&[
            "campaign",
            "merge",
            s(&dirs[0]),
            s(&dirs[1]),
            s(&dirs[2]),
            "-o",
            s(&w.join(out)),
        ])
    };
    // As written: they merge (3 of 6 fail: exit 1), no warning.
    let (code, out, err) = merge("ok");
    assert_eq!(code, 1, "{out}{err}");
    assert!(!err.contains("warning"), "{err}");
    let file = dirs[1].join("campaign.json");
    let original = std::fs::read_to_string(&file).unwrap();
    assert!(original.contains("\"content_sha256\""));

    // shard.index edited (2 -> 1 of 3).
    let edited = original.replacen(
        "\"index\": 2,\n    \"count\": 3",
        "\"index\": 1,\n    \"count\": 3",
        1,
    );
    assert_ne!(edited, original);
    std::fs::write(&file, &edited).unwrap();
    let (code, out, err) = merge("index");
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains(&file.display().to_string())
            && err.contains("was edited after it was written"),
        "{err}"
    );
    assert!(!w.join("index").exists(), "a refused merge wrote outputs");

    // Sample 1 (shard 2's first) edited from fail to pass, hash removed:
    // its verdict disagrees with its violations.
    let mut v: serde_json::Value = serde_json::from_str(&original).unwrap();
    assert_eq!(v["samples"][0]["verdict"], "fail");
    v["samples"][0]["verdict"] = "pass".into();
    v.as_object_mut().unwrap().remove("content_sha256");
    std::fs::write(&file, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let (code, out, err) = merge("verdict");
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains(&file.display().to_string())
            && err.contains("sample 1: verdict `pass` with 1 violation(s)")
            && err.contains("warning"),
        "{err}"
    );
    // Sample 0 edited from pass to fail, hash kept: refused by the hash.
    let file0 = dirs[0].join("campaign.json");
    let text0 = std::fs::read_to_string(&file0).unwrap();
    std::fs::write(&file, &original).unwrap();
    std::fs::write(
        &file0,
        text0.replacen("\"verdict\": \"pass\"", "\"verdict\": \"fail\"", 1),
    )
    .unwrap();
    let (code, _, err) = merge("verdict0");
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(&file0.display().to_string()) && err.contains("edited"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&w);
}

/// Regression (the reduced model's own check): on the lab arm under gravity
/// with the distributed model (a 2 kg payload, M/M_w ≈ 0.9 at the handover),
/// 3 cells are off by more than the campaign's 1 % (measured: moment ratio
/// 0.894 against 0.918, capture error 3.9 against 10.4 mm), so the default
/// `--fidelity reduced` campaign must say NOT VALIDATED and exit 1 instead of
/// passing off the 3-cell figures; the full-model figures it records for
/// sample 0 are exactly those a `--fidelity full` campaign gives for it (the
/// same run), and `--fidelity full` records no validation.
#[test]
fn reduced_model_that_is_off_is_not_validated() {
    let dir = tmp("fidelity");
    let settings = dir.join("settings.toml");
    std::fs::write(
        &settings,
        "flex_model = \"distributed\"\nsettle_time = 0.3\npreroll_time = 0.5\n",
    )
    .unwrap();
    let spec = dir.join("spec.toml");
    std::fs::write(
        &spec,
        "description = \"test: encoder offset\"\n[[encoder_offset]]\njoint = \"joint2\"\noffset = { uniform = [-0.002, 0.002] }\n",
    )
    .unwrap();
    let (red, full) = (dir.join("reduced"), dir.join("full"));
    let (code, out, err) = campaign_n(&red, s(&settings), s(&spec), 2, &["--seed", "1"]);
    assert_eq!(code, 1, "{out}\n{err}");
    assert!(
        out.contains("model: reduced-order, 3 cells/link (the full model: 10 cells/link)"),
        "{out}"
    );
    assert!(
        out.contains("NOT VALIDATED") && out.contains("--fidelity full"),
        "{out}"
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(red.join("campaign.json")).unwrap()).unwrap();
    assert_eq!(r["campaign"]["model"]["fidelity"], "reduced");
    assert_eq!(r["campaign"]["model"]["cells"], 3);
    let v = &r["model_validation"];
    assert_eq!(v["samples"], serde_json::json!([0]));
    assert_eq!(v["passed"], false);
    let w = &v["worst"]["max_moment_ratio"];
    assert!(w["deviation"].as_f64().unwrap() > 0.01, "{w}");
    assert!(r["samples"][1].get("full_model").is_none());

    let (_, out, err) = campaign_n(
        &full,
        s(&settings),
        s(&spec),
        1,
        &["--seed", "1", "--fidelity", "full"],
    );
    assert!(out.contains("model: full, 10 cells/link"), "{out}\n{err}");
    let f: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(full.join("campaign.json")).unwrap())
            .unwrap();
    assert_eq!(f["campaign"]["model"]["fidelity"], "full");
    assert!(f.get("model_validation").is_none());
    let full_ratio = f["samples"][0]["margins"]["max_moment_ratio"]
        .as_f64()
        .unwrap();
    assert_eq!(w["full"].as_f64().unwrap(), full_ratio);
    assert_eq!(
        f["samples"][0]["verdict"],
        r["samples"][0]["full_model"]["verdict"]
    );
}

fn campaign_n(
    dir: &Path,
    settings: &str,
    spec: &str,
    samples: usize,
    extra: &[&str],
) -> (i32, String, String) {
    let n = samples.to_string();
    let mut args = vec![
        "campaign",
        "scenes/lab_target_a.toml",
        "--samples",
        &n,
        "--defects-spec",
        spec,
        "--settings",
        settings,
        "-o",
        s(dir),
    ];
    args.extend_from_slice(extra);
    run(&args)
}
