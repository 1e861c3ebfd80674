"""Hunting bursts in long records, percent of time hunting per speed, damping vs speed without them.

Detection criterion (:func:`detect_hunting`)
--------------------------------------------
1. Band-pass the signal around the kinematic (hunting) frequency f_h: 4th-order Butterworth, zero
   phase, passband f_h·(1 ± ``bandwidth``). f_h is given, or taken as the PSD peak.
2. Envelope: the magnitude of the analytic signal (:func:`scipy.signal.hilbert`) of the band-passed
   signal, averaged over ``smoothing_cycles`` periods; it estimates the zero-to-peak amplitude of
   the oscillation [signal unit].
3. Hunting where the envelope reaches ``threshold`` [signal unit], extended on both sides while it
   stays above ``release × threshold`` (hysteresis, so a burst hovering at the threshold is one burst).
4. Bursts separated by less than ``merge_cycles`` periods are merged; bursts shorter than
   ``min_cycles`` periods are dropped (a sustained oscillation, not a transient).

The report (chapter 4, "Vehicle Hunting Characteristics") found no unique hunting speed but a
transition range with intermittent hunting (a 30 s burst at 35 mph in its Figure 4-3), and plotted
the percent of time hunting against speed (its Figure 4-9); damping ratios are only meaningful
outside hunting, so :func:`damping_vs_speed` excludes the bursts (its Figures 4-6 and 4-8).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike
from scipy import signal as sps

from freightdyn._args import finite
from freightdyn.errors import InvalidInputError
from freightdyn.signals._checks import FloatArray, positive, sampling_rate, series
from freightdyn.signals.damping import ModalEstimate, half_power, log_decrement, random_decrement

__all__ = [
    "HuntingBurst",
    "HuntingDetection",
    "HuntingStatistics",
    "SpeedPoint",
    "damping_vs_speed",
    "detect_hunting",
    "hunting_by_speed",
    "plot_damping_vs_speed",
    "plot_hunting",
    "plot_percent_hunting",
]


@dataclass(frozen=True)
class HuntingBurst:
    """One hunting burst.

    ``start``, ``end``, ``duration`` [s], ``cycles`` [-], ``amplitude`` (median envelope inside,
    the limit cycle's amplitude) and ``peak_amplitude`` (largest envelope) [signal unit],
    ``frequency`` (from the zero up-crossings inside) [Hz].
    """

    start: float
    end: float
    duration: float
    cycles: float
    amplitude: float
    peak_amplitude: float
    frequency: float


@dataclass(frozen=True)
class HuntingDetection:
    """Result of :func:`detect_hunting`.

    Attributes
    ----------
    bursts
        The bursts found, in time order.
    mask
        True on hunting samples.
    envelope
        Smoothed band-limited envelope [signal unit].
    fraction
        Fraction of the record's time spent hunting [-].
    frequency
        Hunting frequency used for the band [Hz].
    criterion
        The parameters of the criterion (JSON-ready).
    """

    bursts: list[HuntingBurst]
    mask: np.ndarray[Any, np.dtype[np.bool_]]
    envelope: FloatArray
    fraction: float
    frequency: float
    criterion: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict with units."""
        return {
            "percent_hunting": 100.0 * self.fraction,
            "hunting_frequency": self.frequency,
            "bursts": [vars(b) for b in self.bursts],
            "criterion": self.criterion,
            "units": {
                "percent_hunting": "%",
                "hunting_frequency": "Hz",
                "bursts": {
                    "start": "s",
                    "end": "s",
                    "duration": "s",
                    "cycles": "-",
                    "amplitude": "signal unit",
                    "peak_amplitude": "signal unit",
                    "frequency": "Hz",
                },
                "criterion": {
                    "threshold": "signal unit",
                    "bandwidth": "-",
                    "release": "-",
                    "min_cycles": "cycles",
                    "merge_cycles": "cycles",
                    "smoothing_cycles": "cycles",
                },
            },
        }


def _runs(mask: np.ndarray[Any, np.dtype[np.bool_]]) -> tuple[np.ndarray[Any, Any], np.ndarray[Any, Any]]:
    m = np.concatenate(([False], mask, [False])).astype(np.int8)
    d = np.diff(m)
    return np.flatnonzero(d == 1), np.flatnonzero(d == -1)


def detect_hunting(
    x: ArrayLike,
    fs: float,
    *,
    threshold: float,
    frequency: float | None = None,
    bandwidth: float = 0.3,
    release: float = 0.7,
    min_cycles: float = 5.0,
    merge_cycles: float = 2.0,
    smoothing_cycles: float = 1.0,
    t0: float = 0.0,
) -> HuntingDetection:
    """Hunting bursts of a record by the band-limited envelope criterion (module docstring).

    Parameters
    ----------
    x
        Record, e.g. truck lateral displacement [signal unit].
    fs
        Sampling rate [Hz].
    threshold
        Envelope (zero-to-peak amplitude) that starts a burst [signal unit]; e.g. a fraction of
        the flange clearance for a displacement.
    frequency
        Hunting (kinematic) frequency [Hz]; default: the PSD peak.
    bandwidth
        Relative half-width of the passband [-] (0 < bandwidth < 1).
    release
        A burst lasts while the envelope stays above ``release × threshold`` (0 < release <= 1).
    min_cycles
        Shortest burst kept [periods of ``frequency``].
    merge_cycles
        Gaps shorter than this [periods] between bursts are bridged.
    smoothing_cycles
        Moving-average length of the envelope [periods].
    t0
        Time of the first sample [s] (for the burst times).
    """
    fs = sampling_rate(fs)
    a = series("x", x, min_length=64)
    a = a - a.mean()
    thr = positive("threshold", threshold, "signal units")
    bw = finite("bandwidth", bandwidth)
    rel = finite("release", release)
    if not 0.0 < bw < 1.0:
        raise InvalidInputError(f"bandwidth = {bw} must be in (0, 1)")
    if not 0.0 < rel <= 1.0:
        raise InvalidInputError(f"release = {rel} must be in (0, 1]")
    mc = finite("min_cycles", min_cycles)
    gc = finite("merge_cycles", merge_cycles)
    sc = finite("smoothing_cycles", smoothing_cycles)
    if mc < 0 or gc < 0 or sc < 0:
        raise InvalidInputError("min_cycles, merge_cycles and smoothing_cycles must be >= 0")
    if frequency is None:
        f, p = sps.welch(a, fs, nperseg=min(a.size, 1 << max(8, int(math.log2(max(a.size // 8, 256))))))
        p[:2] = 0.0
        fh = float(f[np.argmax(p)])
    else:
        fh = positive("frequency", frequency, "Hz")
    hi = fh * (1 + bw)
    if hi >= 0.5 * fs:
        raise InvalidInputError(f"the band up to {hi:.4g} Hz reaches fs/2 = {fs / 2} Hz; sample faster")
    period = fs / fh
    if a.size < 4 * period:
        raise InvalidInputError(f"the record ({a.size / fs:.4g} s) is shorter than 4 periods at {fh:.4g} Hz")
    sos = sps.butter(4, [fh * (1 - bw), hi], btype="bandpass", fs=fs, output="sos")
    y = sps.sosfiltfilt(sos, a)
    env = np.abs(sps.hilbert(y))
    nsm = round(sc * period)
    if nsm > 1:
        env = np.convolve(env, np.ones(nsm) / nsm, mode="same")
    env = np.asarray(env, dtype=np.float64)
    above = env >= rel * thr
    starts, stops = _runs(above)
    keep = [(s, e) for s, e in zip(starts, stops, strict=True) if env[s:e].max() >= thr]
    merged: list[list[int]] = []
    gap = gc * period
    for s, e in keep:
        if merged and s - merged[-1][1] < gap:
            merged[-1][1] = int(e)
        else:
            merged.append([int(s), int(e)])
    bursts: list[HuntingBurst] = []
    mask = np.zeros(a.size, dtype=bool)
    for s, e in merged:
        if e - s < mc * period:
            continue
        mask[s:e] = True
        seg = y[s:e]
        # Frequency from the first to the last zero up-crossing (interpolated) inside the burst.
        up = np.flatnonzero((seg[:-1] < 0) & (seg[1:] >= 0))
        tz = up + seg[up] / (seg[up] - seg[up + 1])
        freq = (tz.size - 1) * fs / (tz[-1] - tz[0]) if tz.size >= 2 else math.nan
        dur = (e - s) / fs
        bursts.append(
            HuntingBurst(
                start=t0 + s / fs,
                end=t0 + e / fs,
                duration=dur,
                cycles=dur * fh,
                amplitude=float(np.median(env[s:e])),
                peak_amplitude=float(env[s:e].max()),
                frequency=float(freq),
            )
        )
    crit = {
        "threshold": thr,
        "bandwidth": bw,
        "release": rel,
        "min_cycles": mc,
        "merge_cycles": gc,
        "smoothing_cycles": sc,
    }
    return HuntingDetection(bursts, mask, env, float(mask.mean()), fh, crit)


@dataclass(frozen=True)
class HuntingStatistics:
    """Percent of time hunting per speed (the report's Figure 4-9).

    Attributes
    ----------
    speeds
        Speeds [m/s] (bin centres, or the runs' speeds), ascending.
    percent
        Percent of the time at that speed spent hunting [%].
    duration
        Time observed at that speed [s].
    onset_speed
        Highest speed at and below which no hunting was observed [m/s] (NaN if hunting at the lowest).
    sustained_speed
        Lowest speed at and above which hunting was always observed (100 %) [m/s] (NaN if none).
    """

    speeds: FloatArray
    percent: FloatArray
    duration: FloatArray
    onset_speed: float
    sustained_speed: float

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict with units."""
        return {
            "speeds": self.speeds.tolist(),
            "percent_hunting": self.percent.tolist(),
            "duration": self.duration.tolist(),
            "onset_speed": self.onset_speed,
            "sustained_speed": self.sustained_speed,
            "units": {
                "speeds": "m/s",
                "percent_hunting": "%",
                "duration": "s",
                "onset_speed": "m/s",
                "sustained_speed": "m/s",
            },
        }


def hunting_by_speed(
    speed: ArrayLike,
    hunting: ArrayLike,
    fs: float,
    *,
    bin_width: float | None = None,
    sustained_percent: float = 99.0,
) -> HuntingStatistics:
    """Percent of time hunting per speed from a speed channel and a hunting mask of equal length.

    Parameters
    ----------
    speed
        Forward speed per sample [m/s] (for runs at constant speed, a constant per run,
        concatenated).
    hunting
        True on hunting samples (:attr:`HuntingDetection.mask`, concatenated the same way).
    fs
        Sampling rate [Hz].
    bin_width
        Speed bin [m/s]; None groups equal speeds (runs held at one speed each).
    sustained_percent
        Percent at and above which a speed counts as sustained hunting [%].
    """
    fs = sampling_rate(fs)
    v = series("speed", speed, min_length=1, allow_constant=True)
    h = np.asarray(hunting, dtype=bool)
    if h.shape != v.shape:
        raise InvalidInputError(f"hunting has shape {h.shape}, speed {v.shape}")
    if bin_width is None:
        key = v
    else:
        bwid = positive("bin_width", bin_width, "m/s")
        key = (np.floor(v / bwid) + 0.5) * bwid
    speeds, inv = np.unique(key, return_inverse=True)
    total = np.bincount(inv).astype(np.float64)
    hunt = np.bincount(inv, weights=h.astype(np.float64))
    pct = 100.0 * hunt / total
    onset = math.nan
    if pct[0] == 0:
        i = int(np.argmax(pct > 0)) if (pct > 0).any() else pct.size
        onset = float(speeds[i - 1])
    sus = math.nan
    full = pct >= sustained_percent
    if full[-1]:
        j = pct.size - 1
        while j > 0 and full[j - 1]:
            j -= 1
        sus = float(speeds[j])
    return HuntingStatistics(speeds.astype(np.float64), pct, total / fs, onset, sus)


@dataclass(frozen=True)
class SpeedPoint:
    """One run of :func:`damping_vs_speed`.

    ``speed`` [m/s], ``estimate`` (or None with the refusal as ``reason``), and the percent of the
    run spent hunting [%] that was excluded.
    """

    speed: float
    estimate: ModalEstimate | None
    percent_hunting: float
    reason: str = ""


def damping_vs_speed(
    runs: Sequence[tuple[float, ArrayLike]],
    fs: float,
    *,
    method: Literal["randdec", "halfpower", "logdec"] = "randdec",
    threshold: float | None = None,
    hunting_frequency: float | None = None,
    **options: Any,
) -> list[SpeedPoint]:
    """Frequency and damping ratio per run, with the hunting periods excluded (Figures 4-6 and 4-8).

    Parameters
    ----------
    runs
        (speed [m/s], record) pairs.
    fs
        Sampling rate [Hz].
    method
        ``"randdec"`` (triggers whose window touches a burst are dropped), ``"halfpower"`` (the PSD
        averages only stretches outside the bursts) or ``"logdec"`` (free decays; runs with hunting
        are refused, as a limit cycle is not a decay).
    threshold
        Hunting threshold [signal unit] for :func:`detect_hunting`; None: no exclusion.
    hunting_frequency
        Hunting frequency [Hz] for the detector (default: the PSD peak).
    options
        Passed to the estimator.

    Returns
    -------
    One :class:`SpeedPoint` per run; a run the estimator refuses gets ``estimate=None`` and the
    refusal as ``reason`` (no number is made up).
    """
    fs = sampling_rate(fs)
    if method not in ("randdec", "halfpower", "logdec"):
        raise InvalidInputError(f"method must be 'randdec', 'halfpower' or 'logdec', got {method!r}")
    out: list[SpeedPoint] = []
    for speed, x in runs:
        v = finite("speed", speed)
        a = series(f"run at {v} m/s", x, min_length=64)
        mask = None
        pct = 0.0
        if threshold is not None:
            det = detect_hunting(a, fs, threshold=threshold, frequency=hunting_frequency)
            mask, pct = det.mask, 100.0 * det.fraction
        try:
            est: ModalEstimate
            if method == "randdec":
                est = random_decrement(a, fs, exclude=mask, **options)
            elif method == "halfpower":
                est = half_power(a, fs, exclude=mask, **options)
            else:
                if mask is not None and mask.any():
                    raise InvalidInputError(f"{pct:.1f} % of the run is hunting: no free decay to analyse")
                est = log_decrement(a, fs, **options)
        except InvalidInputError as exc:
            out.append(SpeedPoint(v, None, pct, str(exc)))
            continue
        out.append(SpeedPoint(v, est, pct))
    return out


def plot_hunting(
    x: ArrayLike, fs: float, detection: HuntingDetection, *, unit: str = "", t0: float = 0.0
) -> Any:
    """Time history with the envelope, the threshold and the bursts shaded (cf. the report's Figure 4-3)."""
    from freightdyn._plotting import pyplot

    plt = pyplot()
    a = np.asarray(x, dtype=np.float64)
    t = t0 + np.arange(a.size) / fs
    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(t, a - a.mean(), lw=0.5, label="signal")
    ax.plot(t, detection.envelope, lw=1.0, color="tab:orange", label="band-limited envelope")
    ax.axhline(detection.criterion["threshold"], color="tab:red", ls="--", lw=0.8, label="threshold")
    for b in detection.bursts:
        ax.axvspan(b.start, b.end, color="tab:red", alpha=0.15, lw=0)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"amplitude [{unit}]" if unit else "amplitude")
    ax.set_title(f"hunting {100 * detection.fraction:.1f} % of the time, {len(detection.bursts)} bursts")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return fig


def plot_percent_hunting(stats: HuntingStatistics, *, speed_unit: Literal["m/s", "mph"] = "m/s") -> Any:
    """Bar chart of percent of time hunting vs speed (the report's Figure 4-9)."""
    from freightdyn._plotting import pyplot
    from freightdyn.units import MPH

    plt = pyplot()
    k = MPH if speed_unit == "mph" else 1.0
    v = stats.speeds / k
    width = 0.8 * float(np.min(np.diff(v))) if v.size > 1 else 1.0
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.bar(v, stats.percent, width=width, color="tab:blue", alpha=0.7)
    ax.plot(v, stats.percent, "ko", ms=3)
    ax.set_xlabel(f"speed [{speed_unit}]")
    ax.set_ylabel("time hunting [%]")
    ax.set_ylim(0, 105)
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    return fig


def plot_damping_vs_speed(points: Sequence[SpeedPoint], *, speed_unit: Literal["m/s", "mph"] = "m/s") -> Any:
    """Damping ratio and frequency vs speed with confidence bars (the report's Figures 4-6, 4-8)."""
    from freightdyn._plotting import pyplot
    from freightdyn.units import MPH

    plt = pyplot()
    k = MPH if speed_unit == "mph" else 1.0
    good = [p for p in points if p.estimate is not None]
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(6, 5.5))
    for ax, attr, ci, label in (
        (a1, "damping_ratio", "damping_ratio_ci", "damping ratio [-]"),
        (a2, "frequency", "frequency_ci", "frequency [Hz]"),
    ):
        for p in good:
            e = p.estimate
            assert e is not None
            val = getattr(e, attr)
            c = getattr(e, ci)
            yerr = None if c is None else [[val - c[0]], [c[1] - val]]
            ax.errorbar([p.speed / k], [val], yerr=yerr, fmt="o", color="tab:blue", capsize=3)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    a2.set_xlabel(f"speed [{speed_unit}]")
    a1.set_title("least-damped mode, hunting periods excluded")
    fig.tight_layout()
    return fig
