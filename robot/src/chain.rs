//! Serial chains of a robot model: forward kinematics and geometric Jacobians, computed in f64
//! directly from the URDF joint origins and axes.

use nalgebra::{DMatrix, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::RobotError;
use crate::model::{JointKind, JointLimits, UrdfModel};
use crate::Pose;

/// How one step of a chain moves.
#[derive(Debug, Clone, Copy)]
enum Motion {
    Fixed,
    Revolute(Unit<Vector3<f64>>),
    Prismatic(Unit<Vector3<f64>>),
}

/// One joint of a chain: its fixed origin, then its motion.
#[derive(Debug, Clone)]
struct Step {
    name: String,
    origin: Pose,
    motion: Motion,
    limits: Option<JointLimits>,
}

/// The joints from a base link down to a tip link, fixed ones included; positions are given for
/// the moving (revolute and prismatic) joints only, base first.
#[derive(Debug, Clone)]
pub struct Chain {
    base: String,
    tip: String,
    steps: Vec<Step>,
    moving: Vec<usize>,
}

impl UrdfModel {
    /// The chain from `base` down to `tip` (both link names).
    pub fn chain(&self, base: &str, tip: &str) -> Result<Chain, RobotError> {
        let unknown = |link: &str| RobotError::UnknownLink {
            file: self.source().to_string(),
            link: link.to_string(),
        };
        let base_path = self.path_from_root(base).ok_or_else(|| unknown(base))?;
        let tip_path = self.path_from_root(tip).ok_or_else(|| unknown(tip))?;
        // The tip's path from the root must pass through the base: the base's path is its prefix.
        let below = tip_path.len() >= base_path.len()
            && base_path
                .iter()
                .zip(&tip_path)
                .all(|(a, b)| a.name == b.name);
        if !below {
            return Err(RobotError::NotAChain {
                file: self.source().to_string(),
                base: base.to_string(),
                tip: tip.to_string(),
            });
        }
        let steps: Vec<Step> = tip_path[base_path.len()..]
            .iter()
            .map(|joint| Step {
                name: joint.name.clone(),
                origin: joint.origin,
                motion: match joint.kind {
                    JointKind::Fixed => Motion::Fixed,
                    JointKind::Revolute => Motion::Revolute(joint.axis),
                    JointKind::Prismatic => Motion::Prismatic(joint.axis),
                },
                limits: joint.limits,
            })
            .collect();
        let moving = (0..steps.len())
            .filter(|&i| !matches!(steps[i].motion, Motion::Fixed))
            .collect();
        Ok(Chain {
            base: base.to_string(),
            tip: tip.to_string(),
            steps,
            moving,
        })
    }
}

impl Chain {
    /// The base link's name.
    pub fn base(&self) -> &str {
        &self.base
    }

    /// The tip link's name.
    pub fn tip(&self) -> &str {
        &self.tip
    }

    /// The number of moving joints (the length of a position vector).
    pub fn dof(&self) -> usize {
        self.moving.len()
    }

    /// The moving joints' names, base first.
    pub fn joint_names(&self) -> Vec<&str> {
        self.moving
            .iter()
            .map(|&i| self.steps[i].name.as_str())
            .collect()
    }

    /// The moving joints' limits, base first.
    pub fn limits(&self) -> Vec<JointLimits> {
        // Every moving joint has limits: the model rejects revolute and prismatic joints without.
        self.moving
            .iter()
            .filter_map(|&i| self.steps[i].limits)
            .collect()
    }

    /// The tip's pose in the base frame.
    pub fn forward(&self, q: &[f64]) -> Result<Pose, RobotError> {
        self.check(q)?;
        let mut pose = Pose::identity();
        let mut next = 0;
        for step in &self.steps {
            pose *= step.origin * motion_pose(step.motion, q, &mut next);
        }
        Ok(pose)
    }

    /// Each moving joint's frame (at its origin, before its own motion) in the base frame, base
    /// first; its translation is the joint's position, e.g. the heights of A1..A7 at q = 0.
    pub fn joint_frames(&self, q: &[f64]) -> Result<Vec<Pose>, RobotError> {
        Ok(self.frames(q)?.0)
    }

    /// The tip pose and the 6 x dof geometric Jacobian in the base frame: rows 0-2 the tip's
    /// linear velocity, rows 3-5 its angular velocity, per unit joint rate.
    pub fn jacobian(&self, q: &[f64]) -> Result<(Pose, DMatrix<f64>), RobotError> {
        let (frames, tip) = self.frames(q)?;
        let mut jacobian = DMatrix::zeros(6, self.dof());
        let tip_position = tip.translation.vector;
        for (column, (&i, frame)) in self.moving.iter().zip(&frames).enumerate() {
            match self.steps[i].motion {
                Motion::Revolute(axis) => {
                    let w = frame.rotation * axis.into_inner();
                    let v = w.cross(&(tip_position - frame.translation.vector));
                    jacobian.fixed_view_mut::<3, 1>(0, column).copy_from(&v);
                    jacobian.fixed_view_mut::<3, 1>(3, column).copy_from(&w);
                }
                Motion::Prismatic(axis) => {
                    let v = frame.rotation * axis.into_inner();
                    jacobian.fixed_view_mut::<3, 1>(0, column).copy_from(&v);
                }
                Motion::Fixed => {}
            }
        }
        Ok((tip, jacobian))
    }

    /// The moving joints' frames and the tip pose.
    fn frames(&self, q: &[f64]) -> Result<(Vec<Pose>, Pose), RobotError> {
        self.check(q)?;
        let mut frames = Vec::with_capacity(self.dof());
        let mut pose = Pose::identity();
        let mut next = 0;
        for step in &self.steps {
            pose *= step.origin;
            if !matches!(step.motion, Motion::Fixed) {
                frames.push(pose);
            }
            pose *= motion_pose(step.motion, q, &mut next);
        }
        Ok((frames, pose))
    }

    /// Rejects position vectors of the wrong length or with NaN.
    fn check(&self, q: &[f64]) -> Result<(), RobotError> {
        if q.len() != self.dof() {
            return Err(RobotError::JointCount {
                base: self.base.clone(),
                tip: self.tip.clone(),
                expected: self.dof(),
                got: q.len(),
            });
        }
        for (&i, &value) in self.moving.iter().zip(q) {
            if !value.is_finite() {
                return Err(RobotError::NotFinite {
                    joint: self.steps[i].name.clone(),
                    value,
                });
            }
        }
        Ok(())
    }
}

/// The motion of one step at its position (taken from `q[*next]`, which advances for moving steps).
fn motion_pose(motion: Motion, q: &[f64], next: &mut usize) -> Pose {
    match motion {
        Motion::Fixed => Pose::identity(),
        Motion::Revolute(axis) => {
            let angle = q[*next];
            *next += 1;
            Pose::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&axis, angle),
            )
        }
        Motion::Prismatic(axis) => {
            let distance = q[*next];
            *next += 1;
            Pose::from_parts(
                Translation3::from(axis.into_inner() * distance),
                UnitQuaternion::identity(),
            )
        }
    }
}
