//! Periodic convolution of field outputs with kernels, direct and spectral.

use std::sync::Arc;

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};

use crate::real::{Real, LANES};

/// Outputs computed per register-blocked pass of the direct convolution.
pub const BLOCK: usize = 4 * LANES;

/// Length of a periodic extension buffer for a field of `n` samples and `npad` padded lanes:
/// one whole period before the field (any r1 <= n/2 reaches into it) and enough after for r0 + npad.
pub fn extension_len(n: usize, npad: usize) -> usize {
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
#[inline(always)]
pub fn convolve_direct(taps: &[Real], r0: usize, ext: &[Real], n: usize, out: &mut [Real]) {
    let start = n + r0;
    for (b, chunk) in out.chunks_exact_mut(BLOCK).enumerate() {
        // Accumulate a block in registers; the sum over taps runs in the same order for every lane.
        let mut acc = [0.0 as Real; BLOCK];
        let base = start + b * BLOCK;
        for (k, &w) in taps.iter().enumerate() {
            let e: &[Real; BLOCK] = ext[base - k..base - k + BLOCK].try_into().expect("block length");
            for j in 0..BLOCK {
                acc[j] += w * e[j];
            }
        }
        for j in 0..BLOCK {
            chunk[j] += acc[j];
        }
    }
}

/// Spectral convolution: field outputs are transformed two at a time (one real signal in the real
/// part, one in the imaginary), products with the kernels' spectra summed per target, and the
/// targets transformed back two at a time.
pub struct SpectralConvolution {
    n: usize,
    forward: Arc<dyn Fft<Real>>,
    inverse: Arc<dyn Fft<Real>>,
    /// Spectrum of each kernel on the circle.
    kernels: Vec<Vec<Complex<Real>>>,
    /// Spectrum of each field's output.
    sources: Vec<Vec<Complex<Real>>>,
    /// Summed spectrum of each field's input.
    targets: Vec<Vec<Complex<Real>>>,
    buf: Vec<Complex<Real>>,
    scratch: Vec<Complex<Real>>,
}

impl std::fmt::Debug for SpectralConvolution {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpectralConvolution").field("n", &self.n).field("kernels", &self.kernels.len()).finish()
    }
}

impl Clone for SpectralConvolution {
    fn clone(&self) -> Self {
        SpectralConvolution {
            n: self.n,
            forward: Arc::clone(&self.forward),
            inverse: Arc::clone(&self.inverse),
            kernels: self.kernels.clone(),
            sources: self.sources.clone(),
            targets: self.targets.clone(),
            buf: self.buf.clone(),
            scratch: self.scratch.clone(),
        }
    }
}

impl SpectralConvolution {
    /// Plans transforms of size `n` for `fields` fields and the given circular kernels.
    pub fn new(n: usize, fields: usize, circular_kernels: &[Vec<Real>]) -> Self {
        let mut planner = FftPlanner::<Real>::new();
        let forward = planner.plan_fft_forward(n);
        let inverse = planner.plan_fft_inverse(n);
        let scratch_len = forward.get_inplace_scratch_len().max(inverse.get_inplace_scratch_len());
        let mut scratch = vec![Complex::new(0.0, 0.0); scratch_len];
        let kernels = circular_kernels
            .iter()
            .map(|c| {
                let mut spec: Vec<Complex<Real>> = c.iter().map(|&v| Complex::new(v, 0.0)).collect();
                forward.process_with_scratch(&mut spec, &mut scratch);
                spec
            })
            .collect();
        let zero = vec![Complex::new(0.0, 0.0); n];
        SpectralConvolution {
            n,
            forward,
            inverse,
            kernels,
            sources: vec![zero.clone(); fields],
            targets: vec![zero.clone(); fields],
            buf: zero,
            scratch,
        }
    }

    /// Adds to each field's input the sum of its kernels applied to their sources' outputs.
    /// Field s's output is `outputs[s * stride..][..n]`, its input `inputs[s * stride..][..n]`;
    /// `links` lists (kernel index, source field, target field).
    pub fn convolve(&mut self, outputs: &[Real], links: &[(usize, usize, usize)], inputs: &mut [Real], stride: usize) {
        let n = self.n;
        let fields = self.sources.len();
        let half = 0.5 as Real;
        for a in (0..fields).step_by(2) {
            let b = a + 1;
            let fa = &outputs[a * stride..][..n];
            for j in 0..n {
                let im = if b < fields { outputs[b * stride + j] } else { 0.0 };
                self.buf[j] = Complex::new(fa[j], im);
            }
            self.forward.process_with_scratch(&mut self.buf, &mut self.scratch);
            for k in 0..n {
                let z = self.buf[k];
                let zc = self.buf[(n - k) % n].conj();
                self.sources[a][k] = (z + zc) * half;
                if b < fields {
                    // (z - conj(z[n-k])) / 2i
                    let d = (z - zc) * half;
                    self.sources[b][k] = Complex::new(d.im, -d.re);
                }
            }
        }
        for t in self.targets.iter_mut() {
            t.iter_mut().for_each(|c| *c = Complex::new(0.0, 0.0));
        }
        for &(kernel, source, target) in links {
            let (w, f) = (&self.kernels[kernel], &self.sources[source]);
            for (k, t) in self.targets[target].iter_mut().enumerate() {
                *t += w[k] * f[k];
            }
        }
        let scale = 1.0 / n as Real;
        for a in (0..fields).step_by(2) {
            let b = a + 1;
            for k in 0..n {
                let tb = if b < fields { self.targets[b][k] } else { Complex::new(0.0, 0.0) };
                // ta + i tb: both spectra are Hermitian, so the real part returns ta, the imaginary tb.
                self.buf[k] = self.targets[a][k] + Complex::new(-tb.im, tb.re);
            }
            self.inverse.process_with_scratch(&mut self.buf, &mut self.scratch);
            for j in 0..n {
                inputs[a * stride + j] += self.buf[j].re * scale;
            }
            if b < fields {
                for j in 0..n {
                    inputs[b * stride + j] += self.buf[j].im * scale;
                }
            }
        }
    }
}
