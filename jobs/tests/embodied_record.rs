//! embodied.jsonl: each generation's line keeps its keys in order (the batch counts, added
//! 2026-12-24, after the episodes) and leaves out the champion's record when it has none, and the
//! totals read back leniently.

use jobs::embodied_record::{embodied_totals, EmbodiedRecord};

fn record(champion: Option<(u64, u64, bool)>) -> EmbodiedRecord {
    record_ahead(champion, 0)
}

fn record_ahead(champion: Option<(u64, u64, bool)>, ahead: usize) -> EmbodiedRecord {
    EmbodiedRecord {
        generation: 3,
        genomes: 20,
        embodied: 2,
        saved: 18,
        beyond_share: 5,
        episodes: 16,
        confirmation_episodes: 8,
        episode_batches: 4,
        confirmation_batches: 2,
        episodes_ahead_unused: ahead,
        abstract_s: 2.5,
        episodes_s: 0.0,
        confirmations_s: 1.25,
        champion_episodes: champion.map(|c| c.0),
        champion_right: champion.map(|c| c.1),
        champion_confirmed: champion.map(|c| c.2),
    }
}

#[test]
fn a_line_has_the_keys_in_the_order_runs_wrote_them() {
    let counts = concat!(
        r#"{"generation":3,"genomes":20,"embodied":2,"saved":18,"beyond_share":5,"#,
        r#""episodes":16,"confirmation_episodes":8,"episode_batches":4,"#,
        r#""confirmation_batches":2,"abstract_s":2.5,"episodes_s":0.0,"#,
        r#""confirmations_s":1.25"#
    );
    let without = serde_json::to_string(&record(None)).expect("json");
    assert_eq!(without, format!("{counts}}}"));
    let with = serde_json::to_string(&record(Some((8, 7, true)))).expect("json");
    assert_eq!(
        with,
        format!(r#"{counts},"champion_episodes":8,"champion_right":7,"champion_confirmed":true}}"#)
    );
    let back: EmbodiedRecord = serde_json::from_str(&with).expect("read back");
    assert_eq!(back, record(Some((8, 7, true))));
    // Episodes run ahead of their stages (a runner wider than them) are written after the
    // batches only when there are some, so a 2-core run's lines are what they were.
    let ahead = serde_json::to_string(&record_ahead(None, 6)).expect("json");
    assert!(
        ahead.contains(r#""confirmation_batches":2,"episodes_ahead_unused":6,"abstract_s""#),
        "{ahead}"
    );
    let back: EmbodiedRecord = serde_json::from_str(&ahead).expect("read back");
    assert_eq!(back.episodes_ahead_unused, 6);
}

#[test]
fn totals_sum_every_line_and_skip_what_is_no_record() {
    let dir =
        std::env::temp_dir().join(format!("neatfield-embodied-record-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("embodied.jsonl");
    let lines = [
        serde_json::to_string(&record(None)).expect("json"),
        "not json".to_string(),
        // A line of an older run, before the share and the confirmations were counted.
        r#"{"generation":4,"genomes":10,"embodied":1,"saved":9,"episodes":40}"#.to_string(),
    ];
    std::fs::write(&path, lines.join("\n")).expect("write");
    let totals = embodied_totals(&path);
    assert_eq!(
        (
            totals.genomes,
            totals.embodied,
            totals.saved,
            totals.beyond_share,
            totals.episodes,
            totals.confirmation_episodes
        ),
        (30, 3, 27, 5, 56, 8)
    );
    assert_eq!(embodied_totals(&dir.join("missing.jsonl")).genomes, 0);
    let _ = std::fs::remove_dir_all(&dir);
}
