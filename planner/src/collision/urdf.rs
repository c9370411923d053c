//! Robot link shapes from URDF `<collision>` elements.

use std::path::Path;

use nalgebra::Isometry3;

use popup_model::mesh::{load_mesh, resolve_mesh, PackagePaths};

use super::shape::{Shape, ShapeError};

/// The URDF `<origin xyz rpy>` as an isometry (rpy fixed-axis, `Rz Ry Rx`).
pub fn urdf_origin(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    popup_model::scene::Pose {
        xyz: *pose.xyz,
        rpy: *pose.rpy,
    }
    .to_isometry()
}

/// A collision shape from a URDF geometry; `link` names the link in errors.
/// A mesh (STL, COLLADA or OBJ; a path relative to the URDF, `file://` or
/// `package://` found by `packages`) becomes its convex hull.
pub fn shape_from_urdf(
    geometry: &urdf_rs::Geometry,
    urdf_dir: &Path,
    packages: &PackagePaths,
    link: &str,
) -> Result<Shape, ShapeError> {
    Ok(match geometry {
        urdf_rs::Geometry::Box { size } => Shape::Box { size: **size },
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let mesh = resolve_mesh(filename, urdf_dir, packages)
                .and_then(|path| load_mesh(&path))
                .map_err(|source| ShapeError::Mesh {
                    name: link.to_string(),
                    source,
                })?;
            let s = scale.as_ref().map_or([1.0; 3], |v| **v);
            Shape::ConvexHull {
                points: mesh
                    .vertices
                    .iter()
                    .map(|v| [v[0] * s[0], v[1] * s[1], v[2] * s[2]])
                    .collect(),
            }
        }
    })
}

/// Every `<collision>` of a URDF link as (shape, pose in the link frame).
pub fn link_collision_shapes(
    link: &urdf_rs::Link,
    urdf_dir: &Path,
    packages: &PackagePaths,
) -> Result<Vec<(Shape, Isometry3<f64>)>, ShapeError> {
    link.collision
        .iter()
        .map(|c| {
            Ok((
                shape_from_urdf(&c.geometry, urdf_dir, packages, &link.name)?,
                urdf_origin(&c.origin),
            ))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn collision_elements_become_shapes_with_origins() {
        let xml = r#"<robot name="r">
          <link name="l1">
            <collision><origin xyz="0.3 0 0" rpy="0 1.5707963267948966 0"/>
              <geometry><cylinder radius="0.085" length="0.6"/></geometry></collision>
            <collision><geometry><box size="0.1 0.2 0.3"/></geometry></collision>
          </link>
          <link name="l2">
            <collision><geometry><mesh filename="package://x/m.stl"/></geometry></collision>
          </link>
        </robot>"#;
        let robot = urdf_rs::read_from_string(xml).unwrap();
        let none = PackagePaths::default();
        let shapes = link_collision_shapes(&robot.links[0], Path::new("."), &none).unwrap();
        assert_eq!(
            shapes[0].0,
            Shape::Cylinder {
                radius: 0.085,
                length: 0.6
            }
        );
        // the cylinder axis (local z) turned onto link x by pitch = π/2
        let axis = shapes[0].1.rotation * nalgebra::Vector3::z();
        assert!((axis - nalgebra::Vector3::x()).norm() < 1e-12);
        assert_eq!(
            shapes[1].0,
            Shape::Box {
                size: [0.1, 0.2, 0.3]
            }
        );
        let err = link_collision_shapes(&robot.links[1], Path::new("."), &none).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("l2") && msg.contains("package://x/m.stl"),
            "{msg}"
        );
    }
}
