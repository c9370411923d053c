//! End-to-end: the end-of-plan camera check of `popup plan` (issue #6, pinhole model of
//! thesis Sec. 4.3.2). The shipped debris capture ends where the EE camera sees the
//! handle with the 5° margin; the recorded margin is recomputed here from the robot
//! file and the plan's last sample. A copy of the scene with a 2° camera is refused
//! like any infeasible plan: exit 2, the key named, nothing written.

mod common;

use std::path::{Path, PathBuf};

use common::{edited_scene, json, popup_plan, root};
use nalgebra::{Point3, Vector3};
use popup_model::camera::Pinhole;
use popup_model::kinematics::{forward_kinematics, frame_pose};
use popup_model::planfile::PlanFile;
use popup_model::robot::{load_robot, Data};
use popup_model::scene::{Goal, Scene, ShapeSpec, DEFAULT_CAMERA_MARGIN};

fn tmp(name: &str) -> PathBuf {
    common::tmp("cli-plan-camera", name)
}

/// A copy of `scenes/debris_capture.toml` with `edit` applied, in `dir/scenes/`.
fn edited_copy(dir: &Path, edit: impl Fn(&str) -> String) -> PathBuf {
    edited_scene(dir, "debris_capture", "popup_space7", edit)
}

#[test]
fn debris_capture_ends_with_the_handle_in_the_camera_view_with_the_margin() {
    let scene_path = root().join("scenes/debris_capture.toml");
    let dir = tmp("shipped");
    let o = popup_plan(&scene_path, &dir);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "exit {:?}\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        stdout.contains("camera:") && stdout.contains("sees handle"),
        "{stdout}"
    );
    let plan = PlanFile::load(&dir.join("plan.json")).unwrap();
    let c = plan
        .margins
        .camera
        .clone()
        .expect("margins.camera recorded");

    let scene = Scene::load(&scene_path).unwrap();
    let Goal::Grasp {
        handle,
        camera: Some(cam),
        ..
    } = &scene.task.goal
    else {
        panic!("debris_capture: a grasp goal with a camera expected")
    };
    assert_eq!((c.frame.as_str(), c.target.as_str()), ("camera", "handle"));
    assert_eq!(c.required_margin, cam.margin);
    assert_eq!(cam.margin, DEFAULT_CAMERA_MARGIN);
    assert!(
        c.angular_margin >= DEFAULT_CAMERA_MARGIN,
        "camera margin {:.3} deg < 5 deg",
        c.angular_margin.to_degrees()
    );
    assert!(c.distance <= cam.max_range && c.max_range == cam.max_range);

    // Recompute from the URDF at the last sample: camera pose on the base, the 8 box
    // corners of the handle in the camera frame, the pinhole margins.
    let model = load_robot(&scene.robot.urdf).unwrap();
    let mut data = Data::new(&model);
    let q = nalgebra::DVector::from_column_slice(&plan.samples.last().unwrap().q);
    forward_kinematics(&model, &mut data, &q);
    let world_cam = scene.base_isometry() * frame_pose(&model, &data, &cam.frame).unwrap();
    let body = scene.bodies.iter().find(|b| &b.name == handle).unwrap();
    let ShapeSpec::Box { size } = body.shape else {
        panic!("the debris handle is a box")
    };
    let to_cam = world_cam.inverse() * body.pose.to_isometry();
    let mut corners = Vec::new();
    for sx in [-0.5, 0.5] {
        for sy in [-0.5, 0.5] {
            for sz in [-0.5, 0.5] {
                let p = to_cam * Point3::new(sx * size[0], sy * size[1], sz * size[2]);
                corners.push(p.coords);
            }
        }
    }
    let pin = Pinhole::from_view(cam);
    let margin = pin.worst_margin(&corners);
    let far = corners.iter().map(Vector3::norm).fold(0.0, f64::max);
    assert!(
        (margin - c.angular_margin).abs() < 1e-9,
        "recorded {} rad vs recomputed {margin} rad",
        c.angular_margin
    );
    assert!((far - c.distance).abs() < 1e-9, "{} vs {far}", c.distance);
    // the camera looks at the handle along its optical axis (not merely grazing it)
    let centre = to_cam * Point3::origin();
    assert!(
        centre.z > 0.0 && centre.z >= 0.9 * centre.coords.norm(),
        "{centre}"
    );

    // Plans without the field (older plans, which had no content hash either) still load.
    let mut v = json(&dir.join("plan.json"));
    assert!(v
        .as_object_mut()
        .unwrap()
        .remove("content_sha256")
        .is_some());
    assert!(v["margins"]
        .as_object_mut()
        .unwrap()
        .remove("camera")
        .is_some());
    let old: PlanFile = serde_json::from_value(v).unwrap();
    assert!(old.margins.camera.is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The worst margin in an error message: "worst angular margin X deg".
fn reported_margin_deg(err: &str) -> f64 {
    let tail = err
        .split("worst angular margin ")
        .nth(1)
        .unwrap_or_else(|| panic!("no margin in: {err}"));
    tail.split_whitespace().next().unwrap().parse().unwrap()
}

#[test]
fn a_2_deg_camera_does_not_see_the_handle_and_nothing_is_written() {
    let dir = tmp("narrow");
    let shipped = "camera = { frame = \"camera\", fov_x = 1.0471975511965976, fov_y = 0.7853981633974483, max_range = 3.0 }";
    let fov = 2f64.to_radians();
    let narrow = |margin: &str| {
        format!(
            "camera = {{ frame = \"camera\", fov_x = {fov}, fov_y = {fov}, max_range = 3.0{margin} }}"
        )
    };

    // The default 5° margin does not fit in a 2° field of view: a scene error.
    let scene = edited_copy(&dir.join("a"), |t| t.replace(shipped, &narrow("")));
    let out = dir.join("a/out");
    let o = popup_plan(&scene, &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("task.goal.camera.margin"), "{err}");
    assert!(!out.join("plan.json").exists());

    // With margin 0 the scene is valid, but the handle (≈ 17° off the camera axis at
    // its ends) is outside the 2° field of view: refused by the planner.
    let scene = edited_copy(&dir.join("b"), |t| {
        t.replace(shipped, &narrow(", margin = 0.0"))
    });
    let out = dir.join("b/out");
    let o = popup_plan(&scene, &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for s in [
        "debris_capture_edited.toml",
        "task.goal.camera",
        "camera frame `camera`",
        "required >= 0.00 deg",
        "max_range 3 m",
        "increase task.goal.standoff",
        "widen task.goal.camera.fov_",
    ] {
        assert!(err.contains(s), "{s:?} not in: {err}");
    }
    let m = reported_margin_deg(&err);
    assert!(m < 0.0 && m > -45.0, "worst margin {m} deg");
    assert!(
        !out.join("plan.json").exists() && !out.join("trajectory.csv").exists(),
        "files written for a refused plan"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
