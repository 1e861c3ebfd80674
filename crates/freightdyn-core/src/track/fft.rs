//! A scalar iterative radix-2 FFT for power-of-two lengths.
//!
//! Written for bit-reproducibility rather than peak speed: the twiddle factors come from the
//! `libm` crate's `sin`/`cos` (pure Rust, the same on every target) evaluated directly for each
//! index (no recurrences), the butterflies are plain IEEE-754 additions and multiplications in a
//! fixed order (Rust never contracts them into fused multiply-adds), and no SIMD-specific code
//! path exists. The same input therefore gives the same output bits on every machine.

use super::{invalid, Result};

/// A complex number as (real, imaginary).
pub type Complex = (f64, f64);

/// A plan for transforms of one power-of-two length: the twiddles exp(+2πik/n), k < n/2.
#[derive(Debug, Clone)]
pub struct Fft {
    n: usize,
    twiddles: Vec<Complex>,
}

impl Fft {
    /// The plan for length `n` (a power of two, at least 1).
    pub fn new(n: usize) -> Result<Self> {
        if n == 0 || !n.is_power_of_two() {
            return Err(invalid(format!(
                "FFT length = {n} must be a power of two (at least 1)"
            )));
        }
        let twiddles = (0..n / 2)
            .map(|k| {
                let a = 2.0 * std::f64::consts::PI * (k as f64) / (n as f64);
                (libm::cos(a), libm::sin(a))
            })
            .collect();
        Ok(Fft { n, twiddles })
    }

    /// The transform length.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the length is zero (never: a plan has n ≥ 1).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// In place, unnormalised: `X_k = Σ_j x_j exp(∓2πi jk/n)`, with the minus sign when
    /// `inverse` is false (forward) and the plus sign when it is true (inverse, no 1/n).
    pub fn process(&self, data: &mut [Complex], inverse: bool) -> Result<()> {
        let n = self.n;
        if data.len() != n {
            return Err(invalid(format!(
                "FFT data length = {} does not match the plan's length {n}",
                data.len()
            )));
        }
        if n < 2 {
            return Ok(());
        }
        // Bit-reversal permutation.
        let bits = n.trailing_zeros();
        for i in 0..n {
            let j = i.reverse_bits() >> (usize::BITS - bits);
            if j > i {
                data.swap(i, j);
            }
        }
        let sign = if inverse { 1.0 } else { -1.0 };
        let mut half = 1;
        while half < n {
            let stride = n / (2 * half);
            for start in (0..n).step_by(2 * half) {
                for k in 0..half {
                    let (wr, wi0) = self.twiddles[k * stride];
                    let wi = sign * wi0;
                    let (ar, ai) = data[start + k];
                    let (br, bi) = data[start + k + half];
                    let tr = br * wr - bi * wi;
                    let ti = br * wi + bi * wr;
                    data[start + k] = (ar + tr, ai + ti);
                    data[start + k + half] = (ar - tr, ai - ti);
                }
            }
            half *= 2;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive_dft(x: &[Complex], inverse: bool) -> Vec<Complex> {
        let n = x.len();
        let sign = if inverse { 1.0 } else { -1.0 };
        (0..n)
            .map(|k| {
                let mut acc = (0.0, 0.0);
                for (j, &(xr, xi)) in x.iter().enumerate() {
                    let a = sign * 2.0 * std::f64::consts::PI * ((j * k) % n) as f64 / n as f64;
                    let (c, s) = (a.cos(), a.sin());
                    acc.0 += xr * c - xi * s;
                    acc.1 += xr * s + xi * c;
                }
                acc
            })
            .collect()
    }

    #[test]
    fn matches_the_direct_sum() {
        for n in [1usize, 2, 4, 8, 64, 256] {
            let x: Vec<Complex> = (0..n)
                .map(|j| {
                    (
                        ((j * 7 + 3) % 11) as f64 - 5.0,
                        ((j * 5 + 1) % 13) as f64 * 0.5,
                    )
                })
                .collect();
            let plan = Fft::new(n).unwrap();
            for inverse in [false, true] {
                let mut y = x.clone();
                plan.process(&mut y, inverse).unwrap();
                let z = naive_dft(&x, inverse);
                for (a, b) in y.iter().zip(&z) {
                    assert!((a.0 - b.0).abs() < 1e-10 * n as f64, "n={n}");
                    assert!((a.1 - b.1).abs() < 1e-10 * n as f64, "n={n}");
                }
            }
        }
    }

    #[test]
    fn rejects_other_lengths() {
        assert!(Fft::new(0).is_err());
        assert!(Fft::new(12).is_err());
        let plan = Fft::new(8).unwrap();
        assert!(plan.process(&mut [(0.0, 0.0); 4], false).is_err());
    }
}
