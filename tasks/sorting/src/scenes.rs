//! The sorting task's built-in scenarios: Table 1's eight layouts, the human sorting the first
//! frame of packing's order and leaving the rest to the robot (so the one-frame layouts are
//! inhibition trials).

use human_model::{Action, Script};
use scenarios::{Layout, LayoutRules, Scenario};

/// The built-in scenario names, in Table 1's order.
pub const SCENARIOS: [&str; 8] = [
    "sorting-s1l0",
    "sorting-s0l1",
    "sorting-s2l0",
    "sorting-s0l2",
    "sorting-s1l1",
    "sorting-s2l1",
    "sorting-s1l2",
    "sorting-s2l2",
];

/// How long the human waits before its reach, s (as in packing's scenarios).
const PAUSE_S: f64 = 0.5;

/// A built-in scenario: its layout and the frame the human sorts.
pub fn scenario(name: &str) -> Option<Scenario> {
    let (layout, first) = match name {
        "sorting-s1l0" => ("s:30", 0),
        "sorting-s0l1" => ("l:30", 0),
        "sorting-s2l0" => ("s:15,s:45", 0),
        "sorting-s0l2" => ("l:15,l:45", 0),
        "sorting-s1l1" => ("s:15,l:45", 1),
        "sorting-s2l1" => ("s:10,l:30,s:50", 1),
        "sorting-s1l2" => ("l:10,s:30,l:50", 0),
        "sorting-s2l2" => ("s:10,l:25,s:40,l:55", 1),
        _ => return None,
    };
    let layout = Layout::parse(layout, &LayoutRules::default()).ok()?;
    let mut script = Script::packing(&[first]);
    script.actions.insert(0, Action::Wait { seconds: PAUSE_S });
    Some(Scenario {
        name: name.to_string(),
        layout,
        script,
    })
}
