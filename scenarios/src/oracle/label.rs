//! The words a judgement is told in: a task names what it asks for and what the robot did, and
//! the responses every task shares have one name each.

use std::borrow::Cow;

/// A name in a judgement (`expected` or `robot` of a response), serialised as a plain string.
pub type Label = Cow<'static, str>;

/// What the robot did when it abandoned an approach before grasping.
pub const WITHDRAWAL: &str = "withdrawal";

/// What the robot did when it owed a response it never gave.
pub const NO_RESPONSE: &str = "none";

/// What a task asks when the robot should do nothing (and withdraw from any approach).
pub const INHIBITION: &str = "inhibition";
