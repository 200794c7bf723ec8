//! Every number of the scene as data: physics, furniture, the task section, the frames, the
//! container, where the robot and the human stand, and when a simulation counts as blown up.
//! World frame: z up, floor at z = 0, the robot facing +x, the human across the table at +x,
//! the task axis along +y (p = 0 cm at the section's right edge as the robot sees it).

use human_model::HandSettings;
use nalgebra::{Point3, Vector3};
pub use robot::physics::ArmDynamics;
use robot::SkillSettings;
use serde::{Deserialize, Serialize};

/// The whole scene's settings; `SceneSettings::default()` is the packaging scene of
/// docs/method.md, Task 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SceneSettings {
    /// Physics step and solver.
    pub physics: PhysicsSettings,
    /// The table.
    pub table: TableSettings,
    /// The 60 cm task section on the table.
    pub section: SectionSettings,
    /// Small frames.
    pub small_frame: FrameSettings,
    /// Large frames.
    pub large_frame: FrameSettings,
    /// The container the frames go into.
    pub container: ContainerSettings,
    /// Where the robot stands.
    pub robot: RobotPlacement,
    /// The robot's skills.
    pub skills: SkillSettings,
    /// The human hand's shape and timing.
    pub hand: HandSettings,
    /// Where the human's hand goes.
    pub human: HumanPlacement,
    /// When the physics counts as blown up.
    pub safety: SafetySettings,
}

impl Default for SceneSettings {
    fn default() -> Self {
        Self {
            physics: PhysicsSettings::default(),
            table: TableSettings::default(),
            section: SectionSettings::default(),
            small_frame: FrameSettings::small(),
            large_frame: FrameSettings::large(),
            container: ContainerSettings::default(),
            robot: RobotPlacement::default(),
            skills: SkillSettings::default(),
            hand: HandSettings::default(),
            human: HumanPlacement::default(),
            safety: SafetySettings::default(),
        }
    }
}

/// The physics step and solver.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhysicsSettings {
    /// Physics step, s. Each solver iteration is a substep that rebuilds the arm's mass matrix,
    /// the bulk of the cost, so the cost follows steps x iterations per simulated second:
    /// 120 Hz x 4 (substeps of 1/480 s) holds the grasps of every scripted scene at about
    /// 65x real time, where 240 Hz x 8 (docs/method.md, Robot 3.6) runs at 20x.
    pub dt_s: f64,
    /// Solver iterations (substeps) per step.
    pub solver_iterations: usize,
    /// Gravity along -z, m/s^2.
    pub gravity: f64,
    /// Friction of the table, container and floor.
    pub furniture_friction: f64,
    /// Distance at which contacts are predicted, m (rapier's default 2 cm lets a pad that sits
    /// inside a frame's ring feel its side bars from a centimetre away).
    pub prediction_distance_m: f64,
    /// Natural frequency of contacts between moving bodies, Hz (rapier's default 30 lets the
    /// pads sink millimetres into a bar; docs/method.md, Robot 3.6 measured 60 as a clear gain).
    pub contact_frequency_hz: f64,
    /// Damping ratio of those contacts (rapier's default 10).
    pub contact_damping_ratio: f64,
    /// Solve friction in the penetration-correction pass too (rapier's default: off). On, a
    /// squeezed bar no longer creeps out of the pads, but a frame hanging from the gripper turns
    /// in it and falls; off, with the robot easing its grip while it waits for a partner, both hold.
    pub friction_in_bias_pass: bool,
}

/// The longest episode, simulated seconds: a packing episode lasts about 10 to 60 s, so an
/// hour is room for any study, while an episode of days (a typing slip) is refused.
pub const MAX_EPISODE_S: f64 = 3_600.0;

/// The most physics substeps (steps times solver iterations) an episode may take: the default
/// episode of 60 s takes 28,800 and an hour at the default rate 1.7 million; ten million keep
/// an episode within minutes of wall time (about 30,000 substeps a second on one core).
pub const MAX_EPISODE_SUBSTEPS: f64 = 1e7;

impl PhysicsSettings {
    /// Problems of an episode of up to `max_time_s` simulated seconds with these physics, a
    /// control cycle taking `steps_per_cycle` physics steps (1 without a controller): the
    /// duration within [`MAX_EPISODE_S`], the substeps within [`MAX_EPISODE_SUBSTEPS`]
    /// (the last cycle may overrun the duration by a cycle).
    pub fn episode_problems(
        &self,
        what: &str,
        max_time_s: f64,
        steps_per_cycle: f64,
    ) -> Vec<String> {
        if !(max_time_s.is_finite() && max_time_s > 0.0) {
            return vec![format!(
                "{what} must be a positive number of seconds, not {max_time_s}"
            )];
        }
        if max_time_s > MAX_EPISODE_S {
            return vec![format!(
                "{what} = {max_time_s} s is more than the limit of {MAX_EPISODE_S} s"
            )];
        }
        let (dt, iterations) = (self.dt_s, self.solver_iterations);
        let substeps = ((max_time_s / dt).ceil() + steps_per_cycle) * iterations as f64;
        // `within` is false for NaN too; an unusable dt_s or no iterations is reported on its own.
        let within = substeps <= MAX_EPISODE_SUBSTEPS;
        let usable = dt > 0.0 && iterations > 0;
        if usable && !within {
            return vec![format!(
                "an episode of {max_time_s} s at physics.dt_s = {dt} s with {iterations} solver \
                 iterations takes {substeps} substeps, more than the limit of \
                 {MAX_EPISODE_SUBSTEPS}"
            )];
        }
        Vec::new()
    }
}

impl Default for PhysicsSettings {
    fn default() -> Self {
        Self {
            dt_s: 1.0 / 120.0,
            solver_iterations: 4,
            gravity: 9.81,
            furniture_friction: 0.6,
            prediction_distance_m: 0.005,
            contact_frequency_hz: 30.0,
            contact_damping_ratio: 10.0,
            friction_in_bias_pass: false,
        }
    }
}

/// The table: a box whose top the frames lie on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TableSettings {
    /// Height of the top, m.
    pub top_z: f64,
    /// Near edge (robot side) and far edge (human side) along x, m.
    pub x_range: [f64; 2],
    /// Right and left edges along y, m.
    pub y_range: [f64; 2],
    /// Thickness of the top, m.
    pub thickness: f64,
}

impl Default for TableSettings {
    fn default() -> Self {
        Self {
            top_z: 0.75,
            x_range: [0.40, 1.25],
            y_range: [-0.55, 0.75],
            thickness: 0.04,
        }
    }
}

/// The task section: where field position p (cm) lies on the table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SectionSettings {
    /// World y of p = 0 cm (the right edge as the robot sees it), m.
    pub y_at_zero: f64,
    /// Width of the section, cm (the field's 60 positions).
    pub width_cm: f64,
    /// World x of every frame's near (robot-side) edge, m.
    pub near_edge_x: f64,
}

impl Default for SectionSettings {
    fn default() -> Self {
        Self {
            y_at_zero: -0.30,
            width_cm: 60.0,
            near_edge_x: 0.55,
        }
    }
}

impl SectionSettings {
    /// World y of task position `p_cm`.
    pub fn y(&self, p_cm: f64) -> f64 {
        self.y_at_zero + 0.01 * p_cm
    }

    /// Task position (cm) of world y.
    pub fn p_cm(&self, y: f64) -> f64 {
        (y - self.y_at_zero) * 100.0
    }

    /// Whether task position `p_cm` lies on the section, [0, width_cm]: what the camera maps
    /// onto the fields, hence what the robot can be asked to act on.
    pub fn contains(&self, p_cm: f64) -> bool {
        (0.0..=self.width_cm).contains(&p_cm)
    }
}

/// A window frame: a rectangular ring of four bars lying flat, long along x (away from the robot).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameSettings {
    /// Outer length along x, m (docs/method.md, Task 1: 40 cm small, 50 cm large).
    pub length: f64,
    /// Outer width along the task axis, m (must stay below the layouts' 12 cm spacing).
    pub width: f64,
    /// Bar thickness in the plane, m (what the gripper closes across).
    pub bar: f64,
    /// Bar height, m.
    pub height: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Friction coefficient.
    pub friction: f64,
}

impl FrameSettings {
    /// The small frame: light, one partner carries it.
    pub fn small() -> Self {
        Self {
            length: 0.40,
            width: 0.10,
            bar: 0.02,
            height: 0.03,
            mass: 0.3,
            friction: 0.5,
        }
    }

    /// The large frame: glazed, 3 kg, over the RG2's 2 kg payload, so the robot alone cannot lift it.
    pub fn large() -> Self {
        Self {
            length: 0.50,
            mass: 3.0,
            ..Self::small()
        }
    }
}

impl Default for FrameSettings {
    fn default() -> Self {
        Self::small()
    }
}

/// An open box on the table to the robot's left.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContainerSettings {
    /// Centre of the floor of the inside, on the table top (x, y), m.
    pub centre_xy: [f64; 2],
    /// Inner size (x, y), m.
    pub inner: [f64; 2],
    /// Wall height above the table, m.
    pub wall_height: f64,
    /// Wall thickness, m.
    pub wall: f64,
    /// Height above the table top at which frames carried alone are let go, m.
    pub drop_height: f64,
    /// How far above the container's floor, or above the frames already packed, a frame carried
    /// jointly is let go, m: two partners lower a large frame into the container and set it
    /// down. Let go of by the human above the walls, its far end would fall first and swing the
    /// end still in the gripper, which can catch on a pad and be lifted back out; pressed onto
    /// the frames below, the gripper's pads would be pushed down onto their bars and jam.
    pub joint_drop_clearance: f64,
    /// Where the robot lets frames go, relative to the container's centre (x, y), m: toward
    /// the robot and to the near side, within its reach.
    pub robot_drop_offset: [f64; 2],
    /// Where the human sets down frames carried jointly, relative to the container's centre
    /// (x, y), m (on the near side too: the robot holds the frame's other end).
    pub human_drop_offset: [f64; 2],
    /// Where the human lets go frames it carries alone, relative to the container's centre
    /// (x, y), m: on the far side, clear of where the robot lets its frames go, so the robot's
    /// frame carried in cannot knock the human's off the table.
    pub human_solo_drop_offset: [f64; 2],
}

impl Default for ContainerSettings {
    fn default() -> Self {
        Self {
            centre_xy: [0.80, 0.55],
            inner: [0.68, 0.28],
            wall_height: 0.15,
            wall: 0.01,
            drop_height: 0.20,
            joint_drop_clearance: 0.02,
            robot_drop_offset: [-0.28, -0.07],
            human_drop_offset: [0.22, -0.05],
            human_solo_drop_offset: [0.22, 0.07],
        }
    }
}

/// Which robot stands where (its base on a pedestal), simulated how.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotPlacement {
    /// The robot: a shipped robot's name (`iiwa14-rg2-primitive`, the default, or
    /// `iiwa14-rg2-published`) or a robot profile file (docs/robots.md).
    pub model: String,
    /// Base (mounting face) position, m; the base faces +x.
    pub base: [f64; 3],
    /// Pedestal radius, m (a cylinder from the floor to the base).
    pub pedestal_radius: f64,
    /// How the arm is simulated: "multibody" (effort-limited joint motors on a rapier
    /// multibody, the reference) or "kinematic" (links that follow the commanded joints
    /// exactly, dynamic fingers on a kinematic palm; faster, see docs/physics.md).
    pub dynamics: ArmDynamics,
}

impl Default for RobotPlacement {
    fn default() -> Self {
        Self {
            model: robot::robots::DEFAULT.to_string(),
            base: [0.0, 0.0, 0.67],
            pedestal_radius: 0.15,
            dynamics: ArmDynamics::Multibody,
        }
    }
}

/// Where the human's hand goes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HumanPlacement {
    /// Hand rest point outside the workspace (the human's side), m.
    pub rest: [f64; 3],
    /// Height of hover points above the table top, m.
    pub hover_height: f64,
    /// World x of hover points, m.
    pub hover_x: f64,
    /// Gap between a frame's top and the hand capsule when holding it, m.
    pub grip_gap: f64,
}

impl Default for HumanPlacement {
    fn default() -> Self {
        Self {
            rest: [1.45, 0.0, 1.0],
            hover_height: 0.12,
            hover_x: 0.95,
            grip_gap: 0.002,
        }
    }
}

/// When an episode counts as a physics blow-up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SafetySettings {
    /// Speed above which a body has exploded, m/s.
    pub max_speed: f64,
    /// Distance from the world origin beyond which a body has flown off, m.
    pub max_distance: f64,
}

impl Default for SafetySettings {
    fn default() -> Self {
        Self {
            max_speed: 20.0,
            max_distance: 5.0,
        }
    }
}

/// Reports every non-finite number in `value`, naming its key path.
fn non_finite(path: &str, value: &toml::Value, problems: &mut Vec<String>) {
    let join = |key: &str| {
        if path.is_empty() {
            key.to_string()
        } else {
            format!("{path}.{key}")
        }
    };
    match value {
        toml::Value::Float(x) if !x.is_finite() => {
            problems.push(format!("{path} must be a finite number, not {x}"));
        }
        toml::Value::Table(table) => {
            for (key, item) in table {
                non_finite(&join(key), item, problems);
            }
        }
        toml::Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                non_finite(&format!("{path}[{i}]"), item, problems);
            }
        }
        _ => {}
    }
}

impl SceneSettings {
    /// Reads a settings file (`neatfield scene --settings`); errors name the file.
    pub fn load(path: &std::path::Path) -> Result<Self, crate::SceneError> {
        let text =
            std::fs::read_to_string(path).map_err(|source| crate::SceneError::SettingsRead {
                path: path.to_path_buf(),
                source,
            })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// Reads settings from TOML text (missing keys keep their defaults).
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, crate::SceneError> {
        let settings: Self =
            toml::from_str(text).map_err(|source| crate::SceneError::SettingsToml {
                origin: origin.to_string(),
                source,
            })?;
        let problems = settings.problems();
        if problems.is_empty() {
            Ok(settings)
        } else {
            Err(crate::SceneError::Settings {
                origin: origin.to_string(),
                message: problems.join("; "),
            })
        }
    }

    /// Every problem with the settings.
    pub fn problems(&self) -> Vec<String> {
        let mut problems = self.skills.problems();
        // Every number of the scene goes into the physics, where NaN or infinity has no meaning.
        if let Ok(tree) = toml::Value::try_from(self) {
            non_finite("", &tree, &mut problems);
        }
        if let Err(e) = self.hand.validate() {
            problems.push(e.to_string());
        }
        let mut positive = |name: &str, v: f64| {
            if !(v.is_finite() && v > 0.0) {
                problems.push(format!("{name} must be a positive number, not {v}"));
            }
        };
        positive("physics.dt_s", self.physics.dt_s);
        positive("physics.gravity", self.physics.gravity);
        positive(
            "physics.prediction_distance_m",
            self.physics.prediction_distance_m,
        );
        positive(
            "physics.contact_frequency_hz",
            self.physics.contact_frequency_hz,
        );
        positive(
            "physics.contact_damping_ratio",
            self.physics.contact_damping_ratio,
        );
        for (name, f) in [
            ("small_frame", &self.small_frame),
            ("large_frame", &self.large_frame),
        ] {
            positive(&format!("{name}.length"), f.length);
            positive(&format!("{name}.width"), f.width);
            positive(&format!("{name}.bar"), f.bar);
            positive(&format!("{name}.height"), f.height);
            positive(&format!("{name}.mass"), f.mass);
        }
        positive("container.drop_height", self.container.drop_height);
        positive("safety.max_speed", self.safety.max_speed);
        positive("safety.max_distance", self.safety.max_distance);
        let joint = self.container.joint_drop_clearance;
        if !(joint.is_finite() && joint >= 0.0) {
            problems.push(format!(
                "container.joint_drop_clearance must be finite and not negative, not {joint}"
            ));
        }
        if self.physics.solver_iterations == 0 {
            problems.push("physics.solver_iterations must be at least 1".to_string());
        }
        problems
    }

    /// The robot base position in the world.
    pub fn robot_base(&self) -> Vector3<f64> {
        Vector3::from(self.robot.base)
    }

    /// The hand's rest point.
    pub fn hand_rest(&self) -> Point3<f64> {
        Point3::from(self.human.rest)
    }

    /// The frame settings of a kind.
    pub fn frame(&self, kind: scenarios::FrameKind) -> &FrameSettings {
        match kind {
            scenarios::FrameKind::Small => &self.small_frame,
            scenarios::FrameKind::Large => &self.large_frame,
        }
    }
}
