//! Times the pieces of a step compiled with AVX2 (as the simulation runs them), each the minimum
//! over many short repeats so a shared, busy machine still gives stable figures:
//! `cargo run -p controller --release --example parts [step]`.
// The genome's values are written as stored (f32 widened to f64, 17 digits), bit for bit.
#![allow(clippy::excessive_precision)]

use std::hint::black_box;
use std::time::Instant;

use controller::convolution::{convolve_direct, extend_periodic, extension_len};
use controller::noise::NoiseSource;
use controller::real::padded_len;
use controller::{sigmoid, DnfSettings, Kernel, KernelSpec, Real};

fn min_ns(reps: usize, inner: usize, mut f: impl FnMut()) -> f64 {
    let mut best = f64::MAX;
    for _ in 0..reps {
        let t = Instant::now();
        for _ in 0..inner {
            f();
        }
        best = best.min(t.elapsed().as_nanos() as f64 / inner as f64);
    }
    best
}

#[target_feature(enable = "avx2")]
unsafe fn conv(taps: &[Real], r0: usize, ext: &[Real], n: usize, out: &mut [Real]) {
    convolve_direct(taps, r0, ext, n, out)
}

#[target_feature(enable = "avx2")]
unsafe fn noise(src: &mut NoiseSource, buf: &mut [Real]) {
    src.fill_scaled(buf, 0.01)
}

#[target_feature(enable = "avx2")]
unsafe fn sig(u: &[Real], out: &mut [Real]) {
    sigmoid::apply(u, 5.0, 0.0, out)
}

#[target_feature(enable = "avx2")]
unsafe fn conv_stride(taps: &[Real], ext: &[Real], stride: usize, out: &mut [Real; 64]) {
    let mut acc = [0.0 as Real; 64];
    for (k, &w) in taps.iter().enumerate() {
        let e: &[Real; 64] = ext[k * stride..][..64].try_into().unwrap();
        for j in 0..64 {
            acc[j] += w * e[j];
        }
    }
    for j in 0..64 {
        out[j] += acc[j];
    }
}

fn main() {
    let settings = DnfSettings::default();
    let only_step = std::env::args().any(|a| a == "step");
    let n = settings.size;
    let npad = padded_len(n);
    let f: Vec<Real> = (0..n)
        .map(|i| 1.0 / (1.0 + (i as Real - 30.0).abs()))
        .collect();
    let mut ext = vec![0.0; extension_len(n, npad)];
    extend_periodic(&f, &mut ext);
    for sigma in [2.0, 5.0].into_iter().filter(|_| !only_step) {
        let k = Kernel::new(
            &KernelSpec::Gaussian {
                a: 5.0,
                sigma,
                a_glob: 0.0,
            },
            &settings,
        );
        let mut out = vec![0.0; npad];
        let ns = min_ns(300, 1000, || unsafe {
            conv(k.taps(), k.r0(), black_box(&ext), n, &mut out)
        });
        println!(
            "conv {} taps: {ns:.1} ns, {:.2} ns/tap",
            k.taps().len(),
            ns / k.taps().len() as f64
        );
    }
    if !only_step {
        for stride in [1usize, 8, 16] {
            let taps = vec![0.5 as Real; 51];
            // 32-byte aligned start inside a Vec (f32 Vec is only 4-aligned)
            let big = vec![0.25 as Real; 51 * 16 + 64 + 16];
            let off = (32 - (big.as_ptr() as usize % 32)) / 4 % 8;
            let mut out = [0.0 as Real; 64];
            let ns = min_ns(300, 1000, || unsafe {
                conv_stride(&taps, black_box(&big[off..]), stride, &mut out)
            });
            println!("conv stride {stride}: {:.2} ns/tap", ns / 51.0);
        }
        let mut src = NoiseSource::new(1);
        let mut buf = vec![0.0 as Real; 304];
        let ns = min_ns(300, 1000, || unsafe {
            noise(&mut src, black_box(&mut buf))
        });
        println!("noise 304: {ns:.1} ns");
        let u: Vec<Real> = (0..320).map(|i| -8.0 + (i % 64) as Real * 0.2).collect();
        let mut o = vec![0.0; 320];
        let ns = min_ns(300, 1000, || unsafe { sig(black_box(&u), &mut o) });
        println!("sigmoid 320: {ns:.1} ns");
    }
    let spec = fig5::fig5();
    let mut arch = controller::Architecture::new(&spec, settings, 1).unwrap();
    for f in 0..3 {
        arch.set_stimuli(f, &[controller::Stimulus::at(10.0 + 20.0 * f as f64)])
            .unwrap();
    }
    let ns = min_ns(if only_step { 400 } else { 15 }, 1, || arch.run(3500));
    println!("fig5 step: {:.1} ns", ns / 3500.0);
}

/// The deployed genome's architecture (as in tests/bit_identity.rs).
mod fig5 {
    use controller::{ArchitectureSpec, CouplingSpec, FieldSpec, KernelSpec};

    fn gauss(a: f64, sigma: f64, a_glob: f64) -> KernelSpec {
        KernelSpec::Gaussian { a, sigma, a_glob }
    }

    fn hat(a_exc: f64, sigma_exc: f64, a_inh: f64, sigma_inh: f64, a_glob: f64) -> KernelSpec {
        KernelSpec::MexicanHat {
            a_exc,
            sigma_exc,
            a_inh,
            sigma_inh,
            a_glob,
        }
    }

    fn field(id: u32, tau: f64, h: f64, kernel: KernelSpec) -> FieldSpec {
        FieldSpec {
            id,
            tau,
            h,
            beta: 5.0,
            kernel,
        }
    }

    /// The deployed genome's architecture (scenarios/genomes/paper-fig5.json, values as f32 widened).
    pub fn fig5() -> ArchitectureSpec {
        let c = |source, target, kernel| CouplingSpec {
            source,
            target,
            kernel,
        };
        ArchitectureSpec {
            fields: vec![
                field(
                    1,
                    17.221122369509317,
                    -6.168000221252441,
                    hat(
                        7.367000102996826,
                        1.3849999904632568,
                        5.5,
                        5.1020002365112305,
                        -0.025454558432102203,
                    ),
                ),
                field(
                    2,
                    23.316667525757733,
                    -2.698174664695392,
                    hat(
                        11.45199966430664,
                        2.678999900817871,
                        15.604471206665039,
                        4.584511756896973,
                        -0.04100000113248825,
                    ),
                ),
                field(
                    3,
                    37.13809906128569,
                    -2.4830000400543213,
                    gauss(4.333866596221924, 2.325000047683716, -0.2096288800239563),
                ),
                field(
                    4,
                    20.245204101521633,
                    -6.171999931335449,
                    gauss(9.666000366210938, 2.8340001106262207, -0.4309999942779541),
                ),
                field(
                    5,
                    8.316667525757733,
                    -6.297999858856201,
                    gauss(4.330999851226807, 2.799999952316284, -0.19740784168243408),
                ),
            ],
            couplings: vec![
                c(
                    0,
                    3,
                    gauss(10.8916015625, 2.1589999198913574, -0.15000000149011612),
                ),
                c(2, 3, gauss(-5.300000190734863, 2.4100000858306885, 0.0)),
                c(1, 4, gauss(4.750999927520752, 1.75, 0.0)),
                c(
                    4,
                    3,
                    gauss(25.340999603271484, 1.899999976158142, -0.10000000149011612),
                ),
                c(2, 4, gauss(3.3610000610351563, 2.427999973297119, 0.0)),
            ],
        }
    }
}
