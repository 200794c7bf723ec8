//! The sorting oracle on hand-made episode records: right sorting, the wrong container, the
//! human's frame taken, an approach kept too long, a frame left unsorted, and the tallies.

use scenarios::oracle::{
    EpisodeRecord, OracleSettings, Packer, Packing, RobotEvent, RobotEventKind, Sample,
};
use scenarios::{Layout, LayoutRules};
use sim::Task;
use sorting::{Sorting, HUMAN_SORTED, LEFT, RIGHT, ROBOT_LEFT, ROBOT_RIGHT, WRONG_CONTAINER};

use RobotEventKind::{Approach, Grasp, Withdraw};

/// Sample spacing: a binary fraction, so window edges land exactly on samples.
const DT: f64 = 0.25;

fn record(layout: &str) -> EpisodeRecord {
    EpisodeRecord::new(&Layout::parse(layout, &LayoutRules::default()).expect("layout"))
}

/// Samples every DT from 0 to `end`, the human's target and the frames on the table at each
/// time given by `at`.
fn fill(rec: &mut EpisodeRecord, end: f64, at: impl Fn(f64) -> (Option<usize>, Vec<bool>)) {
    let mut t = 0.0;
    while t <= end {
        let (human_target, available) = at(t);
        rec.samples.push(Sample {
            t,
            human_target,
            available,
            ..Sample::default()
        });
        t += DT;
    }
}

fn event(rec: &mut EpisodeRecord, t: f64, kind: RobotEventKind) {
    rec.robot.push(RobotEvent { t, kind });
}

fn placed(rec: &mut EpisodeRecord, t: f64, object: usize, by: Packer, container: usize) {
    rec.packed.push(Packing {
        t,
        object,
        by,
        container,
    });
}

fn judged(rec: &EpisodeRecord) -> scenarios::Judgement {
    Sorting.judge(rec, &OracleSettings::default())
}

#[test]
fn the_robot_sorting_the_frames_the_human_leaves_is_right_and_complete() {
    // s:10, l:30, s:50: the human sorts the large frame; the robot takes both small ones.
    let mut rec = record("s:10,l:30,s:50");
    fill(&mut rec, 20.0, |t| {
        let target = (0.5..4.0).contains(&t).then_some(1);
        (target, vec![t < 6.0, t < 2.0, t < 12.0])
    });
    event(&mut rec, 1.0, Approach { object: 0 });
    event(&mut rec, 3.0, Grasp { object: 0 });
    event(&mut rec, 8.0, Approach { object: 2 });
    event(&mut rec, 10.0, Grasp { object: 2 });
    placed(&mut rec, 4.5, 1, Packer::Human, RIGHT);
    placed(&mut rec, 6.5, 0, Packer::Robot, LEFT);
    placed(&mut rec, 12.5, 2, Packer::Robot, LEFT);
    let j = judged(&rec);
    assert_eq!(j.wrong, 0, "{j:#?}");
    assert_eq!(j.responses.len(), 2);
    assert!(j
        .responses
        .iter()
        .all(|r| r.robot == "took" && r.expected == "take"));
    assert_eq!(j.counts.get(ROBOT_LEFT), 2);
    assert_eq!(j.counts.get(HUMAN_SORTED), 1);
    assert!(Sorting.task_complete(&j, &rec));
    assert_eq!(Sorting.done(&rec), (3, Some(12.5)));
    // The keys are the summary's columns, in order.
    let keys: Vec<&str> = j.counts.iter().map(|(k, _)| k).collect();
    let columns: Vec<&str> = Sorting.summary_columns().iter().map(|(k, _)| *k).collect();
    assert_eq!(keys, columns);
}

#[test]
fn a_frame_in_the_wrong_container_is_wrong_and_not_sorted() {
    let mut rec = record("l:30");
    fill(&mut rec, 10.0, |t| (None, vec![t < 3.0]));
    event(&mut rec, 1.0, Approach { object: 0 });
    event(&mut rec, 2.0, Grasp { object: 0 });
    placed(&mut rec, 5.0, 0, Packer::Robot, LEFT);
    let j = judged(&rec);
    assert_eq!(j.wrong, 1, "{j:#?}");
    let r = j.responses.iter().find(|r| !r.correct).expect("wrong");
    assert_eq!(
        r.reason.as_deref(),
        Some("put the large frame at 30 cm into the left container")
    );
    assert_eq!(j.counts.get(WRONG_CONTAINER), 1);
    assert_eq!(j.counts.get(ROBOT_RIGHT), 0);
    assert!(!Sorting.task_complete(&j, &rec));
    assert_eq!(Sorting.done(&rec), (0, None));
}

#[test]
fn taking_the_frame_the_human_reaches_for_is_wrong_whatever_its_kind() {
    for layout in ["s:30", "l:30"] {
        let mut rec = record(layout);
        // The human has reached for the frame for 2 s, more than the reaction time.
        fill(&mut rec, 6.0, |t| ((t >= 1.0).then_some(0), vec![t < 3.5]));
        event(&mut rec, 0.5, Approach { object: 0 });
        event(&mut rec, 3.0, Grasp { object: 0 });
        let j = judged(&rec);
        let r = j
            .responses
            .iter()
            .find(|r| r.robot == "took" && !r.correct)
            .expect("a wrong grasp");
        assert!(
            r.reason
                .as_deref()
                .is_some_and(|s| s.contains("that the human is taking")),
            "{layout}: {r:?}"
        );
        assert_eq!(r.expected, "inhibition", "{layout}: nothing else is free");
    }
}

#[test]
fn an_approach_kept_past_the_reaction_time_is_wrong_and_a_withdrawal_right() {
    let mut rec = record("s:10,s:50");
    fill(&mut rec, 8.0, |t| {
        ((t >= 1.0).then_some(0), vec![true, t < 7.0])
    });
    event(&mut rec, 0.5, Approach { object: 0 });
    // Kept going for 2 s after the human's reach began.
    event(&mut rec, 3.0, Withdraw { object: 0 });
    event(&mut rec, 3.5, Approach { object: 1 });
    event(&mut rec, 5.0, Grasp { object: 1 });
    placed(&mut rec, 7.5, 1, Packer::Robot, LEFT);
    placed(&mut rec, 7.5, 0, Packer::Human, LEFT);
    let j = judged(&rec);
    let kept: Vec<_> = j
        .responses
        .iter()
        .filter(|r| {
            r.reason
                .as_deref()
                .is_some_and(|s| s.starts_with("kept going"))
        })
        .collect();
    assert_eq!(kept.len(), 1, "{j:#?}");
    assert!(j
        .responses
        .iter()
        .any(|r| r.robot == "withdrawal" && r.correct));
    assert_eq!(j.counts.get("robot_inhibitory"), 1);
    assert_eq!(
        j.yield_delays,
        vec![1.0],
        "the robot did not give way in time"
    );
}

#[test]
fn a_frame_on_the_table_at_the_end_is_left_unsorted() {
    let mut rec = record("s:10,l:40");
    fill(&mut rec, 5.0, |_| (None, vec![true, false]));
    placed(&mut rec, 2.0, 1, Packer::Human, RIGHT);
    let j = judged(&rec);
    assert_eq!(j.wrong, 1, "{j:#?}");
    assert_eq!(
        j.responses[0].reason.as_deref(),
        Some("left the small frame at 10 cm unsorted")
    );
    assert_eq!(j.responses[0].robot, "none");
    assert!(!Sorting.task_complete(&j, &rec));
}
