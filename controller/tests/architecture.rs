//! Whole-architecture stepping: grid sizes, the two convolution methods, the first step, rest.

use controller::{
    Architecture, ArchitectureSpec, ConvolutionMethod, CouplingSpec, DnfSettings, FieldSpec,
    KernelSpec, Stimulus,
};

fn two_fields() -> ArchitectureSpec {
    let gauss = |a, sigma, a_glob| KernelSpec::Gaussian { a, sigma, a_glob };
    ArchitectureSpec {
        fields: vec![
            FieldSpec {
                id: 1,
                tau: 12.0,
                h: -4.0,
                beta: 5.0,
                kernel: KernelSpec::MexicanHat {
                    a_exc: 9.0,
                    sigma_exc: 2.0,
                    a_inh: 6.0,
                    sigma_inh: 6.0,
                    a_glob: -0.05,
                },
            },
            FieldSpec {
                id: 4,
                tau: 20.0,
                h: -5.0,
                beta: 5.0,
                kernel: gauss(8.0, 2.5, -0.3),
            },
        ],
        couplings: vec![CouplingSpec {
            source: 0,
            target: 1,
            kernel: gauss(12.0, 2.0, -0.1),
        }],
    }
}

fn run(size: usize, method: ConvolutionMethod, steps: usize) -> Architecture {
    let settings = DnfSettings {
        size,
        noise: false,
        convolution: method,
        ..DnfSettings::default()
    };
    let mut arch = Architecture::new(&two_fields(), settings, 0).expect("architecture");
    arch.set_stimuli(0, &[Stimulus::at(3.0), Stimulus::at(size as f64 * 0.6)])
        .expect("stimuli");
    arch.run(steps);
    arch
}

#[test]
fn direct_and_spectral_agree_on_every_grid_size() {
    for size in [17, 37, 60, 64, 100] {
        let a = run(size, ConvolutionMethod::Direct, 300);
        let b = run(size, ConvolutionMethod::Fft, 300);
        assert!(
            !a.bumps(0).is_empty(),
            "size {size}: the stimulated field must be active"
        );
        for f in 0..2 {
            assert_eq!(a.activation(f).len(), size);
            for (i, (x, y)) in a.activation(f).iter().zip(b.activation(f)).enumerate() {
                assert!(
                    (x - y).abs() < 1e-3,
                    "size {size} field {f} sample {i}: {x} vs {y}"
                );
            }
        }
    }
}

#[test]
fn first_step_sees_no_kernel_input() {
    // From rest, step 1 is u = h + dt / tau * S: kernels and noise contribute only from step 2.
    let settings = DnfSettings {
        noise: true,
        ..DnfSettings::default()
    };
    let mut arch = Architecture::new(&two_fields(), settings, 3).expect("architecture");
    arch.set_stimuli(0, &[Stimulus::at(30.0)]).expect("stimuli");
    arch.run(1);
    let s = 6.0f64;
    let u = arch.activation(0)[29] as f64;
    assert!(
        (u - (-4.0 + 5.0 / 12.0 * s)).abs() < 1e-5,
        "u at the stimulus after one step: {u}"
    );
    assert!(
        arch.activation(1).iter().all(|&v| v == -5.0),
        "the output field stays exactly at rest"
    );
}

#[test]
fn a_field_without_input_stays_at_rest_without_noise() {
    let mut arch = run(60, ConvolutionMethod::Direct, 0);
    arch.set_stimuli(0, &[]).expect("no stimuli");
    arch.run(200);
    for f in 0..2 {
        let h = arch.resting_level(f);
        assert!(
            arch.activation(f)
                .iter()
                .all(|&v| (v as f64 - h).abs() < 1e-4),
            "field {f} drifted"
        );
    }
}

#[test]
fn bad_parameters_are_errors() {
    let mut spec = two_fields();
    spec.fields[0].tau = 0.0;
    assert!(Architecture::new(&spec, DnfSettings::default(), 0).is_err());
    let mut spec = two_fields();
    spec.couplings[0].target = 7;
    assert!(Architecture::new(&spec, DnfSettings::default(), 0).is_err());
    let settings = DnfSettings {
        dt: f64::NAN,
        ..DnfSettings::default()
    };
    assert!(Architecture::new(&two_fields(), settings, 0).is_err());
    let mut arch =
        Architecture::new(&two_fields(), DnfSettings::default(), 0).expect("architecture");
    assert!(arch
        .set_stimuli(
            0,
            &[Stimulus {
                position: f64::NAN,
                amplitude: 6.0,
                sigma: 3.0
            }]
        )
        .is_err());
    assert!(arch.set_stimuli(5, &[]).is_err());
}

#[test]
fn stimuli_placed_by_field_id_are_refused_whole_outside_a_field_or_on_a_missing_one() {
    let mut arch =
        Architecture::new(&two_fields(), DnfSettings::default(), 0).expect("architecture");
    let ids = arch.field_ids().to_vec();
    let at = |field: u32, position: f64| controller::FieldStimulus {
        field,
        stimulus: Stimulus::at(position),
    };
    arch.place_stimuli(&[at(ids[0], 10.0), at(ids[0], 40.0), at(ids[1], 20.0)])
        .expect("placed");
    assert_eq!(arch.stimuli(0).len(), 2);
    assert_eq!(arch.stimuli(1).len(), 1);
    let extent = arch.settings().period();
    for bad in [at(ids[1], extent + 5.0), at(999, 10.0)] {
        let e = arch
            .place_stimuli(&[at(ids[0], 30.0), bad])
            .expect_err("refused");
        assert!(e.to_string().contains("stimulus"), "{e}");
        // Nothing was replaced: the first field keeps its two stimuli.
        assert_eq!(arch.stimuli(0).len(), 2, "{e}");
    }
}
