//! Seeded Gaussian noise for the fields.
//!
//! The reference code reseeds on every call; here noise is a pure function of the seed, so an
//! evaluation is reproducible. Samples are drawn by Box-Muller on eight xoshiro128++ lanes seeded
//! from ChaCha8: rand_distr's scalar ziggurat costs more than all the convolutions of a step
//! (see the `noise` benchmark), while this vectorises.

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::fastmath;

const LANES: usize = 8;

/// Block of standard normal samples produced per call of the inner generator.
pub const NOISE_BLOCK: usize = 2 * LANES;

/// A reproducible source of i.i.d. N(0, 1) samples.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NoiseSource {
    s: [[u32; LANES]; 4],
}

impl NoiseSource {
    /// A generator whose stream is fixed by `seed`.
    pub fn new(seed: u64) -> Self {
        let mut seeder = ChaCha8Rng::seed_from_u64(seed);
        let mut s = [[0u32; LANES]; 4];
        for lane in s.iter_mut() {
            for word in lane.iter_mut() {
                *word = seeder.next_u32();
            }
        }
        // xoshiro's all-zero state is a fixed point; ChaCha output makes it practically impossible,
        // but keep the generator valid whatever the seed.
        if s.iter().flatten().all(|&w| w == 0) {
            s[0][0] = 1;
        }
        NoiseSource { s }
    }

    #[inline(always)]
    fn next_u32x8(&mut self) -> [u32; LANES] {
        let [s0, s1, s2, s3] = &mut self.s;
        let mut out = [0u32; LANES];
        for l in 0..LANES {
            out[l] = s0[l].wrapping_add(s3[l]).rotate_left(7).wrapping_add(s0[l]);
            let t = s1[l] << 9;
            s2[l] ^= s0[l];
            s3[l] ^= s1[l];
            s1[l] ^= s2[l];
            s0[l] ^= s3[l];
            s2[l] ^= t;
            s3[l] = s3[l].rotate_left(11);
        }
        out
    }

    /// Fills `out` (its length a multiple of [`NOISE_BLOCK`]) with standard normal samples, each
    /// multiplied by `scale`.
    #[inline(always)]
    pub fn fill_scaled<R: Copy + From<f32> + std::ops::Mul<Output = R>>(
        &mut self,
        out: &mut [R],
        scale: R,
    ) {
        debug_assert_eq!(out.len() % NOISE_BLOCK, 0);
        for block in out.chunks_exact_mut(NOISE_BLOCK) {
            let u = self.next_u32x8();
            let v = self.next_u32x8();
            let mut z0 = [0f32; LANES];
            let mut z1 = [0f32; LANES];
            for l in 0..LANES {
                // u1 in (0, 1]: never 0, so the logarithm is finite (tail cut at 5.8 sigma).
                // Converted through i32 (the values fit): x86 has no vector u32 -> f32 conversion.
                let u1 = (((u[l] >> 8) + 1) as i32) as f32 * (1.0 / 16_777_216.0);
                let radius = (-2.0 * fastmath::ln(u1)).sqrt();
                // The angle is uniform on the circle: two bits pick the quadrant, the rest the
                // offset within it, so only the octant-range sin/cos is needed.
                let quadrant = v[l] >> 30;
                let phi = ((((v[l] & 0x3fff_ffff) as i32) as f32) * (1.0 / 1_073_741_824.0) - 0.5)
                    * std::f32::consts::FRAC_PI_2;
                let (s, c) = fastmath::sincos_octant(phi);
                // Rotate by quadrant * 90 degrees, written as selects so the loop vectorises.
                let (cq, sq) = if quadrant & 1 != 0 { (-s, c) } else { (c, s) };
                let (cq, sq) = if quadrant & 2 != 0 {
                    (-cq, -sq)
                } else {
                    (cq, sq)
                };
                z0[l] = radius * cq;
                z1[l] = radius * sq;
            }
            for l in 0..LANES {
                block[l] = R::from(z0[l]) * scale;
                block[LANES + l] = R::from(z1[l]) * scale;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples(seed: u64, n: usize) -> Vec<f32> {
        let mut src = NoiseSource::new(seed);
        let mut v = vec![0f32; n];
        src.fill_scaled(&mut v, 1.0);
        v
    }

    #[test]
    fn same_seed_same_stream_other_seed_other_stream() {
        assert_eq!(samples(7, 4096), samples(7, 4096));
        assert_ne!(samples(7, 4096), samples(8, 4096));
    }

    #[test]
    fn moments_are_standard_normal() {
        let v = samples(42, 1 << 20);
        let n = v.len() as f64;
        let mean = v.iter().map(|&x| x as f64).sum::<f64>() / n;
        let var = v.iter().map(|&x| (x as f64 - mean).powi(2)).sum::<f64>() / n;
        let kurt = v.iter().map(|&x| (x as f64 - mean).powi(4)).sum::<f64>() / n / (var * var);
        assert!(mean.abs() < 0.005, "mean {mean}");
        assert!((var - 1.0).abs() < 0.005, "variance {var}");
        assert!((kurt - 3.0).abs() < 0.05, "kurtosis {kurt}");
        // One-sigma and two-sigma masses of N(0, 1).
        let within = |k: f32| v.iter().filter(|x| x.abs() < k).count() as f64 / n;
        assert!((within(1.0) - 0.682_689).abs() < 0.002);
        assert!((within(2.0) - 0.954_500).abs() < 0.002);
    }

    #[test]
    fn neighbouring_samples_are_uncorrelated() {
        let v = samples(3, 1 << 18);
        let n = v.len() - 1;
        let c: f64 = (0..n).map(|i| v[i] as f64 * v[i + 1] as f64).sum::<f64>() / n as f64;
        assert!(c.abs() < 0.01, "lag-1 correlation {c}");
        // Samples 8 apart come from the same lane: check those too.
        let c8: f64 = (0..n - 8)
            .map(|i| v[i] as f64 * v[i + 8] as f64)
            .sum::<f64>()
            / n as f64;
        assert!(c8.abs() < 0.01, "lag-8 correlation {c8}");
    }
}
