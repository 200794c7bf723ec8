//! Random scripts: valid, reproducible, varied.

use human_model::{Action, HandSettings, Script, ScriptObject};

fn layout() -> Vec<ScriptObject> {
    vec![
        ScriptObject {
            large: false,
            p_cm: 10.0,
        },
        ScriptObject {
            large: true,
            p_cm: 30.0,
        },
        ScriptObject {
            large: false,
            p_cm: 50.0,
        },
    ]
}

#[test]
fn random_scripts_validate_and_reproduce() {
    let settings = HandSettings::default();
    for seed in 0..200 {
        let script = Script::random(seed, &layout(), &settings);
        script.validate(3).unwrap();
        assert_eq!(script, Script::random(seed, &layout(), &settings));
        assert!(matches!(script.actions.last(), Some(Action::Leave { .. })));
    }
}

#[test]
fn random_scripts_differ_across_seeds() {
    let settings = HandSettings::default();
    let scripts: Vec<_> = (0..50)
        .map(|seed| Script::random(seed, &layout(), &settings).actions)
        .collect();
    for i in 0..scripts.len() {
        for j in i + 1..scripts.len() {
            assert_ne!(scripts[i], scripts[j], "seeds {i} and {j}");
        }
    }
}

#[test]
fn every_object_is_reached_once_and_large_frames_are_packed() {
    // The episodes alone (the clean-up pass is tested below).
    let settings = HandSettings {
        random_cleanup_wait_s: 0.0,
        ..HandSettings::default()
    };
    let (mut hovers, mut abandoned, mut orders) = (0, 0, std::collections::BTreeSet::new());
    for seed in 0..200 {
        let actions = Script::random(seed, &layout(), &settings).actions;
        let reaches: Vec<(usize, usize)> = actions
            .iter()
            .enumerate()
            .filter_map(|(i, a)| match a {
                Action::Reach {
                    object,
                    duration_s,
                    offset_m,
                } => {
                    let d = duration_s.unwrap();
                    assert!(
                        settings.random_reach_duration_s.min <= d
                            && d <= settings.random_reach_duration_s.max
                    );
                    assert!(
                        offset_m.iter().map(|x| x * x).sum::<f64>().sqrt() <= settings.jitter_m
                    );
                    Some((i, *object))
                }
                _ => None,
            })
            .collect();
        let mut order: Vec<usize> = reaches.iter().map(|&(_, k)| k).collect();
        orders.insert(order.clone());
        order.sort();
        assert_eq!(order, vec![0, 1, 2], "seed {seed}");
        for &(i, k) in &reaches {
            let packs = matches!(actions.get(i + 1), Some(Action::Grasp {}));
            if layout()[k].large {
                assert!(packs, "seed {seed}: large frame {k} not grasped");
            } else if !packs {
                abandoned += 1;
            }
        }
        for a in &actions {
            match a {
                Action::Hover { p_cm, .. } => {
                    hovers += 1;
                    assert!((10.0..=50.0).contains(p_cm));
                }
                Action::Wait { seconds } => {
                    let dwell = settings.random_dwell_s.min <= *seconds
                        && *seconds <= settings.random_dwell_s.max;
                    let linger = settings.random_linger_s.min <= *seconds
                        && *seconds <= settings.random_linger_s.max;
                    assert!(dwell || linger, "wait of {seconds} s");
                }
                _ => {}
            }
        }
    }
    // All six visiting orders occur, and both kinds of small-frame episode.
    assert_eq!(orders.len(), 6);
    assert!(
        hovers > 100 && abandoned > 50,
        "hovers {hovers}, abandoned {abandoned}"
    );
}

#[test]
fn no_objects_just_leaves() {
    let settings = HandSettings {
        random_cleanup_wait_s: 0.0,
        ..HandSettings::default()
    };
    let script = Script::random(7, &[], &settings);
    assert_eq!(script.actions.len(), 1);
    script.validate(0).unwrap();
}

#[test]
fn a_random_script_ends_by_packing_whatever_is_left() {
    let settings = HandSettings::default();
    let n = layout().len();
    for seed in 0..20 {
        let actions = Script::random(seed, &layout(), &settings).actions;
        // leave, wait, then reach-grasp-carry-release for every frame in order, then leave.
        let tail = &actions[actions.len() - (3 + 4 * n)..];
        assert!(
            matches!(tail[0], Action::Leave { .. }),
            "seed {seed}: {tail:?}"
        );
        assert_eq!(
            tail[1],
            Action::Wait {
                seconds: settings.random_cleanup_wait_s
            }
        );
        for k in 0..n {
            let step = &tail[2 + 4 * k..2 + 4 * (k + 1)];
            assert!(matches!(step[0], Action::Reach { object, .. } if object == k));
            assert_eq!(step[1], Action::Grasp {});
            assert!(matches!(step[2], Action::CarryToContainer { .. }));
            assert_eq!(step[3], Action::Release {});
        }
        assert!(matches!(tail.last(), Some(Action::Leave { .. })));
    }
}

#[test]
fn hovers_stay_clear_of_every_frame() {
    let settings = HandSettings::default();
    let objects = layout();
    let mut hovers = 0;
    for seed in 0..300 {
        for action in Script::random(seed, &objects, &settings).actions {
            if let Action::Hover { p_cm, .. } = action {
                hovers += 1;
                for o in &objects {
                    assert!(
                        (p_cm - o.p_cm).abs() >= settings.random_hover_clearance_cm - 1e-9,
                        "seed {seed}: hover at {p_cm} cm, a frame at {} cm",
                        o.p_cm
                    );
                }
            }
        }
    }
    assert!(hovers > 50, "only {hovers} hovers");
    // With no gap wide enough (one frame alone, or frames closer than twice the clearance)
    // the human never hovers.
    let crowded = [
        ScriptObject {
            large: false,
            p_cm: 20.0,
        },
        ScriptObject {
            large: true,
            p_cm: 34.0,
        },
    ];
    for objects in [&crowded[..1], &crowded[..]] {
        for seed in 0..100 {
            let script = Script::random(seed, objects, &settings);
            assert!(
                !script
                    .actions
                    .iter()
                    .any(|a| matches!(a, Action::Hover { .. })),
                "seed {seed}"
            );
        }
    }
}
