//! The hand's state machine against a fake scene.

mod common;

use common::{max_step_speed, run, FakeScene, DT};
use human_model::{
    Action, Hand, HandEventKind, HandPhase, HandSettings, Script, ScriptObject, SkipReason,
};
use nalgebra::Point3;

const SMALL: (Point3<f64>, bool) = (Point3::new(0.5, 0.1, 0.05), false);
const LARGE: (Point3<f64>, bool) = (Point3::new(0.45, -0.2, 0.05), true);

fn reach(object: usize) -> Action {
    Action::Reach {
        object,
        duration_s: None,
        offset_m: [0.0; 3],
    }
}

fn pack(object: usize) -> Vec<Action> {
    vec![
        reach(object),
        Action::Grasp {},
        Action::CarryToContainer { duration_s: None },
        Action::Release {},
    ]
}

fn leave() -> Action {
    Action::Leave {
        duration_s: None,
        offset_m: [0.0; 3],
    }
}

fn start(scene: &FakeScene) -> Point3<f64> {
    scene.rest
}

fn kinds(hand: &Hand) -> Vec<HandEventKind> {
    hand.events().iter().map(|e| e.kind).collect()
}

fn event_time(hand: &Hand, kind: HandEventKind) -> f64 {
    hand.events()
        .iter()
        .find(|e| e.kind == kind)
        .map(|e| e.t)
        .unwrap()
}

#[test]
fn pack_a_small_frame() {
    let mut scene = FakeScene::new(&[SMALL]);
    let mut actions = pack(0);
    actions.push(leave());
    let mut hand = Hand::new(Script::new(actions), HandSettings::default(), start(&scene));
    assert_eq!(hand.phase(), HandPhase::Idle);
    let positions = run(&mut hand, &mut scene, 30.0, |_, _| {});
    use HandEventKind::*;
    assert_eq!(
        kinds(&hand),
        vec![
            ReachStarted { object: 0 },
            Grasped { object: 0 },
            CarryStarted { object: 0 },
            Released { object: 0 },
            Left,
            Finished
        ]
    );
    assert!(scene.objects[0].in_container);
    assert!((scene.objects[0].position - scene.drop).norm() < 1e-9);
    assert_eq!(*positions.last().unwrap(), scene.rest);
    assert!(max_step_speed(&positions) < 3.0);
    assert!(hand.is_finished() && hand.target().is_none());
    assert_eq!(hand.phase(), HandPhase::Finished);
}

fn hand_script(objects: &[usize]) -> Script {
    let mut actions: Vec<Action> = objects.iter().flat_map(|&k| pack(k)).collect();
    actions.push(leave());
    Script::new(actions)
}

#[test]
fn target_follows_reach_and_release() {
    let mut scene = FakeScene::new(&[SMALL]);
    let mut hand = Hand::new(hand_script(&[0]), HandSettings::default(), scene.rest);
    let mut seen = Vec::new();
    let mut step = 0;
    while !hand.is_finished() {
        step += 1;
        let t = step as f64 * DT;
        scene.t = t;
        let command = hand.step(t, DT, &scene);
        scene.apply(&command);
        let entry = (hand.phase(), hand.target());
        if seen.last() != Some(&entry) {
            seen.push(entry);
        }
    }
    let target_in = |phase: HandPhase| seen.iter().find(|(p, _)| *p == phase).map(|(_, t)| *t);
    assert_eq!(target_in(HandPhase::Reaching { object: 0 }), Some(Some(0)));
    assert_eq!(target_in(HandPhase::Carrying { object: 0 }), Some(Some(0)));
    assert_eq!(target_in(HandPhase::Leaving), Some(None));
}

#[test]
fn large_frame_waits_for_the_partner() {
    let mut scene = FakeScene::new(&[LARGE]);
    scene.partner_from = Some(3.0);
    let mut hand = Hand::new(hand_script(&[0]), HandSettings::default(), scene.rest);
    let positions = run(&mut hand, &mut scene, 30.0, |_, _| {});
    let waiting = event_time(&hand, HandEventKind::WaitingForPartner { object: 0 });
    let carry = event_time(&hand, HandEventKind::CarryStarted { object: 0 });
    assert!(waiting < 3.0);
    assert!(
        (3.0..3.0 + 2.0 * DT).contains(&carry),
        "carry started at {carry}"
    );
    assert!(scene.objects[0].in_container);
    assert!(!kinds(&hand).contains(&HandEventKind::PartnerTimeout { object: 0 }));
    assert!(max_step_speed(&positions) < 3.0);
}

#[test]
fn a_joint_carry_crosses_high_sets_down_slowly_and_rises_out() {
    let mut scene = FakeScene::new(&[LARGE]);
    scene.drop = Point3::new(0.0, -0.6, 0.12);
    let clear = 0.4;
    scene.clear_height = Some(clear);
    let settings = HandSettings::default();
    let mut hand = Hand::new(hand_script(&[0]), settings, scene.rest);
    // (time, phase, position) at every step.
    let mut steps = Vec::new();
    let mut step = 0u64;
    while !hand.is_finished() && step < 10_000 {
        step += 1;
        let t = step as f64 * DT;
        scene.t = t;
        let command = hand.step(t, DT, &scene);
        scene.apply(&command);
        steps.push((t, hand.phase(), command.position));
    }
    assert!(scene.objects[0].in_container);
    let carry: Vec<_> = steps
        .iter()
        .filter(|(_, phase, _)| *phase == HandPhase::Carrying { object: 0 })
        .collect();
    let start_xy = carry[0].2.xy();
    // Up first, clear of the walls, before any move across.
    let across = carry
        .iter()
        .find(|(_, _, p)| (p.xy() - start_xy).norm() > 1e-3)
        .expect("a move across");
    assert!(across.2.z >= clear - 1e-3, "moved across at {}", across.2.z);
    // Then straight down over the drop point, taking the set-down time.
    let lowering: Vec<_> = carry
        .iter()
        .filter(|(_, _, p)| (p.xy() - scene.drop.xy()).norm() < 1e-6 && p.z < clear - 1e-9)
        .collect();
    let took = lowering.last().expect("a set-down").0 - lowering[0].0;
    assert!(
        took >= settings.set_down_duration_s - 3.0 * DT,
        "set down in {took} s"
    );
    // After the release the hand rises straight back out before anything else.
    let rising: Vec<_> = steps
        .iter()
        .filter(|(_, phase, _)| *phase == HandPhase::Rising)
        .collect();
    let top = rising.last().expect("a rise").2;
    assert!((top.xy() - scene.drop.xy()).norm() < 1e-6);
    assert!(top.z >= clear - 1e-3, "rose only to {}", top.z);
    let released = event_time(&hand, HandEventKind::Released { object: 0 });
    assert!(rising[0].0 >= released);
}

#[test]
fn large_frame_times_out_without_the_partner() {
    let mut scene = FakeScene::new(&[LARGE]);
    scene.partner_from = None;
    let settings = HandSettings::default();
    let mut hand = Hand::new(hand_script(&[0]), settings, scene.rest);
    run(&mut hand, &mut scene, 30.0, |_, _| {});
    let waiting = event_time(&hand, HandEventKind::WaitingForPartner { object: 0 });
    let timeout = event_time(&hand, HandEventKind::PartnerTimeout { object: 0 });
    assert!((timeout - waiting - settings.partner_timeout_s).abs() <= DT);
    use HandEventKind::*;
    let after: Vec<_> = kinds(&hand)
        .into_iter()
        .skip_while(|k| *k != PartnerTimeout { object: 0 })
        .collect();
    assert_eq!(
        after,
        vec![
            PartnerTimeout { object: 0 },
            Released { object: 0 },
            Skipped {
                object: 0,
                reason: SkipReason::NotHeld
            },
            Left,
            Finished
        ]
    );
    assert!(!kinds(&hand).contains(&CarryStarted { object: 0 }));
    assert!(!scene.objects[0].in_container && scene.holding.is_none());
}

#[test]
fn gone_object_is_skipped_with_its_grasp_carry_and_release() {
    let mut scene = FakeScene::new(&[SMALL, LARGE]);
    scene.objects[0].gone = true;
    let mut hand = Hand::new(hand_script(&[0, 1]), HandSettings::default(), scene.rest);
    run(&mut hand, &mut scene, 30.0, |_, _| {});
    use HandEventKind::*;
    let gone = Skipped {
        object: 0,
        reason: SkipReason::Gone,
    };
    assert_eq!(
        &kinds(&hand)[..5],
        &[gone, gone, gone, gone, ReachStarted { object: 1 }]
    );
    assert!(scene.objects[1].in_container);
}

#[test]
fn object_gone_mid_reach_stops_the_hand() {
    let mut scene = FakeScene::new(&[SMALL]);
    let mut hand = Hand::new(hand_script(&[0]), HandSettings::default(), scene.rest);
    let positions = run(&mut hand, &mut scene, 30.0, |t, scene| {
        if t >= 0.3 {
            scene.objects[0].gone = true;
        }
    });
    use HandEventKind::*;
    let gone = Skipped {
        object: 0,
        reason: SkipReason::Gone,
    };
    assert_eq!(
        kinds(&hand),
        vec![
            ReachStarted { object: 0 },
            gone,
            gone,
            gone,
            gone,
            Left,
            Finished
        ]
    );
    assert!(max_step_speed(&positions) < 3.0);
}

#[test]
fn reach_tracks_a_moving_object() {
    let play = |settings: HandSettings| {
        let mut scene = FakeScene::new(&[SMALL]);
        let mut hand = Hand::new(hand_script(&[0]), settings, scene.rest);
        let positions = run(&mut hand, &mut scene, 30.0, |t, scene| {
            // The frame slides 0.1 m/s along y until 1 s, past the reach's planned end.
            if t < 1.0 && scene.holding.is_none() {
                scene.objects[0].position.y += 0.1 * DT;
            }
        });
        (kinds(&hand), positions, scene)
    };
    let (events, positions, scene) = play(HandSettings::default());
    assert!(
        events.contains(&HandEventKind::Grasped { object: 0 }),
        "{events:?}"
    );
    assert!(scene.objects[0].in_container);
    assert!(max_step_speed(&positions) < 3.0);
    // Without corrective segments the hand ends where the frame was and misses it.
    let (events, _, _) = play(HandSettings {
        max_corrections: 0,
        ..HandSettings::default()
    });
    assert!(
        events.contains(&HandEventKind::GraspMissed { object: 0 }),
        "{events:?}"
    );
}

#[test]
fn too_far_grasp_is_missed_and_the_carry_skipped() {
    let mut scene = FakeScene::new(&[SMALL]);
    let mut actions = pack(0);
    actions[0] = Action::Reach {
        object: 0,
        duration_s: None,
        offset_m: [0.0, 0.0, 0.1],
    };
    let mut hand = Hand::new(Script::new(actions), HandSettings::default(), scene.rest);
    run(&mut hand, &mut scene, 30.0, |_, _| {});
    use HandEventKind::*;
    let not_held = Skipped {
        object: 0,
        reason: SkipReason::NotHeld,
    };
    assert_eq!(
        kinds(&hand),
        vec![
            ReachStarted { object: 0 },
            GraspMissed { object: 0 },
            not_held,
            not_held,
            Finished
        ]
    );
}

#[test]
fn fast_durations_are_slowed_to_the_max_speed() {
    let mut scene = FakeScene::new(&[SMALL]);
    let actions = vec![
        Action::Reach {
            object: 0,
            duration_s: Some(0.01),
            offset_m: [0.0; 3],
        },
        Action::Grasp {},
        Action::CarryToContainer {
            duration_s: Some(0.01),
        },
        Action::Release {},
        Action::Hover {
            p_cm: 50.0,
            duration_s: Some(0.01),
            offset_m: [0.0; 3],
        },
        Action::Leave {
            duration_s: Some(0.01),
            offset_m: [0.0; 3],
        },
    ];
    let settings = HandSettings::default();
    let mut hand = Hand::new(Script::new(actions), settings, scene.rest);
    let positions = run(&mut hand, &mut scene, 30.0, |_, _| {});
    assert!(max_step_speed(&positions) <= settings.max_speed_m_s * (1.0 + 1e-9));
    assert!(scene.objects[0].in_container);
}

#[test]
fn the_empty_script_stays_at_rest() {
    let scene = FakeScene::new(&[SMALL]);
    let mut hand = Hand::new(Script::none(), HandSettings::default(), scene.rest);
    for step in 1..10 {
        let command = hand.step(step as f64 * DT, DT, &scene);
        assert_eq!(command.position, scene.rest);
        assert!(command.attach.is_none() && !command.release);
    }
    assert!(hand.is_finished());
    assert_eq!(kinds(&hand), vec![HandEventKind::Finished]);
}

#[test]
fn a_hand_that_only_reached_backs_out_before_moving_on() {
    // Reach for the small frame, do not take it, then hover elsewhere and leave: the hand
    // must not sweep across the table at the frame's height.
    let mut scene = FakeScene::new(&[SMALL, LARGE]);
    let actions = vec![
        reach(0),
        Action::Wait { seconds: 0.5 },
        Action::Hover {
            p_cm: 55.0,
            duration_s: None,
            offset_m: [0.0; 3],
        },
        reach(1),
        Action::Wait { seconds: 0.5 },
        leave(),
    ];
    let settings = HandSettings::default();
    let mut hand = Hand::new(Script::new(actions), settings, start(&scene));
    let positions = run(&mut hand, &mut scene, 30.0, |_, _| {});
    let rise = settings.reach_approach_m[2];
    for p in [SMALL.0, LARGE.0] {
        // Once at the frame, the hand stays within the frame's footprint until it has
        // risen most of the way back up.
        let arrived = positions
            .iter()
            .position(|q| (q - p).norm() < 1e-6)
            .expect("the hand reached the frame");
        for q in &positions[arrived..] {
            if q.z > p.z + 0.8 * rise {
                break;
            }
            assert!(
                (q.y - p.y).abs() < 0.02,
                "moved sideways {} m low over the table",
                (q.y - p.y).abs()
            );
        }
    }
    assert!(max_step_speed(&positions) < 3.0);
}

#[test]
fn random_scripts_are_continuous_slow_and_deterministic() {
    let layout = [SMALL, LARGE, (Point3::new(0.55, 0.3, 0.05), false)];
    let objects: Vec<ScriptObject> = layout
        .iter()
        .map(|&(p, large)| ScriptObject {
            large,
            p_cm: (p.y + 0.3) * 100.0,
        })
        .collect();
    let settings = HandSettings::default();
    for seed in 0..20 {
        let script = Script::random(seed, &objects, &settings);
        script.validate(layout.len()).unwrap();
        let play = || {
            let mut scene = FakeScene::new(&layout);
            scene.partner_from = Some(1.0);
            let mut hand = Hand::new(script.clone(), settings, scene.rest);
            let positions = run(&mut hand, &mut scene, 120.0, |_, _| {});
            (positions, hand.events().to_vec(), scene)
        };
        let (positions, events, scene) = play();
        let speed = max_step_speed(&positions);
        assert!(speed < 3.0, "seed {seed}: {speed} m/s");
        assert!(
            !events
                .iter()
                .any(|e| matches!(e.kind, HandEventKind::GraspMissed { .. })),
            "seed {seed}"
        );
        for (k, &(_, large)) in layout.iter().enumerate() {
            if large {
                assert!(
                    scene.objects[k].in_container,
                    "seed {seed}: large frame {k} not packed"
                );
            }
        }
        let (again, events_again, _) = play();
        assert_eq!(positions, again, "seed {seed}");
        assert_eq!(events, events_again, "seed {seed}");
    }
}
