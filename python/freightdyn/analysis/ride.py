"""Ride quality: acceleration PSDs weighted by the ISO 2631-1 frequency weightings.

The weightings are those of ISO 2631-1:1997, Annex A (the same parameters as ISO 8041's table of
weightings): the product of a band-limiting high pass (f₁ = 0.4 Hz) and low pass (f₂ = 100 Hz),
both second-order Butterworth (Q = 1/√2), an acceleration–velocity transition

    H_t(s) = (1 + s/ω₃) / (1 + s/(Q₄ω₄) + s²/ω₄²)

and an upward step

    H_s(s) = (1 + s/(Q₅ω₅) + s²/ω₅²) / (1 + s/(Q₆ω₆) + s²/ω₆²) · (ω₅/ω₆)²

with, for **Wk** (vertical, z): f₃ = f₄ = 12.5 Hz, Q₄ = 0.63, f₅ = 2.37 Hz, Q₅ = 0.91, f₆ = 3.35 Hz,
Q₆ = 0.91; for **Wd** (horizontal, x and y): f₃ = f₄ = 2 Hz, Q₄ = 0.63 and no upward step.

The weighted RMS acceleration a_w = ``√∫|W(f)|² S_a(f) df``, the vibration total value
a_v = √(Σ k² a_w²) (ISO 2631-1 §8.2, comfort: k = 1 on every axis), and the standard's indicative
comfort reactions (Annex C.2.3) for a_v are the ride index here. EN 12299's N_MV comfort index needs
95th percentiles of 5 s RMS values, which a linear PSD does not give; it is not computed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import numpy.typing as npt

from freightdyn.errors import InvalidInputError

__all__ = ["COMFORT", "WEIGHTINGS", "comfort_reaction", "total_value", "weighted_rms", "weighting"]

FloatArray = npt.NDArray[np.float64]

#: Weighting parameters (f3, f4, Q4, f5, Q5, f6, Q6) [Hz, -]; math.inf for an absent stage.
WEIGHTINGS: dict[str, tuple[float, float, float, float, float, float, float]] = {
    "Wk": (12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
    "Wd": (2.0, 2.0, 0.63, math.inf, 1.0, math.inf, 1.0),
}

#: ISO 2631-1 Annex C.2.3 comfort reactions: (lower bound of a_v [m/s²], reaction); the standard's
#: ranges overlap, each label here starts at the lower end of its range.
COMFORT: tuple[tuple[float, str], ...] = (
    (0.0, "not uncomfortable"),
    (0.315, "a little uncomfortable"),
    (0.5, "fairly uncomfortable"),
    (0.8, "uncomfortable"),
    (1.25, "very uncomfortable"),
    (2.0, "extremely uncomfortable"),
)

_F1, _F2 = 0.4, 100.0


def weighting(name: str, frequency: npt.ArrayLike) -> FloatArray:
    """``|W(f)|`` of weighting ``name`` (``"Wk"`` or ``"Wd"``) at frequencies f [Hz]."""
    if name not in WEIGHTINGS:
        raise InvalidInputError(f"unknown weighting {name!r}; expected one of {', '.join(WEIGHTINGS)}")
    f3, f4, q4, f5, q5, f6, q6 = WEIGHTINGS[name]
    f = np.asarray(frequency, dtype=np.float64)
    s = 2j * math.pi * f
    w1, w2 = 2 * math.pi * _F1, 2 * math.pi * _F2
    q = 1 / math.sqrt(2)
    with np.errstate(divide="ignore", invalid="ignore"):
        high = s**2 / (s**2 + s * w1 / q + w1**2)
    low = w2**2 / (s**2 + s * w2 / q + w2**2)
    w3, w4 = 2 * math.pi * f3, 2 * math.pi * f4
    trans = (1 + s / w3) / (1 + s / (q4 * w4) + (s / w4) ** 2)
    h = high * low * trans
    if math.isfinite(f5):
        w5, w6 = 2 * math.pi * f5, 2 * math.pi * f6
        h = h * (1 + s / (q5 * w5) + (s / w5) ** 2) / (1 + s / (q6 * w6) + (s / w6) ** 2) * (w5 / w6) ** 2
    return np.asarray(np.abs(h), dtype=np.float64)


def weighted_rms(frequency: npt.ArrayLike, psd: npt.ArrayLike, name: str) -> float:
    """a_w = √∫|W|² S_a df [m/s²] of an acceleration PSD S_a [(m/s²)²/Hz] on frequencies f [Hz]."""
    f = np.asarray(frequency, dtype=np.float64)
    s = np.asarray(psd, dtype=np.float64)
    if f.shape != s.shape or f.ndim != 1 or f.size < 2:
        raise InvalidInputError("frequency and psd must be 1-D arrays of one length >= 2")
    if np.any(np.diff(f) <= 0) or f[0] < 0:
        raise InvalidInputError("frequency must be increasing and >= 0 [Hz]")
    return float(math.sqrt(max(float(np.trapezoid(weighting(name, f) ** 2 * s, f)), 0.0)))


def total_value(weighted: Mapping[str, float], factors: Mapping[str, float] | None = None) -> float:
    """a_v = √(Σ k² a_w²) [m/s²] over axes ``{"x": a_wx, "y": a_wy, "z": a_wz}`` (k = 1 by default)."""
    k = factors or {}
    return math.sqrt(sum((k.get(axis, 1.0) * a) ** 2 for axis, a in weighted.items()))


def comfort_reaction(total: float) -> str:
    """The ISO 2631-1 Annex C.2.3 comfort reaction to a vibration total value a_v [m/s²]."""
    if not (math.isfinite(total) and total >= 0):
        raise InvalidInputError(f"total value = {total} m/s² must be finite and >= 0")
    label = COMFORT[0][1]
    for bound, text in COMFORT:
        if total >= bound:
            label = text
    return label
