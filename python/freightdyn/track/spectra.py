"""Track irregularity spectra: FRA classes 1–6, ERRI / ORE B176, user tables and rational functions.

Conventions (``docs/validation/track.md`` gives the sources and the confidence of every constant):

* Ω is the spatial angular frequency [rad/m]; every spectrum is **one-sided in Ω** and gives
  S(Ω) [m²/(rad/m)], so the variance over a band is ∫ S(Ω) dΩ.
* In cycles per metre, f = Ω/2π and S_f(f) = 2π·S(2πf) [m²/(cycle/m)] (:func:`to_cycles`).
* At a forward speed V [m/s] the temporal circular frequency is ω = V·Ω [rad/s] and
  S_t(ω) = S(ω/V)/V [m²/(rad/s)] (:meth:`Spectrum.temporal_psd`).

The formulas live in the Rust core (``freightdyn_core::track::spectrum``); this module names and
combines them.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from freightdyn import _core
from freightdyn._args import finite
from freightdyn.errors import InvalidInputError

__all__ = [
    "CHANNELS",
    "Spectrum",
    "erri",
    "fra",
    "from_cycles",
    "from_table",
    "rational",
    "spectrum",
    "to_cycles",
]

#: The four irregularity channels, in the order the CSV files use.
CHANNELS: tuple[str, ...] = ("alignment", "profile", "cross_level", "gauge")

_NAME = re.compile(r"^(?:fra-class-(?P<cls>[1-6])|erri-(?P<lvl>low|high))$")


def _check_channel(channel: str) -> str:
    if channel not in CHANNELS:
        raise InvalidInputError(f"unknown channel {channel!r}; expected one of {', '.join(CHANNELS)}")
    return channel


def _omega(values: ArrayLike, name: str = "omega") -> NDArray[np.float64]:
    w = np.atleast_1d(np.asarray(values, dtype=np.float64))
    if w.ndim != 1:
        raise InvalidInputError(f"{name} must be a scalar or a 1-D array, got shape {w.shape}")
    return np.ascontiguousarray(w)


@dataclass(frozen=True)
class Spectrum:
    """A named set of one-sided spatial spectra, one per irregularity channel.

    Parameters
    ----------
    name : str
        What the spectrum is (``"fra-class-4"``, ``"erri-low"``, ``"user"``).
    channels : Mapping[str, TrackSpectrum]
        The core spectrum of each channel it defines (any of :data:`CHANNELS`).
    """

    name: str
    channels: Mapping[str, _core.TrackSpectrum] = field(repr=False)

    def core(self, channel: str) -> _core.TrackSpectrum:
        """The core spectrum of ``channel``; :class:`InvalidInputError` if it is not defined."""
        _check_channel(channel)
        try:
            return self.channels[channel]
        except KeyError:
            raise InvalidInputError(
                f"spectrum {self.name!r} defines no {channel!r} spectrum; it has {', '.join(self.channels)}"
            ) from None

    def psd(self, channel: str, omega: ArrayLike) -> NDArray[np.float64]:
        """S(Ω) [m²/(rad/m)] of ``channel`` at the spatial frequencies ``omega`` [rad/m] (> 0)."""
        return np.asarray(self.core(channel).psd(_omega(omega)), dtype=np.float64)

    def validity(self, channel: str) -> tuple[float, float]:
        """Band (Ω_min, Ω_max) [rad/m] where the spectrum of ``channel`` is valid."""
        lo, hi = self.core(channel).validity
        return (lo, hi)

    def wavelength_validity(self, channel: str) -> tuple[float, float]:
        """Band (shortest, longest) wavelength [m] where the spectrum of ``channel`` is valid."""
        lo, hi = self.validity(channel)
        return (2 * math.pi / hi if math.isfinite(hi) else 0.0, 2 * math.pi / lo if lo > 0 else math.inf)

    def variance(self, channel: str, wavelength_band: tuple[float, float]) -> float:
        """∫ S dΩ [m²] of ``channel`` over ``wavelength_band`` = (shortest, longest) [m]."""
        short, long_ = (
            finite("wavelength_band[0]", wavelength_band[0]),
            finite("wavelength_band[1]", wavelength_band[1]),
        )
        if not 0 < short < long_:
            raise InvalidInputError(
                f"wavelength_band = ({short}, {long_}) m must satisfy 0 < shortest < longest"
            )
        return float(self.core(channel).integral(2 * math.pi / long_, 2 * math.pi / short))

    def temporal_psd(self, channel: str, angular_frequency: ArrayLike, speed: float) -> NDArray[np.float64]:
        """One-sided temporal PSD S_t(ω) = S(ω/V)/V [m²/(rad/s)] at ω [rad/s] and speed V [m/s]."""
        v = finite("speed", speed)
        if v <= 0:
            raise InvalidInputError(f"speed = {v} m/s must be positive")
        w = _omega(angular_frequency, "angular_frequency")
        return self.psd(channel, w / v) / v

    def temporal_psd_hz(self, channel: str, frequency: ArrayLike, speed: float) -> NDArray[np.float64]:
        """One-sided temporal PSD in [m²/Hz] at ``frequency`` [Hz]: 2π·S_t(2πf)."""
        f = _omega(frequency, "frequency")
        return 2 * math.pi * self.temporal_psd(channel, 2 * math.pi * f, speed)


def to_cycles(omega: ArrayLike, psd: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Convert (Ω [rad/m], S [m²/(rad/m)]) to (f [cycle/m], S_f [m²/(cycle/m)]): f = Ω/2π, S_f = 2πS."""
    w, s = np.asarray(omega, dtype=np.float64), np.asarray(psd, dtype=np.float64)
    return w / (2 * math.pi), s * (2 * math.pi)


def from_cycles(frequency: ArrayLike, psd: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Convert (f [cycle/m], S_f [m²/(cycle/m)]) to (Ω [rad/m], S [m²/(rad/m)]): Ω = 2πf, S = S_f/2π."""
    f, s = np.asarray(frequency, dtype=np.float64), np.asarray(psd, dtype=np.float64)
    return f * (2 * math.pi), s / (2 * math.pi)


def fra(track_class: int) -> Spectrum:
    """The FRA class 1–6 spectra of all four channels (Hamid & Yang, per Garg & Dukkipati 1984).

    Cross-level and gauge use the A_v form of the reference (``docs/validation/track.md``).
    """
    if isinstance(track_class, bool) or not isinstance(track_class, int) or not 1 <= track_class <= 6:
        raise InvalidInputError(f"FRA track class = {track_class!r}: expected an integer from 1 to 6")
    return Spectrum(
        f"fra-class-{track_class}", {c: _core.TrackSpectrum.fra(track_class, c) for c in CHANNELS}
    )


def erri(level: str) -> Spectrum:
    """The ERRI / ORE B176 ``"low"`` or ``"high"`` disturbance spectra of all four channels."""
    if level not in ("low", "high"):
        raise InvalidInputError(f"ERRI level = {level!r}: expected 'low' or 'high'")
    return Spectrum(f"erri-{level}", {c: _core.TrackSpectrum.erri(level, c) for c in CHANNELS})


def spectrum(name: str) -> Spectrum:
    """A published spectrum by name: ``fra-class-1`` … ``fra-class-6``, ``erri-low``, ``erri-high``."""
    m = _NAME.match(name)
    if m is None:
        raise InvalidInputError(
            f"unknown spectrum {name!r}; expected fra-class-1 ... fra-class-6, erri-low or erri-high"
        )
    return fra(int(m["cls"])) if m["cls"] else erri(m["lvl"])


def from_table(
    tables: Mapping[str, tuple[ArrayLike, ArrayLike]],
    *,
    abscissa: str = "omega",
    per: str = "rad",
    name: str = "user",
) -> Spectrum:
    """A user spectrum from tables, interpolated linearly in log-log coordinates.

    Parameters
    ----------
    tables : Mapping[str, tuple[ArrayLike, ArrayLike]]
        For each channel, (abscissa values, PSD values).
    abscissa : str
        ``"omega"`` (spatial angular frequency [rad/m]), ``"frequency"`` ([cycle/m]) or
        ``"wavelength"`` ([m]).
    per : str
        The PSD's one-sided convention: ``"rad"`` for [m²/(rad/m)] or ``"cycle"`` for [m²/(cycle/m)].
    name : str
        Name of the spectrum.
    """
    if abscissa not in ("omega", "frequency", "wavelength"):
        raise InvalidInputError(f"abscissa = {abscissa!r}: expected 'omega', 'frequency' or 'wavelength'")
    if per not in ("rad", "cycle"):
        raise InvalidInputError(f"per = {per!r}: expected 'rad' ([m^2/(rad/m)]) or 'cycle' ([m^2/(cycle/m)])")
    out: dict[str, _core.TrackSpectrum] = {}
    for channel, (x, s) in tables.items():
        _check_channel(channel)
        xv = np.asarray(x, dtype=np.float64).ravel()
        sv = np.asarray(s, dtype=np.float64).ravel()
        if xv.shape != sv.shape:
            raise InvalidInputError(f"{channel} table: {xv.size} abscissae but {sv.size} PSD values")
        if np.any(~np.isfinite(xv)) or np.any(xv <= 0):
            raise InvalidInputError(f"{channel} table: every {abscissa} must be finite and positive")
        w = {
            "omega": xv,
            "frequency": 2 * math.pi * xv,
            "wavelength": 2 * math.pi / np.where(xv > 0, xv, 1.0),
        }[abscissa]
        psd = sv / (2 * math.pi) if per == "cycle" else sv
        order = np.argsort(w, kind="stable")
        out[channel] = _core.TrackSpectrum.table(w[order].tolist(), psd[order].tolist())
    if not out:
        raise InvalidInputError("from_table needs at least one channel's table")
    return Spectrum(name, out)


def rational(
    coefficients: Mapping[str, tuple[Sequence[float], Sequence[float]]],
    *,
    wavelength_band: tuple[float, float] = (0.0, math.inf),
    name: str = "user",
) -> Spectrum:
    """A user spectrum S(Ω) = P(Ω²)/Q(Ω²) [m²/(rad/m)] per channel.

    Parameters
    ----------
    coefficients : Mapping[str, tuple[Sequence[float], Sequence[float]]]
        For each channel, (P, Q) with coefficients in ascending powers of Ω² (Ω in [rad/m]); for
        example the FRA alignment form k·A·Ω_c²/(Ω²(Ω² + Ω_c²)) is ``([k*A*Wc**2], [0, Wc**2, 1])``.
    wavelength_band : tuple[float, float]
        (shortest, longest) wavelength [m] of validity (default: all).
    name : str
        Name of the spectrum.
    """
    short, long_ = wavelength_band
    if not (0 <= short < long_):
        raise InvalidInputError(f"wavelength_band = {wavelength_band} m must satisfy 0 <= shortest < longest")
    band = (
        2 * math.pi / long_ if math.isfinite(long_) else 0.0,
        2 * math.pi / short if short > 0 else math.inf,
    )
    out = {
        _check_channel(c): _core.TrackSpectrum.rational([float(v) for v in p], [float(v) for v in q], band)
        for c, (p, q) in coefficients.items()
    }
    if not out:
        raise InvalidInputError("rational needs at least one channel's coefficients")
    return Spectrum(name, out)
