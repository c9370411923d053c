//! A tiny Wavefront OBJ reader: `v` and `f` lines only (everything else is ignored).

use std::path::{Path, PathBuf};

/// Vertices and polygonal faces (0-based vertex indices) of an OBJ file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ObjMesh {
    /// m (or the file's unit), vertex positions.
    pub vertices: Vec<[f64; 3]>,
    /// Faces as 0-based vertex indices.
    pub faces: Vec<Vec<usize>>,
}

/// Why an OBJ file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ObjError {
    #[error("{file}: cannot read OBJ file: {source}")]
    Io {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}:{line}: {message}")]
    Syntax {
        file: PathBuf,
        line: usize,
        message: String,
    },
}

/// Read an OBJ file.
pub fn read_obj(path: &Path) -> Result<ObjMesh, ObjError> {
    let text = std::fs::read_to_string(path).map_err(|source| ObjError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    parse_obj(&text, path)
}

/// Parse OBJ text (`path` only names the source in errors). Supports `v x y z [w]` and
/// `f i[/t[/n]] ...` with 1-based or negative (relative) indices.
pub fn parse_obj(text: &str, path: &Path) -> Result<ObjMesh, ObjError> {
    let mut mesh = ObjMesh::default();
    for (n, raw) in text.lines().enumerate() {
        let line = n + 1;
        let err = |message: String| ObjError::Syntax {
            file: path.to_path_buf(),
            line,
            message,
        };
        let content = raw.split('#').next().unwrap_or("");
        let mut it = content.split_whitespace();
        match it.next() {
            Some("v") => {
                let mut xyz = [0.0; 3];
                for (k, c) in xyz.iter_mut().enumerate() {
                    let tok = it
                        .next()
                        .ok_or_else(|| err(format!("vertex needs 3 coordinates, got {k}")))?;
                    *c = tok
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| {
                            err(format!("vertex coordinate `{tok}` is not a finite number"))
                        })?;
                }
                mesh.vertices.push(xyz);
            }
            Some("f") => {
                let mut face = Vec::new();
                for tok in it {
                    let idx = tok.split('/').next().unwrap_or("");
                    let i: i64 = idx
                        .parse()
                        .map_err(|_| err(format!("face index `{tok}` is not an integer")))?;
                    let nv = mesh.vertices.len() as i64;
                    let zero_based = if i > 0 { i - 1 } else { nv + i };
                    if i == 0 || zero_based < 0 || zero_based >= nv {
                        return Err(err(format!(
                            "face index {i} out of range (1..={nv} or -{nv}..=-1 so far)"
                        )));
                    }
                    face.push(zero_based as usize);
                }
                if face.len() < 3 {
                    return Err(err(format!("face needs >= 3 vertices, got {}", face.len())));
                }
                mesh.faces.push(face);
            }
            _ => {}
        }
    }
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_vertices_faces_and_relative_indices() {
        let text =
            "# cube corner\nv 0 0 0\nv 1 0 0\nv 0 1 0 1.0\nvn 0 0 1\nf 1/1/1 2//1 3\nf -3 -2 -1\n";
        let m = parse_obj(text, Path::new("t.obj")).unwrap();
        assert_eq!(m.vertices.len(), 3);
        assert_eq!(m.vertices[2], [0.0, 1.0, 0.0]);
        assert_eq!(m.faces, vec![vec![0, 1, 2], vec![0, 1, 2]]);
    }

    #[test]
    fn bad_lines_name_file_and_line() {
        let e = parse_obj("v 0 0 0\nv 1 x 0\n", Path::new("rock.obj")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "rock.obj:2: vertex coordinate `x` is not a finite number"
        );
        let e = parse_obj("v 0 0 0\nf 1 2 3\n", Path::new("rock.obj")).unwrap_err();
        assert!(e
            .to_string()
            .starts_with("rock.obj:2: face index 2 out of range"));
    }
}
