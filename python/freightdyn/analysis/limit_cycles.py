"""Limit cycles: the quasi-linear (harmonic-balance) curve and exact periodic orbits.

Two methods, both in the Rust core:

* :func:`quasi_linear` — the report's quasi-linear analysis
  (``crates/freightdyn-core/src/analysis/quasilinear.rs``): every nonlinear element replaced by its
  describing function at its own amplitude, taken from the critical mode shape and iterated to
  consistency; the amplitude–speed curve traced by continuation in amplitude; a cycle is stable
  when ∂Re λ/∂A < 0 at fixed speed. Points A (lowest speed of any cycle) and B (highest speed of
  a stable cycle) as in the report's Figure 2-4.
* :func:`continuation` — exact periodic orbits of the nonlinear model
  (``analysis/periodic.rs``): shooting on the simulator (RK4, period and initial state unknown,
  phase condition on the reference coordinate's velocity), pseudo-arclength continuation in speed
  through folds, Floquet multipliers from the monodromy matrix; folds and period doublings
  located. Models with stick/slip friction are taken: rigid sliders by the event-located
  integrator, Jenkins elements (every friction joint of the freight-car presets) with their
  slider positions as further shooting unknowns after [q, q̇]; a joint stuck over the whole orbit
  is held fixed (see ``docs/validation/limit_cycles.md``).

Amplitudes are of the reference coordinate, by default the lateral coordinate of the first
wheel/rail element (the leading wheelset) [m]. A branch that stops early raises
:class:`~freightdyn.errors.ConvergenceError` whose ``partial`` attribute holds the branch found up
to there.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from freightdyn import _args, _core
from freightdyn.errors import CancelledError, ConvergenceError, FreightDynError, InvalidInputError
from freightdyn.models.description import Linearization, Model

__all__ = [
    "BranchPoint",
    "LimitCycleBranch",
    "continuation",
    "plot_limit_cycles",
    "quasi_linear",
    "simulated_cycle",
]

FloatArray = npt.NDArray[np.float64]
#: Periods a simulated start is flowed in the shooting's own integrator before the first
#: correction (the simulation's state carries no Jenkins slider positions; a stable cycle's settle).
SETTLE_PERIODS = 3
BoolArray = npt.NDArray[np.bool_]
ComplexArray = npt.NDArray[np.complex128]


@dataclass(frozen=True)
class BranchPoint:
    """A point of extreme speed on a branch (the report's point A or B).

    Attributes:
        speed: forward speed [m/s].
        amplitude: amplitude of the reference coordinate there [m].
        fold: True at a fold of the branch (an interior extremum of the speed); False at an end of
            the traced branch or of a plateau.
    """

    speed: float
    amplitude: float
    fold: bool


@dataclass(frozen=True)
class LimitCycleBranch:
    """A traced branch of limit cycles.

    Attributes:
        method: ``"quasi-linear"`` or ``"continuation"``.
        reference: name of the reference coordinate whose amplitude is given.
        speed: forward speed V [m/s], shape (p,).
        amplitude: amplitude of the reference coordinate [m], shape (p,).
        frequency: cycle frequency [Hz], shape (p,).
        stable: whether each cycle is stable, shape (p,).
        floquet_max: largest modulus of the non-trivial Floquet multipliers [-] (continuation;
            NaN for the quasi-linear method), shape (p,).
        growth_slope: ∂Re λ/∂A at fixed speed [1/(s·m)] (quasi-linear; NaN for continuation).
        multipliers: Floquet multipliers, shape (p, 2n + j) with j the model's Jenkins friction
            elements (continuation; empty otherwise).
        elements: names of the nonlinear elements whose amplitudes follow the mode (quasi-linear).
        element_amplitudes: their amplitudes [m], shape (p, k) (quasi-linear; empty otherwise).
        point_a: lowest speed at which a cycle exists, or None.
        point_b: highest speed of a stable cycle, or None.
        folds: located folds (speed [m/s], amplitude [m]) (continuation).
        period_doublings: located period doublings (speed [m/s], amplitude [m]) (continuation).
    """

    method: Literal["quasi-linear", "continuation"]
    reference: str
    speed: FloatArray
    amplitude: FloatArray
    frequency: FloatArray
    stable: BoolArray
    floquet_max: FloatArray
    growth_slope: FloatArray
    multipliers: ComplexArray
    elements: tuple[str, ...]
    element_amplitudes: FloatArray
    point_a: BranchPoint | None
    point_b: BranchPoint | None
    folds: tuple[tuple[float, float], ...]
    period_doublings: tuple[tuple[float, float], ...]

    def __len__(self) -> int:
        return int(self.speed.size)


def _compiled(model: Model | _core.CompiledModel) -> _core.CompiledModel:
    return model if isinstance(model, _core.CompiledModel) else model.compile()


def _point(p: tuple[float, float, bool] | None) -> BranchPoint | None:
    return None if p is None else BranchPoint(speed=p[0], amplitude=p[1], fold=p[2])


def _raise_partial(error: tuple[str, str] | None, branch: LimitCycleBranch) -> None:
    """Raise the error a branch stopped with, the branch attached as ``partial``."""
    if error is None:
        return
    name, message = error
    if name == "ConvergenceError":
        err = ConvergenceError(message)
        err.partial = branch
        raise err
    if name == "CancelledError":
        cancelled = CancelledError(message)
        cancelled.partial = branch
        raise cancelled
    if len(branch):
        # A failure after the first point ended the branch (e.g. a corrector's trial orbit left a
        # geometry table): the branch stopped early, the points found are kept.
        stopped = ConvergenceError(f"the branch stopped after {len(branch)} points: {message}")
        stopped.partial = branch
        raise stopped
    from freightdyn import errors

    cls = getattr(errors, name, FreightDynError)
    raise cls(message)


def _check_common(amplitude_max: float, speed_min: float, speed_max: float) -> tuple[float, float, float]:
    a = _args.positive("amplitude_max", amplitude_max, "m")
    lo = _args.positive("speed_min", speed_min, "m/s")
    hi = _args.positive("speed_max", speed_max, "m/s")
    if not hi > lo:
        raise InvalidInputError(f"speed_max = {hi:g} m/s: must be > speed_min = {lo:g} m/s")
    return a, lo, hi


def quasi_linear(
    model: Model | _core.CompiledModel,
    *,
    reference: str | None = None,
    amplitude_min: float = 1e-4,
    amplitude_max: float = 0.02,
    amplitude_step: float = 2.5e-4,
    speed_min: float = 1.0,
    speed_max: float = 100.0,
    speed_guess: float | None = None,
    linearization: Linearization | None = None,
) -> LimitCycleBranch:
    """The quasi-linear limit-cycle curve amplitude vs speed, by continuation in amplitude.

    Parameters
    ----------
    model : Model or CompiledModel
        The vehicle model.
    reference : str, optional
        DOF or element whose amplitude is A; default the lateral coordinate of the first
        wheel/rail element (the leading wheelset).
    amplitude_min, amplitude_max : float
        Amplitude range of the branch [m].
    amplitude_step : float
        Initial amplitude step [m] (adapts between 1/64 and 2 times this).
    speed_min, speed_max : float
        Speed range searched [m/s].
    speed_guess : float, optional
        Speed to start the first point's search from [m/s]; default the quasi-linear critical
        speed at ``amplitude_min``.
    linearization : Linearization, optional
        Overrides, and the operating point of elements the mode shape does not set.

    Returns
    -------
    LimitCycleBranch
        Points in order along the branch, with points A and B: increasing amplitude, except past a
        fold in amplitude, which the analysis passes by pseudo-arclength steps in (amplitude,
        speed) (the element amplitudes' fixed point is solved by substitution and, where that
        diverges or contracts slowly, by Newton's method).

    Raises
    ------
    InvalidInputError
        Bad ranges or reference.
    ConvergenceError
        The branch stopped early; ``partial`` holds the points found.
    """
    amax, lo, hi = _check_common(amplitude_max, speed_min, speed_max)
    amin = _args.positive("amplitude_min", amplitude_min, "m")
    step = _args.positive("amplitude_step", amplitude_step, "m")
    if not amax > amin:
        raise InvalidInputError(f"amplitude_max = {amax:g} m: must be > amplitude_min = {amin:g} m")
    _args.work("quasi-linear amplitude steps", (amax - amin) / step, 1e5, "use a larger amplitude_step")
    guess = None if speed_guess is None else _args.positive("speed_guess", speed_guess, "m/s")
    lin = (linearization or Linearization()).to_json()
    d: dict[str, Any] = _core.model_limit_cycles_quasilinear(
        _compiled(model), reference, amin, amax, step, lo, hi, guess, lin
    )
    n = len(d["speed"])
    branch = LimitCycleBranch(
        method="quasi-linear",
        reference=str(d["reference"]),
        speed=np.asarray(d["speed"], dtype=np.float64),
        amplitude=np.asarray(d["amplitude"], dtype=np.float64),
        frequency=np.asarray(d["frequency"], dtype=np.float64) / (2.0 * np.pi),
        stable=np.asarray(d["stable"], dtype=np.bool_),
        floquet_max=np.full(n, np.nan),
        growth_slope=np.asarray(d["growth_slope"], dtype=np.float64),
        multipliers=np.empty((n, 0), dtype=np.complex128),
        elements=tuple(d["elements"]),
        element_amplitudes=np.asarray(d["element_amplitudes"], dtype=np.float64),
        point_a=_point(d["point_a"]),
        point_b=_point(d["point_b"]),
        folds=(),
        period_doublings=(),
    )
    _raise_partial(d["error"], branch)
    return branch


def _extreme(
    speed: FloatArray,
    amplitude: FloatArray,
    mask: BoolArray,
    folds: tuple[tuple[float, float], ...],
    low: bool,
) -> BranchPoint | None:
    """The lowest (or highest) speed over the masked points, or a located fold beyond it."""
    if not mask.any():
        return None
    idx = np.flatnonzero(mask)
    k = idx[np.argmin(speed[idx])] if low else idx[np.argmax(speed[idx])]
    best = BranchPoint(speed=float(speed[k]), amplitude=float(amplitude[k]), fold=False)
    for s, a in folds:
        if (low and s <= best.speed + 1e-9 * s) or (not low and s >= best.speed - 1e-9 * s):
            near = np.argmin(np.abs(amplitude - a))
            if mask[near]:
                best = BranchPoint(speed=s, amplitude=a, fold=True)
    return best


def continuation(
    model: Model | _core.CompiledModel,
    *,
    reference: str | None = None,
    start_amplitude: float = 0.015,
    amplitude_step: float = 5e-4,
    speed_min: float = 1.0,
    speed_max: float = 100.0,
    steps_per_period: int = 1000,
    max_points: int = 40,
    step: float = 0.05,
    directions: tuple[int, ...] = (-1, 1),
    linearization: Linearization | None = None,
    start_speed: float | None = None,
    settle: float = 20.0,
    settle_step: float = 1e-4,
) -> LimitCycleBranch:
    """Exact periodic orbits continued in speed, with their Floquet multipliers.

    The first orbit is the quasi-linear cycle of amplitude ``start_amplitude`` corrected by
    shooting, or with ``start_speed`` the cycle a simulation settles on at that speed (from a
    lateral disturbance ``start_amplitude`` of the leading wheelset, after ``settle``: a start on a
    stable cycle the quasi-linear curve may not reach; on the 5 DOF freight car's flange-bounded
    cycles the shooting does not converge, see ``docs/validation/limit_cycles.md``); from there the
    branch is followed towards lower and then higher speed.

    Parameters
    ----------
    model : Model or CompiledModel
        The vehicle model (friction elements included).
    reference : str, optional
        DOF or element whose amplitude is measured (and whose velocity is zero at the phase
        point); default the leading wheelset's lateral coordinate.
    start_amplitude : float
        Amplitude of the quasi-linear cycle the continuation starts from [m].
    amplitude_step : float
        Amplitude step of the quasi-linear branch to that start [m].
    speed_min, speed_max : float
        The continuation stops outside this range [m/s].
    steps_per_period : int
        RK4 steps per period of the shooting integration.
    max_points : int
        Orbits per direction (the start included).
    step : float
        Initial pseudo-arclength step in scaled unknowns [-].
    directions : tuple of int
        Directions in speed to follow: -1 (down), +1 (up) or both.
    linearization : Linearization, optional
        As for :func:`quasi_linear` (the start point only).
    start_speed : float, optional
        Start from the cycle simulated at this speed [m/s] instead of the quasi-linear cycle
        (:func:`simulated_cycle`; the default reference only).
    settle : float
        With ``start_speed``: simulated time before the cycle is taken [s].
    settle_step : float
        With ``start_speed``: the simulation's step [s].

    Returns
    -------
    LimitCycleBranch
        Orbits ordered along the branch, with ``floquet_max``, ``multipliers``, ``folds`` and
        ``period_doublings``; point A is the lowest speed reached (a fold if located), point B the
        highest speed of a stable orbit.

    Raises
    ------
    InvalidInputError
        Bad arguments; with ``start_speed``, no sustained cycle in the simulation.
    InvalidModelError
        The model cannot be simulated (a singular mass matrix).
    ConvergenceError
        The branch stopped early; ``partial`` holds the orbits found.
    """
    a0, lo, hi = _check_common(start_amplitude, speed_min, speed_max)
    astep = _args.positive("amplitude_step", amplitude_step, "m")
    n_steps = _args.integer("steps_per_period", steps_per_period, 8, 1_000_000)
    points = _args.integer("max_points", max_points, 1, 100_000)
    ds = _args.positive("step", step, "")
    if not directions or any(d not in (-1, 1) for d in directions):
        raise InvalidInputError(f"directions = {directions!r}: give -1, +1 or both")
    lin = (linearization or Linearization()).to_json()
    compiled = _compiled(model)
    reference_name = reference or ""
    parts: list[dict[str, Any]] = []
    error: tuple[str, str] | None = None
    start: tuple[FloatArray, float, float] | None = None
    if start_speed is not None:
        if reference is not None:
            raise InvalidInputError(
                f"reference = {reference!r}: a start from a simulated cycle (start_speed) measures the "
                "leading wheelset; leave reference out"
            )
        v0 = _args.positive("start_speed", start_speed, "m/s")
        state, period = simulated_cycle(compiled, v0, initial_amplitude=a0, settle=settle, step=settle_step)
        start = (state, period, v0)
    for direction in directions:
        if start is None:
            d: dict[str, Any] = _core.model_limit_cycles_continuation(
                compiled, reference, a0, astep, lo, hi, lin, n_steps, points, ds, float(direction)
            )
        else:
            d = _core.model_limit_cycles_continuation_from(
                compiled,
                reference,
                start[0].tolist(),
                start[1],
                start[2],
                SETTLE_PERIODS,
                lo,
                hi,
                n_steps,
                points,
                ds,
                float(direction),
            )
        parts.append(d)
        if d["error"] is not None and error is None:
            error = d["error"]

    def cat(key: str) -> Any:
        arrays = []
        for i, d in enumerate(parts):
            a = np.asarray(d[key])
            if i == 0 and len(parts) > 1:
                a = a[::-1]
            elif i > 0:
                a = a[1:]  # the shared start point
            arrays.append(a)
        return np.concatenate(arrays) if arrays else np.empty(0)

    speed = np.asarray(cat("speed"), dtype=np.float64)
    amplitude = np.asarray(cat("amplitude"), dtype=np.float64)
    stable = np.asarray(cat("stable"), dtype=np.bool_)
    folds = tuple((float(s), float(a)) for d in parts for s, a in d["folds"])
    pds = tuple((float(s), float(a)) for d in parts for s, a in d["period_doublings"])
    multipliers = np.asarray(cat("multipliers"), dtype=np.complex128)
    if parts:
        reference_name = str(parts[0]["reference"])
    branch = LimitCycleBranch(
        method="continuation",
        reference=reference_name,
        speed=speed,
        amplitude=amplitude,
        frequency=np.asarray(cat("frequency"), dtype=np.float64) / (2.0 * np.pi),
        stable=stable,
        floquet_max=np.asarray(cat("floquet_max"), dtype=np.float64),
        growth_slope=np.full(speed.size, np.nan),
        multipliers=multipliers,
        elements=(),
        element_amplitudes=np.empty((speed.size, 0)),
        point_a=_extreme(speed, amplitude, np.ones(speed.size, dtype=np.bool_), folds, low=True),
        point_b=_extreme(speed, amplitude, stable, folds, low=False),
        folds=folds,
        period_doublings=pds,
    )
    _raise_partial(error, branch)
    return branch


def simulated_cycle(
    model: Model | _core.CompiledModel,
    speed: float,
    *,
    initial_amplitude: float = 5e-3,
    settle: float = 20.0,
    step: float = 1e-4,
    sustain: float = 0.99,
) -> tuple[FloatArray, float]:
    """A point of the cycle a simulation settles on, as a start for :func:`continuation`.

    Simulates ``settle`` seconds at constant ``speed`` from a lateral disturbance of the leading
    wheelset and takes the state at the last maximum of its lateral displacement.

    Parameters
    ----------
    model : Model or CompiledModel
        The vehicle model.
    speed : float
        Forward speed [m/s].
    initial_amplitude : float
        Lateral disturbance of the leading wheelset at the start [m].
    settle : float
        Simulated time [s].
    step : float
        Simulation step [s] (RK4 with located events).
    sustain : float
        The last cycle's amplitude must be at least this fraction of the one five cycles before
        (a decaying motion is no cycle) [-].

    Returns
    -------
    tuple
        (state [q, q̇] in the model's DOF order [m, rad, m/s, rad/s], period of the last cycle
        [s]).

    Raises
    ------
    InvalidInputError
        Bad arguments, or no sustained cycle (at least 1e-4 m) after ``settle``, or the run stopped.
    """
    from freightdyn.hunting import cycle_measures, leading_wheelset
    from freightdyn.simulation import simulate

    v = _args.positive("speed", speed, "m/s")
    a0 = _args.positive("initial_amplitude", initial_amplitude, "m")
    t_end = _args.positive("settle", settle, "s")
    h = _args.positive("step", step, "s")
    compiled = _compiled(model)
    k, dof, coef = leading_wheelset(compiled)
    r = simulate(compiled, v, duration=t_end, step=h, decimation=1, initial={dof: a0 / coef})
    if r.stopped_by is not None:
        raise InvalidInputError(f"the simulation at speed = {v:g} m/s stopped: {r.stopped_by.message}")
    y = r.wheelset_lateral[:, k]
    cm = cycle_measures(r.time, y)
    if len(cm) < 6 or cm.amplitude[-1] < 1e-4 or cm.amplitude[-1] < sustain * cm.amplitude[-6]:
        raise InvalidInputError(
            f"no sustained limit cycle at speed = {v:g} m/s after settle = {t_end:g} s "
            f"({len(cm)} cycles): a lower speed, a larger initial_amplitude or a longer settle"
        )
    period = 1.0 / float(cm.frequency[-1])
    last = r.time >= r.time[-1] - period
    i = int(np.flatnonzero(last)[np.argmax(y[last])])
    state = np.concatenate([r.displacement[i], r.velocity[i]]).astype(np.float64)
    return state, period


def plot_limit_cycles(
    branches: list[LimitCycleBranch], *, speed_unit: str = "m/s", amplitude_unit: str = "mm"
) -> Any:
    """A figure like the report's Figure 2-4: limit-cycle amplitude vs speed.

    Stable cycles are drawn solid, unstable ones dashed, points A and B marked. Needs matplotlib
    (the ``plot`` extra).

    Parameters
    ----------
    branches : list of LimitCycleBranch
        The branches to draw, one colour each.
    speed_unit : str
        ``"m/s"``, ``"mph"`` or ``"km/h"``.
    amplitude_unit : str
        ``"mm"``, ``"m"`` or ``"in"``.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    from freightdyn._plotting import pyplot
    from freightdyn.commands.stability import SPEED_UNITS

    plt = pyplot()
    fv = SPEED_UNITS[speed_unit]
    fa = {"mm": 1e-3, "m": 1.0, "in": 0.0254}[amplitude_unit]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for k, b in enumerate(branches):
        color = f"C{k}"
        v, a = b.speed / fv, b.amplitude / fa
        for stable_part, style in ((True, "-"), (False, "--")):
            y = np.where(b.stable == stable_part, a, np.nan)
            label = f"{b.method}, {'stable' if stable_part else 'unstable'}"
            ax.plot(v, y, style, color=color, label=label)
        for name, p in (("A", b.point_a), ("B", b.point_b)):
            if p is not None:
                ax.plot(p.speed / fv, p.amplitude / fa, "o", color=color)
                ax.annotate(
                    f"{name}", (p.speed / fv, p.amplitude / fa), textcoords="offset points", xytext=(5, 5)
                )
    ax.set_xlabel(f"speed [{speed_unit}]")
    ax.set_ylabel(f"limit-cycle amplitude [{amplitude_unit}]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig
