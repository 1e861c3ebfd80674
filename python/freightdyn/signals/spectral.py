"""Spectral analysis on :mod:`scipy.signal`: PSD, CSD, correlation, transfer functions, coherence.

All estimates are Welch averages of windowed, overlapped, detrended segments (scipy's
``welch``/``csd``); no FFT is written here. One-sided densities: a PSD of a signal in unit ``u``
is in ``u²/Hz`` and integrates over 0..fs/2 to the variance.

Options and what they do to bias and leakage
--------------------------------------------
``nperseg``
    Segment length [samples]. The resolution is ``df = fs/nperseg`` and the analysis bandwidth is
    ``ENBW = enbw_bins * df`` (1.5 bins for Hann). A resonance peak is *broadened* by the window's
    spectral kernel: its half-power bandwidth 2ζf0 is overestimated unless it spans many bins
    (see :func:`freightdyn.signals.damping.half_power`, which states the bias). Longer segments:
    less bias, more variance (fewer averages; the relative standard error of a Welch PSD is about
    ``1/sqrt(K)`` for K independent segments, ≈ ``1/sqrt(0.5 * n_segments)`` with Hann at 50 %).
``window``
    Any scipy window name. Hann (default) has low sidelobes (−31 dB, falling 18 dB/octave), so a
    strong peak leaks little into distant bins; ``"boxcar"`` has the narrowest main lobe (best
    resolution, ENBW 1 bin) but −13 dB sidelobes that fall slowly (leakage floors the dynamic range).
``overlap``
    Fraction of a segment shared with the next (default 0.5). With a tapering window, 50 % overlap
    recovers most of the data the taper discards, so the variance drops by ~1.9 at no cost in bias.
``detrend``
    ``"constant"`` (mean) or ``"linear"`` per segment, or ``False``. A mean or a drift left in a
    segment leaks through the window's main lobe into the lowest bins and can swamp a low-frequency
    mode (the report's kinematic mode at ~1.4 Hz is only a few bins from zero).
``prewhiten``
    Coefficient ``a`` (0 <= a < 1) of a first-difference filter ``y[n] = x[n] - a x[n-1]`` applied
    before the spectrum, whose gain ``|1 - a e^{-iωΔt}|²`` is divided out afterwards. It flattens a
    spectrum that falls steeply with frequency (displacement signals), so leakage from the strong
    low-frequency part no longer hides weak high-frequency content; the recoloured estimate is
    unbiased where the filter gain is not tiny (avoid a close to 1 when the band near 0 Hz matters).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike
from scipy import signal as sps

from freightdyn._args import finite
from freightdyn.errors import InvalidInputError
from freightdyn.signals._checks import FloatArray, sampling_rate, series

__all__ = [
    "CrossSpectrum",
    "Spectrum",
    "TransferFunction",
    "coherence",
    "correlation",
    "csd",
    "plot_spectrum",
    "plot_transfer",
    "psd",
    "transfer_function",
]

Detrend = Literal["constant", "linear", False]
ComplexArray = np.ndarray[Any, np.dtype[np.complex128]]


@dataclass(frozen=True)
class Spectrum:
    """A one-sided power spectral density.

    Attributes
    ----------
    frequency
        Bin frequencies [Hz].
    density
        PSD [unit²/Hz].
    fs
        Sampling rate [Hz].
    nperseg
        Segment length [samples]; resolution ``fs/nperseg`` [Hz].
    n_segments
        Number of averaged segments.
    enbw_bins
        Equivalent noise bandwidth of the window [bins].
    unit
        Unit of the signal.
    """

    frequency: FloatArray
    density: FloatArray
    fs: float
    nperseg: int
    n_segments: int
    enbw_bins: float
    unit: str = ""

    @property
    def resolution(self) -> float:
        """Bin spacing fs/nperseg [Hz]."""
        return self.fs / self.nperseg

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict with units."""
        return {
            "frequency": self.frequency.tolist(),
            "psd": self.density.tolist(),
            "units": {"frequency": "Hz", "psd": f"{self.unit}^2/Hz" if self.unit else "1/Hz"},
            "fs": self.fs,
            "nperseg": self.nperseg,
            "n_segments": self.n_segments,
            "resolution": self.resolution,
            "enbw_bins": self.enbw_bins,
        }


@dataclass(frozen=True)
class CrossSpectrum:
    """A one-sided cross-spectral density G_xy [unit_x·unit_y/Hz] at ``frequency`` [Hz]."""

    frequency: FloatArray
    density: ComplexArray
    fs: float
    nperseg: int


@dataclass(frozen=True)
class TransferFunction:
    """A transfer function estimate from input x to output y.

    Attributes
    ----------
    frequency
        [Hz].
    h
        Complex frequency response [unit_y/unit_x].
    coherence
        Magnitude-squared coherence [-], 0..1.
    estimator
        ``"H1"`` (G_xy/G_xx: unbiased by noise on the output) or ``"H2"`` (G_yy/G_yx: unbiased by
        noise on the input); the true response lies between them, and H1/H2 = coherence.
    """

    frequency: FloatArray
    h: ComplexArray
    coherence: FloatArray
    estimator: str


def _segments(n: int, nperseg: int | None, overlap: float) -> tuple[int, int]:
    if nperseg is None:
        nperseg = min(n, 1 << max(3, int(np.log2(max(n // 8, 8)))))
    if isinstance(nperseg, bool) or not isinstance(nperseg, int | np.integer) or nperseg < 8:
        raise InvalidInputError(f"nperseg must be an integer >= 8, got {nperseg!r}")
    if nperseg > n:
        raise InvalidInputError(f"nperseg = {nperseg} is longer than the record ({n} samples)")
    ov = finite("overlap", overlap)
    if not 0.0 <= ov < 1.0:
        raise InvalidInputError(f"overlap = {ov} must be in [0, 1)")
    return int(nperseg), round(ov * nperseg)


def _prewhiten(x: FloatArray, a: float | None) -> tuple[FloatArray, float | None]:
    if a is None:
        return x, None
    a = finite("prewhiten", a)
    if not 0.0 <= a < 1.0:
        raise InvalidInputError(f"prewhiten = {a} must be in [0, 1)")
    return np.asarray(sps.lfilter([1.0, -a], [1.0], x), dtype=np.float64), a


def _recolour(f: FloatArray, fs: float, a: float | None) -> FloatArray:
    if a is None:
        return np.ones_like(f)
    w = 2 * np.pi * f / fs
    return np.asarray(1.0 / np.abs(1.0 - a * np.exp(-1j * w)) ** 2, dtype=np.float64)


def _enbw(window: str, nperseg: int) -> float:
    w = sps.get_window(window, nperseg)
    return float(nperseg * np.sum(w**2) / np.sum(w) ** 2)


def _detrend_arg(detrend: Detrend) -> Detrend:
    if detrend not in ("constant", "linear", False):
        raise InvalidInputError(f"detrend must be 'constant', 'linear' or False, got {detrend!r}")
    return detrend


def psd(
    x: ArrayLike,
    fs: float,
    *,
    nperseg: int | None = None,
    window: str = "hann",
    overlap: float = 0.5,
    detrend: Detrend = "constant",
    prewhiten: float | None = None,
    unit: str = "",
) -> Spectrum:
    """Welch PSD of ``x`` sampled at ``fs`` [Hz] (options: see the module docstring).

    ``nperseg`` defaults to the largest power of two that gives at least 8 segments.
    """
    fs = sampling_rate(fs)
    a = series("x", x, min_length=16)
    nseg, nov = _segments(a.size, nperseg, overlap)
    y, pw = _prewhiten(a, prewhiten)
    try:
        f, p = sps.welch(y, fs, window=window, nperseg=nseg, noverlap=nov, detrend=_detrend_arg(detrend))
    except ValueError as exc:
        raise InvalidInputError(f"window {window!r}: {exc}") from exc
    p = p * _recolour(f, fs, pw)
    k = 1 + (a.size - nseg) // (nseg - nov)
    return Spectrum(f, np.asarray(p, dtype=np.float64), fs, nseg, k, _enbw(window, nseg), unit)


def csd(
    x: ArrayLike,
    y: ArrayLike,
    fs: float,
    *,
    nperseg: int | None = None,
    window: str = "hann",
    overlap: float = 0.5,
    detrend: Detrend = "constant",
    prewhiten: float | None = None,
) -> CrossSpectrum:
    """Welch cross-spectral density G_xy(f) = E[X*(f) Y(f)] (one-sided) of two channels at ``fs`` [Hz].

    The phase of G_xy is the phase of y relative to x (positive: y leads).
    """
    fs = sampling_rate(fs)
    a, b = series("x", x, min_length=16), series("y", y, min_length=16)
    if a.size != b.size:
        raise InvalidInputError(f"x and y differ in length ({a.size} and {b.size} samples)")
    nseg, nov = _segments(a.size, nperseg, overlap)
    a2, pw = _prewhiten(a, prewhiten)
    b2, _ = _prewhiten(b, prewhiten)
    f, g = sps.csd(a2, b2, fs, window=window, nperseg=nseg, noverlap=nov, detrend=_detrend_arg(detrend))
    g = g * _recolour(f, fs, pw)
    return CrossSpectrum(f, np.asarray(g, dtype=np.complex128), fs, nseg)


def transfer_function(
    x: ArrayLike,
    y: ArrayLike,
    fs: float,
    *,
    estimator: Literal["H1", "H2"] = "H1",
    nperseg: int | None = None,
    window: str = "hann",
    overlap: float = 0.5,
    detrend: Detrend = "constant",
) -> TransferFunction:
    """Frequency response from input ``x`` to output ``y`` with coherence.

    H1 = G_xy/G_xx or H2 = G_yy/G_yx (see :class:`TransferFunction`).
    """
    if estimator not in ("H1", "H2"):
        raise InvalidInputError(f"estimator must be 'H1' or 'H2', got {estimator!r}")
    kw: dict[str, Any] = {"nperseg": nperseg, "window": window, "overlap": overlap, "detrend": detrend}
    gxy = csd(x, y, fs, **kw)
    gxx = psd(x, fs, **kw).density
    gyy = psd(y, fs, **kw).density
    with np.errstate(divide="ignore", invalid="ignore"):
        coh = np.abs(gxy.density) ** 2 / (gxx * gyy)
        h = gxy.density / gxx if estimator == "H1" else gyy / np.conj(gxy.density)
    return TransferFunction(gxy.frequency, np.asarray(h), np.asarray(coh, dtype=np.float64), estimator)


def coherence(
    x: ArrayLike,
    y: ArrayLike,
    fs: float,
    *,
    nperseg: int | None = None,
    window: str = "hann",
    overlap: float = 0.5,
    detrend: Detrend = "constant",
) -> tuple[FloatArray, FloatArray]:
    """Magnitude-squared coherence |G_xy|²/(G_xx G_yy) [-] and its frequencies [Hz]."""
    tf = transfer_function(x, y, fs, nperseg=nperseg, window=window, overlap=overlap, detrend=detrend)
    return tf.frequency, tf.coherence


def correlation(
    x: ArrayLike,
    y: ArrayLike | None = None,
    fs: float = 1.0,
    *,
    max_lag: float | None = None,
    scale: Literal["biased", "unbiased", "coefficient"] = "biased",
    demean: bool = True,
) -> tuple[FloatArray, FloatArray]:
    """Auto- (``y`` None) or cross-correlation R_xy(τ) = E[x(t) y(t+τ)] via :func:`scipy.signal.correlate`.

    Parameters
    ----------
    x, y
        Equal-length signals.
    fs
        Sampling rate [Hz].
    max_lag
        Largest |τ| returned [s] (default: the whole record).
    scale
        ``"biased"`` (divide by n: the usual estimator, positive definite), ``"unbiased"`` (divide
        by n − |k|) or ``"coefficient"`` (biased, divided by σ_x σ_y).
    demean
        Remove the means first (covariance rather than raw correlation).

    Returns
    -------
    lags, r
        Lags τ [s] (−max_lag..max_lag) and R(τ) [unit_x·unit_y].
    """
    fs = sampling_rate(fs)
    a = series("x", x, min_length=2)
    b = a if y is None else series("y", y, min_length=2)
    if a.size != b.size:
        raise InvalidInputError(f"x and y differ in length ({a.size} and {b.size} samples)")
    if scale not in ("biased", "unbiased", "coefficient"):
        raise InvalidInputError(f"scale must be 'biased', 'unbiased' or 'coefficient', got {scale!r}")
    if demean:
        a, b = a - a.mean(), b - b.mean()
    n = a.size
    # correlate(b, a)[k] = sum_t b[t + k] a[t]: R_xy at lag k.
    r = sps.correlate(b, a, mode="full", method="auto")
    lags = sps.correlation_lags(n, n, mode="full")
    kmax = n - 1 if max_lag is None else min(n - 1, round(finite("max_lag", max_lag) * fs))
    if kmax < 0:
        raise InvalidInputError(f"max_lag = {max_lag} s must be >= 0")
    keep = np.abs(lags) <= kmax
    r, lags = r[keep], lags[keep]
    if scale == "unbiased":
        r = r / (n - np.abs(lags))
    else:
        r = r / n
        if scale == "coefficient":
            r = r / (a.std() * b.std())
    return lags / fs, np.asarray(r, dtype=np.float64)


def plot_spectrum(spec: Spectrum, *, f_max: float | None = None, mark: float | None = None) -> Any:
    """PSD on a log scale against frequency [Hz]; ``mark`` draws a line at a frequency [Hz]."""
    from freightdyn._plotting import pyplot

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    keep = spec.frequency > 0
    if f_max is not None:
        keep &= spec.frequency <= f_max
    ax.semilogy(spec.frequency[keep], spec.density[keep], lw=0.8)
    if mark is not None:
        ax.axvline(mark, color="tab:red", lw=0.8, ls="--")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"PSD [{spec.unit}²/Hz]" if spec.unit else "PSD [1/Hz]")
    ax.set_title(f"Welch PSD, {spec.n_segments} segments, resolution {spec.resolution:.3g} Hz")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return fig


def plot_transfer(tf: TransferFunction, *, f_max: float | None = None) -> Any:
    """Magnitude, phase [deg] and coherence of a transfer function against frequency [Hz]."""
    from freightdyn._plotting import pyplot

    plt = pyplot()
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7, 7))
    keep = tf.frequency > 0
    if f_max is not None:
        keep &= tf.frequency <= f_max
    f = tf.frequency[keep]
    axes[0].semilogy(f, np.abs(tf.h[keep]))
    axes[0].set_ylabel(f"|{tf.estimator}|")
    axes[1].plot(f, np.degrees(np.angle(tf.h[keep])))
    axes[1].set_ylabel("phase [deg]")
    axes[2].plot(f, tf.coherence[keep])
    axes[2].set_ylabel("coherence [-]")
    axes[2].set_xlabel("frequency [Hz]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig
