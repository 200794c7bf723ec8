//! A gripper linkage: one driver joint, every other gripper joint following it by `<mimic>` (or
//! the profile's `gripper.mimic`), and the opening between the pads as a function of the
//! driver, found once by forward kinematics of the finger links' collision geometry (the RG2 of
//! the published robot: a revolute `finger_joint` and five followers).

use std::collections::BTreeMap;

use nalgebra::{Point3, Vector3};

use crate::error::RobotError;
use crate::loader::Description;
use crate::urdf_rs;

/// Driver positions sampled over its range for the opening table.
const TABLE_SAMPLES: usize = 256;

/// How far the profile's largest opening may exceed the linkage's, m (the table's rounding).
const OPENING_SLACK_M: f64 = 1e-3;

/// One joint that follows the driver: its position is `multiplier * driver + offset`.
#[derive(Debug, Clone, PartialEq)]
pub struct Follower {
    /// The URDF joint.
    pub name: String,
    /// Gain on the driver's position (through any follower it follows).
    pub multiplier: f64,
    /// Offset, rad or m.
    pub offset: f64,
}

/// The linkage and its opening table (see the module).
#[derive(Debug, Clone)]
pub struct Linkage {
    /// The driver joint.
    pub driver: String,
    /// Every follower, in the order of [`Description::gripper_joints`].
    pub followers: Vec<Follower>,
    /// Driver positions, ascending, over its limits.
    positions: Vec<f64>,
    /// The opening at each, m.
    openings: Vec<f64>,
    /// The same table ascending in the opening (openings, then positions), for the inverse.
    by_opening: (Vec<f64>, Vec<f64>),
}

impl Linkage {
    /// The linkage of `robot`'s gripper, or why it has none: a follower whose chain is not the
    /// gripper's, finger links without collision geometry, or an opening that does not change
    /// one way over the driver's range.
    pub fn of(robot: &Description) -> Result<Self, RobotError> {
        let model = &robot.model;
        let gripper = &robot.profile.gripper;
        let invalid = |problem: String| RobotError::Invalid {
            file: model.source().to_string(),
            element: format!("gripper `{}`", gripper.driver),
            problem,
        };
        let driver = model.require_joint(&gripper.driver)?;
        let limits = driver
            .limits
            .ok_or_else(|| invalid("the driver has no limits".into()))?;
        let joints = robot.gripper_joints();
        // Each follower in terms of the driver: a follower of a follower composes the two.
        let mut resolved: BTreeMap<String, (f64, f64)> = BTreeMap::new();
        resolved.insert(driver.name.clone(), (1.0, 0.0));
        let mut followers = Vec::new();
        for _ in 0..joints.len() {
            for joint in &joints {
                let Some((leader, m, o)) = &joint.follows else {
                    continue;
                };
                if resolved.contains_key(&joint.name) {
                    continue;
                }
                if let Some(&(lm, lo)) = resolved.get(leader) {
                    resolved.insert(joint.name.clone(), (m * lm, m * lo + o));
                }
            }
        }
        for joint in joints.iter().skip(1) {
            let &(multiplier, offset) = resolved
                .get(&joint.name)
                .ok_or_else(|| invalid(format!("`{}` follows no chain to it", joint.name)))?;
            followers.push(Follower {
                name: joint.name.clone(),
                multiplier,
                offset,
            });
        }
        let mut linkage = Self {
            driver: driver.name.clone(),
            followers,
            positions: Vec::new(),
            openings: Vec::new(),
            by_opening: (Vec::new(), Vec::new()),
        };
        let (mut positions, mut openings) = (Vec::new(), Vec::new());
        let pads = gripper
            .finger_links
            .iter()
            .map(|link| pad_points(robot, link))
            .collect::<Result<Vec<_>, _>>()?;
        let [left, right] = pads.as_slice() else {
            return Err(invalid(format!(
                "gripper.finger_links names {} links; a linkage closes two pads",
                pads.len()
            )));
        };
        let chains = gripper
            .finger_links
            .iter()
            .map(|link| model.chain(&gripper.body_link, link))
            .collect::<Result<Vec<_>, _>>()?;
        let pose_at = |chain: &crate::Chain, position: f64| -> Result<crate::Pose, RobotError> {
            let values = linkage.joint_values(position);
            let q = chain
                .joint_names()
                .iter()
                .map(|name| {
                    values
                        .iter()
                        .find(|(n, _)| n == name)
                        .map(|(_, v)| *v)
                        .ok_or_else(|| {
                            invalid(format!(
                                "`{name}` moves a finger but neither drives nor follows"
                            ))
                        })
                })
                .collect::<Result<Vec<_>, _>>()?;
            chain.forward(&q)
        };
        // The closing axis: from the left pad to the right one, at the widest opening's end of
        // the range as at the other (the sign is found below).
        let centre = |points: &[Point3<f64>], pose: &crate::Pose| -> Point3<f64> {
            let sum = points
                .iter()
                .fold(Vector3::zeros(), |s, p| s + (pose * p).coords);
            Point3::from(sum / points.len() as f64)
        };
        let ends = [limits.lower, limits.upper];
        let mut axis = Vector3::zeros();
        for end in ends {
            let (l, r) = (pose_at(&chains[0], end)?, pose_at(&chains[1], end)?);
            axis += centre(right, &r) - centre(left, &l);
        }
        let axis = axis
            .try_normalize(1e-9)
            .ok_or_else(|| invalid("the two pads do not lie apart".into()))?;
        for i in 0..TABLE_SAMPLES {
            let position = limits.lower
                + (limits.upper - limits.lower) * i as f64 / (TABLE_SAMPLES - 1) as f64;
            let (l, r) = (
                pose_at(&chains[0], position)?,
                pose_at(&chains[1], position)?,
            );
            let inner_left = left
                .iter()
                .map(|p| (l * p).coords.dot(&axis))
                .fold(f64::MIN, f64::max);
            let inner_right = right
                .iter()
                .map(|p| (r * p).coords.dot(&axis))
                .fold(f64::MAX, f64::min);
            positions.push(position);
            openings.push(inner_right - inner_left);
        }
        linkage.by_opening = if openings[0] <= openings[openings.len() - 1] {
            (openings.clone(), positions.clone())
        } else {
            (
                openings.iter().rev().copied().collect(),
                positions.iter().rev().copied().collect(),
            )
        };
        linkage.positions = positions;
        linkage.openings = openings;
        let rising = linkage.openings.windows(2).all(|w| w[1] > w[0]);
        let falling = linkage.openings.windows(2).all(|w| w[1] < w[0]);
        if !rising && !falling {
            return Err(invalid(format!(
                "the opening between {:?} does not change one way over the driver's range {} .. {}",
                gripper.finger_links, limits.lower, limits.upper
            )));
        }
        let widest = linkage.largest_opening();
        if gripper.max_opening_m > widest + OPENING_SLACK_M {
            return Err(invalid(format!(
                "gripper.max_opening_m is {} m, but its pads open {widest:.4} m at most",
                gripper.max_opening_m
            )));
        }
        Ok(linkage)
    }

    /// Every gripper joint's position with the driver at `position`: the driver first, then the
    /// followers.
    pub fn joint_values(&self, position: f64) -> Vec<(String, f64)> {
        std::iter::once((self.driver.clone(), position))
            .chain(
                self.followers
                    .iter()
                    .map(|f| (f.name.clone(), f.multiplier * position + f.offset)),
            )
            .collect()
    }

    /// The opening between the pads with the driver at `position` (clamped to its range), m.
    pub fn opening_at(&self, position: f64) -> f64 {
        interpolate(&self.positions, &self.openings, position)
    }

    /// The driver position that opens the pads by `opening` (clamped to the openings there are).
    pub fn position_for(&self, opening: f64) -> f64 {
        let (openings, positions) = &self.by_opening;
        interpolate(openings, positions, opening)
    }

    /// How the opening changes with the driver at `position`, m per rad (or per m).
    pub fn opening_slope(&self, position: f64) -> f64 {
        let step = (self.positions[1] - self.positions[0]).abs();
        let lo = self.opening_at(position - step);
        let hi = self.opening_at(position + step);
        (hi - lo) / (2.0 * step)
    }

    /// [`Linkage::opening_slope`] as a magnitude: the lever from the driver's torque to the
    /// grip force.
    pub fn opening_rate(&self, position: f64) -> f64 {
        self.opening_slope(position).abs()
    }

    /// The widest opening the linkage reaches, m.
    pub fn largest_opening(&self) -> f64 {
        self.openings.iter().copied().fold(f64::MIN, f64::max)
    }

    /// The driver's range, lowest first.
    pub fn range(&self) -> (f64, f64) {
        (self.positions[0], self.positions[self.positions.len() - 1])
    }
}

/// `ys` at `x` on the polyline through (`xs`, `ys`), `xs` ascending; clamped at the ends.
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let last = xs.len() - 1;
    if x.is_nan() || x <= xs[0] {
        return ys[0];
    }
    if x >= xs[last] {
        return ys[last];
    }
    let i = xs.partition_point(|&v| v <= x).clamp(1, last);
    let t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
    ys[i - 1] + t * (ys[i] - ys[i - 1])
}

/// The points of `link`'s collision geometry in the link frame: its mesh colliders' vertices
/// and its boxes' corners.
fn pad_points(robot: &Description, link: &str) -> Result<Vec<Point3<f64>>, RobotError> {
    let mut points: Vec<Point3<f64>> = robot
        .mesh_colliders()
        .iter()
        .filter(|m| m.link == link)
        .flat_map(|m| m.points.iter().copied())
        .collect();
    if let Some(urdf) = robot.urdf.links.iter().find(|l| l.name == link) {
        for collision in &urdf.collision {
            if let urdf_rs::Geometry::Box { size } = &collision.geometry {
                let origin = crate::model::read_pose(&collision.origin).unwrap_or_default();
                let [x, y, z] = size.0.map(|s| 0.5 * s);
                for corner in 0..8 {
                    let sign = |bit: usize| if corner & bit == 0 { -1.0 } else { 1.0 };
                    points.push(origin * Point3::new(sign(1) * x, sign(2) * y, sign(4) * z));
                }
            }
        }
    }
    if points.is_empty() {
        return Err(RobotError::Invalid {
            file: robot.model.source().to_string(),
            element: format!("finger link `{link}`"),
            problem: "has no collision mesh or box to find its pad on".into(),
        });
    }
    Ok(points)
}
