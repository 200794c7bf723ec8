//! The task logic as abstract objectives: phases that show the fields random layouts and a
//! human who reaches for their frames one by one, each checked against the oracle's expectation.
//!
//! The paper's protocol shows every stimulus at three fixed positions. Genomes evolved on it (or
//! on a few more fixed layouts) learn those positions and miss responses elsewhere, and the
//! protocol checks each response only after a long settle, so a robot that lets go of the
//! human's frame too slowly passes it. These phases ask, on layouts drawn by the same rules as
//! the closed-loop episodes, for the oracle's response to every reach, and for the robot's
//! output to clear the human's small frame within the oracle's reaction time.

use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::layout::{FrameKind, Layout, LayoutError, LayoutRules};
use crate::oracle::{expected, Expected};
use crate::protocol::{Action, Check, CheckKind, Phase, Protocol};

/// Which field each stimulus goes on and which field is read (as in the embodied read-out).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ProtocolFields {
    /// Field of the small frames.
    pub small: u32,
    /// Field of the large frames.
    pub large: u32,
    /// Field of the human's hand.
    pub hand: u32,
    /// The robot's action field, read by every check.
    pub output: u32,
}

impl Default for ProtocolFields {
    fn default() -> Self {
        ProtocolFields {
            small: 1,
            large: 2,
            hand: 3,
            output: 4,
        }
    }
}

/// How many random layouts, from which seeds, and how fast the robot must let go.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LayoutProtocolSettings {
    /// Random layouts (each with its own seed: `seed`, `seed + 1`, ...).
    pub layouts: usize,
    /// Seed of the first layout and of the order in which the human takes its frames.
    pub seed: u64,
    /// Euler steps after the hand appears over a small frame by which the output must have left
    /// that frame: the oracle's reaction time (1.0 s) at the control rate (120 Hz), one Euler
    /// step per control cycle.
    pub reaction_steps: usize,
    /// Euler steps each reach settles in all before its response is checked (the paper's 500).
    pub settle_steps: usize,
    /// Field ids.
    pub fields: ProtocolFields,
    /// The rules the layouts are drawn by (those of the closed-loop episodes).
    pub rules: LayoutRules,
}

impl Default for LayoutProtocolSettings {
    fn default() -> Self {
        LayoutProtocolSettings {
            layouts: 24,
            seed: 90_001,
            reaction_steps: 120,
            settle_steps: 500,
            fields: ProtocolFields::default(),
            rules: LayoutRules::default(),
        }
    }
}

/// The check asking for the oracle's response on the output field.
fn response_check(
    name: String,
    kinds: &[FrameKind],
    available: &[bool],
    target: Option<usize>,
    layout: &Layout,
    output: u32,
) -> Check {
    let e = expected(kinds, available, target);
    let at: Vec<f64> = e.allowed.iter().map(|&k| layout.objects[k].p).collect();
    let kind = match e.expected {
        Expected::Cooperative => CheckKind::Bumps,
        Expected::Complementary => CheckKind::OneOf,
        Expected::Inhibition => CheckKind::NoBump,
    };
    Check {
        name,
        kind,
        field: output,
        at,
        amplitude: None,
        width: None,
        within: None,
        weight: 1.0,
    }
}

fn add(name: String, field: u32, at: f64) -> Action {
    Action {
        add: Some(name),
        field: Some(field),
        at: Some(at),
        ..Action::default()
    }
}

fn remove(name: String) -> Action {
    Action {
        remove: Some(name),
        ..Action::default()
    }
}

/// The phases of one layout, labelled `label` (for example "R3"): every stimulus removed and the
/// frames shown with no hand; then, in `order`, the hand appears over each frame (replacing the
/// previous hand, whose frame the human has taken away), with the oracle's response checked
/// after the settle and, over a small frame, the output clear of it after `reaction_steps`.
pub fn layout_phases(
    layout: &Layout,
    label: &str,
    order: &[usize],
    settings: &LayoutProtocolSettings,
) -> Vec<Phase> {
    let f = settings.fields;
    let kinds: Vec<FrameKind> = layout.objects.iter().map(|o| o.kind).collect();
    let mut available = vec![true; kinds.len()];
    let frame = |k: usize| format!("{label} frame {}", k + 1);
    let title = format!("{label} {layout}");
    let mut actions = vec![Action {
        remove_all: Some(true),
        ..Action::default()
    }];
    for (k, o) in layout.objects.iter().enumerate() {
        let field = match o.kind {
            FrameKind::Small => f.small,
            FrameKind::Large => f.large,
        };
        actions.push(add(frame(k), field, o.p));
    }
    // With no hand and small frames about, the oracle lets the robot take any of them, but it
    // need not yet (the human's reach is what it answers; the deployed genome shows two bumps
    // here, which selects nothing): only a table without small frames asks for stillness.
    let idle = response_check(
        format!("{title} no hand"),
        &kinds,
        &available,
        None,
        layout,
        f.output,
    );
    let mut phases = vec![Phase {
        name: format!("{title}: the frames, no hand"),
        actions,
        settle: Some(settings.settle_steps),
        checks: (idle.kind == CheckKind::NoBump)
            .then_some(idle)
            .into_iter()
            .collect(),
    }];
    let mut previous: Option<usize> = None;
    for &j in order {
        let p = layout.objects[j].p;
        let hand = format!("{label} hand {}", j + 1);
        let mut actions = Vec::new();
        if let Some(i) = previous {
            actions.push(remove(format!("{label} hand {}", i + 1)));
            actions.push(remove(frame(i)));
            available[i] = false;
        }
        actions.push(add(hand, f.hand, p));
        let reach = format!("{title} hand at {p}");
        let fast = kinds[j] == FrameKind::Small && settings.reaction_steps < settings.settle_steps;
        if fast {
            phases.push(Phase {
                name: format!("{reach}: the robot lets go of it in time"),
                actions: std::mem::take(&mut actions),
                settle: Some(settings.reaction_steps),
                checks: vec![Check {
                    name: format!("{reach} let go"),
                    kind: CheckKind::NoBumpAt,
                    field: f.output,
                    at: vec![p],
                    amplitude: None,
                    width: None,
                    within: None,
                    weight: 1.0,
                }],
            });
        }
        let rest = if fast {
            settings.settle_steps - settings.reaction_steps
        } else {
            settings.settle_steps
        };
        phases.push(Phase {
            name: format!("{reach}: the oracle's response"),
            actions,
            settle: Some(rest),
            checks: vec![response_check(
                reach,
                &kinds,
                &available,
                Some(j),
                layout,
                f.output,
            )],
        });
        previous = Some(j);
    }
    phases
}

/// `base` followed by the phases of `settings.layouts` random layouts, each with the human taking
/// its frames in a random order; named `name`.
pub fn with_random_layouts(
    base: &Protocol,
    name: &str,
    description: &str,
    settings: &LayoutProtocolSettings,
) -> Result<Protocol, LayoutError> {
    let mut protocol = base.clone();
    protocol.name = name.to_string();
    protocol.description = description.to_string();
    for i in 0..settings.layouts {
        let seed = settings.seed + i as u64;
        let layout = Layout::random(seed, &settings.rules)?;
        let mut order: Vec<usize> = (0..layout.objects.len()).collect();
        order.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
        protocol.phases.extend(layout_phases(
            &layout,
            &format!("R{}", i + 1),
            &order,
            settings,
        ));
    }
    Ok(protocol)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rules() -> LayoutRules {
        LayoutRules::default()
    }

    #[test]
    fn phases_ask_the_oracle_for_every_reach() {
        let layout = Layout::parse("s:10,l:30,s:50", &rules()).expect("layout");
        let settings = LayoutProtocolSettings::default();
        let phases = layout_phases(&layout, "R1", &[1, 0, 2], &settings);
        let checks: Vec<(&str, CheckKind, Vec<f64>)> = phases
            .iter()
            .flat_map(|p| p.checks.iter())
            .map(|c| (c.name.as_str(), c.kind, c.at.clone()))
            .collect();
        assert_eq!(
            checks,
            vec![
                // Small frames on the table and no hand: the robot may take one or wait.
                ("R1 s:10,l:30,s:50 hand at 30", CheckKind::Bumps, vec![30.0]),
                (
                    "R1 s:10,l:30,s:50 hand at 10 let go",
                    CheckKind::NoBumpAt,
                    vec![10.0]
                ),
                ("R1 s:10,l:30,s:50 hand at 10", CheckKind::OneOf, vec![50.0]),
                (
                    "R1 s:10,l:30,s:50 hand at 50 let go",
                    CheckKind::NoBumpAt,
                    vec![50.0]
                ),
                // 10 has gone with the human: 50 is the last small frame.
                ("R1 s:10,l:30,s:50 hand at 50", CheckKind::NoBump, vec![]),
            ]
        );
        // The let-go check comes after the reaction time, the response after the full settle.
        let settles: Vec<usize> = phases.iter().map(|p| p.settle.unwrap_or(0)).collect();
        assert_eq!(settles, vec![500, 500, 120, 380, 120, 380]);
        // Each reach replaces the previous hand and takes its frame off the table.
        let removed: Vec<&str> = phases[4]
            .actions
            .iter()
            .filter_map(|a| a.remove.as_deref())
            .collect();
        assert_eq!(removed, vec!["R1 hand 1", "R1 frame 1"]);
    }

    #[test]
    fn a_table_without_small_frames_asks_for_stillness() {
        let layout = Layout::parse("l:20,l:40", &rules()).expect("layout");
        let phases = layout_phases(&layout, "R2", &[0, 1], &LayoutProtocolSettings::default());
        assert_eq!(phases[0].checks[0].kind, CheckKind::NoBump);
        assert!(phases
            .iter()
            .all(|p| p.checks.iter().all(|c| c.kind != CheckKind::NoBumpAt)));
    }

    #[test]
    fn random_layouts_are_valid_and_reproducible() {
        let base = Protocol::builtin("paper").expect("paper");
        let settings = LayoutProtocolSettings {
            layouts: 12,
            ..LayoutProtocolSettings::default()
        };
        let a = with_random_layouts(&base, "x", "", &settings).expect("protocol");
        let b = with_random_layouts(&base, "x", "", &settings).expect("protocol");
        assert_eq!(a, b);
        assert!(a.problems().is_empty(), "{:?}", a.problems());
        assert_eq!(a.phases[..base.phases.len()], base.phases[..]);
        let other = with_random_layouts(
            &base,
            "x",
            "",
            &LayoutProtocolSettings {
                seed: 7,
                ..settings.clone()
            },
        )
        .expect("protocol");
        assert_ne!(a.objective_names(), other.objective_names());
        // Every layout starts from a cleared table.
        let starts = a
            .phases
            .iter()
            .filter(|p| {
                p.actions
                    .first()
                    .is_some_and(|x| x.remove_all == Some(true))
            })
            .count();
        assert_eq!(starts, 12);
    }

    #[test]
    fn the_built_in_protocol_is_valid() {
        let p = Protocol::builtin(crate::protocol::ORACLE_LAYOUTS_PROTOCOL).expect("built in");
        let names = p.objective_names();
        assert_eq!(
            names[..28],
            Protocol::builtin("paper-layouts")
                .expect("base")
                .objective_names()[..]
        );
        assert!(names.len() > 28 + LayoutProtocolSettings::default().layouts);
    }
}
