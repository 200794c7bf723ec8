//! The hand's settings: its capsule shape, movement timings, grasping and random-script ranges.

use serde::{Deserialize, Serialize};

use crate::error::SettingsError;

/// A closed range [min, max] a random value is drawn from uniformly.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Interval {
    /// The smallest value.
    pub min: f64,
    /// The largest value.
    pub max: f64,
}

impl Interval {
    /// The range [min, max].
    pub const fn new(min: f64, max: f64) -> Self {
        Self { min, max }
    }

    /// The value at fraction `u` in [0, 1] of the way from min to max.
    pub fn lerp(&self, u: f64) -> f64 {
        self.min + (self.max - self.min) * u
    }
}

/// Everything about the hand that is a number: shape, timing, grasping, random scripts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HandSettings {
    /// Radius of the hand's capsule, in metres (default 0.04).
    pub radius_m: f64,
    /// Total length of the capsule, caps included, in metres (default 0.18).
    pub length_m: f64,
    /// Duration of a reach, hover or leave that gives none, in seconds (default 0.8).
    pub reach_duration_s: f64,
    /// Duration of a carry to the container that gives none, lift to drop, in seconds (default 1.5).
    pub carry_duration_s: f64,
    /// Duration of lowering a frame carried with the partner into the container, after the
    /// carry, in seconds (default 1): slow enough for the partner's gripper to follow it down.
    pub set_down_duration_s: f64,
    /// Duration of the rise back to the carry's height after letting go of a frame set down
    /// below it (a joint carry ends low in the container), in seconds (default 0.5).
    pub rise_duration_s: f64,
    /// How high a carry first lifts the object, in metres (default 0.15).
    pub lift_height_m: f64,
    /// Where a frame carried alone is drawn to after the lift, relative to the lift point, in
    /// metres, world frame (default 0.35 toward the human, +x): out of the partner's way.
    pub carry_retreat_m: [f64; 3],
    /// Where a reach from afar passes before coming down onto its object, relative to the
    /// object's grasp point, in metres, world frame (default 0.25 toward the human, 0.12 up).
    pub reach_approach_m: [f64; 3],
    /// The sim attaches an object when the hand is this close to its grasp point, in metres (default 0.03).
    pub grasp_distance_m: f64,
    /// Pause after each reach, grasp and release, in seconds (default 0.3).
    pub dwell_s: f64,
    /// How long a carry of a large frame waits for the partner to hold it too, in seconds (default 8).
    pub partner_timeout_s: f64,
    /// Movements are lengthened so their peak speed stays at or below this, in m/s (default 2).
    pub max_speed_m_s: f64,
    /// A reach whose object moved further than this from its planned end gets a corrective
    /// segment, in metres (default 0.005).
    pub track_tolerance_m: f64,
    /// Duration of a corrective segment at the end of a reach, in seconds (default 0.25).
    pub correction_duration_s: f64,
    /// At most this many corrective segments per reach, so a target that keeps moving cannot
    /// hold the hand forever (default 3).
    pub max_corrections: usize,
    /// Random scripts: after its episodes the human steps back this long, then packs every
    /// frame still on the table, in seconds (default 6; 0 = no clean-up).
    pub random_cleanup_wait_s: f64,
    /// Random scripts: range of reach, hover and leave durations, in seconds (default 0.5 to 1.2).
    pub random_reach_duration_s: Interval,
    /// Random scripts: range of the time the hand lingers at a small frame it has reached,
    /// before taking it or moving on, in seconds (default 0 to 2).
    pub random_linger_s: Interval,
    /// Random scripts: range of the waits between episodes, in seconds (default 0.2 to 0.6).
    pub random_dwell_s: Interval,
    /// Random scripts: largest endpoint offset of reaches, hovers and leaves, in metres (default 0.01).
    pub jitter_m: f64,
    /// Random scripts: probability of hovering over a random task position before an object (default 0.3).
    pub random_hover_probability: f64,
    /// Random scripts: a hover stops at least this far from every frame, in cm along the task
    /// axis (default 8: a frame is 10 cm wide, so the hand stays 3 cm clear of its edge; a
    /// hand still over a frame is a reach for it to anyone watching). With no such point
    /// between the outermost frames the human does not hover.
    pub random_hover_clearance_cm: f64,
    /// Random scripts: probability that the human packs a small frame itself rather than only
    /// reaching toward it (default 0.5).
    pub random_take_small_probability: f64,
    /// Random scripts: after only reaching toward a small frame, the probability of leaving
    /// rather than hovering elsewhere (default 0.5).
    pub random_leave_probability: f64,
}

impl Default for HandSettings {
    fn default() -> Self {
        Self {
            radius_m: 0.04,
            length_m: 0.18,
            reach_duration_s: 0.8,
            carry_duration_s: 1.5,
            set_down_duration_s: 1.0,
            rise_duration_s: 0.5,
            lift_height_m: 0.15,
            carry_retreat_m: [0.35, 0.0, 0.0],
            reach_approach_m: [0.25, 0.0, 0.12],
            random_cleanup_wait_s: 6.0,
            grasp_distance_m: 0.03,
            dwell_s: 0.3,
            partner_timeout_s: 8.0,
            max_speed_m_s: 2.0,
            track_tolerance_m: 0.005,
            correction_duration_s: 0.25,
            max_corrections: 3,
            random_reach_duration_s: Interval::new(0.5, 1.2),
            random_linger_s: Interval::new(0.0, 2.0),
            random_dwell_s: Interval::new(0.2, 0.6),
            jitter_m: 0.01,
            random_hover_probability: 0.3,
            random_hover_clearance_cm: 8.0,
            random_take_small_probability: 0.5,
            random_leave_probability: 0.5,
        }
    }
}

impl HandSettings {
    /// Half the length of the capsule's axis segment (between the caps' centres), as rapier's
    /// `capsule_z(half_height, radius)` wants it.
    pub fn half_segment_m(&self) -> f64 {
        self.length_m / 2.0 - self.radius_m
    }

    /// Checks every setting, naming the first one that is out of range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let bad = |field: &'static str, value: f64, why: &str| {
            Err(SettingsError {
                field,
                value,
                why: why.to_string(),
            })
        };
        let positive = [
            ("radius_m", self.radius_m),
            ("reach_duration_s", self.reach_duration_s),
            ("carry_duration_s", self.carry_duration_s),
            ("set_down_duration_s", self.set_down_duration_s),
            ("rise_duration_s", self.rise_duration_s),
            ("grasp_distance_m", self.grasp_distance_m),
            ("partner_timeout_s", self.partner_timeout_s),
            ("max_speed_m_s", self.max_speed_m_s),
            ("track_tolerance_m", self.track_tolerance_m),
            ("correction_duration_s", self.correction_duration_s),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return bad(field, value, "must be a positive finite number");
            }
        }
        let not_negative = [
            ("lift_height_m", self.lift_height_m),
            ("dwell_s", self.dwell_s),
            ("random_cleanup_wait_s", self.random_cleanup_wait_s),
            ("jitter_m", self.jitter_m),
        ];
        for (field, value) in not_negative {
            if !(value.is_finite() && value >= 0.0) {
                return bad(field, value, "must be finite and not negative");
            }
        }
        for (field, vector) in [
            ("carry_retreat_m", self.carry_retreat_m),
            ("reach_approach_m", self.reach_approach_m),
        ] {
            if let Some(v) = vector.iter().find(|v| !v.is_finite()) {
                return bad(field, *v, "must be three finite numbers");
            }
        }
        if !(self.length_m.is_finite() && self.length_m >= 2.0 * self.radius_m) {
            return bad(
                "length_m",
                self.length_m,
                &format!(
                    "must be finite and at least 2 * radius_m = {}",
                    2.0 * self.radius_m
                ),
            );
        }
        // A jittered random reach must still end within grasping distance, or random grasps miss.
        if self.jitter_m >= self.grasp_distance_m {
            return bad(
                "jitter_m",
                self.jitter_m,
                &format!("must be below grasp_distance_m = {}", self.grasp_distance_m),
            );
        }
        let ranges = [
            ("random_reach_duration_s", self.random_reach_duration_s),
            ("random_dwell_s", self.random_dwell_s),
        ];
        let linger = self.random_linger_s;
        if !(linger.min.is_finite()
            && linger.min >= 0.0
            && linger.max.is_finite()
            && linger.max >= linger.min)
        {
            return bad(
                "random_linger_s",
                linger.max,
                "must be finite, not negative, with max at least min",
            );
        }
        for (field, range) in ranges {
            if !(range.min.is_finite() && range.min > 0.0) {
                return bad(field, range.min, "(min) must be a positive finite number");
            }
            if !(range.max.is_finite() && range.max >= range.min) {
                return bad(field, range.max, "(max) must be finite and at least min");
            }
        }
        if !(self.random_hover_clearance_cm.is_finite() && self.random_hover_clearance_cm >= 0.0) {
            return bad(
                "random_hover_clearance_cm",
                self.random_hover_clearance_cm,
                "must be a finite number, not negative",
            );
        }
        let probabilities = [
            ("random_hover_probability", self.random_hover_probability),
            (
                "random_take_small_probability",
                self.random_take_small_probability,
            ),
            ("random_leave_probability", self.random_leave_probability),
        ];
        for (field, p) in probabilities {
            if !(0.0..=1.0).contains(&p) {
                return bad(field, p, "must be a probability in [0, 1]");
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        HandSettings::default().validate().unwrap();
        assert!((HandSettings::default().half_segment_m() - 0.05).abs() < 1e-12);
    }

    #[test]
    fn errors_name_the_setting() {
        let s = HandSettings {
            dwell_s: -1.0,
            ..HandSettings::default()
        };
        assert!(s.validate().unwrap_err().to_string().contains("dwell_s"));
        let s = HandSettings {
            random_dwell_s: Interval::new(0.6, 0.2),
            ..HandSettings::default()
        };
        let message = s.validate().unwrap_err().to_string();
        assert!(
            message.contains("random_dwell_s") && message.contains("max"),
            "{message}"
        );
        let s = HandSettings {
            max_speed_m_s: f64::NAN,
            ..HandSettings::default()
        };
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .contains("max_speed_m_s"));
    }

    #[test]
    fn partial_toml_keeps_defaults_and_rejects_unknown_keys() {
        let s: HandSettings =
            toml::from_str("dwell_s = 0.5\n[random_dwell_s]\nmin = 0.1\nmax = 0.2\n").unwrap();
        assert_eq!(s.dwell_s, 0.5);
        assert_eq!(s.random_dwell_s, Interval::new(0.1, 0.2));
        assert_eq!(s.radius_m, 0.04);
        assert!(toml::from_str::<HandSettings>("dwel_s = 0.5").is_err());
    }
}
