//! The URDF a viewer draws: the robot's URDF text with every `<visual>` mesh embedded as a
//! `data:` URI and the `<collision>` elements left out, so that a recording carries the meshes
//! it shows and no viewer has to resolve `package://` (Foxglove fetches mesh URLs, and a
//! `data:` URL needs no file). glTF meshes become GLB (their buffers packed in), STL and OBJ are
//! embedded as they are. A URDF without meshes is returned unchanged.

use std::path::{Path, PathBuf};

use base64::Engine;

use crate::loader::Description;
use crate::package::{MeshError, MeshResolver};

/// The GLB container's magic, version and chunk types (glTF 2.0, section 4.4).
const GLB_MAGIC: &[u8; 4] = b"glTF";
const GLB_VERSION: u32 = 2;
const GLB_JSON_CHUNK: &[u8; 4] = b"JSON";
const GLB_BIN_CHUNK: &[u8; 4] = b"BIN\0";

/// Why the display URDF cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum DisplayUrdfError {
    /// A mesh URI does not lead to a readable file.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// A mesh file cannot be read.
    #[error("mesh {}: cannot read it", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A glTF file is not one this packs into GLB (one buffer in a file beside it).
    #[error("mesh {}: {problem}", path.display())]
    Gltf {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
}

impl Description {
    /// The robot's URDF as a viewer draws it (see the module), made once and then shared.
    pub fn display_urdf(&self) -> Result<std::sync::Arc<str>, DisplayUrdfError> {
        if let Some(text) = self.display_urdf.get() {
            return Ok(text.clone());
        }
        let text: std::sync::Arc<str> = embed_visual_meshes(self)?.into();
        Ok(self.display_urdf.get_or_init(|| text).clone())
    }
}

fn embed_visual_meshes(robot: &Description) -> Result<String, DisplayUrdfError> {
    let text = &robot.urdf_text;
    if !text.contains("<mesh") {
        return Ok(text.clone());
    }
    let urdf_dir = robot.profile.urdf.parent().unwrap_or(Path::new("."));
    let resolver = MeshResolver::new(urdf_dir, robot.profile.packages.clone());
    let mut out = String::with_capacity(text.len());
    let mut rest = text.as_str();
    while let Some(start) = rest.find('<') {
        out.push_str(&rest[..start]);
        rest = &rest[start..];
        if rest.starts_with("<collision") {
            // The viewer draws visuals; the collision meshes would only fail to load.
            let end = rest
                .find("</collision>")
                .map_or(rest.len(), |e| e + "</collision>".len());
            rest = &rest[end..];
        } else if rest.starts_with("<visual") {
            let end = rest
                .find("</visual>")
                .map_or(rest.len(), |e| e + "</visual>".len());
            out.push_str(&embed_in_visual(&rest[..end], &resolver)?);
            rest = &rest[end..];
        } else {
            out.push('<');
            rest = &rest[1..];
        }
    }
    out.push_str(rest);
    Ok(out)
}

/// One `<visual>` element with its mesh's `filename` made a `data:` URI.
fn embed_in_visual(visual: &str, resolver: &MeshResolver) -> Result<String, DisplayUrdfError> {
    const ATTRIBUTE: &str = "filename=";
    let Some(at) = visual.find(ATTRIBUTE) else {
        return Ok(visual.to_string());
    };
    let quote_at = at + ATTRIBUTE.len();
    let Some(quote) = visual[quote_at..]
        .chars()
        .next()
        .filter(|c| *c == '"' || *c == '\'')
    else {
        return Ok(visual.to_string());
    };
    let value_start = quote_at + 1;
    let Some(len) = visual[value_start..].find(quote) else {
        return Ok(visual.to_string());
    };
    let uri = &visual[value_start..value_start + len];
    let path = resolver.resolve(uri)?;
    let data_uri = data_uri(&path)?;
    Ok(format!(
        "{}{}{}",
        &visual[..value_start],
        data_uri,
        &visual[value_start + len..]
    ))
}

/// The mesh file at `path` as a `data:` URI of its media type.
fn data_uri(path: &Path) -> Result<String, DisplayUrdfError> {
    let read = |p: &Path| {
        std::fs::read(p).map_err(|source| DisplayUrdfError::Read {
            path: p.to_path_buf(),
            source,
        })
    };
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let (media_type, bytes) = match extension.as_str() {
        "gltf" => ("model/gltf-binary", glb(path, &read(path)?)?),
        "glb" => ("model/gltf-binary", read(path)?),
        "stl" => ("model/stl", read(path)?),
        "obj" => ("model/obj", read(path)?),
        "dae" => ("model/vnd.collada+xml", read(path)?),
        _ => ("application/octet-stream", read(path)?),
    };
    let encoded = base64::engine::general_purpose::STANDARD.encode(bytes);
    Ok(format!("data:{media_type};base64,{encoded}"))
}

/// A glTF file with one buffer in a file beside it, as one GLB.
fn glb(path: &Path, json: &[u8]) -> Result<Vec<u8>, DisplayUrdfError> {
    let problem = |problem: String| DisplayUrdfError::Gltf {
        path: path.to_path_buf(),
        problem,
    };
    let mut gltf: serde_json::Value =
        serde_json::from_slice(json).map_err(|e| problem(format!("not glTF JSON: {e}")))?;
    let buffers = gltf
        .get_mut("buffers")
        .and_then(|b| b.as_array_mut())
        .filter(|b| b.len() == 1)
        .ok_or_else(|| problem("has not exactly one buffer".into()))?;
    let uri = buffers[0]
        .get("uri")
        .and_then(|u| u.as_str())
        .ok_or_else(|| problem("its buffer has no uri".into()))?
        .to_string();
    if uri.contains(':') {
        return Err(problem(format!(
            "its buffer `{uri}` is not a file beside it"
        )));
    }
    let bin_path = path.parent().unwrap_or(Path::new(".")).join(&uri);
    let bin = std::fs::read(&bin_path).map_err(|source| DisplayUrdfError::Read {
        path: bin_path.clone(),
        source,
    })?;
    if let Some(buffer) = buffers[0].as_object_mut() {
        buffer.remove("uri");
    }
    let mut json_chunk =
        serde_json::to_vec(&gltf).map_err(|e| problem(format!("cannot write JSON: {e}")))?;
    // Chunks are 4-byte aligned: JSON padded with spaces, binary with zeros.
    while json_chunk.len() % 4 != 0 {
        json_chunk.push(b' ');
    }
    let mut bin_chunk = bin;
    while bin_chunk.len() % 4 != 0 {
        bin_chunk.push(0);
    }
    let total = 12 + 8 + json_chunk.len() + 8 + bin_chunk.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(GLB_MAGIC);
    out.extend_from_slice(&GLB_VERSION.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json_chunk.len() as u32).to_le_bytes());
    out.extend_from_slice(GLB_JSON_CHUNK);
    out.extend_from_slice(&json_chunk);
    out.extend_from_slice(&(bin_chunk.len() as u32).to_le_bytes());
    out.extend_from_slice(GLB_BIN_CHUNK);
    out.extend_from_slice(&bin_chunk);
    Ok(out)
}
