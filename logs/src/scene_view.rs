//! The scene as Foxglove entities: the table, pedestal and the task's containers, every window
//! frame in the colour the task gives its type, and the hand's capsule, each with a stable id, drawn from the colliders
//! themselves so what is shown is what is simulated; and every field's activation drawn along
//! the task section behind the table ([`field_rows`], [`field_entity`]).

use foxglove::messages::scene_entity_deletion::Type as DeletionType;
use foxglove::messages::{
    line_primitive, Color, CubePrimitive, CylinderPrimitive, LinePrimitive, Point3,
    Pose as FoxPose, Quaternion, SceneEntity, SceneEntityDeletion, SpherePrimitive, TextPrimitive,
    Timestamp, Vector3,
};
use nalgebra::{UnitQuaternion, Vector3 as NVector3};
use rapier3d::prelude::{ColliderHandle, PhysicsWorld};
use robot::physics::pose_from_rapier;
use robot::Pose;
use sim::{Scene, Task};

use crate::kinematics::WORLD_FRAME;

const TABLE_COLOUR: Color = Color {
    r: 0.62,
    g: 0.50,
    b: 0.38,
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

/// Colour of the hand field and of fields of no known part (hidden fields).
const HIDDEN_COLOUR: Color = Color {
    r: 0.60,
    g: 0.40,
    b: 0.80,
    a: 1.0,
};
const ZERO_LINE_COLOUR: Color = Color {
    r: 0.35,
    g: 0.35,
    b: 0.35,
    a: 1.0,
};

/// The entity id of the hand.
pub const HAND_ID: &str = "hand";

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

/// A task's colour (RGBA) as Foxglove's.
pub fn colour([r, g, b, a]: [f64; 4]) -> Color {
    Color { r, g, b, a }
}

/// The fixed parts: `table`, `pedestal` and each of the task's containers (`container`, then
/// `container-1`, ... as the task names them), logged once.
pub fn furniture(task: &dyn Task, scene: &Scene, stamp: Timestamp) -> Vec<SceneEntity> {
    let world = scene.world();
    let f = scene.furniture();
    let mut table = entity("table", stamp);
    add_colliders(&mut table, world, &[f.table], TABLE_COLOUR);
    let mut pedestal = entity("pedestal", stamp);
    add_colliders(&mut pedestal, world, &[f.pedestal], PEDESTAL_COLOUR);
    let mut entities = vec![table, pedestal];
    for (index, colliders) in f.containers.iter().enumerate() {
        let (id, rgba) = task.container_look(index);
        let mut container = entity(&id, stamp);
        add_colliders(&mut container, world, colliders, colour(rgba));
        entities.push(container);
    }
    entities
}

/// Every window frame where it is now, coloured by type as the task says (`frame-<k>`).
pub fn frames(task: &dyn Task, scene: &Scene, stamp: Timestamp) -> Vec<SceneEntity> {
    let world = scene.world();
    scene
        .frames()
        .iter()
        .enumerate()
        .map(|(k, frame)| {
            let mut e = entity(&frame_id(k), stamp);
            add_colliders(
                &mut e,
                world,
                &frame.colliders,
                colour(task.frame_colour(frame.kind)),
            );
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

/// Deletes the entity `id` (of those logged before `stamp`).
pub fn deletion(id: &str, stamp: Timestamp) -> SceneEntityDeletion {
    SceneEntityDeletion {
        timestamp: Some(stamp),
        r#type: DeletionType::MatchingId as i32,
        id: id.to_string(),
    }
}

/// Whether the hand is in the workspace: its capsule over the table's footprint. A hand that
/// has left (back at its rest point, say) is deleted from the scene, not drawn where it stopped.
pub fn hand_in_workspace(scene: &Scene) -> bool {
    let s = scene.settings();
    let p = scene.hand_position();
    let reach = s.hand.half_segment_m() + s.hand.radius_m;
    let (x, y) = (s.table.x_range, s.table.y_range);
    p.x + reach >= x[0]
        && p.x - reach <= x[1]
        && p.y + s.hand.radius_m >= y[0]
        && p.y - s.hand.radius_m <= y[1]
}

/// Height of the field view's rows: 1 unit of activation u, m.
pub const FIELD_U_SCALE_M: f64 = 0.015;
/// Height of an output g(u) of 1, m.
pub const FIELD_G_SCALE_M: f64 = 0.08;
/// Vertical distance between the rows of the field view, m.
pub const FIELD_ROW_SPACING_M: f64 = 0.20;
/// How far behind the table's far edge the field view stands, m.
pub const FIELD_VIEW_BEHIND_M: f64 = 0.15;
/// Height of the lowest row's zero line above the table top, m.
pub const FIELD_VIEW_ABOVE_M: f64 = 0.35;
/// The drawn heights are rounded to multiples of 2^-12 m (0.24 mm): invisible, and their low
/// mantissa bits are zero, so the recording compresses well.
pub const FIELD_QUANTUM_M: f64 = 1.0 / 4096.0;

/// Rounds a drawn height to [`FIELD_QUANTUM_M`].
pub fn quantise(z: f64) -> f64 {
    (z / FIELD_QUANTUM_M).round() * FIELD_QUANTUM_M
}

/// Where one field is drawn: a row in the vertical plane behind the table, along the task axis
/// (sample i of the field at the section's position (i + 1) dx, as the camera maps it).
#[derive(Debug, Clone, PartialEq)]
pub struct FieldRow {
    /// The field's id.
    pub id: u32,
    /// Its part: small, large, hand, output or hidden.
    pub part: &'static str,
    /// Where its zero line starts (task position 0), world frame, m.
    pub origin: [f64; 3],
    /// Spacing of samples along the task axis (world y), m.
    pub dy: f64,
    color: Color,
}

/// The rows of the fields `ids` (architecture order): the task's output fields lowest, nearest
/// the frames they act on, in port order, the others above them in architecture order; each
/// port named and coloured as the task says.
pub fn field_rows(
    settings: &sim::SceneSettings,
    task: &dyn Task,
    control: &sim::closed_loop::LoopSettings,
    dx: f64,
    ids: &[u32],
) -> Vec<FieldRow> {
    let ports = task.port_fields(control);
    let outputs = &ports[task.inputs().len().min(ports.len())..];
    let part = |id: u32| -> (&'static str, Color) {
        match ports.iter().position(|&p| p == id) {
            Some(port) => {
                let (part, rgba) = task.port_look(port);
                (part, colour(rgba))
            }
            None => ("hidden", HIDDEN_COLOUR),
        }
    };
    let mut order: Vec<u32> = outputs
        .iter()
        .copied()
        .filter(|id| ids.contains(id))
        .collect();
    order.extend(ids.iter().copied().filter(|id| !outputs.contains(id)));
    let x = settings.table.x_range[1] + FIELD_VIEW_BEHIND_M;
    let y0 = settings.section.y(0.0);
    let z0 = settings.table.top_z + FIELD_VIEW_ABOVE_M;
    let mut rows: Vec<FieldRow> = order
        .iter()
        .enumerate()
        .map(|(level, &id)| {
            let (part, color) = part(id);
            FieldRow {
                id,
                part,
                origin: [x, y0, z0 + level as f64 * FIELD_ROW_SPACING_M],
                dy: settings.section.y(dx) - y0,
                color,
            }
        })
        .collect();
    // Back in architecture order, as the caller holds the fields.
    rows.sort_by_key(|r| ids.iter().position(|&i| i == r.id));
    rows
}

fn line(pose: &FoxPose, points: Vec<Point3>, thickness: f64, color: Color) -> LinePrimitive {
    LinePrimitive {
        r#type: line_primitive::Type::LineStrip as i32,
        pose: Some(*pose),
        thickness,
        scale_invariant: false,
        points,
        color: Some(color),
        colors: Vec::new(),
        indices: Vec::new(),
    }
}

/// The entity id of field `id` in the field view (`field-nf4`).
pub fn field_entity_id(id: u32) -> String {
    format!("field-{}", crate::topics::field_name(id))
}

/// One field drawn in its row: u(x) (thick), g(u) (thin, paler), the resting level h and the
/// zero line, and its name. Points are in the row's frame: y along the task axis, z up.
pub fn field_entity<T: Copy + Into<f64>>(
    row: &FieldRow,
    h: f64,
    u: &[T],
    output: &[T],
    stamp: Timestamp,
) -> SceneEntity {
    let mut e = entity(&field_entity_id(row.id), stamp);
    let [x, y, z] = row.origin;
    let pose = fox_pose(&Pose::translation(x, y, z));
    let curve = |values: &[T], scale: f64| -> Vec<Point3> {
        values
            .iter()
            .enumerate()
            .map(|(i, &v)| Point3 {
                x: 0.0,
                y: (i + 1) as f64 * row.dy,
                z: quantise(v.into() * scale),
            })
            .collect()
    };
    let across = |z: f64| {
        let end = (u.len().max(1)) as f64 * row.dy;
        vec![
            Point3 {
                x: 0.0,
                y: row.dy,
                z,
            },
            Point3 { x: 0.0, y: end, z },
        ]
    };
    let pale = Color {
        a: 0.55,
        ..row.color
    };
    e.lines
        .push(line(&pose, across(0.0), 0.002, ZERO_LINE_COLOUR));
    e.lines.push(line(
        &pose,
        across(quantise(h * FIELD_U_SCALE_M)),
        0.002,
        pale,
    ));
    e.lines
        .push(line(&pose, curve(output, FIELD_G_SCALE_M), 0.004, pale));
    e.lines
        .push(line(&pose, curve(u, FIELD_U_SCALE_M), 0.008, row.color));
    e.texts.push(TextPrimitive {
        pose: Some(fox_pose(&Pose::translation(x, y - 0.03, z + 0.03))),
        billboard: true,
        font_size: 0.04,
        scale_invariant: false,
        color: Some(row.color),
        text: format!("{} {}", crate::topics::field_name(row.id), row.part),
    });
    e
}
