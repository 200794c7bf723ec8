//! Bounded fuzzing of the embodied settings (`EmbodiedSettings::from_toml`, what `--embodied`
//! files and run folders' `embodied.toml` hold) and of the scene settings alone
//! (`SceneSettings::from_toml`): the defaults as TOML and small files mutated (structured and
//! textual) and random bytes, 10,000 cases each, each within a time bound; accepted settings
//! must have no problems and read back the same, a refusal must name its origin. Plus the
//! episode's limits, where the command line and the settings set its length.

#[path = "../../evolution/tests/fuzz_support/common.rs"]
mod fuzz;
#[path = "../../evolution/tests/fuzz_support/toml_tree.rs"]
mod fuzz_toml;

use proptest::prelude::*;
use scenarios::{Layout, LayoutRules};
use sim::fitness::{EmbodiedSettings, MAX_RANDOM_EPISODES};
use sim::packing::Packing;
use sim::settings::{MAX_EPISODE_S, MAX_EPISODE_SUBSTEPS};
use sim::{SceneSettings, ScriptedOptions};

/// The origin every case is read under; every refusal must name it.
const ORIGIN: &str = "fuzz-embodied.toml";

/// Small files as users write them.
const SMALL: [&str; 3] = [
    "[control]\nmax_time_s = 4.0\n[episodes]\nscenarios = [\"table1-s1l0\"]\nrandom = 0\n",
    "[scene.robot]\ndynamics = \"kinematic\"\n[scene.physics]\ndt_s = 0.004166666666666667\nsolver_iterations = 8\n",
    "[weights]\ncorrectness = 1.0\n[oracle]\nreaction_time_s = 0.5\n[episodes]\nrandom_draw = \"fixed\"\nrandom = 8\n",
];

fn embodied_seeds() -> Vec<String> {
    let mut seeds: Vec<String> = SMALL.iter().map(|s| s.to_string()).collect();
    seeds.push(toml::to_string(&EmbodiedSettings::default()).expect("the defaults as TOML"));
    seeds
}

fn scene_seeds() -> Vec<String> {
    vec![
        toml::to_string(&SceneSettings::default()).expect("the defaults as TOML"),
        "[physics]\ndt_s = 0.01\n[small_frame]\nlength = 0.4\nwidth = 0.1\nbar = 0.02\nheight = 0.03\nmass = 0.3\nfriction = 0.5\n".to_string(),
    ]
}

fn input(seeds: Vec<String>) -> impl Strategy<Value = String> {
    prop_oneof![
        4 => fuzz_toml::mutated_toml(seeds.clone()),
        3 => fuzz::mutated_text(seeds),
        1 => fuzz::random_text(),
    ]
}

fn read_embodied(text: String) -> Result<(), String> {
    fuzz::bounded(
        "embodied settings",
        move || match EmbodiedSettings::from_toml(&text, ORIGIN) {
            Ok(settings) => {
                assert_eq!(settings.problems(), Vec::<String>::new());
                // Compared as text: the oracle's tolerances may be NaN (it reads NaN as 0).
                let text = toml::to_string(&settings).expect("settings as TOML");
                let again = EmbodiedSettings::from_toml(&text, ORIGIN)
                    .expect("accepted settings read back");
                let again = toml::to_string(&again).ok();
                assert_eq!(again, Some(text), "accepted settings read back the same");
                Ok(())
            }
            Err(e) => Err(e.to_string()),
        },
    )
}

fn read_scene(text: String) -> Result<(), String> {
    fuzz::bounded("scene settings", move || {
        match SceneSettings::from_toml(&text, ORIGIN) {
            Ok(settings) => {
                assert_eq!(settings.problems(), Vec::<String>::new());
                let again = toml::to_string(&settings).expect("settings as TOML");
                let again =
                    SceneSettings::from_toml(&again, ORIGIN).expect("accepted settings read back");
                assert_eq!(again, settings, "accepted settings read back the same");
                Ok(())
            }
            Err(e) => Err(e.to_string()),
        }
    })
}

proptest! {
    #![proptest_config(fuzz::config())]

    #[test]
    fn mutated_embodied_settings_are_read_or_refused_by_name(text in input(embodied_seeds())) {
        if let Err(message) = read_embodied(text) {
            prop_assert!(message.contains(ORIGIN), "refusal without its origin: {message}");
        }
    }

    #[test]
    fn mutated_scene_settings_are_read_or_refused_by_name(text in input(scene_seeds())) {
        if let Err(message) = read_scene(text) {
            prop_assert!(message.contains(ORIGIN), "refusal without its origin: {message}");
        }
    }
}

#[test]
fn every_seed_is_accepted() {
    for seed in embodied_seeds() {
        assert_eq!(read_embodied(seed.clone()), Ok(()), "{seed}");
    }
    for seed in scene_seeds() {
        assert_eq!(read_scene(seed.clone()), Ok(()), "{seed}");
    }
}

fn with_control(lines: &str) -> Result<EmbodiedSettings, String> {
    EmbodiedSettings::from_toml(lines, ORIGIN).map_err(|e| e.to_string())
}

#[test]
fn an_episode_of_an_hour_is_accepted_and_one_of_a_million_seconds_refused() {
    let at_limit = with_control(&format!("[control]\nmax_time_s = {MAX_EPISODE_S:?}\n"))
        .expect("at the limit");
    assert_eq!(at_limit.control.max_time_s, MAX_EPISODE_S);
    for seconds in [MAX_EPISODE_S + 1.0, 1e6] {
        let message = with_control(&format!("[control]\nmax_time_s = {seconds:?}\n"))
            .expect_err("over the limit");
        assert!(
            message.contains(ORIGIN) && message.contains(&format!("limit of {MAX_EPISODE_S} s")),
            "{message}"
        );
    }
    for bad in ["inf", "nan", "0.0", "-1.0"] {
        let message =
            with_control(&format!("[control]\nmax_time_s = {bad}\n")).expect_err("not a duration");
        assert!(message.contains("control.max_time_s"), "{message}");
    }
}

#[test]
fn physics_too_fine_or_a_control_rate_too_slow_are_refused_by_the_substep_limit() {
    for text in [
        // An hour at a microsecond step.
        "[control]\nmax_time_s = 3600.0\n[scene.physics]\ndt_s = 1e-6\n",
        // A short episode, but one control cycle of a million seconds' worth of physics steps.
        "[control]\nmax_time_s = 1.0\ncontrol_hz = 1e-6\n",
        // Solver iterations by the billion.
        "[scene.physics]\nsolver_iterations = 1000000000\n",
    ] {
        let message = with_control(text).expect_err("over the limit");
        assert!(
            message.contains(&format!("limit of {MAX_EPISODE_SUBSTEPS}")),
            "{text}: {message}"
        );
    }
}

#[test]
fn a_billion_random_episodes_are_refused() {
    let message = with_control("[episodes]\nrandom = 1000000000\n").expect_err("over the limit");
    assert!(
        message.contains(&format!("limit of {MAX_RANDOM_EPISODES}")),
        "{message}"
    );
    with_control(&format!("[episodes]\nrandom = {MAX_RANDOM_EPISODES}\n")).expect("at the limit");
}

#[test]
fn a_scripted_episode_of_a_million_seconds_is_refused_before_it_starts() {
    let layout = Layout::parse("s:30", &LayoutRules::default()).expect("layout");
    let options = ScriptedOptions {
        max_time_s: 1e6,
        ..ScriptedOptions::default()
    };
    let message = sim::run_scripted(
        &Packing,
        &layout,
        human_model::Script::none(),
        "",
        SceneSettings::default(),
        &options,
    )
    .expect_err("over the limit")
    .to_string();
    assert!(
        message.contains(&format!("limit of {MAX_EPISODE_S} s")),
        "{message}"
    );
}

#[test]
fn a_scene_of_a_thousand_frames_is_refused() {
    let objects = vec![
        scenarios::LayoutObject {
            kind: scenarios::FrameKind::Small,
            p: 30.0
        };
        1_000
    ];
    // Built as a network job's layout arrives: without the parser's checks.
    let layout = Layout { objects };
    let message = Packing::scene(
        &layout,
        human_model::Script::none(),
        SceneSettings::default(),
    )
    .err()
    .expect("too many frames")
    .to_string();
    assert!(
        message.contains(&format!("limit of {}", scenarios::MAX_LAYOUT_FRAMES)),
        "{message}"
    );
}

#[test]
fn a_non_finite_number_anywhere_in_the_scene_is_refused_naming_its_key() {
    // Found by the fuzzing: the frames' friction (and most other numbers of the scene) went
    // unchecked, so NaN reached the physics.
    for (text, key) in [
        ("[small_frame]\nlength = 0.4\nwidth = 0.1\nbar = 0.02\nheight = 0.03\nmass = 0.3\nfriction = nan\n", "small_frame.friction"),
        ("[table]\nx_range = [0.4, inf]\n", "table.x_range[1]"),
        ("[physics]\nfurniture_friction = -inf\n", "physics.furniture_friction"),
    ] {
        let message = SceneSettings::from_toml(text, ORIGIN).expect_err("not finite").to_string();
        assert!(message.contains(ORIGIN) && message.contains(&format!("{key} must be a finite number")), "{message}");
    }
}
