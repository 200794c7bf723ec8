//! The pieces of one Euler step: convolution per kernel width, noise, sigmoid output.

use controller::convolution::{
    convolve_direct, extend_periodic, extension_len, SpectralConvolution,
};
use controller::noise::NoiseSource;
use controller::real::padded_len;
use controller::{sigmoid, DnfSettings, Kernel, KernelSpec, Real};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

fn field(n: usize) -> Vec<Real> {
    (0..n)
        .map(|i| {
            sigmoid::sigmoid(
                -6.0 + 8.0 * (-(((i as Real) - 30.0) / 4.0).powi(2)).exp(),
                5.0,
                0.0,
            )
        })
        .collect()
}

fn convolution(c: &mut Criterion) {
    let settings = DnfSettings::default();
    let n = settings.size;
    let npad = padded_len(n);
    let f = field(n);
    let mut ext = vec![0.0; extension_len(n, npad)];
    extend_periodic(&f, &mut ext);
    let mut group = c.benchmark_group("convolution");
    for sigma in [1.0, 2.0, 3.0, 5.0, 10.0] {
        let kernel = Kernel::new(
            &KernelSpec::Gaussian {
                a: 5.0,
                sigma,
                a_glob: -0.1,
            },
            &settings,
        );
        group.throughput(Throughput::Elements((kernel.taps().len() * n) as u64));
        group.bench_with_input(
            BenchmarkId::new(
                "direct",
                format!("sigma {sigma} ({} taps)", kernel.taps().len()),
            ),
            &kernel,
            |b, k| {
                let mut out = vec![0.0; npad];
                b.iter(|| {
                    convolve_direct(k.taps(), k.r0(), std::hint::black_box(&ext), n, &mut out)
                });
            },
        );
    }
    // Spectral: five fields and ten kernels (the deployed genome's shape) per call.
    let kernels: Vec<(Vec<Real>, usize, usize)> = (0..10)
        .map(|k| {
            let kernel = Kernel::new(
                &KernelSpec::Gaussian {
                    a: 5.0,
                    sigma: 1.5 + 0.3 * k as f64,
                    a_glob: 0.0,
                },
                &settings,
            )
            .circular(n);
            (kernel, k % 5, (k * 3) % 5)
        })
        .collect();
    let outputs: Vec<Real> = (0..5)
        .flat_map(|_| {
            let mut v = f.clone();
            v.resize(npad, 0.0);
            v
        })
        .collect();
    group.throughput(Throughput::Elements(10));
    group.bench_function("fft: 5 fields, 10 kernels", |b| {
        let mut spectral = SpectralConvolution::new(n, 5, &kernels);
        let mut inputs = vec![0.0; 5 * npad];
        b.iter(|| spectral.convolve(std::hint::black_box(&outputs), &mut inputs, npad));
    });
    group.finish();
}

fn noise(c: &mut Criterion) {
    let mut group = c.benchmark_group("noise");
    group.throughput(Throughput::Elements(304));
    group.bench_function("box-muller x8 (ours), 304 samples", |b| {
        let mut src = NoiseSource::new(1);
        let mut buf = vec![0.0 as Real; 304];
        b.iter(|| src.fill_scaled(&mut buf, 0.01));
    });
    group.bench_function("rand_distr ziggurat on ChaCha8, 304 samples", |b| {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut buf = vec![0.0f32; 304];
        b.iter(|| {
            buf.iter_mut().for_each(|v| {
                *v = 0.01 * <StandardNormal as Distribution<f32>>::sample(&StandardNormal, &mut rng)
            })
        });
    });
    group.finish();
}

fn output(c: &mut Criterion) {
    let u: Vec<Real> = (0..320).map(|i| -8.0 + (i % 64) as Real * 0.2).collect();
    let mut out = vec![0.0; 320];
    let mut group = c.benchmark_group("sigmoid");
    group.throughput(Throughput::Elements(320));
    group.bench_function("320 samples", |b| {
        b.iter(|| sigmoid::apply(std::hint::black_box(&u), 5.0, 0.0, &mut out))
    });
    group.finish();
}

criterion_group!(benches, convolution, noise, output);
criterion_main!(benches);
