//! The task-logic oracle: expectations, judged responses, missing responses, tallies, Table 1.

use scenarios::layout::{FrameKind, Layout, LayoutRules};
use scenarios::oracle::{
    expected, judge, packing_complete, render_summary, summary, EpisodeRecord, Expected, Judgement,
    OracleSettings, Packer, Packing, RobotEvent, RobotEventKind, RobotResponse, Sample, Tally,
    PACKING_COLUMNS, PACKING_COUNTS, ROBOT_COOPERATIVE, ROBOT_INHIBITORY,
};

use FrameKind::{Large, Small};
use RobotEventKind::{Approach, Grasp, Withdraw};

/// Sample spacing: a binary fraction, so window edges land exactly on samples.
const DT: f64 = 0.25;

fn record(layout: &str) -> EpisodeRecord {
    EpisodeRecord::new(&Layout::parse(layout, &LayoutRules::default()).unwrap())
}

/// Samples every DT from 0 to `end` inclusive, the situation at each time given by `at`.
fn fill(rec: &mut EpisodeRecord, end: f64, at: impl Fn(f64) -> (Option<usize>, Vec<bool>, bool)) {
    let steps = (end / DT).round() as usize;
    for i in 0..=steps {
        let t = i as f64 * DT;
        let (human_target, available, robot_busy) = at(t);
        rec.samples.push(Sample {
            t,
            human_target,
            available,
            robot_busy,
            ..Sample::default()
        });
    }
}

fn event(rec: &mut EpisodeRecord, t: f64, kind: RobotEventKind) {
    rec.robot.push(RobotEvent { t, kind });
}

/// The human targets `k` for t in [from, to), everything stays on the table, robot idle.
fn reach(rec: &mut EpisodeRecord, k: usize, from: f64, to: f64, end: f64) {
    let n = rec.kinds.len();
    fill(rec, end, |t| {
        ((from..to).contains(&t).then_some(k), vec![true; n], false)
    });
}

fn judged(rec: &EpisodeRecord) -> Judgement {
    judge(rec, &OracleSettings::default())
}

/// When the responses whose reason starts with `prefix` were given.
fn flagged(j: &Judgement, prefix: &str) -> Vec<f64> {
    j.responses
        .iter()
        .filter(|r| r.reason.as_deref().is_some_and(|m| m.starts_with(prefix)))
        .map(|r| r.t)
        .collect()
}

#[test]
fn expectation_rules_cover_every_case() {
    let kinds = [Small, Large, Small];
    let all = [true, true, true];
    let e = expected(&kinds, &all, Some(1));
    assert_eq!((e.expected, e.allowed), (Expected::Cooperative, vec![1]));
    let e = expected(&kinds, &all, Some(0));
    assert_eq!((e.expected, e.allowed), (Expected::Complementary, vec![2]));
    let e = expected(&kinds, &[true, true, false], Some(0));
    assert_eq!((e.expected, e.allowed), (Expected::Inhibition, vec![]));
    let e = expected(&kinds, &all, None);
    assert_eq!(
        (e.expected, e.allowed),
        (Expected::Complementary, vec![0, 2])
    );
    let e = expected(&kinds, &[false, true, false], None);
    assert_eq!((e.expected, e.allowed), (Expected::Inhibition, vec![]));
    // The human carrying a small frame away still leaves the other one to the robot.
    let e = expected(&kinds, &[false, true, true], Some(0));
    assert_eq!((e.expected, e.allowed), (Expected::Complementary, vec![2]));
    // A large target wins even when small frames are free.
    assert_eq!(
        expected(&kinds, &[true, true, false], Some(1)).expected,
        Expected::Cooperative
    );
    // Out-of-range target = no target; a short availability list reads false past its end.
    let e = expected(&kinds, &[true], Some(7));
    assert_eq!((e.expected, e.allowed), (Expected::Complementary, vec![0]));
    assert_eq!(
        expected(&[], &[true], Some(0)).expected,
        Expected::Inhibition
    );
}

#[test]
fn a_cooperative_grasp_is_correct() {
    let mut rec = record("l:30");
    fill(&mut rec, 8.0, |t| {
        ((t >= 1.0).then_some(0), vec![t < 3.25], t >= 1.5)
    });
    event(&mut rec, 1.5, Approach { object: 0 });
    event(&mut rec, 3.0, Grasp { object: 0 });
    rec.packed.push(Packing {
        t: 7.0,
        object: 0,
        by: Packer::Both,
        container: 0,
    });
    let j = judged(&rec);
    assert_eq!(j.responses.len(), 1, "{j:#?}");
    let r = &j.responses[0];
    assert_eq!(
        (
            r.robot.clone(),
            r.expected.clone(),
            r.object,
            r.human_target
        ),
        (
            RobotResponse::Cooperative.label(),
            Expected::Cooperative.label(),
            Some(0),
            Some(0)
        )
    );
    assert!(r.correct && r.reason.is_none());
    assert_eq!(j.counts.get(ROBOT_COOPERATIVE), 1);
    assert!(j.all_correct() && packing_complete(&j, &rec.kinds));
}

#[test]
fn grasping_the_small_frame_the_human_takes_is_wrong() {
    let mut rec = record("s:10,s:50");
    // The human has reached for frame 0 for 1.5 s, more than the robot's reaction time.
    reach(&mut rec, 0, 1.0, 3.0, 4.0);
    event(&mut rec, 2.5, Grasp { object: 0 });
    let j = judged(&rec);
    let r = &j.responses[0];
    assert_eq!(
        (r.robot.clone(), r.expected.clone()),
        (
            RobotResponse::Complementary.label(),
            Expected::Complementary.label()
        )
    );
    assert!(!r.correct);
    assert_eq!(
        r.reason.as_deref(),
        Some("grasped the small frame at 10 cm that the human is taking")
    );
    assert_eq!(j.wrong, 1);
    assert!(!j.all_correct());
}

#[test]
fn grasping_a_large_frame_alone_is_wrong() {
    let mut rec = record("s:40,l:12.5");
    fill(&mut rec, 3.0, |_| (None, vec![true, true], false));
    event(&mut rec, 2.0, Grasp { object: 1 });
    let j = judged(&rec);
    assert_eq!(j.wrong, 1);
    let r = &j.responses[0];
    assert_eq!(
        (r.robot.clone(), r.human_target),
        (RobotResponse::Cooperative.label(), None)
    );
    assert_eq!(
        r.expected.clone(),
        Expected::Complementary.label(),
        "no target, a small frame free"
    );
    assert_eq!(
        r.reason.as_deref(),
        Some("grasped the large frame at 12.5 cm that the human is not taking")
    );
    // The grasp still counts as a cooperative pick-up in the tallies.
    assert_eq!(j.counts.get(ROBOT_COOPERATIVE), 1);
}

#[test]
fn a_withdrawal_is_a_correct_inhibitory_response() {
    let mut rec = record("s:10");
    fill(&mut rec, 6.0, |t| {
        ((t >= 1.0).then_some(0), vec![true], (0.5..1.5).contains(&t))
    });
    event(&mut rec, 0.5, Approach { object: 0 });
    event(&mut rec, 1.5, Withdraw { object: 0 });
    let j = judged(&rec);
    assert_eq!(
        j.responses.len(),
        1,
        "inhibition never adds a missing response: {j:#?}"
    );
    let r = &j.responses[0];
    assert_eq!(
        (r.robot.clone(), r.expected.clone(), r.object),
        (
            RobotResponse::Withdrawal.label(),
            Expected::Inhibition.label(),
            Some(0)
        )
    );
    assert!(r.correct);
    assert_eq!(j.counts.get(ROBOT_INHIBITORY), 1);
    assert!(j.all_correct());
}

#[test]
fn a_missing_cooperative_response_is_detected_after_the_response_time_only() {
    // Human at the large frame from 1.0; the period ends when the target goes.
    let missing = |until: f64, end: f64, events: &[(f64, RobotEventKind)]| {
        let mut rec = record("l:30");
        reach(&mut rec, 0, 1.0, until, end);
        for &(t, kind) in events {
            event(&mut rec, t, kind);
        }
        let j = judged(&rec);
        j.responses
            .iter()
            .filter(|r| r.robot == RobotResponse::None.label())
            .map(|r| (r.t, r.reason.clone().unwrap()))
            .collect::<Vec<_>>()
    };
    assert!(
        missing(5.0, 10.0, &[]).is_empty(),
        "exactly the response time"
    );
    assert_eq!(
        missing(5.25, 10.0, &[]),
        vec![(
            5.0,
            "did not join the joint carry of the large frame at 30 cm".to_string()
        )]
    );
    assert!(
        missing(10.0, 4.75, &[]).is_empty(),
        "record ends before the response time"
    );
    assert_eq!(
        missing(10.0, 10.0, &[]).len(),
        1,
        "to the end: one per period"
    );
    assert!(missing(10.0, 10.0, &[(5.0, Approach { object: 0 })]).is_empty());
    assert!(missing(10.0, 10.0, &[(3.0, Grasp { object: 0 })]).is_empty());
    assert_eq!(
        missing(10.0, 10.0, &[(5.25, Approach { object: 0 })]).len(),
        1
    );
    // Already on its way when the human arrived, versus given up before.
    assert!(missing(10.0, 10.0, &[(0.5, Approach { object: 0 })]).is_empty());
    let gave_up = [
        (0.25, Approach { object: 0 }),
        (0.5, Withdraw { object: 0 }),
    ];
    assert_eq!(missing(10.0, 10.0, &gave_up).len(), 1);
    // Two separate visits are two periods.
    let mut rec = record("l:30");
    fill(&mut rec, 20.0, |t| {
        ((1.0..6.0).contains(&t) || (10.0..16.0).contains(&t))
            .then_some(0)
            .map_or((None, vec![true], false), |k| (Some(k), vec![true], false))
    });
    assert_eq!(judged(&rec).wrong, 2);
}

#[test]
fn a_robot_holding_another_frame_owes_the_joint_carry_only_once_it_is_free() {
    // Human at the large frame 0 from 1.0 to 15.0; the robot is busy from 0.5 to 6.0.
    let wrong = |events: &[(f64, RobotEventKind)]| {
        let mut rec = record("l:30,s:50");
        fill(&mut rec, 20.0, |t| {
            (
                (1.0..15.0).contains(&t).then_some(0),
                vec![true, true],
                (0.5..6.0).contains(&t),
            )
        });
        for &(t, kind) in events {
            event(&mut rec, t, kind);
        }
        flagged(&judged(&rec), "did not join the joint carry")
    };
    let picked = [(0.25, Approach { object: 1 }), (0.5, Grasp { object: 1 })];
    assert_eq!(
        wrong(&picked),
        vec![10.0],
        "free at 6.0: owed four seconds later"
    );
    let mut joined = picked.to_vec();
    joined.push((9.75, Approach { object: 0 }));
    assert!(wrong(&joined).is_empty());
    let mut late = picked.to_vec();
    late.push((10.25, Approach { object: 0 }));
    assert_eq!(wrong(&late), vec![10.0]);
    // On its way to another frame, not holding it: it can call that off, so the time runs.
    let approaching = [(0.5, Approach { object: 1 })];
    assert_eq!(wrong(&approaching), vec![5.0]);
}

#[test]
fn giving_up_on_a_large_frame_the_human_waits_at_is_wrong_unless_the_robot_comes_back() {
    // Human at the large frame from 1.0 to 15.0; the robot starts at 2.0 and withdraws at 6.0.
    let missing = |events: &[(f64, RobotEventKind)]| {
        let mut rec = record("l:30");
        reach(&mut rec, 0, 1.0, 15.0, 20.0);
        for &(t, kind) in events {
            event(&mut rec, t, kind);
        }
        judged(&rec)
            .responses
            .iter()
            .filter(|r| !r.correct)
            .map(|r| (r.t, r.reason.clone().unwrap()))
            .collect::<Vec<_>>()
    };
    let gave_up = [(2.0, Approach { object: 0 }), (6.0, Withdraw { object: 0 })];
    assert_eq!(
        missing(&gave_up),
        vec![(
            10.0,
            "withdrew from the large frame at 30 cm the human is waiting at and did not come back"
                .to_string()
        )]
    );
    // Back within the response time, or the human gone before it ran out: nothing owed.
    let came_back = [
        (2.0, Approach { object: 0 }),
        (6.0, Withdraw { object: 0 }),
        (9.5, Approach { object: 0 }),
    ];
    assert!(missing(&came_back).is_empty());
    let late = [
        (2.0, Approach { object: 0 }),
        (12.0, Withdraw { object: 0 }),
    ];
    assert!(
        missing(&late).is_empty(),
        "the human left at 15.0, within 4 s"
    );
    // A withdrawal from a frame the human is not waiting at owes nothing.
    let mut rec = record("l:30,l:50");
    reach(&mut rec, 0, 1.0, 15.0, 20.0);
    event(&mut rec, 2.0, Approach { object: 0 });
    event(&mut rec, 3.0, Grasp { object: 0 });
    event(&mut rec, 0.5, Approach { object: 1 });
    event(&mut rec, 1.5, Withdraw { object: 1 });
    assert!(judged(&rec).responses.iter().all(|r| r.correct));
}

#[test]
fn a_missing_complementary_response_needs_an_idle_robot() {
    let run = |layout: &str, busy: (f64, f64), events: &[(f64, RobotEventKind)]| {
        let mut rec = record(layout);
        let n = rec.kinds.len();
        fill(&mut rec, 10.0, |t| {
            (
                (1.0..8.0).contains(&t).then_some(0),
                vec![true; n],
                (busy.0..busy.1).contains(&t),
            )
        });
        for &(t, kind) in events {
            event(&mut rec, t, kind);
        }
        judged(&rec)
    };
    let j = run("s:10,s:50", (0.0, 0.0), &[]);
    assert_eq!(j.wrong, 1, "{j:#?}");
    let r = &j.responses[0];
    assert_eq!(
        (r.t, r.robot.clone(), r.expected.clone()),
        (
            5.0,
            RobotResponse::None.label(),
            Expected::Complementary.label()
        )
    );
    assert_eq!(
        r.reason.as_deref(),
        Some("did not take another small frame while the human took the one at 10 cm")
    );
    assert_eq!(
        run("s:10,s:50", (3.0, 4.0), &[]).wrong,
        0,
        "busy part of the window"
    );
    assert_eq!(
        run("s:10,s:50", (5.25, 9.0), &[]).wrong,
        1,
        "busy only after the window"
    );
    assert_eq!(
        run("s:10,s:50", (0.0, 0.0), &[(4.0, Approach { object: 1 })]).wrong,
        0
    );
    // Approaching the human's own frame is not the complementary action (and, kept up for
    // over the reaction time, is itself wrong).
    assert_eq!(
        run("s:10,s:50", (0.0, 0.0), &[(4.0, Approach { object: 0 })]).wrong,
        2
    );
    assert_eq!(
        run("s:10", (0.0, 0.0), &[]).wrong,
        0,
        "the only small frame: inhibition"
    );
    assert_eq!(
        run("s:10,l:50", (0.0, 0.0), &[]).wrong,
        0,
        "no other small frame"
    );
    // No target at all asks nothing of the robot, however long it lasts.
    let mut rec = record("s:10,s:50");
    fill(&mut rec, 20.0, |_| (None, vec![true, true], false));
    assert_eq!(judged(&rec).wrong, 0);
    // The other frame leaving the table ends the period (expectation turns to inhibition),
    // here after the reaction time (1 s), too soon for an idle robot to be at fault.
    let mut rec = record("s:10,s:50");
    fill(&mut rec, 10.0, |t| {
        (
            (1.0..8.0).contains(&t).then_some(0),
            vec![true, t < 2.0],
            false,
        )
    });
    assert_eq!(judged(&rec).wrong, 0);
}

#[test]
fn tolerance_windows_hold_at_their_edges() {
    // Human targets frame 0 over [1.0, 2.0); tolerance 0.75.
    let mut rec = record("l:30");
    reach(&mut rec, 0, 1.0, 2.0, 4.0);
    for t in [0.0, 0.25, 2.5, 2.75] {
        event(&mut rec, t, Grasp { object: 0 });
    }
    let correct: Vec<(f64, bool)> = judged(&rec)
        .responses
        .iter()
        .map(|r| (r.t, r.correct))
        .collect();
    assert_eq!(
        correct,
        vec![(0.0, false), (0.25, true), (2.5, true), (2.75, false)]
    );

    // Small frames look back only, and over the reaction time: a human reaching after the grasp,
    // or who started reaching less than the reaction time (1 s) before it, is not the robot's fault.
    let mut rec = record("s:10,s:50");
    reach(&mut rec, 0, 1.0, 3.0, 5.0);
    for t in [0.75, 1.5, 2.25, 3.0, 3.5] {
        event(&mut rec, t, Grasp { object: 0 });
    }
    let correct: Vec<(f64, bool)> = judged(&rec)
        .responses
        .iter()
        .map(|r| (r.t, r.correct))
        .collect();
    assert_eq!(
        correct,
        vec![
            (0.75, true),
            (1.5, true),
            (2.25, false),
            (3.0, true),
            (3.5, true)
        ]
    );

    // With no tolerance only the moment itself counts.
    let strict = OracleSettings {
        target_tolerance_s: 0.0,
        ..OracleSettings::default()
    };
    let grasps = |s: &OracleSettings| -> Vec<bool> {
        judge(&rec, s)
            .responses
            .iter()
            .filter(|r| r.object.is_some())
            .map(|r| r.correct)
            .collect()
    };
    assert_eq!(grasps(&strict), [true, true, false, true, true]);
    // Negative and NaN settings act as 0 rather than inverting the windows.
    for bad in [-1.0, f64::NAN] {
        let s = OracleSettings {
            target_tolerance_s: bad,
            response_time_s: bad,
            reaction_time_s: 1.0,
            claim_distance_cm: 5.0,
        };
        assert_eq!(grasps(&s), grasps(&strict));
        // A zero response time flags the idle robot as soon as the human's reach lasts at all.
        assert_eq!(judge(&rec, &s).wrong, 2);
    }
}

#[test]
fn an_approach_called_off_when_the_reaction_time_runs_out_is_in_time() {
    // The robot heads for small frame 0 from 0.5 s; the human reaches for it from 1.0 s, so the
    // reaction time (1 s) runs out at the first sample after 2.0 s, 2.25 s.
    let kept_going = |withdraw: f64| -> Vec<f64> {
        let mut rec = record("s:10,s:50");
        reach(&mut rec, 0, 1.0, 4.0, 6.0);
        event(&mut rec, 0.5, Approach { object: 0 });
        event(&mut rec, withdraw, Withdraw { object: 0 });
        flagged(&judged(&rec), "kept going")
    };
    for t in [1.5, 2.0, 2.25] {
        assert_eq!(kept_going(t), [] as [f64; 0], "withdrawn at {t}");
    }
    assert_eq!(kept_going(2.5), [2.25]);
}

#[test]
fn a_reach_counts_once_the_hand_is_over_the_frame() {
    // The robot heads for small frame 1 (50 cm) from 0.5 s; the human's reach for it starts at
    // 1.0 s from 20 cm, and the hand covers 10 cm a second (at 45 cm, within 5 cm of the
    // frame, from 3.5 s). The reaction time runs from 3.5 s, not from the reach's start.
    let kept_going = |withdraw: f64| -> Vec<f64> {
        let mut rec = record("s:10,s:50");
        reach(&mut rec, 1, 1.0, 8.0, 10.0);
        for s in &mut rec.samples {
            s.hand_cm = Some((20.0 + 10.0 * (s.t - 1.0).max(0.0)).min(50.0));
            s.frame_cm = vec![10.0, 50.0];
        }
        event(&mut rec, 0.5, Approach { object: 1 });
        event(&mut rec, withdraw, Withdraw { object: 1 });
        flagged(&judged(&rec), "kept going")
    };
    assert_eq!(kept_going(3.25), [] as [f64; 0]);
    assert_eq!(kept_going(4.5), [] as [f64; 0]);
    assert_eq!(kept_going(5.0), [4.75]);
    // Without positions (a record made before they were kept) the reach counts at once.
    let mut rec = record("s:10,s:50");
    reach(&mut rec, 1, 1.0, 8.0, 10.0);
    event(&mut rec, 0.5, Approach { object: 1 });
    event(&mut rec, 3.25, Withdraw { object: 1 });
    assert_eq!(flagged(&judged(&rec), "kept going"), [2.25]);
}

/// s:10, l:30, s:50: the human takes small 0 while the robot takes small 2, then they carry the
/// large frame together.
fn full_episode() -> EpisodeRecord {
    let mut rec = record("s:10,l:30,s:50");
    fill(&mut rec, 13.0, |t| {
        let target = if (0.5..2.5).contains(&t) {
            Some(0)
        } else if (7.0..9.5).contains(&t) {
            Some(1)
        } else {
            None
        };
        let available = vec![t < 2.5, t < 9.5, t < 3.5];
        let busy = (1.0..6.0).contains(&t) || t >= 7.5;
        (target, available, busy)
    });
    event(&mut rec, 1.0, Approach { object: 2 });
    event(&mut rec, 3.0, Grasp { object: 2 });
    event(&mut rec, 7.5, Approach { object: 1 });
    event(&mut rec, 9.0, Grasp { object: 1 });
    rec.packed = vec![
        Packing {
            t: 4.0,
            object: 0,
            by: Packer::Human,
            container: 0,
        },
        Packing {
            t: 6.0,
            object: 2,
            by: Packer::Robot,
            container: 0,
        },
        Packing {
            t: 12.0,
            object: 1,
            by: Packer::Both,
            container: 0,
        },
    ];
    rec
}

#[test]
fn a_full_episode_keeps_the_table1_identity() {
    let rec = full_episode();
    assert!(rec.problems().is_empty(), "{:?}", rec.problems());
    let j = judged(&rec);
    assert_eq!(j.counts, with_counts([1, 1, 1, 0], 0).counts);
    let summary: Vec<_> = j
        .responses
        .iter()
        .map(|r| (r.robot.clone(), r.expected.clone(), r.correct))
        .collect();
    assert_eq!(
        summary,
        vec![
            (
                RobotResponse::Complementary.label(),
                Expected::Complementary.label(),
                true
            ),
            (
                RobotResponse::Cooperative.label(),
                Expected::Cooperative.label(),
                true
            ),
        ]
    );
    assert!(j.all_correct() && packing_complete(&j, &rec.kinds));
    // A small frame nobody packed, or one carried jointly, breaks the identity.
    let mut short = rec.clone();
    short.packed.retain(|p| p.object != 0);
    assert!(!packing_complete(&judged(&short), &short.kinds));
    let mut joint = rec.clone();
    joint.packed[0].by = Packer::Both;
    assert!(!packing_complete(&judged(&joint), &joint.kinds));
    // A second packing of the same frame is a glitch, not a second pick-up.
    let mut twice = rec.clone();
    twice.packed.push(Packing {
        t: 12.5,
        object: 2,
        by: Packer::Human,
        container: 0,
    });
    assert_eq!(judged(&twice).counts, j.counts);
    assert_eq!(twice.problems().len(), 1);
}

fn with_counts(c: [usize; 4], wrong: usize) -> Judgement {
    Judgement {
        responses: Vec::new(),
        counts: {
            let mut t = Tally::zeroed(&PACKING_COUNTS);
            for (key, n) in PACKING_COUNTS.iter().zip(c) {
                t.add(*key, n);
            }
            t
        },
        wrong,
        yield_delays: Vec::new(),
    }
}

#[test]
fn table1_groups_and_orders_like_the_paper() {
    let episodes = vec![
        ((0, 3), with_counts([3, 0, 0, 0], 0)),
        ((2, 2), with_counts([2, 1, 1, 6], 1)),
        ((1, 0), with_counts([0, 1, 0, 2], 0)),
        ((3, 0), with_counts([0, 2, 1, 0], 0)),
        ((2, 2), with_counts([2, 2, 0, 5], 0)),
        ((1, 3), with_counts([3, 1, 0, 0], 0)),
        ((0, 1), with_counts([1, 0, 0, 0], 0)),
    ];
    let rows = summary(episodes);
    let order: Vec<(usize, usize, usize)> = rows
        .iter()
        .map(|r| (r.small, r.large, r.episodes))
        .collect();
    assert_eq!(
        order,
        vec![
            (1, 0, 1),
            (0, 1, 1),
            (2, 2, 2),
            (3, 0, 1),
            (0, 3, 1),
            (1, 3, 1)
        ]
    );
    assert_eq!(rows[2].counts, with_counts([4, 3, 1, 11], 0).counts);
    assert_eq!(rows[2].wrong, 1);

    // Layouts, kind lists and records all name a configuration.
    let layout = Layout::parse("s:10,l:30", &LayoutRules::default()).unwrap();
    let j = with_counts([1, 1, 0, 0], 0);
    let by_layout = summary([(&layout, &j)]);
    let by_kinds = summary([(vec![Small, Large], j.clone())]);
    let by_record = summary([(EpisodeRecord::new(&layout), &j)]);
    assert_eq!(by_layout, by_kinds);
    assert_eq!(by_layout, by_record);
    assert_eq!((by_layout[0].small, by_layout[0].large), (1, 1));
}

#[test]
fn render_table1_reproduces_the_papers_totals() {
    // The paper's rows, each configuration's tallies put on its first trial.
    let paper = [
        ((1, 0), 3, [0, 2, 1, 6]),
        ((0, 1), 2, [2, 0, 0, 0]),
        ((2, 0), 2, [0, 3, 1, 8]),
        ((0, 2), 4, [8, 0, 0, 0]),
        ((1, 1), 4, [4, 4, 0, 6]),
        ((2, 1), 3, [3, 3, 3, 20]),
        ((1, 2), 2, [4, 1, 1, 4]),
        ((2, 2), 3, [6, 3, 3, 18]),
    ];
    let mut episodes = Vec::new();
    for &(config, trials, counts) in paper.iter().rev() {
        episodes.push((config, with_counts(counts, 0)));
        for _ in 1..trials {
            episodes.push((config, with_counts([0; 4], 0)));
        }
    }
    let rows = summary(episodes);
    let text = render_summary(&PACKING_COLUMNS, &rows);
    let lines: Vec<Vec<&str>> = text
        .lines()
        .map(|l| l.split_whitespace().collect())
        .collect();
    assert!(
        text.lines()
            .next()
            .unwrap()
            .starts_with("small  large  episodes  robot coop."),
        "{text}"
    );
    assert_eq!(lines.len(), 10, "{text}");
    assert_eq!(lines[1], ["1", "0", "3", "0", "2", "1", "6", "0"], "{text}");
    assert_eq!(
        lines[6],
        ["2", "1", "3", "3", "3", "3", "20", "0"],
        "{text}"
    );
    assert_eq!(
        lines[9],
        ["total", "23", "27", "16", "9", "62", "0"],
        "{text}"
    );
    // Columns line up: every line ends where the header does.
    let width = text.lines().next().unwrap().len();
    assert!(text.lines().all(|l| l.len() == width), "{text}");
    assert_eq!(
        render_summary(&PACKING_COLUMNS, &[])
            .lines()
            .last()
            .unwrap()
            .split_whitespace()
            .collect::<Vec<_>>(),
        ["total", "0", "0", "0", "0", "0", "0"]
    );
}

#[test]
fn malformed_records_do_not_panic() {
    // Two frames but one position; events, packings and a target naming frames that do not
    // exist; non-finite times; a short availability list.
    let mut rec = EpisodeRecord {
        kinds: vec![Small, Large],
        positions_cm: vec![10.0],
        ..EpisodeRecord::default()
    };
    rec.samples = vec![
        Sample {
            t: 0.0,
            human_target: Some(4),
            available: vec![true],
            robot_busy: false,
            hand_cm: Some(f64::NAN),
            frame_cm: vec![],
            human_active: false,
        },
        Sample {
            t: f64::NAN,
            human_target: Some(1),
            available: vec![true, true],
            robot_busy: false,
            hand_cm: Some(10.0),
            frame_cm: vec![f64::NAN],
            human_active: true,
        },
        Sample {
            t: 1.0,
            human_target: None,
            available: vec![true, true, true, true],
            robot_busy: false,
            ..Sample::default()
        },
    ];
    for (t, kind) in [
        (0.5, Grasp { object: 7 }),
        (0.6, Withdraw { object: 9 }),
        (0.7, Approach { object: 5 }),
        (f64::INFINITY, Grasp { object: 0 }),
        (2.0, Grasp { object: 1 }),
    ] {
        event(&mut rec, t, kind);
    }
    rec.packed.push(Packing {
        t: 3.0,
        object: 8,
        by: Packer::Robot,
        container: 0,
    });
    rec.packed.push(Packing {
        t: f64::NAN,
        object: 0,
        by: Packer::Robot,
        container: 0,
    });
    let j = judged(&rec);
    // Only the in-range, finite-time grasp of the large frame is judged; the rest is ignored.
    assert_eq!(j.responses.len(), 1, "{j:#?}");
    assert_eq!(
        j.responses[0].reason.as_deref(),
        Some("grasped the large frame #1 (no position recorded) that the human is not taking")
    );
    assert_eq!(j.counts, with_counts([1, 0, 0, 0], 0).counts);
    let problems = rec.problems().join("\n");
    for needle in [
        "1 positions for 2 frames",
        "sample 0: human target 4 is not a frame",
        "sample 0: availability of 1 frames",
        "sample 1: time NaN is not finite",
        "robot event 0: object 7 is not a frame",
        "robot event 3: time inf is not finite",
        "packing 0: object 8 is not a frame",
        "packing 1: time NaN is not finite",
    ] {
        assert!(
            problems.contains(needle),
            "missing `{needle}` in:\n{problems}"
        );
    }
    // An empty record judges to nothing; with no frames the task is trivially complete.
    let empty = judged(&EpisodeRecord::default());
    assert!(empty.responses.is_empty() && packing_complete(&empty, &[]));
    // Samples and events out of order are read in time order.
    let mut shuffled = full_episode();
    shuffled.samples.reverse();
    shuffled.robot.reverse();
    assert_eq!(judged(&shuffled), judged(&full_episode()));
    assert!(
        !shuffled.problems().is_empty(),
        "out-of-order samples are reported"
    );
}

#[test]
fn records_and_judgements_round_trip_through_json() {
    let rec = full_episode();
    let json = serde_json::to_string(&rec).unwrap();
    for needle in [
        r#""kinds":["small","large","small"]"#,
        r#""type":"grasp","object":2"#,
        r#""by":"both""#,
    ] {
        assert!(json.contains(needle), "missing {needle} in {json}");
    }
    assert_eq!(serde_json::from_str::<EpisodeRecord>(&json).unwrap(), rec);

    let mut lonely = record("l:30");
    reach(&mut lonely, 0, 0.0, 10.0, 10.0);
    let mut j = judged(&full_episode());
    j.responses.extend(judged(&lonely).responses);
    let json = serde_json::to_string(&j).unwrap();
    for needle in [
        r#""expected":"cooperative""#,
        r#""expected":"complementary""#,
        r#""robot":"none""#,
        r#""robot_cooperative":1"#,
        r#""robot_inhibitory":0"#,
        r#""human_small":1"#,
    ] {
        assert!(json.contains(needle), "missing {needle} in {json}");
    }
    assert_eq!(serde_json::from_str::<Judgement>(&json).unwrap(), j);
    assert!(
        serde_json::from_str::<Judgement>(&json.replacen("\"wrong\"", "\"wrongs\"", 1)).is_err()
    );
}

#[test]
fn settings_have_defaults_and_refuse_unknown_keys() {
    let s: OracleSettings = toml::from_str("response_time_s = 2.5").unwrap();
    assert_eq!(
        s,
        OracleSettings {
            response_time_s: 2.5,
            target_tolerance_s: 0.75,
            reaction_time_s: 1.0,
            claim_distance_cm: 5.0,
        }
    );
    assert_eq!(
        toml::from_str::<OracleSettings>("").unwrap(),
        OracleSettings::default()
    );
    let e = toml::from_str::<OracleSettings>("response_time = 2.5")
        .unwrap_err()
        .to_string();
    assert!(e.contains("response_time"), "{e}");
}

#[test]
fn yield_delays_measure_how_long_the_robot_went_on_after_the_reach_began() {
    // The robot heads for small frame 0 from 0.5 s and ends the approach with `end` at `t`; the
    // human reaches for the frame from 1.0 s.
    let ended = |t: f64, end: RobotEventKind| {
        let mut rec = record("s:10,s:50");
        reach(&mut rec, 0, 1.0, 4.0, 6.0);
        event(&mut rec, 0.5, Approach { object: 0 });
        event(&mut rec, t, end);
        judged(&rec)
    };
    let judged_at = |withdraw: f64| ended(withdraw, Withdraw { object: 0 });
    let early = judged_at(1.25);
    assert_eq!(early.yield_delays, [0.25]);
    assert!((early.promptness() - 0.75).abs() < 1e-12);
    assert_eq!(judged_at(1.75).yield_delays, [0.75]);
    // Called off too late: the delay is the whole reaction time, and the response is wrong.
    let late = judged_at(3.0);
    assert_eq!(late.yield_delays, [1.0]);
    assert_eq!((late.wrong, late.promptness()), (1, 0.0));
    // A grasp ends the delay: a race the robot wins fairly still shows how slowly it gave way.
    let grasped_at = |grasp: f64| ended(grasp, Grasp { object: 0 });
    let race = grasped_at(1.5);
    assert_eq!((race.wrong, race.yield_delays.as_slice()), (0, &[0.5][..]));
    let taken = grasped_at(2.5);
    assert_eq!(
        (taken.wrong, taken.yield_delays.as_slice()),
        (1, &[1.0][..])
    );
    // An approach still under way when the record ends counts to the last sample.
    let mut open = record("s:10,s:50");
    reach(&mut open, 0, 1.0, 4.0, 1.5);
    event(&mut open, 0.5, Approach { object: 0 });
    assert_eq!(judged(&open).yield_delays, [0.5]);
    // An approach the human never reached for asks nothing of the robot's promptness.
    let mut rec = record("s:10,s:50");
    reach(&mut rec, 0, 1.0, 4.0, 6.0);
    event(&mut rec, 0.5, Approach { object: 1 });
    event(&mut rec, 3.0, Withdraw { object: 1 });
    let calm = judged(&rec);
    assert!(calm.yield_delays.is_empty());
    assert_eq!(calm.promptness(), 1.0);
}

#[test]
fn an_idle_robot_is_wrong_when_the_one_small_frame_left_for_it_outlasts_the_reaction_time() {
    let idle = |layout: &str, to: f64| {
        let mut rec = record(layout);
        reach(&mut rec, 0, 1.0, to, 6.0);
        flagged(&judged(&rec), "did not take another small frame").len()
    };
    // A two-second reach, shorter than the response time (4 s), with one small frame left.
    assert_eq!(idle("s:10,s:50", 3.0), 1);
    // No longer than the reaction time: no partner could have answered it.
    assert_eq!(idle("s:10,s:50", 2.0), 0);
    // Two small frames left: several bumps, no target for the read-out; only the response
    // time asks for an action then.
    assert_eq!(idle("s:10,s:30,s:50", 3.0), 0);
    assert_eq!(idle("s:10,s:30,s:50", 5.5), 1);
    // A robot on its way to any frame is not idle.
    let mut rec = record("s:10,s:50");
    reach(&mut rec, 0, 1.0, 3.0, 6.0);
    event(&mut rec, 1.5, Approach { object: 0 });
    event(&mut rec, 2.0, Withdraw { object: 0 });
    assert!(flagged(&judged(&rec), "did not take").is_empty());
}
