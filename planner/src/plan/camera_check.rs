//! The end-of-plan camera check of a grasp goal (thesis Sec. 4.3.2): at the final
//! configuration the EE camera must see the handle, so that the visual-servoing
//! capture can start from where the plan ends.
//!
//! Pinhole model ([`popup_model::camera::Pinhole`]): a point p = [X, Y, Z] in the
//! camera frame (z = optical axis) is inside the field of view with angular margin
//! m(p) = min(fov_x/2 − |atan(X/Z)|, fov_y/2 − |atan(Y/Z)|) (Z > 0), and detected
//! when |p| ≤ max_range. The handle is represented by the 8 corners c_i of its local
//! axis-aligned bounding box, carried into the camera frame by
//! p_i = (T_world←camera)⁻¹ · T_world←handle · c_i, with T_world←camera = T_base ·
//! FK_camera(q_end) (rigid model). The check holds when min_i m(p_i) ≥ margin and
//! every |p_i| ≤ max_range. The bounding box contains the shape, and the field of
//! view (a pyramid) and the range ball are convex, so the whole handle is then seen.
//!
//! - [`camera_sight`] — the pure function: margins and distance of a box's corners.
//! - [`check_camera`] — the wrapper on a scene, a model and q_end; [`CameraMiss`]
//!   (in [`PlanError::CameraView`]) when the camera does not see the handle.

use nalgebra::{DVector, Isometry3, Point3, Vector3};
use popup_model::camera::Pinhole;
use popup_model::kinematics::{forward_kinematics, frame_pose_by_id};
use popup_model::planfile::CameraMargin;
use popup_model::robot::{Data, Model};
use popup_model::scene::{Goal, Scene};

use super::error::PlanError;
use crate::collision::Shape;

/// What a camera sees of a box (its 8 corners).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraSight {
    /// rad, the smallest angular margin of a corner ([`Pinhole::worst_margin`]);
    /// −∞ when a corner is behind the camera.
    pub angular_margin: f64,
    /// rad, the smallest horizontal (fov_x) and vertical (fov_y) margins over the
    /// corners; the smaller of the two is `angular_margin`.
    pub axis_margins: [f64; 2],
    /// m, distance from the camera origin to the farthest corner.
    pub distance: f64,
    /// Every corner within `max_range`.
    pub in_range: bool,
    /// Some corner at Z ≤ 0 (behind the camera or in its plane).
    pub behind: bool,
}

impl CameraSight {
    /// Every corner within range and at least `margin` rad inside the field of view.
    pub fn sees(&self, margin: f64) -> bool {
        self.in_range && self.angular_margin >= margin
    }
}

/// The 8 corners of the box `(lo, hi)` (m, in its own frame).
pub fn box_corners(lo: [f64; 3], hi: [f64; 3]) -> [Point3<f64>; 8] {
    std::array::from_fn(|k| {
        let pick = |i: usize| if k >> i & 1 == 0 { lo[i] } else { hi[i] };
        Point3::new(pick(0), pick(1), pick(2))
    })
}

/// How `camera` sees the box `aabb` = (min, max) corners in the body frame, with
/// `camera_from_body` the pose of the body frame in the camera frame (z = optical
/// axis). Pure: no scene, no robot.
pub fn camera_sight(
    camera: &Pinhole,
    camera_from_body: &Isometry3<f64>,
    aabb: ([f64; 3], [f64; 3]),
) -> CameraSight {
    let pts: Vec<Vector3<f64>> = box_corners(aabb.0, aabb.1)
        .iter()
        .map(|c| (camera_from_body * c).coords)
        .collect();
    let mut axis_margins = [f64::INFINITY; 2];
    for p in &pts {
        let m = camera.axis_margins(p);
        axis_margins[0] = axis_margins[0].min(m[0]);
        axis_margins[1] = axis_margins[1].min(m[1]);
    }
    CameraSight {
        angular_margin: camera.worst_margin(&pts),
        axis_margins,
        distance: pts.iter().map(|p| p.norm()).fold(0.0, f64::max),
        in_range: pts.iter().all(|p| camera.in_range(p)),
        behind: pts.iter().any(|p| p.z.is_nan() || p.z <= 0.0),
    }
}

/// Why the camera check failed: what the camera saw at the end of the plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "at the end of the plan the camera frame `{frame}` does not see `{handle}` (pinhole \
     model, Sec. 4.3.2; the 8 corners of its bounding box): worst angular margin \
     {margin_deg:.2} deg, required >= {required_deg:.2} deg (fov {fov_x_deg:.1} x \
     {fov_y_deg:.1} deg); farthest corner {distance:.3} m, max_range {max_range} m. To fix: \
     {advice}"
)]
pub struct CameraMiss {
    /// URDF frame of the camera.
    pub frame: String,
    /// The body it must see.
    pub handle: String,
    /// deg, the worst angular margin of a corner (−∞ behind the camera).
    pub margin_deg: f64,
    /// deg, `task.goal.camera.margin`.
    pub required_deg: f64,
    /// deg, the full fields of view.
    pub fov_x_deg: f64,
    pub fov_y_deg: f64,
    /// m, distance of the farthest corner.
    pub distance: f64,
    /// m, `task.goal.camera.max_range`.
    pub max_range: f64,
    /// The scene keys to change.
    pub advice: String,
}

/// What would make `sight` pass: the scene keys to change.
fn advice(sight: &CameraSight, margin: f64) -> String {
    if sight.behind {
        return "part of the handle is behind the camera (z <= 0 in the camera frame): check \
                task.goal.camera.frame (its z axis must be the optical axis, looking along the \
                approach) and task.goal.offset"
            .into();
    }
    let mut fixes = Vec::new();
    if sight.angular_margin < margin {
        let (key, which) = if sight.axis_margins[0] <= sight.axis_margins[1] {
            ("fov_x", "horizontal")
        } else {
            ("fov_y", "vertical")
        };
        let lower = if margin > 0.0 {
            " or lower task.goal.camera.margin"
        } else {
            ""
        };
        fixes.push(format!(
            "increase task.goal.standoff (the handle then spans a smaller angle) or widen \
             task.goal.camera.{key} (the {which} field of view binds){lower}"
        ));
    }
    if !sight.in_range {
        fixes.push(
            "decrease task.goal.standoff or raise task.goal.camera.max_range (every corner \
             must be within max_range)"
                .into(),
        );
    }
    fixes.join("; and ")
}

fn scene_err(scene: &Scene, message: String) -> PlanError {
    PlanError::Scene {
        file: scene.source.display().to_string(),
        message,
    }
}

/// The camera check of `scene`'s goal at the final configuration `q_end` (rad) with
/// the rigid `model` on the scene's base pose: None when the goal is not a grasp
/// with a `camera`; [`PlanError::CameraView`] when the camera does not see the
/// handle with `task.goal.camera.margin` within `max_range`.
pub fn check_camera(
    scene: &Scene,
    model: &Model,
    q_end: &DVector<f64>,
) -> Result<Option<CameraMargin>, PlanError> {
    let Goal::Grasp {
        handle,
        camera: Some(cam),
        ..
    } = &scene.task.goal
    else {
        return Ok(None);
    };
    let frame = model.frame_id(&cam.frame).ok_or_else(|| {
        scene_err(
            scene,
            format!(
                "key `task.goal.camera.frame` = {:?}: expected a frame of robot {} (a URDF link, \
                 z = optical axis)",
                cam.frame,
                model.name()
            ),
        )
    })?;
    let body = scene
        .bodies
        .iter()
        .find(|b| &b.name == handle)
        .ok_or_else(|| {
            scene_err(
                scene,
                format!("key `task.goal.handle` = {handle:?}: no such body"),
            )
        })?;
    let aabb = Shape::from_spec(&body.name, &body.shape)?
        .local_aabb()
        .ok_or_else(|| {
            scene_err(
                scene,
                format!(
                    "body `{}`: its shape has no finite bounding box (for the camera check of \
                     `task.goal.camera`)",
                    body.name
                ),
            )
        })?;
    if q_end.len() != model.nq() || q_end.iter().any(|q| !q.is_finite()) {
        return Err(scene_err(
            scene,
            format!(
                "the final configuration {:?} rad is not {} finite joint values (camera check)",
                q_end.as_slice(),
                model.nq()
            ),
        ));
    }
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, q_end);
    let world_from_camera = scene.base_isometry() * frame_pose_by_id(model, &data, frame);
    let camera_from_body = world_from_camera.inverse() * body.pose.to_isometry();
    let pinhole = Pinhole::from_view(cam);
    let sight = camera_sight(&pinhole, &camera_from_body, aabb);
    if !sight.sees(cam.margin) {
        return Err(PlanError::CameraView {
            file: scene.source.display().to_string(),
            miss: Box::new(CameraMiss {
                frame: cam.frame.clone(),
                handle: handle.clone(),
                margin_deg: sight.angular_margin.to_degrees(),
                required_deg: cam.margin.to_degrees(),
                fov_x_deg: cam.fov_x.to_degrees(),
                fov_y_deg: cam.fov_y.to_degrees(),
                distance: sight.distance,
                max_range: cam.max_range,
                advice: advice(&sight, cam.margin),
            }),
        });
    }
    Ok(Some(CameraMargin {
        frame: cam.frame.clone(),
        target: handle.clone(),
        angular_margin: sight.angular_margin,
        required_margin: cam.margin,
        distance: sight.distance,
        max_range: cam.max_range,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    /// 60° × 45° (the shipped debris-capture camera), 3 m.
    fn cam() -> Pinhole {
        Pinhole {
            fov_x: 60f64.to_radians(),
            fov_y: 45f64.to_radians(),
            max_range: 3.0,
        }
    }

    fn at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
    }

    /// A cube of half edge h centred on the optical axis at depth d: the corners
    /// nearest the edges are on the front face (Z = d − h) at |X| = |Y| = h, so the
    /// smaller (vertical) FOV binds with m = fov_y/2 − atan(h / (d − h)).
    #[test]
    fn handle_straight_ahead_has_half_the_smaller_fov_minus_the_corner_angle() {
        let (h, d) = (0.1, 1.0);
        let s = camera_sight(&cam(), &at(0.0, 0.0, d), ([-h; 3], [h; 3]));
        let expected = 22.5f64.to_radians() - (h / (d - h)).atan();
        assert!(
            (s.angular_margin - expected).abs() < 1e-12,
            "{} vs {expected}",
            s.angular_margin
        );
        let expected_x = 30f64.to_radians() - (h / (d - h)).atan();
        assert!((s.axis_margins[0] - expected_x).abs() < 1e-12);
        assert_eq!(s.axis_margins[1], s.angular_margin);
        let far = (2.0 * h * h + (d + h) * (d + h)).sqrt();
        assert!((s.distance - far).abs() < 1e-12);
        assert!(s.in_range && !s.behind);
        assert!(s.sees(expected - 1e-9) && !s.sees(expected + 1e-9));
    }

    /// The space7 layout: camera 105 mm to the side of the approach axis, looking
    /// along it at the 0.4 m handle bar lying along camera y, 0.67 m ahead.
    #[test]
    fn camera_offset_from_the_axis_shifts_the_worst_corner() {
        let (off, d) = (0.105, 0.67);
        let (lo, hi) = ([-0.02, -0.2, -0.02], [0.02, 0.2, 0.02]);
        let s = camera_sight(&cam(), &at(-off, 0.0, d), (lo, hi));
        let zf = d - 0.02;
        let mx = 30f64.to_radians() - ((off + 0.02) / zf).atan();
        let my = 22.5f64.to_radians() - (0.2 / zf).atan();
        assert!((s.axis_margins[0] - mx).abs() < 1e-12);
        assert!((s.axis_margins[1] - my).abs() < 1e-12);
        assert!((s.angular_margin - mx.min(my)).abs() < 1e-12);
        // rotating the body by 90° about the optical axis puts the bar along x
        let turned = Isometry3::from_parts(
            Translation3::new(-off, 0.0, d),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2),
        );
        let t = camera_sight(&cam(), &turned, (lo, hi));
        let mx_turned = 30f64.to_radians() - ((off + 0.2) / zf).atan();
        assert!((t.axis_margins[0] - mx_turned).abs() < 1e-12);
    }

    #[test]
    fn handle_behind_the_camera_fails() {
        let s = camera_sight(&cam(), &at(0.0, 0.0, -1.0), ([-0.1; 3], [0.1; 3]));
        assert_eq!(s.angular_margin, f64::NEG_INFINITY);
        assert!(s.behind && !s.sees(0.0));
        assert!(advice(&s, 0.0).contains("behind the camera"));
        // straddling the camera plane: one face behind is enough to fail
        let s = camera_sight(&cam(), &at(0.0, 0.0, 0.05), ([-0.1; 3], [0.1; 3]));
        assert!(s.behind && !s.sees(0.0));
    }

    #[test]
    fn handle_beyond_range_fails_with_the_farthest_corner_distance() {
        let (h, d) = (0.1, 3.0);
        let s = camera_sight(&cam(), &at(0.0, 0.0, d), ([-h; 3], [h; 3]));
        let far = (2.0 * h * h + (d + h) * (d + h)).sqrt();
        assert!((s.distance - far).abs() < 1e-12 && far > 3.0);
        assert!(!s.in_range && s.angular_margin > 0.2);
        assert!(!s.sees(0.0));
        let a = advice(&s, 0.0);
        assert!(a.contains("max_range") && !a.contains("widen"), "{a}");
    }

    #[test]
    fn narrow_field_of_view_names_the_binding_axis() {
        let narrow = Pinhole {
            fov_x: 2f64.to_radians(),
            fov_y: 45f64.to_radians(),
            max_range: 3.0,
        };
        let s = camera_sight(&narrow, &at(0.0, 0.0, 1.0), ([-0.1; 3], [0.1; 3]));
        let expected = 1f64.to_radians() - (0.1f64 / 0.9).atan();
        assert!((s.angular_margin - expected).abs() < 1e-12 && expected < 0.0);
        assert!(!s.sees(0.0));
        let a = advice(&s, 0.0);
        assert!(
            a.contains("task.goal.standoff")
                && a.contains("task.goal.camera.fov_x")
                && !a.contains("lower task.goal.camera.margin"),
            "{a}"
        );
        assert!(advice(&s, 0.01).contains("lower task.goal.camera.margin"));
    }

    #[test]
    fn corners_span_the_box() {
        let c = box_corners([-1.0, -2.0, -3.0], [1.0, 2.0, 3.0]);
        for i in 0..8 {
            for j in 0..i {
                assert_ne!(c[i], c[j]);
            }
            assert_eq!(c[i].x.abs(), 1.0);
            assert_eq!(c[i].y.abs(), 2.0);
            assert_eq!(c[i].z.abs(), 3.0);
        }
    }
}
