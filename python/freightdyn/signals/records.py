"""Multichannel test records: reading, calibration, model variables, windows, statistics, plots.

A :class:`Record` holds equally sampled channels (1-D float arrays of one length) with a sampling
rate ``fs`` [Hz], a start time ``t0`` [s] and a unit string per channel. Records come from CSV
(:func:`read_csv`), HDF5 (:func:`read_hdf5`, needs ``h5py``) or NetCDF (:func:`read_netcdf`, needs
``netCDF4``); both are in the optional extra ``freightdyn[io]``. :func:`read` picks by extension.

The report's first processing step (chapter 4, "Data Handling") was: convert to engineering units
(:meth:`Record.calibrate`), combine channels into "model variables" (:meth:`Record.combine`, e.g.
truck lateral and warp from wheel-to-rail displacement transducers), compute statistics
(:func:`statistics`) and plot time histories (:func:`plot_time_histories`).
"""

from __future__ import annotations

import csv
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy import signal as sps

from freightdyn._args import finite
from freightdyn.errors import FreightDynError, InvalidInputError
from freightdyn.signals._checks import FloatArray, positive, sampling_rate, series

__all__ = [
    "Record",
    "Statistics",
    "plot_time_histories",
    "read",
    "read_csv",
    "read_hdf5",
    "read_netcdf",
    "statistics",
]

#: Column names taken as the time column [s] when none is named.
TIME_NAMES = ("time", "t", "time_s", "Time")

_UNIT_RE = re.compile(r"^\s*(.*?)\s*\[(.*)\]\s*$")


@dataclass
class Record:
    """Equally sampled channels of a test record.

    Parameters
    ----------
    channels
        Channel name -> samples (1-D, all of one length).
    fs
        Sampling rate [Hz].
    units
        Channel name -> unit string (missing names get ``""``).
    t0
        Time of the first sample [s].
    """

    channels: dict[str, FloatArray]
    fs: float
    units: dict[str, str] = field(default_factory=dict)
    t0: float = 0.0

    def __post_init__(self) -> None:
        self.fs = sampling_rate(self.fs)
        self.t0 = finite("t0", self.t0)
        if not self.channels:
            raise InvalidInputError("a record needs at least one channel")
        n = None
        chans: dict[str, FloatArray] = {}
        for name, x in self.channels.items():
            a = np.asarray(x, dtype=np.float64)
            if a.ndim != 1:
                raise InvalidInputError(f"channel {name!r} must be 1-D, got shape {a.shape}")
            if n is not None and a.size != n:
                raise InvalidInputError(f"channel {name!r} has {a.size} samples, the others {n}")
            n = a.size
            chans[name] = a
        self.channels = chans
        self.units = {k: self.units.get(k, "") for k in chans}

    @property
    def n(self) -> int:
        """Number of samples per channel."""
        return next(iter(self.channels.values())).size

    @property
    def time(self) -> FloatArray:
        """Sample times [s]."""
        return self.t0 + np.arange(self.n) / self.fs

    @property
    def duration(self) -> float:
        """Record length n/fs [s]."""
        return self.n / self.fs

    def __getitem__(self, name: str) -> FloatArray:
        """The samples of channel ``name``; an unknown name lists the known ones."""
        try:
            return self.channels[name]
        except KeyError:
            known = ", ".join(self.channels)
            raise InvalidInputError(f"no channel {name!r} in the record; channels: {known}") from None

    def channel(self, name: str, *, min_length: int = 8) -> FloatArray:
        """Channel ``name`` checked for analysis: finite, not constant, at least ``min_length`` samples."""
        return series(f"channel {name!r}", self[name], min_length=min_length)

    def calibrate(
        self,
        gain: Mapping[str, float] | None = None,
        offset: Mapping[str, float] | None = None,
        units: Mapping[str, str] | None = None,
    ) -> Record:
        """Engineering units: ``value = gain * raw + offset`` per named channel; a new record.

        Parameters
        ----------
        gain
            Channel -> gain [engineering unit per raw unit] (default 1).
        offset
            Channel -> offset [engineering unit] (default 0).
        units
            Channel -> the new unit string.
        """
        gain, offset, units = dict(gain or {}), dict(offset or {}), dict(units or {})
        for key in (*gain, *offset, *units):
            self[key]
        chans = {
            k: finite(f"gain[{k}]", gain.get(k, 1.0)) * x + finite(f"offset[{k}]", offset.get(k, 0.0))
            for k, x in self.channels.items()
        }
        return Record(chans, self.fs, {**self.units, **units}, self.t0)

    def combine(
        self, variables: Mapping[str, Mapping[str, float]], units: Mapping[str, str] | None = None
    ) -> Record:
        """Model variables as linear combinations of channels; a new record with only those.

        Parameters
        ----------
        variables
            New name -> {channel: coefficient}; e.g. truck lateral as the mean of the two axles'
            wheel-to-rail displacements ``{"truck_lateral": {"y_front": 0.5, "y_rear": 0.5}}``
            and warp (their difference over the wheelbase [1/m]).
        units
            New name -> unit string (default: the unit of the first channel used).
        """
        units = dict(units or {})
        out: dict[str, FloatArray] = {}
        out_units: dict[str, str] = {}
        for name, coeffs in variables.items():
            if not coeffs:
                raise InvalidInputError(f"model variable {name!r} has no channels")
            acc = np.zeros(self.n)
            for ch, c in coeffs.items():
                acc = acc + finite(f"coefficient of {ch!r} in {name!r}", c) * self[ch]
            out[name] = acc
            out_units[name] = units.get(name, self.units[next(iter(coeffs))])
        return Record(out, self.fs, out_units, self.t0)

    def window(self, start: float | None = None, end: float | None = None) -> Record:
        """The part with ``start <= t < end`` [s] (times as in :attr:`time`); a new record."""
        t = self.time
        lo = 0 if start is None else int(np.searchsorted(t, finite("start", start) - 0.5 / self.fs))
        hi = self.n if end is None else int(np.searchsorted(t, finite("end", end) - 0.5 / self.fs))
        if hi - lo < 2:
            raise InvalidInputError(
                f"window start={start} s, end={end} s leaves {max(hi - lo, 0)} samples of the record "
                f"[{t[0]:.6g}, {t[-1]:.6g}] s"
            )
        return Record(
            {k: x[lo:hi].copy() for k, x in self.channels.items()}, self.fs, self.units, float(t[lo])
        )

    def resample(self, fs: float) -> Record:
        """Resampled to ``fs`` [Hz] by polyphase filtering (:func:`scipy.signal.resample_poly`)."""
        fs = positive("fs", fs, "Hz")
        from fractions import Fraction

        ratio = Fraction(fs / self.fs).limit_denominator(1000)
        if ratio.numerator == 0 or not math.isclose(float(ratio), fs / self.fs, rel_tol=1e-6):
            raise InvalidInputError(
                f"fs = {fs} Hz is not a ratio p/q (q <= 1000) of the record's {self.fs} Hz"
            )
        chans = {
            k: np.asarray(sps.resample_poly(x, ratio.numerator, ratio.denominator), dtype=np.float64)
            for k, x in self.channels.items()
        }
        return Record(chans, self.fs * float(ratio), self.units, self.t0)

    def detrend(self, kind: str = "linear") -> Record:
        """Mean (``"constant"``) or least-squares line (``"linear"``) removed from every channel."""
        if kind not in ("constant", "linear"):
            raise InvalidInputError(f"detrend kind must be 'constant' or 'linear', got {kind!r}")
        chans = {k: np.asarray(sps.detrend(x, type=kind), dtype=np.float64) for k, x in self.channels.items()}
        return Record(chans, self.fs, self.units, self.t0)

    def select(self, names: Sequence[str]) -> Record:
        """Only the channels ``names``, in that order."""
        return Record({k: self[k] for k in names}, self.fs, {k: self.units[k] for k in names}, self.t0)


def _time_fs(name: str, t: FloatArray) -> tuple[float, float]:
    """Start time and sampling rate from a time column, which must be equally spaced."""
    if t.size < 2:
        raise InvalidInputError(f"time column {name!r} has {t.size} samples")
    t = series(f"time column {name!r}", t, min_length=2)
    dt = np.diff(t)
    step = float(np.median(dt))
    if step <= 0 or np.max(np.abs(dt - step)) > 1e-3 * step:
        raise InvalidInputError(
            f"time column {name!r} is not equally spaced (steps {dt.min():.6g} to {dt.max():.6g} s); "
            "resample it before the analysis"
        )
    return float(t[0]), 1.0 / step


def _assemble(
    columns: dict[str, FloatArray],
    units: dict[str, str],
    fs: float | None,
    time_column: str | None,
    source: str,
) -> Record:
    tname = time_column
    if tname is None:
        tname = next((n for n in TIME_NAMES if n in columns), None)
    elif tname not in columns:
        raise InvalidInputError(f"{source}: no time column {tname!r}; columns: {', '.join(columns)}")
    t0 = 0.0
    if tname is not None:
        t0, fs_t = _time_fs(tname, columns.pop(tname))
        units.pop(tname, None)
        if fs is not None and not math.isclose(fs, fs_t, rel_tol=1e-3):
            raise InvalidInputError(f"fs = {fs} Hz disagrees with the time column's {fs_t:.6g} Hz")
        fs = fs_t
    if fs is None:
        raise InvalidInputError(f"{source}: no time column; give the sampling rate fs [Hz]")
    if not columns:
        raise InvalidInputError(f"{source}: no data channels")
    return Record(columns, fs, units, t0)


def read_csv(path: str | Path, *, fs: float | None = None, time_column: str | None = None) -> Record:
    """A record from a CSV file with a header row of channel names.

    A name may carry its unit in brackets (``truck_lateral [m]``). A column named ``time`` (or
    ``t``, or ``time_column``) gives the times [s], which must be equally spaced; without one the
    sampling rate ``fs`` [Hz] is needed. Lines starting with ``#`` are comments.
    """
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
    except OSError as exc:
        raise InvalidInputError(f"cannot read {path}: {exc.strerror}") from exc
    if len(lines) < 2:
        raise InvalidInputError(f"{path}: needs a header row and at least one row of data")
    names, units = [], {}
    for h in next(csv.reader([lines[0]])):
        m = _UNIT_RE.match(h)
        name = (m.group(1) if m else h).strip()
        names.append(name)
        if m:
            units[name] = m.group(2).strip()
    try:
        data = np.loadtxt(lines[1:], delimiter=",", dtype=np.float64, ndmin=2)
    except ValueError:
        # Empty fields (missing samples) become NaN, which the analyses then refuse by index.
        try:
            rows = list(csv.reader(lines[1:]))
            data = np.array(
                [[float(v) if v.strip() else math.nan for v in r] for r in rows], dtype=np.float64
            )
        except ValueError as exc:
            raise InvalidInputError(f"{path}: a value is not a number ({exc})") from exc
    if data.ndim != 2 or data.shape[1] != len(names):
        raise InvalidInputError(f"{path}: every row needs {len(names)} values")
    cols = {n: data[:, i].copy() for i, n in enumerate(names)}
    return _assemble(cols, units, fs, time_column, str(path))


def read_hdf5(
    path: str | Path, *, group: str = "/", fs: float | None = None, time_column: str | None = None
) -> Record:
    """A record from the 1-D datasets of an HDF5 group (needs ``h5py``: ``freightdyn[io]``).

    Each dataset is a channel; its ``units`` attribute is the unit. The sampling rate comes from a
    time dataset (as in :func:`read_csv`), else from the group attribute ``fs`` [Hz], else ``fs``.
    """
    try:
        import h5py
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise FreightDynError("reading HDF5 needs h5py: pip install 'freightdyn[io]'") from exc
    cols: dict[str, FloatArray] = {}
    units: dict[str, str] = {}
    try:
        with h5py.File(path, "r") as f:
            g = f[group]
            for name, ds in g.items():
                if isinstance(ds, h5py.Dataset) and ds.ndim == 1:
                    cols[name] = np.asarray(ds[()], dtype=np.float64)
                    u = ds.attrs.get("units")
                    if u is not None:
                        units[name] = u.decode() if isinstance(u, bytes) else str(u)
            if fs is None and "fs" in g.attrs:
                fs = float(g.attrs["fs"])
    except (OSError, KeyError) as exc:
        raise InvalidInputError(f"cannot read group {group!r} of {path}: {exc}") from exc
    return _assemble(cols, units, fs, time_column, str(path))


def read_netcdf(path: str | Path, *, fs: float | None = None, time_column: str | None = None) -> Record:
    """A record from the 1-D variables of a NetCDF file (needs ``netCDF4``: ``freightdyn[io]``).

    Each 1-D variable is a channel with its ``units`` attribute; the coordinate variable ``time``
    (or ``time_column``) gives the times [s]; else the global attribute ``fs`` [Hz], else ``fs``.
    """
    try:
        import netCDF4
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise FreightDynError("reading NetCDF needs netCDF4: pip install 'freightdyn[io]'") from exc
    cols: dict[str, FloatArray] = {}
    units: dict[str, str] = {}
    try:
        with netCDF4.Dataset(str(path), "r") as ds:
            ds.set_auto_mask(False)
            for name, var in ds.variables.items():
                if var.ndim == 1:
                    cols[name] = np.asarray(var[:], dtype=np.float64)
                    if "units" in var.ncattrs():
                        units[name] = str(var.getncattr("units"))
            if fs is None and "fs" in ds.ncattrs():
                fs = float(ds.getncattr("fs"))
    except OSError as exc:
        raise InvalidInputError(f"cannot read {path}: {exc}") from exc
    return _assemble(cols, units, fs, time_column, str(path))


def read(path: str | Path, *, fs: float | None = None, time_column: str | None = None) -> Record:
    """A record from CSV (``.csv``, ``.txt``), HDF5 (``.h5``, ``.hdf5``) or NetCDF (``.nc``) by extension."""
    suffix = Path(path).suffix.lower()
    if suffix in (".h5", ".hdf5", ".hdf"):
        return read_hdf5(path, fs=fs, time_column=time_column)
    if suffix in (".nc", ".nc4", ".cdf"):
        return read_netcdf(path, fs=fs, time_column=time_column)
    if suffix in (".csv", ".txt", ".dat", ""):
        return read_csv(path, fs=fs, time_column=time_column)
    raise InvalidInputError(f"unknown record format {suffix!r} of {path}; use .csv, .h5 or .nc")


@dataclass(frozen=True)
class Statistics:
    """Amplitude statistics of one channel (in the channel's unit).

    Attributes
    ----------
    mean, std, rms, minimum, maximum
        Sample mean, standard deviation (ddof=1), RMS, extremes [unit].
    edges
        Histogram bin edges [unit], length ``bins + 1``.
    counts
        Samples per bin.
    density
        Probability density per bin [1/unit] (integrates to 1).
    distribution
        Empirical probability distribution P(x <= edges[i+1]) [-].
    """

    mean: float
    std: float
    rms: float
    minimum: float
    maximum: float
    edges: FloatArray
    counts: FloatArray
    density: FloatArray
    distribution: FloatArray

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return {
            "mean": self.mean,
            "std": self.std,
            "rms": self.rms,
            "minimum": self.minimum,
            "maximum": self.maximum,
            "edges": self.edges.tolist(),
            "counts": self.counts.tolist(),
            "density": self.density.tolist(),
            "distribution": self.distribution.tolist(),
        }


def statistics(x: ArrayLike, bins: int = 50) -> Statistics:
    """Mean, standard deviation, histogram, probability density and distribution of ``x``."""
    a = series("x", x, min_length=2, allow_constant=True)
    if isinstance(bins, bool) or not isinstance(bins, int) or bins < 1:
        raise InvalidInputError(f"bins must be a positive integer, got {bins!r}")
    counts, edges = np.histogram(a, bins=bins)
    widths = np.diff(edges)
    density = counts / (a.size * widths)
    return Statistics(
        mean=float(a.mean()),
        std=float(a.std(ddof=1)),
        rms=float(np.sqrt(np.mean(a * a))),
        minimum=float(a.min()),
        maximum=float(a.max()),
        edges=edges.astype(np.float64),
        counts=counts.astype(np.float64),
        density=density.astype(np.float64),
        distribution=(np.cumsum(counts) / a.size).astype(np.float64),
    )


def plot_time_histories(
    record: Record, names: Sequence[str] | None = None, *, shade: Sequence[tuple[float, float]] = ()
) -> Any:
    """One panel per channel against time [s]; ``shade`` marks intervals (e.g. hunting bursts) [s]."""
    from freightdyn._plotting import pyplot

    plt = pyplot()
    names = list(names or record.channels)
    fig, axes = plt.subplots(len(names), 1, sharex=True, figsize=(8, 1.8 + 1.6 * len(names)), squeeze=False)
    t = record.time
    for ax, name in zip(axes[:, 0], names, strict=True):
        ax.plot(t, record[name], lw=0.6)
        for a, b in shade:
            ax.axvspan(a, b, color="tab:red", alpha=0.15, lw=0)
        ax.set_ylabel(f"{name} [{record.units.get(name, '')}]")
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    fig.tight_layout()
    return fig
