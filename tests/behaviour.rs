//! The deployed genome's known behaviour (docs/method.md, Numerics 8): 500 steps from rest, noise
//! off.

use controller::{Architecture, ConvolutionMethod, DnfSettings, Stimulus};
use evolution::Genome;

fn deployed() -> Genome {
    Genome::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/genomes/paper-fig5.json"
    ))
    .expect("deployed genome")
}

/// Runs 500 steps with stimuli on fields 1 (small), 2 (large), 3 (hand).
fn run(small: &[f64], large: &[f64], hand: &[f64], method: ConvolutionMethod) -> Architecture {
    let settings = DnfSettings {
        noise: false,
        convolution: method,
        ..DnfSettings::default()
    };
    let mut arch =
        Architecture::new(&deployed().architecture(), settings, 0).expect("architecture");
    for (id, positions) in [(1, small), (2, large), (3, hand)] {
        let index = arch.field_index(id).expect("input field");
        let stimuli: Vec<Stimulus> = positions.iter().map(|&p| Stimulus::at(p)).collect();
        arch.set_stimuli(index, &stimuli).expect("stimuli");
    }
    arch.run(500);
    arch
}

fn within(value: f64, expected: f64, rel: f64) -> bool {
    (value - expected).abs() <= rel * expected.abs()
}

fn output_bumps(arch: &Architecture) -> Vec<controller::Bump> {
    arch.bumps(arch.field_index(4).expect("output"))
}

#[test]
fn behaviour_table_of_the_deployed_genome() {
    for method in [ConvolutionMethod::Direct, ConvolutionMethod::Fft] {
        // Hand at one small object: the robot's target is the other one.
        for (hand, target) in [(10.0, 50.0), (50.0, 10.0)] {
            let a = run(&[10.0, 50.0], &[], &[hand], method);
            let b = output_bumps(&a);
            assert_eq!(b.len(), 1, "{method:?} hand {hand}: {b:?}");
            assert_eq!(b[0].centroid, target);
            assert!(
                within(b[0].amplitude, 4.46, 0.02),
                "{method:?} amplitude {}",
                b[0].amplitude
            );
            assert_eq!(b[0].width, 4.0);
        }
        // Large object with the hand on it: cooperative bump at 30.
        let a = run(&[10.0, 50.0], &[30.0], &[30.0], method);
        let b = output_bumps(&a);
        assert_eq!(b.len(), 1, "{b:?}");
        assert_eq!((b[0].centroid, b[0].width), (30.0, 6.0));
        assert!(
            within(b[0].amplitude, 12.1, 0.02),
            "amplitude {}",
            b[0].amplitude
        );
        let inputs: Vec<Vec<controller::Bump>> = (0..3).map(|i| a.bumps(i)).collect();
        assert_eq!(
            inputs[0].iter().map(|b| b.centroid).collect::<Vec<_>>(),
            vec![10.0, 50.0]
        );
        for bump in &inputs[0] {
            assert!(
                within(bump.amplitude, 4.39, 0.02) && bump.width == 4.0,
                "nf1 {bump:?}"
            );
        }
        assert_eq!(inputs[1].len(), 1);
        assert!(
            inputs[1][0].centroid == 30.0 && within(inputs[1][0].amplitude, 3.88, 0.02),
            "nf2 {:?}",
            inputs[1]
        );
        assert_eq!(inputs[2].len(), 1);
        assert!(
            inputs[2][0].centroid == 30.0 && inputs[2][0].width == 8.0,
            "nf3 {:?}",
            inputs[2]
        );
        assert!(
            within(inputs[2][0].amplitude, 5.75, 0.02),
            "nf3 {:?}",
            inputs[2]
        );
        // The only small object left is the hand's: no bump.
        let a = run(&[50.0], &[], &[50.0], method);
        assert!(output_bumps(&a).is_empty());
        let max_u = a.max_activation(a.field_index(4).expect("output"));
        assert!(within(max_u, -3.6, 0.02), "max u {max_u}");
        // No hand: two weak bumps.
        let a = run(&[10.0, 50.0], &[], &[], method);
        let b = output_bumps(&a);
        assert_eq!(
            b.iter().map(|b| b.centroid).collect::<Vec<_>>(),
            vec![10.0, 50.0],
            "{b:?}"
        );
        for bump in &b {
            assert!(within(bump.amplitude, 1.9, 0.02), "weak bump {bump:?}");
        }
    }
}

#[test]
fn direct_and_spectral_convolution_agree() {
    let direct = run(&[10.0, 50.0], &[30.0], &[30.0], ConvolutionMethod::Direct);
    let fft = run(&[10.0, 50.0], &[30.0], &[30.0], ConvolutionMethod::Fft);
    for i in 0..direct.field_count() {
        for (a, b) in direct.activation(i).iter().zip(fft.activation(i)) {
            assert!((a - b).abs() < 1e-4, "field {i}: {a} vs {b}");
        }
    }
}

#[test]
fn same_seed_is_bit_identical_and_seeds_differ() {
    let spec = deployed().architecture();
    let noisy = |seed: u64| {
        let mut arch =
            Architecture::new(&spec, DnfSettings::default(), seed).expect("architecture");
        arch.set_stimuli(0, &[Stimulus::at(10.0), Stimulus::at(50.0)])
            .expect("stimuli");
        arch.run(300);
        (0..arch.field_count())
            .flat_map(|i| arch.activation(i).to_vec())
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(noisy(7), noisy(7));
    assert_ne!(noisy(7), noisy(8));
}
