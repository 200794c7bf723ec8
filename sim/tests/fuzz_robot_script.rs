//! Bounded fuzzing of the robot-script text (`RobotScript::parse`, `pick:50,place`): valid
//! scripts mutated and random bytes, 10,000 cases, each within a time bound; an accepted
//! script must parse again the same, a refusal must quote the item at fault (the command line
//! names the option, `--robot-script`).

#[path = "../../evolution/tests/fuzz_support/common.rs"]
mod fuzz;

use proptest::prelude::*;
use sim::{RobotScript, SceneError};

/// Scripts of every action.
const SEEDS: [&str; 7] = [
    "pick:50,place",
    "pick:30,hold:30",
    "home",
    "withdraw",
    "wait:1.5",
    "none",
    " pick: 10 , place,hold_with:45.5,wait:0.25,home,withdraw",
];

fn strings(items: &[&str]) -> Vec<String> {
    items.iter().map(|s| s.to_string()).collect()
}

fn input() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => fuzz::mutated_text(strings(&SEEDS)),
        // Items of the right shape with any name and value.
        2 => prop::collection::vec(("pick|place|hold|hold_with|home|withdraw|wait|x|", "(:(-?[0-9]{0,3}(\\.[0-9]{0,2})?|NaN|inf|1e999|))?"), 0..10)
            .prop_map(|items| items.iter().map(|(k, v)| format!("{k}{v}")).collect::<Vec<_>>().join(",")),
        1 => fuzz::random_text(),
    ]
}

proptest! {
    #![proptest_config(fuzz::config())]

    #[test]
    fn mutated_robot_scripts_are_read_or_refused_naming_the_item(text in input()) {
        let copy = text.clone();
        let answer = fuzz::bounded("robot script", move || match RobotScript::parse(&copy) {
            Ok(script) => {
                assert_eq!(RobotScript::parse(&copy).ok(), Some(script));
                Ok(())
            }
            Err(e) => Err(e),
        });
        match answer {
            Ok(()) => {}
            Err(SceneError::RobotScript { index, item, message }) => {
                let items: Vec<&str> = text.trim().split(',').map(str::trim).collect();
                prop_assert_eq!(items.get(index).copied(), Some(item.as_str()), "{}", message);
            }
            Err(other) => prop_assert!(false, "not a robot script error: {other}"),
        }
    }
}

#[test]
fn every_seed_is_accepted() {
    for seed in SEEDS {
        RobotScript::parse(seed).expect(seed);
    }
}
