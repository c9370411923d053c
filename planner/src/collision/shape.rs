//! Collision shapes: primitives in URDF axis conventions, convex hulls, their parry
//! geometry and a lower bound on their thickness.

use std::path::PathBuf;

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d_f64::math::Vector;
use parry3d_f64::shape::SharedShape;
use popup_model::scene::ShapeSpec;

use super::obj::{read_obj, ObjError};

/// A collision shape in its own frame. Cylinders and capsules lie along local z
/// (URDF convention), centred at the origin.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Full edge lengths, m.
    Box { size: [f64; 3] },
    /// Radius and total length, m.
    Cylinder { radius: f64, length: f64 },
    /// Radius, m.
    Sphere { radius: f64 },
    /// Radius and distance between the hemisphere centres, m.
    Capsule { radius: f64, length: f64 },
    /// Convex hull of these points, m.
    ConvexHull { points: Vec<[f64; 3]> },
}

/// Why a shape cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum ShapeError {
    #[error("shape `{name}`: {what} = {value}: expected a finite number > 0 (m)")]
    BadDimension {
        name: String,
        what: &'static str,
        value: f64,
    },
    #[error("shape `{name}`: the convex hull of {count} points is degenerate (need >= 4 points not in one plane)")]
    DegenerateHull { name: String, count: usize },
    #[error("shape `{name}`: {source}")]
    Obj {
        name: String,
        #[source]
        source: ObjError,
    },
    #[error("link `{name}`: {source}")]
    Mesh {
        name: String,
        #[source]
        source: popup_model::mesh::MeshError,
    },
    #[error("shape `{name}`: OBJ file {file} has no vertices")]
    EmptyObj { name: String, file: PathBuf },
}

/// A shape ready for parry queries: the geometry, the pose of the parry geometry in the
/// shape frame (parry cylinders lie along y), and a lower bound on the thickness.
#[derive(Clone)]
pub struct Geometry {
    pub(crate) shape: SharedShape,
    pub(crate) offset: Isometry3<f64>,
    /// m, a lower bound of the smallest width of the shape (used for motion checks).
    pub thickness: f64,
}

impl std::fmt::Debug for Geometry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Geometry")
            .field("shape_type", &self.shape.shape_type())
            .field("offset", &self.offset)
            .field("thickness", &self.thickness)
            .finish()
    }
}

fn positive(name: &str, what: &'static str, value: f64) -> Result<f64, ShapeError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ShapeError::BadDimension {
            name: name.to_string(),
            what,
            value,
        })
    }
}

impl Shape {
    /// Build from a scene shape (meshes: the OBJ is read and its convex hull taken).
    pub fn from_spec(name: &str, spec: &ShapeSpec) -> Result<Shape, ShapeError> {
        Ok(match spec {
            ShapeSpec::Box { size } => Shape::Box { size: *size },
            ShapeSpec::Cylinder { radius, length } => Shape::Cylinder {
                radius: *radius,
                length: *length,
            },
            ShapeSpec::Sphere { radius } => Shape::Sphere { radius: *radius },
            ShapeSpec::Capsule { radius, length } => Shape::Capsule {
                radius: *radius,
                length: *length,
            },
            ShapeSpec::Mesh { obj, scale } => {
                let mesh = read_obj(obj).map_err(|source| ShapeError::Obj {
                    name: name.to_string(),
                    source,
                })?;
                if mesh.vertices.is_empty() {
                    return Err(ShapeError::EmptyObj {
                        name: name.to_string(),
                        file: obj.clone(),
                    });
                }
                Shape::ConvexHull {
                    points: mesh
                        .vertices
                        .iter()
                        .map(|v| [v[0] * scale[0], v[1] * scale[1], v[2] * scale[2]])
                        .collect(),
                }
            }
        })
    }

    /// parry geometry of the shape; `name` only labels errors.
    pub fn geometry(&self, name: &str) -> Result<Geometry, ShapeError> {
        let identity = Isometry3::identity();
        Ok(match self {
            Shape::Box { size } => {
                for (what, v) in ["size[0]", "size[1]", "size[2]"].into_iter().zip(size) {
                    positive(name, what, *v)?;
                }
                Geometry {
                    shape: SharedShape::cuboid(size[0] / 2.0, size[1] / 2.0, size[2] / 2.0),
                    offset: identity,
                    thickness: size.iter().copied().fold(f64::INFINITY, f64::min),
                }
            }
            Shape::Cylinder { radius, length } => {
                let r = positive(name, "radius", *radius)?;
                let l = positive(name, "length", *length)?;
                Geometry {
                    shape: SharedShape::cylinder(l / 2.0, r),
                    // parry's cylinder axis is y; turn it onto z
                    offset: Isometry3::from_parts(
                        nalgebra::Translation3::identity(),
                        UnitQuaternion::from_axis_angle(
                            &Vector3::x_axis(),
                            std::f64::consts::FRAC_PI_2,
                        ),
                    ),
                    thickness: (2.0 * r).min(l),
                }
            }
            Shape::Sphere { radius } => {
                let r = positive(name, "radius", *radius)?;
                Geometry {
                    shape: SharedShape::ball(r),
                    offset: identity,
                    thickness: 2.0 * r,
                }
            }
            Shape::Capsule { radius, length } => {
                let r = positive(name, "radius", *radius)?;
                let h = if length.is_finite() && *length >= 0.0 {
                    length / 2.0
                } else {
                    return Err(ShapeError::BadDimension {
                        name: name.to_string(),
                        what: "length",
                        value: *length,
                    });
                };
                Geometry {
                    shape: SharedShape::capsule_z(h, r),
                    offset: identity,
                    thickness: 2.0 * r,
                }
            }
            Shape::ConvexHull { points } => {
                let pts: Vec<Vector> = points
                    .iter()
                    .map(|p| Vector::new(p[0], p[1], p[2]))
                    .collect();
                let degenerate = || ShapeError::DegenerateHull {
                    name: name.to_string(),
                    count: points.len(),
                };
                if pts.len() < 4 || pts.iter().any(|p| !p.is_finite()) {
                    return Err(degenerate());
                }
                let shape = SharedShape::convex_hull(&pts).ok_or_else(degenerate)?;
                let thickness = hull_thickness(&shape).ok_or_else(degenerate)?;
                Geometry {
                    shape,
                    offset: identity,
                    thickness,
                }
            }
        })
    }
}

impl Shape {
    /// The local axis-aligned bounding box, m: (min, max) corners in the shape frame
    /// (cylinders and capsules along z; a capsule's hemispheres included). None for a
    /// hull without points or with a non-finite point.
    pub fn local_aabb(&self) -> Option<([f64; 3], [f64; 3])> {
        let sym = |h: [f64; 3]| Some(([-h[0], -h[1], -h[2]], h));
        match self {
            Shape::Box { size } => sym([size[0] / 2.0, size[1] / 2.0, size[2] / 2.0]),
            Shape::Cylinder { radius, length } => sym([*radius, *radius, length / 2.0]),
            Shape::Sphere { radius } => sym([*radius; 3]),
            Shape::Capsule { radius, length } => sym([*radius, *radius, length / 2.0 + radius]),
            Shape::ConvexHull { points } => {
                if points.is_empty() || points.iter().flatten().any(|c| !c.is_finite()) {
                    return None;
                }
                let mut lo = [f64::INFINITY; 3];
                let mut hi = [f64::NEG_INFINITY; 3];
                for p in points {
                    for i in 0..3 {
                        lo[i] = lo[i].min(p[i]);
                        hi[i] = hi[i].max(p[i]);
                    }
                }
                Some((lo, hi))
            }
        }
    }
}

/// Lower bound on the width of a convex polyhedron: twice the distance from the vertex
/// centroid (an interior point) to the nearest face plane — the ball of that radius
/// fits inside, so every width is at least its diameter.
fn hull_thickness(shape: &SharedShape) -> Option<f64> {
    let poly = shape.as_convex_polyhedron()?;
    let pts = poly.points();
    if pts.is_empty() {
        return None;
    }
    let mut c = Vector::ZERO;
    for p in pts {
        c += *p;
    }
    c /= pts.len() as f64;
    let adj = poly.vertices_adj_to_face();
    let mut rho = f64::INFINITY;
    for f in poly.faces() {
        let v = pts[adj[f.first_vertex_or_edge as usize] as usize];
        rho = rho.min(f.normal.dot(v - c));
    }
    (rho.is_finite() && rho > 0.0).then_some(2.0 * rho)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_unit_cube_has_thickness_one() {
        let mut points = Vec::new();
        for x in [0.0, 1.0] {
            for y in [0.0, 1.0] {
                for z in [0.0, 1.0] {
                    points.push([x, y, z]);
                }
            }
        }
        let g = Shape::ConvexHull { points }.geometry("cube").unwrap();
        assert!((g.thickness - 1.0).abs() < 1e-9, "{}", g.thickness);
    }

    #[test]
    fn local_aabb_of_each_primitive() {
        let b = |s: Shape| s.local_aabb().unwrap();
        assert_eq!(
            b(Shape::Box {
                size: [0.04, 0.4, 0.2]
            }),
            ([-0.02, -0.2, -0.1], [0.02, 0.2, 0.1])
        );
        assert_eq!(
            b(Shape::Cylinder {
                radius: 0.1,
                length: 1.0
            }),
            ([-0.1, -0.1, -0.5], [0.1, 0.1, 0.5])
        );
        assert_eq!(
            b(Shape::Capsule {
                radius: 0.1,
                length: 1.0
            }),
            ([-0.1, -0.1, -0.6], [0.1, 0.1, 0.6])
        );
        assert_eq!(
            b(Shape::Sphere { radius: 0.3 }),
            ([-0.3, -0.3, -0.3], [0.3, 0.3, 0.3])
        );
        let hull = Shape::ConvexHull {
            points: vec![[1.0, -2.0, 0.5], [0.0, 3.0, -1.0], [2.0, 0.0, 0.0]],
        };
        assert_eq!(b(hull), ([0.0, -2.0, -1.0], [2.0, 3.0, 0.5]));
        assert!(Shape::ConvexHull { points: vec![] }.local_aabb().is_none());
    }

    #[test]
    fn flat_hull_and_bad_dimensions_are_errors() {
        let flat = Shape::ConvexHull {
            points: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [1.0, 1.0, 0.0],
            ],
        };
        assert!(matches!(
            flat.geometry("flat"),
            Err(ShapeError::DegenerateHull { .. })
        ));
        let e = Shape::Sphere { radius: -1.0 }.geometry("ball").unwrap_err();
        assert!(e.to_string().contains("ball") && e.to_string().contains("radius"));
    }
}
