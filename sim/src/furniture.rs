//! The fixed parts of the scene: floor, table, the robot's pedestal and the task's open
//! containers.

use rapier3d::prelude::*;

use crate::settings::{ContainerSettings, SceneSettings};
use crate::task::Furnishing;

/// Half the floor slab's size, m: 10 m square (out to the blow-up distance, 5 m from the
/// origin) and 10 cm thick, its top at z = 0.
const FLOOR_HALF_SIZE_M: [f64; 3] = [5.0, 5.0, 0.05];

/// The pedestal ends this far under the robot's mounting face, m, so it never touches the base link.
const PEDESTAL_GAP_M: f64 = 0.001;

/// The pedestal's least height, m (a base mounted at the floor still gets a valid cylinder).
const PEDESTAL_LEAST_HEIGHT_M: f64 = 0.01;

/// The fixed colliders, by role (for reports and contact checks).
#[derive(Debug, Clone)]
pub struct Furniture {
    /// The floor.
    pub floor: ColliderHandle,
    /// The table top.
    pub table: ColliderHandle,
    /// The robot's pedestal.
    pub pedestal: ColliderHandle,
    /// Each container's floor and walls, in the furnishing's order.
    pub containers: Vec<Vec<ColliderHandle>>,
}

fn cuboid(
    world: &mut PhysicsWorld,
    centre: [f64; 3],
    half: [f64; 3],
    friction: f64,
) -> ColliderHandle {
    world.colliders.insert(
        ColliderBuilder::cuboid(half[0] as f32, half[1] as f32, half[2] as f32)
            .translation(Vector::new(
                centre[0] as f32,
                centre[1] as f32,
                centre[2] as f32,
            ))
            .friction(friction as f32),
    )
}

/// Inserts the furniture as fixed colliders without bodies.
pub fn insert_furniture(
    world: &mut PhysicsWorld,
    s: &SceneSettings,
    furnishing: &Furnishing,
) -> Furniture {
    let mu = s.physics.furniture_friction;
    let floor = cuboid(
        world,
        [0.0, 0.0, -FLOOR_HALF_SIZE_M[2]],
        FLOOR_HALF_SIZE_M,
        mu,
    );
    let t = &s.table;
    let table = cuboid(
        world,
        [
            0.5 * (t.x_range[0] + t.x_range[1]),
            0.5 * (t.y_range[0] + t.y_range[1]),
            t.top_z - 0.5 * t.thickness,
        ],
        [
            0.5 * (t.x_range[1] - t.x_range[0]),
            0.5 * (t.y_range[1] - t.y_range[0]),
            0.5 * t.thickness,
        ],
        mu,
    );
    let base = s.robot.base;
    let height = (base[2] - PEDESTAL_GAP_M).max(PEDESTAL_LEAST_HEIGHT_M);
    let pedestal = world.colliders.insert(
        ColliderBuilder::cylinder((0.5 * height) as f32, s.robot.pedestal_radius as f32)
            .rotation(Vector::new(std::f32::consts::FRAC_PI_2, 0.0, 0.0))
            .translation(Vector::new(
                base[0] as f32,
                base[1] as f32,
                (0.5 * height) as f32,
            ))
            .friction(mu as f32),
    );
    let containers = furnishing
        .containers
        .iter()
        .map(|spec| insert_container(world, &spec.settings, t.top_z, mu))
        .collect();
    Furniture {
        floor,
        table,
        pedestal,
        containers,
    }
}

/// One open box standing on the table top `z0`: its floor, then the four walls (near, far,
/// right, left).
fn insert_container(
    world: &mut PhysicsWorld,
    c: &ContainerSettings,
    z0: f64,
    mu: f64,
) -> Vec<ColliderHandle> {
    let [cx, cy] = c.centre_xy;
    let [ix, iy] = c.inner;
    let (w, h) = (c.wall, c.wall_height);
    vec![
        cuboid(
            world,
            [cx, cy, z0 + 0.5 * w],
            [0.5 * ix + w, 0.5 * iy + w, 0.5 * w],
            mu,
        ),
        cuboid(
            world,
            [cx - 0.5 * (ix + w), cy, z0 + 0.5 * h],
            [0.5 * w, 0.5 * iy + w, 0.5 * h],
            mu,
        ),
        cuboid(
            world,
            [cx + 0.5 * (ix + w), cy, z0 + 0.5 * h],
            [0.5 * w, 0.5 * iy + w, 0.5 * h],
            mu,
        ),
        cuboid(
            world,
            [cx, cy - 0.5 * (iy + w), z0 + 0.5 * h],
            [0.5 * ix, 0.5 * w, 0.5 * h],
            mu,
        ),
        cuboid(
            world,
            [cx, cy + 0.5 * (iy + w), z0 + 0.5 * h],
            [0.5 * ix, 0.5 * w, 0.5 * h],
            mu,
        ),
    ]
}
