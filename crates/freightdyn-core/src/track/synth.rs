//! Random realisations of track irregularities from their spectra.
//!
//! A realisation of channel c is η_c(x) = Σ_k Re(C_ck · exp(iΩ_k x)) over frequencies Ω_k in the
//! band \[Ω_min, Ω_max\]. Each frequency stands for a bin of the band, and its amplitude is
//! a_ck = sqrt(2 ∫_bin S_c dΩ), so that Σ_k a_ck²/2 = ∫_band S_c dΩ exactly (the bins tile the
//! band). Independent channels have C_ck = a_ck·exp(iφ_ck) with phases φ uniform on [0, 2π);
//! correlated channels mix the unit phasors through the Cholesky factor L of a given correlation
//! matrix: C_ck = a_ck · Σ_d L_cd exp(iφ_dk).
//!
//! **Grid** (the default for both methods): Ω_k = k·ΔΩ with ΔΩ = 2π/(M·Δx), M the FFT length (the
//! sample count rounded up to a power of two), k from 1 to M/2 − 1. The realisation is periodic
//! with period M·Δx, and over a whole period the mean square of an independent channel is
//! Σ a²/2 = ∫_band S whatever the phases: the variance of a realisation is deterministic.
//! * `Method::Ifft` evaluates it with one inverse FFT of length M (keeps the first n samples);
//! * `Method::Cosines` sums the same cosines directly, which gives the same track to rounding.
//!
//! **Components** (cosines only): K equal bins across the band with one frequency each, placed at
//! a random point of its bin (jitter from the same seed); not periodic, the mean square over a
//! long track tends to Σ a²/2.
//!
//! Determinism: the random numbers come from [`Xoshiro256`] (integer arithmetic), angles from the
//! `libm` crate, sums in a fixed order, and the FFT is the scalar [`Fft`]: the same seed gives the
//! same bits on every machine. Draw order: the jitter of each bin (components mode only), then
//! for each channel in order the phase of each bin in increasing frequency.

use super::fft::{Complex, Fft};
use super::rng::Xoshiro256;
use super::spectrum::ChannelSpectrum;
use super::{invalid, Result, TrackError};
use crate::CancelToken;
use std::f64::consts::PI;

/// How a realisation is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Direct sum of cosines.
    Cosines,
    /// Inverse FFT on the grid.
    Ifft,
}

impl Method {
    /// `cosines` or `ifft`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "cosines" => Some(Method::Cosines),
            "ifft" => Some(Method::Ifft),
            _ => None,
        }
    }
}

/// What to synthesise.
#[derive(Debug, Clone)]
pub struct Synthesis {
    /// Track length \[m\]: samples at x_j = j·Δx, j = 0 … n − 1 with n = length/step.
    pub length: f64,
    /// Sampling step Δx \[m\].
    pub step: f64,
    /// Lowest spatial frequency of the band \[rad/m\] (2π / longest wavelength).
    pub omega_min: f64,
    /// Highest spatial frequency of the band \[rad/m\] (2π / shortest wavelength).
    pub omega_max: f64,
    /// Evaluation method.
    pub method: Method,
    /// Seed of the random phases.
    pub seed: u64,
    /// Number of jittered components (cosines only); `None` for the FFT grid.
    pub components: Option<usize>,
    /// Correlation matrix between the channels, row-major (n_channels²), or `None` (independent).
    pub correlation: Option<Vec<f64>>,
}

/// A synthesised track.
#[derive(Debug, Clone)]
pub struct Realisation {
    /// Sampling step \[m\].
    pub step: f64,
    /// One series per channel, n samples each \[m\].
    pub channels: Vec<Vec<f64>>,
    /// The component frequencies Ω_k \[rad/m\].
    pub omega: Vec<f64>,
    /// Mean square of each channel over a period (grid) or an infinite length (components):
    /// Σ_k |C_ck|²/2 \[m²\].
    pub variance: Vec<f64>,
    /// Period of the realisation \[m\] (grid), or infinity (components).
    pub period: f64,
}

/// Largest number of samples accepted (memory guard: 2^27 samples = 1 GiB per channel).
pub const MAX_SAMPLES: usize = 1 << 27;

const BLOCK: usize = 256;

fn cholesky(r: &[f64], n: usize) -> Result<Vec<f64>> {
    if r.len() != n * n {
        return Err(invalid(format!(
            "correlation matrix has {} entries; expected {n}x{n} = {} for {n} channels",
            r.len(),
            n * n
        )));
    }
    for i in 0..n {
        if (r[i * n + i] - 1.0).abs() > 1e-12 {
            return Err(invalid(format!(
                "correlation matrix diagonal entry ({i},{i}) = {}; expected 1",
                r[i * n + i]
            )));
        }
        for j in 0..n {
            let v = r[i * n + j];
            if !v.is_finite() || (v - r[j * n + i]).abs() > 1e-12 || v.abs() > 1.0 {
                return Err(invalid(format!(
                    "correlation matrix entry ({i},{j}) = {v}: must be finite, in [-1, 1] and symmetric"
                )));
            }
        }
    }
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let mut s = r[i * n + j];
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            if i == j {
                if s <= 1e-14 {
                    return Err(invalid(
                        "correlation matrix is not positive definite (channels must not be fully dependent)".into(),
                    ));
                }
                l[i * n + i] = s.sqrt();
            } else {
                l[i * n + j] = s / l[j * n + j];
            }
        }
    }
    Ok(l)
}

/// Synthesise one realisation of each spectrum in `spectra` (one channel each).
pub fn synthesize(
    spectra: &[ChannelSpectrum],
    s: &Synthesis,
    cancel: &CancelToken,
) -> Result<Realisation> {
    let nc = spectra.len();
    if nc == 0 {
        return Err(invalid("no channel to synthesise".into()));
    }
    if !(s.step.is_finite() && s.step > 0.0) {
        return Err(invalid(format!(
            "step = {} m must be finite and positive",
            s.step
        )));
    }
    if !(s.length.is_finite() && s.length > 0.0) {
        return Err(invalid(format!(
            "length = {} m must be finite and positive",
            s.length
        )));
    }
    let ratio = s.length / s.step;
    let n = ratio.round();
    if (ratio - n).abs() > 1e-6 * n.max(1.0) {
        return Err(invalid(format!(
            "length = {} m is not a whole number of steps of {} m",
            s.length, s.step
        )));
    }
    if n < 2.0 || n > MAX_SAMPLES as f64 {
        return Err(invalid(format!(
            "length/step = {n} samples; expected 2 to {MAX_SAMPLES}"
        )));
    }
    let n = n as usize;
    let (wlo, whi) = (s.omega_min, s.omega_max);
    if !(wlo.is_finite() && whi.is_finite() && wlo > 0.0 && whi > wlo) {
        return Err(invalid(format!(
            "wavelength band: spatial frequencies ({wlo}, {whi}) rad/m must be finite with 0 < min < max"
        )));
    }
    let nyquist = PI / s.step;
    if whi > nyquist * (1.0 + 1e-12) {
        return Err(invalid(format!(
            "shortest wavelength {} m is below twice the step {} m (Nyquist)",
            2.0 * PI / whi,
            s.step
        )));
    }
    for sp in spectra {
        let (vlo, vhi) = sp.validity();
        if wlo < vlo * (1.0 - 1e-9) || whi > vhi * (1.0 + 1e-9) {
            return Err(invalid(format!(
                "wavelength band {:.6} .. {:.6} m is outside the validity of the {} ({:.6} .. {:.6} m)",
                2.0 * PI / whi,
                2.0 * PI / wlo,
                sp.describe(),
                if vhi.is_finite() { 2.0 * PI / vhi } else { 0.0 },
                if vlo > 0.0 { 2.0 * PI / vlo } else { f64::INFINITY },
            )));
        }
    }
    let chol = match &s.correlation {
        Some(r) => Some(cholesky(r, nc)?),
        None => None,
    };
    let mut rng = Xoshiro256::new(s.seed);

    // Bins: (frequency, lower edge, upper edge); grid indices when on the FFT grid.
    let m = n.next_power_of_two();
    let mut omega = Vec::new();
    let mut edges = Vec::new();
    let mut grid_index = Vec::new();
    let period = match s.components {
        None => {
            let dw = 2.0 * PI / (m as f64 * s.step);
            if wlo < 0.5 * dw * (1.0 - 1e-12) {
                return Err(invalid(format!(
                    "longest wavelength {:.6} m exceeds twice the realisation's period {:.6} m (length/step rounded up to a power of two, times step): lengthen the track or shorten the band",
                    2.0 * PI / wlo,
                    m as f64 * s.step
                )));
            }
            let k0 = ((wlo / dw - 0.5).floor() as usize).max(1);
            let k1 = ((whi / dw + 0.5).ceil() as usize).min(m / 2 - 1);
            for k in k0..=k1 {
                let lo = ((k as f64 - 0.5) * dw).max(wlo);
                // The Nyquist frequency carries no random-phase cosine (cos(πj + φ) has variance
                // cos²φ, not 1/2), so the last bin below it takes the band up to Ω_max.
                let top = if k == m / 2 - 1 {
                    whi
                } else {
                    (k as f64 + 0.5) * dw
                };
                let hi = top.min(whi);
                if hi > lo {
                    omega.push(k as f64 * dw);
                    edges.push((lo, hi));
                    grid_index.push(k);
                }
            }
            if omega.is_empty() {
                return Err(invalid(format!(
                    "wavelength band {:.6} .. {:.6} m holds no frequency of the grid (spacing {dw:.6e} rad/m): lengthen the track or widen the band",
                    2.0 * PI / whi,
                    2.0 * PI / wlo
                )));
            }
            m as f64 * s.step
        }
        Some(k) => {
            if s.method != Method::Cosines {
                return Err(invalid(
                    "components applies to the cosines method only; the ifft method uses the FFT grid"
                        .into(),
                ));
            }
            if k == 0 || k > 1 << 20 {
                return Err(invalid(format!(
                    "components = {k}; expected 1 to {}",
                    1 << 20
                )));
            }
            let width = (whi - wlo) / k as f64;
            for i in 0..k {
                let lo = wlo + i as f64 * width;
                let hi = if i + 1 == k { whi } else { lo + width };
                omega.push(lo + rng.next_f64() * (hi - lo));
                edges.push((lo, hi));
            }
            f64::INFINITY
        }
    };
    let nk = omega.len();

    // Amplitudes and phasors.
    let mut amp = vec![vec![0.0; nk]; nc];
    for (c, sp) in spectra.iter().enumerate() {
        for (k, &(lo, hi)) in edges.iter().enumerate() {
            amp[c][k] = (2.0 * sp.integral(lo, hi)?).sqrt();
        }
    }
    let mut unit: Vec<Vec<Complex>> = Vec::with_capacity(nc);
    for _ in 0..nc {
        let mut u = Vec::with_capacity(nk);
        for _ in 0..nk {
            let phi = 2.0 * PI * rng.next_f64();
            u.push((libm::cos(phi), libm::sin(phi)));
        }
        unit.push(u);
    }
    let mut coef: Vec<Vec<Complex>> = Vec::with_capacity(nc);
    for c in 0..nc {
        let row: Vec<Complex> = (0..nk)
            .map(|k| {
                let (mut re, mut im) = unit[c][k];
                if let Some(l) = &chol {
                    re = 0.0;
                    im = 0.0;
                    for d in 0..=c {
                        re += l[c * nc + d] * unit[d][k].0;
                        im += l[c * nc + d] * unit[d][k].1;
                    }
                }
                (amp[c][k] * re, amp[c][k] * im)
            })
            .collect();
        coef.push(row);
    }
    let variance = coef
        .iter()
        .map(|row| row.iter().map(|(a, b)| 0.5 * (a * a + b * b)).sum())
        .collect();

    let mut channels = Vec::with_capacity(nc);
    match s.method {
        Method::Ifft => {
            let plan = Fft::new(m)?;
            let mut buf = vec![(0.0, 0.0); m];
            for row in &coef {
                if cancel.is_cancelled() {
                    return Err(TrackError::Cancelled);
                }
                buf.iter_mut().for_each(|z| *z = (0.0, 0.0));
                for (&k, &z) in grid_index.iter().zip(row) {
                    buf[k] = z;
                }
                plan.process(&mut buf, true)?;
                channels.push(buf[..n].iter().map(|z| z.0).collect());
            }
        }
        Method::Cosines => {
            // Per component the rotation exp(iΩΔx); per block of samples the start phasor is
            // recomputed from the exact angle, so the recurrence runs at most BLOCK steps.
            let rot: Vec<Complex> = (0..nk)
                .map(|k| {
                    let a = match grid_index.get(k) {
                        Some(&g) => 2.0 * PI * g as f64 / m as f64,
                        None => omega[k] * s.step,
                    };
                    (libm::cos(a), libm::sin(a))
                })
                .collect();
            for row in &coef {
                let mut out = vec![0.0; n];
                for (b, chunk) in out.chunks_mut(BLOCK).enumerate() {
                    if cancel.is_cancelled() {
                        return Err(TrackError::Cancelled);
                    }
                    let j0 = b * BLOCK;
                    // Start phasor of component k at sample j0: C_k·exp(iΩ_k x_j0).
                    let start = |k: usize| -> Complex {
                        let a = match grid_index.get(k) {
                            Some(&g) => 2.0 * PI * ((g * j0) % m) as f64 / m as f64,
                            None => omega[k] * (j0 as f64 * s.step),
                        };
                        let (c0, s0) = (libm::cos(a), libm::sin(a));
                        let (cr, ci) = row[k];
                        (cr * c0 - ci * s0, cr * s0 + ci * c0)
                    };
                    // Four components at a time: independent recurrences for instruction-level
                    // parallelism; the summation order is fixed, so the result is deterministic.
                    let mut k = 0;
                    while k + 4 <= nk {
                        let mut z = [start(k), start(k + 1), start(k + 2), start(k + 3)];
                        let r = [rot[k], rot[k + 1], rot[k + 2], rot[k + 3]];
                        for v in chunk.iter_mut() {
                            *v += (z[0].0 + z[1].0) + (z[2].0 + z[3].0);
                            for (zq, rq) in z.iter_mut().zip(&r) {
                                let t = zq.0 * rq.0 - zq.1 * rq.1;
                                zq.1 = zq.0 * rq.1 + zq.1 * rq.0;
                                zq.0 = t;
                            }
                        }
                        k += 4;
                    }
                    while k < nk {
                        let (mut zr, mut zi) = start(k);
                        let (rr, ri) = rot[k];
                        for v in chunk.iter_mut() {
                            *v += zr;
                            let t = zr * rr - zi * ri;
                            zi = zr * ri + zi * rr;
                            zr = t;
                        }
                        k += 1;
                    }
                }
                channels.push(out);
            }
        }
    }
    Ok(Realisation {
        step: s.step,
        channels,
        omega,
        variance,
        period,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::spectrum::Channel;

    fn settings(method: Method) -> Synthesis {
        Synthesis {
            length: 1024.0,
            step: 0.25,
            omega_min: 2.0 * PI / 300.0,
            omega_max: 2.0 * PI / 2.0,
            method,
            seed: 7,
            components: None,
            correlation: None,
        }
    }

    #[test]
    fn cosines_and_ifft_agree_and_variance_is_the_band_integral() {
        let sp = [ChannelSpectrum::fra(4, Channel::Alignment).unwrap()];
        let a = synthesize(&sp, &settings(Method::Ifft), &CancelToken::new()).unwrap();
        let b = synthesize(&sp, &settings(Method::Cosines), &CancelToken::new()).unwrap();
        let (x, y) = (&a.channels[0], &b.channels[0]);
        let rms = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
        let diff = x
            .iter()
            .zip(y)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(diff < 1e-10 * rms, "diff {diff} rms {rms}");
        // n = 4096 = M: the track is one whole period, so its mean square is Σ a²/2 exactly.
        let ms = x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64;
        let integral = sp[0]
            .integral(
                settings(Method::Ifft).omega_min,
                settings(Method::Ifft).omega_max,
            )
            .unwrap();
        assert!((ms / integral - 1.0).abs() < 1e-9, "{ms} vs {integral}");
        assert!((a.variance[0] / integral - 1.0).abs() < 1e-12);
    }

    #[test]
    fn same_seed_same_bits() {
        let sp = [ChannelSpectrum::fra(2, Channel::Profile).unwrap()];
        for method in [Method::Ifft, Method::Cosines] {
            let a = synthesize(&sp, &settings(method), &CancelToken::new()).unwrap();
            let b = synthesize(&sp, &settings(method), &CancelToken::new()).unwrap();
            assert!(a.channels[0]
                .iter()
                .zip(&b.channels[0])
                .all(|(p, q)| p.to_bits() == q.to_bits()));
        }
    }

    #[test]
    fn rejects_bad_bands_and_options() {
        let sp = [ChannelSpectrum::fra(4, Channel::Alignment).unwrap()];
        let mut s = settings(Method::Ifft);
        s.omega_max = 2.0 * PI / 0.4; // below the Nyquist wavelength of 0.5 m
        assert!(synthesize(&sp, &s, &CancelToken::new()).is_err());
        let mut s = settings(Method::Ifft);
        s.omega_min = 2.0 * PI / 1000.0; // longer than FRA validity
        let e = synthesize(&sp, &s, &CancelToken::new()).unwrap_err();
        assert!(e.to_string().contains("validity"), "{e}");
        let mut s = settings(Method::Ifft);
        s.components = Some(10);
        assert!(synthesize(&sp, &s, &CancelToken::new()).is_err());
        let mut s = settings(Method::Ifft);
        s.correlation = Some(vec![1.0, 0.5, 0.5, 1.0]);
        assert!(synthesize(&sp, &s, &CancelToken::new()).is_err());
    }
}
