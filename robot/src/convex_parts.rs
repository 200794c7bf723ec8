//! A collision mesh turned into convex parts, the shapes rapier collides fastest and most
//! robustly: its convex hull, or an approximate convex decomposition (parry's VHACD) when one hull
//! would fill the link's hollows. The parts are plain vertex and triangle lists, so they can be
//! cached on disk ([`crate::collision_cache`]) and made into rapier shapes when a scene is built.

use rapier3d::math::{Pose as RapierPose, Vector};
use rapier3d::parry::transformation::try_convex_hull;
use rapier3d::parry::transformation::vhacd::{VHACDParameters, VHACD};
use rapier3d::parry::transformation::voxelization::FillMode;
use rapier3d::prelude::SharedShape;
use serde::{Deserialize, Serialize};

use crate::mesh_file::TriangleMesh;

/// Fewest vertices of a convex part with volume (a tetrahedron).
const MIN_PART_VERTICES: usize = 4;
/// Fewest triangles of a closed convex part (a tetrahedron).
const MIN_PART_TRIANGLES: usize = 4;
/// Smallest volume of a convex part, m^3 (a 0.1 mm cube): a flat mesh's hull is two-sided and
/// encloses nothing. The vendored meshes' smallest part is far larger (~1e-5 m^3).
const MIN_PART_VOLUME_M3: f64 = 1e-12;
/// Largest voxel grid resolution accepted: VHACD's memory and time grow with its cube.
pub const MAX_VHACD_RESOLUTION: u32 = 512;

/// The VHACD parameters (parry's `VHACDParameters`, written out so that a change of parry's
/// defaults cannot silently change what a cache entry means). The defaults are parry's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VhacdSettings {
    /// Voxels along the mesh's longest side.
    pub resolution: u32,
    /// Largest concavity a part may keep, relative to the mesh's size (0..1).
    pub concavity: f32,
    /// Most parts per mesh.
    pub max_convex_hulls: u32,
    /// Bias toward cuts along symmetry planes (0..1).
    pub alpha: f32,
    /// Bias toward cuts along revolution axes (0..1).
    pub beta: f32,
    /// Voxel stride when searching cutting planes (1 = every voxel).
    pub plane_downsampling: u32,
    /// Voxel stride when building the parts' hulls during the search.
    pub convex_hull_downsampling: u32,
    /// Approximate hulls during the search (faster; the final hulls are exact).
    pub convex_hull_approximation: bool,
}

impl Default for VhacdSettings {
    fn default() -> Self {
        let p = VHACDParameters::default();
        Self {
            resolution: p.resolution,
            concavity: p.concavity,
            max_convex_hulls: p.max_convex_hulls,
            alpha: p.alpha,
            beta: p.beta,
            plane_downsampling: p.plane_downsampling,
            convex_hull_downsampling: p.convex_hull_downsampling,
            convex_hull_approximation: p.convex_hull_approximation,
        }
    }
}

impl VhacdSettings {
    /// Every setting outside its range, named.
    pub fn problems(&self) -> Vec<String> {
        let mut problems = Vec::new();
        if !(1..=MAX_VHACD_RESOLUTION).contains(&self.resolution) {
            problems.push(format!(
                "collision.vhacd.resolution {} must be 1 to {MAX_VHACD_RESOLUTION}",
                self.resolution
            ));
        }
        for (name, v) in [
            ("concavity", self.concavity),
            ("alpha", self.alpha),
            ("beta", self.beta),
        ] {
            if !(0.0..=1.0).contains(&v) {
                problems.push(format!("collision.vhacd.{name} {v} must be within 0..1"));
            }
        }
        for (name, v) in [
            ("max_convex_hulls", self.max_convex_hulls),
            ("plane_downsampling", self.plane_downsampling),
            ("convex_hull_downsampling", self.convex_hull_downsampling),
        ] {
            if v == 0 {
                problems.push(format!("collision.vhacd.{name} must be at least 1"));
            }
        }
        problems
    }

    fn parameters(&self) -> VHACDParameters {
        VHACDParameters {
            resolution: self.resolution,
            concavity: self.concavity,
            max_convex_hulls: self.max_convex_hulls,
            alpha: self.alpha,
            beta: self.beta,
            plane_downsampling: self.plane_downsampling,
            convex_hull_downsampling: self.convex_hull_downsampling,
            convex_hull_approximation: self.convex_hull_approximation,
            fill_mode: FillMode::FloodFill {
                detect_cavities: false,
            },
        }
    }
}

/// How a mesh is made convex.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub enum Approximation {
    /// One part: the mesh's convex hull.
    ConvexHull,
    /// Several parts, from VHACD with these settings.
    ConvexDecomposition(VhacdSettings),
}

/// One convex part: its hull's vertices (m, in the mesh file's frame) and triangles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConvexPart {
    /// The hull's vertices: parry's f32 values widened to f64, which JSON carries exactly (an
    /// f32 written as text and read back through f64 could round differently).
    pub vertices: Vec<[f64; 3]>,
    /// The hull's triangles, indexing `vertices`, outward-facing.
    pub triangles: Vec<[u32; 3]>,
}

impl ConvexPart {
    /// What makes the part unusable, if anything: too few vertices or triangles, a coordinate
    /// that is not finite, an index past the vertices.
    pub fn problem(&self) -> Option<String> {
        if self.vertices.len() < MIN_PART_VERTICES || self.triangles.len() < MIN_PART_TRIANGLES {
            return Some(format!(
                "a part has {} vertices and {} triangles; a solid needs at least {MIN_PART_VERTICES} and {MIN_PART_TRIANGLES}",
                self.vertices.len(),
                self.triangles.len()
            ));
        }
        if !self.vertices.iter().flatten().all(|v| v.is_finite()) {
            return Some("a vertex is not finite".into());
        }
        let n = self.vertices.len();
        if self.triangles.iter().flatten().any(|&i| i as usize >= n) {
            return Some(format!("a triangle indexes past the {n} vertices"));
        }
        let volume = self.volume();
        if volume.abs() < MIN_PART_VOLUME_M3 {
            return Some(format!("a part encloses {volume:e} m^3: it is flat"));
        }
        None
    }

    /// The enclosed volume, m^3 (signed: positive for outward-facing triangles), as the sum of
    /// the tetrahedra the triangles span with the origin. Indices must be in range.
    fn volume(&self) -> f64 {
        let v = |i: u32| nalgebra::Vector3::from(self.vertices[i as usize]);
        self.triangles
            .iter()
            .map(|&[a, b, c]| v(a).dot(&v(b).cross(&v(c))) / 6.0)
            .sum()
    }
}

/// A mesh's convex parts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConvexParts {
    /// The parts; never empty.
    pub parts: Vec<ConvexPart>,
}

/// Why a mesh gives no convex parts: it is flat or has too few distinct points.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("no convex part: {0}")]
pub struct NoConvexPart(pub String);

impl ConvexParts {
    /// Computes the parts of `mesh`.
    pub fn compute(
        mesh: &TriangleMesh,
        approximation: &Approximation,
    ) -> Result<Self, NoConvexPart> {
        let points: Vec<Vector> = mesh.vertices.iter().map(|&p| Vector::from(p)).collect();
        let parts = match approximation {
            Approximation::ConvexHull => {
                let (vertices, triangles) = try_convex_hull(&points)
                    .map_err(|e| NoConvexPart(format!("convex hull: {e:?}")))?;
                vec![part(vertices, triangles)]
            }
            Approximation::ConvexDecomposition(settings) => {
                // parry's exact hulls panic on a degenerate part (flat, or too few points); a
                // malformed mesh is an error here, not the end of the process.
                let decompose = || {
                    let vhacd =
                        VHACD::decompose(&settings.parameters(), &points, &mesh.triangles, true);
                    vhacd.compute_exact_convex_hulls(&points, &mesh.triangles)
                };
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(decompose))
                    .map_err(|_| NoConvexPart("VHACD failed on a degenerate part".into()))?
                    .into_iter()
                    .map(|(vertices, triangles)| part(vertices, triangles))
                    .filter(|p| p.problem().is_none())
                    .collect()
            }
        };
        let parts = Self { parts };
        match parts.problem() {
            Some(problem) => Err(NoConvexPart(problem)),
            None => Ok(parts),
        }
    }

    /// What makes the parts unusable, if anything (see [`ConvexPart::problem`]).
    pub fn problem(&self) -> Option<String> {
        if self.parts.is_empty() {
            return Some("no parts".into());
        }
        self.parts.iter().find_map(ConvexPart::problem)
    }

    /// The number of parts.
    pub fn len(&self) -> usize {
        self.parts.len()
    }

    /// Whether there are no parts (never, for parts from [`ConvexParts::compute`]).
    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// The parts as one rapier shape (a compound of convex polyhedra) in the mesh's frame,
    /// scaled per axis by the URDF's `scale`; `None` if a part is not a convex polyhedron parry
    /// accepts or a scale is not a positive number.
    pub fn shape(&self, scale: [f64; 3]) -> Option<SharedShape> {
        if !scale.iter().all(|s| s.is_finite() && *s > 0.0) {
            return None;
        }
        let s = Vector::new(scale[0] as f32, scale[1] as f32, scale[2] as f32);
        let mut shapes = Vec::with_capacity(self.parts.len());
        for p in &self.parts {
            let vertices = p
                .vertices
                .iter()
                .map(|v| Vector::new(v[0] as f32, v[1] as f32, v[2] as f32) * s)
                .collect();
            let convex = SharedShape::convex_mesh(vertices, &p.triangles)?;
            shapes.push((RapierPose::IDENTITY, convex));
        }
        Some(SharedShape::compound(shapes))
    }
}

fn part(vertices: Vec<Vector>, triangles: Vec<[u32; 3]>) -> ConvexPart {
    ConvexPart {
        vertices: vertices
            .iter()
            .map(|v| v.to_array().map(f64::from))
            .collect(),
        triangles,
    }
}
