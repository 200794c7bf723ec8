//! Robots as data, the KUKA LBR iiwa 14 R820 with an OnRobot RG2 gripper first: a URDF with a
//! profile beside it, the robot model read from them, and the kinematics, physics and skills the
//! scene runs (docs/robots.md).
//!
//! - [`robots`]: the shipped robots by name, and any profile file, loaded once per process;
//! - [`description`]: the default (primitive) robot's profile and URDF as compiled in, and the
//!   names in its URDF (for tests and tools; running code reads names from a profile);
//! - [`model`]: the URDF read into a validated [`UrdfModel`] (joints, limits, links, masses);
//! - [`chain`]: serial [`Chain`]s of the model, forward kinematics and Jacobians;
//! - [`ik`]: damped-least-squares inverse kinematics within the joint limits;
//! - [`motion`]: joint targets moved toward a goal within the velocity limits;
//! - [`trajectory`]: joint motion within velocity and acceleration limits, goals changeable at any step;
//! - [`skills`] and [`skill_runtime`]: the skills (home, move_to, pick, place, hold_with, withdraw) as
//!   state machines advanced every physics step;
//! - [`profile`]: the robot profile beside a URDF (arm and gripper joints, tool frame, home
//!   pose, limits, grasp geometry, collision approximations, package map);
//! - [`package`]: `package://`, `file://` and relative mesh URIs resolved to files, or an error;
//! - [`loader`]: a robot loaded through its profile (URDF parsed, meshes resolved, model checked);
//! - [`mesh_file`], [`convex_parts`] and [`collision_cache`]: collision meshes (STL, OBJ) made
//!   convex (hull or VHACD decomposition) once, and cached on disk keyed by mesh bytes and settings;
//! - [`mesh_colliders`]: those parts as the colliders physics gives the links;
//! - [`display_urdf`]: the URDF a viewer draws, its visual meshes embedded as `data:` URIs;
//! - [`linkage`]: a gripper of one driver and `<mimic>` followers, and its opening table;
//! - [`physics`]: the robot inserted into a rapier3d world, as a multibody with effort-limited
//!   motors or as kinematic links with dynamic fingers.

#![warn(missing_docs)]

pub mod chain;
pub mod collision_cache;
pub mod convex_parts;
pub mod description;
pub mod display_urdf;
pub mod error;
pub mod ik;
pub mod linkage;
pub mod loader;
pub mod mesh_colliders;
pub mod mesh_file;
pub mod model;
pub mod motion;
pub mod package;
pub mod physics;
pub mod profile;
pub mod robots;
pub mod skill_runtime;
pub mod skills;
pub mod trajectory;

pub use chain::Chain;
pub use error::{IkError, RobotError, SkillError};
pub use ik::{IkOptions, IkSolution};
pub use loader::{load, Description, GripperJoint, LoadError};
pub use model::{Inertial, Joint, JointKind, JointLimits, Link, UrdfModel};
pub use profile::{ProfileError, RobotProfile};
pub use skill_runtime::Robot;
pub use skills::{ObjectView, Skill, SkillContext, SkillSettings, SkillStatus};

/// A rigid transform (position and orientation), in metres; the frame it maps from is named where it is used.
pub type Pose = nalgebra::Isometry3<f64>;

/// The URDF parser this crate reads with: urdf-rs 0.9 as re-exported by rapier3d-urdf, so the
/// types are the ones rapier3d-urdf accepts (a direct urdf-rs 0.10 would be a second, incompatible type).
pub use rapier3d_urdf::urdf_rs;
