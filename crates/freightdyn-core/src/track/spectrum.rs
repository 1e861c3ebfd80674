//! One-sided spatial PSDs of track irregularities.
//!
//! Every spectrum here is one-sided in the spatial angular frequency Ω \[rad/m\] and returns
//! S(Ω) \[m²/(rad/m)\], so the variance of the irregularity over a band is ∫ S dΩ. The published
//! constants are those of `tests/data/track_psd_constants.md` (FRA: Hamid & Yang as given by Garg &
//! Dukkipati, *Dynamics of Railway Vehicle Systems*, 1984; ERRI / ORE B176); their confidence is
//! stated in `docs/validation/track.md`.

use super::{invalid, Result};
use std::f64::consts::PI;

/// The four track irregularities (see `freightdyn.track` for definitions and signs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// Lateral position of the track centre line \[m\], positive to the right.
    Alignment,
    /// Vertical position of the track centre line \[m\], positive down.
    Profile,
    /// Height of the right rail below the left one \[m\] (z_R − z_L, positive lowers the right).
    CrossLevel,
    /// Gauge deviation from nominal \[m\], positive wide.
    Gauge,
}

impl Channel {
    /// The channel of a name: `alignment`, `profile`, `cross_level` or `gauge`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "alignment" => Some(Channel::Alignment),
            "profile" => Some(Channel::Profile),
            "cross_level" => Some(Channel::CrossLevel),
            "gauge" => Some(Channel::Gauge),
            _ => None,
        }
    }

    /// The channel's name.
    pub fn name(self) -> &'static str {
        match self {
            Channel::Alignment => "alignment",
            Channel::Profile => "profile",
            Channel::CrossLevel => "cross_level",
            Channel::Gauge => "gauge",
        }
    }
}

/// FRA spectra: the factor k \[-\].
pub const FRA_K: f64 = 0.25;
/// FRA spectra: the corner frequency Ω_c \[rad/m\] (the same for every class).
pub const FRA_OMEGA_C: f64 = 0.8245;
/// FRA classes 1–6: (A_v, A_a, Ω_s) with A in \[cm²·rad/m\] and Ω_s in \[rad/m\].
pub const FRA_TABLE: [(f64, f64, f64); 6] = [
    (1.2107, 3.3634, 0.6046),
    (1.0181, 1.2107, 0.9308),
    (0.6816, 0.4128, 0.8520),
    (0.5376, 0.3027, 1.1312),
    (0.2095, 0.0762, 0.8209),
    (0.0339, 0.0339, 0.4380),
];
/// Validity band assumed for the FRA spectra: wavelengths 1.524–304.8 m (5–1000 ft), the range
/// commonly quoted with them (not confirmed against the primary source).
pub const FRA_WAVELENGTHS: (f64, f64) = (1.524, 304.8);

/// ERRI B176: Ω_c \[rad/m\].
pub const ERRI_OMEGA_C: f64 = 0.8246;
/// ERRI B176: Ω_r \[rad/m\].
pub const ERRI_OMEGA_R: f64 = 0.0206;
/// ERRI B176: Ω_s \[rad/m\].
pub const ERRI_OMEGA_S: f64 = 0.4380;
/// ERRI B176 low disturbance: (A_a, A_v, A_g) \[m·rad\].
pub const ERRI_LOW: (f64, f64, f64) = (2.119e-7, 4.032e-7, 5.32e-8);
/// ERRI B176 high disturbance: (A_a, A_v, A_g) \[m·rad\].
pub const ERRI_HIGH: (f64, f64, f64) = (6.125e-7, 1.080e-6, 1.032e-7);
/// Usual validity of the ERRI spectra: wavelengths 0.5–80 m.
pub const ERRI_WAVELENGTHS: (f64, f64) = (0.5, 80.0);

/// The spectrum of one channel.
#[derive(Debug, Clone, PartialEq)]
pub enum ChannelSpectrum {
    /// FRA track class 1–6 (Hamid & Yang).
    Fra {
        /// Track class, 1 (worst) to 6 (best).
        class: u8,
        /// Which irregularity.
        channel: Channel,
    },
    /// ERRI / ORE B176 low (`high == false`) or high disturbance.
    Erri {
        /// High disturbance if true.
        high: bool,
        /// Which irregularity.
        channel: Channel,
    },
    /// A table, interpolated linearly in log Ω – log S.
    Table {
        /// ln Ω of the knots, strictly increasing.
        ln_omega: Vec<f64>,
        /// ln S of the knots.
        ln_psd: Vec<f64>,
    },
    /// S(Ω) = P(Ω²)/Q(Ω²), polynomials with coefficients in ascending powers of Ω².
    Rational {
        /// Coefficients of P.
        numerator: Vec<f64>,
        /// Coefficients of Q.
        denominator: Vec<f64>,
        /// Validity band (Ω_min, Ω_max) \[rad/m\].
        validity: (f64, f64),
    },
}

fn wavelengths_to_band(w: (f64, f64)) -> (f64, f64) {
    (2.0 * PI / w.1, 2.0 * PI / w.0)
}

fn poly(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &a| acc * x + a)
}

impl ChannelSpectrum {
    /// The FRA class `class` (1–6) spectrum of `channel`.
    pub fn fra(class: u8, channel: Channel) -> Result<Self> {
        if !(1..=6).contains(&class) {
            return Err(invalid(format!(
                "FRA track class = {class}: expected an integer from 1 to 6"
            )));
        }
        Ok(ChannelSpectrum::Fra { class, channel })
    }

    /// A table of (Ω \[rad/m\], S \[m²/(rad/m)\]) knots, interpolated log-log.
    pub fn table(omega: &[f64], psd: &[f64]) -> Result<Self> {
        if omega.len() != psd.len() || omega.len() < 2 {
            return Err(invalid(format!(
                "spectrum table: {} frequencies and {} PSD values; expected two or more of each, equally many",
                omega.len(),
                psd.len()
            )));
        }
        for (i, (&w, &s)) in omega.iter().zip(psd).enumerate() {
            if !(w.is_finite() && w > 0.0) {
                return Err(invalid(format!(
                    "spectrum table row {i}: spatial frequency = {w} rad/m must be finite and positive"
                )));
            }
            if !(s.is_finite() && s > 0.0) {
                return Err(invalid(format!(
                    "spectrum table row {i}: PSD = {s} m^2/(rad/m) must be finite and positive (log-log interpolation)"
                )));
            }
            if i > 0 && w <= omega[i - 1] {
                return Err(invalid(format!(
                    "spectrum table row {i}: spatial frequency {w} rad/m is not above the previous {} rad/m (must increase strictly)",
                    omega[i - 1]
                )));
            }
        }
        Ok(ChannelSpectrum::Table {
            ln_omega: omega.iter().map(|w| libm::log(*w)).collect(),
            ln_psd: psd.iter().map(|s| libm::log(*s)).collect(),
        })
    }

    /// A rational spectrum P(Ω²)/Q(Ω²) valid on `validity` \[rad/m\].
    pub fn rational(numerator: &[f64], denominator: &[f64], validity: (f64, f64)) -> Result<Self> {
        if numerator.is_empty() || denominator.is_empty() {
            return Err(invalid(
                "rational spectrum: numerator and denominator need at least one coefficient each"
                    .into(),
            ));
        }
        if numerator.iter().chain(denominator).any(|c| !c.is_finite()) {
            return Err(invalid(
                "rational spectrum: every coefficient must be finite".into(),
            ));
        }
        let (lo, hi) = validity;
        if !(lo >= 0.0 && hi > lo) || lo.is_nan() || hi.is_nan() {
            return Err(invalid(format!(
                "rational spectrum: validity band ({lo}, {hi}) rad/m must satisfy 0 <= min < max"
            )));
        }
        Ok(ChannelSpectrum::Rational {
            numerator: numerator.to_vec(),
            denominator: denominator.to_vec(),
            validity,
        })
    }

    /// The band of spatial frequencies (Ω_min, Ω_max) \[rad/m\] where the spectrum is valid.
    pub fn validity(&self) -> (f64, f64) {
        match self {
            ChannelSpectrum::Fra { .. } => wavelengths_to_band(FRA_WAVELENGTHS),
            ChannelSpectrum::Erri { .. } => wavelengths_to_band(ERRI_WAVELENGTHS),
            ChannelSpectrum::Table { ln_omega, .. } => (
                libm::exp(ln_omega[0]),
                libm::exp(ln_omega[ln_omega.len() - 1]),
            ),
            ChannelSpectrum::Rational { validity, .. } => *validity,
        }
    }

    /// A short description, for messages.
    pub fn describe(&self) -> String {
        match self {
            ChannelSpectrum::Fra { class, channel } => {
                format!("FRA class {class} {}", channel.name())
            }
            ChannelSpectrum::Erri { high, channel } => format!(
                "ERRI B176 {} disturbance {}",
                if *high { "high" } else { "low" },
                channel.name()
            ),
            ChannelSpectrum::Table { .. } => "table spectrum".into(),
            ChannelSpectrum::Rational { .. } => "rational spectrum".into(),
        }
    }

    /// S(Ω) \[m²/(rad/m)\] at Ω \[rad/m\] (> 0; a table only within its range).
    pub fn psd(&self, omega: f64) -> Result<f64> {
        if !(omega.is_finite() && omega > 0.0) {
            return Err(invalid(format!(
                "spatial frequency = {omega} rad/m must be finite and positive"
            )));
        }
        let w2 = omega * omega;
        let s = match self {
            ChannelSpectrum::Fra { class, channel } => {
                let (av, aa, ws) = FRA_TABLE[(*class - 1) as usize];
                let wc2 = FRA_OMEGA_C * FRA_OMEGA_C;
                // A in cm²·rad/m → m²·rad/m.
                let (av, aa) = (av * 1e-4, aa * 1e-4);
                match channel {
                    Channel::Profile => FRA_K * av * wc2 / (w2 * (w2 + wc2)),
                    Channel::Alignment => FRA_K * aa * wc2 / (w2 * (w2 + wc2)),
                    // Cross-level and gauge share the A_v form of the reference.
                    Channel::CrossLevel | Channel::Gauge => {
                        4.0 * FRA_K * av * wc2 / ((w2 + wc2) * (w2 + ws * ws))
                    }
                }
            }
            ChannelSpectrum::Erri { high, channel } => {
                let (aa, av, ag) = if *high { ERRI_HIGH } else { ERRI_LOW };
                let wc2 = ERRI_OMEGA_C * ERRI_OMEGA_C;
                let wr2 = ERRI_OMEGA_R * ERRI_OMEGA_R;
                let ws2 = ERRI_OMEGA_S * ERRI_OMEGA_S;
                let base = wc2 / ((w2 + wr2) * (w2 + wc2));
                match channel {
                    Channel::Profile => av * base,
                    Channel::Alignment => aa * base,
                    // The published cross-level spectrum is of the angle, (A_v/b²)·…; as a height
                    // difference over the contact spacing 2b it is (2b)² times that, so b cancels.
                    Channel::CrossLevel => 4.0 * av * base * w2 / (w2 + ws2),
                    Channel::Gauge => ag * base * w2 / (w2 + ws2),
                }
            }
            ChannelSpectrum::Table { ln_omega, ln_psd } => {
                let lw = libm::log(omega);
                let n = ln_omega.len();
                let tol = 1e-12 * (1.0 + lw.abs());
                if lw < ln_omega[0] - tol || lw > ln_omega[n - 1] + tol {
                    return Err(invalid(format!(
                        "spatial frequency = {omega} rad/m is outside the table's range {} .. {} rad/m",
                        libm::exp(ln_omega[0]),
                        libm::exp(ln_omega[n - 1])
                    )));
                }
                let i = match ln_omega.partition_point(|&x| x <= lw) {
                    0 => 0,
                    p if p >= n => n - 2,
                    p => p - 1,
                };
                let t = (lw - ln_omega[i]) / (ln_omega[i + 1] - ln_omega[i]);
                libm::exp(ln_psd[i] + t * (ln_psd[i + 1] - ln_psd[i]))
            }
            ChannelSpectrum::Rational {
                numerator,
                denominator,
                ..
            } => {
                let q = poly(denominator, w2);
                let s = poly(numerator, w2) / q;
                if !(s.is_finite() && s >= 0.0) {
                    return Err(invalid(format!(
                        "rational spectrum at {omega} rad/m: P/Q = {s} is not a finite non-negative PSD"
                    )));
                }
                s
            }
        };
        Ok(s)
    }

    /// ∫ S dΩ over \[a, b\] \[m²\] by 5-point Gauss–Legendre on geometric pieces (ratio ≤ 1.1).
    pub fn integral(&self, a: f64, b: f64) -> Result<f64> {
        if b <= a {
            return Ok(0.0);
        }
        let pieces = ((libm::log(b / a) / libm::log(1.1)).ceil() as usize).clamp(1, 512);
        let r = libm::pow(b / a, 1.0 / pieces as f64);
        let (x, w) = gauss_legendre_5();
        let mut total = 0.0;
        let mut lo = a;
        for p in 0..pieces {
            let hi = if p + 1 == pieces { b } else { lo * r };
            let (m, h) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            let mut s = 0.0;
            for i in 0..5 {
                s += w[i] * self.psd(m + h * x[i])?;
            }
            total += h * s;
            lo = hi;
        }
        Ok(total)
    }
}

/// Nodes and weights of 5-point Gauss–Legendre quadrature on \[−1, 1\] (closed forms).
fn gauss_legendre_5() -> ([f64; 5], [f64; 5]) {
    let r = (10.0_f64 / 7.0).sqrt();
    let x1 = (5.0 - 2.0 * r).sqrt() / 3.0;
    let x2 = (5.0 + 2.0 * r).sqrt() / 3.0;
    let s70 = 70.0_f64.sqrt();
    let w1 = (322.0 + 13.0 * s70) / 900.0;
    let w2 = (322.0 - 13.0 * s70) / 900.0;
    ([-x2, -x1, 0.0, x1, x2], [w2, w1, 128.0 / 225.0, w1, w2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fra_class_4_alignment_closed_form() {
        let s = ChannelSpectrum::fra(4, Channel::Alignment).unwrap();
        let w: f64 = 0.1;
        let expected = 0.25 * 0.3027e-4 * 0.8245f64.powi(2) / (w * w * (w * w + 0.8245f64.powi(2)));
        assert!((s.psd(w).unwrap() / expected - 1.0).abs() < 1e-14);
    }

    #[test]
    fn integral_of_a_power_law() {
        // S = 1/Ω² on [0.1, 10]: ∫ = 1/0.1 − 1/10 = 9.9.
        let s = ChannelSpectrum::rational(&[1.0], &[0.0, 1.0], (0.0, 100.0)).unwrap();
        assert!((s.integral(0.1, 10.0).unwrap() / 9.9 - 1.0).abs() < 1e-10);
    }

    #[test]
    fn table_interpolates_log_log() {
        let s = ChannelSpectrum::table(&[0.1, 1.0, 10.0], &[1e-4, 1e-6, 1e-10]).unwrap();
        assert!((s.psd(10f64.sqrt()).unwrap() / 1e-8 - 1.0).abs() < 1e-12);
        assert!(s.psd(20.0).is_err());
        assert!(ChannelSpectrum::table(&[1.0, 0.5], &[1.0, 1.0]).is_err());
    }

    #[test]
    fn bad_class_and_frequency() {
        assert!(ChannelSpectrum::fra(7, Channel::Gauge).is_err());
        let s = ChannelSpectrum::fra(1, Channel::Gauge).unwrap();
        assert!(s.psd(0.0).is_err());
        assert!(s.psd(f64::NAN).is_err());
    }
}
