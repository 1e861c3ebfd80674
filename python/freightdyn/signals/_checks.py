"""Input checks shared by the signal-analysis functions: every bad record raises InvalidInputError."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from freightdyn._args import finite
from freightdyn.errors import InvalidInputError

__all__ = ["FloatArray", "nyquist_band", "positive", "sampling_rate", "series"]

FloatArray = NDArray[np.float64]


def series(name: str, x: ArrayLike, *, min_length: int = 8, allow_constant: bool = False) -> FloatArray:
    """``x`` as a finite 1-D float array of at least ``min_length`` samples that is not constant.

    Raises :class:`InvalidInputError` for a wrong shape, NaN or infinite samples (the message
    gives their count and the first index), too short a record, or a constant channel.
    """
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be a 1-D array of numbers") from exc
    if a.ndim != 1:
        raise InvalidInputError(f"{name} must be 1-D, got shape {a.shape}")
    if a.size < min_length:
        raise InvalidInputError(f"{name} has {a.size} samples; at least {min_length} are needed")
    bad = ~np.isfinite(a)
    if bad.any():
        first = int(np.argmax(bad))
        raise InvalidInputError(
            f"{name} has {int(bad.sum())} NaN or infinite samples (first at index {first}); "
            "cut them out with Record.window or fill them before the analysis"
        )
    if not allow_constant and float(np.ptp(a)) <= 1e-12 * max(1.0, float(np.max(np.abs(a)))):
        raise InvalidInputError(f"{name} is constant (value {a[0]:.6g}); there is nothing to analyse")
    return a


def positive(name: str, value: object, unit: str) -> float:
    """``value`` as a finite float > 0, else :class:`InvalidInputError` naming ``unit``."""
    v = finite(name, value)
    if v <= 0:
        raise InvalidInputError(f"{name} = {v} {unit} must be > 0")
    return v


def sampling_rate(fs: object) -> float:
    """The sampling rate ``fs`` [Hz] checked finite and positive."""
    return positive("fs", fs, "Hz")


def nyquist_band(name: str, band: tuple[float, float] | None, fs: float) -> tuple[float, float] | None:
    """A frequency band (lo, hi) [Hz] with 0 <= lo < hi <= fs/2, or None."""
    if band is None:
        return None
    lo, hi = (finite(name, v) for v in band)
    if not (0.0 <= lo < hi <= fs / 2) or math.isclose(lo, hi):
        raise InvalidInputError(
            f"{name} = ({lo}, {hi}) Hz must satisfy 0 <= low < high <= fs/2 = {fs / 2} Hz"
        )
    return lo, hi
