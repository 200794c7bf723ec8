//! A robot loaded through its profile: the profile read, its URDF parsed, every mesh URI
//! resolved to a file (a missing one is an error naming the URI), the robot model built and
//! checked against the profile; and, on demand, the convex collision parts the profile asks for,
//! through the disk cache.

use std::path::{Path, PathBuf};

use crate::collision_cache::{CacheOutcome, CollisionCache, CollisionCacheError};
use crate::convex_parts::{Approximation, ConvexParts};
use crate::error::RobotError;
use crate::model::RobotModel;
use crate::package::{MeshError, MeshResolver};
use crate::profile::{CollisionShape, ProfileError, RobotProfile};
use crate::urdf_rs;

/// Largest URDF read, bytes: the published robot's is 34 kB.
pub const MAX_URDF_BYTES: u64 = 16 << 20;

/// Why a robot cannot be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The profile is unreadable, invalid, or does not fit its URDF.
    #[error(transparent)]
    Profile(#[from] ProfileError),
    /// The URDF cannot be read.
    #[error("URDF {}: cannot read it", path.display())]
    ReadUrdf {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The URDF is larger than [`MAX_URDF_BYTES`].
    #[error("URDF {}: {bytes} bytes is more than the limit of {MAX_URDF_BYTES}", path.display())]
    UrdfTooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        bytes: u64,
    },
    /// The URDF does not parse or its model is invalid.
    #[error(transparent)]
    Model(#[from] RobotError),
    /// A mesh URI does not lead to a readable file.
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

/// A robot read through its profile.
#[derive(Debug, Clone)]
pub struct LoadedRobot {
    /// The profile, its paths made relative to the working directory.
    pub profile: RobotProfile,
    /// The model, checked against the profile; its URDF holds the resolved mesh paths.
    pub model: RobotModel,
    /// The URDF with every mesh filename replaced by the absolute path of its file.
    pub urdf: urdf_rs::Robot,
}

/// Reads the profile at `profile_path`, then its URDF, resolving every mesh (see the module).
pub fn load(profile_path: &Path) -> Result<LoadedRobot, LoadError> {
    let profile = RobotProfile::load(profile_path)?;
    let path = &profile.urdf;
    let read = |source| LoadError::ReadUrdf {
        path: path.clone(),
        source,
    };
    let bytes = std::fs::metadata(path).map_err(read)?.len();
    if bytes > MAX_URDF_BYTES {
        return Err(LoadError::UrdfTooLarge {
            path: path.clone(),
            bytes,
        });
    }
    let xml = std::fs::read_to_string(path).map_err(read)?;
    let source = path.display().to_string();
    let mut urdf = urdf_rs::read_from_string(&xml).map_err(|e| RobotError::Parse {
        file: source.clone(),
        source: e,
    })?;
    let urdf_dir = path.parent().unwrap_or(Path::new("."));
    MeshResolver::new(urdf_dir, profile.packages.clone()).resolve_robot(&mut urdf)?;
    let model = RobotModel::from_urdf(&urdf, &source)?;
    profile.check_model(&model, &profile_path.display().to_string())?;
    Ok(LoadedRobot {
        profile,
        model,
        urdf,
    })
}

/// The convex parts of one collision mesh of a link.
#[derive(Debug, Clone)]
pub struct LinkCollision {
    /// The link.
    pub link: String,
    /// Which of the link's `<collision>` elements, in URDF order.
    pub collision: usize,
    /// The mesh file.
    pub mesh: PathBuf,
    /// The URDF's per-axis scale of the mesh.
    pub scale: [f64; 3],
    /// How it was made convex.
    pub approximation: Approximation,
    /// The parts, in the mesh's frame (unscaled).
    pub parts: ConvexParts,
    /// Whether they came from the cache.
    pub outcome: CacheOutcome,
}

/// Every mesh the profile makes convex, with where the parts came from.
#[derive(Debug, Clone, Default)]
pub struct ConvexCollision {
    /// One entry per collision mesh of a link whose profile says hull or decomposition.
    pub meshes: Vec<LinkCollision>,
}

impl ConvexCollision {
    /// How many meshes were read from the cache.
    pub fn cache_hits(&self) -> usize {
        self.meshes.iter().filter(|m| m.outcome.is_hit()).count()
    }

    /// How many meshes were computed (no entry, or an entry refused).
    pub fn computed(&self) -> usize {
        self.meshes.len() - self.cache_hits()
    }
}

impl LoadedRobot {
    /// The approximation the profile gives `link`'s meshes, if any.
    pub fn approximation(&self, link: &str) -> Option<Approximation> {
        match self.profile.collision.of(link) {
            CollisionShape::AsWritten => None,
            CollisionShape::ConvexHull => Some(Approximation::ConvexHull),
            CollisionShape::ConvexDecomposition => Some(Approximation::ConvexDecomposition(
                self.profile.collision.vhacd,
            )),
        }
    }

    /// The convex parts of every collision mesh whose link the profile makes convex, from
    /// `cache` or computed into it. Primitive shapes (boxes, cylinders) are convex already and
    /// stay as written.
    pub fn convex_collision(
        &self,
        cache: &CollisionCache,
    ) -> Result<ConvexCollision, CollisionCacheError> {
        let mut meshes = Vec::new();
        for link in &self.urdf.links {
            let Some(approximation) = self.approximation(&link.name) else {
                continue;
            };
            for (index, collision) in link.collision.iter().enumerate() {
                let urdf_rs::Geometry::Mesh { filename, scale } = &collision.geometry else {
                    continue;
                };
                let mesh = PathBuf::from(filename);
                let (parts, outcome) = cache.convex_parts(&mesh, &approximation)?;
                meshes.push(LinkCollision {
                    link: link.name.clone(),
                    collision: index,
                    mesh,
                    scale: scale.map_or([1.0; 3], |s| s.0),
                    approximation,
                    parts,
                    outcome,
                });
            }
        }
        Ok(ConvexCollision { meshes })
    }
}
