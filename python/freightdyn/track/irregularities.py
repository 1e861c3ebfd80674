"""Track irregularity records: measured or synthesised, on a uniform distance grid.

Definitions and signs (track frame of ``docs/conventions.md``: x forward, y right, z down). The
per-rail positions are deviations of each rail from its nominal place: ``left_lateral`` /
``right_lateral`` the lateral position y of the rail's gauge point [m] (positive to the right),
``left_vertical`` / ``right_vertical`` the vertical position z of the rail top [m] (positive down).
From them:

* **alignment** a = (y_L + y_R)/2 — the centre line's lateral position, positive to the right;
* **gauge** g = y_R − y_L — the deviation from the nominal gauge, positive when wide;
* **profile** p = (z_L + z_R)/2 — the centre line's vertical position, positive down (a dip);
* **cross_level** c = z_R − z_L — positive when the right rail is lower, i.e. the sense of a
  positive roll (which lowers the right side); the roll angle is ≈ c/(2b) over the contact
  spacing 2b.

and back y_L = a − g/2, y_R = a + g/2, z_L = p − c/2, z_R = p + c/2.
"""

from __future__ import annotations

import csv
import math
import os
import re
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from freightdyn import units
from freightdyn.errors import InvalidInputError
from freightdyn.track.spectra import CHANNELS

__all__ = [
    "LENGTH_UNITS",
    "RAIL_CHANNELS",
    "TrackIrregularities",
    "estimate_psd",
    "irregularities_to_rails",
    "rails_to_irregularities",
    "read_csv",
    "write_csv_atomic",
]

#: Per-rail position columns.
RAIL_CHANNELS: tuple[str, ...] = ("left_lateral", "right_lateral", "left_vertical", "right_vertical")

#: Length units accepted in CSV headers, with their value in metres.
LENGTH_UNITS: dict[str, float] = {
    "m": 1.0,
    "cm": 0.01,
    "mm": units.to_si(1.0, "mm"),
    "km": 1000.0,
    "in": units.to_si(1.0, "in"),
    "ft": units.to_si(1.0, "ft"),
    "mi": units.to_si(1.0, "mi"),
}

_HEADER = re.compile(r"^\s*(?P<name>[A-Za-z_][A-Za-z0-9_ \-]*?)\s*(?:\[(?P<unit>[^\]]*)\])?\s*$")


def rails_to_irregularities(
    left_lateral: ArrayLike, right_lateral: ArrayLike, left_vertical: ArrayLike, right_vertical: ArrayLike
) -> dict[str, NDArray[np.float64]]:
    """The four irregularities [m] from the per-rail positions [m] (definitions in the module doc)."""
    yl, yr = np.asarray(left_lateral, dtype=np.float64), np.asarray(right_lateral, dtype=np.float64)
    zl, zr = np.asarray(left_vertical, dtype=np.float64), np.asarray(right_vertical, dtype=np.float64)
    return {
        "alignment": 0.5 * (yl + yr),
        "profile": 0.5 * (zl + zr),
        "cross_level": zr - zl,
        "gauge": yr - yl,
    }


def irregularities_to_rails(
    alignment: ArrayLike, profile: ArrayLike, cross_level: ArrayLike, gauge: ArrayLike
) -> dict[str, NDArray[np.float64]]:
    """The per-rail positions [m] from the four irregularities [m] (inverse of the above)."""
    a, p = np.asarray(alignment, dtype=np.float64), np.asarray(profile, dtype=np.float64)
    c, g = np.asarray(cross_level, dtype=np.float64), np.asarray(gauge, dtype=np.float64)
    return {
        "left_lateral": a - 0.5 * g,
        "right_lateral": a + 0.5 * g,
        "left_vertical": p - 0.5 * c,
        "right_vertical": p + 0.5 * c,
    }


def estimate_psd(
    values: ArrayLike, step: float, *, segment_length: float | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Welch estimate of a one-sided spatial PSD (scipy.signal.welch, Hann window, 50 % overlap).

    Parameters
    ----------
    values : ArrayLike
        Uniformly sampled irregularity [m].
    step : float
        Sampling step [m].
    segment_length : float, optional
        Length of each Welch segment [m] (default: an eighth of the record, at most 4096 samples
        rounded to a power of two).

    Returns
    -------
    omega, psd : ndarray
        Ω [rad/m] (the zero frequency dropped) and S(Ω) [m²/(rad/m)].
    """
    from scipy.signal import welch

    x = np.asarray(values, dtype=np.float64)
    if x.ndim != 1 or x.size < 8:
        raise InvalidInputError(f"estimate_psd needs a 1-D record of at least 8 samples, got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise InvalidInputError("estimate_psd: the record contains NaN or infinite values")
    if not (math.isfinite(step) and step > 0):
        raise InvalidInputError(f"step = {step} m must be finite and positive")
    if segment_length is None:
        nperseg = int(min(4096, 2 ** math.floor(math.log2(max(x.size // 8, 8)))))
    else:
        nperseg = round(segment_length / step)
        if not 8 <= nperseg <= x.size:
            raise InvalidInputError(
                f"segment_length = {segment_length} m is {nperseg} samples; "
                f"expected 8 to the record's {x.size}"
            )
    f, p = welch(x, fs=1.0 / step, window="hann", nperseg=nperseg, detrend="constant", scaling="density")
    return 2 * math.pi * f[1:], p[1:] / (2 * math.pi)


@dataclass(frozen=True)
class TrackIrregularities:
    """Irregularities on a uniform distance grid.

    Parameters
    ----------
    distance : ndarray
        Distance along the track [m], uniform with spacing ``step``.
    channels : Mapping[str, ndarray]
        Any of alignment, profile, cross_level, gauge [m] (module doc for definitions).
    step : float
        Sampling step [m].
    """

    distance: NDArray[np.float64]
    channels: Mapping[str, NDArray[np.float64]]
    step: float

    def __getitem__(self, channel: str) -> NDArray[np.float64]:
        try:
            return self.channels[channel]
        except KeyError:
            raise InvalidInputError(
                f"the track has no {channel!r} channel; it has {', '.join(self.channels) or 'none'}"
            ) from None

    def rails(self) -> dict[str, NDArray[np.float64]]:
        """Per-rail positions [m]; needs all four irregularities."""
        missing = [c for c in CHANNELS if c not in self.channels]
        if missing:
            raise InvalidInputError(
                f"per-rail positions need all four irregularities; missing {', '.join(missing)}"
            )
        return irregularities_to_rails(*(self.channels[c] for c in CHANNELS))

    def resample(self, step: float) -> TrackIrregularities:
        """Linear interpolation onto a new uniform ``step`` [m] over the same distance range."""
        if not (math.isfinite(step) and step > 0):
            raise InvalidInputError(f"step = {step} m must be finite and positive")
        x0, x1 = float(self.distance[0]), float(self.distance[-1])
        n = math.floor((x1 - x0) / step * (1 + 1e-12)) + 1
        x = np.asarray(x0 + step * np.arange(n), dtype=np.float64)
        return TrackIrregularities(
            x, {c: np.interp(x, self.distance, v) for c, v in self.channels.items()}, step
        )

    def psd(
        self, channel: str, *, segment_length: float | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Welch estimate (Ω [rad/m], S [m²/(rad/m)]) of ``channel``; see :func:`estimate_psd`."""
        return estimate_psd(self[channel], self.step, segment_length=segment_length)

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Write ``distance`` and the channels, all in metres, to ``path`` atomically.

        The header has the bare names (``distance,alignment,...``); read it back with
        ``read_csv(path, units="m")``.
        """
        cols = ["distance", *self.channels]
        data = np.column_stack([self.distance, *self.channels.values()])
        write_csv_atomic(path, cols, data)


def write_csv_atomic(path: str | os.PathLike[str], columns: Sequence[str], data: NDArray[np.float64]) -> None:
    """Write a CSV (header ``columns``, rows of ``data`` with 17 significant digits) atomically.

    The text goes to a temporary file in the same folder, then ``os.replace`` puts it in place.
    """
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            fh.write(",".join(columns) + "\n")
            np.savetxt(fh, data, delimiter=",", fmt="%.17g")
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _parse_header(header: Sequence[str], given: Mapping[str, str]) -> list[tuple[str, float]]:
    known = ("distance", *CHANNELS, *RAIL_CHANNELS)
    out: list[tuple[str, float]] = []
    for i, raw in enumerate(header):
        m = _HEADER.match(raw)
        if m is None:
            raise InvalidInputError(f"CSV header column {i + 1} = {raw!r} is not 'name' or 'name [unit]'")
        name = m["name"].strip().lower().replace(" ", "_").replace("-", "_")
        if name == "crosslevel":
            name = "cross_level"
        if name not in known:
            raise InvalidInputError(
                f"CSV header column {i + 1} = {raw!r}: unknown quantity; expected {', '.join(known)}"
            )
        unit = m["unit"].strip() if m["unit"] is not None else given.get(name)
        if unit is None:
            raise InvalidInputError(
                f"CSV column {name!r} has no unit: write it in the header as '{name} [mm]' "
                f"or pass units={{'{name}': 'mm'}}"
            )
        if unit not in LENGTH_UNITS:
            raise InvalidInputError(
                f"CSV column {name!r}: unknown unit {unit!r}; expected one of {', '.join(LENGTH_UNITS)}"
            )
        out.append((name, LENGTH_UNITS[unit]))
    names = [n for n, _ in out]
    if "distance" not in names:
        raise InvalidInputError("CSV has no 'distance' column")
    if len(set(names)) != len(names):
        raise InvalidInputError(f"CSV header names a quantity twice: {', '.join(names)}")
    return out


def _spike_rows(x: NDArray[np.float64], threshold: float) -> NDArray[np.intp]:
    """Indices i where x[i] jumps away from both neighbours, in opposite directions.

    A jump counts when it exceeds ``threshold`` robust standard deviations of the first difference.
    """
    d = np.diff(x)
    if d.size < 3:
        return np.zeros(0, dtype=np.intp)
    sigma = 1.4826 * float(np.median(np.abs(d - np.median(d))))
    if sigma == 0.0:
        sigma = float(np.std(d)) or 1.0
    d1, d2 = d[:-1], d[1:]
    big = (np.abs(d1) > threshold * sigma) & (np.abs(d2) > threshold * sigma) & (np.sign(d1) != np.sign(d2))
    return np.nonzero(big)[0] + 1


def read_csv(
    path: str | os.PathLike[str],
    *,
    units: Mapping[str, str] | str | None = None,
    step: float | None = None,
    max_gap: float = 1.5,
    spike_threshold: float | None = 10.0,
) -> TrackIrregularities:
    """Read a measured track: ``distance`` and any irregularities or per-rail positions.

    Parameters
    ----------
    path : str or PathLike
        CSV file; the header names the columns, each with its length unit in brackets
        (``distance [m]``, ``alignment [mm]``, ``left_lateral [in]``) unless ``units`` gives it.
    units : Mapping[str, str] or str, optional
        Units of columns whose header has none (keys: column names; values: keys of
        :data:`LENGTH_UNITS`), or one unit for all of them.
    step : float, optional
        Resample onto this uniform step [m] (default: the median spacing of the file).
    max_gap : float
        A spacing above ``max_gap`` times the median spacing is a gap (error) [-].
    spike_threshold : float or None
        A sample jumping away from both neighbours by more than this many robust standard
        deviations of the first difference is a spike (error); ``None`` disables the check.

    Returns
    -------
    TrackIrregularities
        On the uniform grid, in metres; per-rail columns are converted to the four irregularities.

    Raises
    ------
    InvalidInputError
        Naming the line of the file for non-monotonic distance, gaps, NaN, spikes, unreadable
        numbers; naming the column for unknown quantities or units.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise InvalidInputError(f"cannot read track file {str(p)!r}: {exc.strerror}") from None
    rows = [r for r in csv.reader(text.splitlines())]
    # Skip comment lines starting with '#'; keep the file line numbers for messages.
    numbered = [(i + 1, r) for i, r in enumerate(rows) if r and not r[0].lstrip().startswith("#")]
    if len(numbered) < 3:
        raise InvalidInputError(f"{p.name}: expected a header and at least two data rows")
    _, header = numbered[0]
    given = {n: units for n in ("distance", *CHANNELS, *RAIL_CHANNELS)} if isinstance(units, str) else units
    cols = _parse_header(header, given or {})
    data = np.empty((len(numbered) - 1, len(cols)))
    for r, (line, row) in enumerate(numbered[1:]):
        if len(row) != len(cols):
            raise InvalidInputError(f"{p.name} line {line}: {len(row)} values, expected {len(cols)}")
        for c, v in enumerate(row):
            try:
                data[r, c] = float(v)
            except ValueError:
                raise InvalidInputError(
                    f"{p.name} line {line}, column {cols[c][0]!r}: {v!r} is not a number"
                ) from None
            if not math.isfinite(data[r, c]):
                raise InvalidInputError(
                    f"{p.name} line {line}, column {cols[c][0]!r}: value {v!r} is not finite"
                )
    lines = np.array([ln for ln, _ in numbered[1:]])
    values = {name: data[:, i] * f for i, (name, f) in enumerate(cols)}
    x = values.pop("distance")
    dx = np.diff(x)
    bad = np.nonzero(dx <= 0)[0]
    if bad.size:
        i = int(bad[0]) + 1
        raise InvalidInputError(
            f"{p.name} line {lines[i]}: distance {x[i]:.6g} m is not above the previous {x[i - 1]:.6g} m "
            "(distance must increase strictly)"
        )
    h = float(np.median(dx))
    gaps = np.nonzero(dx > max_gap * h)[0]
    if gaps.size:
        i = int(gaps[0])
        raise InvalidInputError(
            f"{p.name} lines {lines[i]}-{lines[i + 1]}: gap of {dx[i]:.6g} m in distance "
            f"(median spacing {h:.6g} m, max_gap = {max_gap} spacings)"
        )
    if spike_threshold is not None:
        for name, series in values.items():
            spikes = _spike_rows(series, spike_threshold)
            if spikes.size:
                i = int(spikes[0])
                raise InvalidInputError(
                    f"{p.name} line {lines[i]}, column {name!r}: spike ({series[i]:.6g} m against neighbours "
                    f"{series[i - 1]:.6g} and {series[i + 1]:.6g} m; spike_threshold = {spike_threshold})"
                )
    rail = [c for c in RAIL_CHANNELS if c in values]
    if rail:
        if len(rail) != 4:
            raise InvalidInputError(
                f"per-rail columns need all four of {', '.join(RAIL_CHANNELS)}; got {', '.join(rail)}"
            )
        direct = [c for c in CHANNELS if c in values]
        if direct:
            raise InvalidInputError(
                f"give per-rail positions or irregularities, not both (also got {', '.join(direct)})"
            )
        values = rails_to_irregularities(*(values.pop(c) for c in RAIL_CHANNELS))
    channels = {c: values[c] for c in CHANNELS if c in values}
    if not channels:
        raise InvalidInputError(
            f"{p.name}: no irregularity column (expected any of {', '.join(CHANNELS + RAIL_CHANNELS)})"
        )
    track = TrackIrregularities(x, channels, h)
    if step is not None or np.max(np.abs(dx - h)) > 1e-9 * max(h, abs(x[-1])):
        track = track.resample(h if step is None else step)
    return track
