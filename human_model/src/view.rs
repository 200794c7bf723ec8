//! The interface between the hand and the scene that moves it: what the hand may ask the scene
//! each step, and what it tells the scene to do.

use nalgebra::Point3;

/// What the hand can see of the scene; implemented by the physics scene (and by test fakes).
pub trait HandView {
    /// Where the hand's centre must be to hold object `object`, or None if the object is gone
    /// (in the container, held by the robot alone, fallen, or not in the layout).
    fn grasp_point(&self, object: usize) -> Option<Point3<f64>>;
    /// Whether object `object` needs two carriers (a large frame), so a carry waits for the partner.
    fn needs_partner(&self, object: usize) -> bool;
    /// Whether the partner (the robot) holds object `object` now.
    fn partner_holds(&self, object: usize) -> bool;
    /// The object the scene has attached to the hand, if any.
    fn holding(&self) -> Option<usize>;
    /// Where the hand's centre is when it lets go of `object` in the container: a frame carried
    /// with the partner is set down low inside it, one carried alone is dropped from above.
    fn container_drop_point(&self, object: usize) -> Point3<f64>;
    /// The least height of the hand's centre (m) at which `object` crosses the container's walls.
    fn container_clear_height(&self, object: usize) -> f64;
    /// The hover point above task position `p_cm` (cm along the task axis).
    fn hover_point(&self, p_cm: f64) -> Point3<f64>;
    /// The hand's rest point outside the workspace.
    fn rest_point(&self) -> Point3<f64>;
}

/// What the scene should do with the hand this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandCommand {
    /// Where the centre of the hand's capsule is this step (metres, world frame).
    pub position: Point3<f64>,
    /// Attach this object to the hand now, if the hand is within `grasp_distance_m` of its grasp
    /// point; the hand reads [`HandView::holding`] on the next step to learn whether it did.
    pub attach: Option<usize>,
    /// Detach whatever object the hand holds now.
    pub release: bool,
}
