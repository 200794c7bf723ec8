//! The packaging scene: furniture, the layout's frames, the robot with its skills and the
//! scripted hand in one rapier3d world, stepped together, with what happened recorded as events.

use human_model::{Hand, HandCommand, HandView, Script};
use nalgebra::{Point3, Translation3, UnitQuaternion, Vector3};
use rapier3d::parry::query;
use rapier3d::prelude::*;
use robot::physics::{pose_from_rapier, MotorGains};
use robot::{ObjectView, Robot, Skill, SkillContext, SkillStatus};
use scenarios::Layout;

use crate::error::SceneError;
use crate::events::{SceneEvent, SceneEventKind};
use crate::frames::{insert_frames, Frame};
use crate::furniture::{insert_furniture, Furniture};
use crate::settings::{ContainerSettings, SceneSettings};
use crate::task::Furnishing;

/// How far below the table top a frame's centre must be to count as fallen off, m (the centre of
/// a frame on the table is above the top, one in the container is not below it).
const FALLEN_BELOW_TABLE_M: f64 = 0.05;

/// Where a frame is, as the task sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameState {
    /// On the table, held by nobody.
    OnTable,
    /// In the gripper only.
    HeldByRobot,
    /// In the hand only.
    HeldByHand,
    /// Carried by both.
    HeldByBoth,
    /// Resting in a container ([`Scene::container_of`] says which).
    InContainer,
    /// Fallen off the table (or out of the container).
    Dropped,
}

/// The hand in the world: its kinematic capsule, its script, and the frame joined to it.
#[derive(Debug)]
struct HandBody {
    body: RigidBodyHandle,
    collider: ColliderHandle,
    hand: Hand,
    attached: Option<(usize, ImpulseJointHandle)>,
}

/// The scene and everything in it.
pub struct Scene {
    world: PhysicsWorld,
    settings: SceneSettings,
    furnishing: Furnishing,
    furniture: Furniture,
    robot: Robot,
    frames: Vec<Frame>,
    states: Vec<FrameState>,
    /// The container each frame rests in, while it does.
    in_container: Vec<Option<usize>>,
    hand: HandBody,
    time: f64,
    steps: u64,
    events: Vec<SceneEvent>,
    robot_held: Option<usize>,
    touching: bool,
    contacts: usize,
    min_distance: f64,
    failure: Option<String>,
}

impl Scene {
    /// Builds the scene for `layout` with the hand following `script`, furnished as a task says.
    pub fn new(
        layout: &Layout,
        script: Script,
        settings: SceneSettings,
        furnishing: Furnishing,
    ) -> Result<Self, SceneError> {
        let problems = settings.problems();
        if !problems.is_empty() {
            return Err(SceneError::Settings {
                origin: "scene settings".to_string(),
                message: problems.join("; "),
            });
        }
        script.validate(layout.objects.len())?;
        // A layout that did not come through the parser (a network job's) has its size checked
        // here: the scene builds a body per frame.
        if layout.objects.len() > scenarios::MAX_LAYOUT_FRAMES {
            return Err(scenarios::LayoutError::TooMany {
                count: layout.objects.len(),
                max: scenarios::MAX_LAYOUT_FRAMES,
            }
            .into());
        }
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -settings.physics.gravity as f32);
        world.integration_parameters.dt = settings.physics.dt_s as f32;
        world.integration_parameters.num_solver_iterations = settings.physics.solver_iterations;
        world.integration_parameters.normalized_prediction_distance =
            settings.physics.prediction_distance_m as f32;
        world
            .integration_parameters
            .contact_softness
            .natural_frequency = settings.physics.contact_frequency_hz as f32;
        world.integration_parameters.contact_softness.damping_ratio =
            settings.physics.contact_damping_ratio as f32;
        world.integration_parameters.friction_in_bias_pass = settings.physics.friction_in_bias_pass;
        if furnishing.containers.is_empty() {
            return Err(SceneError::Settings {
                origin: "the task's furnishing".to_string(),
                message: "a scene needs at least one container".to_string(),
            });
        }
        let furniture = insert_furniture(&mut world, &settings, &furnishing);
        let description = robot::robots::resolve(&settings.robot.model)
            .map_err(|e| SceneError::UrdfModel(Box::new(e)))?;
        let base = robot::Pose::from_parts(
            Translation3::from(settings.robot_base()),
            UnitQuaternion::identity(),
        );
        let robot = Robot::new(
            &description,
            &mut world,
            base,
            MotorGains::default(),
            settings.skills.clone(),
            settings.physics.dt_s,
            settings.robot.dynamics,
        )?;
        let frames = insert_frames(&mut world, layout, &settings);
        let rest = settings.hand_rest();
        let half = settings.hand.half_segment_m() as f32;
        let body = world.insert_body(
            RigidBodyBuilder::kinematic_position_based().translation(Vector::new(
                rest.x as f32,
                rest.y as f32,
                rest.z as f32,
            )),
        );
        // The capsule lies along x: the hand reaches toward the robot from across the table.
        let collider = world.insert_collider(
            ColliderBuilder::capsule_x(half, settings.hand.radius_m as f32)
                .active_events(ActiveEvents::COLLISION_EVENTS),
            Some(body),
        );
        let hand = HandBody {
            body,
            collider,
            hand: Hand::new(script, settings.hand, rest),
            attached: None,
        };
        let states = vec![FrameState::OnTable; frames.len()];
        Ok(Self {
            in_container: vec![None; frames.len()],
            world,
            settings,
            furnishing,
            furniture,
            robot,
            frames,
            states,
            hand,
            time: 0.0,
            steps: 0,
            events: Vec::new(),
            robot_held: None,
            touching: false,
            contacts: 0,
            min_distance: f64::INFINITY,
            failure: None,
        })
    }

    /// Gives the robot a new skill from this step on.
    pub fn command(&mut self, skill: Skill) {
        if let Some(k) = skill.object() {
            if let Some(frame) = self.frames.get(k) {
                self.world.wake_up(frame.body, true);
            }
        }
        self.events.push(SceneEvent {
            t: self.time,
            kind: SceneEventKind::SkillStarted {
                skill: skill.name().to_string(),
                object: skill.object(),
            },
        });
        self.robot.command(skill);
    }

    /// Advances the whole scene by one physics step; after a blow-up it does nothing.
    pub fn step(&mut self) {
        if self.failure.is_some() {
            return;
        }
        let dt = self.settings.physics.dt_s;
        let before = self.robot.status().clone();
        let context = self.skill_context();
        self.robot.step(&mut self.world, &context);
        let after = self.robot.status().clone();
        if after != before {
            let skill = self
                .robot
                .skill()
                .map(|s| s.name().to_string())
                .unwrap_or_default();
            match &after {
                SkillStatus::Done => self.push(SceneEventKind::SkillDone { skill }),
                SkillStatus::Failed(reason) => self.push(SceneEventKind::SkillFailed {
                    skill,
                    reason: reason.clone(),
                }),
                _ => {}
            }
        }
        let view = View {
            world: &self.world,
            frames: &self.frames,
            states: &self.states,
            in_container: &self.in_container,
            furnishing: &self.furnishing,
            settings: &self.settings,
            robot_held: self.robot_held,
            attached: self.hand.attached.map(|(k, _)| k),
        };
        let command = self.hand.hand.step(self.time, dt, &view);
        self.move_hand(&command);
        self.world.step();
        self.steps += 1;
        // Counted, not summed, so a long episode's clock does not drift.
        self.time = self.steps as f64 * dt;
        self.observe();
    }

    /// Steps until `seconds` of simulated time have passed (or the physics blew up).
    pub fn run_for(&mut self, seconds: f64) {
        let steps = (seconds / self.settings.physics.dt_s).round() as u64;
        for _ in 0..steps {
            if self.failure.is_some() {
                break;
            }
            self.step();
        }
    }

    /// The skill context the robot needs this step.
    fn skill_context(&self) -> SkillContext {
        let object = self.robot.skill().and_then(|s| s.object()).and_then(|k| {
            let frame = self.frames.get(k)?;
            if matches!(
                self.states[k],
                FrameState::InContainer | FrameState::Dropped
            ) {
                return None;
            }
            Some(ObjectView {
                grasp: frame.grasp_pose(&self.world),
                body: frame.body,
                needs_partner: self.furnishing.partnered(frame.kind),
                partner_holds: self.hand.attached.is_some_and(|(a, _)| a == k),
            })
        });
        let s = &self.settings;
        let c = self.drop_container();
        let drop = robot::Pose::from_parts(
            Translation3::new(
                c.centre_xy[0] + c.robot_drop_offset[0],
                c.centre_xy[1] + c.robot_drop_offset[1],
                s.table.top_z + c.drop_height,
            ),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2)
                * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::PI),
        );
        let partner = Some(pose_from_rapier(
            self.world.bodies[self.hand.body].position(),
        ));
        SkillContext {
            object,
            drop,
            partner,
        }
    }

    /// The container the robot's frame goes to: the one a place names, else the one that takes
    /// the frame the skill or the gripper concerns.
    fn drop_container(&self) -> &ContainerSettings {
        let index = match self.robot.skill() {
            Some(Skill::Place { container }) => *container,
            skill => skill
                .and_then(|s| s.object())
                .or(self.robot_held)
                .and_then(|k| self.frames.get(k))
                .map_or(0, |f| self.furnishing.container_for(f.kind)),
        };
        let containers = &self.furnishing.containers;
        &containers[index.min(containers.len() - 1)].settings
    }

    /// Moves the kinematic hand and joins or frees its frame as commanded.
    fn move_hand(&mut self, command: &HandCommand) {
        let p = command.position;
        if let Some(body) = self.world.bodies.get_mut(self.hand.body) {
            body.set_next_kinematic_translation(Vector::new(p.x as f32, p.y as f32, p.z as f32));
        }
        if command.release {
            if let Some((k, joint)) = self.hand.attached.take() {
                self.world.remove_impulse_joint(joint);
                self.world.wake_up(self.frames[k].body, true);
                self.push(SceneEventKind::HandReleased { object: k });
            }
        }
        if let Some(k) = command.attach {
            let Some(frame) = self.frames.get(k) else {
                return;
            };
            let reach = frame.hand_point(
                &self.world,
                self.settings.hand.radius_m,
                self.settings.human.grip_gap,
            );
            let near = (reach - p).norm() <= self.settings.hand.grasp_distance_m;
            if near && self.hand.attached.is_none() {
                // Join at the current relative pose, so the frame does not jump to the hand.
                let hand_pose = *self.world.bodies[self.hand.body].position();
                let frame_pose = *self.world.bodies[frame.body].position();
                let hand_pose = Pose::from_parts(
                    Vector::new(p.x as f32, p.y as f32, p.z as f32),
                    hand_pose.rotation,
                );
                let relative = hand_pose.inv_mul(&frame_pose);
                let joint = FixedJointBuilder::new()
                    .local_frame1(relative)
                    .local_frame2(Pose::IDENTITY)
                    .contacts_enabled(false);
                let handle = self
                    .world
                    .insert_impulse_joint(self.hand.body, frame.body, joint);
                self.world.wake_up(frame.body, true);
                self.hand.attached = Some((k, handle));
                self.push(SceneEventKind::HandGrasped { object: k });
            }
        }
    }

    /// After a step: frame states, grasps, contacts, distances and blow-ups.
    fn observe(&mut self) {
        let held_body = self.robot.held();
        let held = held_body.and_then(|b| self.frames.iter().position(|f| f.body == b));
        if held != self.robot_held {
            if let Some(k) = self.robot_held {
                self.push(SceneEventKind::RobotReleased { object: k });
            }
            if let Some(k) = held {
                self.push(SceneEventKind::RobotGrasped { object: k });
            }
            self.robot_held = held;
        }
        // A person whose small frame the robot grabs lets go rather than wrestle a robot (the
        // kinematic hand would otherwise win any tug of war and shake the gripper apart); the
        // oracle still judges the grab.
        if let (Some(k), Some((h, joint))) = (held, self.hand.attached) {
            if k == h && !self.furnishing.partnered(self.frames[k].kind) {
                self.world.remove_impulse_joint(joint);
                self.hand.attached = None;
                self.push(SceneEventKind::HandReleased { object: k });
            }
        }
        let hand_holds = self.hand.attached.map(|(k, _)| k);
        for k in 0..self.frames.len() {
            let (state, container) = self.frame_state(k, held, hand_holds);
            self.in_container[k] = container;
            if state != self.states[k] {
                if state == FrameState::InContainer {
                    self.push(SceneEventKind::FrameInContainer { object: k });
                }
                if state == FrameState::Dropped {
                    self.push(SceneEventKind::FrameDropped { object: k });
                }
                self.states[k] = state;
            }
        }
        self.observe_hand_safety();
        if let Some(reason) = self.blow_up() {
            self.push(SceneEventKind::BlowUp {
                reason: reason.clone(),
            });
            self.failure = Some(reason);
        }
    }

    /// Frame `k`'s state, and the container it rests in (the first whose box holds it).
    fn frame_state(
        &self,
        k: usize,
        robot: Option<usize>,
        hand: Option<usize>,
    ) -> (FrameState, Option<usize>) {
        match (robot == Some(k), hand == Some(k)) {
            (true, true) => return (FrameState::HeldByBoth, None),
            (true, false) => return (FrameState::HeldByRobot, None),
            (false, true) => return (FrameState::HeldByHand, None),
            _ => {}
        }
        let c = self.frames[k].centre(&self.world);
        let s = &self.settings;
        // Frames stack in a container, so a frame resting on others still counts while its
        // centre is within the walls' height.
        let inside = |b: &ContainerSettings| {
            let [cx, cy] = b.centre_xy;
            let [ix, iy] = b.inner;
            (c.x - cx).abs() <= 0.5 * ix
                && (c.y - cy).abs() <= 0.5 * iy
                && c.z < s.table.top_z + b.wall_height + 0.5 * self.frames[k].spec.height
        };
        if let Some(i) = self
            .furnishing
            .containers
            .iter()
            .position(|spec| inside(&spec.settings))
        {
            (FrameState::InContainer, Some(i))
        } else if c.z < s.table.top_z - FALLEN_BELOW_TABLE_M {
            (FrameState::Dropped, None)
        } else {
            (FrameState::OnTable, None)
        }
    }

    /// The container frame `k` rests in, while it does (index into the task's furnishing).
    pub fn container_of(&self, k: usize) -> Option<usize> {
        self.in_container.get(k).copied().flatten()
    }

    /// The task's furnishing of this scene.
    pub fn furnishing(&self) -> &Furnishing {
        &self.furnishing
    }

    /// Counts new robot-hand contacts and tracks their least distance.
    fn observe_hand_safety(&mut self) {
        let robot_bodies = self.robot.bodies();
        let hand_collider = self.hand.collider;
        let touching = self
            .world
            .narrow_phase
            .contact_pairs_with(hand_collider)
            .any(|pair| {
                let other = if pair.collider1 == hand_collider {
                    pair.collider2
                } else {
                    pair.collider1
                };
                pair.has_any_active_contact()
                    && self
                        .world
                        .colliders
                        .get(other)
                        .and_then(|c| c.parent())
                        .is_some_and(|b| robot_bodies.contains(&b))
            });
        if touching && !self.touching {
            self.contacts += 1;
            let t = self.time;
            self.events.push(SceneEvent {
                t,
                kind: SceneEventKind::RobotHandContact,
            });
        }
        self.touching = touching;
        let hand = &self.world.colliders[hand_collider];
        for &body in robot_bodies {
            for &c in self.world.bodies[body].colliders() {
                let other = &self.world.colliders[c];
                if let Ok(d) = query::distance(
                    hand.position(),
                    hand.shape(),
                    other.position(),
                    other.shape(),
                ) {
                    self.min_distance = self.min_distance.min(d.distance as f64);
                }
            }
        }
    }

    /// A reason if any body's pose or speed is not finite, too fast or too far.
    fn blow_up(&self) -> Option<String> {
        let safety = &self.settings.safety;
        // rapier disables a body whose state went NaN or infinite and reports it here.
        let quarantine = self.world.quarantine();
        if let Some(&handle) = quarantine.bodies().first() {
            return Some(format!(
                "physics blow-up: {} had a non-finite state at t = {:.3} s (rapier quarantined it)",
                self.body_name(handle),
                self.time
            ));
        }
        if !quarantine.colliders().is_empty() {
            return Some(format!(
                "physics blow-up: {} collider(s) went non-finite at t = {:.3} s",
                quarantine.colliders().len(),
                self.time
            ));
        }
        for (handle, body) in self.world.bodies.iter() {
            if !body.is_dynamic() {
                continue;
            }
            let p = body.translation();
            let v = body.linvel();
            let w = body.angvel();
            let name = self.body_name(handle);
            if !(p.is_finite() && v.is_finite() && w.is_finite()) {
                return Some(format!(
                    "physics blow-up: {name} has a non-finite state at t = {:.3} s",
                    self.time
                ));
            }
            if v.length() as f64 > safety.max_speed {
                return Some(format!(
                    "physics blow-up: {name} moves at {:.1} m/s (limit {}) at t = {:.3} s",
                    v.length(),
                    safety.max_speed,
                    self.time
                ));
            }
            if p.length() as f64 > safety.max_distance {
                return Some(format!(
                    "physics blow-up: {name} is {:.1} m from the origin (limit {}) at t = {:.3} s",
                    p.length(),
                    safety.max_distance,
                    self.time
                ));
            }
        }
        None
    }

    /// A readable name of a body: a robot link, a frame, or the hand.
    fn body_name(&self, handle: RigidBodyHandle) -> String {
        if let Some((name, _)) = self.robot.sim().links.iter().find(|(_, h)| *h == handle) {
            return format!("robot link {name}");
        }
        if let Some(k) = self.frames.iter().position(|f| f.body == handle) {
            return format!("frame {k} (p = {} cm)", self.frames[k].p_cm);
        }
        "hand".to_string()
    }

    fn push(&mut self, kind: SceneEventKind) {
        self.events.push(SceneEvent { t: self.time, kind });
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Physics steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// What happened so far.
    pub fn events(&self) -> &[SceneEvent] {
        &self.events
    }

    /// The physics failure, if the scene blew up.
    pub fn failure(&self) -> Option<&str> {
        self.failure.as_deref()
    }

    /// Marks the episode failed (a blow-up found by a caller, or injected by a test).
    pub fn fail(&mut self, reason: String) {
        self.push(SceneEventKind::BlowUp {
            reason: reason.clone(),
        });
        self.failure = Some(reason);
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The frames, in layout order.
    pub fn frames(&self) -> &[Frame] {
        &self.frames
    }

    /// Where frame `k` lies along the task axis, cm (its centre's place on the section).
    pub fn frame_cm(&self, k: usize) -> f64 {
        self.settings
            .section
            .p_cm(self.frames[k].centre(&self.world).y)
    }

    /// Each frame's state, in layout order.
    pub fn frame_states(&self) -> &[FrameState] {
        &self.states
    }

    /// The hand's script runner.
    pub fn hand(&self) -> &Hand {
        &self.hand.hand
    }

    /// The hand's centre.
    pub fn hand_position(&self) -> Point3<f64> {
        let t = self.world.bodies[self.hand.body].translation();
        Point3::new(t.x as f64, t.y as f64, t.z as f64)
    }

    /// The frame the hand holds.
    pub fn hand_holds(&self) -> Option<usize> {
        self.hand.attached.map(|(k, _)| k)
    }

    /// The physics world (read only).
    pub fn world(&self) -> &PhysicsWorld {
        &self.world
    }

    /// The physics world, for tests that disturb it.
    pub fn world_mut(&mut self) -> &mut PhysicsWorld {
        &mut self.world
    }

    /// The settings the scene was built with.
    pub fn settings(&self) -> &SceneSettings {
        &self.settings
    }

    /// The fixed colliders.
    pub fn furniture(&self) -> &Furniture {
        &self.furniture
    }

    /// Robot-hand contacts begun so far.
    pub fn robot_hand_contacts(&self) -> usize {
        self.contacts
    }

    /// The least distance between the hand and any robot link so far, m.
    pub fn min_robot_hand_distance(&self) -> f64 {
        self.min_distance
    }

    /// The frame nearest task position `p_cm` within `tolerance_cm`, as laid out.
    pub fn frame_at(&self, p_cm: f64, tolerance_cm: f64) -> Option<usize> {
        self.frames
            .iter()
            .enumerate()
            .filter(|(_, f)| (f.p_cm - p_cm).abs() <= tolerance_cm)
            .min_by(|a, b| (a.1.p_cm - p_cm).abs().total_cmp(&(b.1.p_cm - p_cm).abs()))
            .map(|(k, _)| k)
    }
}

/// The scene as the hand sees it (the parts of it that are not the hand).
struct View<'a> {
    world: &'a PhysicsWorld,
    frames: &'a [Frame],
    states: &'a [FrameState],
    in_container: &'a [Option<usize>],
    furnishing: &'a Furnishing,
    settings: &'a SceneSettings,
    robot_held: Option<usize>,
    attached: Option<usize>,
}

impl View<'_> {
    /// The container `object` goes into: the first that takes its kind.
    fn container(&self, object: usize) -> (usize, &ContainerSettings) {
        let index = self
            .frames
            .get(object)
            .map_or(0, |f| self.furnishing.container_for(f.kind));
        (index, &self.furnishing.containers[index].settings)
    }

    /// The height of the hand's centre, holding `object` on top, when the object's bottom is at
    /// `bottom` (m).
    fn hand_height_over(&self, object: usize, bottom: f64) -> f64 {
        let s = self.settings;
        let height = self
            .frames
            .get(object)
            .map_or(s.large_frame.height, |f| f.spec.height);
        bottom + height + s.hand.radius_m
    }
}

impl HandView for View<'_> {
    fn grasp_point(&self, object: usize) -> Option<Point3<f64>> {
        let frame = self.frames.get(object)?;
        let gone = match self.states[object] {
            FrameState::InContainer | FrameState::Dropped => true,
            // A frame one carries alone is the robot's once in the gripper: the human leaves it.
            FrameState::HeldByRobot => !self.furnishing.partnered(frame.kind),
            _ => false,
        };
        (!gone).then(|| {
            frame.hand_point(
                self.world,
                self.settings.hand.radius_m,
                self.settings.human.grip_gap,
            )
        })
    }

    fn needs_partner(&self, object: usize) -> bool {
        self.frames
            .get(object)
            .is_some_and(|f| self.furnishing.partnered(f.kind))
    }

    fn partner_holds(&self, object: usize) -> bool {
        self.robot_held == Some(object)
    }

    fn holding(&self) -> Option<usize> {
        self.attached
    }

    fn container_drop_point(&self, object: usize) -> Point3<f64> {
        let s = self.settings;
        let (index, c) = self.container(object);
        let (z, offset) = if self.needs_partner(object) {
            // Set down just above whatever is already in the container.
            let floor = s.table.top_z + c.wall;
            let packed = self
                .frames
                .iter()
                .zip(self.in_container)
                .enumerate()
                .filter(|&(k, (_, inside))| k != object && *inside == Some(index))
                .map(|(_, (frame, _))| frame.top(self.world))
                .fold(floor, f64::max);
            (
                self.hand_height_over(object, packed + c.joint_drop_clearance),
                c.human_drop_offset,
            )
        } else {
            (
                self.container_clear_height(object),
                c.human_solo_drop_offset,
            )
        };
        Point3::new(c.centre_xy[0] + offset[0], c.centre_xy[1] + offset[1], z)
    }

    fn container_clear_height(&self, object: usize) -> f64 {
        // Frames cross into the container at the height those carried alone are let go from.
        let s = self.settings;
        let (_, c) = self.container(object);
        self.hand_height_over(object, s.table.top_z + c.drop_height)
    }

    fn hover_point(&self, p_cm: f64) -> Point3<f64> {
        let s = self.settings;
        Point3::new(
            s.human.hover_x,
            s.section.y(p_cm),
            s.table.top_z + s.human.hover_height,
        )
    }

    fn rest_point(&self) -> Point3<f64> {
        self.settings.hand_rest()
    }
}
