//! A robot profile: the TOML file beside a URDF that says what the URDF alone does not, which
//! joints are the arm (in order) and which the gripper, how the gripper is driven, the tool
//! frame, home pose and acceleration limits, the grasp geometry, how each link collides, and
//! where `package://` URIs point. The joint count comes from here, not from the code.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::convex_parts::VhacdSettings;
use crate::model::{JointKind, UrdfModel};

/// Largest profile file read, bytes: a profile is a page of names and numbers.
pub const MAX_PROFILE_BYTES: u64 = 1 << 20;

/// Largest number of arm joints a profile may name (a generous bound for serial arms).
pub const MAX_ARM_JOINTS: usize = 16;

/// Slack on the home pose against the joint limits, rad or m (rounding in a written pose).
const HOME_LIMIT_SLACK: f64 = 1e-9;

/// What can be wrong with a profile.
#[derive(Debug, thiserror::Error)]
pub enum ProfileError {
    /// The file could not be read.
    #[error("robot profile {}: cannot read it", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The file is larger than [`MAX_PROFILE_BYTES`].
    #[error("robot profile {}: {bytes} bytes is more than the limit of {MAX_PROFILE_BYTES}", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        bytes: u64,
    },
    /// The text is not TOML of a profile.
    #[error("robot profile {origin}: not a valid profile")]
    Parse {
        /// The file or name.
        origin: String,
        /// What the TOML reader found.
        #[source]
        source: toml::de::Error,
    },
    /// The profile parsed but its content is unusable, or does not fit its URDF.
    #[error("robot profile {origin}: {}", problems.join("; "))]
    Invalid {
        /// The file or name.
        origin: String,
        /// Every problem found.
        problems: Vec<String>,
    },
}

/// How a link's collision shapes enter the physics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CollisionShape {
    /// The URDF's shapes as written: primitives as they are, meshes as triangle meshes.
    #[default]
    AsWritten,
    /// Each mesh replaced by its convex hull.
    ConvexHull,
    /// Each mesh decomposed into convex parts (VHACD), cached on disk.
    ConvexDecomposition,
}

/// The arm: a serial chain from the base to the tool.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmProfile {
    /// The link the arm is mounted by.
    pub base_link: String,
    /// The link the gripper is mounted on.
    pub flange_link: String,
    /// The tool-centre-point link, midway between the finger pads.
    pub tcp_link: String,
    /// The arm's joints, base to flange.
    pub joints: Vec<String>,
    /// The home posture, one value per joint (rad or m): tool down, clear of the table.
    pub home: Vec<f64>,
    /// Largest joint accelerations, one per joint (rad/s^2 or m/s^2); URDF has no such limit.
    pub accelerations: Vec<f64>,
}

/// A gripper joint that follows another, as `<mimic>` says (or as the profile says, for a
/// description that omits it): position = multiplier * leader + offset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MimicProfile {
    /// The following joint.
    pub joint: String,
    /// The joint followed.
    pub follows: String,
    /// Gain on the followed joint's position.
    #[serde(default = "unit_multiplier")]
    pub multiplier: f64,
    /// Added offset.
    #[serde(default)]
    pub offset: f64,
}

fn unit_multiplier() -> f64 {
    1.0
}

/// The gripper: the joint the controller drives, the joints that follow it, its limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GripperProfile {
    /// The gripper's body link, fixed to the flange.
    pub body_link: String,
    /// The joint commanded to open and close.
    pub driver: String,
    /// The links that touch what is grasped.
    pub finger_links: Vec<String>,
    /// Joints that follow another beyond the URDF's own `<mimic>` tags.
    #[serde(default)]
    pub mimic: Vec<MimicProfile>,
    /// Largest opening between the pads, m.
    pub max_opening_m: f64,
    /// Largest grip force, N.
    pub max_force_n: f64,
    /// Speed of each finger, m/s.
    pub finger_speed_m_s: f64,
}

/// The space the gripper takes around the tool frame, for reach and clearance checks: a box
/// of the given half extents centred below the TCP.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspProfile {
    /// Half the box's extent across the fingers' closing direction, m.
    pub box_half_x_m: f64,
    /// Half the box's extent along the tool axis, m.
    pub box_half_z_m: f64,
    /// Where the box's centre sits along the tool axis from the TCP, m.
    pub box_centre_z_m: f64,
}

/// How links collide: a default and exceptions by link name.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CollisionProfile {
    /// For every link not named in `links`.
    pub default: CollisionShape,
    /// Per link.
    pub links: BTreeMap<String, CollisionShape>,
    /// The decomposition's settings, for the links decomposed (parry's defaults if omitted).
    pub vhacd: VhacdSettings,
}

impl CollisionProfile {
    /// The approximation of `link`.
    pub fn of(&self, link: &str) -> CollisionShape {
        self.links.get(link).copied().unwrap_or(self.default)
    }
}

/// A robot profile (see the module).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotProfile {
    /// The robot's name, as `--robot` and recordings name it.
    pub name: String,
    /// What the robot is and where its description comes from.
    #[serde(default)]
    pub description: String,
    /// The URDF, relative to the profile's folder.
    pub urdf: PathBuf,
    /// The arm.
    pub arm: ArmProfile,
    /// The gripper.
    pub gripper: GripperProfile,
    /// The gripper's clearance box.
    pub grasp: GraspProfile,
    /// Collision approximations.
    #[serde(default)]
    pub collision: CollisionProfile,
    /// `package://` names mapped to folders, relative to the profile's folder.
    #[serde(default)]
    pub packages: BTreeMap<String, PathBuf>,
}

impl RobotProfile {
    /// A profile from TOML text; `origin` names it in messages. Checks what can be checked
    /// without the URDF (see [`RobotProfile::check_model`] for the rest).
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, ProfileError> {
        let profile: RobotProfile = toml::from_str(text).map_err(|source| ProfileError::Parse {
            origin: origin.to_string(),
            source,
        })?;
        let problems = profile.problems();
        if !problems.is_empty() {
            return Err(ProfileError::Invalid {
                origin: origin.to_string(),
                problems,
            });
        }
        Ok(profile)
    }

    /// Reads the profile at `path`; its relative paths (the URDF, the packages) are made
    /// relative to the file's folder.
    pub fn load(path: &Path) -> Result<Self, ProfileError> {
        let read = |source| ProfileError::Read {
            path: path.to_path_buf(),
            source,
        };
        let bytes = std::fs::metadata(path).map_err(read)?.len();
        if bytes > MAX_PROFILE_BYTES {
            return Err(ProfileError::TooLarge {
                path: path.to_path_buf(),
                bytes,
            });
        }
        let text = std::fs::read_to_string(path).map_err(read)?;
        let mut profile = Self::from_toml(&text, &path.display().to_string())?;
        let dir = path.parent().unwrap_or(Path::new("."));
        profile.urdf = dir.join(&profile.urdf);
        for folder in profile.packages.values_mut() {
            *folder = dir.join(&*folder);
        }
        Ok(profile)
    }

    /// The number of arm joints.
    pub fn arm_dof(&self) -> usize {
        self.arm.joints.len()
    }

    /// Every problem that needs no URDF: counts that must match, numbers that must be finite.
    pub fn problems(&self) -> Vec<String> {
        let mut problems = Vec::new();
        let dof = self.arm.joints.len();
        if dof == 0 || dof > MAX_ARM_JOINTS {
            problems.push(format!(
                "arm.joints names {dof} joints; an arm has 1 to {MAX_ARM_JOINTS}"
            ));
        }
        for (name, values) in [
            ("arm.home", &self.arm.home),
            ("arm.accelerations", &self.arm.accelerations),
        ] {
            if values.len() != dof {
                problems.push(format!(
                    "{name} has {} values for {dof} arm joints",
                    values.len()
                ));
            }
            if let Some(v) = values.iter().find(|v| !v.is_finite()) {
                problems.push(format!("{name} holds {v}, not a finite number"));
            }
        }
        if let Some(a) = self.arm.accelerations.iter().find(|a| **a <= 0.0) {
            problems.push(format!(
                "arm.accelerations holds {a}; each must be positive"
            ));
        }
        let mut seen = std::collections::BTreeSet::new();
        for joint in &self.arm.joints {
            if !seen.insert(joint) {
                problems.push(format!("arm.joints names `{joint}` twice"));
            }
        }
        if seen.contains(&self.gripper.driver) {
            problems.push(format!(
                "gripper.driver `{}` is also an arm joint",
                self.gripper.driver
            ));
        }
        let g = &self.gripper;
        for (name, v) in [
            ("gripper.max_opening_m", g.max_opening_m),
            ("gripper.max_force_n", g.max_force_n),
            ("gripper.finger_speed_m_s", g.finger_speed_m_s),
            ("grasp.box_half_x_m", self.grasp.box_half_x_m),
            ("grasp.box_half_z_m", self.grasp.box_half_z_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                problems.push(format!("{name} must be a positive number, not {v}"));
            }
        }
        if !self.grasp.box_centre_z_m.is_finite() {
            problems.push(format!(
                "grasp.box_centre_z_m must be finite, not {}",
                self.grasp.box_centre_z_m
            ));
        }
        if g.finger_links.is_empty() {
            problems.push("gripper.finger_links names no link".to_string());
        }
        for m in &g.mimic {
            if !(m.multiplier.is_finite() && m.offset.is_finite()) {
                problems.push(format!(
                    "gripper.mimic of `{}`: multiplier and offset must be finite",
                    m.joint
                ));
            }
        }
        problems.extend(self.collision.vhacd.problems());
        problems
    }

    /// Every way the profile does not fit `model`: names that are not there, joints of the
    /// wrong kind, a home pose outside the limits, a driver that cannot move.
    pub fn model_problems(&self, model: &UrdfModel) -> Vec<String> {
        let mut problems = Vec::new();
        for (what, link) in [
            ("arm.base_link", &self.arm.base_link),
            ("arm.flange_link", &self.arm.flange_link),
            ("arm.tcp_link", &self.arm.tcp_link),
            ("gripper.body_link", &self.gripper.body_link),
        ]
        .into_iter()
        .chain(
            self.gripper
                .finger_links
                .iter()
                .map(|l| ("gripper.finger_links", l)),
        ) {
            if model.link(link).is_none() {
                problems.push(format!("{what}: the URDF has no link `{link}`"));
            }
        }
        for (i, name) in self.arm.joints.iter().enumerate() {
            let Some(joint) = model.joint(name) else {
                problems.push(format!("arm.joints: the URDF has no joint `{name}`"));
                continue;
            };
            if joint.kind == JointKind::Fixed {
                problems.push(format!("arm.joints: `{name}` is fixed"));
                continue;
            }
            if let (Some(limits), Some(&home)) = (joint.limits, self.arm.home.get(i)) {
                if !limits.contains(home, HOME_LIMIT_SLACK) {
                    problems.push(format!(
                        "arm.home: {home} for `{name}` is outside its limits [{}, {}]",
                        limits.lower, limits.upper
                    ));
                }
            }
        }
        match model.joint(&self.gripper.driver) {
            None => problems.push(format!(
                "gripper.driver: the URDF has no joint `{}`",
                self.gripper.driver
            )),
            Some(j) if j.kind == JointKind::Fixed => problems.push(format!(
                "gripper.driver: `{}` is fixed",
                self.gripper.driver
            )),
            Some(_) => {}
        }
        for m in &self.gripper.mimic {
            for name in [&m.joint, &m.follows] {
                if model.joint(name).is_none() {
                    problems.push(format!("gripper.mimic: the URDF has no joint `{name}`"));
                }
            }
        }
        for link in self.collision.links.keys() {
            if model.link(link).is_none() {
                problems.push(format!("collision.links: the URDF has no link `{link}`"));
            }
        }
        problems
    }

    /// [`RobotProfile::model_problems`] as an error naming `origin`.
    pub fn check_model(&self, model: &UrdfModel, origin: &str) -> Result<(), ProfileError> {
        let problems = self.model_problems(model);
        if problems.is_empty() {
            Ok(())
        } else {
            Err(ProfileError::Invalid {
                origin: origin.to_string(),
                problems,
            })
        }
    }
}
