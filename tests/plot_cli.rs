//! `neatfield plot` and `simulate --plot` from the command line, read back from the SVG they
//! write: the shipped embodied run's objectives drawn as bars of their values with readable
//! names, every figure's axes and legend labelled, a run of one species and an experiment
//! without successes said in words, an experiment's champion in the paper's four situations,
//! whole-number ticks without repeats, no text cut off.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::neatfield;

/// The fill of a met objective's bar (`fitness::MET`, 40 140 60).
const MET: &str = "#288C3C";
/// The fill of a missed objective's bar (`fitness::MISSED`, 200 50 40).
const MISSED: &str = "#C83228";
/// Objective names are drawn at 14 px: two rows closer than this overlap.
const NAME_ROW_PX: f64 = 14.0;
/// An underestimate of a character's width in the SVG's font, in em (so that a text found
/// running off the figure surely does).
const CHAR_EM: f64 = 0.45;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("neatfield-plot-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

fn path(p: &Path) -> &str {
    p.to_str().expect("path")
}

fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "stdout:\n{}\nstderr:\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// One SVG element's attributes, and its text for a `<text>`.
#[derive(Debug)]
struct Element {
    attrs: BTreeMap<String, String>,
    text: String,
}

impl Element {
    fn num(&self, key: &str) -> f64 {
        self.attrs
            .get(key)
            .and_then(|v| v.trim_end_matches("px").parse().ok())
            .unwrap_or_else(|| panic!("no number `{key}` in {self:?}"))
    }
}

/// The SVG's `tag` elements (`text` or `rect`), in order.
fn elements(svg: &str, tag: &str) -> Vec<Element> {
    let open = format!("<{tag} ");
    let mut found = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find(&open) {
        rest = &rest[start + open.len()..];
        let end = rest.find('>').expect("tag closed");
        let head = &rest[..end];
        let mut attrs = BTreeMap::new();
        for part in head.split("\" ") {
            if let Some((k, v)) = part.split_once("=\"") {
                attrs.insert(
                    k.trim().to_string(),
                    v.trim_end_matches(['"', '/']).to_string(),
                );
            }
        }
        let text = if tag == "text" {
            let body = &rest[end + 1..];
            let close = body.find("</text>").expect("text closed");
            unescape(body[..close].trim())
        } else {
            String::new()
        };
        found.push(Element { attrs, text });
        rest = &rest[end..];
    }
    found
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// A figure: its PNG (the magic number and pixel size checked against its SVG) and its SVG.
struct Drawn {
    name: String,
    width: f64,
    texts: Vec<Element>,
    rects: Vec<Element>,
}

fn png_size(file: &Path) -> (u32, u32) {
    let bytes = std::fs::read(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{} is no PNG",
        file.display()
    );
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
    (be(16), be(20))
}

fn svg(file: &Path) -> Drawn {
    let text = std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    let root = elements(&text, "svg")
        .into_iter()
        .next()
        .expect("an <svg> root");
    Drawn {
        name: file.display().to_string(),
        width: root.num("width"),
        texts: elements(&text, "text"),
        rects: elements(&text, "rect"),
    }
}

/// `dir/stem.png` and `dir/stem.svg`, the same size, the SVG read.
fn figure(dir: &Path, stem: &str) -> Drawn {
    let drawn = svg(&dir.join(format!("{stem}.svg")));
    let root = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).expect("svg");
    let root = elements(&root, "svg").into_iter().next().expect("root");
    assert_eq!(
        png_size(&dir.join(format!("{stem}.png"))),
        (root.num("width") as u32, root.num("height") as u32),
        "{stem}.png and {stem}.svg differ in size"
    );
    drawn
}

impl Drawn {
    fn has(&self, needle: &str) -> bool {
        self.texts.iter().any(|t| t.text.contains(needle))
    }

    fn assert_has(&self, needles: &[&str]) {
        for needle in needles {
            assert!(
                self.has(needle),
                "`{needle}` is not a text of {}: {:?}",
                self.name,
                self.texts.iter().map(|t| &t.text).collect::<Vec<_>>()
            );
        }
    }

    /// No whole-number label appears twice on one line (the ticks of a horizontal axis).
    fn assert_whole_ticks_unique(&self) {
        let mut rows: BTreeMap<String, Vec<&str>> = BTreeMap::new();
        for t in &self.texts {
            if !t.text.is_empty() && t.text.chars().all(|c| c.is_ascii_digit() || c == '-') {
                rows.entry(t.attrs["y"].clone()).or_default().push(&t.text);
            }
        }
        for (y, labels) in rows {
            let unique: BTreeSet<&&str> = labels.iter().collect();
            assert_eq!(
                unique.len(),
                labels.len(),
                "{}: repeated tick labels at y {y}: {labels:?}",
                self.name
            );
        }
    }

    /// No text runs off the figure's left or right edge.
    fn assert_nothing_cut_off(&self) {
        for t in &self.texts {
            let x = t.num("x");
            let size = t.num("font-size");
            if t.attrs.contains_key("transform") {
                continue; // rotated axis names run vertically
            }
            let w = t.text.chars().count() as f64 * size * CHAR_EM;
            let (l, r) = match t.attrs.get("text-anchor").map(String::as_str) {
                Some("middle") => (x - w / 2.0, x + w / 2.0),
                Some("end") => (x - w, x),
                _ => (x, x + w),
            };
            assert!(
                l >= 0.0 && r <= self.width,
                "{}: `{}` runs off the figure ({l:.0} to {r:.0} of {})",
                self.name,
                t.text,
                self.width
            );
        }
    }

    /// The bars of the objectives: the rectangles of a bar colour that start where the score
    /// axis does (the legend's swatches start elsewhere), whatever their width.
    fn bars(&self) -> Vec<&Element> {
        let coloured: Vec<&Element> = self
            .rects
            .iter()
            .filter(|r| {
                let fill = r.attrs.get("fill").map(String::as_str);
                fill == Some(MET) || fill == Some(MISSED)
            })
            .collect();
        let mut starts: BTreeMap<&str, usize> = BTreeMap::new();
        for r in &coloured {
            *starts.entry(r.attrs["x"].as_str()).or_default() += 1;
        }
        let Some((axis, _)) = starts.iter().max_by_key(|(_, &n)| n) else {
            return Vec::new();
        };
        coloured
            .into_iter()
            .filter(|r| r.attrs["x"] == *axis)
            .collect()
    }
}

#[test]
fn the_shipped_embodied_run_draws_its_thirty_objectives_as_named_bars() {
    let dir = scratch("embodied");
    let run = common::shipped_embodied_run(&dir);
    let printed = ok(&neatfield(&["plot", path(&run)]));
    assert_eq!(printed.lines().count(), 4, "{printed}");
    let fitness = figure(&run, "fitness");
    // 30 objectives (28 of the protocol, then the embodied two), each a bar of its value: the
    // old figure drew them 0 px wide.
    let bars = fitness.bars();
    assert_eq!(bars.len(), 30, "{:?}", bars);
    let full = bars.iter().map(|b| b.num("width")).fold(0.0, f64::max);
    for b in &bars {
        assert!(
            b.num("width") > 0.9 * full,
            "every objective is above 0.9: {b:?}"
        );
    }
    fitness.assert_has(&[
        "L1 f1  small objects: bumps at 10 and 50 (cooperative)",
        "L4 f7  robot action: no bump (inhibition)",
        "embodied  mean episode score",
        "episodes_right",
        "threshold 0.90",
        "success threshold 0.90 (every objective)",
        "at least 0.90: met",
        "below 0.90: missed",
        "best of the generation",
        "mean of the generation",
        "1: above it, the genome ran episodes",
        "score (0 to 1)",
        "generation",
        "0.94",
    ]);
    // The names, one row each, never over one another.
    let mut rows: Vec<f64> = fitness
        .texts
        .iter()
        .filter(|t| {
            let first = t.text.split_whitespace().next().unwrap_or("");
            (first.starts_with('L') && first.len() == 2)
                || first == "embodied"
                || first == "episodes_right"
        })
        .map(|t| t.num("y"))
        .collect();
    assert_eq!(rows.len(), 30);
    rows.sort_by(f64::total_cmp);
    let closest = rows
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::MAX, f64::min);
    assert!(closest >= NAME_ROW_PX, "names {closest} px apart");
    fitness.assert_whole_ticks_unique();
    fitness.assert_nothing_cut_off();
    let species = figure(&run, "species");
    species.assert_has(&[
        "species 1",
        "61 species in all",
        "genomes per species (stacked)",
        "generation",
    ]);
    species.assert_whole_ticks_unique();
    species.assert_nothing_cut_off();
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_small_run_and_experiment_label_every_figure() {
    let dir = scratch("small");
    let run = dir.join("run");
    ok(&neatfield(&[
        "evolve",
        "--seed",
        "3",
        "--generations",
        "3",
        "--population",
        "50",
        "--out",
        path(&run),
    ]));
    ok(&neatfield(&["plot", path(&run)]));
    let fitness = figure(&run, "fitness");
    // The paper's seven objectives, each with what it asks for, from the run's protocol.
    fitness.assert_has(&[
        "f1  small objects: bumps at 10 and 50 (cooperative)",
        "f2  large objects: bump at 30 (cooperative)",
        "f3  human hand: bump at 30 (cooperative)",
        "f4  robot action: bump at 30 (cooperative)",
        "f5  robot action: bump at 50 (complementary)",
        "f6  robot action: bump at 10 (complementary)",
        "f7  robot action: no bump (inhibition)",
        "threshold 0.90",
        "best of the generation",
        "total fitness (weighted mean of the objectives)",
    ]);
    assert!(
        !fitness.has("ran episodes"),
        "an abstract run has no episodes"
    );
    assert_eq!(fitness.bars().len(), 7);
    fitness.assert_whole_ticks_unique();
    fitness.assert_nothing_cut_off();
    let species = figure(&run, "species");
    let ids: BTreeSet<u64> = std::fs::read_to_string(run.join("species.jsonl"))
        .expect("species.jsonl")
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).expect("a JSON line");
            v["id"].as_u64().expect("species id")
        })
        .collect();
    if ids.len() == 1 {
        species.assert_has(&["1 species throughout", "every genome"]);
    } else {
        species.assert_has(&[format!("{} species in all", ids.len()).as_str()]);
    }
    species.assert_whole_ticks_unique();
    species.assert_nothing_cut_off();

    let experiment = dir.join("experiment");
    ok(&neatfield(&[
        "experiment",
        "--runs",
        "2",
        "--generations",
        "3",
        "--population",
        "50",
        "--out",
        path(&experiment),
        "--quiet",
    ]));
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(experiment.join("summary.json")).expect("summary.json"),
    )
    .expect("summary.json is JSON");
    let successes = summary["successes"]["ours"]["count"]
        .as_u64()
        .expect("successes.ours.count");
    let generations = figure(&experiment, "generations");
    generations.assert_has(&["generations to success", "runs"]);
    generations.assert_whole_ticks_unique();
    generations.assert_nothing_cut_off();
    let topology = figure(&experiment, "topology");
    topology.assert_has(&[
        "enabled couplings of the champion (count)",
        "hidden fields of the champion (count)",
        "the minimal architecture: 1 hidden field, 5 couplings",
        "champions with this topology",
    ]);
    topology.assert_nothing_cut_off();
    // Three generations of 50 rarely succeed; when none does, both figures say so.
    if successes == 0 {
        generations.assert_has(&["no successful runs: none of the 2 runs met the stop rule"]);
        topology.assert_has(&["no successful runs"]);
    } else {
        generations.assert_has(&["mean ", "median "]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn simulate_plot_has_a_legend_and_keeps_its_tick_labels() {
    let dir = scratch("simulate");
    let svg_file = dir.join("fields.svg");
    let png_file = dir.join("fields.png");
    for file in [&svg_file, &png_file] {
        ok(&neatfield(&[
            "simulate",
            "--genome",
            "paper-fig5",
            "--stimulus",
            "1:10",
            "--stimulus",
            "3:30",
            "--steps",
            "100",
            "--plot",
            path(file),
        ]));
    }
    let drawn = svg(&svg_file);
    let root = std::fs::read_to_string(&svg_file).expect("svg");
    let root = elements(&root, "svg").into_iter().next().expect("root");
    // paper-fig5 has five fields: a header and five panels.
    assert_eq!(
        png_size(&png_file),
        (root.num("width") as u32, root.num("height") as u32)
    );
    drawn.assert_has(&[
        "Fields of paper-fig5 after 100 steps from rest (seed 0)",
        "activation u(x)",
        "u = 0: bump threshold",
        "resting level h",
        "bump width (where u is above 0)",
        "bump peak (at its centre)",
        "position along the task section (cm)",
        "nf4: output: robot action",
        "60",
    ]);
    drawn.assert_whole_ticks_unique();
    drawn.assert_nothing_cut_off();
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_total_rule_run_draws_its_threshold_on_the_total() {
    let dir = scratch("total");
    let run = dir.join("run");
    ok(&neatfield(&[
        "evolve",
        "--config",
        "authors-code",
        "--seed",
        "3",
        "--generations",
        "2",
        "--population",
        "50",
        "--out",
        path(&run),
    ]));
    ok(&neatfield(&["plot", path(&run)]));
    let fitness = figure(&run, "fitness");
    // The authors' code succeeds on the total, so the threshold is drawn on the total's curves
    // and the bars' line says it is not asked of each objective.
    fitness.assert_has(&[
        "success threshold 0.90 (the total)",
        "threshold 0.90 (the run's rule asks it of the total)",
        "small objects at rest",
    ]);
    assert!(!fitness.has("(every objective)"));
    // Its protocol names objectives in words already: they are not explained again.
    assert!(
        !fitness.has("small objects at rest  "),
        "a descriptive name gets no meaning beside it"
    );
    assert_eq!(fitness.bars().len(), 16);
    fitness.assert_whole_ticks_unique();
    fitness.assert_nothing_cut_off();
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_experiment_draws_its_champions_fields_in_the_papers_four_situations() {
    let dir = scratch("situations");
    let experiment = dir.join("experiment");
    ok(&neatfield(&[
        "experiment",
        "--runs",
        "1",
        "--generations",
        "2",
        "--population",
        "30",
        "--compact",
        "--out",
        path(&experiment),
        "--quiet",
    ]));
    for ext in ["png", "svg"] {
        std::fs::remove_file(experiment.join(format!("fields.{ext}")))
            .expect("drawn by experiment");
    }
    let printed = ok(&neatfield(&["plot", path(&experiment)]));
    for ext in ["png", "svg"] {
        let file = experiment.join(format!("fields.{ext}"));
        assert!(printed.contains(path(&file)), "{printed}");
        let bytes = std::fs::metadata(&file).expect("fields figure").len();
        assert!(
            bytes > 20_000,
            "{} is nearly empty ({bytes} bytes)",
            file.display()
        );
    }
    let fields = figure(&experiment, "fields");
    // The situations are the paper protocol's phases: cooperative, two complementary,
    // inhibition, each a column named in full (its name may wrap over two lines).
    let protocol = scenarios::Protocol::builtin("paper").expect("the paper's protocol");
    let phases: Vec<&str> = protocol.phases.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(phases.len(), 4, "{phases:?}");
    assert!(phases[0].starts_with("cooperative"), "{phases:?}");
    assert!(phases[1].starts_with("complementary") && phases[2].starts_with("complementary"));
    assert!(phases[3].starts_with("inhibition"), "{phases:?}");
    let texts = fields
        .texts
        .iter()
        .map(|t| t.text.as_str())
        .collect::<Vec<_>>()
        .join(" ");
    for (i, phase) in phases.iter().enumerate() {
        let name = format!("{}. {phase}", i + 1);
        assert!(texts.contains(&name), "`{name}` is not in {texts}");
    }
    fields.assert_has(&[
        "Fields of the champion of run-000 at the end of the 4 situations of the paper's protocol (noise seed ",
        "the one it was scored with)",
        "activation u(x)",
        "stimulus position",
        "position along the task section (cm)",
        "f4 ",
        "f7 ",
    ]);
    // Every field of the champion, named by its role, once in each situation.
    let champion: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(experiment.join("run-000/champion.json")).expect("champion"),
    )
    .expect("champion.json is JSON");
    let ids: Vec<u64> = champion["fields"]
        .as_array()
        .expect("fields")
        .iter()
        .map(|f| f["id"].as_u64().expect("field id"))
        .collect();
    assert!(ids.len() >= 4, "{ids:?}");
    for id in ids {
        let caption = format!("nf{id}: ");
        let count = fields
            .texts
            .iter()
            .filter(|t| t.text.starts_with(&caption))
            .count();
        assert_eq!(
            count, 4,
            "field {id} is drawn {count} times, not once a situation"
        );
    }
    for role in [
        "nf1: input: small objects",
        "nf2: input: large objects",
        "nf3: input: human hand",
        "nf4: output: robot action",
    ] {
        fields.assert_has(&[role]);
    }
    fields.assert_nothing_cut_off();
    // A run without a champion yet says so rather than fail the experiment's figures.
    std::fs::remove_file(experiment.join("run-000/champion.json")).expect("champion.json");
    ok(&neatfield(&["plot", path(&experiment)]));
    figure(&experiment, "fields").assert_has(&["no champion yet: run-000 has no champion.json"]);
    let _ = std::fs::remove_dir_all(&dir);
}
