//! Triangle meshes read from the files a URDF's collision elements name: STL (binary or ASCII)
//! and Wavefront OBJ, the formats of the vendored descriptions, read with mesh-loader. Vertices are shared by exact
//! position, so the meshes' per-face copies (MeshLab's OBJ, every STL) do not multiply the work
//! of a convex hull or a decomposition. glTF is a visual format and not read here.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Largest mesh file read, bytes: the vendored collision meshes are at most ~1.3 MB.
pub const MAX_MESH_BYTES: u64 = 64 << 20;

/// A triangle mesh: vertex positions (m, in the mesh file's frame) and triangles indexing them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TriangleMesh {
    /// The distinct vertex positions.
    pub vertices: Vec<[f32; 3]>,
    /// Triangles as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

/// Why a mesh file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum MeshFileError {
    /// The file could not be read.
    #[error("mesh {}: cannot read it", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The file is larger than [`MAX_MESH_BYTES`].
    #[error("mesh {}: {bytes} bytes is more than the limit of {MAX_MESH_BYTES}", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        bytes: u64,
    },
    /// The extension is not one this reader knows.
    #[error("mesh {}: only .stl and .obj collision meshes are read", path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
    },
    /// The content is not a mesh of its format.
    #[error("mesh {}: {problem}", path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the line or byte where it was found.
        problem: String,
    },
}

/// The mesh file's format, from its extension (case-insensitive).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// STL, binary or ASCII.
    Stl,
    /// Wavefront OBJ.
    Obj,
}

impl MeshFormat {
    /// The format of `path`, if it is one this reader knows.
    pub fn of(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "stl" => Some(Self::Stl),
            "obj" => Some(Self::Obj),
            _ => None,
        }
    }
}

/// Reads the whole file at `path`, refusing one above [`MAX_MESH_BYTES`].
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, MeshFileError> {
    let read = |source| MeshFileError::Read {
        path: path.to_path_buf(),
        source,
    };
    let bytes = std::fs::metadata(path).map_err(read)?.len();
    if bytes > MAX_MESH_BYTES {
        return Err(MeshFileError::TooLarge {
            path: path.to_path_buf(),
            bytes,
        });
    }
    std::fs::read(path).map_err(read)
}

/// The mesh in `bytes`, read as the format of `path` (which names it in errors).
pub fn parse(path: &Path, bytes: &[u8]) -> Result<TriangleMesh, MeshFileError> {
    let malformed = |problem: String| MeshFileError::Malformed {
        path: path.to_path_buf(),
        problem,
    };
    let Some(format) = MeshFormat::of(path) else {
        return Err(MeshFileError::Unsupported {
            path: path.to_path_buf(),
        });
    };
    let mesh = parse_with(format, path, bytes).map_err(malformed)?;
    if mesh.triangles.is_empty() {
        return Err(malformed("no triangles".into()));
    }
    Ok(mesh)
}

/// Builds a mesh, sharing vertices with bit-identical positions.
#[derive(Default)]
struct Builder {
    mesh: TriangleMesh,
    index: HashMap<[u32; 3], u32>,
}

impl Builder {
    fn vertex(&mut self, p: [f32; 3]) -> Result<u32, String> {
        if !p.iter().all(|v| v.is_finite()) {
            return Err(format!("vertex {p:?} is not finite"));
        }
        // +0.0 and -0.0 are one position.
        let key = p.map(|v| (v + 0.0).to_bits());
        let next = u32::try_from(self.mesh.vertices.len())
            .map_err(|_| "more vertices than a u32 indexes".to_string())?;
        let index = *self.index.entry(key).or_insert(next);
        if index == next {
            self.mesh.vertices.push(p);
        }
        Ok(index)
    }

    fn triangle(&mut self, t: [u32; 3]) {
        // A triangle with a repeated vertex has no area and no place in a hull's input.
        if t[0] != t[1] && t[1] != t[2] && t[0] != t[2] {
            self.mesh.triangles.push(t);
        }
    }
}

/// The meshes of a file read by mesh-loader (the reader rapier3d-urdf's mesh support uses),
/// merged into one with shared vertices.
fn parse_with(format: MeshFormat, path: &Path, bytes: &[u8]) -> Result<TriangleMesh, String> {
    let loader = mesh_loader::Loader::default();
    let scene = match format {
        MeshFormat::Stl => loader.load_stl_from_slice(bytes, path),
        MeshFormat::Obj => loader.load_obj_from_slice(bytes, path),
    }
    .map_err(|e| e.to_string())?;
    let mut builder = Builder::default();
    for mesh in &scene.meshes {
        for face in &mesh.faces {
            let mut corners = [0u32; 3];
            for (corner, &i) in corners.iter_mut().zip(face) {
                let p = mesh.vertices.get(i as usize).ok_or_else(|| {
                    format!("a face indexes vertex {i} of {}", mesh.vertices.len())
                })?;
                *corner = builder.vertex(*p)?;
            }
            builder.triangle(corners);
        }
    }
    Ok(builder.mesh)
}
