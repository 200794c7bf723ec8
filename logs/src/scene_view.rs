//! The scene as Foxglove entities: the table, pedestal and container, every window frame in the
//! colour of its type, and the hand's capsule, each with a stable id, drawn from the colliders
//! themselves so what is shown is what is simulated.

use foxglove::messages::{
    Color, CubePrimitive, CylinderPrimitive, Pose as FoxPose, Quaternion, SceneEntity,
    SpherePrimitive, Timestamp, Vector3,
};
use nalgebra::{UnitQuaternion, Vector3 as NVector3};
use rapier3d::prelude::{ColliderHandle, PhysicsWorld};
use robot::physics::pose_from_rapier;
use robot::Pose;
use scenarios::FrameKind;
use sim::Scene;

use crate::kinematics::WORLD_FRAME;

/// Colour of small frames.
pub const SMALL_COLOUR: Color = Color {
    r: 0.20,
    g: 0.45,
    b: 0.90,
    a: 1.0,
};
/// Colour of large frames.
pub const LARGE_COLOUR: Color = Color {
    r: 0.95,
    g: 0.55,
    b: 0.10,
    a: 1.0,
};
const TABLE_COLOUR: Color = Color {
    r: 0.62,
    g: 0.50,
    b: 0.38,
    a: 1.0,
};
const CONTAINER_COLOUR: Color = Color {
    r: 0.45,
    g: 0.45,
    b: 0.50,
    a: 1.0,
};
const PEDESTAL_COLOUR: Color = Color {
    r: 0.30,
    g: 0.30,
    b: 0.30,
    a: 1.0,
};
const HAND_COLOUR: Color = Color {
    r: 0.90,
    g: 0.72,
    b: 0.60,
    a: 1.0,
};

/// The entity id of frame `k` (its layout index).
pub fn frame_id(k: usize) -> String {
    format!("frame-{k}")
}

/// A pose as a foxglove pose.
fn fox_pose(pose: &Pose) -> FoxPose {
    let t = pose.translation.vector;
    let q = pose.rotation.quaternion();
    FoxPose {
        position: Some(Vector3 {
            x: t.x,
            y: t.y,
            z: t.z,
        }),
        orientation: Some(Quaternion {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        }),
    }
}

fn entity(id: &str, stamp: Timestamp) -> SceneEntity {
    SceneEntity {
        timestamp: Some(stamp),
        frame_id: WORLD_FRAME.to_string(),
        id: id.to_string(),
        ..SceneEntity::default()
    }
}

/// Adds the shapes of the colliders to `entity` (cuboids as cubes, cylinders as cylinders).
fn add_colliders(
    entity: &mut SceneEntity,
    world: &PhysicsWorld,
    colliders: &[ColliderHandle],
    color: Color,
) {
    for &handle in colliders {
        let Some(collider) = world.colliders.get(handle) else {
            continue;
        };
        let pose = pose_from_rapier(collider.position());
        let shape = collider.shape();
        if let Some(cuboid) = shape.as_cuboid() {
            let h = cuboid.half_extents;
            entity.cubes.push(CubePrimitive {
                pose: Some(fox_pose(&pose)),
                size: Some(Vector3 {
                    x: 2.0 * h.x as f64,
                    y: 2.0 * h.y as f64,
                    z: 2.0 * h.z as f64,
                }),
                color: Some(color),
            });
        } else if let Some(cylinder) = shape.as_cylinder() {
            // parry's cylinders run along y, foxglove's along z.
            let turn =
                UnitQuaternion::from_axis_angle(&NVector3::x_axis(), std::f64::consts::FRAC_PI_2);
            let pose = pose * Pose::from_parts(nalgebra::Translation3::identity(), turn);
            let d = 2.0 * cylinder.radius as f64;
            entity.cylinders.push(CylinderPrimitive {
                pose: Some(fox_pose(&pose)),
                size: Some(Vector3 {
                    x: d,
                    y: d,
                    z: 2.0 * cylinder.half_height as f64,
                }),
                bottom_scale: 1.0,
                top_scale: 1.0,
                color: Some(color),
            });
        }
    }
}

/// The fixed parts: `table`, `pedestal` and `container` (logged once).
pub fn furniture(scene: &Scene, stamp: Timestamp) -> Vec<SceneEntity> {
    let world = scene.world();
    let f = scene.furniture();
    let mut table = entity("table", stamp);
    add_colliders(&mut table, world, &[f.table], TABLE_COLOUR);
    let mut pedestal = entity("pedestal", stamp);
    add_colliders(&mut pedestal, world, &[f.pedestal], PEDESTAL_COLOUR);
    let mut container = entity("container", stamp);
    add_colliders(&mut container, world, &f.container, CONTAINER_COLOUR);
    vec![table, pedestal, container]
}

/// Every window frame where it is now, coloured by type (`frame-<k>`).
pub fn frames(scene: &Scene, stamp: Timestamp) -> Vec<SceneEntity> {
    let world = scene.world();
    scene
        .frames()
        .iter()
        .enumerate()
        .map(|(k, frame)| {
            let mut e = entity(&frame_id(k), stamp);
            let color = match frame.kind {
                FrameKind::Small => SMALL_COLOUR,
                FrameKind::Large => LARGE_COLOUR,
            };
            add_colliders(&mut e, world, &frame.colliders, color);
            e
        })
        .collect()
}

/// The hand's capsule (`hand`): a cylinder along x between two spheres.
pub fn hand(scene: &Scene, stamp: Timestamp) -> SceneEntity {
    let s = &scene.settings().hand;
    let p = scene.hand_position();
    let (half, r) = (s.half_segment_m(), s.radius_m);
    let mut e = entity("hand", stamp);
    let along_x = UnitQuaternion::from_axis_angle(&NVector3::y_axis(), std::f64::consts::FRAC_PI_2);
    let centre = Pose::from_parts(nalgebra::Translation3::new(p.x, p.y, p.z), along_x);
    e.cylinders.push(CylinderPrimitive {
        pose: Some(fox_pose(&centre)),
        size: Some(Vector3 {
            x: 2.0 * r,
            y: 2.0 * r,
            z: 2.0 * half,
        }),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color: Some(HAND_COLOUR),
    });
    for dx in [-half, half] {
        let at = Pose::translation(p.x + dx, p.y, p.z);
        e.spheres.push(SpherePrimitive {
            pose: Some(fox_pose(&at)),
            size: Some(Vector3 {
                x: 2.0 * r,
                y: 2.0 * r,
                z: 2.0 * r,
            }),
            color: Some(HAND_COLOUR),
        });
    }
    e
}
