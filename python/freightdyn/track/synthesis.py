"""Random realisations of track irregularities from their spectra.

Two evaluations of the same spectral representation, chosen by name (the Rust core,
``freightdyn_core::track::synth``, documents the details):

* ``"ifft"`` — the cosines on the FFT grid Ω_k = k·2π/(M·Δx) (M: the sample count rounded up to
  a power of two) summed by one inverse FFT;
* ``"cosines"`` — a direct sum of cosines with random phases; on the same grid by default (the same
  track as ``"ifft"`` to rounding), or with ``components`` equal bins across the band, one
  frequency jittered at random inside each.

Each frequency stands for a bin of the band with amplitude sqrt(2 ∫_bin S dΩ), so the components'
mean squares add up to ∫_band S dΩ exactly. On the grid the realisation is periodic with period
M·Δx and, over a whole period, its variance is that integral whatever the phases — deterministic,
not a random estimate; when the length is M·Δx (length/step a power of two) the returned track is
that whole period. Seeds give the same track bit for bit on every machine.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from freightdyn import _core
from freightdyn._args import finite
from freightdyn.errors import InvalidInputError
from freightdyn.track.irregularities import TrackIrregularities
from freightdyn.track.spectra import CHANNELS, Spectrum

__all__ = ["METHODS", "SynthesizedTrack", "default_band", "synthesize"]

#: Synthesis methods.
METHODS: tuple[str, ...] = ("ifft", "cosines")


class SynthesizedTrack(TrackIrregularities):
    """A synthesised track: :class:`TrackIrregularities` plus what the synthesis used.

    Attributes
    ----------
    spectrum : Spectrum
        The target spectrum.
    wavelength_band : tuple[float, float]
        (shortest, longest) wavelength [m] synthesised.
    variance : dict[str, float]
        Mean square of each channel over a period (grid) or an infinite length [m²]: Σ a_k²/2.
    period : float
        Period of the realisation [m] (infinite for jittered components).
    seed : int
        The seed.
    method : str
        ``"ifft"`` or ``"cosines"``.
    """

    spectrum: Spectrum
    wavelength_band: tuple[float, float]
    variance: dict[str, float]
    period: float
    seed: int
    method: str


def default_band(
    spectrum: Spectrum, channels: Sequence[str], step: float, length: float = math.inf
) -> tuple[float, float]:
    """The widest (shortest, longest) wavelength band [m] for ``channels``.

    Valid for every channel and resolvable at ``step`` [m] on a track of ``length`` [m]: the
    shortest at least 2·step (the Nyquist wavelength), the longest at most the length.
    """
    short, long_ = 0.0, length
    for c in channels:
        s, lg = spectrum.wavelength_validity(c)
        short, long_ = max(short, s), min(long_, lg)
    return (max(short, 2.0 * step), long_)


def synthesize(
    spectrum: Spectrum,
    channels: Sequence[str] = ("alignment",),
    *,
    length: float,
    step: float,
    seed: int = 0,
    method: str = "ifft",
    wavelength_band: tuple[float, float] | None = None,
    components: int | None = None,
    correlation: Sequence[Sequence[float]] | None = None,
) -> SynthesizedTrack:
    """One realisation of each channel in ``channels`` from ``spectrum``.

    Parameters
    ----------
    spectrum : Spectrum
        Target spectrum (e.g. ``track.spectrum("fra-class-4")``).
    channels : Sequence[str]
        Any of alignment, profile, cross_level, gauge.
    length : float
        Track length [m]; samples at j·step, j = 0 … length/step − 1 (a whole number of steps).
    step : float
        Sampling step [m].
    seed : int
        Seed of the random phases (0 … 2⁶⁴ − 1).
    method : str
        ``"ifft"`` (default) or ``"cosines"``.
    wavelength_band : tuple[float, float], optional
        (shortest, longest) wavelength [m]; default :func:`default_band` (the spectra's validity,
        within 2·step … length). Must lie inside every
        channel's validity and above the Nyquist wavelength 2·step.
    components : int, optional
        Cosines only: this many jittered components instead of the FFT grid.
    correlation : Sequence[Sequence[float]], optional
        Correlation (coherence, constant over frequency) matrix between the channels, symmetric
        positive definite with unit diagonal; default independent channels. With correlation
        the channels' variances hold in expectation only.

    Returns
    -------
    SynthesizedTrack
    """
    for c in channels:
        if c not in CHANNELS:
            raise InvalidInputError(f"unknown channel {c!r}; expected one of {', '.join(CHANNELS)}")
    if len(set(channels)) != len(channels) or not channels:
        raise InvalidInputError(f"channels = {list(channels)} must be distinct and at least one")
    if method not in METHODS:
        raise InvalidInputError(f"unknown synthesis method {method!r}; expected 'ifft' or 'cosines'")
    length_v, step_v = finite("length", length), finite("step", step)
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**64:
        raise InvalidInputError(f"seed = {seed!r} must be an integer from 0 to 2**64 - 1")
    band = default_band(spectrum, channels, step_v, length_v) if wavelength_band is None else wavelength_band
    short, long_ = finite("wavelength_band[0]", band[0]), float(band[1])
    if not 0 < short < long_:
        raise InvalidInputError(f"wavelength_band = ({short}, {long_}) m must satisfy 0 < shortest < longest")
    corr: list[float] | None = None
    if correlation is not None:
        r = np.asarray(correlation, dtype=np.float64)
        if r.shape != (len(channels), len(channels)):
            raise InvalidInputError(
                f"correlation has shape {r.shape}; "
                f"expected ({len(channels)}, {len(channels)}) for the channels"
            )
        corr = r.ravel().tolist()
    out = _core.track_synthesize(
        [spectrum.core(c) for c in channels],
        length=length_v,
        step=step_v,
        omega_min=2 * math.pi / long_,
        omega_max=2 * math.pi / short,
        method=method,
        seed=seed,
        components=components,
        correlation=corr,
    )
    data = out["channels"]
    n = data.shape[1]
    track = SynthesizedTrack(step_v * np.arange(n), {c: data[i] for i, c in enumerate(channels)}, step_v)
    extra = {
        "spectrum": spectrum,
        "wavelength_band": (short, long_),
        "variance": dict(zip(channels, out["variance"], strict=True)),
        "period": float(out["period"]),
        "seed": seed,
        "method": method,
    }
    for k, v in extra.items():
        object.__setattr__(track, k, v)
    return track
