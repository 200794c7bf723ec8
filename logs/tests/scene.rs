//! What a viewer sees at any instant of a recording: the latest message of each scene topic
//! (what Foxglove restores after a seek) is the whole scene then, checked against the scene
//! itself watched beside the recorder; the field topics hold the controller's activations.

use std::collections::BTreeSet;
use std::path::Path;
use std::sync::OnceLock;

use foxglove::messages::{SceneEntity, SceneUpdate};
use logs::recorder::{FIELD_VIEW_HZ, KEYFRAME_NS};
use logs::scene_view::{self, FIELD_G_SCALE_M, FIELD_QUANTUM_M, FIELD_U_SCALE_M};
use logs::time::{nanos, timestamp};
use logs::topics;
use logs::{EpisodeInputs, Recorder, Recording};
use sim::closed_loop::{Episode, EpisodeObserver};
use sim::{FrameState, Scene};

mod common;

fn scratch() -> &'static Path {
    common::scratch("logs-scene")
}

/// The example: table1-s2l1, where the hand leaves the table at about 11.5 s.
fn inputs() -> EpisodeInputs {
    common::fig5_inputs("table1-s2l1", 1)
}

/// The scene and the fields after one control cycle, as the recorder saw them.
struct Instant {
    ns: u64,
    /// Every frame's entity (drawn from its colliders) and whether it fell off.
    frames: Vec<(SceneEntity, bool)>,
    /// The hand's entity while over the table.
    hand: Option<SceneEntity>,
    /// Per field: id, h, u and g(u) as f32.
    fields: Vec<(u32, f64, Vec<f32>, Vec<f32>)>,
}

/// Runs the recorder and watches the scene beside it.
struct Watch {
    recorder: Recorder,
    seen: Vec<Instant>,
    last_ns: u64,
}

impl EpisodeObserver for Watch {
    fn physics_step(&mut self, scene: &Scene) {
        self.recorder.physics_step(scene);
        self.last_ns = nanos(scene.time()).max(self.last_ns);
    }

    fn control_cycle(&mut self, episode: &Episode) {
        self.recorder.control_cycle(episode);
        let scene = episode.scene();
        let ns = nanos(scene.time()).max(self.last_ns);
        self.last_ns = ns;
        let stamp = timestamp(ns);
        let frames = scene_view::frames(&sim::packing::Packing, scene, stamp)
            .into_iter()
            .enumerate()
            .map(|(k, e)| (e, scene.frame_states()[k] == FrameState::Dropped))
            .collect();
        let hand = scene_view::hand_in_workspace(scene).then(|| scene_view::hand(scene, stamp));
        let arch = episode.architecture();
        #[allow(clippy::unnecessary_cast)]
        let fields = arch
            .field_ids()
            .iter()
            .enumerate()
            .map(|(i, &id)| {
                (
                    id,
                    arch.resting_level(i),
                    arch.activation(i).iter().map(|&v| v as f32).collect(),
                    arch.output(i).iter().map(|&v| v as f32).collect(),
                )
            })
            .collect();
        self.seen.push(Instant {
            ns,
            frames,
            hand,
            fields,
        });
    }
}

fn watched() -> &'static (Recording, Vec<Instant>) {
    static WATCHED: OnceLock<(Recording, Vec<Instant>)> = OnceLock::new();
    WATCHED.get_or_init(|| {
        let inputs = inputs();
        let path = scratch().join("table1-s2l1.mcap");
        let recorder = Recorder::create(&path, &inputs).expect("recorder");
        let mut watch = Watch {
            recorder,
            seen: Vec::new(),
            last_ns: 0,
        };
        let result = logs::episode::run_observed(&inputs, &mut watch);
        let Watch { recorder, seen, .. } = watch;
        recorder
            .finish(&inputs, result.as_ref())
            .expect("recording");
        result.expect("episode");
        (Recording::open(&path).expect("read back"), seen)
    })
}

/// The latest message of `topic` at or before `ns` (what a viewer shows at that instant).
fn latest<T>(messages: &[(u64, T)], ns: u64) -> Option<&(u64, T)> {
    let n = messages.partition_point(|(t, _)| *t <= ns);
    n.checked_sub(1).map(|i| &messages[i])
}

fn positions(e: &SceneEntity) -> Vec<[f64; 3]> {
    let pose = |p: &Option<foxglove::messages::Pose>| {
        let v = p.as_ref().and_then(|p| p.position).expect("position");
        [v.x, v.y, v.z]
    };
    e.cubes
        .iter()
        .map(|c| pose(&c.pose))
        .chain(e.cylinders.iter().map(|c| pose(&c.pose)))
        .chain(e.spheres.iter().map(|c| pose(&c.pose)))
        .collect()
}

fn assert_near(shown: &SceneEntity, truth: &SceneEntity, tolerance_m: f64, what: &str) {
    let (a, b) = (positions(shown), positions(truth));
    assert_eq!(a.len(), b.len(), "{what}: shapes");
    for (p, q) in a.iter().zip(&b) {
        let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
        assert!(d <= tolerance_m, "{what}: drawn {d} m from where it is");
    }
}

/// Instants across the episode: every 250 ms, and the cycles just before and after the hand
/// comes and goes.
fn instants(seen: &[Instant]) -> Vec<&Instant> {
    let mut picked: Vec<&Instant> = Vec::new();
    let mut next = 0;
    for (i, s) in seen.iter().enumerate() {
        let edge = i > 0 && seen[i - 1].hand.is_some() != s.hand.is_some();
        if s.ns >= next || edge {
            picked.push(s);
            next = s.ns + 250_000_000;
        }
    }
    picked
}

#[test]
fn the_latest_objects_message_is_every_frame_where_it_is() {
    let (r, seen) = watched();
    let objects: Vec<(u64, SceneUpdate)> = r.decode_topic(topics::OBJECTS).expect("decodes");
    let picked = instants(seen);
    assert!(picked.len() > 40, "{} instants", picked.len());
    for s in picked {
        let (_, m) = latest(&objects, s.ns).expect("a /scene/objects message by then");
        let all: BTreeSet<String> = (0..s.frames.len()).map(scene_view::frame_id).collect();
        let named: BTreeSet<String> = m
            .entities
            .iter()
            .map(|e| e.id.clone())
            .chain(m.deletions.iter().map(|d| d.id.clone()))
            .collect();
        assert_eq!(named, all, "at {} ns every frame is named", s.ns);
        for (k, (truth, dropped)) in s.frames.iter().enumerate() {
            let id = scene_view::frame_id(k);
            let shown = m.entities.iter().find(|e| e.id == id);
            match (shown, dropped) {
                // Within the 0.1 mm / 1 mrad a frame may move before it is sent again.
                (Some(e), false) => assert_near(e, truth, 5e-4, &format!("{id} at {} ns", s.ns)),
                (None, true) => {}
                (shown, _) => panic!(
                    "{id} at {} ns: drawn {}, fallen off {dropped}",
                    s.ns,
                    shown.is_some()
                ),
            }
        }
    }
}

#[test]
fn the_hand_is_drawn_where_it_is_and_deleted_once_it_has_left() {
    let (r, seen) = watched();
    let hand: Vec<(u64, SceneUpdate)> = r.decode_topic(topics::HAND).expect("decodes");
    let mut was_there = false;
    let mut left = false;
    for s in instants(seen) {
        let (_, m) = latest(&hand, s.ns).expect("a /scene/hand message by then");
        match &s.hand {
            Some(truth) => {
                was_there = true;
                assert_eq!(m.entities.len(), 1, "at {} ns", s.ns);
                assert!(m.deletions.is_empty());
                assert_near(&m.entities[0], truth, 1e-4, &format!("hand at {} ns", s.ns));
            }
            None => {
                left |= was_there;
                assert!(m.entities.is_empty(), "a hand drawn at {} ns", s.ns);
                assert_eq!(m.deletions.len(), 1, "at {} ns", s.ns);
                assert_eq!(m.deletions[0].id, scene_view::HAND_ID);
            }
        }
    }
    assert!(
        was_there && left,
        "the hand comes and leaves in table1-s2l1"
    );
    // At the end the hand is gone: the last message deletes it.
    let last = seen.last().expect("cycles");
    assert!(last.hand.is_none());
    assert!(hand.last().expect("messages").1.entities.is_empty());
}

#[test]
fn the_table_is_sent_again_every_second() {
    let (r, seen) = watched();
    let table: Vec<(u64, SceneUpdate)> = r.decode_topic(topics::TABLE).expect("decodes");
    let end = seen.last().expect("cycles").ns;
    assert!(
        table.len() as u64 >= end / KEYFRAME_NS,
        "{} messages",
        table.len()
    );
    for s in instants(seen) {
        let (t, m) = latest(&table, s.ns).expect("a /scene/table message by then");
        assert!(
            s.ns - t <= KEYFRAME_NS,
            "at {} ns the table is {} ns old",
            s.ns,
            s.ns - t
        );
        let ids: BTreeSet<&str> = m.entities.iter().map(|e| e.id.as_str()).collect();
        assert_eq!(ids, BTreeSet::from(["table", "pedestal", "container"]));
    }
    // So are the frames and the hand, resting or not.
    for topic in [topics::OBJECTS, topics::HAND] {
        let m: Vec<(u64, SceneUpdate)> = r.decode_topic(topic).expect("decodes");
        for s in instants(seen) {
            let (t, _) = latest(&m, s.ns).expect("a message by then");
            assert!(s.ns - t <= KEYFRAME_NS, "{topic} at {} ns", s.ns);
        }
    }
}

#[test]
fn the_field_topics_hold_the_controllers_activations() {
    let (r, seen) = watched();
    for (id, ..) in &seen[0].fields {
        let states = r.field_states(&topics::field_name(*id)).expect("decodes");
        assert_eq!(states.len(), seen.len(), "nf{id}: one message per cycle");
        for ((t, state), s) in states.iter().zip(seen) {
            assert_eq!(*t, s.ns);
            let (_, h, u, g) = s.fields.iter().find(|f| f.0 == *id).expect("field");
            assert_eq!(&state.u, u, "nf{id} u at {t} ns");
            assert_eq!(&state.output, g, "nf{id} g(u) at {t} ns");
            assert_eq!(state.h, *h);
        }
    }
}

#[test]
fn the_fields_are_drawn_behind_the_table_as_they_are() {
    let (r, seen) = watched();
    let view: Vec<(u64, SceneUpdate)> = r.decode_topic(topics::FIELD_VIEW).expect("decodes");
    let end = seen.last().expect("cycles").ns as f64 * 1e-9;
    let expected = (end * FIELD_VIEW_HZ) as usize;
    assert!(
        view.len() + 1 >= expected && view.len() <= expected + 2,
        "{} drawings for {end} s at {FIELD_VIEW_HZ} Hz",
        view.len()
    );
    let settings = &inputs().settings.scene;
    let period = (1e9 / FIELD_VIEW_HZ) as u64;
    for s in instants(seen) {
        let (t, m) = latest(&view, s.ns).expect("a drawing by then");
        assert!(s.ns - t < period + 10_000_000, "at {} ns", s.ns);
        // The drawing shows the fields as they were when it was made.
        let then = seen
            .iter()
            .find(|x| x.ns == *t)
            .expect("a cycle at the drawing");
        assert_eq!(m.entities.len(), then.fields.len());
        for (id, h, u, g) in &then.fields {
            let e = m
                .entities
                .iter()
                .find(|e| e.id == scene_view::field_entity_id(*id))
                .unwrap_or_else(|| panic!("nf{id} drawn"));
            let [zero, rest, out, act] = &e.lines[..] else {
                panic!("nf{id}: four lines");
            };
            let origin = act.pose.and_then(|p| p.position).expect("origin");
            // Behind the table's far edge, above its top, along the task section.
            assert!(origin.x > settings.table.x_range[1]);
            assert!(origin.z > settings.table.top_z);
            assert!((origin.y - settings.section.y(0.0)).abs() < 1e-9);
            assert_eq!(act.points.len(), u.len());
            for (i, (p, v)) in act.points.iter().zip(u).enumerate() {
                assert!((p.z - *v as f64 * FIELD_U_SCALE_M).abs() <= FIELD_QUANTUM_M);
                let y = origin.y + p.y;
                assert!((y - settings.section.y((i + 1) as f64)).abs() < 1e-9);
            }
            for (p, v) in out.points.iter().zip(g) {
                assert!((p.z - *v as f64 * FIELD_G_SCALE_M).abs() <= FIELD_QUANTUM_M);
            }
            assert!(zero.points.iter().all(|p| p.z == 0.0));
            assert!(rest
                .points
                .iter()
                .all(|p| (p.z - h * FIELD_U_SCALE_M).abs() <= FIELD_QUANTUM_M));
        }
    }
    // The output field's bump rises under the large frame the robot carries (s2l1: 30 cm) and
    // the drawing shows it: some drawing of nf4 peaks above zero within 3 cm of it.
    let peak_at_30 = view.iter().any(|(_, m)| {
        m.entities
            .iter()
            .find(|e| e.id == "field-nf4")
            .is_some_and(|e| {
                let act = &e.lines[3];
                let (i, top) = act
                    .points
                    .iter()
                    .enumerate()
                    .max_by(|a, b| a.1.z.total_cmp(&b.1.z))
                    .expect("points");
                top.z > 0.0 && ((i + 1) as f64 - 30.0).abs() <= 3.0
            })
    });
    assert!(peak_at_30, "nf4's bump drawn at the large frame");
}
