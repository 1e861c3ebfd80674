"""Nonlinear time-domain simulation of any model: the digital replacement of the report's hybrid computer.

:func:`simulate` integrates a model (a :class:`~freightdyn.models.Model` or its compiled form) from
its elements' force laws in the Rust core (``freightdyn_core::analysis::run``): rigid sliders'
stick/slip located within the step, Jenkins sliders, the nonlinear wheel/rail element with its
geometry tables and creep law, track irregularities applied at each wheelset with its delay.
:func:`simulate_batch` runs many (model, spec) pairs across cores; each result equals the serial
run bit for bit. The GIL is released; Ctrl-C stops a run or batch and keeps what finished
(:class:`~freightdyn.errors.CancelledError` with ``partial``).

A run is a :class:`RunSpec`:

* speed: a constant [m/s], a :class:`SpeedRamp` or :class:`SpeedSteps`;
* initial state: ``initial`` and ``initial_velocity`` by DOF name [m], [rad], [m/s], [rad/s];
* :class:`Forcer`: a force or torque along a coordinate (DOF name → coefficient), rising over
  ``rise``, held, released at ``release`` — the report's hydraulic truck forcer is a torque
  between truck and car body, ``{"front_truck.yaw": 1, "body.yaw": -1}``;
* :class:`Dither`: every friction break-out F becomes F·(1 + a·sin 2πft) (the report's
  "Suspension Dither");
* track: a :class:`~freightdyn.track.TrackIrregularities` (alignment, cross_level, gauge [m]);
  the leading wheelset starts ``track_start`` [m] into it (default: the car's wheelbase spread, so
  that the last wheelset starts at the first sample);
* derailment checks: Nadal's limit exceeded for ``nadal_time`` [s] (flange angle, friction), wheel
  lift; divergence (a wheelset beyond its geometry table, a non-finite state, ``divergence_limit``).
  A run that derails or diverges stops with its results up to there and ``stopped_by`` set;
  nothing kept is NaN.

The explicit methods need a step inside their stability region: the step is checked before the
run against an estimate from the eigenvalues of the linearised model
(:func:`stable_step`: the centred linearisation, the friction joints stuck and every geometry-table
segment, flange root included); a larger one is an :class:`~freightdyn.errors.InvalidInputError`
naming the state that sets the limit.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from freightdyn import _core
from freightdyn._args import finite, non_negative, positive
from freightdyn._io import atomic_path, atomic_write
from freightdyn.errors import FreightDynError, InvalidInputError
from freightdyn.models import Model
from freightdyn.track import TrackIrregularities

__all__ = [
    "METHODS",
    "WHEEL_CHANNELS",
    "Dither",
    "Forcer",
    "RunEvent",
    "RunSpec",
    "SimulationResult",
    "SpeedRamp",
    "SpeedSteps",
    "simulate",
    "simulate_batch",
    "stable_step",
]

FloatArray = NDArray[np.float64]

#: Integration methods: classical RK4 (switches seen at step ends), RK4 with located events
#: (order 4 through stick/slip), semi-implicit Euler with located events (order 1, cheap, one
#: force evaluation per step), and the adaptive error-controlled Dormand–Prince 5(4) pair with
#: located events (``rtol``, ``atol``; recorded every ``step * decimation``).
METHODS: tuple[str, ...] = ("rk4-events", "rk4", "semi-implicit-euler", "dopri5")

#: The fixed-step methods (those with a stability limit on the step).
FIXED_STEP_METHODS: tuple[str, ...] = ("rk4-events", "rk4", "semi-implicit-euler")

#: Per-wheel channels (name → unit) of :attr:`SimulationResult.wheels`.
WHEEL_CHANNELS: dict[str, str] = dict(
    zip(_core.SIMULATION_WHEEL_CHANNELS, _core.SIMULATION_WHEEL_UNITS, strict=True)
)

#: Channels that need the wheel/rail elements' axle loads (absent from results without them).
_LOAD_CHANNELS = ("normal_force", "vertical_force", "l_over_v", "unloading")


@dataclass(frozen=True)
class SpeedRamp:
    """A speed ramp.

    ``start_speed`` [m/s] until ``start`` [s], linear to ``end_speed`` [m/s] at ``end`` [s], then held.
    """

    start_speed: float
    end_speed: float
    start: float
    end: float


@dataclass(frozen=True)
class SpeedSteps:
    """Speed ``speeds[i]`` [m/s] from ``times[i]`` [s] (``times[0] = 0``, increasing) to the next time."""

    times: tuple[float, ...]
    speeds: tuple[float, ...]


@dataclass(frozen=True)
class Forcer:
    """A prescribed force [N] or torque [N·m] along a coordinate over a time window.

    Parameters
    ----------
    coordinate : Mapping[str, float]
        DOF name → coefficient (a torque between truck and car body: truck yaw +1, body yaw −1).
    force : float
        Held force P [N] or moment [N·m]; it adds +Jᵀ·P to the generalised forces.
    release : float
        Release time [s] (the force is zero from then on).
    start : float
        Start of the rise [s] (default 0).
    rise : float
        Rise time [s] (default 0.5 s; 0 is a step).
    """

    coordinate: Mapping[str, float]
    force: float
    release: float
    start: float = 0.0
    rise: float = 0.5


@dataclass(frozen=True)
class Dither:
    """Dither of the friction break-outs.

    Every break-out F becomes F·(1 + ``amplitude``·sin(2π·``frequency``·t)); amplitude [-],
    frequency [Hz].
    """

    amplitude: float
    frequency: float


@dataclass(frozen=True)
class RunSpec:
    """What to run (see the module docstring).

    Parameters
    ----------
    speed : float or SpeedRamp or SpeedSteps
        Forward speed [m/s].
    duration : float
        Duration [s].
    step : float
        Fixed step [s] (default 1e-4 s); for ``"dopri5"`` the base of the recording grid (samples
        every ``step * decimation``, which is also its largest step).
    method : str
        One of :data:`METHODS` (default ``"rk4-events"``).
    rtol : float
        Relative tolerance of ``"dopri5"`` [-] (default 1e-6).
    atol : float
        Absolute tolerance of ``"dopri5"``, in state units [m], [rad], [m/s], [rad/s] (default 1e-9).
    decimation : int
        Record every ``decimation``-th step (default 10). Derailment and divergence events are
        checked at every step whatever the decimation, their time located within the step.
    initial, initial_velocity : Mapping[str, float]
        Initial displacements [m], [rad] and velocities [m/s], [rad/s] by DOF name (default rest).
    forcers : Sequence[Forcer]
        Prescribed forces.
    dither : Dither, optional
        Break-out dither.
    track : TrackIrregularities, optional
        Track irregularities (alignment, cross_level, gauge; profile is not used by the lateral
        models).
    track_start : float, optional
        Track distance of the leading wheelset at t = 0 [m].
    nadal_time : float
        Time Nadal's limit must be exceeded to count as a derailment [s] (default 0.05).
    nadal_friction : float
        Friction coefficient of Nadal's formula [-] (default 0.5).
    flange_angle : float, optional
        Flange angle of Nadal's formula [rad] (default: the geometry tables' largest contact
        angle, else 75°).
    stop_on_derailment : bool
        Stop at a derailment event (default True).
    divergence_limit : float, optional
        A wheelset lateral displacement beyond this stops the run [m].
    check_stability : bool
        Refuse a step above the estimated stability limit (default True).
    """

    speed: float | SpeedRamp | SpeedSteps
    duration: float
    step: float = 1e-4
    method: str = "rk4-events"
    rtol: float = 1e-6
    atol: float = 1e-9
    decimation: int = 10
    initial: Mapping[str, float] = field(default_factory=dict)
    initial_velocity: Mapping[str, float] = field(default_factory=dict)
    forcers: Sequence[Forcer] = ()
    dither: Dither | None = None
    track: TrackIrregularities | None = None
    track_start: float | None = None
    nadal_time: float = 0.05
    nadal_friction: float = 0.5
    flange_angle: float | None = None
    stop_on_derailment: bool = True
    divergence_limit: float | None = None
    check_stability: bool = True

    def steps(self) -> int:
        """Number of steps of the run."""
        return round(self.duration / self.step)

    def to_json(self, dof_names: Sequence[str]) -> str:
        """The run as the core reads it (DOF names resolved against ``dof_names``)."""
        index = {d: i for i, d in enumerate(dof_names)}

        def dof(name: str, what: str) -> int:
            if name not in index:
                raise InvalidInputError(
                    f"{what}: unknown DOF {name!r}; the model's DOFs are {', '.join(dof_names)}"
                )
            return index[name]

        if isinstance(self.speed, SpeedRamp):
            r = self.speed
            speed: dict[str, Any] = {
                "kind": "ramp",
                "from": finite("speed ramp start_speed", r.start_speed, "m/s"),
                "to": finite("speed ramp end_speed", r.end_speed, "m/s"),
                "start": finite("speed ramp start", r.start, "s"),
                "end": finite("speed ramp end", r.end, "s"),
            }
        elif isinstance(self.speed, SpeedSteps):
            speed = {
                "kind": "steps",
                "times": [finite("speed step time", t, "s") for t in self.speed.times],
                "speeds": [finite("speed step speed", v, "m/s") for v in self.speed.speeds],
            }
        else:
            speed = {"kind": "constant", "value": positive("speed", self.speed, "m/s")}
        if self.method not in METHODS:
            raise InvalidInputError(f"method = {self.method!r}: expected one of {', '.join(METHODS)}")
        dec = self.decimation
        if isinstance(dec, bool) or not isinstance(dec, int) or dec < 1:
            raise InvalidInputError(f"decimation = {dec!r} must be an integer >= 1")
        dist: dict[int, list[float]] = {}
        for name, v in self.initial.items():
            dist.setdefault(dof(name, "initial"), [0.0, 0.0])[0] = finite(f"initial[{name!r}]", v)
        for name, v in self.initial_velocity.items():
            dist.setdefault(dof(name, "initial_velocity"), [0.0, 0.0])[1] = finite(
                f"initial_velocity[{name!r}]", v
            )
        forcers = []
        for f in self.forcers:
            forcers.append(
                {
                    "coordinate": [
                        (dof(n, "forcer coordinate"), finite(f"forcer coefficient of {n!r}", c))
                        for n, c in f.coordinate.items()
                    ],
                    "force": finite("forcer force", f.force, "N or N·m"),
                    "start": finite("forcer start", f.start, "s"),
                    "rise": non_negative("forcer rise", f.rise, "s"),
                    "release": finite("forcer release", f.release, "s"),
                }
            )
        track: dict[str, Any] | None = None
        if self.track is not None:
            chans = {
                c: s for c, s in self.track.channels.items() if c in ("alignment", "cross_level", "gauge")
            }
            if not chans:
                raise InvalidInputError(
                    "the track has none of alignment, cross_level, gauge (profile alone does not "
                    "excite the lateral models)"
                )
            grid = np.asarray(self.track.distance, dtype=np.float64)
            if grid.size >= 2 and not np.allclose(np.diff(grid), self.track.step, rtol=1e-6, atol=1e-12):
                raise InvalidInputError(
                    "the track's distance is not uniform with its step (a gap?); "
                    "resample it with TrackIrregularities.resample"
                )
            track = {"step": positive("track step", self.track.step, "m")}
            for c, series in chans.items():
                arr = np.asarray(series, dtype=np.float64)
                if not np.isfinite(arr).all():
                    raise InvalidInputError(f"the track's {c} has non-finite samples (a gap in the record?)")
                track[c] = arr.tolist()
        spec = {
            "speed": speed,
            "duration": positive("duration", self.duration, "s"),
            "step": positive("step", self.step, "s"),
            "method": self.method,
            "rtol": positive("rtol", self.rtol),
            "atol": positive("atol", self.atol),
            "decimation": dec,
            "disturbances": [(i, d[0], d[1]) for i, d in sorted(dist.items())],
            "forcers": forcers,
            "dither": None
            if self.dither is None
            else (
                finite("dither amplitude", self.dither.amplitude),
                finite("dither frequency", self.dither.frequency, "Hz"),
            ),
            "track": track,
            "track_start": None if self.track_start is None else finite("track_start", self.track_start, "m"),
            "nadal_time": non_negative("nadal_time", self.nadal_time, "s"),
            "nadal_friction": non_negative("nadal_friction", self.nadal_friction),
            "flange_angle": None
            if self.flange_angle is None
            else positive("flange_angle", self.flange_angle, "rad"),
            "stop_on_derailment": bool(self.stop_on_derailment),
            "divergence_limit": None
            if self.divergence_limit is None
            else positive("divergence_limit", self.divergence_limit, "m"),
            "check_stability": bool(self.check_stability),
        }
        return json.dumps(spec, allow_nan=False)


@dataclass(frozen=True)
class RunEvent:
    """An event of a run.

    ``kind`` (``nadal``, ``wheel_lift``, ``divergence``), ``time`` [s],
    ``wheelset`` (index among :attr:`SimulationResult.wheelset_names`) and ``wheel`` (0 right,
    1 left) when one, ``value`` (L/V [-], vertical force [N] or displacement [m]), ``message``.
    """

    kind: str
    time: float
    wheelset: int | None
    wheel: int | None
    value: float
    message: str


def _event(d: Mapping[str, Any]) -> RunEvent:
    return RunEvent(
        str(d["kind"]), float(d["time"]), d["wheelset"], d["wheel"], float(d["value"]), str(d["message"])
    )


@dataclass(frozen=True)
class SimulationResult:
    """The results of one run: numpy arrays with names and units.

    Attributes
    ----------
    time : ndarray
        Sample times [s], shape (rows,).
    displacement, velocity : ndarray
        Every DOF [m] or [rad] and its rate [m/s] or [rad/s], shape (rows, n), columns
        :attr:`dof_names`.
    speed, distance : ndarray
        Forward speed [m/s] and travelled distance [m], shape (rows,).
    element_forces : ndarray
        Every element's force, shape (rows, elements), columns :attr:`element_names`: a
        one-coordinate element's force along its coordinate [N] or [N·m] (a stuck slider's holding
        force), a wheel/rail element's lateral force on its wheelset [N].
    wheelset_lateral : ndarray
        Each wheel/rail element's lateral coordinate y [m], shape (rows, wheelsets).
    wheels : dict[str, ndarray]
        Per-wheel channels of :data:`WHEEL_CHANNELS`, each of shape (rows, wheelsets, 2) (wheel
        0 right, 1 left); the load channels only when every wheel/rail element has an axle load.
    events : list[RunEvent]
        Every event in time order.
    stopped_by : RunEvent or None
        The event that stopped the run.
    cancelled : bool
        Whether the run was cancelled (Ctrl-C) before its end.
    method : str
        Integration method used.
    step : float
        Step used [s].
    stable_step : float or None
        The estimated stability limit of the method [s].
    steps : int
        Steps integrated.
    """

    dof_names: tuple[str, ...]
    element_names: tuple[str, ...]
    wheelset_names: tuple[str, ...]
    time: FloatArray
    displacement: FloatArray
    velocity: FloatArray
    speed: FloatArray
    distance: FloatArray
    element_forces: FloatArray
    wheelset_lateral: FloatArray
    wheels: dict[str, FloatArray]
    events: list[RunEvent]
    stopped_by: RunEvent | None
    cancelled: bool
    method: str
    step: float
    stable_step: float | None
    steps: int

    def dof(self, name: str) -> FloatArray:
        """The displacement history of DOF ``name`` [m] or [rad]."""
        if name not in self.dof_names:
            raise InvalidInputError(f"unknown DOF {name!r}; the model's DOFs are {', '.join(self.dof_names)}")
        return self.displacement[:, self.dof_names.index(name)]

    @property
    def leading_wheelset(self) -> int:
        """Index of the leading wheel/rail element (the first one; the builders list the leading first)."""
        return 0

    def columns(self) -> dict[str, tuple[FloatArray, str]]:
        """Every channel as a flat column: name → (values of shape (rows,), unit)."""
        out: dict[str, tuple[FloatArray, str]] = {
            "time": (self.time, "s"),
            "speed": (self.speed, "m/s"),
            "distance": (self.distance, "m"),
        }
        for j, d in enumerate(self.dof_names):
            unit = "rad" if _is_angle(d) else "m"
            out[d] = (self.displacement[:, j], unit)
        for j, d in enumerate(self.dof_names):
            unit = "rad/s" if _is_angle(d) else "m/s"
            out[f"{d}.rate"] = (self.velocity[:, j], unit)
        for j, e in enumerate(self.element_names):
            out[f"force.{e}"] = (self.element_forces[:, j], "N or N·m")
        for k, w in enumerate(self.wheelset_names):
            out[f"{w}.y"] = (self.wheelset_lateral[:, k], "m")
            for name, a in self.wheels.items():
                for side, s in ((0, "right"), (1, "left")):
                    out[f"{w}.{s}.{name}"] = (a[:, k, side], WHEEL_CHANNELS[name])
        return out

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Write every column (:meth:`columns`) to a CSV with ``name [unit]`` headers, atomically."""
        cols = self.columns()
        data = np.column_stack([v for v, _ in cols.values()]) if self.time.size else np.empty((0, len(cols)))
        with atomic_write(path, newline="") as fh:
            fh.write(",".join(f"{n} [{u}]" for n, (_, u) in cols.items()) + "\n")
            for row in data:
                fh.write(",".join(repr(float(v)) for v in row) + "\n")

    def attributes(self) -> dict[str, Any]:
        """Run metadata for file headers."""
        return {
            "method": self.method,
            "step": self.step,
            "stable_step": math.nan if self.stable_step is None else self.stable_step,
            "steps": self.steps,
            "cancelled": int(self.cancelled),
            "stopped_by": "" if self.stopped_by is None else self.stopped_by.message,
            "events": json.dumps([vars(e) for e in self.events]),
        }

    def to_netcdf(self, path: str | os.PathLike[str]) -> None:
        """Write a NetCDF-4 file: dimension ``time``, one variable per column with its ``units``."""
        try:
            import netCDF4
        except ImportError:
            raise FreightDynError("NetCDF output needs netCDF4: pip install 'freightdyn[io]'") from None
        with atomic_path(path) as tmp:
            ds = netCDF4.Dataset(str(tmp), "w", format="NETCDF4")
            try:
                ds.createDimension("time", self.time.size)
                for k, v in self.attributes().items():
                    ds.setncattr(k, v)
                for name, (values, unit) in self.columns().items():
                    var = ds.createVariable(name.replace("/", "_"), "f8", ("time",))
                    var.units = unit
                    var[:] = values
            finally:
                ds.close()

    def to_parquet(self, path: str | os.PathLike[str]) -> None:
        """Write a Parquet file (needs pyarrow): one column per channel, units in the field metadata."""
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            raise FreightDynError("Parquet output needs pyarrow: pip install pyarrow") from None
        cols = self.columns()
        fields = [pa.field(n, pa.float64(), metadata={"units": u}) for n, (_, u) in cols.items()]
        meta = {k: str(v) for k, v in self.attributes().items()}
        table = pa.Table.from_arrays(
            [pa.array(v) for v, _ in cols.values()], schema=pa.schema(fields, metadata=meta)
        )
        with atomic_path(path) as tmp:
            pq.write_table(table, str(tmp))

    def write(self, path: str | os.PathLike[str]) -> None:
        """Write by extension: ``.csv``, ``.nc`` (NetCDF) or ``.parquet``."""
        ext = Path(path).suffix.lower()
        if ext == ".csv":
            self.to_csv(path)
        elif ext in (".nc", ".nc4", ".netcdf"):
            self.to_netcdf(path)
        elif ext in (".parquet", ".pq"):
            self.to_parquet(path)
        else:
            raise InvalidInputError(
                f"output {str(path)!r}: unknown format {ext!r}; use .csv, .nc or .parquet"
            )


def _is_angle(dof: str) -> bool:
    last = dof.rsplit(".", 1)[-1]
    return last in ("yaw", "roll", "warp", "pitch", "torsion", "axle_torsion", "bending")


def _compiled(model: Model | _core.CompiledModel) -> _core.CompiledModel:
    return model if isinstance(model, _core.CompiledModel) else model.compile()


def _wheelset_names(model: _core.CompiledModel) -> tuple[str, ...]:
    desc = json.loads(model.to_json())
    return tuple(e["name"] for e in desc["elements"] if e["type"] == "wheel_rail")


def _result(model: _core.CompiledModel, raw: Mapping[str, Any]) -> SimulationResult:
    n = len(model.dof_names)
    state = np.asarray(raw["state"], dtype=np.float64)
    wheels_raw = np.asarray(raw["wheels"], dtype=np.float64)
    names = list(WHEEL_CHANNELS)
    wheels = {
        c: wheels_raw[..., i] for i, c in enumerate(names) if raw["has_loads"] or c not in _LOAD_CHANNELS
    }
    return SimulationResult(
        dof_names=tuple(model.dof_names),
        element_names=tuple(model.element_names),
        wheelset_names=_wheelset_names(model),
        time=np.asarray(raw["time"], dtype=np.float64),
        displacement=state[:, :n],
        velocity=state[:, n:],
        speed=np.asarray(raw["speed"], dtype=np.float64),
        distance=np.asarray(raw["distance"], dtype=np.float64),
        element_forces=np.asarray(raw["element_forces"], dtype=np.float64),
        wheelset_lateral=np.asarray(raw["wheelset_lateral"], dtype=np.float64),
        wheels=wheels,
        events=[_event(e) for e in raw["events"]],
        stopped_by=None if raw["stopped_by"] is None else _event(raw["stopped_by"]),
        cancelled=bool(raw["cancelled"]),
        method=str(raw["method"]),
        step=float(raw["step"]),
        stable_step=None if raw["stable_step"] is None else float(raw["stable_step"]),
        steps=int(raw["steps"]),
    )


ProgressCallback = Callable[[int, int], object]


def simulate_batch(
    runs: Sequence[tuple[Model | _core.CompiledModel, RunSpec]],
    *,
    threads: int = 0,
    progress: ProgressCallback | None = None,
) -> list[SimulationResult]:
    """Run many (model, spec) pairs across cores from one call.

    Parameters
    ----------
    runs : Sequence[tuple[Model or CompiledModel, RunSpec]]
        The runs (vary speeds, seeds of the track, parameters through the models).
    threads : int
        Worker threads (0: every core).
    progress : callable, optional
        Called as ``progress(done_steps, total_steps)`` now and then.

    Returns
    -------
    list[SimulationResult]
        In the order of ``runs``; each identical bit for bit to the same run alone.

    Raises
    ------
    InvalidInputError
        Bad input in any run (before anything runs).
    CancelledError
        Ctrl-C; ``partial`` is the list of results (``None`` for runs that had not started).
    """
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 0:
        raise InvalidInputError(f"threads = {threads!r} must be an integer >= 0 (0: every core)")
    compiled = [_compiled(m) for m, _ in runs]
    texts = [spec.to_json(c.dof_names) for c, (_, spec) in zip(compiled, runs, strict=True)]
    try:
        raw = _core.simulate_runs(compiled, texts, threads, progress)
    except FreightDynError as exc:
        partial = getattr(exc, "partial", None)
        if partial is not None:
            kept = [None if r is None else _result(c, r) for c, r in zip(compiled, partial, strict=True)]
            setattr(exc, "partial", kept)  # noqa: B010
        raise
    out = []
    for c, r in zip(compiled, raw, strict=True):
        if r is None:  # only a cancelled batch leaves runs out, and that raised above
            raise FreightDynError("internal error (please report): a run of the batch has no result")
        out.append(_result(c, r))
    return out


def simulate(
    model: Model | _core.CompiledModel,
    speed: float | SpeedRamp | SpeedSteps,
    *,
    duration: float,
    progress: ProgressCallback | None = None,
    **options: Any,
) -> SimulationResult:
    """Simulate one run of ``model``.

    Parameters
    ----------
    model : Model or CompiledModel
        Any model of the description (built-in vehicles, TOML files, builders).
    speed : float or SpeedRamp or SpeedSteps
        Forward speed [m/s].
    duration : float
        Duration [s].
    progress : callable, optional
        ``progress(done_steps, total_steps)``.
    **options
        The other fields of :class:`RunSpec` (step [s], method, decimation, initial,
        initial_velocity, forcers, dither, track, track_start, nadal_time [s], nadal_friction,
        flange_angle [rad], stop_on_derailment, divergence_limit [m], check_stability).

    Returns
    -------
    SimulationResult
    """
    try:
        spec = RunSpec(speed=speed, duration=duration, **options)
    except TypeError as exc:
        raise InvalidInputError(f"simulate: {exc}") from None
    return simulate_batch([(model, spec)], threads=1, progress=progress)[0]


def stable_step(model: Model | _core.CompiledModel, speed: float, method: str = "rk4-events") -> float | None:
    """The estimated largest stable step [s] of ``method`` at ``speed`` [m/s] (None: no limit).

    The smallest over the eigenvalues λ of several linearisations: the centred one (rigid sliders
    free), the friction joints stuck, and every segment of the geometry tables (the flange root
    included, docs/validation/simulation.md): RK4 needs ``|R(hλ)| ≤ 1`` for every λ, semi-implicit
    Euler ``h²|λ|² − 4h·Re λ ≤ 4``. A run's error names the state that sets the limit.
    """
    if method not in FIXED_STEP_METHODS:
        raise InvalidInputError(
            f"method = {method!r}: expected one of {', '.join(FIXED_STEP_METHODS)} "
            "(the adaptive dopri5 has no fixed-step limit)"
        )
    return _core.simulation_stable_step(_compiled(model), positive("speed", speed, "m/s"), method)
