//! Periodic convolution of field outputs with kernels, direct and spectral.

use std::sync::Arc;

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};

use crate::real::{Real, BLOCK};

/// Length of a periodic extension buffer for a field of `n` samples and `npad` padded lanes:
/// one whole period before the field (any r1 <= n/2 reaches into it) and enough after for r0 + npad.
pub const fn extension_len(n: usize, npad: usize) -> usize {
    n + n / 2 + npad + 1
}

/// Writes `f` (n samples) periodically into `ext`, so that ext[n + j] = f[j mod n] for every index.
#[inline(always)]
pub fn extend_periodic(f: &[Real], ext: &mut [Real]) {
    let n = f.len();
    for chunk in ext.chunks_mut(n) {
        let len = chunk.len();
        chunk.copy_from_slice(&f[..len]);
    }
}

/// out[i] += sum_x w(x) f[(i - x) mod n] for i in 0..out.len(), with `taps[k]` = w(k - r0) and
/// `ext` the periodic extension of f (see [`extend_periodic`]); `out.len()` is a multiple of [`BLOCK`].
///
/// Every lane sums its products in tap order (k = 0, 1, ...) from zero and then adds the sum to
/// `out`, without FMA. Two blocks are accumulated at once where they fit (eight independent
/// vector sums, enough to keep both adders busy: one block's four are bound by the add latency).
#[inline(always)]
pub fn convolve_direct(taps: &[Real], r0: usize, ext: &[Real], n: usize, out: &mut [Real]) {
    debug_assert_eq!(
        out.len() % BLOCK,
        0,
        "output length must be a whole number of blocks"
    );
    let start = n + r0;
    let mut pairs = out.chunks_exact_mut(2 * BLOCK);
    let mut base = start;
    for chunk in &mut pairs {
        accumulate::<{ 2 * BLOCK }>(taps, ext, base, chunk.try_into().expect("two blocks"));
        base += 2 * BLOCK;
    }
    for chunk in pairs.into_remainder().chunks_exact_mut(BLOCK) {
        accumulate::<BLOCK>(taps, ext, base, chunk.try_into().expect("one block"));
        base += BLOCK;
    }
}

/// out[j] += sum_k taps[k] * ext[base - k + j] for the W lanes j, the sum in tap order.
#[inline(always)]
fn accumulate<const W: usize>(taps: &[Real], ext: &[Real], base: usize, out: &mut [Real; W]) {
    let len = taps.len();
    if len == 0 {
        for o in out.iter_mut() {
            *o += 0.0;
        }
        return;
    }
    // The window every tap reads from: tap k reads window[len - 1 - k..][..W].
    let window = &ext[base + 1 - len..base + W];
    let mut acc = [0.0 as Real; W];
    for (k, &w) in taps.iter().enumerate() {
        let e: &[Real; W] = window[len - 1 - k..][..W].try_into().expect("W lanes");
        for j in 0..W {
            acc[j] += w * e[j];
        }
    }
    for j in 0..W {
        out[j] += acc[j];
    }
}

/// Spectral convolution: field outputs are transformed two at a time (one real signal in the real
/// part, one in the imaginary), products with the kernels' spectra summed per target on the
/// non-redundant half of the spectrum, and the targets transformed back two at a time.
#[derive(Clone)]
pub struct SpectralConvolution {
    n: usize,
    /// Bins 0..=n/2, the rest follow by Hermitian symmetry.
    bins: usize,
    forward: Arc<dyn Fft<Real>>,
    inverse: Arc<dyn Fft<Real>>,
    /// Spectrum of each kernel on the circle, divided by n (the inverse transform's scale), split
    /// into real and imaginary parts so the products vectorise.
    kernel_re: Vec<Real>,
    kernel_im: Vec<Real>,
    source_re: Vec<Real>,
    source_im: Vec<Real>,
    target_re: Vec<Real>,
    target_im: Vec<Real>,
    buf: Vec<Complex<Real>>,
    spectrum: Vec<Complex<Real>>,
    scratch: Vec<Complex<Real>>,
    /// (kernel index, source field, target field) of every kernel.
    links: Vec<(usize, usize, usize)>,
}

impl std::fmt::Debug for SpectralConvolution {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpectralConvolution")
            .field("n", &self.n)
            .field("bins", &self.bins)
            .finish()
    }
}

impl SpectralConvolution {
    /// Plans transforms of size `n` for `fields` fields and the given kernels, each a circular
    /// kernel with its source and target field.
    pub fn new(n: usize, fields: usize, kernels: &[(Vec<Real>, usize, usize)]) -> Self {
        let mut planner = FftPlanner::<Real>::new();
        let forward = planner.plan_fft_forward(n);
        let inverse = planner.plan_fft_inverse(n);
        let scratch_len = forward
            .get_outofplace_scratch_len()
            .max(inverse.get_outofplace_scratch_len())
            .max(forward.get_inplace_scratch_len());
        let mut scratch = vec![Complex::new(0.0, 0.0); scratch_len];
        let bins = n / 2 + 1;
        let mut kernel_re = vec![0.0; kernels.len() * bins];
        let mut kernel_im = vec![0.0; kernels.len() * bins];
        for (k, (c, _, _)) in kernels.iter().enumerate() {
            let mut spec: Vec<Complex<Real>> = c.iter().map(|&v| Complex::new(v, 0.0)).collect();
            forward.process_with_scratch(&mut spec, &mut scratch);
            for b in 0..bins {
                kernel_re[k * bins + b] = spec[b].re / n as Real;
                kernel_im[k * bins + b] = spec[b].im / n as Real;
            }
        }
        let zero = vec![Complex::new(0.0, 0.0); n];
        SpectralConvolution {
            n,
            bins,
            forward,
            inverse,
            kernel_re,
            kernel_im,
            source_re: vec![0.0; fields * bins],
            source_im: vec![0.0; fields * bins],
            target_re: vec![0.0; fields * bins],
            target_im: vec![0.0; fields * bins],
            buf: zero.clone(),
            spectrum: zero,
            scratch,
            links: kernels
                .iter()
                .enumerate()
                .map(|(k, &(_, s, t))| (k, s, t))
                .collect(),
        }
    }

    /// Adds to each field's input the sum of its kernels applied to their sources' outputs.
    /// Field s's output is `outputs[s * stride..][..n]`, its input `inputs[s * stride..][..n]`;
    pub fn convolve(&mut self, outputs: &[Real], inputs: &mut [Real], stride: usize) {
        let (n, bins) = (self.n, self.bins);
        let fields = self.source_re.len() / bins;
        let half = 0.5 as Real;
        for a in (0..fields).step_by(2) {
            let b = a + 1;
            let fa = &outputs[a * stride..][..n];
            if b < fields {
                let fb = &outputs[b * stride..][..n];
                for ((z, &x), &y) in self.buf.iter_mut().zip(fa).zip(fb) {
                    *z = Complex::new(x, y);
                }
            } else {
                for (z, &x) in self.buf.iter_mut().zip(fa) {
                    *z = Complex::new(x, 0.0);
                }
            }
            self.forward.process_outofplace_with_scratch(
                &mut self.buf,
                &mut self.spectrum,
                &mut self.scratch,
            );
            // Split the two real signals' spectra: A = (Z[k] + conj Z[n-k]) / 2, B = (Z[k] - conj Z[n-k]) / 2i.
            for k in 0..bins {
                let z = self.spectrum[k];
                let zc = self.spectrum[(n - k) % n].conj();
                self.source_re[a * bins + k] = (z.re + zc.re) * half;
                self.source_im[a * bins + k] = (z.im + zc.im) * half;
                if b < fields {
                    self.source_re[b * bins + k] = (z.im - zc.im) * half;
                    self.source_im[b * bins + k] = (zc.re - z.re) * half;
                }
            }
        }
        self.target_re.fill(0.0);
        self.target_im.fill(0.0);
        for &(kernel, source, target) in &self.links {
            let (wr, wi) = (
                &self.kernel_re[kernel * bins..][..bins],
                &self.kernel_im[kernel * bins..][..bins],
            );
            let (fr, fi) = (
                &self.source_re[source * bins..][..bins],
                &self.source_im[source * bins..][..bins],
            );
            let (tr, ti) = (
                &mut self.target_re[target * bins..][..bins],
                &mut self.target_im[target * bins..][..bins],
            );
            for k in 0..bins {
                tr[k] += wr[k] * fr[k] - wi[k] * fi[k];
                ti[k] += wr[k] * fi[k] + wi[k] * fr[k];
            }
        }
        for a in (0..fields).step_by(2) {
            let b = a + 1;
            // X = Ta + i Tb on all n bins (each half-spectrum extended by Hermitian symmetry); the
            // inverse transform's real part is then field a's input, its imaginary part field b's.
            for k in 0..bins {
                let (ar, ai) = (self.target_re[a * bins + k], self.target_im[a * bins + k]);
                let (br, bi) = if b < fields {
                    (self.target_re[b * bins + k], self.target_im[b * bins + k])
                } else {
                    (0.0, 0.0)
                };
                self.spectrum[k] = Complex::new(ar - bi, ai + br);
                if k > 0 && k < n - k {
                    self.spectrum[n - k] = Complex::new(ar + bi, br - ai);
                }
            }
            self.inverse.process_outofplace_with_scratch(
                &mut self.spectrum,
                &mut self.buf,
                &mut self.scratch,
            );
            for (i, z) in inputs[a * stride..][..n].iter_mut().zip(&self.buf) {
                *i += z.re;
            }
            if b < fields {
                for (i, z) in inputs[b * stride..][..n].iter_mut().zip(&self.buf) {
                    *i += z.im;
                }
            }
        }
    }
}
