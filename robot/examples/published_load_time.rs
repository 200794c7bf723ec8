//! Times loading the published robot through its profile and making its collision meshes
//! convex: once with an empty cache (every hull and decomposition computed), then again from it.
//!
//! `cargo run --release -p robot --example published_load_time [-- CACHE_DIR]`; the cache folder
//! (default: a fresh one under the system's temporary folder) is emptied first.

use std::path::{Path, PathBuf};
use std::time::Instant;

use robot::collision_cache::CollisionCache;

/// The published robot's profile, relative to the crate.
const PROFILE: &str = "robots/iiwa14-rg2-published/iiwa14-rg2-published.toml";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args_os()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("neatfield-load-time"));
    if dir.exists() {
        std::fs::remove_dir_all(&dir)?;
    }
    let cache = CollisionCache::new(&dir);
    let profile = Path::new(env!("CARGO_MANIFEST_DIR")).join(PROFILE);
    for run in ["cold", "cached"] {
        let start = Instant::now();
        let robot = robot::load(&profile)?;
        let loaded = start.elapsed();
        let collision = robot.convex_collision(&cache)?;
        let total = start.elapsed();
        let parts: usize = collision.meshes.iter().map(|m| m.parts.len()).sum();
        println!(
            "{run}: load {:.3} s, convex parts {:.3} s, total {:.3} s; {} meshes ({} computed, {} cached), {parts} parts",
            loaded.as_secs_f64(),
            (total - loaded).as_secs_f64(),
            total.as_secs_f64(),
            collision.meshes.len(),
            collision.computed(),
            collision.cache_hits(),
        );
        if run == "cold" {
            for m in &collision.meshes {
                let name = m.mesh.file_name().unwrap_or_default().to_string_lossy();
                println!("  {:<22} {name:<18} {} part(s)", m.link, m.parts.len());
            }
        }
    }
    Ok(())
}
