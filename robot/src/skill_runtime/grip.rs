//! The grip: whether the pads touch a body, and the weld that holds a grasped body to the
//! gripper while the fingers stay closed on it.

use super::*;

impl Robot {
    /// Whether both pads touch `body` now.
    pub fn pads_touch(&self, world: &PhysicsWorld, body: RigidBodyHandle) -> bool {
        self.pads.iter().all(|pad| {
            pad.iter().any(|&c| {
                world.narrow_phase.contact_pairs_with(c).any(|pair| {
                    let other = if pair.collider1 == c {
                        pair.collider2
                    } else {
                        pair.collider1
                    };
                    pair.has_any_active_contact()
                        && world.colliders.get(other).and_then(|o| o.parent()) == Some(body)
                })
            })
        })
    }

    /// Welds a held body to the gripper while the fingers are told to stay closed on it, and
    /// lets it go the moment they are told to open (or the grip is gone).
    pub(super) fn update_weld(&mut self, world: &mut PhysicsWorld) {
        // "Closed": the pads are not told to open wider than they are (holding where they
        // closed counts), give or take the motors' give; only asked while something is held.
        let wanted = match (self.held, self.palm) {
            (Some(body), Some(palm))
                if self.settings.weld_grasp
                    && self.opening <= self.opening(world) + WELD_OPENING_GIVE_M =>
            {
                Some((body, palm))
            }
            _ => None,
        };
        match (wanted, self.weld) {
            (Some((body, palm)), None) => {
                let (Some(p), Some(b)) = (world.bodies.get(palm), world.bodies.get(body)) else {
                    return;
                };
                // Joined at the current relative pose, so nothing jumps.
                let relative = p.position().inv_mul(b.position());
                let mut joint = FixedJointBuilder::new()
                    .local_frame1(relative)
                    .local_frame2(Pose3::IDENTITY)
                    .contacts_enabled(false);
                if self.sim.dynamics() == ArmDynamics::Kinematic {
                    joint = joint.softness(SpringCoefficients::new(
                        KINEMATIC_WELD_FREQUENCY_HZ,
                        KINEMATIC_WELD_DAMPING_RATIO,
                    ));
                }
                self.weld = Some(world.insert_impulse_joint(palm, body, joint));
            }
            (None, Some(joint)) => {
                world.remove_impulse_joint(joint);
                self.weld = None;
                self.untouched = 0.0;
            }
            _ => {}
        }
    }
}
