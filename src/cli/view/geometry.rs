//! What `popup view` draws, shape by shape: the robot's links from their URDF
//! `<visual>` elements (their `<collision>` elements for a link without
//! visuals), the scene's bodies from their shapes, each as primitives or
//! triangle lists with a fixed pose in its frame and a colour.

use std::path::Path;

use anyhow::{Context, Result};
use nalgebra::Isometry3;
use popup_model::mesh::{load_mesh, resolve_mesh, PackagePaths, TriMesh};
use popup_model::robot::{pose_from_urdf, Model};
use popup_model::scene::{BodyRole, Scene, ShapeSpec};
use popup_planner::collision::read_obj;
use serde::Serialize;

use super::num::{pose7, r4};

/// A primitive or a mesh, in its own frame. Cylinders and capsules lie along
/// local z (URDF convention), centred.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ShapeView {
    /// Full edge lengths, m.
    Box { size: [f64; 3] },
    /// Radius and total length, m.
    Cylinder { radius: f64, length: f64 },
    /// Radius, m.
    Sphere { radius: f64 },
    /// Radius and the distance between the hemisphere centres, m.
    Capsule { radius: f64, length: f64 },
    /// Triangles: `vertices` as x, y, z triples (m), `triangles` as index triples.
    Mesh {
        vertices: Vec<f64>,
        triangles: Vec<u32>,
    },
}

/// One shape placed in a frame, with its colour.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Part {
    pub shape: ShapeView,
    /// Pose in the frame: x, y, z (m), then the quaternion x, y, z, w.
    pub pose: [f64; 7],
    /// r, g, b, a in [0, 1].
    pub color: [f64; 4],
}

/// The straight tube of an inflatable link, in the link frame (the page bends
/// it by the verifier's deflection).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TubeView {
    /// m, the tube's root in the link frame.
    pub root: [f64; 3],
    /// Unit tube axis in the link frame.
    pub axis: [f64; 3],
    /// m, free length and radius.
    pub length: f64,
    pub radius: f64,
}

/// A drawn robot link.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkView {
    /// URDF link name.
    pub name: String,
    /// Index of the link in the model's bodies (skipped in the page).
    #[serde(skip)]
    pub body: usize,
    pub parts: Vec<Part>,
    /// Present for an inflatable link.
    pub tube: Option<TubeView>,
}

/// A drawn scene body.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyView {
    pub name: String,
    /// The scene role (`spacecraft_bus`, `debris`, `handle`, ...).
    pub role: String,
    /// World pose of the body frame (x, y, z, qx, qy, qz, qw); for a carried
    /// body, its pose in the frame of the link `carried_by`.
    pub pose: [f64; 7],
    pub parts: Vec<Part>,
    /// Index into the drawn links of the link that carries it (payload
    /// bodies held from the start), else None (static).
    pub carried_by: Option<usize>,
}

const GREY: [f64; 4] = [0.6, 0.62, 0.66, 1.0];

/// Colour of a scene body by its role.
fn role_color(role: BodyRole) -> [f64; 4] {
    match role {
        BodyRole::SpacecraftBus => [0.78, 0.66, 0.34, 1.0],
        BodyRole::SolarArray => [0.16, 0.25, 0.55, 1.0],
        BodyRole::Debris => [0.55, 0.5, 0.47, 1.0],
        BodyRole::Handle => [0.9, 0.35, 0.1, 1.0],
        BodyRole::Fixture => [0.45, 0.35, 0.28, 1.0],
        BodyRole::Obstacle => [0.7, 0.2, 0.25, 0.8],
    }
}

/// The snake-case name of a role, as in scene files.
fn role_name(role: BodyRole) -> String {
    serde_json::to_value(role)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_else(|| "obstacle".into())
}

/// An OBJ file as triangles (polygons fanned), each vertex scaled per axis.
fn obj_mesh(path: &Path, scale: [f64; 3]) -> Result<ShapeView> {
    let mesh = read_obj(path).with_context(|| format!("{}: mesh to draw", path.display()))?;
    let n = mesh.vertices.len();
    let vertices = mesh
        .vertices
        .iter()
        .flat_map(|v| (0..3).map(move |k| r4(v[k] * scale[k])))
        .collect();
    let mut triangles = Vec::new();
    for f in &mesh.faces {
        if f.iter().any(|&i| i >= n) {
            anyhow::bail!(
                "{}: a face refers to vertex {}, the file has {n}",
                path.display(),
                f.iter().max().map_or(0, |m| m + 1)
            );
        }
        for k in 1..f.len().saturating_sub(1) {
            triangles.extend([f[0] as u32, f[k] as u32, f[k + 1] as u32]);
        }
    }
    Ok(ShapeView::Mesh {
        vertices,
        triangles,
    })
}

/// A mesh file's triangles (STL, COLLADA, OBJ), each vertex scaled per axis.
fn tri_mesh(mesh: &TriMesh, scale: [f64; 3]) -> ShapeView {
    ShapeView::Mesh {
        vertices: mesh
            .vertices
            .iter()
            .flat_map(|v| (0..3).map(move |k| r4(v[k] * scale[k])))
            .collect(),
        triangles: mesh.triangles.iter().flatten().copied().collect(),
    }
}

/// A URDF geometry as a drawn shape; None (with a note) for a mesh that
/// cannot be found or read.
fn urdf_shape(
    g: &urdf_rs::Geometry,
    urdf_dir: &Path,
    packages: &PackagePaths,
    link: &str,
    notes: &mut Vec<String>,
) -> Result<Option<ShapeView>> {
    Ok(Some(match g {
        urdf_rs::Geometry::Box { size } => ShapeView::Box {
            size: [r4(size[0]), r4(size[1]), r4(size[2])],
        },
        urdf_rs::Geometry::Cylinder { radius, length } => ShapeView::Cylinder {
            radius: r4(*radius),
            length: r4(*length),
        },
        urdf_rs::Geometry::Capsule { radius, length } => ShapeView::Capsule {
            radius: r4(*radius),
            length: r4(*length),
        },
        urdf_rs::Geometry::Sphere { radius } => ShapeView::Sphere {
            radius: r4(*radius),
        },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            match resolve_mesh(filename, urdf_dir, packages).and_then(|p| load_mesh(&p)) {
                Ok(mesh) => tri_mesh(&mesh, scale.as_ref().map_or([1.0; 3], |s| **s)),
                Err(e) => {
                    notes.push(format!("link {link}: not drawn: {e}"));
                    return Ok(None);
                }
            }
        }
    }))
}

/// The colour of a URDF `<material>`: its own `<color>`, else the robot's
/// material of that name.
fn material_color(m: Option<&urdf_rs::Material>, urdf: &urdf_rs::Robot) -> [f64; 4] {
    let Some(m) = m else { return GREY };
    let color = m.color.as_ref().or_else(|| {
        urdf.materials
            .iter()
            .find(|g| g.name == m.name)
            .and_then(|g| g.color.as_ref())
    });
    color.map_or(GREY, |c| {
        let v = *c.rgba;
        [v[0], v[1], v[2], v[3]].map(|x| r4(x.clamp(0.0, 1.0)))
    })
}

/// Every link of `model` that has geometry in `urdf`, with its parts and tube.
pub fn robot_links(
    model: &Model,
    urdf: &urdf_rs::Robot,
    urdf_dir: &Path,
    packages: &PackagePaths,
    notes: &mut Vec<String>,
) -> Result<Vec<LinkView>> {
    let mut links = Vec::new();
    for link in &urdf.links {
        let Some(body) = model.body_index(&link.name) else {
            continue;
        };
        let mut parts = Vec::new();
        if link.visual.is_empty() {
            for c in &link.collision {
                if let Some(shape) = urdf_shape(&c.geometry, urdf_dir, packages, &link.name, notes)?
                {
                    parts.push(Part {
                        shape,
                        pose: pose7(&pose_from_urdf(&c.origin)),
                        color: GREY,
                    });
                }
            }
        } else {
            for v in &link.visual {
                if let Some(shape) = urdf_shape(&v.geometry, urdf_dir, packages, &link.name, notes)?
                {
                    parts.push(Part {
                        shape,
                        pose: pose7(&pose_from_urdf(&v.origin)),
                        color: material_color(v.material.as_ref(), urdf),
                    });
                }
            }
        }
        let tube = model
            .inflatables()
            .iter()
            .find(|f| f.body == body)
            .map(|f| TubeView {
                root: [f.root.x, f.root.y, f.root.z].map(r4),
                axis: [f.axis.x, f.axis.y, f.axis.z].map(r4),
                length: r4(f.params.free_length),
                radius: r4(f.params.radius),
            });
        if parts.is_empty() && tube.is_none() {
            continue;
        }
        links.push(LinkView {
            name: link.name.clone(),
            body,
            parts,
            tube,
        });
    }
    Ok(links)
}

/// A scene shape as a drawn shape (meshes read from their OBJ file).
fn scene_shape(spec: &ShapeSpec) -> Result<ShapeView> {
    Ok(match spec {
        ShapeSpec::Box { size } => ShapeView::Box { size: size.map(r4) },
        ShapeSpec::Cylinder { radius, length } => ShapeView::Cylinder {
            radius: r4(*radius),
            length: r4(*length),
        },
        ShapeSpec::Sphere { radius } => ShapeView::Sphere {
            radius: r4(*radius),
        },
        ShapeSpec::Capsule { radius, length } => ShapeView::Capsule {
            radius: r4(*radius),
            length: r4(*length),
        },
        ShapeSpec::Mesh { obj, scale } => obj_mesh(obj, *scale)?,
    })
}

/// The scene's bodies. A body carried by the payload from the start is given
/// in the frame of its link (`carry`: the index of that link among `links`
/// and its world pose at the plan's first sample).
pub fn scene_bodies(
    scene: &Scene,
    carry: Option<(usize, Isometry3<f64>)>,
) -> Result<Vec<BodyView>> {
    let carried: Vec<&str> = scene.carried_bodies().map(|b| b.name.as_str()).collect();
    let mut out = Vec::new();
    for b in &scene.bodies {
        let shape = scene_shape(&b.shape)
            .with_context(|| format!("{}: body `{}`", scene.source.display(), b.name))?;
        let world = b.pose.to_isometry();
        let (pose, carried_by) = match carry {
            Some((link, at_start)) if carried.contains(&b.name.as_str()) => {
                (at_start.inverse() * world, Some(link))
            }
            _ => (world, None),
        };
        out.push(BodyView {
            name: b.name.clone(),
            role: role_name(b.role),
            pose: pose7(&pose),
            parts: vec![Part {
                shape,
                pose: pose7(&Isometry3::identity()),
                color: role_color(b.role),
            }],
            carried_by,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn materials_resolve_by_name_and_inline() {
        let xml = r#"<robot name="r">
          <material name="red"><color rgba="1 0 0 1"/></material>
          <link name="a">
            <visual><geometry><box size="1 2 3"/></geometry><material name="red"/></visual>
            <visual><geometry><sphere radius="0.5"/></geometry>
              <material name="x"><color rgba="0 0 1 0.5"/></material></visual>
            <visual><geometry><sphere radius="0.5"/></geometry></visual>
          </link>
        </robot>"#;
        let urdf = urdf_rs::read_from_string(xml).unwrap();
        let v = &urdf.links[0].visual;
        assert_eq!(
            material_color(v[0].material.as_ref(), &urdf),
            [1.0, 0.0, 0.0, 1.0]
        );
        assert_eq!(
            material_color(v[1].material.as_ref(), &urdf),
            [0.0, 0.0, 1.0, 0.5]
        );
        assert_eq!(material_color(v[2].material.as_ref(), &urdf), GREY);
    }

    #[test]
    fn meshes_not_found_are_noted_not_fatal() {
        let g = urdf_rs::Geometry::Mesh {
            filename: "package://x/m.stl".into(),
            scale: None,
        };
        let mut notes = Vec::new();
        let none = PackagePaths::default();
        assert!(urdf_shape(&g, Path::new("."), &none, "l", &mut notes)
            .unwrap()
            .is_none());
        assert!(notes[0].contains("m.stl"));
    }
}
