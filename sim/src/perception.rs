//! What the robot's camera reports each control cycle, as the authors' stereo vision did: the
//! type and task-axis position of every frame still on the table and the hand's position when
//! it is over the workspace; optionally with position jitter, latency and dropped frames (seeded).

use std::collections::VecDeque;

use controller::Stimulus;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use scenarios::FrameKind;
use serde::{Deserialize, Serialize};

use crate::scene::{FrameState, Scene};
use crate::settings::SectionSettings;

/// Slack on a percept's age, s: an image exactly `latency_s` old is due despite rounding in the
/// scene's clock.
const AGE_SLACK_S: f64 = 1e-9;

/// Perception settings; the defaults are a perfect camera and the paper's stimuli.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PerceptionSettings {
    /// Stimulus amplitude (docs/method.md, Task 2: 6).
    pub amplitude: f64,
    /// Stimulus width, cm (docs/method.md, Task 2: 3).
    pub sigma: f64,
    /// Standard deviation of the reported positions, cm (0 = exact).
    pub jitter_cm: f64,
    /// Age of the percept the controller gets, s (0 = the current one).
    pub latency_s: f64,
    /// Probability that a cycle's image is lost and the previous percept is repeated.
    pub drop_probability: f64,
    /// A frame counts as on the table while its centre is at most this far above resting, m.
    pub lifted_m: f64,
    /// The hand is over the workspace while it is at most this high above the table, m: a hand
    /// that has lifted a frame to carry it away is not reaching for anything on the table.
    pub hand_height_m: f64,
}

impl Default for PerceptionSettings {
    fn default() -> Self {
        Self {
            amplitude: controller::stimulus::DEFAULT_STIMULUS_AMPLITUDE,
            sigma: controller::stimulus::DEFAULT_STIMULUS_SIGMA,
            jitter_cm: 0.0,
            latency_s: 0.0,
            drop_probability: 0.0,
            lifted_m: 0.02,
            hand_height_m: 0.15,
        }
    }
}

impl PerceptionSettings {
    /// Every problem with the settings.
    pub fn problems(&self) -> Vec<String> {
        let mut problems = Vec::new();
        for (name, value, positive) in [
            ("amplitude", self.amplitude, false),
            ("sigma", self.sigma, true),
            ("jitter_cm", self.jitter_cm, false),
            ("latency_s", self.latency_s, false),
            ("lifted_m", self.lifted_m, true),
            ("hand_height_m", self.hand_height_m, true),
        ] {
            let bad = !value.is_finite() || value < 0.0 || (positive && value == 0.0);
            if bad {
                problems.push(format!(
                    "perception.{name} must be a {} number, not {value}",
                    if positive { "positive" } else { "non-negative" }
                ));
            }
        }
        if !(0.0..=1.0).contains(&self.drop_probability) {
            problems.push(format!(
                "perception.drop_probability must be in [0, 1], not {}",
                self.drop_probability
            ));
        }
        problems
    }
}

/// One cycle's report: positions in cm along the task axis.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Percept {
    /// Simulated time it was taken, s.
    pub t: f64,
    /// Small frames on the table.
    pub small: Vec<f64>,
    /// Large frames on the table.
    pub large: Vec<f64>,
    /// The hand, when over the workspace and on the section.
    pub hand: Option<f64>,
}

impl Percept {
    /// The stimuli for the three input fields (small, large, hand); positions outside the
    /// section give no stimulus (docs/method.md, Task 2: amplitude 0 outside [0, 60]).
    pub fn stimuli(
        &self,
        settings: &PerceptionSettings,
        section: &SectionSettings,
    ) -> [Vec<Stimulus>; 3] {
        let make = |ps: &[f64]| -> Vec<Stimulus> {
            ps.iter()
                .filter(|&&p| section.contains(p))
                .map(|&p| Stimulus {
                    position: p,
                    amplitude: settings.amplitude,
                    sigma: settings.sigma,
                })
                .collect()
        };
        let hand: Vec<f64> = self.hand.into_iter().collect();
        [make(&self.small), make(&self.large), make(&hand)]
    }
}

/// The camera: turns the scene into percepts, with the configured imperfections.
#[derive(Debug, Clone)]
pub struct Perception {
    settings: PerceptionSettings,
    rng: ChaCha8Rng,
    history: VecDeque<Percept>,
    delivered: Option<Percept>,
}

impl Perception {
    /// A camera with its own seeded generator (jitter and drops).
    pub fn new(settings: PerceptionSettings, seed: u64) -> Self {
        Self {
            settings,
            rng: ChaCha8Rng::seed_from_u64(seed),
            history: VecDeque::new(),
            delivered: None,
        }
    }

    /// The settings.
    pub fn settings(&self) -> &PerceptionSettings {
        &self.settings
    }

    /// Whether frame `k` lies on the table (not lifted, not packed, not fallen).
    pub fn on_table(scene: &Scene, k: usize, lifted_m: f64) -> bool {
        let Some(frame) = scene.frames().get(k) else {
            return false;
        };
        if matches!(
            scene.frame_states()[k],
            FrameState::InContainer | FrameState::Dropped
        ) {
            return false;
        }
        let rest = scene.settings().table.top_z + 0.5 * frame.spec.height;
        let c = frame.centre(scene.world());
        let s = scene.settings();
        // A frame off the section (one that bounced out of the container onto the table
        // beside it, say) gives no stimulus, so it is no task object either: neither the
        // read-out nor the oracle may count it, or the robot is judged on what it cannot see.
        let over_section = s.section.contains(s.section.p_cm(c.y))
            && c.x > s.table.x_range[0]
            && c.x < s.table.x_range[1];
        c.z - rest <= lifted_m && over_section
    }

    /// What the scene looks like now, before imperfections.
    pub fn observe(&self, scene: &Scene) -> Percept {
        let s = scene.settings();
        let mut percept = Percept {
            t: scene.time(),
            ..Percept::default()
        };
        for (k, frame) in scene.frames().iter().enumerate() {
            if !Self::on_table(scene, k, self.settings.lifted_m) {
                continue;
            }
            let p = scene.frame_cm(k);
            match frame.kind {
                FrameKind::Small => percept.small.push(p),
                FrameKind::Large => percept.large.push(p),
            }
        }
        let hand = scene.hand_position();
        let over = hand.x >= s.table.x_range[0]
            && hand.x <= s.table.x_range[1]
            && hand.y >= s.table.y_range[0]
            && hand.y <= s.table.y_range[1]
            && hand.z <= s.table.top_z + self.settings.hand_height_m;
        // Off the section the hand gives no stimulus, so the human's reach there is nothing the
        // robot could answer and must not count as one.
        let p = s.section.p_cm(hand.y);
        if over && s.section.contains(p) {
            percept.hand = Some(p);
        }
        percept
    }

    /// This cycle's percept as the controller receives it: observed now, jittered, delayed by
    /// the latency, or the previous one again if this cycle's image is dropped.
    pub fn sense(&mut self, scene: &Scene) -> Percept {
        let mut now = self.observe(scene);
        if self.settings.jitter_cm > 0.0 {
            if let Ok(normal) = Normal::new(0.0, self.settings.jitter_cm) {
                let rng = &mut self.rng;
                for p in now
                    .small
                    .iter_mut()
                    .chain(now.large.iter_mut())
                    .chain(now.hand.iter_mut())
                {
                    *p += normal.sample(rng);
                }
            }
        }
        self.history.push_back(now);
        // Deliver the newest percept at least `latency` old.
        let due = scene.time() - self.settings.latency_s;
        while self.history.len() > 1 && self.history[1].t <= due + AGE_SLACK_S {
            self.history.pop_front();
        }
        let ready = self
            .history
            .front()
            .filter(|p| p.t <= due + AGE_SLACK_S)
            .cloned();
        let dropped = self.settings.drop_probability > 0.0
            && self.rng.random::<f64>() < self.settings.drop_probability;
        let percept = match (dropped, &self.delivered, ready) {
            (true, Some(previous), _) => previous.clone(),
            (_, _, Some(ready)) => ready,
            // Before the first image has aged enough, the camera has seen nothing.
            (_, previous, None) => previous.clone().unwrap_or(Percept {
                t: scene.time(),
                ..Percept::default()
            }),
        };
        self.delivered = Some(percept.clone());
        percept
    }
}
