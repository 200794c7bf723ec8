//! A fake scene for the hand: objects are points, grasping is a distance test, attached objects
//! follow the hand, and a release near the drop point puts the object in the container.

#![allow(dead_code)]

use human_model::{Hand, HandCommand, HandSettings, HandView};
use nalgebra::Point3;

pub const DT: f64 = 1.0 / 240.0;

#[derive(Debug, Clone)]
pub struct FakeObject {
    pub position: Point3<f64>,
    pub large: bool,
    pub gone: bool,
    pub in_container: bool,
}

#[derive(Debug, Clone)]
pub struct FakeScene {
    pub objects: Vec<FakeObject>,
    pub holding: Option<usize>,
    /// From this time on, the partner holds any large object the hand holds.
    pub partner_from: Option<f64>,
    pub t: f64,
    pub drop: Point3<f64>,
    /// The least height at which objects cross into the container (None: the drop point's).
    pub clear_height: Option<f64>,
    pub rest: Point3<f64>,
    pub grasp_distance: f64,
}

impl FakeScene {
    pub fn new(objects: &[(Point3<f64>, bool)]) -> Self {
        Self {
            objects: objects
                .iter()
                .map(|&(position, large)| FakeObject {
                    position,
                    large,
                    gone: false,
                    in_container: false,
                })
                .collect(),
            holding: None,
            partner_from: Some(0.0),
            t: 0.0,
            drop: Point3::new(0.0, -0.6, 0.35),
            clear_height: None,
            rest: Point3::new(-0.6, 0.0, 0.4),
            grasp_distance: HandSettings::default().grasp_distance_m,
        }
    }

    /// What the physics scene would do with a command.
    pub fn apply(&mut self, command: &HandCommand) {
        // The hand moves first, carrying what it holds, then lets go or grasps at its new position.
        if let Some(k) = self.holding {
            self.objects[k].position = command.position;
        }
        if command.release {
            if let Some(k) = self.holding.take() {
                if (self.objects[k].position - self.drop).norm() < 0.05 {
                    self.objects[k].in_container = true;
                    self.objects[k].gone = true;
                }
            }
        }
        if let Some(k) = command.attach {
            if (command.position - self.objects[k].position).norm() <= self.grasp_distance {
                self.holding = Some(k);
                self.objects[k].position = command.position;
            }
        }
    }
}

impl HandView for FakeScene {
    fn grasp_point(&self, object: usize) -> Option<Point3<f64>> {
        self.objects
            .get(object)
            .filter(|o| !o.gone)
            .map(|o| o.position)
    }
    fn needs_partner(&self, object: usize) -> bool {
        self.objects[object].large
    }
    fn partner_holds(&self, object: usize) -> bool {
        self.holding == Some(object) && self.partner_from.is_some_and(|from| self.t >= from)
    }
    fn holding(&self) -> Option<usize> {
        self.holding
    }
    fn container_drop_point(&self, _object: usize) -> Point3<f64> {
        self.drop
    }
    fn container_clear_height(&self, _object: usize) -> f64 {
        self.clear_height.unwrap_or(self.drop.z)
    }
    fn hover_point(&self, p_cm: f64) -> Point3<f64> {
        Point3::new(0.4, -0.3 + p_cm / 100.0, 0.25)
    }
    fn rest_point(&self) -> Point3<f64> {
        self.rest
    }
}

/// Steps the hand until it finishes (or `max_t`), calling `before` ahead of each step; returns
/// the hand's position at every step, starting with its start position.
pub fn run(
    hand: &mut Hand,
    scene: &mut FakeScene,
    max_t: f64,
    mut before: impl FnMut(f64, &mut FakeScene),
) -> Vec<Point3<f64>> {
    let mut positions = vec![hand.position()];
    let mut step = 0u64;
    while !hand.is_finished() {
        step += 1;
        let t = step as f64 * DT;
        assert!(
            t <= max_t,
            "hand not finished after {max_t} s, phase {:?}",
            hand.phase()
        );
        scene.t = t;
        before(t, scene);
        let command = hand.step(t, DT, scene);
        scene.apply(&command);
        positions.push(command.position);
    }
    positions
}

/// The largest distance between consecutive positions, as a speed.
pub fn max_step_speed(positions: &[Point3<f64>]) -> f64 {
    positions
        .windows(2)
        .map(|w| (w[1] - w[0]).norm() / DT)
        .fold(0.0, f64::max)
}
