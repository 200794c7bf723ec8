//! The collision cache on small meshes: a key per mesh content and setting, entries of another
//! format refused, a mesh with no volume an error (not a panic), an unusable folder an error
//! naming `NEATFIELD_CACHE`.

use std::path::{Path, PathBuf};

use robot::collision_cache::{CacheOutcome, CollisionCache, CollisionCacheError, CACHE_ENV};
use robot::convex_parts::{Approximation, VhacdSettings};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("robot-collision-cache")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// A unit cube as OBJ, its faces as quads.
const CUBE: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

#[test]
fn a_changed_mesh_or_setting_is_a_new_entry_and_another_format_is_refused() {
    let dir = scratch("keys");
    let mesh = dir.join("cube.obj");
    std::fs::write(&mesh, CUBE).expect("write");
    let cache = CollisionCache::new(dir.join("cache"));
    let hull = Approximation::ConvexHull;
    let (parts, outcome) = cache.convex_parts(&mesh, &hull).expect("hull");
    assert_eq!(outcome, CacheOutcome::Computed);
    assert_eq!(parts.len(), 1);
    assert_eq!(parts.parts[0].vertices.len(), 8, "the cube's corners");
    assert!(cache.convex_parts(&mesh, &hull).expect("hit").1.is_hit());

    // The same cube with a comment: other bytes, another key.
    std::fs::write(&mesh, format!("# edited\n{CUBE}")).expect("write");
    assert_eq!(
        cache.convex_parts(&mesh, &hull).expect("hull").1,
        CacheOutcome::Computed
    );
    let decomposed = Approximation::ConvexDecomposition(VhacdSettings::default());
    assert_eq!(
        cache.convex_parts(&mesh, &decomposed).expect("VHACD").1,
        CacheOutcome::Computed
    );

    // An entry of another format is not trusted, even though its parts and checksum are whole.
    let bytes = std::fs::read(&mesh).expect("mesh");
    let entry = cache.entry_path(&bytes, &hull);
    let mut json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&entry).expect("entry")).expect("JSON");
    json["format"] = serde_json::json!(robot::collision_cache::ENTRY_FORMAT + 1);
    std::fs::write(&entry, serde_json::to_vec(&json).expect("JSON")).expect("write");
    match cache.convex_parts(&mesh, &hull).expect("recomputed").1 {
        CacheOutcome::Recomputed { reason } => assert!(reason.contains("format"), "{reason}"),
        other => panic!("expected a recomputation, got {other:?}"),
    }
}

#[test]
fn a_mesh_without_volume_is_an_error() {
    let dir = scratch("flat");
    let mesh = dir.join("flat.obj");
    std::fs::write(&mesh, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n").expect("write");
    let cache = CollisionCache::new(dir.join("cache"));
    for approximation in [
        Approximation::ConvexHull,
        Approximation::ConvexDecomposition(VhacdSettings::default()),
    ] {
        match cache.convex_parts(&mesh, &approximation) {
            Err(e @ CollisionCacheError::NoPart { .. }) => {
                assert!(e.to_string().contains("flat.obj"), "{e}")
            }
            other => panic!("{approximation:?}: expected no part, got {other:?}"),
        }
    }
}

#[test]
fn a_cache_folder_that_cannot_be_made_is_an_error_naming_the_variable() {
    let dir = scratch("blocked");
    let mesh = dir.join("cube.obj");
    std::fs::write(&mesh, CUBE).expect("write");
    let blocker = dir.join("a-file");
    std::fs::write(&blocker, b"").expect("write");
    let cache = CollisionCache::new(blocker.join("cache"));
    match cache.convex_parts(&mesh, &Approximation::ConvexHull) {
        Err(e @ CollisionCacheError::CreateDir { .. }) => {
            assert!(e.to_string().contains(CACHE_ENV), "{e}")
        }
        other => panic!("expected a folder error, got {other:?}"),
    }
}
