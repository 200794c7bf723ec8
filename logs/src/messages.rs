//! neatfield's own message types: what the fields, the camera and the read-out were each control
//! cycle. Protobuf on the wire (foxglove `Encode` to write, prost `Message` to read back), so the
//! field order and tags are a versioned format: add fields at the end, never reorder.

use foxglove::messages::Timestamp;

/// One bump of a field's activation.
#[derive(Clone, PartialEq, foxglove::Encode, prost::Message)]
pub struct FieldBump {
    /// Centroid, in field coordinates (cm along the task section).
    #[prost(double, tag = "1")]
    pub centroid: f64,
    /// Largest activation in the bump.
    #[prost(double, tag = "2")]
    pub amplitude: f64,
    /// Width, in field coordinates.
    #[prost(double, tag = "3")]
    pub width: f64,
}

/// One field after a control cycle (`/fields/<name>`).
#[derive(Clone, PartialEq, foxglove::Encode, prost::Message)]
pub struct FieldState {
    /// Simulated time (equal to the log time).
    #[prost(message, optional, tag = "1")]
    pub timestamp: Option<Timestamp>,
    /// Field name (`nf<id>`).
    #[prost(string, tag = "2")]
    pub name: String,
    /// Field id in the genome.
    #[prost(uint32, tag = "3")]
    pub id: u32,
    /// Resting level h.
    #[prost(double, tag = "4")]
    pub h: f64,
    /// Activation u, one value per sample.
    #[prost(float, repeated, packed = "false", tag = "5")]
    pub u: Vec<f32>,
    /// Sigmoid output g(u), one value per sample.
    #[prost(float, repeated, packed = "false", tag = "6")]
    pub output: Vec<f32>,
    /// The bumps of u.
    #[prost(message, repeated, tag = "7")]
    pub bumps: Vec<FieldBump>,
}

/// The stimuli on one field.
#[derive(Clone, PartialEq, foxglove::Encode, prost::Message)]
pub struct FieldStimuli {
    /// Field name (`nf<id>`).
    #[prost(string, tag = "1")]
    pub field: String,
    /// Stimulus centres, cm.
    #[prost(double, repeated, packed = "false", tag = "2")]
    pub positions: Vec<f64>,
    /// Stimulus amplitudes.
    #[prost(double, repeated, packed = "false", tag = "3")]
    pub amplitudes: Vec<f64>,
    /// Stimulus widths, cm.
    #[prost(double, repeated, packed = "false", tag = "4")]
    pub sigmas: Vec<f64>,
}

/// The stimuli fed to the fields in a control cycle (`/perception`).
#[derive(Clone, PartialEq, foxglove::Encode, prost::Message)]
pub struct PerceptionState {
    /// Simulated time (equal to the log time).
    #[prost(message, optional, tag = "1")]
    pub timestamp: Option<Timestamp>,
    /// Every field with its stimuli (empty lists when it has none).
    #[prost(message, repeated, tag = "2")]
    pub fields: Vec<FieldStimuli>,
}

/// The read-out and what the robot does about it after a control cycle (`/decision`).
#[derive(Clone, PartialEq, foxglove::Encode, prost::Message)]
pub struct Decision {
    /// Simulated time (equal to the log time).
    #[prost(message, optional, tag = "1")]
    pub timestamp: Option<Timestamp>,
    /// The output field's target, cm (absent without exactly one bump).
    #[prost(double, optional, tag = "2")]
    pub target_cm: Option<f64>,
    /// The frame the settled read-out selects (layout index).
    #[prost(uint32, optional, tag = "3")]
    pub selected_frame: Option<u32>,
    /// What the robot does for the controller: idle, approaching, committed, withdrawing.
    #[prost(string, tag = "4")]
    pub intent: String,
    /// The frame of the intent (layout index).
    #[prost(uint32, optional, tag = "5")]
    pub intent_frame: Option<u32>,
    /// The robot's current skill (empty before the first).
    #[prost(string, tag = "6")]
    pub skill: String,
    /// The skill's stage: idle, its running phase, done, or failed.
    #[prost(string, tag = "7")]
    pub stage: String,
}

/// The robot's URDF text (`/robot_description`, like ROS's std_msgs/String).
#[derive(Clone, PartialEq, foxglove::Encode, prost::Message)]
pub struct RobotDescription {
    /// The URDF XML.
    #[prost(string, tag = "1")]
    pub data: String,
}
