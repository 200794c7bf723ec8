//! The URDF read into a validated robot model: links with their inertials, joints with their
//! origins, axes and limits, and the tree that connects them.

use std::path::Path;

use nalgebra::{Matrix3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::description::{IIWA14_RG2_URDF, IIWA14_RG2_URDF_PATH};
use crate::error::RobotError;
use crate::urdf_rs;
use crate::Pose;

/// How a joint moves its child link relative to its parent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, within position limits (radians).
    Revolute,
    /// Translation along the axis, within position limits (metres).
    Prismatic,
    /// No motion: the child is rigidly attached.
    Fixed,
}

/// A moving joint's limits, in the joint's units (rad or m, per second, Nm or N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lowest position.
    pub lower: f64,
    /// Highest position.
    pub upper: f64,
    /// Largest speed (rad/s or m/s).
    pub velocity: f64,
    /// Largest torque or force (Nm or N).
    pub effort: f64,
}

impl JointLimits {
    /// The position limited to `[lower, upper]`.
    pub fn clamp(&self, position: f64) -> f64 {
        position.clamp(self.lower, self.upper)
    }

    /// Whether the position is within `[lower, upper]` (with `tolerance` of slack).
    pub fn contains(&self, position: f64, tolerance: f64) -> bool {
        position >= self.lower - tolerance && position <= self.upper + tolerance
    }
}

/// A joint whose position follows another joint's: `position = multiplier * other + offset`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mimic {
    /// The joint followed.
    pub joint: String,
    /// Gain on the followed joint's position.
    pub multiplier: f64,
    /// Added offset.
    pub offset: f64,
    /// Whether the joint's limits are its leader's mapped through the mimic, because the URDF
    /// gives it none of its own (limits `lower == upper`, as CAD exporters write `0..0` for a
    /// joint that only follows): such a joint moves as the mimic says, never locked.
    pub limits_from_leader: bool,
}

/// One joint of the model.
#[derive(Debug, Clone)]
pub struct Joint {
    /// The URDF joint name.
    pub name: String,
    /// How it moves.
    pub kind: JointKind,
    /// The parent link's name.
    pub parent: String,
    /// The child link's name.
    pub child: String,
    /// The joint frame in the parent link's frame (the child frame at position 0).
    pub origin: Pose,
    /// The motion axis in the joint frame (unit length; meaningless for fixed joints).
    pub axis: Unit<Vector3<f64>>,
    /// Position, velocity and effort limits; `Some` exactly for revolute and prismatic joints
    /// (a follower without limits of its own gets its leader's, see [`Mimic::limits_from_leader`]).
    pub limits: Option<JointLimits>,
    /// The joint this one mimics, if any (the URDF `<mimic>`; rapier3d-urdf ignores it).
    pub mimic: Option<Mimic>,
}

/// A link's mass properties.
#[derive(Debug, Clone, PartialEq)]
pub struct Inertial {
    /// Mass, kg.
    pub mass: f64,
    /// The centre-of-mass frame in the link frame (inertia is expressed in it).
    pub origin: Pose,
    /// Inertia tensor about the centre of mass, kg m^2.
    pub inertia: Matrix3<f64>,
}

/// One link of the model.
#[derive(Debug, Clone)]
pub struct Link {
    /// The URDF link name.
    pub name: String,
    /// Mass properties; `None` for frames without mass (flange, TCP).
    pub inertial: Option<Inertial>,
}

/// A robot read from a URDF and checked: unique names, one root, a tree, finite numbers, and
/// limits on every moving joint.
#[derive(Debug, Clone)]
pub struct UrdfModel {
    name: String,
    source: String,
    links: Vec<Link>,
    joints: Vec<Joint>,
    root: usize,
    urdf: urdf_rs::Robot,
}

impl UrdfModel {
    /// The primitive iiwa 14 R820 with the RG2's model (the embedded
    /// `robot/robots/iiwa14-rg2-primitive/iiwa14_rg2.urdf`), for tests and tools.
    pub fn iiwa14_rg2() -> Result<Self, RobotError> {
        Self::from_urdf_str(IIWA14_RG2_URDF, IIWA14_RG2_URDF_PATH)
    }

    /// Reads a URDF file.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Self, RobotError> {
        let path = path.as_ref();
        let xml = std::fs::read_to_string(path).map_err(|source| RobotError::Read {
            file: path.to_path_buf(),
            source,
        })?;
        Self::from_urdf_str(&xml, &path.display().to_string())
    }

    /// Reads URDF text; `source` names it in error messages (a path, or "embedded").
    pub fn from_urdf_str(xml: &str, source: &str) -> Result<Self, RobotError> {
        let robot = urdf_rs::read_from_string(xml).map_err(|e| RobotError::Parse {
            file: source.to_string(),
            source: e,
        })?;
        Self::from_urdf(&robot, source)
    }

    /// Builds the model from an already parsed urdf-rs robot, checking it.
    pub fn from_urdf(robot: &urdf_rs::Robot, source: &str) -> Result<Self, RobotError> {
        let invalid = |element: String, problem: String| RobotError::Invalid {
            file: source.to_string(),
            element,
            problem,
        };
        if robot.links.is_empty() {
            return Err(invalid("<robot>".into(), "has no <link>".into()));
        }
        let mut links = Vec::with_capacity(robot.links.len());
        for link in &robot.links {
            if links.iter().any(|l: &Link| l.name == link.name) {
                return Err(invalid(
                    format!("link `{}`", link.name),
                    "name used twice".into(),
                ));
            }
            links.push(Link {
                name: link.name.clone(),
                inertial: read_inertial(link).map_err(|(element, problem)| {
                    invalid(format!("link `{}` {element}", link.name), problem)
                })?,
            });
        }
        let mut joints = Vec::with_capacity(robot.joints.len());
        for joint in &robot.joints {
            let element = format!("joint `{}`", joint.name);
            if joints.iter().any(|j: &Joint| j.name == joint.name) {
                return Err(invalid(element, "name used twice".into()));
            }
            for (role, name) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
                if !links.iter().any(|l| &l.name == name) {
                    return Err(invalid(
                        format!("{element} <{role}>"),
                        format!("no link named `{name}`"),
                    ));
                }
            }
            if joints.iter().any(|j: &Joint| j.child == joint.child.link) {
                return Err(invalid(
                    format!("{element} <child>"),
                    format!("link `{}` already has a parent joint", joint.child.link),
                ));
            }
            joints.push(
                read_joint(joint)
                    .map_err(|(part, problem)| invalid(format!("{element} {part}"), problem))?,
            );
        }
        derive_follower_limits(&mut joints)
            .map_err(|(joint, problem)| invalid(format!("joint `{joint}` <mimic>"), problem))?;
        let roots: Vec<usize> = (0..links.len())
            .filter(|&i| !joints.iter().any(|j| j.child == links[i].name))
            .collect();
        let root = match roots.as_slice() {
            [root] => *root,
            [] => {
                return Err(invalid(
                    "<robot>".into(),
                    "no root link (the joints form a loop)".into(),
                ))
            }
            many => {
                let names: Vec<&str> = many.iter().map(|&i| links[i].name.as_str()).collect();
                return Err(invalid(
                    "<robot>".into(),
                    format!(
                        "{} root links ({}); the links must form one tree",
                        many.len(),
                        names.join(", ")
                    ),
                ));
            }
        };
        let model = Self {
            name: robot.name.clone(),
            source: source.to_string(),
            links,
            joints,
            root,
            urdf: robot.clone(),
        };
        // One root and one parent per link still allows a detached loop; every link must hang below the root.
        for link in &model.links {
            if model.path_from_root(&link.name).is_none() {
                return Err(invalid(
                    format!("link `{}`", link.name),
                    "not connected to the root link".into(),
                ));
            }
        }
        for joint in &model.joints {
            if let Some(mimic) = &joint.mimic {
                if model.joint(&mimic.joint).is_none() {
                    return Err(invalid(
                        format!("joint `{}` <mimic>", joint.name),
                        format!("no joint named `{}`", mimic.joint),
                    ));
                }
            }
        }
        Ok(model)
    }

    /// The parsed URDF as urdf-rs 0.9 types, for rapier3d-urdf (`UrdfRobot::from_robot`).
    pub fn urdf(&self) -> &urdf_rs::Robot {
        &self.urdf
    }

    /// The URDF robot name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Where the model was read from (a path or a source name), as used in error messages.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// All links, in URDF order.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// All joints, in URDF order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The root link (the one that is no joint's child).
    pub fn root_link(&self) -> &Link {
        &self.links[self.root]
    }

    /// The link with this name.
    pub fn link(&self, name: &str) -> Option<&Link> {
        self.links.iter().find(|l| l.name == name)
    }

    /// The joint with this name.
    pub fn joint(&self, name: &str) -> Option<&Joint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// The joint with this name, or an error naming the file and the joint.
    pub fn require_joint(&self, name: &str) -> Result<&Joint, RobotError> {
        self.joint(name).ok_or_else(|| RobotError::UnknownJoint {
            file: self.source.clone(),
            joint: name.to_string(),
        })
    }

    /// The sum of all link masses, kg.
    pub fn total_mass(&self) -> f64 {
        self.links
            .iter()
            .filter_map(|l| l.inertial.as_ref())
            .map(|i| i.mass)
            .sum()
    }

    /// The sum of the named links' masses, kg.
    pub fn mass_of(&self, names: &[&str]) -> Result<f64, RobotError> {
        names.iter().try_fold(0.0, |sum, name| {
            let link = self.link(name).ok_or_else(|| RobotError::UnknownLink {
                file: self.source.clone(),
                link: name.to_string(),
            })?;
            Ok(sum + link.inertial.as_ref().map_or(0.0, |i| i.mass))
        })
    }

    /// The joints from the root down to the named link, root first; `None` if the link is unknown
    /// or not connected.
    pub(crate) fn path_from_root(&self, link: &str) -> Option<Vec<&Joint>> {
        let mut path = Vec::new();
        let mut current = link;
        self.link(link)?;
        while current != self.links[self.root].name {
            let joint = self.joints.iter().find(|j| j.child == current)?;
            path.push(joint);
            current = &joint.parent;
            if path.len() > self.joints.len() {
                return None; // a loop not through the root
            }
        }
        path.reverse();
        Some(path)
    }
}

/// Gives every joint marked `limits_from_leader` its leader's limits mapped through the mimic:
/// range `multiplier * [lower, upper] + offset`, speed `|multiplier|` times the leader's, the
/// leader's effort (the leader's drive moves both). The leader must have limits of its own.
fn derive_follower_limits(joints: &mut [Joint]) -> Result<(), (String, String)> {
    for i in 0..joints.len() {
        let Some(mimic) = joints[i].mimic.clone().filter(|m| m.limits_from_leader) else {
            continue;
        };
        let follower = joints[i].name.clone();
        let leader = joints
            .iter()
            .find(|j| j.name == mimic.joint)
            .ok_or_else(|| {
                (
                    follower.clone(),
                    format!("no joint named `{}`", mimic.joint),
                )
            })?;
        let own_limits = leader
            .limits
            .filter(|_| !leader.mimic.as_ref().is_some_and(|m| m.limits_from_leader));
        let Some(l) = own_limits else {
            return Err((
                follower,
                format!(
                    "has no limits of its own and its leader `{}` has none to lend",
                    leader.name
                ),
            ));
        };
        let (m, o) = (mimic.multiplier, mimic.offset);
        let (a, b) = (m * l.lower + o, m * l.upper + o);
        if a == b {
            return Err((
                follower,
                "has no limits of its own and a multiplier of 0 gives it no range".into(),
            ));
        }
        joints[i].limits = Some(JointLimits {
            lower: a.min(b),
            upper: a.max(b),
            velocity: m.abs() * l.velocity,
            effort: l.effort,
        });
    }
    Ok(())
}

/// What is wrong with an `<origin>` that [`read_pose`] refuses.
const POSE_NOT_FINITE: &str = "xyz and rpy must be finite";

/// The link's inertial, or (part, problem) when its numbers are unusable.
fn read_inertial(link: &urdf_rs::Link) -> Result<Option<Inertial>, (String, String)> {
    let inertial = &link.inertial;
    let mass = inertial.mass.value;
    if !mass.is_finite() || mass < 0.0 {
        return Err((
            "<inertial><mass>".into(),
            format!("mass {mass} must be finite and not negative"),
        ));
    }
    let i = &inertial.inertia;
    let values = [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    if values.iter().any(|v| !v.is_finite()) {
        return Err(("<inertial><inertia>".into(), "values must be finite".into()));
    }
    if mass == 0.0 {
        // urdf-rs fills a missing <inertial> with zeros: a massless frame such as the TCP.
        return Ok(None);
    }
    if i.ixx < 0.0 || i.iyy < 0.0 || i.izz < 0.0 {
        return Err((
            "<inertial><inertia>".into(),
            "diagonal moments must not be negative".into(),
        ));
    }
    Ok(Some(Inertial {
        mass,
        origin: read_pose(&inertial.origin).ok_or_else(|| {
            (
                "<inertial><origin>".to_string(),
                POSE_NOT_FINITE.to_string(),
            )
        })?,
        inertia: Matrix3::new(
            i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
        ),
    }))
}

/// The joint in model form, or (part, problem).
fn read_joint(joint: &urdf_rs::Joint) -> Result<Joint, (String, String)> {
    let kind = match joint.joint_type {
        urdf_rs::JointType::Revolute => JointKind::Revolute,
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        urdf_rs::JointType::Fixed => JointKind::Fixed,
        ref other => {
            // Continuous, floating, planar and spherical joints are not in this robot and would
            // need more than one limit or coordinate.
            return Err(("type".into(), format!("unsupported joint type {other:?}")));
        }
    };
    let origin = read_pose(&joint.origin)
        .ok_or_else(|| ("<origin>".to_string(), POSE_NOT_FINITE.to_string()))?;
    let axis = Vector3::from(joint.axis.xyz.0);
    let axis = if kind == JointKind::Fixed {
        Unit::new_normalize(Vector3::x())
    } else {
        if !axis.iter().all(|v| v.is_finite()) || axis.norm() < 1e-9 {
            return Err((
                "<axis>".into(),
                format!("axis {:?} must be finite and non-zero", joint.axis.xyz.0),
            ));
        }
        Unit::new_normalize(axis)
    };
    // A mimicking joint written with `lower == upper` has no range of its own: it takes its
    // leader's, mapped through the mimic, once every joint is read (see `limits_from_leader`).
    let follows_without_limits =
        kind != JointKind::Fixed && joint.mimic.is_some() && joint.limit.lower == joint.limit.upper;
    let limits = if kind == JointKind::Fixed || follows_without_limits {
        None
    } else {
        let l = &joint.limit;
        let all = [l.lower, l.upper, l.velocity, l.effort];
        if all.iter().any(|v| !v.is_finite()) {
            return Err(("<limit>".into(), "values must be finite".into()));
        }
        // urdf-rs turns a missing <limit> into zeros, so zero speed or effort means "missing".
        if l.velocity <= 0.0 || l.effort <= 0.0 {
            return Err((
                "<limit>".into(),
                format!(
                    "missing or non-positive velocity ({}) or effort ({})",
                    l.velocity, l.effort
                ),
            ));
        }
        if l.lower >= l.upper {
            return Err((
                "<limit>".into(),
                format!("lower {} must be below upper {}", l.lower, l.upper),
            ));
        }
        Some(JointLimits {
            lower: l.lower,
            upper: l.upper,
            velocity: l.velocity,
            effort: l.effort,
        })
    };
    let mimic = match &joint.mimic {
        Some(m) => {
            let multiplier = m.multiplier.unwrap_or(1.0);
            let offset = m.offset.unwrap_or(0.0);
            if !multiplier.is_finite() || !offset.is_finite() {
                return Err((
                    "<mimic>".into(),
                    "multiplier and offset must be finite".into(),
                ));
            }
            Some(Mimic {
                joint: m.joint.clone(),
                multiplier,
                offset,
                limits_from_leader: follows_without_limits,
            })
        }
        None => None,
    };
    Ok(Joint {
        name: joint.name.clone(),
        kind,
        parent: joint.parent.link.clone(),
        child: joint.child.link.clone(),
        origin,
        axis,
        limits,
        mimic,
    })
}

/// A URDF `<origin>` as a pose: translation `xyz`, rotation from fixed-axis roll, pitch, yaw
/// (R = Rz(yaw) Ry(pitch) Rx(roll), which is nalgebra's `from_euler_angles`); `None` when a
/// number is not finite ([`POSE_NOT_FINITE`]).
pub(crate) fn read_pose(pose: &urdf_rs::Pose) -> Option<Pose> {
    let [x, y, z] = pose.xyz.0;
    let [roll, pitch, yaw] = pose.rpy.0;
    if ![x, y, z, roll, pitch, yaw].iter().all(|v| v.is_finite()) {
        return None;
    }
    Some(Pose::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    ))
}
