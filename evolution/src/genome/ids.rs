//! Field ids with a fixed meaning: the task's three inputs and one output; hidden fields follow.

use crate::genome::Role;

/// Input field that sees the small objects.
pub const SMALL_OBJECTS: u32 = 1;
/// Input field that sees the large objects.
pub const LARGE_OBJECTS: u32 = 2;
/// Input field that sees the human's hand.
pub const HUMAN_HAND: u32 = 3;
/// The output field: the robot's action.
pub const OUTPUT: u32 = 4;
/// Smallest id a hidden field may have.
pub const FIRST_HIDDEN: u32 = 5;
/// The input ids, in order.
pub const INPUTS: [u32; 3] = [SMALL_OBJECTS, LARGE_OBJECTS, HUMAN_HAND];
/// Every id a genome must contain: the inputs, then the output.
pub const REQUIRED: [u32; 4] = [SMALL_OBJECTS, LARGE_OBJECTS, HUMAN_HAND, OUTPUT];

/// The role a field with `id` must have; `None` for id 0, which no field may use.
pub fn role_for_id(id: u32) -> Option<Role> {
    match id {
        0 => None,
        SMALL_OBJECTS..=HUMAN_HAND => Some(Role::Input),
        OUTPUT => Some(Role::Output),
        _ => Some(Role::Hidden),
    }
}

/// What the field with `id` stands for, for messages.
pub fn describe(id: u32) -> &'static str {
    match id {
        SMALL_OBJECTS => "input: small objects",
        LARGE_OBJECTS => "input: large objects",
        HUMAN_HAND => "input: human hand",
        OUTPUT => "output: robot action",
        0 => "not a valid id",
        _ => "hidden",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roles_follow_the_id_ranges() {
        assert_eq!(role_for_id(0), None);
        assert!(INPUTS
            .iter()
            .all(|&id| role_for_id(id) == Some(Role::Input)));
        assert_eq!(role_for_id(OUTPUT), Some(Role::Output));
        assert_eq!(role_for_id(FIRST_HIDDEN), Some(Role::Hidden));
        assert_eq!(role_for_id(u32::MAX), Some(Role::Hidden));
    }
}
