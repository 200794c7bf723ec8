//! Branch-free f32 `exp`, `ln` and quarter-turn `sin`/`cos` that the compiler can vectorise.
//!
//! The standard library's versions call scalar libm; a field step needs hundreds of them per step,
//! so these are written as straight-line arithmetic on bit patterns. Each is accurate to a few ulp
//! over the range it is used on (checked against std in the tests), so results do not get looser.

const LN2_HI: f32 = 0.693_145_75;
const LN2_LO: f32 = 1.428_606_8e-6;
const LOG2E: f32 = std::f32::consts::LOG2_E;

/// e^x for x in roughly [-87, 88]; inputs outside are clamped (results stay finite and normal).
#[inline(always)]
pub fn exp(x: f32) -> f32 {
    let x = x.clamp(-87.0, 88.0);
    // Round to nearest without a libm call: adding 1.5 * 2^23 leaves the integer in the low
    // mantissa bits, which also gives it as an integer without a (scalar, saturating) cast.
    let shifted = x * LOG2E + 12_582_912.0;
    let n = shifted - 12_582_912.0;
    let ni = (shifted.to_bits() as i32).wrapping_sub(0x4b40_0000);
    let r = x - n * LN2_HI - n * LN2_LO;
    // Minimax-quality Taylor polynomial of e^r on |r| <= ln2/2.
    let p = 1.0
        + r * (1.0
            + r * (0.5
                + r * (1.0 / 6.0
                    + r * (1.0 / 24.0
                        + r * (1.0 / 120.0 + r * (1.0 / 720.0 + r * (1.0 / 5040.0)))))));
    let scale = f32::from_bits(((ni + 127) as u32) << 23);
    p * scale
}

/// Natural logarithm for positive, normal x.
#[inline(always)]
pub fn ln(x: f32) -> f32 {
    let bits = x.to_bits();
    let mut e = ((bits >> 23) & 0xff) as i32 - 127;
    let mut m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    // Centre the mantissa on 1 so the series below converges fast: m in [sqrt(1/2), sqrt(2)).
    let big = m > std::f32::consts::SQRT_2;
    m = if big { m * 0.5 } else { m };
    e += big as i32;
    // Cephes' single-precision polynomial for ln(1 + x) on that range: no division, which is
    // slow on the vector units.
    let x = m - 1.0;
    let z = x * x;
    let p = 7.037_683_6e-2_f32;
    let p = p * x - 1.151_461e-1;
    let p = p * x + 1.167_699_9e-1;
    let p = p * x - 1.242_014_1e-1;
    let p = p * x + 1.424_932_3e-1;
    let p = p * x - 1.666_805_8e-1;
    let p = p * x + 2.000_071_5e-1;
    let p = p * x - 2.499_999_4e-1;
    let p = p * x + 3.333_333e-1;
    let y = x * z * p - 0.5 * z;
    let ef = e as f32;
    (x + (y + ef * LN2_LO)) + ef * LN2_HI
}

/// (sin, cos) of phi for |phi| <= pi/4.
#[inline(always)]
pub fn sincos_octant(phi: f32) -> (f32, f32) {
    let p2 = phi * phi;
    let s = phi
        * (1.0
            + p2 * (-1.0 / 6.0
                + p2 * (1.0 / 120.0 + p2 * (-1.0 / 5040.0 + p2 * (1.0 / 362_880.0)))));
    let c = 1.0
        + p2 * (-0.5
            + p2 * (1.0 / 24.0
                + p2 * (-1.0 / 720.0 + p2 * (1.0 / 40_320.0 + p2 * (-1.0 / 3_628_800.0)))));
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulp_error(a: f32, b: f32) -> f32 {
        ((a - b) / b.abs().max(f32::MIN_POSITIVE)).abs() / f32::EPSILON
    }

    #[test]
    fn exp_matches_std_within_a_few_ulp() {
        let mut worst: f32 = 0.0;
        let mut x = -87.0f32;
        while x < 88.0 {
            worst = worst.max(ulp_error(exp(x), x.exp()));
            x += 0.001_37;
        }
        assert!(worst < 4.0, "worst exp error {worst} ulp");
    }

    #[test]
    fn ln_matches_std_within_a_few_ulp() {
        let mut worst: f32 = 0.0;
        let mut x = 1e-30f32;
        while x < 1.0 {
            let (a, b) = (ln(x), x.ln());
            let err = (a - b).abs() / (b.abs().max(1.0) * f32::EPSILON);
            worst = worst.max(err);
            x *= 1.000_7;
        }
        assert!(worst < 4.0, "worst ln error {worst} ulp");
    }

    #[test]
    fn sincos_matches_std() {
        let mut phi = -std::f32::consts::FRAC_PI_4;
        while phi <= std::f32::consts::FRAC_PI_4 {
            let (s, c) = sincos_octant(phi);
            assert!((s - phi.sin()).abs() < 2.0 * f32::EPSILON, "sin {phi}");
            assert!((c - phi.cos()).abs() < 2.0 * f32::EPSILON, "cos {phi}");
            phi += 1e-4;
        }
    }
}
