//! Layouts: which window frames lie on the task section and where, as data ("s:10,l:30,s:50")
//! or drawn at random from a seed within the task's rules.

use std::fmt;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The two kinds of window frame (docs/method.md, Task 1): a small one one partner handles, a
/// large one both carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrameKind {
    /// A small frame (40 cm): goes into the small-object input field.
    Small,
    /// A large frame (50 cm): needs both partners; goes into the large-object input field.
    Large,
}

impl FrameKind {
    /// The one-letter code of the layout text.
    pub fn code(self) -> char {
        match self {
            FrameKind::Small => 's',
            FrameKind::Large => 'l',
        }
    }
}

/// One frame of a layout: its kind and its position along the task axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayoutObject {
    /// Small or large.
    #[serde(rename = "type")]
    pub kind: FrameKind,
    /// Position of the frame's centre along the task axis, cm from the section's right edge.
    pub p: f64,
}

/// The rules a layout keeps: the section's extent, how many frames, how far apart.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LayoutRules {
    /// Width of the task section, cm (positions must lie in [0, this]).
    pub section_cm: f64,
    /// Least distance between two frames' centres, cm (frames lie side by side and must not overlap).
    pub min_separation_cm: f64,
    /// Fewest frames of a random layout.
    pub random_min_objects: usize,
    /// Most frames of a random layout.
    pub random_max_objects: usize,
    /// Lowest position of a random frame, cm.
    pub random_min_p: f64,
    /// Highest position of a random frame, cm.
    pub random_max_p: f64,
}

impl Default for LayoutRules {
    fn default() -> Self {
        Self {
            section_cm: 60.0,
            min_separation_cm: 12.0,
            random_min_objects: 1,
            random_max_objects: 4,
            random_min_p: 5.0,
            random_max_p: 55.0,
        }
    }
}

/// A layout problem, naming the item of the text that is wrong.
#[derive(Debug, Clone, Error, PartialEq)]
pub enum LayoutError {
    /// An item is not `kind:position`.
    #[error(
        "layout item {index} `{item}`: expected `s:P` or `l:P` (small or large frame at P cm)"
    )]
    Syntax { index: usize, item: String },
    /// An item's kind is neither small nor large.
    #[error("layout item {index} `{item}`: unknown frame type `{kind}` (use s/small or l/large)")]
    Kind {
        index: usize,
        item: String,
        kind: String,
    },
    /// A position is not a finite number within the section.
    #[error("layout item {index} `{item}`: position must be a number in [0, {section}] cm")]
    Position {
        index: usize,
        item: String,
        section: f64,
    },
    /// Two frames overlap.
    #[error(
        "layout items {first} and {second} are {distance} cm apart; frames need at least {min} cm"
    )]
    TooClose {
        first: usize,
        second: usize,
        distance: f64,
        min: f64,
    },
    /// Two frames fall on one sample of the periodic field (0 cm and 60 cm are one position).
    #[error(
        "layout items {first} and {second} ({a} cm and {b} cm) fall on the same position of the periodic {section} cm field, so the robot could not tell them apart"
    )]
    SameFieldPosition {
        first: usize,
        second: usize,
        a: f64,
        b: f64,
        section: f64,
    },
    /// A layout has no frames.
    #[error("a layout needs at least one frame")]
    Empty,
    /// A layout has more frames than any scene can hold.
    #[error("a layout of {count} frames is more than the limit of {max}")]
    TooMany { count: usize, max: usize },
    /// The random-layout rules cannot be met.
    #[error("layout rules: {0}")]
    Rules(String),
}

/// Frames closer than this the periodic way round fall on one field sample (1 cm each).
pub const SAME_FIELD_POSITION_CM: f64 = 1.0;

/// The most frames a layout may have: the 60 cm section holds 6 frames 12 cm apart, so 100 is
/// room for a section many times as wide, while refusing a layout of thousands (whose
/// separation check alone would take a while) before it is read on.
pub const MAX_LAYOUT_FRAMES: usize = 100;

/// The frames on the table, in the order they are numbered (object k is `objects[k]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Layout {
    /// The frames.
    pub objects: Vec<LayoutObject>,
}

impl Layout {
    /// A layout from its objects, checked against `rules`.
    pub fn new(objects: Vec<LayoutObject>, rules: &LayoutRules) -> Result<Self, LayoutError> {
        let layout = Self { objects };
        layout.validate(rules)?;
        Ok(layout)
    }

    /// Reads `"s:10,l:30,s:50"` (kinds `s`/`small`, `l`/`large`; positions in cm).
    pub fn parse(text: &str, rules: &LayoutRules) -> Result<Self, LayoutError> {
        let count = text.split(',').count();
        if count > MAX_LAYOUT_FRAMES {
            return Err(LayoutError::TooMany {
                count,
                max: MAX_LAYOUT_FRAMES,
            });
        }
        let mut objects = Vec::new();
        for (index, item) in text.split(',').map(str::trim).enumerate() {
            let Some((kind, p)) = item.split_once(':') else {
                return Err(LayoutError::Syntax {
                    index,
                    item: item.to_string(),
                });
            };
            let kind = match kind.trim().to_ascii_lowercase().as_str() {
                "s" | "small" => FrameKind::Small,
                "l" | "large" => FrameKind::Large,
                other => {
                    return Err(LayoutError::Kind {
                        index,
                        item: item.to_string(),
                        kind: other.to_string(),
                    })
                }
            };
            let p = p.trim().parse::<f64>().map_err(|_| LayoutError::Position {
                index,
                item: item.to_string(),
                section: rules.section_cm,
            })?;
            objects.push(LayoutObject { kind, p });
        }
        Self::new(objects, rules)
    }

    /// Checks positions (finite, within the section) and separations.
    pub fn validate(&self, rules: &LayoutRules) -> Result<(), LayoutError> {
        if self.objects.is_empty() {
            return Err(LayoutError::Empty);
        }
        if self.objects.len() > MAX_LAYOUT_FRAMES {
            return Err(LayoutError::TooMany {
                count: self.objects.len(),
                max: MAX_LAYOUT_FRAMES,
            });
        }
        for (index, o) in self.objects.iter().enumerate() {
            if !(o.p.is_finite() && (0.0..=rules.section_cm).contains(&o.p)) {
                return Err(LayoutError::Position {
                    index,
                    item: format!("{}:{}", o.kind.code(), o.p),
                    section: rules.section_cm,
                });
            }
        }
        for (first, a) in self.objects.iter().enumerate() {
            for (second, b) in self.objects.iter().enumerate().skip(first + 1) {
                let distance = (a.p - b.p).abs();
                // The ends of the section are one sample of the field the camera fills.
                let around = (rules.section_cm - distance).abs();
                if around < SAME_FIELD_POSITION_CM && distance >= rules.min_separation_cm {
                    return Err(LayoutError::SameFieldPosition {
                        first,
                        second,
                        a: a.p,
                        b: b.p,
                        section: rules.section_cm,
                    });
                }
                if distance < rules.min_separation_cm {
                    return Err(LayoutError::TooClose {
                        first,
                        second,
                        distance,
                        min: rules.min_separation_cm,
                    });
                }
            }
        }
        Ok(())
    }

    /// A random layout: a count in the rules' range, kinds at random, whole-cm positions in the
    /// random range at least the separation apart, numbered from the lowest position up.
    pub fn random(seed: u64, rules: &LayoutRules) -> Result<Self, LayoutError> {
        let (lo, hi) = (rules.random_min_p, rules.random_max_p);
        let (min_n, max_n) = (rules.random_min_objects.max(1), rules.random_max_objects);
        if min_n > max_n
            || !lo.is_finite()
            || !hi.is_finite()
            || lo > hi
            || lo < 0.0
            || hi > rules.section_cm
        {
            return Err(LayoutError::Rules(format!(
                "random objects {min_n}..={max_n} at [{lo}, {hi}] cm do not fit a {} cm section",
                rules.section_cm
            )));
        }
        // Fit check: the most frames, spaced at the minimum, must fit in the range.
        if (max_n.saturating_sub(1)) as f64 * rules.min_separation_cm > hi - lo {
            return Err(LayoutError::Rules(format!(
                "{max_n} frames {} cm apart do not fit in [{lo}, {hi}] cm",
                rules.min_separation_cm
            )));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = rng.random_range(min_n..=max_n);
        // Draw the free room left after the minimum gaps, then spread it: uniform over valid
        // placements without rejection loops.
        let slack = (hi - lo) - (n - 1) as f64 * rules.min_separation_cm;
        let mut offsets: Vec<f64> = (0..n).map(|_| rng.random::<f64>() * slack).collect();
        offsets.sort_by(f64::total_cmp);
        let objects = offsets
            .iter()
            .enumerate()
            .map(|(i, offset)| {
                let kind = if rng.random_bool(0.5) {
                    FrameKind::Small
                } else {
                    FrameKind::Large
                };
                // Whole centimetres, rounded inward so the separation still holds.
                let p = (lo + offset + i as f64 * rules.min_separation_cm).floor();
                let p = if i == 0 { p.max(lo.ceil()) } else { p };
                LayoutObject { kind, p }
            })
            .collect::<Vec<_>>();
        // Flooring each position by less than 1 cm can narrow a gap: widen from the left if so.
        let mut objects = objects;
        for i in 1..objects.len() {
            let min = objects[i - 1].p + rules.min_separation_cm;
            if objects[i].p < min {
                objects[i].p = min.ceil();
            }
        }
        Self::new(objects, rules)
    }

    /// How many small and how many large frames (the paper's Table 1 configuration).
    pub fn counts(&self) -> (usize, usize) {
        let small = self
            .objects
            .iter()
            .filter(|o| o.kind == FrameKind::Small)
            .count();
        (small, self.objects.len() - small)
    }
}

impl fmt::Display for Layout {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, o) in self.objects.iter().enumerate() {
            if i > 0 {
                f.write_str(",")?;
            }
            write!(f, "{}:{}", o.kind.code(), o.p)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_two_ends_of_the_section_are_one_field_position() {
        let rules = LayoutRules::default();
        let e = Layout::parse("s:0,s:60", &rules).unwrap_err();
        assert!(
            matches!(
                e,
                LayoutError::SameFieldPosition {
                    first: 0,
                    second: 1,
                    ..
                }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("same position"), "{e}");
        // Frames far apart both ways stay valid, as do the random layouts' extremes.
        Layout::parse("s:5,s:55", &rules).unwrap();
        Layout::parse("s:0,l:30", &rules).unwrap();
    }

    #[test]
    fn parses_and_prints_the_layout_text() {
        let rules = LayoutRules::default();
        let layout = Layout::parse("s:10, l:30,small:50", &rules).unwrap();
        assert_eq!(layout.objects.len(), 3);
        assert_eq!(layout.objects[1].kind, FrameKind::Large);
        assert_eq!(layout.to_string(), "s:10,l:30,s:50");
        assert_eq!(layout.counts(), (2, 1));
    }

    #[test]
    fn bad_items_are_named() {
        let rules = LayoutRules::default();
        let e = Layout::parse("s:10,x:30", &rules).unwrap_err().to_string();
        assert!(e.contains("item 1") && e.contains("`x`"), "{e}");
        let e = Layout::parse("s:10,l:NaN", &rules).unwrap_err().to_string();
        assert!(e.contains("item 1"), "{e}");
        let e = Layout::parse("s:70", &rules).unwrap_err().to_string();
        assert!(e.contains("[0, 60]"), "{e}");
        let e = Layout::parse("s:10,l:15", &rules).unwrap_err().to_string();
        assert!(e.contains("items 0 and 1"), "{e}");
        assert!(Layout::parse("s10", &rules).is_err());
        assert!(Layout::parse("", &rules).is_err());
    }

    #[test]
    fn random_layouts_keep_the_rules_and_repeat_by_seed() {
        let rules = LayoutRules::default();
        let mut sizes = [0usize; 5];
        for seed in 0..500 {
            let layout = Layout::random(seed, &rules).unwrap();
            let n = layout.objects.len();
            assert!((1..=4).contains(&n));
            sizes[n] += 1;
            for o in &layout.objects {
                assert!((5.0..=55.0).contains(&o.p), "seed {seed}: {layout}");
            }
            assert_eq!(layout, Layout::random(seed, &rules).unwrap());
        }
        assert!(sizes[1..].iter().all(|&c| c > 50), "{sizes:?}");
        assert_ne!(
            Layout::random(1, &rules).unwrap(),
            Layout::random(2, &rules).unwrap()
        );
    }

    #[test]
    fn impossible_rules_are_refused() {
        let rules = LayoutRules {
            random_max_objects: 6,
            ..LayoutRules::default()
        };
        assert!(matches!(
            Layout::random(0, &rules),
            Err(LayoutError::Rules(_))
        ));
    }
}
