//! Bit-for-bit regression: the simulation's activations and outputs, step by step, hashed and
//! compared with the values the reference build (025148f) produced. Any change to the arithmetic
//! of a step (order of additions, a different normal generator, a skipped tap) changes a hash.

// The genome's values are written as stored (f32 widened to f64, 17 digits), bit for bit.
#![allow(clippy::excessive_precision)]

use controller::{
    Architecture, ArchitectureSpec, ConvolutionMethod, CouplingSpec, DnfSettings, Stimulus,
};

#[path = "common/fig5.rs"]
mod fig5;

use fig5::{field, fig5, gauss, hat};

fn two_fields() -> ArchitectureSpec {
    ArchitectureSpec {
        fields: vec![
            field(1, 12.0, -4.0, hat(9.0, 2.0, 6.0, 6.0, -0.05)),
            field(4, 20.0, -5.0, gauss(8.0, 2.5, -0.3)),
        ],
        couplings: vec![CouplingSpec {
            source: 0,
            target: 1,
            kernel: gauss(12.0, 2.0, -0.1),
        }],
    }
}

struct Hash(u64);

impl Hash {
    fn new() -> Self {
        Hash(0xcbf2_9ce4_8422_2325)
    }
    fn word(&mut self, w: u64) {
        for b in w.to_le_bytes() {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn state(&mut self, arch: &Architecture) {
        for f in 0..arch.field_count() {
            for &v in arch.activation(f).iter().chain(arch.output(f)) {
                self.word(v.to_bits() as u64);
            }
        }
    }
}

/// Runs a protocol-like schedule (stimuli added, moved, removed) and hashes every step.
fn schedule(spec: &ArchitectureSpec, settings: DnfSettings, seed: u64, track: bool) -> u64 {
    let mut arch = Architecture::new(spec, settings, seed).expect("architecture");
    let n = settings.size as f64;
    let mut hash = Hash::new();
    let run = |arch: &mut Architecture, hash: &mut Hash, steps: usize| {
        if track {
            let taken = arch.run_until_converged(steps, 1e-2, 25);
            hash.word(taken as u64);
            hash.state(arch);
        } else {
            for _ in 0..steps {
                arch.run(1);
                hash.state(arch);
            }
        }
    };
    let inputs = arch.field_count().min(3);
    let at = |x: f64| x * n / 60.0;
    arch.set_stimuli(0, &[Stimulus::at(at(10.0)), Stimulus::at(at(50.0))])
        .unwrap();
    if inputs > 1 {
        arch.set_stimuli(1, &[Stimulus::at(at(30.0))]).unwrap();
    }
    if inputs > 2 {
        arch.set_stimuli(2, &[Stimulus::at(at(30.0))]).unwrap();
    }
    run(&mut arch, &mut hash, 300);
    let hand = inputs - 1;
    for p in [25.0, 20.0, 15.0, 10.0] {
        arch.set_stimuli(hand, &[Stimulus::at(at(p))]).unwrap();
        run(&mut arch, &mut hash, 60);
    }
    arch.set_stimuli(0, &[Stimulus::at(at(50.0))]).unwrap();
    run(&mut arch, &mut hash, 200);
    arch.set_stimuli(0, &[]).unwrap();
    arch.set_stimuli(hand, &[]).unwrap();
    run(&mut arch, &mut hash, 200);
    arch.reset(seed + 1);
    run(&mut arch, &mut hash, 50);
    hash.0
}

fn settings(size: usize, noise: bool, convolution: ConvolutionMethod) -> DnfSettings {
    DnfSettings {
        size,
        noise,
        convolution,
        ..DnfSettings::default()
    }
}

#[test]
#[ignore = "prints the hashes to record"]
fn print_hashes() {
    for line in hashes() {
        println!("{line:?},");
    }
}

type Line = (&'static str, usize, bool, bool, u64, u64);

fn hashes() -> Vec<Line> {
    let mut lines = Vec::new();
    for (name, spec) in [("fig5", fig5()), ("two", two_fields())] {
        for size in [17, 37, 60, 64, 100] {
            for noise in [true, false] {
                for track in [false, true] {
                    for method in [ConvolutionMethod::Direct, ConvolutionMethod::Fft] {
                        if method == ConvolutionMethod::Fft && (track || size != 60) {
                            continue;
                        }
                        let seeds: &[u64] = if size == 60 && !track {
                            &[0, 1, 7]
                        } else {
                            &[3]
                        };
                        for &seed in seeds {
                            let h = schedule(&spec, settings(size, noise, method), seed, track);
                            let tag = if method == ConvolutionMethod::Fft {
                                "fft"
                            } else {
                                name
                            };
                            let tag: &'static str = match (name, tag) {
                                ("fig5", "fft") => "fig5-fft",
                                ("two", "fft") => "two-fft",
                                (n, _) => n,
                            };
                            lines.push((tag, size, noise, track, seed, h));
                        }
                    }
                }
            }
        }
    }
    lines
}

#[test]
fn every_step_is_bit_identical_to_the_reference_build() {
    let got = hashes();
    assert_eq!(got.len(), EXPECTED.len());
    for (g, e) in got.iter().zip(EXPECTED) {
        assert_eq!(g, e, "got {g:?}, reference build {e:?}");
    }
}

/// Recorded on 025148f (AVX2 path, x86-64).
#[rustfmt::skip]
const EXPECTED: &[Line] = &[
    ("fig5", 17, true, false, 3, 8724789161864072928),
    ("fig5", 17, true, true, 3, 4545864428274194157),
    ("fig5", 17, false, false, 3, 5534820772904452673),
    ("fig5", 17, false, true, 3, 7598671250494940952),
    ("fig5", 37, true, false, 3, 17314764139901391145),
    ("fig5", 37, true, true, 3, 11616359203842931175),
    ("fig5", 37, false, false, 3, 10280173162197199558),
    ("fig5", 37, false, true, 3, 14041239346087740460),
    ("fig5", 60, true, false, 0, 5665648163898880775),
    ("fig5", 60, true, false, 1, 3666544868953570288),
    ("fig5", 60, true, false, 7, 2601944929116286257),
    ("fig5-fft", 60, true, false, 0, 10373012772416266982),
    ("fig5-fft", 60, true, false, 1, 2290363060561937922),
    ("fig5-fft", 60, true, false, 7, 1489902779626094492),
    ("fig5", 60, true, true, 3, 3131831035811666391),
    ("fig5", 60, false, false, 0, 10527233339958493724),
    ("fig5", 60, false, false, 1, 10527233339958493724),
    ("fig5", 60, false, false, 7, 10527233339958493724),
    ("fig5-fft", 60, false, false, 0, 12330930905281570186),
    ("fig5-fft", 60, false, false, 1, 12330930905281570186),
    ("fig5-fft", 60, false, false, 7, 12330930905281570186),
    ("fig5", 60, false, true, 3, 5875727956805566675),
    ("fig5", 64, true, false, 3, 9130886799779230683),
    ("fig5", 64, true, true, 3, 14104223368080761801),
    ("fig5", 64, false, false, 3, 7812037308454837065),
    ("fig5", 64, false, true, 3, 13930103731594327664),
    ("fig5", 100, true, false, 3, 8326853887754630417),
    ("fig5", 100, true, true, 3, 18400523792548959188),
    ("fig5", 100, false, false, 3, 14050438595201782936),
    ("fig5", 100, false, true, 3, 17461453886602703605),
    ("two", 17, true, false, 3, 9641747949927093899),
    ("two", 17, true, true, 3, 1868586448962089235),
    ("two", 17, false, false, 3, 7932028490858977542),
    ("two", 17, false, true, 3, 4961277227635964033),
    ("two", 37, true, false, 3, 3341573046334986808),
    ("two", 37, true, true, 3, 11103040394345286076),
    ("two", 37, false, false, 3, 13943495062058679347),
    ("two", 37, false, true, 3, 3862517526899330994),
    ("two", 60, true, false, 0, 16701682592344758216),
    ("two", 60, true, false, 1, 12881622446478515366),
    ("two", 60, true, false, 7, 9125205662138490586),
    ("two-fft", 60, true, false, 0, 1979628138661158927),
    ("two-fft", 60, true, false, 1, 11185142008888446138),
    ("two-fft", 60, true, false, 7, 3986294824600510534),
    ("two", 60, true, true, 3, 10781925811294581461),
    ("two", 60, false, false, 0, 6878434651656671981),
    ("two", 60, false, false, 1, 6878434651656671981),
    ("two", 60, false, false, 7, 6878434651656671981),
    ("two-fft", 60, false, false, 0, 14546291966209269681),
    ("two-fft", 60, false, false, 1, 14546291966209269681),
    ("two-fft", 60, false, false, 7, 14546291966209269681),
    ("two", 60, false, true, 3, 15595523317426031632),
    ("two", 64, true, false, 3, 13990730328193215761),
    ("two", 64, true, true, 3, 3472085369112441444),
    ("two", 64, false, false, 3, 17407347763395889848),
    ("two", 64, false, true, 3, 16114232918952190190),
    ("two", 100, true, false, 3, 15623590006375650791),
    ("two", 100, true, true, 3, 3880200480316426893),
    ("two", 100, false, false, 3, 3487007911084482491),
    ("two", 100, false, true, 3, 11432477311688134027),
];
