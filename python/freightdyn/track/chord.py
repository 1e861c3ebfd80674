"""Chord measurements: the mid-chord offset (MCO) of alignment, forward and back.

A track recording car such as the Plasser EM-80 (the report's alignment source, Figure 4-2) and
track inspection (49 CFR 213.55 uses a 62 ft chord) measure alignment as the offset of the rail at
the middle of a chord of length L from the chord's line:

    m(x) = y(x) − [y(x − L/2) + y(x + L/2)] / 2      [m], positive when the middle lies to the right

so a sinusoid y = cos(Ωx) gives m = H(Ω)·cos(Ωx) with the real transfer function

    H(Ω) = 1 − cos(ΩL/2)

which is 0 at Ω = 0 (a double zero: long wavelengths are invisible) and at ΩL/2 = 2πn, i.e. at the
wavelengths λ = L/(2n) = L/2, L/4, …, and is largest (2) at λ = L/(2n + 1).

The inverse cannot divide by H near its zeros. :func:`alignment_from_mco` uses a Tikhonov-
regularised inverse G = H/(H² + ε²): where ``|H| ≫ ε`` it tends to 1/H with relative error
≈ ε²/H² (below 1 % where ``|H| ≥ 10ε``), and near a zero it goes to 0 instead of infinity, so
measurement noise there is suppressed instead of amplified. The report's compensation of the EM-80
data divided the measured spectrum by ``|H|²`` (:func:`compensate_mco_psd` with ``regularisation=None``),
which is what put "the two large peaks" into Figure 4-2: near the zeros the division amplifies
whatever the chord measured there (noise, rounding, the car's own motion). The report does not
give the EM-80's chord; with the 62 ft chord the first two zeros are at 31 ft (9.45 m) and
15.5 ft (4.72 m).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from freightdyn import units
from freightdyn._args import finite
from freightdyn.errors import InvalidInputError

__all__ = [
    "DEFAULT_CHORD",
    "alignment_from_mco",
    "compensate_mco_psd",
    "mco_transfer",
    "mco_zeros",
    "mid_chord_offset",
]

#: The 62 ft chord of US track-safety alignment limits (49 CFR 213.55) [m].
DEFAULT_CHORD: float = units.to_si(62.0, "ft")


def _chord(chord: float) -> float:
    c = finite("chord", chord)
    if c <= 0:
        raise InvalidInputError(f"chord = {c} m must be positive")
    return c


def mco_transfer(omega: ArrayLike, chord: float = DEFAULT_CHORD) -> NDArray[np.float64]:
    """H(Ω) = 1 − cos(ΩL/2) [-] of the mid-chord offset at Ω [rad/m] for a chord L [m]."""
    w = np.asarray(omega, dtype=np.float64)
    return 1.0 - np.cos(0.5 * w * _chord(chord))


def mco_zeros(chord: float, omega_max: float) -> NDArray[np.float64]:
    """The zeros Ω_n = 4πn/L [rad/m] (n ≥ 1) of H up to ``omega_max``."""
    c = _chord(chord)
    n = np.arange(1, math.floor(omega_max * c / (4 * math.pi)) + 1)
    return np.asarray(4 * math.pi * n / c, dtype=np.float64)


def _half_chord_steps(chord: float, step: float) -> int:
    s = finite("step", step)
    if s <= 0:
        raise InvalidInputError(f"step = {s} m must be positive")
    h = 0.5 * _chord(chord) / s
    k = round(h)
    if k < 1 or abs(h - k) > 1e-6 * max(h, 1.0):
        raise InvalidInputError(f"half the chord ({0.5 * chord} m) must be a whole number of steps of {s} m")
    return k


def mid_chord_offset(
    alignment: ArrayLike, step: float, chord: float = DEFAULT_CHORD, *, periodic: bool = False
) -> NDArray[np.float64]:
    """The MCO m(x) [m] of a uniformly sampled alignment y [m] for a chord L [m].

    Half the chord must be a whole number of steps. Where x ± L/2 leaves the record the result is
    NaN, unless ``periodic`` (the record is one period of a periodic track).
    """
    y = np.asarray(alignment, dtype=np.float64)
    k = _half_chord_steps(chord, step)
    if periodic:
        return y - 0.5 * (np.roll(y, k) + np.roll(y, -k))
    m = np.full_like(y, np.nan)
    if y.size > 2 * k:
        m[k:-k] = y[k:-k] - 0.5 * (y[: -2 * k] + y[2 * k :])
    return m


def alignment_from_mco(
    mco: ArrayLike, step: float, chord: float = DEFAULT_CHORD, *, regularisation: float = 0.01
) -> NDArray[np.float64]:
    """True alignment [m] from a MCO record [m] (FFT; the record is taken as one period).

    Parameters
    ----------
    mco : ArrayLike
        Uniformly sampled mid-chord offsets [m] (finite; trim the NaN ends first).
    step : float
        Sampling step [m].
    chord : float
        Chord length L [m].
    regularisation : float
        ε of the inverse G = H/(H² + ε²) [-]; components with ``|H| ≥ 10ε`` come back within 1 %.
        The mean (Ω = 0) is not recoverable and is returned as 0.
    """
    m = np.asarray(mco, dtype=np.float64)
    if m.ndim != 1 or m.size < 4 or not np.all(np.isfinite(m)):
        raise InvalidInputError("mco must be a finite 1-D record of at least 4 samples")
    eps = finite("regularisation", regularisation)
    if eps <= 0:
        raise InvalidInputError(f"regularisation = {eps} must be positive")
    s = finite("step", step)
    if s <= 0:
        raise InvalidInputError(f"step = {s} m must be positive")
    spec = np.fft.rfft(m)
    w = 2 * math.pi * np.fft.rfftfreq(m.size, d=s)
    h = mco_transfer(w, chord)
    g = h / (h * h + eps * eps)
    return np.fft.irfft(spec * g, n=m.size)


def compensate_mco_psd(
    omega: ArrayLike, mco_psd: ArrayLike, chord: float = DEFAULT_CHORD, *, regularisation: float | None = None
) -> NDArray[np.float64]:
    """Alignment PSD [m²/(rad/m)] from a MCO PSD [m²/(rad/m)] at Ω [rad/m].

    S_y = S_m/H² with ``regularisation=None`` (the report's compensation, infinite at the zeros of
    H), or S_m·G² with G = H/(H² + ε²).
    """
    w = np.asarray(omega, dtype=np.float64)
    s = np.asarray(mco_psd, dtype=np.float64)
    h = mco_transfer(w, chord)
    if regularisation is None:
        with np.errstate(divide="ignore"):
            return s / (h * h)
    eps = finite("regularisation", regularisation)
    if eps <= 0:
        raise InvalidInputError(f"regularisation = {eps} must be positive")
    g = h / (h * h + eps * eps)
    return s * g * g
