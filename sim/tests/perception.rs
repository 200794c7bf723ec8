//! The camera: frames on the table and the hand over the workspace become stimuli; jitter,
//! latency and dropped images change what the controller gets, reproducibly by seed.

use human_model::{Action, Script};
use scenarios::{Layout, LayoutRules};
use sim::packing::Packing;
use sim::perception::{Perception, PerceptionSettings};
use sim::{Scene, SceneSettings};

fn scene(script: Script) -> Scene {
    let layout = Layout::parse("s:10,l:30,s:50", &LayoutRules::default()).unwrap();
    Packing::scene(&layout, script, SceneSettings::default()).unwrap()
}

fn hover_at(p_cm: f64) -> Script {
    Script::new(vec![Action::Hover {
        p_cm,
        duration_s: Some(0.6),
        offset_m: [0.0; 3],
    }])
}

#[test]
fn frames_become_stimuli_on_their_fields_and_the_hand_only_over_the_workspace() {
    let mut s = scene(hover_at(40.0));
    let camera = Perception::new(PerceptionSettings::default(), 1);
    let first = camera.observe(&s);
    assert_eq!(first.small.len(), 2);
    assert_eq!(first.large.len(), 1);
    assert!(
        (first.small[0] - 10.0).abs() < 0.1 && (first.small[1] - 50.0).abs() < 0.1,
        "{first:?}"
    );
    assert!((first.large[0] - 30.0).abs() < 0.1);
    // At rest the hand is away from the table: no hand stimulus.
    assert_eq!(first.hand, None);
    let stimuli = first.stimuli(camera.settings(), &s.settings().section);
    assert_eq!(
        (stimuli[0].len(), stimuli[1].len(), stimuli[2].len()),
        (2, 1, 0)
    );
    assert!(stimuli[0]
        .iter()
        .all(|st| st.amplitude == 6.0 && st.sigma == 3.0));
    s.run_for(1.5);
    let hovering = camera.observe(&s);
    let p = hovering.hand.expect("the hovering hand is seen");
    assert!((p - 40.0).abs() < 0.5, "{p}");
    assert_eq!(
        hovering.stimuli(camera.settings(), &s.settings().section)[2].len(),
        1
    );
}

/// Moves frame `k` to rest flat on the table at world (x, y).
fn put_frame(s: &mut Scene, k: usize, x: f64, y: f64) {
    let z = s.settings().table.top_z + 0.5 * s.frames()[k].spec.height;
    let body = s.frames()[k].body;
    let rb = &mut s.world_mut().bodies[body];
    rb.set_translation(
        rapier3d::prelude::Vector::new(x as f32, y as f32, z as f32),
        true,
    );
}

#[test]
fn a_frame_off_the_section_is_no_task_object() {
    let mut s = scene(Script::none());
    let camera = Perception::new(PerceptionSettings::default(), 1);
    let lifted = camera.settings().lifted_m;
    let x = 0.85;
    // Beside the container, where a frame that bounced out of it lands (64 cm, off the section).
    let y = |p_cm: f64| sim::settings::SectionSettings::default().y(p_cm);
    put_frame(&mut s, 1, x, y(64.0));
    s.step();
    let off = camera.observe(&s);
    assert!(off.large.is_empty(), "{off:?}");
    assert!(!Perception::on_table(&s, 1, lifted));
    // Just inside the section it is a task object again, and a stimulus.
    put_frame(&mut s, 1, x, y(58.0));
    s.step();
    let on = camera.observe(&s);
    assert_eq!(on.large.len(), 1, "{on:?}");
    assert!(Perception::on_table(&s, 1, lifted));
    assert_eq!(
        on.stimuli(camera.settings(), &s.settings().section)[1].len(),
        1
    );
}

#[test]
fn a_hand_off_the_section_is_not_seen() {
    let camera = Perception::new(PerceptionSettings::default(), 1);
    for (p_cm, seen) in [(63.0, false), (57.0, true)] {
        let mut s = scene(hover_at(p_cm));
        s.run_for(1.5);
        let percept = camera.observe(&s);
        assert_eq!(
            percept.hand.is_some(),
            seen,
            "hand at {p_cm} cm: {percept:?}"
        );
    }
}

#[test]
fn latency_delays_drops_repeat_and_jitter_moves_reproducibly() {
    let run = |settings: PerceptionSettings, seed: u64| {
        let mut s = scene(hover_at(20.0));
        let mut camera = Perception::new(settings, seed);
        let mut out = Vec::new();
        for _ in 0..240 {
            s.step();
            out.push(camera.sense(&s));
        }
        (out, s.time())
    };
    let (exact, _) = run(PerceptionSettings::default(), 1);
    let latency = PerceptionSettings {
        latency_s: 0.5,
        ..PerceptionSettings::default()
    };
    let (late, end) = run(latency, 1);
    let last = late.last().unwrap();
    assert!(
        (end - last.t - 0.5).abs() < 0.02,
        "percept from {} at {end}",
        last.t
    );
    // The late camera reports the hand where the exact one saw it half a second earlier.
    let earlier = exact.iter().find(|p| (p.t - last.t).abs() < 1e-9).unwrap();
    assert_eq!(earlier.hand, last.hand);

    let all_dropped = PerceptionSettings {
        drop_probability: 1.0,
        ..PerceptionSettings::default()
    };
    let (dropped, _) = run(all_dropped, 1);
    assert!(
        dropped.windows(2).all(|w| w[0] == w[1]),
        "every image lost: the first percept stays"
    );

    let jitter = PerceptionSettings {
        jitter_cm: 1.0,
        ..PerceptionSettings::default()
    };
    let (a, _) = run(jitter.clone(), 7);
    let (b, _) = run(jitter.clone(), 7);
    let (c, _) = run(jitter, 8);
    assert_eq!(a, b, "same seed, same percepts");
    assert_ne!(a, c);
    let errors: Vec<f64> = a
        .iter()
        .zip(&exact)
        .map(|(j, e)| j.small[0] - e.small[0])
        .collect();
    let sd = (errors.iter().map(|x| x * x).sum::<f64>() / errors.len() as f64).sqrt();
    assert!((0.7..1.3).contains(&sd), "jitter sd {sd}");
}

#[test]
fn bad_perception_settings_are_named() {
    let bad = PerceptionSettings {
        drop_probability: 1.5,
        sigma: 0.0,
        ..PerceptionSettings::default()
    };
    let problems = bad.problems().join("; ");
    assert!(
        problems.contains("drop_probability") && problems.contains("sigma"),
        "{problems}"
    );
}
