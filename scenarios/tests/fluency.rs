//! The fluency metrics on hand-made episode records whose idle times and delays are known.

use scenarios::fluency::{fluency_rows, render_fluency_table};
use scenarios::{EpisodeRecord, Fluency, FrameKind, Packer, Packing, Sample};

const TOLERANCE: f64 = 1e-12;

/// A record of one frame from `(t, human active, robot busy)` samples, the frame packed at
/// `packed_at` if given.
fn record(samples: &[(f64, bool, bool)], packed_at: Option<f64>) -> EpisodeRecord {
    EpisodeRecord {
        kinds: vec![FrameKind::Small],
        positions_cm: vec![10.0],
        samples: samples
            .iter()
            .map(|&(t, human, robot)| Sample {
                t,
                available: vec![true],
                robot_busy: robot,
                human_active: human,
                ..Sample::default()
            })
            .collect(),
        robot: Vec::new(),
        packed: packed_at
            .map(|t| Packing {
                t,
                object: 0,
                by: Packer::Human,
                container: 0,
            })
            .into_iter()
            .collect(),
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < TOLERANCE
}

fn assert_fluency(f: Fluency, task: f64, h_idle: f64, r_idle: f64, c_act: f64, f_del: f64) {
    assert!(close(f.task_time_s, task), "task time {f:?}");
    assert!(close(f.human_idle, h_idle), "human idle {f:?}");
    assert!(close(f.robot_idle, r_idle), "robot idle {f:?}");
    assert!(close(f.concurrent_activity, c_act), "concurrent {f:?}");
    assert!(close(f.functional_delay, f_del), "delay {f:?}");
}

/// Human [0,1), robot [2,5), both [3,4), robot again [7,8), human [9,10); packed at 10 s.
/// The gaps 1-2 (human ends, robot starts) and 8-9 (robot ends, human starts) are functional
/// delays; 5-7 (the robot pauses and goes on) is not.
#[test]
fn known_timeline_gives_known_metrics() {
    let rec = record(
        &[
            (0.0, true, false),
            (1.0, false, false),
            (2.0, false, true),
            (3.0, true, true),
            (4.0, false, true),
            (5.0, false, false),
            (6.0, false, false),
            (7.0, false, true),
            (8.0, false, false),
            (9.0, true, false),
            (10.0, false, false),
            // After the task's end: must not count.
            (11.0, true, true),
        ],
        Some(10.0),
    );
    let f = Fluency::measure(&rec).expect("the record spans 10 s");
    assert_fluency(f, 10.0, 0.7, 0.6, 0.1, 0.2);
}

#[test]
fn unfinished_task_ends_at_the_last_sample() {
    // Not packed: the task runs to the last sample, 4 s; the robot waits from 1 to 4.
    let rec = record(
        &[(0.0, true, true), (1.0, true, false), (4.0, false, false)],
        None,
    );
    let f = Fluency::measure(&rec).expect("4 s");
    assert_fluency(f, 4.0, 0.0, 0.75, 0.25, 0.0);
}

#[test]
fn gaps_before_anyone_acts_and_after_the_last_act_are_no_delay() {
    let rec = record(
        &[
            (0.0, false, false),
            (2.0, true, false),
            (3.0, false, false),
            (5.0, false, false),
        ],
        None,
    );
    let f = Fluency::measure(&rec).expect("5 s");
    assert_fluency(f, 5.0, 0.8, 1.0, 0.0, 0.0);
}

#[test]
fn both_ending_together_then_one_starting_is_a_delay() {
    let rec = record(
        &[
            (0.0, true, true),
            (1.0, false, false),
            (1.5, true, false),
            (2.0, false, false),
        ],
        Some(2.0),
    );
    let f = Fluency::measure(&rec).expect("2 s");
    // Human active [0,1) and [1.5,2); robot [0,1); the 0.5 s gap follows the robot's end.
    assert_fluency(f, 2.0, 0.25, 0.5, 0.5, 0.25);
}

#[test]
fn records_that_span_no_time_have_no_measure() {
    assert_eq!(Fluency::measure(&record(&[], None)), None);
    assert_eq!(Fluency::measure(&record(&[(3.0, true, true)], None)), None);
    // Packed before the first sample.
    assert_eq!(
        Fluency::measure(&record(
            &[(1.0, true, false), (2.0, false, false)],
            Some(0.5)
        )),
        None
    );
}

#[test]
fn scores_grow_with_fluency() {
    let f = Fluency {
        task_time_s: 10.0,
        human_idle: 0.7,
        robot_idle: 0.6,
        concurrent_activity: 0.1,
        functional_delay: 0.2,
    };
    let s = f.scores();
    for (got, want) in s.iter().zip([0.3, 0.4, 0.1, 0.8]) {
        assert!(close(*got, want), "{s:?}");
    }
}

#[test]
fn rows_group_by_configuration_with_mean_and_spread() {
    let a = Fluency {
        task_time_s: 4.0,
        human_idle: 0.2,
        ..Fluency::default()
    };
    let b = Fluency {
        task_time_s: 8.0,
        human_idle: 0.4,
        ..Fluency::default()
    };
    let c = Fluency {
        task_time_s: 6.0,
        robot_idle: 1.0,
        ..Fluency::default()
    };
    let rows = fluency_rows([
        ((0, 1), Some(a)),
        ((1, 0), Some(c)),
        ((0, 1), Some(b)),
        ((0, 1), None),
    ]);
    // Table 1's order puts 1-0 before 0-1; the unmeasured episode is left out; then the total.
    assert_eq!(rows.len(), 3);
    assert_eq!(
        (rows[0].small, rows[0].large, rows[0].episodes),
        (Some(1), Some(0), 1)
    );
    assert_eq!(
        (rows[1].small, rows[1].large, rows[1].episodes),
        (Some(0), Some(1), 2)
    );
    assert!(close(rows[1].human_idle.mean, 0.3));
    assert!(close(rows[1].human_idle.sd, 0.02_f64.sqrt()));
    assert!(close(rows[1].task_time_s.mean, 6.0));
    assert_eq!(rows[0].human_idle.sd, 0.0);
    let total = rows[2];
    assert_eq!((total.small, total.episodes), (None, 3));
    assert!(close(total.robot_idle.mean, 1.0 / 3.0));
    let text = render_fluency_table(&rows);
    assert!(text.lines().count() == 4, "{text}");
    assert!(text
        .lines()
        .last()
        .is_some_and(|l| l.trim_start().starts_with("total")));
    assert!(text.contains("30.0 ± 14.1"), "{text}");
}
