//! The colliders physics gives the links whose meshes the profile makes convex: each mesh's
//! convex parts (from the disk cache) as one rapier compound, scaled and placed at its
//! `<collision>` origin. Made once per loaded robot, then shared by every episode's world.

use rapier3d::prelude::SharedShape;

use crate::collision_cache::{CollisionCache, CollisionCacheError};
use crate::error::RobotError;
use crate::loader::{ConvexCollision, Description};
use crate::model::read_pose;
use crate::urdf_rs;
use crate::Pose;

/// One convex-made mesh of a link, ready for a world.
#[derive(Debug, Clone)]
pub struct MeshCollider {
    /// The link.
    pub link: String,
    /// Which of the link's `<collision>` elements, in URDF order.
    pub collision: usize,
    /// The `<collision>` origin in the link frame.
    pub origin: Pose,
    /// The parts as one compound, scaled, in the origin's frame.
    pub shape: SharedShape,
    /// The parts' vertices in the link frame (scaled and placed): the gripper's pads are found
    /// among them.
    pub points: Vec<nalgebra::Point3<f64>>,
}

/// Why the mesh colliders could not be made.
#[derive(Debug, thiserror::Error)]
pub enum MeshColliderError {
    /// The convex parts could not be had.
    #[error(transparent)]
    Cache(#[from] CollisionCacheError),
    /// The parts or the element are unusable.
    #[error(transparent)]
    Model(#[from] RobotError),
}

/// The colliders of every mesh in `convex`.
pub fn mesh_colliders(
    robot: &Description,
    convex: &ConvexCollision,
) -> Result<Vec<MeshCollider>, RobotError> {
    let invalid = |link: &str, index: usize, problem: &str| RobotError::Invalid {
        file: robot.model.source().to_string(),
        element: format!("link `{link}` <collision> {index}"),
        problem: problem.to_string(),
    };
    let mut colliders = Vec::with_capacity(convex.meshes.len());
    for mesh in &convex.meshes {
        let element = robot
            .urdf
            .links
            .iter()
            .find(|l| l.name == mesh.link)
            .and_then(|l| l.collision.get(mesh.collision))
            .ok_or_else(|| invalid(&mesh.link, mesh.collision, "not in the URDF"))?;
        let origin = read_pose(&element.origin)
            .ok_or_else(|| invalid(&mesh.link, mesh.collision, "xyz and rpy must be finite"))?;
        let shape = mesh.parts.shape(mesh.scale).ok_or_else(|| {
            invalid(
                &mesh.link,
                mesh.collision,
                "its convex parts are not polyhedra parry accepts, or its scale is not positive",
            )
        })?;
        let [sx, sy, sz] = mesh.scale;
        let points = mesh
            .parts
            .parts
            .iter()
            .flat_map(|p| p.vertices.iter())
            .map(|v| origin * nalgebra::Point3::new(v[0] * sx, v[1] * sy, v[2] * sz))
            .collect();
        colliders.push(MeshCollider {
            link: mesh.link.clone(),
            collision: mesh.collision,
            origin,
            shape,
            points,
        });
    }
    Ok(colliders)
}

impl Description {
    /// Makes the colliders of every mesh the profile makes convex, through `cache`, and keeps
    /// them with the robot (see [`Description::mesh_colliders`]).
    pub fn prepare_mesh_colliders(
        &mut self,
        cache: &CollisionCache,
    ) -> Result<(), MeshColliderError> {
        let convex = self.convex_collision(cache)?;
        self.mesh_colliders = mesh_colliders(self, &convex)?;
        // The linkage's pads are found among the colliders: find it again.
        self.linkage = std::sync::OnceLock::new();
        Ok(())
    }

    /// The mesh colliders made by [`Description::prepare_mesh_colliders`] (empty before).
    pub fn mesh_colliders(&self) -> &[MeshCollider] {
        &self.mesh_colliders
    }

    /// The URDF physics loads: every mesh `<collision>` taken out (rapier3d-urdf reads no
    /// meshes; [`Description::mesh_colliders`] stand in for them), and every follower written
    /// with limits 0..0 given the limits it takes from its leader, so that rapier does not lock
    /// what the mimic moves.
    pub(crate) fn urdf_without_meshes(
        &self,
    ) -> Result<std::borrow::Cow<'_, urdf_rs::Robot>, RobotError> {
        let lends_limits = self
            .model
            .joints()
            .iter()
            .any(|j| j.mimic.as_ref().is_some_and(|m| m.limits_from_leader));
        let has_mesh = self.urdf.links.iter().any(|l| {
            l.collision
                .iter()
                .any(|c| matches!(c.geometry, urdf_rs::Geometry::Mesh { .. }))
        });
        // Every episode inserts the robot: one with nothing to change is not copied.
        if !lends_limits && !has_mesh {
            return Ok(std::borrow::Cow::Borrowed(&self.urdf));
        }
        let mut urdf = self.urdf.clone();
        for joint in &mut urdf.joints {
            let Some(model) = self.model.joint(&joint.name) else {
                continue;
            };
            if let (Some(mimic), Some(limits)) = (&model.mimic, model.limits) {
                if mimic.limits_from_leader {
                    joint.limit.lower = limits.lower;
                    joint.limit.upper = limits.upper;
                }
            }
        }
        for link in &mut urdf.links {
            for (index, collision) in link.collision.iter().enumerate() {
                let is_mesh = matches!(collision.geometry, urdf_rs::Geometry::Mesh { .. });
                let made = self
                    .mesh_colliders
                    .iter()
                    .any(|m| m.link == link.name && m.collision == index);
                if is_mesh && !made {
                    let problem = if self.approximation(&link.name).is_none() {
                        "a mesh needs a convex approximation: give the link `convex_hull` or `convex_decomposition` in the profile's [collision]"
                    } else {
                        "its convex parts were not made: load the robot with robots::resolve, or call prepare_mesh_colliders"
                    };
                    return Err(RobotError::Invalid {
                        file: self.model.source().to_string(),
                        element: format!("link `{}` <collision> {index}", link.name),
                        problem: problem.to_string(),
                    });
                }
            }
            link.collision
                .retain(|c| !matches!(c.geometry, urdf_rs::Geometry::Mesh { .. }));
        }
        Ok(std::borrow::Cow::Owned(urdf))
    }
}
