//! Kernel construction and periodic convolution against the reference definitions.

use controller::convolution::{convolve_direct, extend_periodic, extension_len};
use controller::kernel::support;
use controller::real::padded_len;
use controller::{DnfSettings, Kernel, KernelSpec, Real};
use proptest::prelude::*;

fn settings() -> DnfSettings {
    DnfSettings::default()
}

#[test]
fn gaussian_sums_to_its_amplitude() {
    for (a, sigma) in [(1.0, 1.0), (9.666, 2.834), (-5.3, 2.41), (30.0, 5.0)] {
        let k = Kernel::new(
            &KernelSpec::Gaussian {
                a,
                sigma,
                a_glob: -0.1,
            },
            &settings(),
        );
        assert!(
            (k.sum() - a).abs() < 1e-5 * a.abs().max(1.0),
            "A {a} sigma {sigma}: sum {}",
            k.sum()
        );
        assert_eq!(k.global(), -0.1 as Real);
    }
}

#[test]
fn mexican_hat_sums_to_exc_minus_inh() {
    let spec = KernelSpec::MexicanHat {
        a_exc: 7.367,
        sigma_exc: 1.385,
        a_inh: 5.5,
        sigma_inh: 5.102,
        a_glob: -0.025,
    };
    let k = Kernel::new(&spec, &settings());
    assert!((k.sum() - (7.367 - 5.5)).abs() < 1e-5, "sum {}", k.sum());
    // The support follows the wider (inhibitory) width: ceil(5 * 5.102) = 26.
    assert_eq!((k.r0(), k.r1()), (26, 26));
}

#[test]
fn support_is_ceil_five_sigma() {
    assert_eq!(support(2.834, &settings()), (15, 15));
    assert_eq!(support(1.0, &settings()), (5, 5));
    assert_eq!(support(2.0, &settings()), (10, 10));
}

#[test]
fn wide_kernels_are_clamped_to_one_period() {
    // ceil(5 * 10) = 50 > 30: clamped to [-29, 30], every circular offset exactly once.
    assert_eq!(support(10.0, &settings()), (29, 30));
    let k = Kernel::new(
        &KernelSpec::Gaussian {
            a: 3.0,
            sigma: 10.0,
            a_glob: 0.0,
        },
        &settings(),
    );
    assert_eq!(k.taps().len(), 60);
    assert!((k.sum() - 3.0).abs() < 1e-5);
    let circular = k.circular(60);
    assert!(
        circular.iter().all(|&w| w > 0.0),
        "every offset covered once"
    );
}

#[test]
fn mexican_hat_with_silent_inhibition_takes_the_excitatory_support() {
    let spec = KernelSpec::MexicanHat {
        a_exc: 5.0,
        sigma_exc: 1.0,
        a_inh: 0.0,
        sigma_inh: 9.0,
        a_glob: 0.0,
    };
    let k = Kernel::new(&spec, &settings());
    assert_eq!((k.r0(), k.r1()), (5, 5));
}

/// out[i] = sum_x w(x) f[(i - x) mod N], written the slow obvious way.
fn reference_convolution(k: &Kernel, f: &[Real]) -> Vec<f64> {
    let n = f.len() as i64;
    (0..n)
        .map(|i| {
            k.taps()
                .iter()
                .enumerate()
                .map(|(t, &w)| {
                    let x = t as i64 - k.r0() as i64;
                    w as f64 * f[(i - x).rem_euclid(n) as usize] as f64
                })
                .sum()
        })
        .collect()
}

fn direct(k: &Kernel, f: &[Real]) -> Vec<Real> {
    let n = f.len();
    let npad = padded_len(n);
    let mut ext = vec![0.0; extension_len(n, npad)];
    extend_periodic(f, &mut ext);
    let mut out = vec![0.0; npad];
    convolve_direct(k.taps(), k.r0(), &ext, n, &mut out);
    out.truncate(n);
    out
}

#[test]
fn convolution_wraps_around_the_ends() {
    // A single active sample at the first position spreads to the last samples too.
    let k = Kernel::new(
        &KernelSpec::Gaussian {
            a: 1.0,
            sigma: 2.0,
            a_glob: 0.0,
        },
        &settings(),
    );
    let mut f = vec![0.0 as Real; 60];
    f[0] = 1.0;
    let out = direct(&k, &f);
    assert!(
        (out[59] - out[1]).abs() < 1e-7,
        "symmetric about sample 0 across the wrap"
    );
    assert!(out[59] > 0.1 * out[0]);
    assert!((out[0] - k.taps()[k.r0()]).abs() < 1e-7);
}

proptest! {
    #[test]
    fn direct_convolution_matches_the_definition(
        sigma in 0.5f64..12.0,
        a in -20.0f64..20.0,
        f in proptest::collection::vec(0.0f32..1.0, 60),
    ) {
        let k = Kernel::new(&KernelSpec::Gaussian { a, sigma, a_glob: 0.0 }, &settings());
        let f: Vec<Real> = f.into_iter().map(|v| v as Real).collect();
        let got = direct(&k, &f);
        let want = reference_convolution(&k, &f);
        for (g, w) in got.iter().zip(&want) {
            prop_assert!((*g as f64 - w).abs() < 1e-4 * (1.0 + a.abs()), "{g} vs {w}");
        }
    }
}
