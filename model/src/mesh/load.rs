//! Triangles of a mesh file (STL, COLLADA, OBJ) by the mesh-loader crate,
//! in metres (COLLADA's `<unit>` and node transforms applied by it).

use std::path::Path;

use super::error::MeshError;

/// A triangle mesh, vertices in the file's frame, m.
#[derive(Debug, Clone, PartialEq)]
pub struct TriMesh {
    pub vertices: Vec<[f64; 3]>,
    pub triangles: Vec<[u32; 3]>,
}

/// The largest mesh read, in vertices (a collision mesh is a convex hull
/// of it; millions of vertices are a scan, not a link).
pub const MAX_MESH_VERTICES: usize = 2_000_000;

/// Reads `file` (`.stl`, `.dae` or `.obj`, by extension) as one mesh.
pub fn load_mesh(file: &Path) -> Result<TriMesh, MeshError> {
    let ext = file
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let loader = mesh_loader::Loader::default().merge_meshes(true);
    let load: fn(&mesh_loader::Loader, &Path) -> std::io::Result<mesh_loader::Scene> =
        match ext.as_deref() {
            Some("stl") => |l, f| l.load_stl(f),
            Some("dae") => |l, f| l.load_collada(f),
            Some("obj") => |l, f| l.load_obj(f),
            _ => {
                return Err(MeshError::Format {
                    file: file.to_path_buf(),
                })
            }
        };
    // A parser panic on a malformed file is an error naming it, not an abort.
    let scene = std::panic::catch_unwind(|| load(&loader, file))
        .map_err(|_| "the mesh parser failed on this file".to_string())
        .and_then(|r| r.map_err(|e| e.to_string()))
        .map_err(|message| MeshError::Read {
            file: file.to_path_buf(),
            message,
        })?;
    let invalid = |what: String| MeshError::Invalid {
        file: file.to_path_buf(),
        what,
    };
    let mesh = scene.meshes.into_iter().next().unwrap_or_default();
    if mesh.vertices.len() > MAX_MESH_VERTICES {
        return Err(invalid(format!(
            "{} vertices (at most {MAX_MESH_VERTICES})",
            mesh.vertices.len()
        )));
    }
    if mesh.faces.is_empty() {
        return Err(invalid("no triangles".into()));
    }
    let n = mesh.vertices.len();
    if let Some(f) = mesh
        .faces
        .iter()
        .find(|f| f.iter().any(|&i| i as usize >= n))
    {
        return Err(invalid(format!("triangle {f:?} indexes past {n} vertices")));
    }
    let vertices: Vec<[f64; 3]> = mesh
        .vertices
        .iter()
        .map(|v| [f64::from(v[0]), f64::from(v[1]), f64::from(v[2])])
        .collect();
    if let Some(v) = vertices.iter().find(|v| v.iter().any(|x| !x.is_finite())) {
        return Err(invalid(format!("vertex {v:?} is not finite")));
    }
    Ok(TriMesh {
        vertices,
        triangles: mesh.faces,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit tetrahedron as ASCII STL and as COLLADA in millimetres.
    const STL: &str = "solid t
facet normal 0 0 -1
outer loop
vertex 0 0 0
vertex 0 1 0
vertex 1 0 0
endloop
endfacet
facet normal 0 -1 0
outer loop
vertex 0 0 0
vertex 1 0 0
vertex 0 0 1
endloop
endfacet
facet normal -1 0 0
outer loop
vertex 0 0 0
vertex 0 0 1
vertex 0 1 0
endloop
endfacet
facet normal 1 1 1
outer loop
vertex 1 0 0
vertex 0 1 0
vertex 0 0 1
endloop
endfacet
endsolid t
";

    const DAE: &str = r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="millimeter" meter="0.001"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="g" name="g"><mesh>
      <source id="p"><float_array id="pa" count="12">0 0 0 1000 0 0 0 1000 0 0 0 1000</float_array>
        <technique_common><accessor source="#pa" count="4" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
      <triangles count="4"><input semantic="VERTEX" source="#v" offset="0"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>"##;

    fn write(name: &str, text: &str) -> std::path::PathBuf {
        let p = std::env::temp_dir().join(format!("popup-mesh-{}-{name}", std::process::id()));
        std::fs::write(&p, text).unwrap();
        p
    }

    fn extent(m: &TriMesh) -> [f64; 3] {
        let mut hi = [f64::MIN; 3];
        let mut lo = [f64::MAX; 3];
        for v in &m.vertices {
            for i in 0..3 {
                hi[i] = hi[i].max(v[i]);
                lo[i] = lo[i].min(v[i]);
            }
        }
        [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]]
    }

    #[test]
    fn stl_and_collada_in_millimetres_give_the_same_unit_tetrahedron() {
        let stl = load_mesh(&write("t.stl", STL)).unwrap();
        assert_eq!(stl.triangles.len(), 4);
        let dae = load_mesh(&write("t.dae", DAE)).unwrap();
        assert_eq!(dae.triangles.len(), 4);
        for m in [&stl, &dae] {
            for (e, want) in extent(m).iter().zip([1.0; 3]) {
                assert!((e - want).abs() < 1e-6, "{:?}", extent(m));
            }
        }
    }

    #[test]
    fn unreadable_and_unknown_meshes_are_named_errors() {
        let e = load_mesh(Path::new("/nonexistent/m.stl")).unwrap_err();
        assert!(
            matches!(e, MeshError::Read { .. }) && e.to_string().contains("/nonexistent/m.stl")
        );
        let e = load_mesh(&write("m.ply", "ply")).unwrap_err();
        assert!(matches!(e, MeshError::Format { .. }));
        let e = load_mesh(&write("bad.dae", "<COLLADA>")).unwrap_err();
        assert!(e.to_string().contains("bad.dae"), "{e}");
    }
}
