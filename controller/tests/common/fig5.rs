//! The deployed genome's architecture written out as a controller spec, shared by the
//! bit-for-bit test and the timing example (`#[path]`), so both run exactly the same fields.
#![allow(dead_code)]

use controller::{ArchitectureSpec, CouplingSpec, FieldSpec, KernelSpec};

pub fn gauss(a: f64, sigma: f64, a_glob: f64) -> KernelSpec {
    KernelSpec::Gaussian { a, sigma, a_glob }
}

pub fn hat(a_exc: f64, sigma_exc: f64, a_inh: f64, sigma_inh: f64, a_glob: f64) -> KernelSpec {
    KernelSpec::MexicanHat {
        a_exc,
        sigma_exc,
        a_inh,
        sigma_inh,
        a_glob,
    }
}

pub fn field(id: u32, tau: f64, h: f64, kernel: KernelSpec) -> FieldSpec {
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
