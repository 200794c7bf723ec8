//! The fields' output function g(u) = 1 / (1 + exp(-beta (u - x0))).

use crate::real::Real;

/// Writes g(u) for every lane of `u` into `out`.
#[inline(always)]
pub fn apply(u: &[Real], beta: Real, shift: Real, out: &mut [Real]) {
    for (o, &v) in out.iter_mut().zip(u) {
        *o = sigmoid(v, beta, shift);
    }
}

/// g(u) for one value.
#[inline(always)]
pub fn sigmoid(u: Real, beta: Real, shift: Real) -> Real {
    #[cfg(not(feature = "f64"))]
    let e = crate::fastmath::exp(-beta * (u - shift));
    #[cfg(feature = "f64")]
    let e = (-beta * (u - shift)).exp();
    1.0 / (1.0 + e)
}
