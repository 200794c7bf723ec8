//! The scene's acceptance: the robot picks and places small frames over the whole section, a
//! large frame rises only when the hand holds it too, motion stays within the joint limits,
//! bad requests and blow-ups fail with reasons, and episodes repeat exactly.

use human_model::{Action, Script};
use robot::{ik, IkOptions, Skill, SkillStatus, UrdfModel};
use scenarios::{Layout, LayoutRules};
use sim::packing::Packing;
use sim::{run_scripted, FrameState, RobotScript, Scene, SceneSettings, ScriptedOptions};

fn layout(text: &str) -> Layout {
    Layout::parse(text, &LayoutRules::default()).expect("layout")
}

/// Runs a robot script on a scene for at most `seconds`, calling `each` after every step.
fn run(scene: &mut Scene, robot: &str, seconds: f64, mut each: impl FnMut(&Scene)) -> RobotScript {
    let mut script = RobotScript::parse(robot).expect("robot script");
    script.check(scene, 3.0).expect("script names frames");
    while scene.time() < seconds && scene.failure().is_none() {
        script.advance(scene, 3.0);
        scene.step();
        each(scene);
        if script.is_finished() && !matches!(scene.robot().status(), SkillStatus::Running(_)) {
            break;
        }
    }
    script
}

fn co_carry_script(object: usize) -> Script {
    Script::packing(&[object])
}

#[test]
fn the_robot_packs_a_small_frame_from_either_end_and_the_middle_and_it_stays_packed() {
    for p in [5.0, 30.0, 55.0] {
        let mut scene = Packing::scene(
            &layout(&format!("s:{p}")),
            Script::none(),
            SceneSettings::default(),
        )
        .unwrap();
        let script = run(&mut scene, &format!("pick:{p},place"), 30.0, |_| {});
        assert_eq!(script.failure(), None, "p = {p}");
        assert_eq!(scene.frame_states(), &[FrameState::InContainer], "p = {p}");
        scene.run_for(3.0);
        assert_eq!(
            scene.frame_states(),
            &[FrameState::InContainer],
            "p = {p}: it did not stay"
        );
        assert!(scene.failure().is_none());
    }
}

/// Impulse joints between a robot link and frame `k`.
fn welds(scene: &Scene, k: usize) -> usize {
    let frame = scene.frames()[k].body;
    let robot = scene.robot().bodies();
    scene
        .world()
        .impulse_joints()
        .filter(|(_, j)| {
            (robot.contains(&j.body1()) && j.body2() == frame)
                || (robot.contains(&j.body2()) && j.body1() == frame)
        })
        .count()
}

#[test]
fn a_grasp_is_welded_while_the_fingers_hold_and_let_go_when_they_open() {
    for weld in [true, false] {
        let mut settings = SceneSettings::default();
        settings.skills.weld_grasp = weld;
        let mut scene = Packing::scene(&layout("s:30"), Script::none(), settings).unwrap();
        let (mut most, mut while_held) = (0, 0);
        let script = run(&mut scene, "pick:30,place", 30.0, |s| {
            let n = welds(s, 0);
            most = most.max(n);
            if s.robot().held().is_some() && n == 1 {
                while_held += 1;
            }
        });
        assert_eq!(script.failure(), None, "weld {weld}");
        assert_eq!(
            scene.frame_states(),
            &[FrameState::InContainer],
            "weld {weld}"
        );
        assert_eq!(welds(&scene, 0), 0, "weld {weld}: the frame was let go");
        if weld {
            // One joint at most, there for (nearly) all of the transfer.
            assert_eq!(most, 1);
            assert!(while_held > 100, "{while_held} steps");
        } else {
            assert_eq!(most, 0);
        }
    }
}

#[test]
fn a_large_frame_rises_only_when_the_hand_holds_it_too() {
    let settings = SceneSettings::default();
    let table = settings.table.top_z;
    // Alone: the robot grasps it but never lifts it, and the joint carry waits for a partner in vain.
    let mut scene = Packing::scene(&layout("l:30"), Script::none(), settings.clone()).unwrap();
    let mut highest = f64::MIN;
    let script = run(&mut scene, "pick:30,hold:30", 30.0, |s| {
        highest = highest.max(s.frames()[0].centre(s.world()).z);
    });
    assert!(scene
        .events()
        .iter()
        .any(|e| matches!(e.kind, sim::SceneEventKind::RobotGrasped { object: 0 })));
    assert!(highest < table + 0.03, "lifted alone to {highest}");
    let failure = script.failure().unwrap_or_default();
    assert!(failure.contains("partner"), "{failure}");

    // With the hand on its far edge: carried together into the container.
    let mut scene = Packing::scene(&layout("l:30"), co_carry_script(0), settings).unwrap();
    let mut highest = f64::MIN;
    let script = run(&mut scene, "pick:30,hold:30", 30.0, |s| {
        highest = highest.max(s.frames()[0].centre(s.world()).z);
    });
    assert_eq!(script.failure(), None);
    assert!(highest > table + 0.10, "only rose to {highest}");
    assert_eq!(scene.frame_states(), &[FrameState::InContainer]);
}

#[test]
fn motion_stays_within_every_joint_position_and_velocity_limit() {
    let model = UrdfModel::iiwa14_rg2().unwrap();
    let limits = model
        .chain(robot::description::BASE_LINK, robot::description::TCP_LINK)
        .unwrap()
        .limits();
    let mut scene = Packing::scene(
        &layout("s:5,l:30,s:55"),
        co_carry_script(1),
        SceneSettings::default(),
    )
    .unwrap();
    let dt = scene.settings().physics.dt_s;
    let mut previous = scene.robot().sim().arm_positions(scene.world());
    let mut fastest = [0.0_f64; 7];
    let script = run(
        &mut scene,
        "pick:30,hold:30,pick:55,place,pick:5,place",
        60.0,
        |s| {
            let q = s.robot().sim().arm_positions(s.world());
            for i in 0..7 {
                assert!(limits[i].contains(q[i], 1e-3), "A{} at {}", i + 1, q[i]);
                fastest[i] = fastest[i].max((q[i] - previous[i]).abs() / dt);
            }
            previous = q;
        },
    );
    assert_eq!(script.failure(), None);
    for (i, l) in limits.iter().enumerate() {
        assert!(
            fastest[i] <= l.velocity,
            "A{}: {} rad/s, limit {}",
            i + 1,
            fastest[i],
            l.velocity
        );
    }
    assert!(scene
        .frame_states()
        .iter()
        .all(|s| *s == FrameState::InContainer));
}

#[test]
fn every_pick_pose_along_the_section_is_reachable_within_5_mm() {
    let model = UrdfModel::iiwa14_rg2().unwrap();
    let chain = model
        .chain(robot::description::BASE_LINK, robot::description::TCP_LINK)
        .unwrap();
    let settings = SceneSettings::default();
    for p in 0..=60 {
        let scene =
            Packing::scene(&layout(&format!("s:{p}")), Script::none(), settings.clone()).unwrap();
        let grasp = scene.frames()[0].grasp_pose(scene.world());
        let local = scene.robot().base().inverse() * grasp;
        let home = scene.robot().home();
        let options = IkOptions {
            rest_posture: Some(home.to_vec()),
            ..IkOptions::default()
        };
        let solution =
            ik::solve(&chain, &local, home, &options).unwrap_or_else(|e| panic!("p = {p}: {e}"));
        assert!(
            solution.position_error <= 0.005,
            "p = {p}: {}",
            solution.position_error
        );
        for (q, l) in solution.q.iter().zip(chain.limits()) {
            assert!(l.contains(*q, 1e-9));
        }
    }
}

#[test]
fn unreachable_colliding_and_missing_targets_fail_with_a_reason() {
    let mut scene =
        Packing::scene(&layout("s:30"), Script::none(), SceneSettings::default()).unwrap();
    let table = scene.settings().table.top_z;
    let down = scene.frames()[0].grasp_pose(scene.world()).rotation;
    let at = |x: f64, y: f64, z: f64| {
        robot::Pose::from_parts(nalgebra::Translation3::new(x, y, z), down)
    };
    let cases = [
        (Skill::MoveTo(at(2.5, 0.0, 1.0)), "out of reach"),
        (Skill::MoveTo(at(0.7, 0.0, table - 0.05)), "fixed part"),
        (Skill::Pick(7), "not there"),
        (Skill::Place { container: 0 }, "holds nothing"),
    ];
    for (skill, expected) in cases {
        scene.command(skill.clone());
        scene.step();
        scene.step();
        match scene.robot().status() {
            SkillStatus::Failed(reason) => {
                assert!(reason.contains(expected), "{skill:?}: {reason}")
            }
            other => panic!("{skill:?}: {other:?}"),
        }
    }
    assert!(scene.failure().is_none());
}

#[test]
fn a_physics_blow_up_ends_the_episode_as_a_failure() {
    for poison in ["speed", "nan"] {
        let mut scene = Packing::scene(
            &layout("s:10,s:40"),
            Script::none(),
            SceneSettings::default(),
        )
        .unwrap();
        scene.run_for(0.2);
        let body = scene.frames()[1].body;
        let rb = &mut scene.world_mut().bodies[body];
        match poison {
            "speed" => rb.set_linvel(rapier3d::prelude::Vector::new(0.0, 0.0, 500.0), true),
            _ => rb.set_linvel(rapier3d::prelude::Vector::new(f32::NAN, 0.0, 0.0), true),
        }
        scene.step();
        let failure = scene
            .failure()
            .unwrap_or_else(|| panic!("{poison}: not detected"))
            .to_string();
        assert!(
            failure.contains("blow-up") && failure.contains("frame 1"),
            "{failure}"
        );
        let steps = scene.steps();
        scene.run_for(1.0);
        assert_eq!(scene.steps(), steps, "a failed scene must not step on");
        let report = sim::scripted::report(&scene, None, 0.0);
        assert_eq!(report.failure.as_deref(), Some(failure.as_str()));
    }
}

#[test]
fn the_same_layout_script_and_seed_give_the_same_episode() {
    let layout = layout("s:10,l:30,s:50");
    let objects: Vec<human_model::ScriptObject> = layout
        .objects
        .iter()
        .map(|o| human_model::ScriptObject {
            large: o.kind == scenarios::FrameKind::Large,
            p_cm: o.p,
        })
        .collect();
    let settings = SceneSettings::default();
    let script = Script::random(3, &objects, &settings.hand);
    let options = ScriptedOptions::default();
    let once = || {
        let mut report = run_scripted(
            &Packing,
            &layout,
            script.clone(),
            "pick:30,hold:30,pick:50,place",
            settings.clone(),
            &options,
        )
        .unwrap();
        report.wall_time_s = 0.0;
        serde_json::to_string(&report).unwrap()
    };
    let first = once();
    assert_eq!(first, once());
    assert!(first.contains("hand_grasps"));
}

#[test]
fn a_skill_can_be_replaced_at_any_step_without_breaking_the_limits() {
    let model = UrdfModel::iiwa14_rg2().unwrap();
    let limits = model
        .chain(robot::description::BASE_LINK, robot::description::TCP_LINK)
        .unwrap()
        .limits();
    let mut scene = Packing::scene(
        &layout("s:10,s:50"),
        Script::none(),
        SceneSettings::default(),
    )
    .unwrap();
    let dt = scene.settings().physics.dt_s;
    let mut previous = scene.robot().sim().arm_positions(scene.world());
    let mut check = |s: &Scene| {
        let q = s.robot().sim().arm_positions(s.world());
        for i in 0..7 {
            let v = (q[i] - previous[i]).abs() / dt;
            assert!(
                v <= limits[i].velocity,
                "A{} at {v} rad/s at t = {}: {:?} -> {:?}, status {:?}",
                i + 1,
                s.time(),
                previous,
                q,
                s.robot().status()
            );
        }
        previous = q;
    };
    // Change of mind mid-approach: the other frame instead, then abandon that too.
    scene.command(Skill::Pick(0));
    for _ in 0..60 {
        scene.step();
        check(&scene);
    }
    scene.command(Skill::Pick(1));
    for _ in 0..90 {
        scene.step();
        check(&scene);
    }
    scene.command(Skill::Withdraw);
    while scene.time() < 12.0 && scene.robot().status() != &SkillStatus::Done {
        scene.step();
        check(&scene);
    }
    assert_eq!(scene.robot().status(), &SkillStatus::Done);
    assert!(scene.robot().held().is_none());
    assert_eq!(
        scene.frame_states(),
        &[FrameState::OnTable, FrameState::OnTable]
    );
    let home = scene.robot().home().to_vec();
    assert_eq!(home.len(), q_len(&scene), "a home angle per arm joint");
    let q = scene.robot().sim().arm_positions(scene.world());
    assert!(
        q.iter().zip(home).all(|(a, b)| (a - b).abs() < 0.02),
        "{q:?}"
    );
    // And a replaced pick still grasps the new frame.
    scene.command(Skill::Pick(0));
    for _ in 0..60 {
        scene.step();
        check(&scene);
    }
    scene.command(Skill::Pick(1));
    while scene.time() < 25.0 && scene.robot().status() != &SkillStatus::Done {
        scene.step();
        check(&scene);
    }
    assert_eq!(scene.robot().status(), &SkillStatus::Done);
    assert_eq!(scene.robot().held(), Some(scene.frames()[1].body));
}

/// The number of the robot's arm joints.
fn q_len(scene: &Scene) -> usize {
    scene.robot().sim().arm.len()
}

#[test]
fn a_hand_that_runs_into_the_robot_is_counted() {
    let mut settings = SceneSettings::default();
    // Hover points where the gripper waits at home.
    let home_tcp = {
        let scene = Packing::scene(&layout("s:30"), Script::none(), settings.clone()).unwrap();
        scene.robot().tcp(scene.world()).translation.vector
    };
    settings.human.hover_x = home_tcp.x;
    settings.human.hover_height = home_tcp.z - settings.table.top_z;
    let p = settings.section.p_cm(home_tcp.y);
    let script = Script::new(vec![
        Action::Hover {
            p_cm: p,
            duration_s: Some(1.0),
            offset_m: [0.0; 3],
        },
        Action::Leave {
            duration_s: None,
            offset_m: [0.0; 3],
        },
    ]);
    let report = run_scripted(
        &Packing,
        &layout("s:30"),
        script,
        "none",
        settings,
        &ScriptedOptions::default(),
    )
    .unwrap();
    assert!(report.robot_hand_contacts >= 1, "{report:?}");
    assert!(
        report.min_robot_hand_distance_m < 1e-3,
        "{}",
        report.min_robot_hand_distance_m
    );
    assert!(report
        .events
        .iter()
        .any(|e| e.kind == sim::SceneEventKind::RobotHandContact));
}

#[test]
fn jointly_carried_frames_are_set_down_on_one_another_and_stay_packed() {
    let settings = SceneSettings::default();
    let c = settings.container.clone();
    let wall_top = settings.table.top_z + c.wall_height;
    let mut scene = Packing::scene(
        &layout("l:5,l:30,l:55"),
        Script::packing(&[0, 1, 2]),
        settings.clone(),
    )
    .unwrap();
    let mut seen = 0;
    let mut gaps = Vec::new();
    let mut released_at = None;
    let mut rose = Vec::new();
    let script = run(
        &mut scene,
        "pick:5,hold:5,pick:30,hold:30,pick:55,hold:55",
        60.0,
        |s| {
            for e in &s.events()[seen..] {
                if let sim::SceneEventKind::HandReleased { object } = e.kind {
                    // How far the frame's bottom is above the floor or the frames under it.
                    let frame = &s.frames()[object];
                    let below = s
                        .frames()
                        .iter()
                        .enumerate()
                        .filter(|&(k, _)| {
                            k != object && s.frame_states()[k] == FrameState::InContainer
                        })
                        .map(|(_, f)| f.top(s.world()))
                        .fold(settings.table.top_z + c.wall, f64::max);
                    gaps.push(frame.top(s.world()) - frame.spec.height - below);
                    released_at = Some(s.time());
                }
            }
            seen = s.events().len();
            if let Some(t) = released_at {
                if s.time() > t + settings.hand.rise_duration_s + 0.05 {
                    rose.push(s.hand_position().z);
                    released_at = None;
                }
            }
        },
    );
    assert_eq!(script.failure(), None);
    scene.run_for(3.0);
    assert_eq!(scene.frame_states(), &[FrameState::InContainer; 3]);
    // Set down, not dropped from above the walls: just above what is already there.
    assert_eq!(gaps.len(), 3, "{gaps:?}");
    for gap in &gaps {
        assert!(
            *gap > -0.005 && *gap < c.joint_drop_clearance + 0.01,
            "let go {gap} m above the pile"
        );
    }
    // And the hand left the container upward, clear of its walls.
    assert_eq!(rose.len(), 3);
    assert!(rose.iter().all(|z| *z > wall_top), "{rose:?}");
    // Each went in once: none was swung or lifted back out after it was let go.
    for k in 0..3 {
        let entries = scene
            .events()
            .iter()
            .filter(|e| matches!(e.kind, sim::SceneEventKind::FrameInContainer { object } if object == k))
            .count();
        assert_eq!(
            entries, 1,
            "frame {k} entered the container {entries} times"
        );
    }
    // Every release let go at once: the pads did not jam against the frames below.
    assert!(scene
        .events()
        .iter()
        .all(|e| !matches!(e.kind, sim::SceneEventKind::SkillFailed { .. })));
}
