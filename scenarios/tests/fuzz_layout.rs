//! Bounded fuzzing of the layout text (`Layout::parse`, `s:10,l:30`) and of the scenario file
//! that holds one (`Scenario::from_text`, JSON and TOML): valid layouts and scenario files
//! mutated and random bytes, 10,000 cases each, each within a time bound; an accepted layout
//! must keep the rules and print back to itself, a refused scenario file must name its origin.
//! Plus the frame limit.

#[path = "../../evolution/tests/fuzz_support/common.rs"]
mod fuzz;
#[path = "../../evolution/tests/fuzz_support/json.rs"]
mod fuzz_json;
#[path = "../../evolution/tests/fuzz_support/toml_tree.rs"]
mod fuzz_toml;

use proptest::prelude::*;
use scenarios::{Layout, LayoutError, LayoutRules, Scenario, ScenarioFormat, MAX_LAYOUT_FRAMES};

/// The origin scenario files are read under; every refusal must name it.
const ORIGIN: &str = "fuzz-scenario";

/// The Table 1 layouts.
const LAYOUTS: [&str; 8] = [
    "s:30",
    "l:30",
    "s:15,s:45",
    "l:15,l:45",
    "s:15,l:45",
    "s:10,l:30,s:50",
    "l:10,s:30,l:50",
    "s:10, l:25 ,small:40,LARGE:55",
];

/// Scenario files in JSON.
const JSON_SEEDS: [&str; 3] = [
    r#"{"layout": "s:10,l:30,s:50", "script": "random", "seed": 3}"#,
    r#"{"layout": "l:30", "script": "none"}"#,
    r#"{"layout": "s:10,l:30", "script": {"actions": [
        {"action": "hover", "p_cm": 30.0}, {"action": "wait", "seconds": 0.5},
        {"action": "reach", "object": 1}, {"action": "grasp"},
        {"action": "carry_to_container", "duration_s": 1.8}, {"action": "release"},
        {"action": "reach", "object": 0, "duration_s": 1.0}, {"action": "leave"}]}}"#,
];

/// Scenario files in TOML.
const TOML_SEEDS: [&str; 2] = [
    "layout = \"s:10,l:30,s:50\"\nscript = \"random\"\nseed = 7\n",
    "layout = \"s:10,l:30\"\n[script]\nactions = [{ action = \"reach\", object = 1 }, { action = \"grasp\" }, { action = \"release\" }, { action = \"leave\" }]\n",
];

fn strings(items: &[&str]) -> Vec<String> {
    items.iter().map(|s| s.to_string()).collect()
}

fn layout_input() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => fuzz::mutated_text(strings(&LAYOUTS)),
        // Items of the right shape with any kind and number.
        2 => prop::collection::vec(("[slSL]|small|large|x|", "-?[0-9]{0,3}(\\.[0-9]{0,3})?|NaN|inf|1e999|"), 0..12)
            .prop_map(|items| items.iter().map(|(k, p)| format!("{k}:{p}")).collect::<Vec<_>>().join(",")),
        1 => fuzz::random_text(),
    ]
}

fn scenario_input() -> impl Strategy<Value = (ScenarioFormat, String)> {
    let json: Vec<serde_json::Value> = JSON_SEEDS
        .iter()
        .map(|s| serde_json::from_str(s).expect("JSON seed"))
        .collect();
    prop_oneof![
        3 => fuzz_json::mutated_json(json).prop_map(|t| (ScenarioFormat::Json, t)),
        2 => fuzz::mutated_text(strings(&JSON_SEEDS)).prop_map(|t| (ScenarioFormat::Json, t)),
        3 => fuzz_toml::mutated_toml(strings(&TOML_SEEDS)).prop_map(|t| (ScenarioFormat::Toml, t)),
        2 => fuzz::mutated_text(strings(&TOML_SEEDS)).prop_map(|t| (ScenarioFormat::Toml, t)),
        1 => fuzz::random_text().prop_map(|t| (ScenarioFormat::Json, t)),
        1 => fuzz::random_text().prop_map(|t| (ScenarioFormat::Toml, t)),
    ]
}

proptest! {
    #![proptest_config(fuzz::config())]

    #[test]
    fn mutated_layouts_are_read_or_refused(text in layout_input()) {
        let answer = fuzz::bounded("layout", move || {
            let rules = LayoutRules::default();
            match Layout::parse(&text, &rules) {
                Ok(layout) => {
                    assert_eq!(layout.validate(&rules), Ok(()));
                    assert_eq!(Layout::parse(&layout.to_string(), &rules), Ok(layout.clone()));
                    Ok(())
                }
                Err(e) => Err(e.to_string()),
            }
        });
        if let Err(message) = answer {
            prop_assert!(!message.is_empty());
        }
    }

    #[test]
    fn mutated_scenario_files_are_read_or_refused_by_name((format, text) in scenario_input()) {
        let answer = fuzz::bounded("scenario file", move || match Scenario::from_text(&text, format, ORIGIN) {
            Ok(s) => {
                assert_eq!(s.layout.validate(&LayoutRules::default()), Ok(()));
                s.script.validate(s.layout.objects.len()).expect("an accepted script fits its layout");
                Ok(())
            }
            Err(e) => Err(e.to_string()),
        });
        if let Err(message) = answer {
            prop_assert!(message.contains(ORIGIN), "refusal without its origin: {message}");
        }
    }
}

#[test]
fn every_seed_is_accepted() {
    for text in LAYOUTS {
        Layout::parse(text, &LayoutRules::default()).expect(text);
    }
    for text in JSON_SEEDS {
        Scenario::from_text(text, ScenarioFormat::Json, ORIGIN).expect(text);
    }
    for text in TOML_SEEDS {
        Scenario::from_text(text, ScenarioFormat::Toml, ORIGIN).expect(text);
    }
}

/// `n` frames 1 cm apart, under rules that allow them (a section wide enough, no separation).
fn many(n: usize) -> (String, LayoutRules) {
    let text = (0..n)
        .map(|i| format!("s:{i}"))
        .collect::<Vec<_>>()
        .join(",");
    let rules = LayoutRules {
        section_cm: n as f64,
        min_separation_cm: 0.5,
        ..LayoutRules::default()
    };
    (text, rules)
}

#[test]
fn a_layout_at_the_frame_limit_is_read_and_one_of_a_thousand_frames_refused() {
    let (text, rules) = many(MAX_LAYOUT_FRAMES);
    assert_eq!(
        Layout::parse(&text, &rules)
            .expect("at the limit")
            .objects
            .len(),
        MAX_LAYOUT_FRAMES
    );
    for n in [MAX_LAYOUT_FRAMES + 1, 1_000, 1_000_000] {
        let (text, rules) = many(n);
        let e = Layout::parse(&text, &rules).expect_err("over the limit");
        assert_eq!(
            e,
            LayoutError::TooMany {
                count: n,
                max: MAX_LAYOUT_FRAMES
            }
        );
        assert!(
            e.to_string()
                .contains(&format!("limit of {MAX_LAYOUT_FRAMES}")),
            "{e}"
        );
    }
    // Built in memory (as a network peer's job holds it), it is refused all the same.
    let objects = vec![
        scenarios::LayoutObject {
            kind: scenarios::FrameKind::Small,
            p: 1.0
        };
        1_000
    ];
    assert!(matches!(
        Layout::new(objects, &LayoutRules::default()),
        Err(LayoutError::TooMany { .. })
    ));
    // And in a scenario file, naming the file.
    let (text, _) = many(1_000);
    let e = Scenario::from_text(
        &format!("{{\"layout\": \"{text}\"}}"),
        ScenarioFormat::Json,
        ORIGIN,
    )
    .expect_err("over the limit")
    .to_string();
    assert!(
        e.contains(ORIGIN) && e.contains(&format!("limit of {MAX_LAYOUT_FRAMES}")),
        "{e}"
    );
}
