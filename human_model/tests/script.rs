//! Script files: JSON and TOML, and the errors for bad ones.

use std::path::PathBuf;

use human_model::{Action, Script, ScriptError};

const JSON: &str = r#"{"actions": [
  {"action": "hover", "p_cm": 12.5, "duration_s": 0.6},
  {"action": "reach", "object": 1},
  {"action": "grasp"},
  {"action": "carry_to_container"},
  {"action": "release"},
  {"action": "wait", "seconds": 0.5},
  {"action": "leave", "duration_s": 1.0, "offset_m": [0.0, 0.01, 0.0]}
]}"#;

const TOML: &str = r#"
[[actions]]
action = "hover"
p_cm = 12.5
duration_s = 0.6

[[actions]]
action = "reach"
object = 1

[[actions]]
action = "grasp"

[[actions]]
action = "carry_to_container"

[[actions]]
action = "release"

[[actions]]
action = "wait"
seconds = 0.5

[[actions]]
action = "leave"
duration_s = 1.0
offset_m = [0.0, 0.01, 0.0]
"#;

fn expected() -> Vec<Action> {
    vec![
        Action::Hover {
            p_cm: 12.5,
            duration_s: Some(0.6),
            offset_m: [0.0; 3],
        },
        Action::Reach {
            object: 1,
            duration_s: None,
            offset_m: [0.0; 3],
        },
        Action::Grasp {},
        Action::CarryToContainer { duration_s: None },
        Action::Release {},
        Action::Wait { seconds: 0.5 },
        Action::Leave {
            duration_s: Some(1.0),
            offset_m: [0.0, 0.01, 0.0],
        },
    ]
}

#[test]
fn json_and_toml_parse_to_the_same_actions() {
    assert_eq!(
        Script::from_json_str(JSON, "a.json").unwrap().actions,
        expected()
    );
    assert_eq!(
        Script::from_toml_str(TOML, "a.toml").unwrap().actions,
        expected()
    );
}

#[test]
fn files_load_by_extension() {
    let dir = std::env::temp_dir().join(format!("human_model_script_test_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text) in [("s.json", JSON), ("s.toml", TOML)] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let script = Script::load(&path).unwrap();
        assert_eq!(script.actions, expected());
        assert_eq!(script.origin, path.display().to_string());
    }
    let yaml = dir.join("s.yaml");
    std::fs::write(&yaml, JSON).unwrap();
    assert!(matches!(
        Script::load(&yaml),
        Err(ScriptError::UnknownFormat { .. })
    ));
    let missing = Script::load(dir.join("missing.json")).unwrap_err();
    assert!(matches!(missing, ScriptError::Read { .. }));
    assert!(missing.to_string().contains("missing.json"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_example_script_loads_and_validates() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scripts/example.json");
    let script = Script::load(&path).unwrap();
    script.validate(2).unwrap();
    assert!(script.validate(1).is_err());
}

#[test]
fn serialised_scripts_read_back() {
    let script = Script::from_json_str(JSON, "a.json").unwrap();
    let json = serde_json::to_string(&script).unwrap();
    assert_eq!(
        Script::from_json_str(&json, "b.json").unwrap().actions,
        script.actions
    );
    let toml = toml::to_string(&script).unwrap();
    assert_eq!(
        Script::from_toml_str(&toml, "b.toml").unwrap().actions,
        script.actions
    );
}

#[test]
fn the_empty_script_is_valid() {
    Script::none().validate(0).unwrap();
    Script::from_json_str(r#"{"actions": []}"#, "e.json").unwrap();
}

fn json_error(text: &str) -> String {
    Script::from_json_str(text, "bad.json")
        .unwrap_err()
        .to_string()
}

#[test]
fn malformed_file_names_the_file() {
    let message = json_error(r#"{"actions": [{"action": "grasp"}"#);
    assert!(message.starts_with("bad.json: not a script"), "{message}");
    let message = json_error(r#"{"actions": [], "speed": 2}"#);
    assert!(
        message.contains("bad.json") && message.contains("speed"),
        "{message}"
    );
    let message = Script::from_toml_str("actions = 3", "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(message.starts_with("bad.toml: not a script"), "{message}");
}

#[test]
fn unknown_action_and_field_name_the_index() {
    let message =
        json_error(r#"{"actions": [{"action": "wait", "seconds": 1}, {"action": "jump"}]}"#);
    assert!(
        message.starts_with("bad.json: action 1:") && message.contains("jump"),
        "{message}"
    );
    let message = json_error(r#"{"actions": [{"action": "reach", "object": 0, "speed": 2}]}"#);
    assert!(
        message.starts_with("bad.json: action 0:") && message.contains("speed"),
        "{message}"
    );
    let message = json_error(
        r#"{"actions": [{"action": "reach", "object": 0}, {"action": "grasp", "hard": true}]}"#,
    );
    assert!(
        message.starts_with("bad.json: action 1:") && message.contains("hard"),
        "{message}"
    );
    let message = json_error(r#"{"actions": [{"action": "hover"}]}"#);
    assert!(
        message.starts_with("bad.json: action 0:") && message.contains("p_cm"),
        "{message}"
    );
    let message = json_error(r#"{"actions": [{"action": "reach", "object": -1}]}"#);
    assert!(message.starts_with("bad.json: action 0:"), "{message}");
}

#[test]
fn negative_duration_names_index_and_field() {
    let message = json_error(
        r#"{"actions": [{"action": "hover", "p_cm": 3}, {"action": "leave", "duration_s": -0.5}]}"#,
    );
    assert_eq!(
        message,
        "bad.json: action 1 (leave): duration_s = -0.5 must be a positive finite number of seconds"
    );
    let message = json_error(r#"{"actions": [{"action": "wait", "seconds": 0}]}"#);
    assert!(
        message.contains("action 0 (wait): seconds = 0"),
        "{message}"
    );
}

#[test]
fn nan_is_rejected() {
    let text = "[[actions]]\naction = \"hover\"\np_cm = nan\n";
    let message = Script::from_toml_str(text, "nan.toml")
        .unwrap_err()
        .to_string();
    assert_eq!(
        message,
        "nan.toml: action 0 (hover): p_cm = NaN must be finite"
    );
    let text = "[[actions]]\naction = \"reach\"\nobject = 0\nduration_s = inf\n";
    let message = Script::from_toml_str(text, "inf.toml")
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("action 0 (reach): duration_s = inf"),
        "{message}"
    );
}

#[test]
fn object_index_out_of_range() {
    let script = Script::from_json_str(JSON, "layout.json").unwrap();
    script.validate(2).unwrap();
    let message = script.validate(1).unwrap_err().to_string();
    assert_eq!(
        message,
        "layout.json: action 1 (reach): object 1 is out of range (the layout has 1 objects)"
    );
}

#[test]
fn grasp_before_any_reach() {
    let message =
        json_error(r#"{"actions": [{"action": "wait", "seconds": 1}, {"action": "grasp"}]}"#);
    assert_eq!(
        message,
        "bad.json: action 1 (grasp): no earlier `reach` says which object it is for"
    );
}
