//! `popup plan` of a scene with `[deployment]` (thesis Secs. 2.1.1–2.1.2, Figs. 2.2–2.3):
//! the shipped `scenes/deployment_lab.toml` plans its valve timeline, its motions and its
//! gas within the tank; a tank too small fails, naming the link and the gas; `popup
//! export` carries the events; `popup verify` passes the task at the scene's defaults.

mod common;

use common::{edited_scene, json, plan, popup, popup_plan, text, tmp};
use serde_json::Value;
use std::f64::consts::PI;

/// Lab air (scene `deployment.gas`): R T, ambient, p_R (inflation.pressure), close fraction.
const RT: f64 = 287.05 * 293.15;
const AMBIENT: f64 = 101_325.0;
const P_R: f64 = 60_000.0;
const CLOSE: f64 = 0.99;
/// Sidecar urdf/popup_prototype.toml: radii and free lengths, m.
const LINKS: [(&str, f64, f64); 2] = [("link1", 0.085, 0.6), ("link2", 0.055, 0.6)];

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The time of the first event of `seq` with `action` on `what` (a valve or a link).
fn at(seq: &Value, action: &str, what: &str) -> f64 {
    seq["events"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| {
            e["action"] == action
                && (e["valve"] == what || (e["valve"].is_null() && e["link"] == what))
        })
        .map(|e| f(&e["t"]))
        .unwrap_or_else(|| panic!("no {action} {what} in {seq}"))
}

/// Link `k`'s gauge pressure in the sample at time `t` (events are sampled).
fn pressure_at(seq: &Value, k: usize, t: f64) -> f64 {
    let s = seq["samples"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| (f(&s["t"]) - t).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no sample at t = {t}"));
    f(&s["link_pressure"][k])
}

#[test]
fn shipped_scene_deploys_within_the_tank_and_withdraws() {
    let dir = tmp("deploy", "lab");
    let p = json(&plan("deployment_lab", &dir));
    let d = &p["deployment"];
    let duration = f(&p["duration"]);
    assert_eq!(f(&d["regulator_pressure"]), P_R);
    // links on the line, proximal first, rolled by their parent joints (Fig. 2.3)
    let volumes: Vec<f64> = LINKS.iter().map(|(_, r, l)| PI * r * r * l).collect();
    for (k, ((name, _, _), joint)) in LINKS.iter().zip(["joint2", "joint3"]).enumerate() {
        let l = &d["links"][k];
        assert_eq!(
            (l["link"].as_str(), l["joint"].as_str()),
            (Some(*name), Some(joint))
        );
        assert_eq!(l["valve_in"], format!("V{}in", k + 1));
        assert!((f(&l["volume"]) - volumes[k]).abs() < 1e-12, "{l}");
    }

    // Deployment, distal first, ending when the task starts (t = 0).
    let dep = &d["deployment"];
    assert!(
        f(&dep["start"]) < 0.0 && f(&dep["end"]) == 0.0,
        "{}",
        dep["end"]
    );
    let (v2in, v1in) = (at(dep, "open", "V2in"), at(dep, "open", "V1in"));
    assert!(v2in < v1in, "V2in {v2in} before V1in {v1in}");
    assert!(at(dep, "close", "V2in") <= v1in);
    // each unroll starts when its link reaches motion_start_fraction p_R = 30 kPa
    for (k, link) in [(1, "link2"), (0, "link1")] {
        let t = at(dep, "unroll", link);
        let open = at(dep, "open", &format!("V{}in", k + 1));
        assert!(t > open, "{link}: unroll at {t} after its valve at {open}");
        let p_start = pressure_at(dep, k, t);
        assert!(
            (p_start - 0.5 * P_R).abs() < 1.0,
            "{link} at the unroll: {p_start} Pa"
        );
        // and its valve closes at close_fraction p_R
        let close = at(dep, "close", &format!("V{}in", k + 1));
        assert!((pressure_at(dep, k, close) - CLOSE * P_R).abs() < 1.0);
    }

    // Gas: the ODE's draw against the closed form Σ (p_close + p_amb) V_k / (R T) of
    // beam::gas, per link and in total; the mission (10 cycles) against the tank's gas
    // above the regulator's least tank pressure p_R + p_amb + dropout (100 kPa).
    let per_link: Vec<f64> = volumes
        .iter()
        .map(|v| (CLOSE * P_R + AMBIENT) * v / RT)
        .collect();
    let total: f64 = per_link.iter().sum();
    let g = &d["gas"];
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    assert!(rel(f(&g["deployment"]), total) < 1e-6, "{g} vs {total}");
    assert!(rel(f(&g["closed_form"]), total) < 1e-12);
    for ph in dep["phases"].as_array().unwrap() {
        let k = LINKS.iter().position(|l| ph["link"] == l.0).unwrap();
        assert!(rel(f(&ph["gas_drawn"]), per_link[k]) < 1e-6, "{ph}");
    }
    let usable = (30e6 - (P_R + AMBIENT + 100e3)) * 2e-3 / RT;
    assert!(rel(f(&g["usable"]), usable) < 1e-9, "{g} vs {usable}");
    assert_eq!(g["deployments"], 10);
    assert!(rel(f(&g["mission_drawn"]), 10.0 * total) < 1e-6);
    assert!(rel(f(&g["margin"]), usable - 10.0 * total) < 1e-6);
    assert!(f(&g["mission_drawn"]) < f(&g["usable"]));

    // Withdrawal, distal first, from the end of the task.
    let wd = &d["withdrawal"];
    assert!((f(&wd["start"]) - duration).abs() < 1e-9);
    let (v2out, v1out) = (at(wd, "open", "V2out"), at(wd, "open", "V1out"));
    assert!(v2out < v1out && at(wd, "close", "V2out") <= v1out);
    assert!(at(wd, "close", "V1out") <= f(&wd["end"]));
    assert!(
        rel(f(&wd["gas_vented"]), total) < 1e-6,
        "all the gas leaves"
    );

    // Motions: the quintic's peaks, every checked link within M_w, M_w ∝ p (Wielgosz).
    let motions = d["motions"].as_array().unwrap();
    assert_eq!(motions.len(), 4);
    let (travel, t_m) = (PI / 2.0, 10.0);
    for m in motions {
        assert!(rel(f(&m["peak_velocity"]), 1.875 * travel / t_m) < 1e-12);
        assert!(
            rel(
                f(&m["peak_acceleration"]),
                10.0 / 3f64.sqrt() * travel / (t_m * t_m)
            ) < 1e-12
        );
        for l in m["links"].as_array().unwrap() {
            if l["checked"] == true {
                let r = f(&l["ratio"]);
                assert!(
                    r <= 1.0 && rel(r, f(&l["moment"]) / f(&l["allowed_moment"])) < 1e-12,
                    "{l}"
                );
            }
        }
        if m["kind"] == "unroll" {
            let own = m["links"]
                .as_array()
                .unwrap()
                .iter()
                .find(|l| l["link"] == m["link"])
                .unwrap();
            assert_eq!(
                own["checked"], true,
                "an unrolling link is held to M_w: {m}"
            );
            assert!((f(&own["pressure"]) - 0.5 * P_R).abs() < 1.0);
        }
    }
    let allowed = |seq: &str, moving: &str| {
        motions
            .iter()
            .find(|m| m["sequence"] == seq && m["link"] == moving)
            .and_then(|m| {
                m["links"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .find(|l| l["link"] == "link1")
                    .cloned()
            })
            .map(|l| (f(&l["pressure"]), f(&l["allowed_moment"])))
            .unwrap()
    };
    let (p_half, m_half) = allowed("deployment", "link1");
    let (p_full, m_full) = allowed("withdrawal", "link2");
    assert!(
        rel(m_full / m_half, p_full / p_half) < 1e-9,
        "M_w of link1 linear in p"
    );
}

#[test]
fn plans_are_byte_identical_and_the_hash_covers_the_deployment() {
    let (a, b) = (tmp("deploy", "det-a"), tmp("deploy", "det-b"));
    let (pa, pb) = (plan("deployment_lab", &a), plan("deployment_lab", &b));
    let text_a = std::fs::read_to_string(&pa).unwrap();
    assert_eq!(text_a, std::fs::read_to_string(&pb).unwrap());
    // an edit inside `deployment` is an edit of the plan
    let first = text_a.find("\"gas_drawn\": ").unwrap();
    let mut edited = text_a.clone();
    edited.insert(first + "\"gas_drawn\": ".len(), '1');
    std::fs::write(&pa, edited).unwrap();
    let out = popup(&["verify", pa.to_str().unwrap()]);
    assert!(
        !out.status.success() && text(&out).contains("edited"),
        "{}",
        text(&out)
    );
    // a plan without the object (an older plan) still loads: verify replays it
    let mut v: Value = serde_json::from_str(&text_a).unwrap();
    let m = v.as_object_mut().unwrap();
    m.remove("deployment");
    m.remove("content_sha256");
    std::fs::write(&pb, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let out = popup(&["verify", pb.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out));
}

#[test]
fn a_tank_too_small_fails_naming_the_link_and_the_gas() {
    let dir = tmp("deploy", "tiny");
    let scene = edited_scene(&dir, "deployment_lab", "popup_prototype", |t| {
        t.replace("tank_volume = 2e-3 ", "tank_volume = 1e-4 ")
    });
    let out_dir = dir.join("out");
    let out = popup_plan(&scene, &out_dir);
    let msg = text(&out);
    assert_eq!(out.status.code(), Some(2), "{msg}");
    assert!(!out_dir.join("plan.json").exists(), "nothing written");
    // link 2 (5.7 L) fills from the 1e-4 m^3 tank, link 1 (13.6 L) cannot
    for s in [
        "link `link1`",
        "V1in",
        "kg of gas",
        "usable",
        "`deployment.gas.tank_volume` >=",
    ] {
        assert!(msg.contains(s), "{s:?} in {msg}");
    }
    // the volume it suggests: the mission's 10 inflations over the usable pressure drop
    let total: f64 = LINKS
        .iter()
        .map(|(_, r, l)| (CLOSE * P_R + AMBIENT) * PI * r * r * l / RT)
        .sum();
    let needed = 10.0 * total * RT / (30e6 - (P_R + AMBIENT + 100e3));
    let v: f64 = msg
        .split("`deployment.gas.tank_volume` >= ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no volume in {msg}"));
    assert!(v >= needed && v < needed * 1.002, "{v} vs {needed}");
}

#[test]
fn per_link_pressures_other_than_p_r_are_rejected() {
    let dir = tmp("deploy", "plink");
    let scene = edited_scene(&dir, "deployment_lab", "popup_prototype", |t| {
        t.replace(
            "pressure = 60000.0 ",
            "pressure = 60000.0\npressure_by_link = { link1 = 55000.0 } ",
        )
    });
    let out = popup_plan(&scene, &dir.join("out"));
    let msg = text(&out);
    assert!(!out.status.success(), "{msg}");
    assert!(
        msg.contains("inflation.pressure_by_link.link1") && msg.contains("p_R = 60000"),
        "{msg}"
    );
}

#[test]
fn export_interleaves_the_events_and_verify_passes_the_task() {
    let dir = tmp("deploy", "export");
    let plan_path = plan("deployment_lab", &dir);
    let p = json(&plan_path);
    let n_events = p["deployment"]["deployment"]["events"]
        .as_array()
        .unwrap()
        .len()
        + p["deployment"]["withdrawal"]["events"]
            .as_array()
            .unwrap()
            .len();
    let ok = |args: &[&str]| {
        let out = popup(args);
        assert!(out.status.success(), "{}", text(&out));
    };
    let csv = dir.join("t.csv");
    let js = dir.join("t.json");
    for o in [&csv, &js] {
        ok(&[
            "export",
            plan_path.to_str().unwrap(),
            "--unverified",
            "-o",
            o.to_str().unwrap(),
        ]);
    }
    let text_csv = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text_csv.lines().collect();
    let header = lines.iter().position(|l| l.starts_with("t [s]")).unwrap();
    let events: Vec<(usize, &str)> = lines
        .iter()
        .enumerate()
        .filter(|(_, l)| l.starts_with("# event,") && !l.starts_with("# event,t [s]"))
        .map(|(i, l)| (i, *l))
        .collect();
    assert_eq!(events.len(), n_events);
    // the deployment's events before the columns, the withdrawal's after the last row
    let before = events.iter().filter(|(i, _)| *i < header).count();
    assert_eq!(
        before,
        p["deployment"]["deployment"]["events"]
            .as_array()
            .unwrap()
            .len()
    );
    assert!(events[0].1.contains(",open,V2in,link2,"), "{}", events[0].1);
    assert!(lines.last().unwrap().contains(",close,V1out,link1,"));
    let j = json(&js);
    let ve = j["valve_events"].as_array().unwrap();
    assert_eq!(ve.len(), n_events);
    assert!(ve.windows(2).all(|w| f(&w[0]["t"]) <= f(&w[1]["t"])));
    // popup verify replays the task (not the deployment) at its defaults
    let out = popup(&["verify", plan_path.to_str().unwrap()]);
    assert!(
        out.status.success() && text(&out).contains("PASS"),
        "{}",
        text(&out)
    );
}

#[test]
fn an_unroll_too_fast_for_the_ramping_link_fails_naming_it() {
    let dir = tmp("deploy", "fast");
    // a quarter turn in 0.2 s: peak q̈ = 10/√3 · (π/2) / 0.04 ≈ 227 rad/s²
    let scene = edited_scene(&dir, "deployment_lab", "popup_prototype", |t| {
        t.replace("motion_duration = 10.0 ", "motion_duration = 0.2 ")
    });
    let out_dir = dir.join("out");
    let out = popup_plan(&scene, &out_dir);
    let msg = text(&out);
    assert_eq!(out.status.code(), Some(2), "{msg}");
    assert!(!out_dir.join("plan.json").exists());
    for s in [
        "the unroll of link `link2` by `joint3`",
        "bends link `link2`",
        "30000 Pa",
        "x the",
    ] {
        assert!(msg.contains(s), "{s:?} in {msg}");
    }
    let ratio: f64 = msg
        .split(" N·m, ")
        .nth(1)
        .and_then(|s| s.split(" x the").next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no ratio in {msg}"));
    assert!(ratio > 1.0, "{ratio}");
}
