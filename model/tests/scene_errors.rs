//! Bad scene files are rejected with errors naming the file, the key and the range.

use std::path::{Path, PathBuf};

use popup_model::scene::{Scene, SceneError, ShapeSpec};

const MINIMAL: &str = r#"
name = "t"
[robot]
urdf = "../urdf/r.urdf"
[environment]
gravity = [0.0, 0.0, -9.81]
[inflation]
pressure = 50000.0
[task]
q0 = [0.0, 0.5]
[task.goal]
type = "position"
xyz = [0.5, 0.0, 0.5]
"#;

fn file() -> PathBuf {
    PathBuf::from("/somewhere/scenes/test_scene.toml")
}

fn parse(text: &str) -> Result<Scene, SceneError> {
    Scene::parse(text, &file())
}

/// Replace `from` in MINIMAL by `to` (panics if absent, so the test cannot silently pass).
fn edit(from: &str, to: &str) -> String {
    assert!(MINIMAL.contains(from), "{from}");
    MINIMAL.replacen(from, to, 1)
}

/// The single validation issue of `text`: (key, expected).
fn single_issue(text: &str) -> (String, String, String) {
    match parse(text) {
        Err(e @ SceneError::Invalid { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("test_scene.toml"), "file missing from: {msg}");
            let issues = e.issues();
            assert_eq!(issues.len(), 1, "{msg}");
            assert!(msg.contains(&issues[0].key), "{msg}");
            (
                issues[0].key.clone(),
                issues[0].expected.clone(),
                issues[0].found.clone(),
            )
        }
        other => panic!("expected an Invalid error, got {other:?}"),
    }
}

#[test]
fn minimal_scene_parses_with_defaults_and_resolves_relative_urdf() {
    let s = parse(MINIMAL).expect("minimal scene");
    assert_eq!(s.robot.urdf, Path::new("/somewhere/scenes/../urdf/r.urdf"));
    assert_eq!(
        s.robot.sidecar(),
        Path::new("/somewhere/scenes/../urdf/r.toml")
    );
    assert_eq!(s.robot.ee_frame, None);
    assert_eq!(s.wrinkling.safety_factor, 1.0);
    assert_eq!(s.planner.grid, 200);
    assert!(s.bodies.is_empty() && s.payload.is_none());
}

#[test]
fn unknown_key_names_key_path_and_line() {
    let text = edit("[inflation]\n", "[inflation]\npresure = 1.0\n");
    match parse(&text) {
        Err(SceneError::Parse {
            line, key, message, ..
        }) => {
            assert_eq!(line, 8, "{message}");
            assert_eq!(key, "inflation.presure");
            assert!(message.contains("unknown field `presure`"), "{message}");
            assert!(
                message.contains("pressure"),
                "expected keys listed: {message}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn unknown_formulation_lists_the_names() {
    let text = format!("{MINIMAL}[wrinkling]\nformulation = \"bernoulli\"\n");
    let err = parse(&text).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("test_scene.toml:"), "{msg}");
    assert!(msg.contains("wrinkling.formulation"), "{msg}");
    assert!(msg.contains("wielgosz") && msg.contains("veldman"), "{msg}");
}

#[test]
fn unknown_solver_and_shape_type_are_parse_errors() {
    let text = format!("{MINIMAL}[planner]\nsolver = \"lp\"\n");
    assert!(matches!(parse(&text), Err(SceneError::Parse { .. })));
    let text = format!(
        "{MINIMAL}[[body]]\nname = \"b\"\nrole = \"obstacle\"\nshape = {{ type = \"cone\", radius = 1.0 }}\n"
    );
    let msg = parse(&text).unwrap_err().to_string();
    assert!(msg.contains("cone") && msg.contains("capsule"), "{msg}");
}

#[test]
fn extra_field_in_a_shape_is_rejected() {
    let text = format!(
        "{MINIMAL}[[body]]\nname = \"b\"\nrole = \"obstacle\"\nshape = {{ type = \"sphere\", radius = 1.0, height = 2.0 }}\n"
    );
    let msg = parse(&text).unwrap_err().to_string();
    assert!(msg.contains("height"), "{msg}");
}

#[test]
fn non_positive_pressure_is_invalid() {
    let (key, expected, found) = single_issue(&edit("pressure = 50000.0", "pressure = 0.0"));
    assert_eq!(key, "inflation.pressure");
    assert!(
        expected.contains("> 0") && expected.contains("Pa"),
        "{expected}"
    );
    assert_eq!(found, "0");
    let text = edit(
        "[inflation]\n",
        "[inflation]\npressure_by_link = { link1 = -5.0 }\n",
    );
    assert_eq!(single_issue(&text).0, "inflation.pressure_by_link.link1");
}

#[test]
fn negative_grasp_hold_is_invalid_and_the_hold_defaults_to_one_second() {
    let text = format!("{MINIMAL}[task.tolerance]\nhold = -0.5\n");
    let (key, expected, found) = single_issue(&text);
    assert_eq!(key, "task.tolerance.hold");
    assert!(
        expected.contains(">= 0") && expected.contains('s'),
        "{expected}"
    );
    assert_eq!(found, "-0.5");
    let scene = parse(MINIMAL).expect("minimal scene");
    assert_eq!(scene.task.tolerance.hold, 1.0);
}

#[test]
fn safety_factor_below_one_is_invalid() {
    let text = format!("{MINIMAL}[wrinkling]\nsafety_factor = 0.5\n");
    let (key, expected, _) = single_issue(&text);
    assert_eq!(key, "wrinkling.safety_factor");
    assert!(expected.contains(">= 1"), "{expected}");
}

#[test]
fn planner_ranges_are_checked() {
    for (line, key, range) in [
        ("grid = 1", "planner.grid", "in [2, 20000]"),
        // issue 13: a grid of 1e5 planned for more than 20 s, 1e6 ran out of memory.
        ("grid = 100000", "planner.grid", "in [2, 20000]"),
        ("rate = 0.0", "planner.rate", "> 0"),
        ("clearance = -0.01", "planner.clearance", "in [0, 10]"),
        ("clearance = 1e308", "planner.clearance", "in [0, 10]"),
        (
            "max_iterations = 0",
            "planner.max_iterations",
            "in [1, 1000000]",
        ),
        (
            "max_iterations = 9223372036854775807",
            "planner.max_iterations",
            "in [1, 1000000]",
        ),
        ("rrt_step = -1.0", "planner.rrt_step", "> 0"),
        ("rrt_step = 1e-300", "planner.rrt_step", "[1e-4, 10]"),
    ] {
        let text = format!("{MINIMAL}[planner]\n{line}\n");
        let (k, expected, _) = single_issue(&text);
        assert_eq!(k, key);
        assert!(expected.contains(range), "{key}: {expected}");
    }
}

#[test]
fn ee_limits_must_be_positive_and_finite() {
    for (line, key) in [
        ("v0 = -0.1", "limits.ee.v0"),
        ("a0 = nan", "limits.ee.a0"),
        ("omega0 = inf", "limits.ee.omega0"),
        ("alpha0 = 0.0", "limits.ee.alpha0"),
    ] {
        let text = format!("{MINIMAL}[limits.ee]\n{line}\n");
        let (k, expected, _) = single_issue(&text);
        assert_eq!(k, key);
        assert!(expected.contains("finite number > 0"), "{expected}");
    }
}

#[test]
fn payload_mass_and_inertia_are_checked() {
    let text = format!("{MINIMAL}[payload]\nmass = 0.0\n");
    assert_eq!(single_issue(&text).0, "payload.mass");
    // principal moments (1, 1, 3) violate the triangle inequality
    let text =
        format!("{MINIMAL}[payload]\nmass = 1.0\ninertia = [1.0, 1.0, 3.0, 0.0, 0.0, 0.0]\n");
    let (k, expected, _) = single_issue(&text);
    assert_eq!(k, "payload.inertia");
    assert!(
        expected.contains("triangle") || expected.contains("sum"),
        "{expected}"
    );
    // an off-diagonal term too large makes it indefinite
    let text =
        format!("{MINIMAL}[payload]\nmass = 1.0\ninertia = [1.0, 1.0, 1.0, 2.0, 0.0, 0.0]\n");
    assert_eq!(single_issue(&text).0, "payload.inertia");
    let text = format!("{MINIMAL}[payload]\nmass = 1.0\ncarried_bodies = [\"ghost\"]\n");
    assert_eq!(single_issue(&text).0, "payload.carried_bodies[0]");
}

#[test]
fn body_shape_values_have_indexed_key_paths() {
    let text = format!(
        "{MINIMAL}[[body]]\nname = \"a\"\nrole = \"obstacle\"\nshape = {{ type = \"sphere\", radius = 0.1 }}\n\
         [[body]]\nname = \"b\"\nrole = \"obstacle\"\npose = {{ xyz = [1.0, 0.0, 0.0] }}\nshape = {{ type = \"cylinder\", radius = -0.1, length = 1.0 }}\n"
    );
    let (k, expected, _) = single_issue(&text);
    assert_eq!(k, "body[1].shape.radius");
    assert!(expected.contains("> 0") && expected.contains('m'));
    let text = format!(
        "{MINIMAL}[[body]]\nname = \"a\"\nrole = \"obstacle\"\nshape = {{ type = \"box\", size = [1.0, 0.0, 1.0] }}\n"
    );
    assert_eq!(single_issue(&text).0, "body[0].shape.size[1]");
    let text = format!(
        "{MINIMAL}[[body]]\nname = \"a\"\nrole = \"obstacle\"\npose = {{ rpy = [0.0, nan, 0.0] }}\nshape = {{ type = \"sphere\", radius = 1.0 }}\n"
    );
    assert_eq!(single_issue(&text).0, "body[0].pose.rpy");
}

#[test]
fn duplicate_body_names_and_bad_references_are_invalid() {
    let body = "[[body]]\nname = \"a\"\nrole = \"obstacle\"\nshape = { type = \"sphere\", radius = 0.1 }\n";
    let text = format!("{MINIMAL}{body}{body}");
    assert_eq!(single_issue(&text).0, "body[1].name");
    let text = edit("[robot]\n", "[robot]\nmounted_on = \"table\"\n");
    assert_eq!(single_issue(&text).0, "robot.mounted_on");
}

#[test]
fn grasp_goal_needs_a_handle_body() {
    let goal = "[task.goal]\ntype = \"position\"\nxyz = [0.5, 0.0, 0.5]\n";
    let text = edit(
        goal,
        "[task.goal]\ntype = \"grasp\"\nhandle = \"a\"\nstandoff = 0.3\n",
    );
    let body =
        "[[body]]\nname = \"a\"\nrole = \"debris\"\nshape = { type = \"sphere\", radius = 0.1 }\n";
    // not a handle
    let (k, expected, _) = single_issue(&format!("{text}{body}"));
    assert_eq!(k, "task.goal.handle");
    assert!(expected.contains("handle"));
    // no body at all
    assert_eq!(single_issue(&text).0, "task.goal.handle");
    // with a handle it parses
    let ok = format!("{text}{}", body.replace("debris", "handle"));
    assert!(parse(&ok).is_ok());
}

/// `task.goal.camera.margin`: 5° by default, in [0, min(fov_x, fov_y)/2).
#[test]
fn camera_margin_defaults_to_5_deg_and_is_below_half_the_smaller_fov() {
    use popup_model::scene::{Goal, DEFAULT_CAMERA_MARGIN};
    let goal = "[task.goal]\ntype = \"position\"\nxyz = [0.5, 0.0, 0.5]\n";
    let body =
        "[[body]]\nname = \"a\"\nrole = \"handle\"\nshape = { type = \"sphere\", radius = 0.1 }\n";
    let with_camera = |cam: &str| {
        let text = edit(
            goal,
            &format!("[task.goal]\ntype = \"grasp\"\nhandle = \"a\"\nstandoff = 0.3\ncamera = {{ {cam} }}\n"),
        );
        format!("{text}{body}")
    };
    // fov_y = 0.4 rad: half the smaller fov is 0.2 rad
    let s = parse(&with_camera("fov_x = 1.0, fov_y = 0.4, max_range = 3.0")).unwrap();
    let Goal::Grasp {
        camera: Some(cam), ..
    } = &s.task.goal
    else {
        panic!("camera expected")
    };
    assert!((cam.margin - 0.0872664626).abs() < 1e-10 && cam.margin == DEFAULT_CAMERA_MARGIN);
    assert_eq!(cam.frame, "camera");
    assert!(parse(&with_camera(
        "fov_x = 1.0, fov_y = 0.4, max_range = 3.0, margin = 0.0"
    ))
    .is_ok());
    assert!(parse(&with_camera(
        "fov_x = 1.0, fov_y = 0.4, max_range = 3.0, margin = 0.199"
    ))
    .is_ok());
    for bad in ["0.2", "0.25", "-0.01", "nan"] {
        let (k, expected, found) = single_issue(&with_camera(&format!(
            "fov_x = 1.0, fov_y = 0.4, max_range = 3.0, margin = {bad}"
        )));
        assert_eq!(k, "task.goal.camera.margin", "{bad}");
        if bad != "nan" {
            assert_eq!(found.parse::<f64>().unwrap(), bad.parse::<f64>().unwrap());
        }
        if bad != "-0.01" && bad != "nan" {
            assert!(
                expected.contains("[0, 0.2)") && expected.contains("smaller field of view"),
                "{expected}"
            );
        }
    }
    // 2° fields of view leave no room for the default 5° margin
    let (k, expected, _) = single_issue(&with_camera(
        "fov_x = 0.035, fov_y = 0.035, max_range = 3.0",
    ));
    assert_eq!(k, "task.goal.camera.margin");
    assert!(expected.contains("1.003°"), "{expected}");
}

#[test]
fn joint_path_waypoints_must_match_q0_length() {
    let goal = "[task.goal]\ntype = \"position\"\nxyz = [0.5, 0.0, 0.5]\n";
    let text = edit(
        goal,
        "[task.goal]\ntype = \"joint_path\"\nwaypoints = [[0.1, 0.2], [0.3, 0.4, 0.5]]\n",
    );
    let (k, expected, _) = single_issue(&text);
    assert_eq!(k, "task.goal.waypoints[1]");
    assert!(expected.contains("2 values"), "{expected}");
}

#[test]
fn cartesian_waypoints_all_or_none_with_orientation() {
    let goal = "[task.goal]\ntype = \"position\"\nxyz = [0.5, 0.0, 0.5]\n";
    let ok = edit(
        goal,
        "[task.goal]\ntype = \"cartesian_waypoints\"\nwaypoints = [{ xyz = [0.5, 0.0, 0.5] }, { xyz = [0.6, 0.0, 0.5] }]\n",
    );
    assert!(parse(&ok).is_ok());
    let mixed = edit(
        goal,
        "[task.goal]\ntype = \"cartesian_waypoints\"\nwaypoints = [{ xyz = [0.5, 0.0, 0.5], rpy = [0.0, 0.0, 0.0] }, { xyz = [0.6, 0.0, 0.5] }]\n",
    );
    assert_eq!(single_issue(&mixed).0, "task.goal.waypoints");
}

#[test]
fn several_issues_are_all_reported() {
    let text = edit("pressure = 50000.0", "pressure = -1.0")
        .replace("gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, 0.0, -98.1]");
    let err = parse(&text).unwrap_err();
    let keys: Vec<&str> = err.issues().iter().map(|i| i.key.as_str()).collect();
    assert_eq!(keys, ["environment.gravity", "inflation.pressure"]);
}

#[test]
fn missing_file_is_an_io_error_naming_it() {
    let err = Scene::load("/nonexistent/dir/none.toml").unwrap_err();
    assert!(matches!(err, SceneError::Io { .. }));
    assert!(err.to_string().contains("/nonexistent/dir/none.toml"));
}

#[test]
fn mesh_obj_resolves_relative_to_the_scene_and_must_exist() {
    let dir = std::env::temp_dir().join(format!("popup_scene_mesh_{}", std::process::id()));
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::write(
        dir.join("meshes/rock.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n",
    )
    .unwrap();
    let body = "[[body]]\nname = \"rock\"\nrole = \"obstacle\"\nshape = { type = \"mesh\", obj = \"meshes/rock.obj\" }\n";
    let path = dir.join("s.toml");
    std::fs::write(&path, format!("{MINIMAL}{body}")).unwrap();
    let s = Scene::load(&path).expect("mesh scene");
    match &s.bodies[0].shape {
        ShapeSpec::Mesh { obj, scale } => {
            assert_eq!(obj, &dir.join("meshes/rock.obj"));
            assert_eq!(*scale, [1.0; 3]);
        }
        other => panic!("{other:?}"),
    }
    std::fs::write(
        &path,
        format!("{MINIMAL}{}", body.replace("rock.obj", "gone.obj")),
    )
    .unwrap();
    let err = Scene::load(&path).unwrap_err();
    assert_eq!(err.issues()[0].key, "body[0].shape.obj");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn task_servo_laws_must_be_positive_and_finite() {
    for (line, key) in [
        ("v0 = -0.1\na0 = 0.001", "task.servo.v0"),
        ("v0 = 0.01\na0 = nan", "task.servo.a0"),
        ("v0 = 0.01\na0 = 0.001\nomega0 = inf", "task.servo.omega0"),
        ("v0 = 0.01\na0 = 0.001\nalpha0 = 0.0", "task.servo.alpha0"),
        ("v0 = 0.01\na0 = 0.001\ngain = -1.0", "task.servo.gain"),
    ] {
        let text = format!("{MINIMAL}[task.servo]\n{line}\n");
        let (k, expected, _) = single_issue(&text);
        assert_eq!(k, key);
        assert!(expected.contains("finite number > 0"), "{expected}");
    }
    // v0 and a0 are required: the laws need both.
    let err = parse(&format!("{MINIMAL}[task.servo]\nv0 = 0.01\n"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("a0"), "{err}");
}

#[test]
fn error_messages_read_well() {
    let text = format!("{MINIMAL}[limits.ee]\nv0 = -0.1\n[planner]\ngrid = 1\n");
    let msg = parse(&text).unwrap_err().to_string();
    assert_eq!(
        msg,
        "/somewhere/scenes/test_scene.toml: 2 invalid value(s):\n  \
         key `limits.ee.v0` = -0.1: expected a finite number > 0 (m/s)\n  \
         key `planner.grid` = 1: expected an integer in [2, 20000]"
    );
    let text = format!("{MINIMAL}[limits.ee]\nv0 = \"fast\"\n");
    let msg = parse(&text).unwrap_err().to_string();
    assert!(
        msg.starts_with("/somewhere/scenes/test_scene.toml:15:6: key `limits.ee.v0`:"),
        "{msg}"
    );
}

/// MINIMAL mounted on a spacecraft bus with the given extra body lines.
fn on_bus(body_keys: &str) -> String {
    let text = edit("[robot]\n", "[robot]\nmounted_on = \"bus\"\n");
    format!(
        "{text}[[body]]\nname = \"bus\"\nrole = \"spacecraft_bus\"\n\
         shape = {{ type = \"box\", size = [2.0, 2.0, 2.0] }}\n{body_keys}"
    )
}

const BUS_KEYS: &str = "mass = 1500.0\ninertia = [1000.0, 1000.0, 1000.0, 0.0, 0.0, 0.0]\n\
[body.station_keeping]\nthruster_force = 44.0\nthruster_torque = 44.0\nbandwidth = 0.1\n\
thruster_lag = 0.05\nposition_tolerance = 0.1\nattitude_tolerance = 0.0349\n";

#[test]
fn mounted_bus_keys_load_and_resolve() {
    let s = parse(&on_bus(BUS_KEYS)).expect("bus scene");
    let bus = s.bus().expect("mounted bus");
    assert_eq!(bus.name, "bus");
    assert_eq!(bus.mass, 1500.0);
    assert_eq!(bus.inertia[(1, 1)], 1000.0);
    assert_eq!(bus.com, nalgebra::Vector3::zeros());
    assert_eq!(bus.station_keeping.thruster_lag, 0.05);
    assert!((bus.station_keeping.omega() - 0.2 * std::f64::consts::PI).abs() < 1e-12);
    // a fixed base has no bus
    assert!(parse(MINIMAL).unwrap().bus().is_none());
}

#[test]
fn mounted_bus_requires_mass_inertia_and_station_keeping() {
    let err = parse(&on_bus("")).unwrap_err();
    let keys: Vec<&str> = err.issues().iter().map(|i| i.key.as_str()).collect();
    assert_eq!(
        keys,
        ["body[0].mass", "body[0].inertia", "body[0].station_keeping"],
        "{err}"
    );
    let msg = err.to_string();
    assert!(
        msg.contains("test_scene.toml") && msg.contains("missing"),
        "{msg}"
    );
    assert!(
        msg.contains("kg > 0") && msg.contains("thruster_force N"),
        "{msg}"
    );
    // an unmounted bus (another spacecraft as an obstacle) needs none of them
    let text = format!(
        "{MINIMAL}[[body]]\nname = \"other\"\nrole = \"spacecraft_bus\"\n\
         shape = {{ type = \"box\", size = [2.0, 2.0, 2.0] }}\n"
    );
    assert!(parse(&text).unwrap().bus().is_none());
}

#[test]
fn bus_values_are_range_checked_with_units() {
    for (from, to, key, expect) in [
        ("mass = 1500.0", "mass = -1.0", "body[0].mass", "> 0 (kg)"),
        (
            "inertia = [1000.0, 1000.0, 1000.0, 0.0, 0.0, 0.0]",
            "inertia = [1000.0, 1000.0, 3000.0, 0.0, 0.0, 0.0]",
            "body[0].inertia",
            "physical inertia",
        ),
        (
            "inertia = [1000.0, 1000.0, 1000.0, 0.0, 0.0, 0.0]",
            "inertia = [0.0, 1000.0, 1000.0, 0.0, 0.0, 0.0]",
            "body[0].inertia",
            "principal moments > 0",
        ),
        (
            "thruster_force = 44.0",
            "thruster_force = 0.0",
            "body[0].station_keeping.thruster_force",
            "> 0 (N)",
        ),
        (
            "thruster_torque = 44.0",
            "thruster_torque = inf",
            "body[0].station_keeping.thruster_torque",
            "> 0 (N*m)",
        ),
        (
            "bandwidth = 0.1",
            "bandwidth = 0.0",
            "body[0].station_keeping.bandwidth",
            "> 0 (Hz)",
        ),
        (
            "thruster_lag = 0.05",
            "thruster_lag = 4.0",
            "body[0].station_keeping.thruster_lag",
            "1/(pi*bandwidth) = 3.1831 s",
        ),
        (
            "position_tolerance = 0.1",
            "position_tolerance = 0.0",
            "body[0].station_keeping.position_tolerance",
            "> 0 (m)",
        ),
        (
            "attitude_tolerance = 0.0349",
            "attitude_tolerance = 4.0",
            "body[0].station_keeping.attitude_tolerance",
            "(0, 3.14",
        ),
    ] {
        assert!(BUS_KEYS.contains(from), "{from}");
        let (k, expected, _) = single_issue(&on_bus(&BUS_KEYS.replacen(from, to, 1)));
        assert_eq!(k, key);
        assert!(expected.contains(expect), "{key}: {expected}");
    }
}

#[test]
fn bus_keys_on_another_body_and_incomplete_station_keeping_are_rejected() {
    let text = format!(
        "{MINIMAL}[[body]]\nname = \"rock\"\nrole = \"debris\"\n\
         shape = {{ type = \"sphere\", radius = 0.5 }}\nmass = 10.0\n"
    );
    let (k, expected, _) = single_issue(&text);
    assert_eq!(k, "body[0].mass");
    assert!(expected.contains("spacecraft_bus"), "{expected}");
    // a station-keeping table without its lag: a parse error naming the table
    let text = on_bus(&BUS_KEYS.replacen("thruster_lag = 0.05\n", "", 1));
    match parse(&text) {
        Err(SceneError::Parse { key, message, .. }) => {
            assert!(key.contains("station_keeping"), "{key}: {message}");
            assert!(message.contains("thruster_lag"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

/// issue 13: positions beyond 1 km (a goal at 8e7 m made the Cartesian path
/// allocate 4 GiB of steps) and degenerate body shapes (parry's EPA panicked
/// on them) are refused at load with their key.
#[test]
fn far_positions_and_degenerate_shapes_are_rejected() {
    let far_goal = MINIMAL.replace("xyz = [0.5, 0.0, 0.5]", "xyz = [-8e7, 0.0, 0.5]");
    let (key, expected, _) = single_issue(&far_goal);
    assert_eq!(key, "task.goal.xyz");
    assert!(expected.contains("[-1000, 1000] (m)"), "{expected}");
    for (shape, key) in [
        (
            r#"{ type = "box", size = [0.1, 1e-300, 0.1] }"#,
            "body[0].shape.size[1]",
        ),
        (
            r#"{ type = "box", size = [0.1, 0.1, 1e308] }"#,
            "body[0].shape.size[2]",
        ),
        (
            r#"{ type = "sphere", radius = 5e-324 }"#,
            "body[0].shape.radius",
        ),
        (
            r#"{ type = "cylinder", radius = 0.1, length = 1e-9 }"#,
            "body[0].shape.length",
        ),
        (
            r#"{ type = "capsule", radius = 1e9, length = 0.0 }"#,
            "body[0].shape.radius",
        ),
    ] {
        let text = format!(
            "{MINIMAL}[[body]]\nname = \"b\"\nrole = \"obstacle\"\npose = {{ xyz = [1.0, 0.0, 0.0] }}\nshape = {shape}\n"
        );
        let (k, expected, _) = single_issue(&text);
        assert_eq!(k, key, "{shape}");
        assert!(expected.contains("[1e-4, 1000] (m)"), "{shape}: {expected}");
    }
    let text = format!(
        "{MINIMAL}[[body]]\nname = \"b\"\nrole = \"obstacle\"\npose = {{ xyz = [1.0, 9.2e18, 0.0] }}\nshape = {{ type = \"sphere\", radius = 0.1 }}\n"
    );
    let (k, _, _) = single_issue(&text);
    assert_eq!(k, "body[0].pose.xyz");
}
