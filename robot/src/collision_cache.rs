//! Convex parts of collision meshes cached on disk, so a decomposition that takes seconds is
//! computed once per mesh and setting, not at every start.
//!
//! - Key: SHA-256 of the entry format, the [`Approximation`] (as JSON) and the mesh file's bytes;
//!   a changed mesh or setting is a new key, never a stale hit.
//! - Folder: `$NEATFIELD_CACHE/collision` if the variable is set, else
//!   `<system temp dir>/neatfield-cache/collision`; one JSON file per key (`<key>.json`).
//! - An entry is trusted only if it parses, names its key, and its checksum (SHA-256 of its
//!   parts' numbers) and parts check out; anything else is recomputed and rewritten.
//! - Writes go to a unique temporary file in the folder, then are renamed over the entry, so a
//!   reader never sees half a file and concurrent writers of one key leave one whole entry.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::convex_parts::{Approximation, ConvexParts, NoConvexPart};
use crate::mesh_file::{self, MeshFileError};

/// The environment variable naming the cache's root folder.
pub const CACHE_ENV: &str = "NEATFIELD_CACHE";
/// The cache's root under the system's temporary folder when [`CACHE_ENV`] is not set.
const TEMP_ROOT: &str = "neatfield-cache";
/// The collision cache's folder under the root.
const COLLISION_DIR: &str = "collision";
/// The entry format; bump it when the entry layout or the meaning of the parts changes (a parry
/// upgrade that changes VHACD's output included), so old entries become misses.
pub const ENTRY_FORMAT: u32 = 1;
/// Largest entry file read, bytes: an entry holds hull vertices, far below this.
const MAX_ENTRY_BYTES: u64 = 64 << 20;

/// Distinguishes the temporary files of concurrent writers within one process.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Why convex parts could not be had.
#[derive(Debug, thiserror::Error)]
pub enum CollisionCacheError {
    /// The mesh file cannot be read or parsed.
    #[error(transparent)]
    Mesh(#[from] MeshFileError),
    /// The mesh gives no convex part.
    #[error("mesh {}: {source}", path.display())]
    NoPart {
        /// The mesh file.
        path: PathBuf,
        /// Why.
        #[source]
        source: NoConvexPart,
    },
    /// The cache folder cannot be created.
    #[error("collision cache {}: cannot create the folder (set {CACHE_ENV} to another)", dir.display())]
    CreateDir {
        /// The folder.
        dir: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// An entry cannot be written.
    #[error("collision cache {}: cannot write the entry (set {CACHE_ENV} to another folder)", path.display())]
    Write {
        /// The entry (or its temporary file).
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The parts cannot be written as JSON (not expected: they are numbers).
    #[error("collision cache: cannot encode the parts")]
    Encode(#[source] serde_json::Error),
}

/// Where a mesh's parts came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CacheOutcome {
    /// A valid entry: nothing computed.
    Hit,
    /// No entry: computed and stored.
    Computed,
    /// An entry was there but refused (the reason says why): computed and stored over it.
    Recomputed {
        /// Why the entry was not trusted.
        reason: String,
    },
}

impl CacheOutcome {
    /// Whether the parts were read from the cache.
    pub fn is_hit(&self) -> bool {
        matches!(self, Self::Hit)
    }
}

/// One cache file.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    format: u32,
    key: String,
    approximation: Approximation,
    mesh_bytes: u64,
    checksum: String,
    parts: ConvexParts,
}

/// The on-disk cache of convex parts (see the module).
#[derive(Debug, Clone)]
pub struct CollisionCache {
    dir: PathBuf,
}

impl CollisionCache {
    /// A cache in `dir` (created when the first entry is written).
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self { dir: dir.into() }
    }

    /// The cache in `$NEATFIELD_CACHE/collision`, or under the system's temporary folder.
    pub fn from_env() -> Self {
        let root = std::env::var_os(CACHE_ENV)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
            .unwrap_or_else(|| std::env::temp_dir().join(TEMP_ROOT));
        Self::new(root.join(COLLISION_DIR))
    }

    /// The cache's folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The entry file for a mesh's bytes and an approximation.
    pub fn entry_path(&self, mesh_bytes: &[u8], approximation: &Approximation) -> PathBuf {
        self.dir
            .join(format!("{}.json", key(mesh_bytes, approximation)))
    }

    /// The convex parts of the mesh file at `mesh`, from the cache or computed (and stored).
    pub fn convex_parts(
        &self,
        mesh: &Path,
        approximation: &Approximation,
    ) -> Result<(ConvexParts, CacheOutcome), CollisionCacheError> {
        let bytes = mesh_file::read_bytes(mesh)?;
        let key = key(&bytes, approximation);
        let path = self.dir.join(format!("{key}.json"));
        let outcome = match read_entry(&path, &key) {
            Ok(parts) => return Ok((parts, CacheOutcome::Hit)),
            Err(Refused::Absent) => CacheOutcome::Computed,
            Err(Refused::Invalid(reason)) => CacheOutcome::Recomputed { reason },
        };
        let triangles = mesh_file::parse(mesh, &bytes)?;
        let parts = ConvexParts::compute(&triangles, approximation).map_err(|source| {
            CollisionCacheError::NoPart {
                path: mesh.to_path_buf(),
                source,
            }
        })?;
        let entry = Entry {
            format: ENTRY_FORMAT,
            key,
            approximation: *approximation,
            mesh_bytes: bytes.len() as u64,
            checksum: checksum(&parts),
            parts,
        };
        self.write_entry(&path, &entry)?;
        Ok((entry.parts, outcome))
    }

    /// Writes `entry` to a temporary file beside `path`, then renames it over `path`.
    fn write_entry(&self, path: &Path, entry: &Entry) -> Result<(), CollisionCacheError> {
        std::fs::create_dir_all(&self.dir).map_err(|source| CollisionCacheError::CreateDir {
            dir: self.dir.clone(),
            source,
        })?;
        let json = serde_json::to_vec(entry).map_err(CollisionCacheError::Encode)?;
        let temp = self.dir.join(format!(
            ".{}.{}.{}.tmp",
            entry.key,
            std::process::id(),
            TEMP_COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let write = |path: &Path| {
            let path = path.to_path_buf();
            move |source| CollisionCacheError::Write { path, source }
        };
        std::fs::write(&temp, &json).map_err(write(&temp))?;
        std::fs::rename(&temp, path).map_err(|source| {
            // The temporary file is useless now; its removal failing changes nothing.
            let _ = std::fs::remove_file(&temp);
            CollisionCacheError::Write {
                path: path.to_path_buf(),
                source,
            }
        })
    }
}

/// Why an entry was not used.
enum Refused {
    /// There is no entry.
    Absent,
    /// There is one, but it is not to be trusted.
    Invalid(String),
}

/// The parts of the entry at `path` if it is whole and is the entry of `key`.
fn read_entry(path: &Path, key: &str) -> Result<ConvexParts, Refused> {
    let bytes = match std::fs::metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(Refused::Absent),
        Err(e) => return Err(Refused::Invalid(format!("cannot read it: {e}"))),
        Ok(m) if m.len() > MAX_ENTRY_BYTES => {
            return Err(Refused::Invalid(format!("{} bytes is too large", m.len())))
        }
        Ok(_) => {
            std::fs::read(path).map_err(|e| Refused::Invalid(format!("cannot read it: {e}")))?
        }
    };
    let entry: Entry = serde_json::from_slice(&bytes)
        .map_err(|e| Refused::Invalid(format!("not an entry: {e}")))?;
    if entry.format != ENTRY_FORMAT {
        return Err(Refused::Invalid(format!(
            "format {} is not {ENTRY_FORMAT}",
            entry.format
        )));
    }
    if entry.key != key {
        return Err(Refused::Invalid("it names another key".into()));
    }
    if entry.checksum != checksum(&entry.parts) {
        return Err(Refused::Invalid(
            "its checksum does not match its parts".into(),
        ));
    }
    if let Some(problem) = entry.parts.problem() {
        return Err(Refused::Invalid(problem));
    }
    Ok(entry.parts)
}

/// The key of a mesh's bytes under an approximation, as lowercase hex.
fn key(mesh_bytes: &[u8], approximation: &Approximation) -> String {
    let mut hasher = Sha256::new();
    hasher.update(format!("neatfield collision entry {ENTRY_FORMAT}\0").as_bytes());
    // A derived Serialize of numbers and names cannot fail; a failure would only lose the
    // settings from the key, so it is written as its Debug text instead.
    let settings = serde_json::to_vec(approximation)
        .unwrap_or_else(|_| format!("{approximation:?}").into_bytes());
    hasher.update(&settings);
    hasher.update(b"\0");
    hasher.update(mesh_bytes);
    hex(&hasher.finalize())
}

/// SHA-256 of the parts' numbers (little-endian), so a damaged entry is seen as damaged.
fn checksum(parts: &ConvexParts) -> String {
    let mut hasher = Sha256::new();
    for part in &parts.parts {
        hasher.update((part.vertices.len() as u64).to_le_bytes());
        for v in part.vertices.iter().flatten() {
            hasher.update(v.to_le_bytes());
        }
        hasher.update((part.triangles.len() as u64).to_le_bytes());
        for i in part.triangles.iter().flatten() {
            hasher.update(i.to_le_bytes());
        }
    }
    hex(&hasher.finalize())
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}
