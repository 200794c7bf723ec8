//! The robots neatfield ships, by name, and any robot given by its profile file: what
//! `--robot NAME|FILE` and `scene.robot.model` name. A robot is loaded once per process and
//! shared, so that episodes do not parse URDFs or read collision caches again: its mesh colliders
//! are made (through the disk cache) as it is loaded.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::{Arc, Mutex, OnceLock};

use crate::collision_cache::CollisionCache;
use crate::description::{IIWA14_RG2_PROFILE, IIWA14_RG2_PROFILE_PATH, IIWA14_RG2_URDF};
use crate::loader::{load, load_text, Description, LoadError};

/// neatfield's own model of the iiwa 14 with the RG2 (primitive shapes), compiled in.
pub const PRIMITIVE: &str = "iiwa14-rg2-primitive";

/// Drake's iiwa 14 and Osaka's RG2 with their published meshes, vendored in the repository.
pub const PUBLISHED: &str = "iiwa14-rg2-published";

/// The robot of a scene that names none.
pub const DEFAULT: &str = PRIMITIVE;

/// Every shipped robot's name, with what it is.
pub const NAMES: [(&str, &str); 2] = [
    (
        PRIMITIVE,
        "neatfield's iiwa 14 with an RG2: boxes and cylinders (the default)",
    ),
    (
        PUBLISHED,
        "Drake's iiwa 14 and Osaka's RG2: published meshes, vendored with their licences",
    ),
];

/// The published robot's profile in the checkout it was built from (its meshes are files).
const PUBLISHED_PROFILE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/robots/iiwa14-rg2-published/iiwa14-rg2-published.toml"
);

/// The robot `name_or_file` names: a shipped robot's name, else a profile file. Loaded once per
/// process; a failed load is not kept, so a fixed file is read again.
pub fn resolve(name_or_file: &str) -> Result<Arc<Description>, LoadError> {
    static LOADED: OnceLock<Mutex<BTreeMap<String, Arc<Description>>>> = OnceLock::new();
    let loaded = LOADED.get_or_init(Default::default);
    // A poisoned lock only means another thread panicked while inserting; the map is intact.
    if let Some(robot) = loaded
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .get(name_or_file)
    {
        return Ok(robot.clone());
    }
    let mut robot = match name_or_file {
        PRIMITIVE => load_text(
            IIWA14_RG2_PROFILE,
            IIWA14_RG2_PROFILE_PATH,
            IIWA14_RG2_URDF,
            Path::new("."),
        )?,
        PUBLISHED => load(Path::new(PUBLISHED_PROFILE))?,
        file => load(Path::new(file))?,
    };
    robot.prepare_mesh_colliders(&CollisionCache::from_env())?;
    let robot = Arc::new(robot);
    loaded
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .insert(name_or_file.to_string(), robot.clone());
    Ok(robot)
}
