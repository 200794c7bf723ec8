//! The floating-point type the fields are simulated in.
//!
//! f32 by default: measured faster than f64 (twice the SIMD lanes) and well within the accuracy the
//! reference behaviour needs (see the README's Performance section). Build with the `f64` feature to
//! simulate in double precision.

/// Scalar type of every field array.
#[cfg(not(feature = "f64"))]
pub type Real = f32;

/// Scalar type of every field array.
#[cfg(feature = "f64")]
pub type Real = f64;

/// Number of `Real` values that fill one 256-bit vector register.
pub const LANES: usize = 32 / std::mem::size_of::<Real>();

/// Values processed per register-blocked pass of the hot loops (four vector registers).
pub const BLOCK: usize = 4 * LANES;

/// Rounds a field size up to a whole number of blocks, so hot loops need no remainder.
pub const fn padded_len(n: usize) -> usize {
    n.div_ceil(BLOCK) * BLOCK
}
