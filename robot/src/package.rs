//! Mesh URIs of a published URDF resolved to files without ROS: `package://NAME/...` from a
//! robot profile's package map or the nearest `package.xml` named NAME, `file://` and relative
//! paths as written. A mesh that cannot be found is an error naming the URI and every folder
//! tried; it is never dropped (rapier3d-urdf silently drops a `package://` mesh it cannot open).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The scheme of a ROS package URI.
const PACKAGE_SCHEME: &str = "package://";
/// The scheme of a file URI.
const FILE_SCHEME: &str = "file://";
/// The manifest that names a ROS package's folder.
const PACKAGE_MANIFEST: &str = "package.xml";
/// How many folders above the URDF's the search for a `package.xml` goes: a description sits a
/// few levels inside its package, and an unbounded walk would reach the file system's root.
pub const PACKAGE_SEARCH_DEPTH: usize = 6;

/// Why a mesh URI does not lead to a readable file.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// No folder is known for the URI's package.
    #[error(
        "mesh `{uri}`: no folder for package `{package}` (looked for a package.xml naming it in {}); \
         map it in the robot profile's [packages]",
        list(tried)
    )]
    UnknownPackage {
        /// The URI as written.
        uri: String,
        /// The package it names.
        package: String,
        /// The folders searched.
        tried: Vec<PathBuf>,
    },
    /// The URI resolves to a path with no file.
    #[error("mesh `{uri}` not found: tried {}", list(tried))]
    Missing {
        /// The URI as written.
        uri: String,
        /// The paths tried, in order.
        tried: Vec<PathBuf>,
    },
    /// The file exists but cannot be read.
    #[error("mesh `{uri}` at {path}: cannot read it")]
    Unreadable {
        /// The URI as written.
        uri: String,
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A URI with a scheme other than package:// or file://.
    #[error("mesh `{uri}`: only package://, file:// and relative paths are supported")]
    UnsupportedScheme {
        /// The URI as written.
        uri: String,
    },
}

fn list(paths: &[PathBuf]) -> String {
    if paths.is_empty() {
        return "nothing".to_string();
    }
    paths
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Where a URDF's meshes are looked for: its own folder (for relative paths and the search for
/// `package.xml`) and the package map of its profile.
#[derive(Debug, Clone)]
pub struct MeshResolver {
    urdf_dir: PathBuf,
    packages: BTreeMap<String, PathBuf>,
}

impl MeshResolver {
    /// A resolver for a URDF in `urdf_dir`, with `packages` mapping package names to folders.
    pub fn new(urdf_dir: impl Into<PathBuf>, packages: BTreeMap<String, PathBuf>) -> Self {
        Self {
            urdf_dir: urdf_dir.into(),
            packages,
        }
    }

    /// The readable file `uri` names.
    pub fn resolve(&self, uri: &str) -> Result<PathBuf, MeshError> {
        let tried = if let Some(rest) = uri.strip_prefix(PACKAGE_SCHEME) {
            let (package, inside) = rest.split_once('/').unwrap_or((rest, ""));
            vec![self.package_dir(uri, package)?.join(inside)]
        } else if let Some(path) = uri.strip_prefix(FILE_SCHEME) {
            vec![PathBuf::from(path)]
        } else if uri.contains("://") {
            return Err(MeshError::UnsupportedScheme {
                uri: uri.to_string(),
            });
        } else {
            vec![self.urdf_dir.join(uri)]
        };
        let Some(found) = tried.iter().find(|p| p.is_file()) else {
            return Err(MeshError::Missing {
                uri: uri.to_string(),
                tried,
            });
        };
        // Opened here, so an unreadable mesh fails with its URI rather than deep in a loader.
        std::fs::File::open(found).map_err(|source| MeshError::Unreadable {
            uri: uri.to_string(),
            path: found.clone(),
            source,
        })?;
        Ok(found.clone())
    }

    /// The folder of `package`: the profile's map first, else the nearest folder at or above the
    /// URDF's whose `package.xml` (or whose child `package/package.xml`) names it.
    fn package_dir(&self, uri: &str, package: &str) -> Result<PathBuf, MeshError> {
        if let Some(dir) = self.packages.get(package) {
            return Ok(dir.clone());
        }
        let mut tried = Vec::new();
        for dir in self.urdf_dir.ancestors().take(PACKAGE_SEARCH_DEPTH + 1) {
            for candidate in [dir.to_path_buf(), dir.join(package)] {
                if manifest_names(&candidate.join(PACKAGE_MANIFEST), package) {
                    return Ok(candidate);
                }
            }
            tried.push(dir.to_path_buf());
        }
        Err(MeshError::UnknownPackage {
            uri: uri.to_string(),
            package: package.to_string(),
            tried,
        })
    }

    /// Rewrites every mesh of `robot` (visual and collision) to the absolute path of its file.
    pub fn resolve_robot(&self, robot: &mut crate::urdf_rs::Robot) -> Result<(), MeshError> {
        for link in &mut robot.links {
            let visuals = link.visual.iter_mut().map(|v| &mut v.geometry);
            let collisions = link.collision.iter_mut().map(|c| &mut c.geometry);
            for geometry in visuals.chain(collisions) {
                if let crate::urdf_rs::Geometry::Mesh { filename, .. } = geometry {
                    let path = self.resolve(filename)?;
                    *filename = absolute(&path).display().to_string();
                }
            }
        }
        Ok(())
    }
}

/// `path` made absolute against the working directory (left as is if that is unknown).
fn absolute(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

/// Whether the manifest at `path` exists and its `<name>` is `package`. A package.xml has one
/// top-level `<name>` element holding the package's name and nothing else.
fn manifest_names(path: &Path, package: &str) -> bool {
    let Ok(text) = std::fs::read_to_string(path) else {
        return false;
    };
    let name = text
        .split_once("<name>")
        .and_then(|(_, rest)| rest.split_once("</name>"))
        .map(|(name, _)| name.trim());
    name == Some(package)
}
