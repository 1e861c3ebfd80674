"""Hunting from simulation: limit-cycle branches (points A and B) and percent of time hunting vs speed.

Criterion (:func:`limit_cycle_branch`)
--------------------------------------
At each speed of a speed-stepping sweep the model runs for ``dwell`` seconds, starting from the
final state of the previous speed (a continuation of the limit cycle, as the report's hybrid
computer held each speed; the sliders restart stuck and switch at once where their holding force
demands it), or from a lateral disturbance ``initial_amplitude`` of the leading wheelset when the
sweep starts or the previous speed derailed or diverged. Over the final ``window`` seconds:

* ``amplitude``: the largest ``|y|`` of the leading wheelset's lateral displacement [m];
* ``frequency``: from its zero up-crossings [Hz] (NaN with fewer than two);
* ``hunting``: amplitude ≥ ``threshold`` **and** sustained: the largest ``|y − ȳ|`` (ȳ the window's
  mean) in the window's
  last third is at least ``sustain`` times that of its first third (a decaying transient fails).

Point A is the lowest speed of the sweep that hunts (the lowest speed that sustains hunting, the
report's Figure 2-4); point B the highest speed at which a bounded limit cycle was found (hunting
and no derailment or divergence): above it the sweep found none (the report: derailment).

Percent of time hunting (:func:`percent_hunting`) runs each speed on a random track (one batch,
across cores) and applies :func:`freightdyn.signals.detect_hunting` (band-limited envelope at the
kinematic frequency over a threshold, sustained for ``min_cycles``) to the leading wheelset, then
:func:`freightdyn.signals.hunting_by_speed` (the report's Figure 4-9).
"""

from __future__ import annotations

import csv
import json
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from freightdyn import _core
from freightdyn._args import positive
from freightdyn._io import atomic_write
from freightdyn.errors import InvalidInputError
from freightdyn.models import Model
from freightdyn.signals import HuntingStatistics, detect_hunting, hunting_by_speed
from freightdyn.simulation import ProgressCallback, RunSpec, SimulationResult, simulate_batch
from freightdyn.track import TrackIrregularities

__all__ = [
    "LimitCycleBranch",
    "leading_wheelset",
    "limit_cycle_branch",
    "percent_hunting",
    "window_measures",
]

FloatArray = NDArray[np.float64]


def _compiled(model: Model | _core.CompiledModel) -> _core.CompiledModel:
    return model if isinstance(model, _core.CompiledModel) else model.compile()


def leading_wheelset(model: Model | _core.CompiledModel) -> tuple[int, str, float]:
    """The leading wheel/rail element (the largest position).

    Returns (its index among the wheel/rail elements, the DOF of its lateral coordinate with the
    largest coefficient, that coefficient).
    """
    desc = json.loads(_compiled(model).to_json())
    wr = [e for e in desc["elements"] if e["type"] == "wheel_rail"]
    if not wr:
        raise InvalidInputError(f"model {desc['name']!r} has no wheel/rail element; hunting needs one")
    k = max(range(len(wr)), key=lambda i: (float(wr[i].get("position", 0.0)), -i))
    dof, coef = max(wr[k]["lateral"].items(), key=lambda kv: abs(kv[1]))
    return k, str(dof), float(coef)


def window_measures(
    t: ArrayLike, y: ArrayLike, *, threshold: float, sustain: float = 0.9
) -> tuple[float, float, bool]:
    """(amplitude [m], frequency [Hz], hunting) of a record's window by the module's criterion."""
    tt, yy = np.asarray(t, dtype=np.float64), np.asarray(y, dtype=np.float64)
    if yy.size < 6:
        raise InvalidInputError(f"the window has {yy.size} samples; at least 6 are needed")
    x = yy - yy.mean()
    amp = float(np.abs(yy).max())
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    tz = tt[up] + (tt[up + 1] - tt[up]) * (-x[up]) / (x[up + 1] - x[up])
    freq = (tz.size - 1) / float(tz[-1] - tz[0]) if tz.size >= 2 else math.nan
    third = x.size // 3
    first, last = float(np.abs(x[:third]).max()), float(np.abs(x[-third:]).max())
    hunting = bool(amp >= threshold and last >= sustain * first and tz.size >= 2)
    return amp, freq, hunting


@dataclass(frozen=True)
class LimitCycleBranch:
    """A limit-cycle diagram from a speed sweep.

    Attributes
    ----------
    speed, amplitude, frequency : ndarray
        Speed [m/s], amplitude of the leading wheelset's lateral displacement [m], frequency [Hz].
    hunting : ndarray of bool
        The criterion's verdict per speed.
    stopped : list[str]
        The event that stopped each speed's run ('' for none: ``nadal``, ``wheel_lift``,
        ``divergence``).
    point_a : float
        Lowest speed that sustained hunting [m/s] (NaN if none).
    point_b : float
        Highest speed with a bounded limit cycle [m/s] (NaN if none).
    criterion : dict
        The criterion's parameters.
    """

    speed: FloatArray
    amplitude: FloatArray
    frequency: FloatArray
    hunting: NDArray[np.bool_]
    stopped: list[str]
    point_a: float
    point_b: float
    criterion: dict[str, float] = field(default_factory=dict)

    def to_csv(self, path: str | os.PathLike[str], *, speed_unit: str = "m/s", factor: float = 1.0) -> None:
        """Write one row per speed.

        Columns: ``speed`` (in ``speed_unit``, SI divided by ``factor``), ``amplitude`` [m],
        ``frequency`` [Hz], ``hunting`` (true/false), ``stopped``.
        """
        with atomic_write(path, newline="") as fh:
            fh.write(
                f"# speed [{speed_unit}], amplitude [m] (leading wheelset, final window), frequency [Hz]\n"
            )
            fh.write(
                f"# point A (lowest speed sustaining hunting) = {self.point_a / factor:.6g} {speed_unit}\n"
            )
            fh.write(
                f"# point B (highest speed with a limit cycle) = {self.point_b / factor:.6g} {speed_unit}\n"
            )
            w = csv.writer(fh)
            w.writerow(["speed", "amplitude", "frequency", "hunting", "stopped"])
            for v, a, f, h, s in zip(
                self.speed, self.amplitude, self.frequency, self.hunting, self.stopped, strict=True
            ):
                w.writerow([f"{v / factor:.10g}", f"{a:.10g}", f"{f:.10g}", "true" if h else "false", s])

    def plot(self, *, speed_unit: str = "m/s", factor: float = 1.0) -> Any:
        """Amplitude vs speed with points A and B marked (matplotlib figure)."""
        from freightdyn._plotting import pyplot

        plt = pyplot()
        fig, ax = plt.subplots(figsize=(7, 4))
        v = self.speed / factor
        ax.plot(v, self.amplitude * 1e3, "o-", ms=3, label="final-window amplitude")
        h = self.hunting
        ax.plot(v[h], self.amplitude[h] * 1e3, "o", color="C3", ms=4, label="hunting")
        for name, p in (("A", self.point_a), ("B", self.point_b)):
            if math.isfinite(p):
                ax.axvline(p / factor, color="0.5", ls="--")
                ax.annotate(name, (p / factor, ax.get_ylim()[1] * 0.95))
        ax.set_xlabel(f"speed [{speed_unit}]")
        ax.set_ylabel("leading wheelset amplitude [mm]")
        ax.legend()
        fig.tight_layout()
        return fig


def limit_cycle_branch(
    model: Model | _core.CompiledModel,
    speeds: ArrayLike,
    *,
    dwell: float = 10.0,
    window: float = 3.0,
    threshold: float = 1e-3,
    sustain: float = 0.9,
    initial_amplitude: float = 5e-3,
    progress: ProgressCallback | None = None,
    **options: Any,
) -> LimitCycleBranch:
    """Limit-cycle diagram by speed stepping (module docstring for the criterion).

    Parameters
    ----------
    model : Model or CompiledModel
        The vehicle.
    speeds : array_like
        Speeds in sweep order [m/s] (descending from a hunting speed traces the stable branch down
        to point A).
    dwell : float
        Time at each speed [s].
    window : float
        Final window of each dwell for the measures [s].
    threshold : float
        Amplitude that counts as hunting [m].
    sustain : float
        Ratio (last third / first third of the window) above which the oscillation is sustained [-].
    initial_amplitude : float
        Lateral disturbance of the leading wheelset at the start and after a derailment [m].
    progress : callable, optional
        ``progress(done_speeds, total_speeds)``.
    **options
        Further :class:`~freightdyn.simulation.RunSpec` fields (step [s], method, decimation,
        dither, track, divergence_limit [m], ...).
    """
    v = np.asarray(speeds, dtype=np.float64).ravel()
    if v.size == 0 or not np.isfinite(v).all() or (v <= 0).any():
        raise InvalidInputError("speeds must be a non-empty list of finite speeds > 0 [m/s]")
    dwell_v, window_v = positive("dwell", dwell, "s"), positive("window", window, "s")
    if window_v > dwell_v:
        raise InvalidInputError(f"window = {window_v} s must not exceed dwell = {dwell_v} s")
    thr = positive("threshold", threshold, "m")
    positive("initial_amplitude", initial_amplitude, "m")
    compiled = _compiled(model)
    k, dof, coef = leading_wheelset(compiled)
    names = list(compiled.dof_names)
    n = len(names)
    amp, freq, hunt, stopped = [], [], [], []
    state: NDArray[np.float64] | None = None
    for i, speed in enumerate(v):
        if state is None:
            spec = RunSpec(
                speed=float(speed), duration=dwell_v, initial={dof: initial_amplitude / coef}, **options
            )
        else:
            init = {names[j]: float(state[j]) for j in range(n)}
            vel = {names[j]: float(state[n + j]) for j in range(n)}
            spec = RunSpec(
                speed=float(speed), duration=dwell_v, initial=init, initial_velocity=vel, **options
            )
        r = simulate_batch([(compiled, spec)], threads=1)[0]
        if r.stopped_by is not None or r.time.size < 6:
            amp.append(math.nan)
            freq.append(math.nan)
            hunt.append(False)
            stopped.append(r.stopped_by.kind if r.stopped_by is not None else "short")
            state = None
        else:
            sel = r.time >= r.time[-1] - window_v
            a, f, h = window_measures(r.time[sel], r.wheelset_lateral[sel, k], threshold=thr, sustain=sustain)
            amp.append(a)
            freq.append(f)
            hunt.append(h)
            stopped.append("")
            state = np.concatenate([r.displacement[-1], r.velocity[-1]])
        if progress is not None:
            progress(i + 1, v.size)
    hv = np.array(hunt, dtype=bool)
    ok = hv & np.array([s == "" for s in stopped])
    point_a = float(v[hv].min()) if hv.any() else math.nan
    point_b = float(v[ok].max()) if ok.any() else math.nan
    crit = {"dwell": dwell_v, "window": window_v, "threshold": thr, "sustain": float(sustain)}
    return LimitCycleBranch(v, np.array(amp), np.array(freq), hv, stopped, point_a, point_b, crit)


def percent_hunting(
    model: Model | _core.CompiledModel,
    speeds: ArrayLike,
    tracks: Sequence[TrackIrregularities],
    *,
    duration: float,
    threshold: float,
    frequency: float | None = None,
    min_cycles: float = 5.0,
    threads: int = 0,
    progress: ProgressCallback | None = None,
    **options: Any,
) -> tuple[HuntingStatistics, list[SimulationResult]]:
    """Percent of time hunting vs speed on random track (the report's Figure 4-9).

    Parameters
    ----------
    model : Model or CompiledModel
        The vehicle.
    speeds : array_like
        Speeds [m/s]; one run per speed and track.
    tracks : Sequence[TrackIrregularities]
        Track realisations (e.g. :func:`freightdyn.track.synthesize` with several seeds).
    duration : float
        Duration of each run [s].
    threshold : float
        Envelope amplitude that starts a burst [m] (leading wheelset lateral displacement).
    frequency : float, optional
        Kinematic (hunting) frequency [Hz]; default each record's PSD peak.
    min_cycles : float
        Shortest burst kept [periods].
    threads : int
        Worker threads (0: every core).
    progress : callable, optional
        ``progress(done_steps, total_steps)``.
    **options
        Further :class:`~freightdyn.simulation.RunSpec` fields.
    """
    v = np.asarray(speeds, dtype=np.float64).ravel()
    if v.size == 0 or not np.isfinite(v).all() or (v <= 0).any():
        raise InvalidInputError("speeds must be a non-empty list of finite speeds > 0 [m/s]")
    if not tracks:
        raise InvalidInputError("give at least one track realisation")
    compiled = _compiled(model)
    k, _, _ = leading_wheelset(compiled)
    runs = [
        (compiled, RunSpec(speed=float(s), duration=duration, track=tr, **options))
        for s in v
        for tr in tracks
    ]
    results = simulate_batch(runs, threads=threads, progress=progress)
    sp, mask = [], []
    fs = None
    for (_, spec), r in zip(runs, results, strict=True):
        if r.time.size < 64:
            continue
        dt = float(r.time[1] - r.time[0])
        fs = 1.0 / dt
        det = detect_hunting(
            r.wheelset_lateral[:, k], fs, threshold=threshold, frequency=frequency, min_cycles=min_cycles
        )
        sp.append(np.full(r.time.size, float(spec.speed)))  # type: ignore[arg-type]
        mask.append(det.mask)
    if fs is None:
        raise InvalidInputError("no run produced a record long enough for the detection (64 samples)")
    stats = hunting_by_speed(np.concatenate(sp), np.concatenate(mask), fs)
    return stats, results
