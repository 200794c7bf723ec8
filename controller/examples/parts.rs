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

/// The deployed genome's architecture, shared with tests/bit_identity.rs.
#[path = "../tests/common/fig5.rs"]
mod fig5;
