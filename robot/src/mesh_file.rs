//! Triangle meshes read from the files a URDF's collision elements name: STL (binary or ASCII)
//! and Wavefront OBJ, the formats of the vendored descriptions. Vertices are shared by exact
//! position, so the meshes' per-face copies (MeshLab's OBJ, every STL) do not multiply the work
//! of a convex hull or a decomposition. glTF is a visual format and not read here.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Largest mesh file read, bytes: the vendored collision meshes are at most ~1.3 MB.
pub const MAX_MESH_BYTES: u64 = 64 << 20;

/// Length of a binary STL's header, bytes.
const STL_HEADER_BYTES: usize = 80;
/// Bytes of one binary STL triangle: normal, three vertices (12 f32) and a 2-byte attribute.
const STL_TRIANGLE_BYTES: usize = 50;
/// Length of a binary STL's triangle count, after the header.
const STL_COUNT_BYTES: usize = 4;
/// Length of a binary STL triangle's normal, before its vertices.
const STL_NORMAL_BYTES: usize = 12;
/// Length of one f32 coordinate.
const F32_BYTES: usize = 4;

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
    let mesh = match MeshFormat::of(path) {
        Some(MeshFormat::Stl) => parse_stl(bytes).map_err(malformed)?,
        Some(MeshFormat::Obj) => parse_obj(bytes).map_err(malformed)?,
        None => {
            return Err(MeshFileError::Unsupported {
                path: path.to_path_buf(),
            })
        }
    };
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

fn parse_stl(bytes: &[u8]) -> Result<TriangleMesh, String> {
    // Binary when the size matches the count; many binary STLs begin with "solid" too.
    if let Some(count) = binary_stl_count(bytes) {
        return parse_binary_stl(bytes, count);
    }
    if bytes.trim_ascii_start().starts_with(b"solid") {
        return parse_ascii_stl(bytes);
    }
    Err("neither a binary STL (size does not match its triangle count) nor an ASCII one".into())
}

/// The triangle count of a binary STL whose size matches it.
fn binary_stl_count(bytes: &[u8]) -> Option<usize> {
    let count_bytes = bytes.get(STL_HEADER_BYTES..STL_HEADER_BYTES + STL_COUNT_BYTES)?;
    let count = u32::from_le_bytes(count_bytes.try_into().ok()?) as usize;
    let expected = count
        .checked_mul(STL_TRIANGLE_BYTES)?
        .checked_add(STL_HEADER_BYTES + STL_COUNT_BYTES)?;
    (expected == bytes.len()).then_some(count)
}

fn parse_binary_stl(bytes: &[u8], count: usize) -> Result<TriangleMesh, String> {
    let mut builder = Builder::default();
    let body = &bytes[STL_HEADER_BYTES + STL_COUNT_BYTES..];
    for (i, record) in body
        .chunks_exact(STL_TRIANGLE_BYTES)
        .take(count)
        .enumerate()
    {
        let f = |k: usize| {
            let at = STL_NORMAL_BYTES + F32_BYTES * k;
            f32::from_le_bytes([record[at], record[at + 1], record[at + 2], record[at + 3]])
        };
        let mut t = [0u32; 3];
        for (corner, slot) in t.iter_mut().enumerate() {
            let p = [f(3 * corner), f(3 * corner + 1), f(3 * corner + 2)];
            *slot = builder
                .vertex(p)
                .map_err(|e| format!("triangle {i}: {e}"))?;
        }
        builder.triangle(t);
    }
    Ok(builder.mesh)
}

fn parse_ascii_stl(bytes: &[u8]) -> Result<TriangleMesh, String> {
    let text = std::str::from_utf8(bytes).map_err(|e| format!("ASCII STL is not UTF-8: {e}"))?;
    let mut builder = Builder::default();
    let mut corners = Vec::with_capacity(3);
    for (n, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("vertex") => {
                let p = three_floats(&mut words).map_err(|e| format!("line {}: {e}", n + 1))?;
                corners.push(
                    builder
                        .vertex(p)
                        .map_err(|e| format!("line {}: {e}", n + 1))?,
                );
            }
            Some("endloop") => {
                let [a, b, c] = corners[..] else {
                    return Err(format!(
                        "line {}: a facet has {} vertices, not 3",
                        n + 1,
                        corners.len()
                    ));
                };
                builder.triangle([a, b, c]);
                corners.clear();
            }
            _ => {}
        }
    }
    Ok(builder.mesh)
}

fn three_floats<'a>(words: &mut impl Iterator<Item = &'a str>) -> Result<[f32; 3], String> {
    let mut p = [0f32; 3];
    for v in &mut p {
        let word = words.next().ok_or("fewer than 3 coordinates")?;
        *v = word
            .parse()
            .map_err(|e| format!("coordinate `{word}`: {e}"))?;
    }
    Ok(p)
}

fn parse_obj(bytes: &[u8]) -> Result<TriangleMesh, String> {
    let text = std::str::from_utf8(bytes).map_err(|e| format!("OBJ is not UTF-8: {e}"))?;
    let mut builder = Builder::default();
    // OBJ indices count the `v` lines; the builder's indices count distinct positions.
    let mut by_line: Vec<u32> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let at = |e: String| format!("line {}: {e}", n + 1);
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let p = three_floats(&mut words).map_err(at)?;
                by_line.push(builder.vertex(p).map_err(at)?);
            }
            Some("f") => {
                let mut face = Vec::new();
                for word in words {
                    face.push(obj_index(word, &by_line).map_err(at)?);
                }
                if face.len() < 3 {
                    return Err(at(format!("a face has {} vertices", face.len())));
                }
                // A polygon as a fan of triangles (MeshLab writes triangles already).
                for k in 1..face.len() - 1 {
                    builder.triangle([face[0], face[k], face[k + 1]]);
                }
            }
            _ => {}
        }
    }
    Ok(builder.mesh)
}

/// The vertex of one `f` entry (`v`, `v/vt`, `v//vn` or `v/vt/vn`; negative counts from the end).
fn obj_index(word: &str, by_line: &[u32]) -> Result<u32, String> {
    let first = word.split('/').next().unwrap_or(word);
    let i: i64 = first
        .parse()
        .map_err(|e| format!("face index `{word}`: {e}"))?;
    let count = by_line.len() as i64;
    let zero_based = if i > 0 { i - 1 } else { count + i };
    if i == 0 || !(0..count).contains(&zero_based) {
        return Err(format!(
            "face index {i} is outside the {count} vertices so far"
        ));
    }
    Ok(by_line[zero_based as usize])
}
