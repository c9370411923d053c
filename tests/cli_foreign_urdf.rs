//! Robots described elsewhere (issue 14): the UR5, Panda (mimic finger) and Kinova of
//! example-robot-data 6.0.0 (its PyPI wheel, fetched and SHA-256 checked by
//! tests/python/fetch_example_robot_data.py), unedited. No sidecar; their
//! collision meshes are `package://example-robot-data/...` STL (UR5, Panda)
//! and COLLADA (Kinova) files, found in the wheel's ROS 2 prefix layout
//! (`<prefix>/share/example-robot-data`) from the URDF's own folders.

mod common;

use common::{json, popup, root, text};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The extracted descriptions: the `example-robot-data` package folder,
/// fetched once for all the tests of this binary. Regression: on a cold
/// target the tests, running in parallel, each extracted the wheel into the
/// same folder and failed on one another's directories.
fn package() -> PathBuf {
    static PACKAGE: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    PACKAGE.get_or_init(fetch).clone()
}

fn fetch() -> PathBuf {
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let dest = tmp.join("example-robot-data-6.0.0");
    let pkg = dest.join("cmeel.prefix/share/example-robot-data");
    if !pkg
        .join("robots/kinova_description/robots/kinova.urdf")
        .exists()
    {
        let out = Command::new("python3")
            .arg(root().join("tests/python/fetch_example_robot_data.py"))
            .arg(tmp.join("wheels"))
            .arg(&dest)
            .output()
            .expect("python3 runs (CPython 3 with pip is needed for this test)");
        assert!(out.status.success(), "{}", text(&out));
    }
    pkg
}

fn urdf(robot: &str) -> PathBuf {
    let p = package();
    match robot {
        "ur5" => p.join("robots/ur_description/urdf/ur5_robot.urdf"),
        "panda" => p.join("robots/panda_description/urdf/panda.urdf"),
        "kinova" => p.join("robots/kinova_description/robots/kinova.urdf"),
        _ => unreachable!(),
    }
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("foreign-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A scene for `robot` with the given [robot]/[task]/[limits] lines.
fn scene(d: &Path, name: &str, robot: &str, body: &str) -> PathBuf {
    let text = format!(
        "name = \"{name}\"\n[robot]\nurdf = {:?}\n{body}",
        urdf(robot).display().to_string()
    );
    let p = d.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

fn ok(args: &[&str]) -> String {
    let out = popup(args);
    assert!(out.status.success(), "popup {args:?}: {}", text(&out));
    text(&out)
}

#[test]
fn ur5_retimes_without_a_sidecar_once_accelerations_are_given() {
    let d = dir("ur5-retime");
    let wp = d.join("wp.csv");
    // Named columns in another order than the URDF's: matched by name.
    std::fs::write(
        &wp,
        "elbow_joint,shoulder_pan_joint,shoulder_lift_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint\n\
         1.57,0,-1.57,-1.57,-1.57,0\n1.2,0.5,-1.2,-1.3,-1.57,0.3\n",
    )
    .unwrap();
    let u = urdf("ur5");
    let (wp, u) = (wp.to_str().unwrap(), u.to_str().unwrap());
    // A URDF has no acceleration limits: the error says what to give.
    let out = popup(&["retime", wp, "--robot", u]);
    assert!(!out.status.success(), "{}", text(&out));
    let msg = text(&out);
    assert!(
        msg.contains("--amax") && msg.contains("shoulder_pan_joint"),
        "{msg}"
    );
    let plan = d.join("plan.json");
    let p = plan.to_str().unwrap();
    let log = ok(&["retime", wp, "--robot", u, "--amax", "2", "-o", p]);
    assert!(log.contains("no inflatable links"), "{log}");
    let file = json(&plan);
    // The EE defaults to the chain's last moving link (UR5 has no `ee`;
    // ee_link and tool0 both hang below wrist_3_link).
    assert_eq!(file["ee_frame"], "wrist_3_link");
    assert!(file["inputs"].get("sidecar").is_none());
    // The columns were mapped by name: the first sample is the first row
    // in URDF order, the rated torque is the URDF effort (150 N·m).
    let q0: Vec<f64> = serde_json::from_value(file["samples"][0]["q"].clone()).unwrap();
    assert_eq!(q0, vec![0.0, -1.57, 1.57, -1.57, -1.57, 0.0]);
    let d1 = file["duration"].as_f64().unwrap();
    assert!(d1 > 0.3 && d1 < 3.0, "{d1} s");
    // Regression: `popup verify` failed this plan at its defaults on
    // numerics alone (±2.4 mm, 6.9 % of the EE tolerance, after two
    // halvings of the step; the stiff servo of a light rigid arm needs a
    // third). It passes now, converged.
    let report = d.join("verify");
    let log = ok(&["verify", p, "-o", report.to_str().unwrap(), "--json"]);
    let r: serde_json::Value = serde_json::from_str(&log).expect("verify --json");
    let r = if r.is_array() { r[0].clone() } else { r };
    assert_eq!(r["verdict"], "pass", "{log}");
    assert_eq!(r["numerical"]["converged"], true, "{log}");
    assert!(
        r["numerical"]["refinements"].as_u64().unwrap() <= 3,
        "{log}"
    );
    // --ee-frame names another frame; a payload there changes the torques.
    let plan2 = d.join("tool0.json");
    ok(&[
        "retime",
        wp,
        "--robot",
        u,
        "--amax",
        "2",
        "--ee-frame",
        "tool0",
        "--payload",
        "3",
        "-o",
        plan2.to_str().unwrap(),
    ]);
    assert_eq!(json(&plan2)["ee_frame"], "tool0");
    let out = popup(&[
        "retime",
        wp,
        "--robot",
        u,
        "--amax",
        "2",
        "--ee-frame",
        "flange",
    ]);
    assert!(text(&out).contains("flange"), "{}", text(&out));
}

#[test]
fn ur5_and_kinova_plan_with_their_package_meshes_stl_and_collada() {
    let d = dir("plan");
    // UR5: a Cartesian reach with tool0 as the EE, among its STL hulls.
    let ur5 = scene(
        &d,
        "ur5_reach",
        "ur5",
        "ee_frame = \"tool0\"\n[environment]\ngravity = [0.0, 0.0, -9.81]\n\
         [limits.joint]\nacceleration = 3.0\n\
         [task]\nq0 = [0.0, -1.57, 1.57, -1.57, -1.57, 0.0]\n\
         [task.goal]\ntype = \"position\"\nxyz = [0.3, 0.3, 0.5]\nframe = \"base\"\n\
         [planner]\nclearance = 0.005\n",
    );
    let out = d.join("ur5");
    let log = ok(&["plan", ur5.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(
        log.contains("no inflatable links") && !log.contains("thesis law"),
        "{log}"
    );
    let plan = json(&out.join("plan.json"));
    assert_eq!(plan["ee_frame"], "tool0");
    let last = plan["samples"].as_array().unwrap().last().unwrap().clone();
    let p: Vec<f64> = serde_json::from_value(last["ee"]["position"].clone()).unwrap();
    let miss = ((p[0] - 0.3).powi(2) + (p[1] - 0.3).powi(2) + (p[2] - 0.5).powi(2)).sqrt();
    assert!(miss < 1e-3, "EE ends {miss} m from the goal");
    // The clearance is between mesh hulls (the base's STL is not a box).
    let clearance = &plan["margins"]["min_clearance"];
    assert!(
        clearance["at"].as_str().unwrap().contains("forearm_link"),
        "{clearance}"
    );
    // Kinova: a joint path; its collision meshes are COLLADA.
    let kinova = scene(
        &d,
        "kinova_reach",
        "kinova",
        "[environment]\ngravity = [0.0, 0.0, -9.81]\n[limits.joint]\nacceleration = 2.0\n\
         [task]\nq0 = [0.0, 2.9, 1.3, 4.2, 1.4, 0.0]\n\
         [task.goal]\ntype = \"joint_path\"\nwaypoints = [[0.5, 3.2, 1.6, 4.0, 1.6, 0.3]]\n\
         [planner]\nclearance = 0.002\n",
    );
    let out = d.join("kinova");
    ok(&[
        "plan",
        kinova.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    let plan = json(&out.join("plan.json"));
    let c = plan["margins"]["min_clearance"]["value"].as_f64().unwrap();
    assert!(c > 0.002 && c < 0.2, "{c} m");
    // A mesh that is not there names the URI and where it was looked for.
    let text_in = std::fs::read_to_string(&kinova).unwrap();
    let broken = d.join("kinova_copy.urdf");
    let urdf_text = std::fs::read_to_string(urdf("kinova"))
        .unwrap()
        .replace("package://example-robot-data/", "package://missing-pkg/");
    std::fs::write(&broken, urdf_text).unwrap();
    let s2 = d.join("broken.toml");
    std::fs::write(
        &s2,
        text_in.replace(
            &format!("{:?}", urdf("kinova").display().to_string()),
            &format!("{:?}", broken.display().to_string()),
        ),
    )
    .unwrap();
    let out = popup(&[
        "plan",
        s2.to_str().unwrap(),
        "-o",
        d.join("x").to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let msg = text(&out);
    assert!(
        msg.contains("missing-pkg") && msg.contains("AMENT_PREFIX_PATH"),
        "{msg}"
    );
    assert!(!d.join("x").exists(), "no partial output");
}

#[test]
fn messages_for_the_inflatable_arm_do_not_appear_for_a_rigid_one() {
    let u = urdf("kinova");
    let out = popup(&[
        "size",
        "--robot",
        u.to_str().unwrap(),
        "--link",
        "j2s6s200_link_2",
    ]);
    assert!(!out.status.success());
    let msg = text(&out);
    assert!(msg.contains("no inflatable links"), "{msg}");
}

#[test]
fn sidecar_init_writes_a_template_that_loads_and_never_overwrites() {
    let d = dir("sidecar");
    let u = d.join("ur5.urdf");
    std::fs::copy(urdf("ur5"), &u).unwrap();
    let us = u.to_str().unwrap();
    let log = ok(&["sidecar", "init", us]);
    assert!(log.contains("ur5.toml"), "{log}");
    let toml = std::fs::read_to_string(d.join("ur5.toml")).unwrap();
    assert!(
        toml.contains("name = \"shoulder_pan_joint\"") && toml.contains("rated_torque = 150.0")
    );
    assert!(toml.contains("# [[inflatable]]") && toml.contains("urdf/SIDECAR.md"));
    // The robot loads with it: a retime uses it (accelerations still to give).
    let wp = d.join("wp.csv");
    std::fs::write(
        &wp,
        "0,-1.57,1.57,-1.57,-1.57,0\n0.5,-1.2,1.2,-1.3,-1.57,0.3\n",
    )
    .unwrap();
    ok(&["retime", wp.to_str().unwrap(), "--robot", us, "--amax", "2"]);
    // A second init refuses; --force replaces.
    let out = popup(&["sidecar", "init", us]);
    assert!(!out.status.success() && text(&out).contains("--force"));
    ok(&["sidecar", "init", us, "--force"]);
}

#[test]
fn panda_with_its_mimic_finger_plans_and_names_its_two_tips() {
    let d = dir("panda");
    let panda = scene(
        &d,
        "panda_reach",
        "panda",
        "ee_frame = \"panda_hand_tcp\"\n[environment]\ngravity = [0.0, 0.0, -9.81]\n\
         [limits.joint]\nacceleration = 2.0\n\
         [task]\nq0 = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785, 0.03]\n\
         [task.goal]\ntype = \"position\"\nxyz = [0.45, 0.2, 0.45]\nframe = \"base\"\n\
         [planner]\nclearance = 0.005\n",
    );
    let out = d.join("out");
    ok(&["plan", panda.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let plan = json(&out.join("plan.json"));
    // Seven arm joints and one finger: the mimic finger has no coordinate.
    let names: Vec<String> = serde_json::from_value(plan["joint_names"].clone()).unwrap();
    assert_eq!(names.len(), 8, "{names:?}");
    assert!(names.contains(&"panda_finger_joint1".to_string()));
    assert!(!names.contains(&"panda_finger_joint2".to_string()));
    let last = plan["samples"].as_array().unwrap().last().unwrap().clone();
    let p: Vec<f64> = serde_json::from_value(last["ee"]["position"].clone()).unwrap();
    let miss = ((p[0] - 0.45).powi(2) + (p[1] - 0.2).powi(2) + (p[2] - 0.45).powi(2)).sqrt();
    assert!(miss < 1e-3, "EE ends {miss} m from the goal");
    // Without a named EE the two fingers are the chain's tips: say so.
    let wp = d.join("wp.csv");
    std::fs::write(
        &wp,
        "0,-0.785,0,-2.356,0,1.571,0.785,0.03\n0.3,-0.6,0,-2.2,0,1.6,0.785,0.03\n",
    )
    .unwrap();
    let u = urdf("panda");
    let out = popup(&[
        "retime",
        wp.to_str().unwrap(),
        "--robot",
        u.to_str().unwrap(),
        "--amax",
        "2",
    ]);
    let msg = text(&out);
    assert!(!out.status.success(), "{msg}");
    assert!(
        msg.contains("panda_leftfinger") && msg.contains("panda_rightfinger"),
        "{msg}"
    );
    ok(&[
        "retime",
        wp.to_str().unwrap(),
        "--robot",
        u.to_str().unwrap(),
        "--amax",
        "2",
        "--ee-frame",
        "panda_hand_tcp",
    ]);
}
