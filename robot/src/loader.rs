//! A robot loaded through its profile: the profile read, its URDF parsed, every mesh URI
//! resolved to a file (a missing one is an error naming the URI), the robot model built and
//! checked against the profile; and, on demand, the convex collision parts the profile asks for,
//! through the disk cache.

use std::path::{Path, PathBuf};

use crate::chain::Chain;
use crate::collision_cache::{CacheOutcome, CollisionCache, CollisionCacheError};
use crate::convex_parts::{Approximation, ConvexParts};
use crate::error::RobotError;
use crate::model::UrdfModel;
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
    /// A collision mesh cannot be made convex.
    #[error(transparent)]
    Collision(#[from] crate::mesh_colliders::MeshColliderError),
}

/// A robot read through its profile.
#[derive(Debug, Clone)]
pub struct Description {
    /// The profile, its paths made relative to the working directory.
    pub profile: RobotProfile,
    /// The model, checked against the profile; its URDF holds the resolved mesh paths.
    pub model: UrdfModel,
    /// The URDF with every mesh filename replaced by the absolute path of its file.
    pub urdf: urdf_rs::Robot,
    /// The URDF as written (recordings carry it).
    pub urdf_text: String,
    /// The colliders standing in for its convex-made meshes ([`Description::prepare_mesh_colliders`]).
    pub(crate) mesh_colliders: Vec<crate::mesh_colliders::MeshCollider>,
    /// The gripper's linkage, found on first use ([`Description::linkage`]).
    pub(crate) linkage: std::sync::OnceLock<std::sync::Arc<crate::linkage::Linkage>>,
    /// The URDF a viewer draws, made on first use ([`Description::display_urdf`]).
    pub(crate) display_urdf: std::sync::OnceLock<std::sync::Arc<str>>,
}

/// Reads the profile at `profile_path`, then its URDF, resolving every mesh (see the module).
pub fn load(profile_path: &Path) -> Result<Description, LoadError> {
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
    let origin = profile_path.display().to_string();
    let urdf_dir = path.parent().unwrap_or(Path::new(".")).to_path_buf();
    assemble(profile, &origin, &xml, &urdf_dir)
}

/// A robot from a profile's and a URDF's text (a robot compiled into the binary): `origin` and
/// the profile's `urdf` name them in messages; relative mesh paths start from `urdf_dir`.
pub fn load_text(
    profile_text: &str,
    origin: &str,
    urdf_text: &str,
    urdf_dir: &Path,
) -> Result<Description, LoadError> {
    let profile = RobotProfile::from_toml(profile_text, origin)?;
    assemble(profile, origin, urdf_text, urdf_dir)
}

/// The URDF parsed, its meshes resolved, its model built and checked against the profile.
fn assemble(
    profile: RobotProfile,
    origin: &str,
    xml: &str,
    urdf_dir: &Path,
) -> Result<Description, LoadError> {
    let source = profile.urdf.display().to_string();
    let mut urdf = urdf_rs::read_from_string(xml).map_err(|e| RobotError::Parse {
        file: source.clone(),
        source: e,
    })?;
    MeshResolver::new(urdf_dir, profile.packages.clone()).resolve_robot(&mut urdf)?;
    let model = UrdfModel::from_urdf(&urdf, &source)?;
    profile.check_model(&model, origin)?;
    Ok(Description {
        profile,
        model,
        urdf,
        urdf_text: xml.to_string(),
        mesh_colliders: Vec::new(),
        linkage: std::sync::OnceLock::new(),
        display_urdf: std::sync::OnceLock::new(),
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

impl Description {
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

/// One joint of the gripper: the driver, or a joint that follows another.
#[derive(Debug, Clone, PartialEq)]
pub struct GripperJoint {
    /// The URDF joint.
    pub name: String,
    /// For a follower: the joint it follows, the gain and the offset (`<mimic>` or the profile).
    pub follows: Option<(String, f64, f64)>,
}

impl Description {
    /// The gripper as a linkage (see [`crate::linkage`]), found once and then shared.
    pub fn linkage(&self) -> Result<std::sync::Arc<crate::linkage::Linkage>, RobotError> {
        if let Some(linkage) = self.linkage.get() {
            return Ok(linkage.clone());
        }
        let linkage = std::sync::Arc::new(crate::linkage::Linkage::of(self)?);
        Ok(self.linkage.get_or_init(|| linkage).clone())
    }

    /// The robot's name, as `--robot` and recordings give it.
    pub fn name(&self) -> &str {
        &self.profile.name
    }

    /// The arm from its base link to the tool-centre point, checked to move exactly the
    /// profile's arm joints in their order.
    pub fn tool_chain(&self) -> Result<Chain, RobotError> {
        self.arm_chain(&self.profile.arm.tcp_link)
    }

    /// The arm from its base link to the flange, checked like [`Description::tool_chain`].
    pub fn flange_chain(&self) -> Result<Chain, RobotError> {
        self.arm_chain(&self.profile.arm.flange_link)
    }

    fn arm_chain(&self, tip: &str) -> Result<Chain, RobotError> {
        let chain = self.model.chain(&self.profile.arm.base_link, tip)?;
        let moving = chain.joint_names();
        if moving != self.profile.arm.joints {
            return Err(RobotError::Invalid {
                file: self.model.source().to_string(),
                element: format!("the chain {} -> {tip}", self.profile.arm.base_link),
                problem: format!(
                    "moves the joints {moving:?}, not the profile's arm.joints {:?}",
                    self.profile.arm.joints
                ),
            });
        }
        Ok(chain)
    }

    /// The gripper's joints: the driver first, then every joint that follows it, directly or
    /// through another follower, by the URDF's `<mimic>` or the profile's `gripper.mimic`, in
    /// URDF order.
    pub fn gripper_joints(&self) -> Vec<GripperJoint> {
        let driver = &self.profile.gripper.driver;
        let leader_of = |name: &str| -> Option<(String, f64, f64)> {
            if let Some(m) = self.profile.gripper.mimic.iter().find(|m| m.joint == name) {
                return Some((m.follows.clone(), m.multiplier, m.offset));
            }
            let joint = self.model.joint(name)?;
            let m = joint.mimic.as_ref()?;
            Some((m.joint.clone(), m.multiplier, m.offset))
        };
        let mut joints = vec![GripperJoint {
            name: driver.clone(),
            follows: None,
        }];
        // A follower of a follower is found once its leader is in; the chain is at most as long
        // as the model has joints.
        for _ in 0..self.model.joints().len() {
            let before = joints.len();
            for joint in self.model.joints() {
                if joints.iter().any(|j| j.name == joint.name) {
                    continue;
                }
                if let Some(follows) = leader_of(&joint.name) {
                    if joints.iter().any(|j| j.name == follows.0) {
                        joints.push(GripperJoint {
                            name: joint.name.clone(),
                            follows: Some(follows),
                        });
                    }
                }
            }
            if joints.len() == before {
                break;
            }
        }
        let order = |name: &str| self.model.joints().iter().position(|j| j.name == name);
        joints[1..].sort_by_key(|j| order(&j.name));
        joints
    }
}
