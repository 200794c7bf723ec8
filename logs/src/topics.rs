//! The topics of a recording and the schema names their messages carry.

/// URDF link frames: world -> robot base, then every joint's parent -> child link.
pub const TF: &str = "/tf";
/// The robot's joint positions and velocities (URDF joint names).
pub const JOINT_STATES: &str = "/joint_states";
/// The window frames: every message holds every frame on the scene (and deletes those that
/// fell off), so the latest message is the whole picture.
pub const OBJECTS: &str = "/scene/objects";
/// The table, the pedestal and the container (at the start, then once a second).
pub const TABLE: &str = "/scene/table";
/// The human hand's capsule while it is over the table, its deletion once it has left.
pub const HAND: &str = "/scene/hand";
/// Every field's activation u(x) and output g(u) drawn along the task section, behind the
/// table, with its resting level and zero line.
pub const FIELD_VIEW: &str = "/scene/fields";
/// Prefix of the per-field topics (`/fields/nf4`).
pub const FIELDS_PREFIX: &str = "/fields/";
/// The stimuli fed to the fields.
pub const PERCEPTION: &str = "/perception";
/// The read-out and the robot's response.
pub const DECISION: &str = "/decision";
/// What happened: grasps, releases, placements, withdrawals, contacts, the oracle's verdicts.
pub const EVENTS: &str = "/events";
/// The robot's URDF text (logged once).
pub const ROBOT_DESCRIPTION: &str = "/robot_description";

/// Schema of `/tf`.
pub const SCHEMA_TF: &str = "foxglove.FrameTransforms";
/// Schema of `/joint_states`.
pub const SCHEMA_JOINT_STATES: &str = "foxglove.JointStates";
/// Schema of the `/scene/...` topics.
pub const SCHEMA_SCENE: &str = "foxglove.SceneUpdate";
/// Schema of `/events`.
pub const SCHEMA_LOG: &str = "foxglove.Log";
/// Schema of the `/fields/...` topics.
pub const SCHEMA_FIELD: &str = "fieldstate.FieldState";
/// Schema of `/perception`.
pub const SCHEMA_PERCEPTION: &str = "perceptionstate.PerceptionState";
/// Schema of `/decision`.
pub const SCHEMA_DECISION: &str = "decision.Decision";
/// Schema of `/robot_description`.
pub const SCHEMA_ROBOT_DESCRIPTION: &str = "robotdescription.RobotDescription";

/// The topic of field `id` (`/fields/nf<id>`).
pub fn field_topic(id: u32) -> String {
    format!("{FIELDS_PREFIX}{}", field_name(id))
}

/// The name of field `id` (`nf<id>`).
pub fn field_name(id: u32) -> String {
    format!("nf{id}")
}

/// The scene topics: each message describes its part of the scene completely (what it holds
/// and what it deletes), and each is sent again at least once a second.
pub const SCENE_TOPICS: [&str; 4] = [OBJECTS, TABLE, HAND, FIELD_VIEW];

/// Every fixed topic with its schema name (the per-field topics come on top).
pub const FIXED_TOPICS: [(&str, &str); 10] = [
    (TF, SCHEMA_TF),
    (JOINT_STATES, SCHEMA_JOINT_STATES),
    (OBJECTS, SCHEMA_SCENE),
    (TABLE, SCHEMA_SCENE),
    (HAND, SCHEMA_SCENE),
    (FIELD_VIEW, SCHEMA_SCENE),
    (PERCEPTION, SCHEMA_PERCEPTION),
    (DECISION, SCHEMA_DECISION),
    (EVENTS, SCHEMA_LOG),
    (ROBOT_DESCRIPTION, SCHEMA_ROBOT_DESCRIPTION),
];

/// Attachment names.
pub mod attachments {
    /// The genome, in the neatfield genome format.
    pub const GENOME: &str = "genome.json";
    /// The scenario in the scenario file format (layout, script, seed).
    pub const SCENARIO: &str = "scenario.json";
    /// The numerical settings the episode ran with (DNF and embodied settings).
    pub const SETTINGS: &str = "settings.json";
    /// The robot's URDF.
    pub const URDF: &str = "iiwa14_rg2.urdf";
    /// The episode's result (oracle judgement, fitness, report) without wall-clock times.
    pub const OUTCOME: &str = "outcome.json";
}

/// Name of the metadata record with the episode's facts.
pub const METADATA_EPISODE: &str = "episode";

/// Name of the metadata record written at the start (seed, scenario, layout, longest
/// duration): a file cut by a crash still says what it holds.
pub const METADATA_START: &str = "episode_start";

/// Name of the metadata record `neatfield repair` adds to a file rebuilt from a cut one (the
/// messages recovered, where the cut file ended).
pub const METADATA_RECOVERY: &str = "recovery";
