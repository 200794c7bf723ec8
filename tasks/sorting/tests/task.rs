//! The sorting task as neatfield runs it: its ports, shipped genome, protocols and scenarios,
//! the scene it furnishes, and a closed-loop episode of its minimal architecture.

use evolution::Genome;
use scenarios::FrameKind;
use sim::fitness::run_scenario;
use sim::Task;
use sorting::{Sorting, LEFT, RIGHT};

fn minimal() -> Genome {
    let (_, text) = Sorting.genomes()[0];
    Genome::from_json_str(text, "sorting-minimal").expect("genome")
}

#[test]
fn the_minimal_architecture_has_the_tasks_ports_and_no_hidden_field() {
    let genome = minimal();
    let names: Vec<&str> = genome
        .interface
        .ports()
        .iter()
        .map(|p| p.name.as_str())
        .collect();
    assert_eq!(names, ["small", "large", "hand", "to-left", "to-right"]);
    assert_eq!(genome.fields.len(), 5, "no hidden field");
    assert_eq!(genome.enabled_count(), 4);
}

#[test]
fn the_minimal_architecture_solves_both_protocols_with_noise_on_three_seeds() {
    let genome = minimal();
    let dnf = controller::DnfSettings::default();
    assert!(dnf.noise);
    for name in ["sorting", "sorting-layouts"] {
        let protocol = Sorting.resolve_protocol(name).expect("protocol");
        for seed in 1..=3 {
            let e = scenarios::evaluate(&genome.architecture(), &protocol, &dnf, seed)
                .expect("evaluation");
            let worst = e.objectives.iter().map(|o| o.score).fold(1.0, f64::min);
            assert!(worst >= 0.9, "{name}, seed {seed}: worst objective {worst}");
        }
    }
}

#[test]
fn the_scene_has_two_containers_that_take_one_kind_each_and_no_joint_carry() {
    let settings = Sorting.default_settings();
    assert!(Sorting.problems(&settings).is_empty());
    let f = Sorting.furnishing(&settings.scene);
    assert_eq!(f.containers.len(), 2);
    assert_eq!(f.container_for(FrameKind::Small), LEFT);
    assert_eq!(f.container_for(FrameKind::Large), RIGHT);
    let (l, r) = (&f.containers[LEFT].settings, &f.containers[RIGHT].settings);
    assert_eq!(l.centre_xy[1], -r.centre_xy[1], "mirrored across y = 0");
    assert!(f.partnered.is_empty());
    // Packing's table is too narrow for the right container.
    let mut narrow = settings.clone();
    narrow.scene.table.y_range = sim::SceneSettings::default().table.y_range;
    assert_eq!(Sorting.problems(&narrow).len(), 1);
    for name in Sorting.scenario_names() {
        assert!(Sorting.scenario(name).is_some(), "{name}");
    }
}

#[test]
fn the_minimal_architecture_sorts_a_mixed_layout_in_closed_loop() {
    let genome = minimal();
    let settings = Sorting.default_settings();
    let scenario = Sorting.scenario("sorting-s2l1").expect("scenario");
    let r = run_scenario(
        &Sorting,
        &genome.architecture(),
        &controller::DnfSettings::default(),
        &scenario,
        &settings,
        1,
    )
    .expect("episode");
    assert!(
        r.outcome.report.failure.is_none(),
        "{:?}",
        r.outcome.report.failure
    );
    assert_eq!(r.judgement.wrong, 0, "{:#?}", r.judgement.responses);
    assert!(Sorting.task_complete(&r.judgement, &r.outcome.record));
    // Every frame in the container that takes its kind.
    for p in &r.outcome.record.packed {
        let kind = r.outcome.record.kinds[p.object];
        assert_eq!(p.container, sorting::container_of(kind), "{p:?}");
    }
}
