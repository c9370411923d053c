//! The SVG plots `popup plan` writes beside `plan.json`: joint positions and
//! velocities, moment ratios, and the EE path in three projections with
//! its start and goal and the scene's bodies.

use anyhow::Result;
use nalgebra::{Isometry3, Point3};
use popup_model::planfile::{PlanFile, PlanSample};
use popup_model::robot::JointKind;
use popup_model::scene::body::ShapeSpec;
use popup_model::scene::Scene;

use crate::plot::{render_svg, Chart, Limit, Marker, Outline, Series};

/// Plot size, px (the legend column included).
const WIDTH: u32 = 1000;
const HEIGHT: u32 = 500;

/// Every plot of a plan, as (file name, SVG). `kinds` tells revolute from
/// prismatic joints (prismatic positions stay in m when `degrees` is set).
pub fn plots(
    file: &PlanFile,
    scene: &Scene,
    kinds: &[JointKind],
    degrees: bool,
) -> Result<Vec<(&'static str, String)>> {
    let series_of = |f: &dyn Fn(&PlanSample) -> f64| -> Vec<(f64, f64)> {
        file.samples.iter().map(|s| (s.t, f(s))).collect()
    };
    let revolute = |j: usize| kinds.get(j) != Some(&JointKind::Prismatic);
    let scale = |j: usize| {
        if degrees && revolute(j) {
            180.0 / std::f64::consts::PI
        } else {
            1.0
        }
    };
    let n = file.joint_names.len();
    let q: Vec<Vec<(f64, f64)>> = (0..n).map(|j| series_of(&|s| s.q[j] * scale(j))).collect();
    let qd: Vec<Vec<(f64, f64)>> = (0..n).map(|j| series_of(&|s| s.qd[j] * scale(j))).collect();
    let ratio: Vec<Vec<(f64, f64)>> = (0..file.sections.len())
        .map(|i| series_of(&|s| s.sections.get(i).map_or(f64::NAN, |x| x.ratio)))
        .collect();
    let any_prismatic = (0..n).any(|j| !revolute(j));
    let (qu, qdu) = match (degrees, any_prismatic) {
        (true, false) => ("q [deg]", "dq/dt [deg/s]"),
        (true, true) => ("q [deg or m]", "dq/dt [deg/s or m/s]"),
        (false, false) => ("q [rad]", "dq/dt [rad/s]"),
        (false, true) => ("q [rad or m]", "dq/dt [rad/s or m/s]"),
    };
    let joints = |data: &[Vec<(f64, f64)>], title: &str, y: &str| -> Result<String> {
        render_svg(
            &Chart {
                title: title.into(),
                x_label: "t [s]".into(),
                y_label: y.into(),
                series: data
                    .iter()
                    .zip(&file.joint_names)
                    .map(|(p, n)| Series::new(n.clone(), p))
                    .collect(),
                ..Default::default()
            },
            WIDTH,
            HEIGHT,
        )
    };
    let mut out = vec![
        (
            "joint_positions.svg",
            joints(&q, &format!("{}: joint positions", file.name), qu)?,
        ),
        (
            "joint_velocities.svg",
            joints(&qd, &format!("{}: joint velocities", file.name), qdu)?,
        ),
    ];
    // Only an arm with inflatable links has moments to draw.
    if !file.sections.is_empty() {
        out.push((
            "moment_ratios.svg",
            render_svg(
                &Chart {
                    title: format!("{}: bending moment / allowed moment", file.name),
                    x_label: "t [s]".into(),
                    y_label: "M / M_allowed [-]".into(),
                    series: ratio
                        .iter()
                        .zip(&file.sections)
                        .map(|(p, s)| Series::new(s.name.clone(), p))
                        .collect(),
                    limits: vec![Limit {
                        name: "allowed".into(),
                        value: 1.0,
                    }],
                    ..Default::default()
                },
                WIDTH,
                HEIGHT,
            )?,
        ));
    }
    let base_inv = scene.robot.base.to_isometry().inverse();
    for (name, (a, b), (la, lb)) in [
        ("ee_path_xy.svg", (0, 1), ("x", "y")),
        ("ee_path_xz.svg", (0, 2), ("x", "z")),
        ("ee_path_yz.svg", (1, 2), ("y", "z")),
    ] {
        let pts: Vec<(f64, f64)> = file
            .samples
            .iter()
            .map(|s| (s.ee.position[a], s.ee.position[b]))
            .collect();
        let mut markers = Vec::new();
        if let (Some(s), Some(g)) = (pts.first(), pts.last()) {
            markers.push(Marker {
                name: "start".into(),
                x: s.0,
                y: s.1,
            });
            markers.push(Marker {
                name: "goal".into(),
                x: g.0,
                y: g.1,
            });
        }
        let outlines = scene
            .bodies
            .iter()
            .filter_map(|body| {
                let corners = box_corners(&body.shape)?;
                let pose = base_inv * body.pose.to_isometry();
                Some(Outline {
                    name: body.name.clone(),
                    points: projected_hull(&corners, &pose, (a, b)),
                })
            })
            .collect();
        out.push((
            name,
            render_svg(
                &Chart {
                    title: format!("{}: EE path, {la}{lb} (robot base frame)", file.name),
                    x_label: format!("{la} [m]"),
                    y_label: format!("{lb} [m]"),
                    series: vec![Series::new("EE", &pts)],
                    markers,
                    outlines,
                    equal_axes: true,
                    ..Default::default()
                },
                600 + crate::plot::LEGEND_WIDTH,
                600,
            )?,
        ));
    }
    Ok(out)
}

/// The eight corners of the shape's bounding box in its own frame (`None`
/// for meshes, whose vertices are not read here).
fn box_corners(shape: &ShapeSpec) -> Option<Vec<Point3<f64>>> {
    let h = match shape {
        ShapeSpec::Box { size } => [0.5 * size[0], 0.5 * size[1], 0.5 * size[2]],
        ShapeSpec::Cylinder { radius, length } => [*radius, *radius, 0.5 * length],
        ShapeSpec::Sphere { radius } => [*radius; 3],
        ShapeSpec::Capsule { radius, length } => [*radius, *radius, 0.5 * length + radius],
        ShapeSpec::Mesh { .. } => return None,
    };
    let mut c = Vec::with_capacity(8);
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                c.push(Point3::new(sx * h[0], sy * h[1], sz * h[2]));
            }
        }
    }
    Some(c)
}

/// The convex hull (counter-clockwise, Andrew's monotone chain) of the
/// corners placed by `pose` and projected onto the axes `(a, b)`.
fn projected_hull(
    corners: &[Point3<f64>],
    pose: &Isometry3<f64>,
    (a, b): (usize, usize),
) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = corners
        .iter()
        .map(|c| {
            let w = pose * c;
            (w[a], w[b])
        })
        .collect();
    p.sort_by(|u, v| u.0.total_cmp(&v.0).then(u.1.total_cmp(&v.1)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: (f64, f64), u: (f64, f64), v: (f64, f64)| {
        (u.0 - o.0) * (v.1 - o.1) - (u.1 - o.1) * (v.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    #[test]
    fn a_box_projects_to_its_rectangle_and_a_turned_box_to_its_hexagon() {
        let c = box_corners(&ShapeSpec::Box {
            size: [2.0, 4.0, 6.0],
        })
        .unwrap();
        let at = Isometry3::from_parts(
            Translation3::new(10.0, 0.0, 0.0),
            UnitQuaternion::identity(),
        );
        let hull = projected_hull(&c, &at, (0, 1));
        assert_eq!(hull.len(), 4);
        for p in &hull {
            assert!((p.0 - 10.0).abs() == 1.0 && p.1.abs() == 2.0, "{p:?}");
        }
        // A cube turned about a body diagonal shows a hexagon along it.
        let cube = box_corners(&ShapeSpec::Box { size: [1.0; 3] }).unwrap();
        let d = Vector3::new(1.0, 1.0, 1.0).normalize();
        let r = UnitQuaternion::rotation_between(&d, &Vector3::z()).unwrap();
        let turned = Isometry3::from_parts(Translation3::identity(), r);
        assert_eq!(projected_hull(&cube, &turned, (0, 1)).len(), 6);
        assert!(box_corners(&ShapeSpec::Mesh {
            obj: "x.obj".into(),
            scale: [1.0; 3]
        })
        .is_none());
    }
}
