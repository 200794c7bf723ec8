//! Random scripts of a plausible human packing frames, reproducible from a seed.

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::script::{Action, Script};
use crate::settings::HandSettings;

/// What a random script needs to know about one object of the layout.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ScriptObject {
    /// Whether it is a large frame, which the human carries together with the robot.
    pub large: bool,
    /// Its task position, in cm along the task axis.
    pub p_cm: f64,
}

impl Script {
    /// A random script over `objects` (indices into that slice), using the `random_*` and
    /// `jitter_m` settings, which are assumed valid. Objects are visited in a random order,
    /// each episode perhaps preceded by a hover over a random task position clear of the frames
    /// (`random_hover_clearance_cm`; none where no such position lies between the outermost
    /// frames): a large frame is
    /// reached, grasped, carried and released (the robot co-carries); a small one is either
    /// packed the same way or only reached toward, followed by leaving or hovering elsewhere.
    /// Episodes are separated by waits. Then, unless `random_cleanup_wait_s` is 0, the human
    /// steps back for that long and packs every frame still on the table. The script ends by
    /// leaving.
    pub fn random(seed: u64, objects: &[ScriptObject], settings: &HandSettings) -> Script {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let clear = ClearSpans::new(objects, settings.random_hover_clearance_cm);
        let mut order: Vec<usize> = (0..objects.len()).collect();
        order.shuffle(&mut rng);
        let mut actions = Vec::new();
        for object in order {
            let mut draw = Draw {
                rng: &mut rng,
                settings,
            };
            if draw.chance(settings.random_hover_probability) {
                if let Some(p_cm) = clear.pick(draw.unit()) {
                    actions.push(draw.hover(p_cm));
                    actions.push(draw.wait());
                }
            }
            actions.push(Action::Reach {
                object,
                duration_s: Some(draw.reach_duration()),
                offset_m: draw.offset(),
            });
            if !objects[object].large && settings.random_linger_s.max > 0.0 {
                // People hesitate over a small frame before taking it (or not): the partner
                // must hold back the whole time.
                let seconds = draw.linger();
                if seconds > 0.0 {
                    actions.push(Action::Wait { seconds });
                }
            }
            if objects[object].large || draw.chance(settings.random_take_small_probability) {
                actions.push(Action::Grasp {});
                actions.push(Action::CarryToContainer { duration_s: None });
                actions.push(Action::Release {});
            } else if draw.chance(settings.random_leave_probability) {
                actions.push(draw.leave());
            } else if let Some(p_cm) = clear.pick(draw.unit()) {
                actions.push(draw.hover(p_cm));
            } else {
                actions.push(draw.leave());
            }
            actions.push(draw.wait());
        }
        let mut draw = Draw {
            rng: &mut rng,
            settings,
        };
        if settings.random_cleanup_wait_s > 0.0 {
            // The human steps back and gives the robot time; then packs whatever is still on
            // the table (a reach for a frame already gone is skipped), as in the paper's trials,
            // where every frame ended in the container.
            actions.push(draw.leave());
            actions.push(Action::Wait {
                seconds: settings.random_cleanup_wait_s,
            });
            for object in 0..objects.len() {
                actions.push(Action::Reach {
                    object,
                    duration_s: Some(draw.reach_duration()),
                    offset_m: draw.offset(),
                });
                actions.push(Action::Grasp {});
                actions.push(Action::CarryToContainer { duration_s: None });
                actions.push(Action::Release {});
            }
        }
        actions.push(draw.leave());
        Script {
            actions,
            origin: format!("random script (seed {seed})"),
        }
    }
}

/// The stretches between the outermost frames at least the clearance away from every frame.
struct ClearSpans {
    spans: Vec<(f64, f64)>,
}

impl ClearSpans {
    fn new(objects: &[ScriptObject], clearance_cm: f64) -> Self {
        let mut at: Vec<f64> = objects.iter().map(|o| o.p_cm).collect();
        at.sort_by(f64::total_cmp);
        let spans = at
            .windows(2)
            .map(|w| (w[0] + clearance_cm, w[1] - clearance_cm))
            .filter(|(a, b)| b > a)
            .collect();
        Self { spans }
    }

    /// The point a share `u` in [0, 1) of the way along the spans laid end to end, if any.
    fn pick(&self, u: f64) -> Option<f64> {
        let total: f64 = self.spans.iter().map(|(a, b)| b - a).sum();
        let mut left = u * total;
        for &(a, b) in &self.spans {
            if left < b - a {
                return Some(a + left);
            }
            left -= b - a;
        }
        self.spans.last().map(|&(_, b)| b)
    }
}

/// The random draws of one script, all from one generator in a fixed order.
struct Draw<'a> {
    rng: &'a mut ChaCha8Rng,
    settings: &'a HandSettings,
}

impl Draw<'_> {
    fn unit(&mut self) -> f64 {
        self.rng.random::<f64>()
    }

    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    fn linger(&mut self) -> f64 {
        let u = self.unit();
        self.settings.random_linger_s.lerp(u)
    }

    fn reach_duration(&mut self) -> f64 {
        let u = self.unit();
        self.settings.random_reach_duration_s.lerp(u)
    }

    fn wait(&mut self) -> Action {
        let u = self.unit();
        Action::Wait {
            seconds: self.settings.random_dwell_s.lerp(u),
        }
    }

    /// A uniformly random offset within a ball of radius `jitter_m` (by rejection from the cube).
    fn offset(&mut self) -> [f64; 3] {
        loop {
            let v = [0; 3].map(|_| 2.0 * self.unit() - 1.0);
            if v.iter().map(|x| x * x).sum::<f64>() <= 1.0 {
                return v.map(|x| x * self.settings.jitter_m);
            }
        }
    }

    fn hover(&mut self, p_cm: f64) -> Action {
        Action::Hover {
            p_cm,
            duration_s: Some(self.reach_duration()),
            offset_m: self.offset(),
        }
    }

    fn leave(&mut self) -> Action {
        Action::Leave {
            duration_s: Some(self.reach_duration()),
            offset_m: self.offset(),
        }
    }
}
