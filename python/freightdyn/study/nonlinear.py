"""The nonlinear and random-response studies: Figures 2-4 to 2-7, the field-run analyses, dither.

Registered on import (after :mod:`freightdyn.study.studies`):

* ``limit-cycles`` (Figure 2-4): quasi-linear limit cycles of the 9 DOF hopper, with friction
  and with its friction replaced by equivalent viscous dampers; the exact continuation where it
  applies (the smooth equivalent-viscous car; the stick/slip cars are refused by it).
* ``simulated-limit-cycles`` (Figure 2-5): speed-stepping simulations of the 5 DOF half car,
  equivalent viscous damping against true Coulomb friction, points A and B of each.
* ``suspension-dither`` (chapter 3): the same sweeps with dithered break-out forces.
* ``random-response`` (Figure 2-6): response PSDs of the linearised 9 DOF car on random alignment.
* ``random-track-histories`` (Figure 2-7): the hopper at 34.3 mph on 0.04 in RMS alignment.
* ``field-runs`` (Figures 4-3 to 4-9, 5-4): simulated test runs analysed with
  :mod:`freightdyn.signals` as the report analysed its test data.

Every simulation uses the Rust simulator (:mod:`freightdyn.simulation`, RK4 with located
stick/slip events, step ``[simulation] step``); independent runs go through
:func:`~freightdyn.simulation.simulate_batch` (or a thread pool of speed sweeps), which releases the
GIL. The numbers beside the report's statements are in ``docs/validation/studies.md``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from functools import lru_cache
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from freightdyn import units
from freightdyn.errors import ConvergenceError, FreightDynError
from freightdyn.models import freight, presets
from freightdyn.models.description import Model
from freightdyn.study.config import StudyConfig
from freightdyn.study.registry import Comparison, Context, FigureResult, StudyResult, Table, register
from freightdyn.study.report import png
from freightdyn.track import TrackIrregularities

__all__ = ["FRICTION_TYPES", "equivalent_viscous", "random_alignment", "sweep_speeds"]

MPH = units.MPH  # [m/s per mph]
INCH = 0.0254  # [m per in]
FloatArray = npt.NDArray[np.float64]
T = TypeVar("T")
R = TypeVar("R")

#: Leading-wheelset lateral displacement that stops every simulated run [m]: the extent of the new
#: wheels' geometry tables (flange contact lies inside it); the presets with a constant conicity
#: (configurations 1-5, 8: the CN "Profile A" wheels have no public profile) have no flange, so
#: their hunting grows without bound and only this limit stops it (a divergence event).
FLANGE_LIMIT = 0.015


STEP_MARGIN = 0.9  # a run's step is at most this fraction of the simulator's stability limit


def run_step(cfg: StudyConfig, model: Model, lowest_speed: float) -> float:
    """The integration step [s] of the study's runs of ``model`` down to ``lowest_speed`` [m/s].

    ``[simulation] time_step`` divided by the smallest whole number that brings it to at most
    ``STEP_MARGIN`` times the simulator's stability limit at the lowest speed of the run
    (:func:`freightdyn.simulation.stable_step`: RK4's bound over the centred linearisation, the
    friction joints stuck and every geometry-table segment's flange contact; the limit falls with
    speed, the creep damping growing as 1/V). Configuration 6 keeps the configured 0.5 ms from about
    7.6 m/s up; the loaded configuration 7, whose flange-contact limit is 0.39 ms at 14 m/s and 0.22 ms
    at 8 m/s, gets an integer fraction of it, so that the recorded samples stay on the configured grid.
    """
    from freightdyn.simulation import stable_step

    h = cfg.simulation_time_step
    limit = stable_step(model, lowest_speed, "rk4-events")
    if limit is None or h <= STEP_MARGIN * limit:
        return h
    return h / math.ceil(h / (STEP_MARGIN * limit))


#: Element types replaced by :func:`equivalent_viscous`.
FRICTION_TYPES = ("coulomb_friction", "centerplate_friction", "jenkins_friction")


def _axes(nrows: int = 1, ncols: int = 1, size: tuple[float, float] = (7.0, 4.0)) -> tuple[Any, Any]:
    from freightdyn._plotting import pyplot

    fig, ax = pyplot().subplots(nrows, ncols, figsize=size, squeeze=False)
    return fig, ax


def _padded(data: Mapping[str, Any]) -> dict[str, npt.NDArray[Any]]:
    """Columns of unequal length padded with NaN to the longest (figure data are equal columns)."""
    cols = {k: np.asarray(v, dtype=np.float64).ravel() for k, v in data.items()}
    n = max((c.size for c in cols.values()), default=0)
    return {k: np.concatenate([c, np.full(n - c.size, np.nan)]) for k, c in cols.items()}


def _parallel(ctx: Context, fn: Callable[[T], R], items: Sequence[T]) -> list[R]:
    """``[fn(x) for x in items]``: on the Dask client if there is one, else on a thread pool.

    The simulator releases the GIL, so threads run the sweeps side by side; each result is the
    same as a serial run's.
    """
    if ctx.client is not None:
        return ctx.map(fn, items)
    workers = min(len(items), os.cpu_count() or 1)
    if workers < 2:
        return [fn(x) for x in items]
    with ThreadPoolExecutor(max_workers=workers) as pool:
        return list(pool.map(fn, items))


def _fmt(v: float, unit: str = "m/s") -> str:
    if not math.isfinite(v):
        return "none"
    return f"{v:.2f} {unit} ({v / MPH:.1f} mph)" if unit == "m/s" else f"{v:.3g} {unit}"


def sweep_speeds(triple: Sequence[float]) -> FloatArray:
    """The speeds [m/s] of ``[start, stop, step]`` (descending when start > stop), both ends kept."""
    a, b, h = (float(x) for x in triple)
    n = math.floor(abs(b - a) / abs(h) + 1e-9) + 1
    return np.asarray(a + math.copysign(abs(h), b - a) * np.arange(n), dtype=np.float64)


# -- Equivalent viscous damping ------------------------------------------------------------------


def equivalent_viscous(model: Model, speed: float = 20.0) -> Model:
    """``model`` with every friction element replaced by its equivalent linear damper and spring.

    Each friction element's gains are those the linear analysis uses (the Rust describing
    functions at the default :class:`~freightdyn.models.description.Linearization`: deflection
    amplitude 1/8 in, 2 Hz), read from the model's own matrices: the change of the damping and
    stiffness matrices when the element is removed, ΔC = c·J Jᵀ and ΔK = k·J Jᵀ for its coordinate
    row J, gives c [N·s/m] and k [N/m] (or per radian). The linearised matrices of the result equal
    the original's; nothing of a describing function is recomputed here.

    Parameters
    ----------
    model : Model
        A model whose friction elements have a ``deflection`` coordinate.
    speed : float
        Speed of the matrices [m/s] (the friction gains do not depend on it).

    Returns
    -------
    Model
        The smooth model (name suffixed ``_equivalent_viscous``).
    """
    d = model.to_dict()
    names = list(model.dof_names)
    _, c_all, k_all = model.matrices(speed)
    out: list[dict[str, Any]] = []
    for e in d["elements"]:
        if e.get("type") not in FRICTION_TYPES:
            out.append(e)
            continue
        rest = Model.from_dict({**d, "elements": [x for x in d["elements"] if x["name"] != e["name"]]})
        _, c0, k0 = rest.matrices(speed)
        j = np.zeros(len(names))
        for dof, coef in e["deflection"].items():
            j[names.index(dof)] = float(coef)
        norm = float(j @ j) ** 2
        c = float(j @ (c_all - c0) @ j) / norm
        k = float(j @ (k_all - k0) @ j) / norm
        defl = dict(e["deflection"])
        out.append(
            {"type": "damper", "name": f"{e['name']}.equivalent_damper", "deflection": defl, "damping": c}
        )
        if k != 0.0:
            out.append(
                {
                    "type": "spring",
                    "name": f"{e['name']}.equivalent_spring",
                    "deflection": defl,
                    "stiffness": k,
                }
            )
    return Model.from_dict({**d, "elements": out, "name": f"{d['name']}_equivalent_viscous"})


def _car(config: int, model: str) -> Model:
    return freight.build(presets.ln_hopper(config), model)


# -- Random track ----------------------------------------------------------------------------------

#: Wavelength band of the random alignment [m] and the spectrum giving its shape.
ALIGNMENT_BAND = (2.0, 100.0)
ALIGNMENT_SHAPE = "fra-class-4"


def random_alignment(length: float, rms: float, seed: int, step: float = 0.25) -> TrackIrregularities:
    """Random alignment of ``rms`` [m] over ``length`` [m]: FRA class 4's shape, 2–100 m, scaled.

    The report states only the RMS of its hybrid computer's alignment (0.04 in); the spectral
    shape is FRA class 4 alignment over wavelengths 2–100 m, the realisation (seed ``seed``)
    scaled to exactly ``rms``. Sampling step ``step`` [m].
    """
    from freightdyn.track import spectrum, synthesize

    n = math.ceil(length / step) + 1
    tr = synthesize(
        spectrum(ALIGNMENT_SHAPE),
        ("alignment",),
        length=n * step,
        step=step,
        seed=seed,
        wavelength_band=ALIGNMENT_BAND,
    )
    a = np.asarray(tr["alignment"], dtype=np.float64)
    a = a - a.mean()
    a *= rms / float(np.sqrt(np.mean(a * a)))
    return TrackIrregularities(np.asarray(tr.distance, dtype=np.float64), {"alignment": a}, tr.step)


def _track_length(speed: float, duration: float, model: Model) -> float:
    """Track needed by a run [m]: the distance travelled plus the car's wheelbase spread and a margin."""
    return speed * duration + 40.0


# -- Figure 2-4: quasi-linear limit cycles ------------------------------------------------------------


@dataclass(frozen=True)
class _Curve:
    label: str
    speed: FloatArray
    amplitude: FloatArray
    stable: npt.NDArray[np.bool_]
    point_a: tuple[float, float] | None
    point_b: tuple[float, float] | None
    note: str = ""


def _curve(label: str, branch: Any, note: str = "") -> _Curve:
    a = branch.point_a
    b = branch.point_b
    return _Curve(
        label,
        np.asarray(branch.speed, dtype=np.float64),
        np.asarray(branch.amplitude, dtype=np.float64),
        np.asarray(branch.stable, dtype=np.bool_),
        None if a is None else (float(a.speed), float(a.amplitude)),
        None if b is None else (float(b.speed), float(b.amplitude)),
        note,
    )


def _quasi_linear(label: str, model: Model, cfg: StudyConfig) -> _Curve:
    from freightdyn.analysis.limit_cycles import quasi_linear

    try:
        b = quasi_linear(
            model,
            amplitude_min=cfg.limit_cycles_amplitude_step,
            amplitude_max=cfg.limit_cycles_amplitude_max,
            amplitude_step=cfg.limit_cycles_amplitude_step,
            speed_min=cfg.v_min,
            speed_max=cfg.v_max,
        )
        return _curve(label, b)
    except ConvergenceError as exc:
        part: Any = exc.partial
        if part is None or len(part) == 0:
            raise
        return _curve(label, part, f"stopped early: {exc}")


def _plot_curves(curves: Sequence[_Curve]) -> Any:
    fig, ax = _axes(size=(8.0, 4.8))
    a0 = ax[0, 0]
    for k, c in enumerate(curves):
        col = f"C{k}"
        v, amp = c.speed / MPH, c.amplitude * 1e3
        a0.plot(v, np.where(c.stable, amp, np.nan), "-", color=col, label=f"{c.label}: stable")
        a0.plot(v, np.where(~c.stable, amp, np.nan), "--", color=col, label=f"{c.label}: unstable")
        a0.plot(v, amp, ".", color=col, ms=2)
        for name, p in (("A", c.point_a), ("B", c.point_b)):
            if p is not None:
                a0.plot(p[0] / MPH, p[1] * 1e3, "o", color=col)
                a0.annotate(name, (p[0] / MPH, p[1] * 1e3), textcoords="offset points", xytext=(4, 4))
    a0.set_xlabel("speed [mph]")
    a0.set_ylabel("leading wheelset limit-cycle amplitude [mm]")
    a0.grid(True, alpha=0.3)
    a0.legend(fontsize=7)
    fig.tight_layout()
    return fig


@register("limit-cycles", "Quasi-linear and continuation limit cycles", "Figure 2-4")
def limit_cycles_study(ctx: Context) -> StudyResult:
    """Quasi-linear curves of the 9 DOF hopper with friction and with equivalent viscous damping."""
    from freightdyn.analysis.limit_cycles import continuation

    cfg = ctx.config
    res = StudyResult()
    jobs: list[tuple[str, Model]] = []
    for c in cfg.limit_cycles_configurations:
        jobs.append((f"config {c}, friction", _car(c, "9dof")))
    c0 = cfg.limit_cycles_configurations[0]
    jobs.append((f"config {c0}, equivalent viscous", equivalent_viscous(_car(c0, "9dof"))))
    ctx.progress(f"limit-cycles: {len(jobs)} quasi-linear curves (9 DOF)")
    curves = _parallel(ctx, lambda job: _quasi_linear(job[0], job[1], cfg), jobs)
    exact: _Curve | None = None
    smooth_ql: _Curve | None = None
    refused = ""
    try:  # the exact continuation refuses stick/slip friction: say so with its own message
        continuation(_car(c0, "5dof"), max_points=1)
    except FreightDynError as exc:
        refused = str(exc)
    if cfg.limit_cycles_continuation_points > 0:
        ctx.progress("limit-cycles: exact continuation, equivalent-viscous 5 DOF car")
        smooth5 = equivalent_viscous(_car(c0, "5dof"))
        try:
            b = continuation(
                smooth5,
                start_amplitude=min(0.008, cfg.limit_cycles_amplitude_max),
                speed_min=cfg.v_min,
                speed_max=cfg.v_max,
                steps_per_period=400,
                max_points=cfg.limit_cycles_continuation_points,
            )
            exact = _curve(f"config {c0}, equivalent viscous, 5 DOF, exact orbits", b)
        except ConvergenceError as exc:
            partial: Any = exc.partial
            if partial is not None and len(partial) > 0:
                exact = _curve(f"config {c0}, 5 DOF exact orbits", partial, f"stopped early: {exc}")
        smooth_ql = _quasi_linear(f"config {c0}, equivalent viscous, 5 DOF", smooth5, cfg)
    shown = [*curves, *([exact] if exact is not None else [])]
    data: dict[str, Any] = {}
    for k, cv in enumerate(shown):
        data[f"curve{k}_speed_m_s"] = cv.speed
        data[f"curve{k}_amplitude_m"] = cv.amplitude
        data[f"curve{k}_stable"] = cv.stable.astype(np.float64)
    res.figures.append(
        FigureResult(
            "limit_cycles",
            "Limit-cycle amplitude vs speed, quasi-linear (9 DOF) and exact orbits (5 DOF, where "
            "they apply); " + "; ".join(f"curve{k} = {cv.label}" for k, cv in enumerate(shown)),
            png(_plot_curves(shown)),
            _padded(data),
        )
    )
    rows = []
    for cv in shown:
        rows.append(
            [
                cv.label,
                len(cv.speed),
                math.nan if cv.point_a is None else cv.point_a[0],
                math.nan if cv.point_a is None else 1e3 * cv.point_a[1],
                math.nan if cv.point_b is None else cv.point_b[0],
                math.nan if cv.point_b is None else 1e3 * cv.point_b[1],
                cv.note,
            ]
        )
    res.tables.append(
        Table(
            "Points A (lowest speed of a cycle) and B (highest speed of a stable cycle)",
            ["case", "points", "A [m/s]", "A amplitude [mm]", "B [m/s]", "B amplitude [mm]", "note"],
            rows,
        )
    )
    fr = curves[0]
    ev = curves[-1]
    ours = (
        f"{fr.label}: A = {_fmt(fr.point_a[0] if fr.point_a else math.nan)}, "
        f"B = {_fmt(fr.point_b[0] if fr.point_b else math.nan)}; {ev.label}: cycles from "
        f"{ev.speed.min():.2f} to {ev.speed.max():.2f} m/s over {1e3 * ev.amplitude.min():.1f}–"
        f"{1e3 * ev.amplitude.max():.1f} mm"
    )
    if exact is not None and smooth_ql is not None:
        ours += (
            f"; exact orbits of the equivalent-viscous 5 DOF car {exact.speed.min():.2f}–"
            f"{exact.speed.max():.2f} m/s against its quasi-linear curve "
            f"{smooth_ql.speed.min():.2f}–{smooth_ql.speed.max():.2f} m/s"
        )
    res.comparisons.append(
        Comparison(
            "Figure 2-4 (chapter 2, Quasi-Linear Analysis)",
            '"Results obtained via quasi-linear analysis for the limit cycle amplitude vs. speed '
            "relationships are shown in Figure 2-4 for the 9 DOF freight car model ... one sees the effect "
            'of varying wheel profiles and introducing suspension friction" (no numbers in the text)',
            ours,
            None,
            "friction makes the curve fall with amplitude (the wedges' describing-function damping falls "
            "as 1/A), so large cycles exist below the small-amplitude critical speed (point A below B); "
            "with equivalent viscous damping the only nonlinearity left is the wheel/rail geometry, "
            "nearly conical up to the flange, and the curve is a vertical line at the linear critical "
            "speed. The exact continuation does not apply to the stick/slip cars"
            + (f" (refused: {refused})" if refused else "")
            + "; it runs on the smooth equivalent-viscous car.",
        )
    )
    for cv in shown:
        if cv.note:
            res.notes.append(f"{cv.label}: {cv.note}")
    return res


# -- Figure 2-5 and dither: simulated limit cycles ------------------------------------------------


@dataclass(frozen=True)
class _Sweep:
    """One speed-stepping sweep (descending for A, ascending for B)."""

    speed: FloatArray
    amplitude: FloatArray
    frequency: FloatArray
    hunting: npt.NDArray[np.bool_]
    stopped: tuple[str, ...]


@dataclass(frozen=True)
class _Branch:
    """Point A from the descending sweep, point B from the ascending one."""

    label: str
    down: _Sweep
    up: _Sweep
    point_a: float
    point_b: float
    b_stopped: str


def _top_of_branch(s: _Sweep) -> tuple[float, str]:
    """Highest speed of the ascending sweep's hunting branch before it is first lost [m/s].

    Walking up from the first hunting speed, the branch ends at the first speed that diverges,
    derails or stops hunting; returns (the last hunting speed before it, what ended it).
    """
    top, why = math.nan, "the sweep's top"
    started = False
    for v, h, stop in zip(s.speed, s.hunting, s.stopped, strict=True):
        if h and not stop:
            top, started = float(v), True
        elif started:
            why = f"{stop or 'no hunting'} at {v:.1f} m/s"
            break
    return top, why


def _sweep(model: Model, speeds: FloatArray, cfg: StudyConfig, dither: tuple[float, float] | None) -> _Sweep:
    from freightdyn.hunting import limit_cycle_branch
    from freightdyn.simulation import Dither

    opts: dict[str, Any] = {
        "step": run_step(cfg, model, float(np.min(speeds))),
        "divergence_limit": FLANGE_LIMIT,
    }
    if dither is not None:
        opts["dither"] = Dither(dither[0], dither[1])
    b = limit_cycle_branch(
        model,
        speeds,
        dwell=cfg.simulation_dwell,
        window=cfg.simulation_window,
        threshold=cfg.simulation_threshold,
        **opts,
    )
    return _Sweep(b.speed, b.amplitude, b.frequency, b.hunting, tuple(b.stopped))


@lru_cache(maxsize=32)
def _branch_cached(
    cfg: StudyConfig, config: int, viscous: bool, dither: tuple[float, float] | None
) -> _Branch:
    """The sweeps of one case, kept for the run (the dither study's baseline is Figure 2-5's case)."""
    model = _car(config, "5dof")
    if viscous:
        model = equivalent_viscous(model)
    up = _sweep(model, sweep_speeds(cfg.simulation_up_speeds), cfg, dither)
    d0, d1, dh = cfg.simulation_down_speeds
    first = float(up.speed[up.hunting].min()) if up.hunting.any() else math.nan
    if math.isfinite(first) and first > d0:  # start the descent on the hunting branch
        d0 = first
    down = _sweep(model, sweep_speeds((d0, d1, dh)), cfg, dither)
    point_a = float(down.speed[down.hunting].min()) if down.hunting.any() else math.nan
    point_b, why = _top_of_branch(up)
    return _Branch("", down, up, point_a, point_b, why)


def _branches(
    ctx: Context, jobs: Sequence[tuple[int, bool, tuple[float, float] | None, str]]
) -> list[_Branch]:
    cfg = ctx.config
    done = _parallel(ctx, lambda j: _branch_cached(cfg, j[0], j[1], j[2]), list(jobs))
    return [replace(b, label=j[3]) for b, j in zip(done, jobs, strict=True)]


def _plot_branches(branches: Sequence[_Branch], title: str) -> Any:
    fig, ax = _axes(2, 1, (8.0, 6.5))
    for k, b in enumerate(branches):
        col = f"C{k}"
        for s, mark, part in ((b.down, "v-", "descending"), (b.up, "^:", "ascending")):
            ax[0, 0].plot(s.speed / MPH, s.amplitude * 1e3, mark, color=col, ms=3, label=f"{b.label}, {part}")
            ax[1, 0].plot(s.speed / MPH, s.frequency, mark, color=col, ms=3)
        for name, v in (("A", b.point_a), ("B", b.point_b)):
            if math.isfinite(v):
                ax[0, 0].axvline(v / MPH, color=col, ls="--", lw=0.8)
                ax[0, 0].annotate(f"{name}", (v / MPH, 1.0 + 1.5 * k), color=col)
    ax[0, 0].set_ylabel("leading wheelset amplitude [mm]")
    ax[0, 0].legend(fontsize=7)
    ax[0, 0].set_title(title, fontsize=9)
    ax[1, 0].set_ylabel("frequency [Hz]")
    ax[1, 0].set_xlabel("speed [mph]")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def _branch_data(branches: Sequence[_Branch]) -> dict[str, npt.NDArray[Any]]:
    data: dict[str, Any] = {}
    for k, b in enumerate(branches):
        for s, part in ((b.down, "down"), (b.up, "up")):
            data[f"case{k}_{part}_speed_m_s"] = s.speed
            data[f"case{k}_{part}_amplitude_m"] = s.amplitude
            data[f"case{k}_{part}_frequency_hz"] = s.frequency
            data[f"case{k}_{part}_hunting"] = s.hunting.astype(np.float64)
    return _padded(data)


def _branch_rows(branches: Sequence[_Branch]) -> list[list[Any]]:
    rows = []
    for b in branches:
        i = np.flatnonzero(b.down.speed == b.point_a)
        amp_a = float(b.down.amplitude[i[0]]) if i.size else math.nan
        f_a = float(b.down.frequency[i[0]]) if i.size else math.nan
        rows.append(
            [b.label, b.point_a, b.point_a / MPH, 1e3 * amp_a, f_a, b.point_b, b.point_b / MPH, b.b_stopped]
        )
    return rows


BRANCH_COLUMNS = [
    "case",
    "A [m/s]",
    "A [mph]",
    "amplitude at A [mm]",
    "frequency at A [Hz]",
    "B [m/s]",
    "B [mph]",
    "ascending branch ended by",
]


def _criterion(cfg: StudyConfig) -> str:
    d, u = cfg.simulation_down_speeds, cfg.simulation_up_speeds
    return (
        f"speed stepping with {cfg.simulation_dwell:g} s at each speed, each from the previous speed's final "
        f"state; hunting = final {cfg.simulation_window:g} s amplitude ≥ "
        f"{1e3 * cfg.simulation_threshold:g} mm "
        f"and sustained (freightdyn.hunting). A: lowest hunting speed of the descending sweep "
        f"{d[0]:g}→{d[1]:g} m/s by {d[2]:g} (started at the ascending sweep's first hunting speed when "
        "that is higher); B: top of the ascending sweep's branch {u[0]:g}→{u[1]:g} m/s by "
        f"{u[2]:g} before it diverges (wheelset beyond the ±15 mm geometry table: the flange climbed; the "
        f"presets carry no axle load, so Nadal's check is not available) — the report: \"This analysis "
        f'predicts derailment at higher speeds". RK4 with located stick/slip events, h = '
        f"{cfg.simulation_time_step:g} s, or the integer fraction of it that keeps a run within "
        f"{STEP_MARGIN:g} of the simulator's stability limit at its lowest speed."
    )


@register("simulated-limit-cycles", "Simulated limit cycles", "Figure 2-5")
def simulated_limit_cycles_study(ctx: Context) -> StudyResult:
    """5 DOF half car: equivalent viscous damping vs true Coulomb friction, points A and B."""
    from freightdyn.simulation import simulate

    cfg = ctx.config
    res = StudyResult()
    c = cfg.simulation_configuration
    ctx.progress(f"simulated-limit-cycles: configuration {c}, 5 DOF, Coulomb and equivalent viscous")
    coulomb, viscous = _branches(
        ctx, [(c, False, None, "Coulomb friction"), (c, True, None, "equivalent viscous damping")]
    )
    res.figures.append(
        FigureResult(
            "limit_cycles",
            f"Simulated limit cycles, 5 DOF half car, configuration {c}: case0 = Coulomb friction, "
            "case1 = equivalent viscous damping",
            png(_plot_branches([coulomb, viscous], f"configuration {c}, 5 DOF")),
            _branch_data([coulomb, viscous]),
        )
    )
    res.tables.append(Table("Points A and B", BRANCH_COLUMNS, _branch_rows([coulomb, viscous])))
    # The quasi-linear curves of the same two cars, beside the simulation.
    ql = []
    for label, m in (
        ("Coulomb friction", _car(c, "5dof")),
        ("equivalent viscous", equivalent_viscous(_car(c, "5dof"))),
    ):
        curve = _quasi_linear(label, m, cfg)
        ql.append(
            [label, curve.speed.min(), curve.speed.max(), curve.point_b[0] if curve.point_b else math.nan]
        )
    res.tables.append(
        Table(
            "Quasi-linear curves of the same 5 DOF cars (amplitude up to [limit_cycles] amplitude_max)",
            ["case", "lowest speed of a cycle [m/s]", "highest [m/s]", "highest stable [m/s]"],
            ql,
        )
    )
    # Step check: the flange-bounded cycle at the top of the descending sweep at h and h/5.
    v0 = float(sweep_speeds(cfg.simulation_down_speeds)[0])
    amps = []
    h0 = run_step(cfg, _car(c, "5dof"), v0)
    for h in (h0, h0 / 5.0):
        r = simulate(_car(c, "5dof"), v0, duration=5.0, step=h, initial={"truck.lateral": 5e-3})
        amps.append(float(np.abs(r.wheelset_lateral[r.time >= 3.0, 0]).max()))
    res.notes.append(
        f"Step check at {v0:g} m/s (5 s from a 5 mm disturbance): amplitude {1e3 * amps[0]:.4f} mm at "
        f"h = {h0:g} s, {1e3 * amps[1]:.4f} mm at h/5 "
        f"(relative difference {abs(amps[0] / amps[1] - 1):.1e})."
    )
    res.notes.append(_criterion(cfg))
    res.comparisons.append(
        Comparison(
            "Figure 2-5 (chapter 2, Nonlinear Analysis)",
            'two cases with the same vehicle parameters, "In one case equivalent viscous damping is used '
            "for Coulomb friction, while the actual Coulomb friction characteristics are used in the second "
            'case"; point A "the lowest speed that can sustain hunting", point B "the highest predicted '
            "speed at which stable limit cycles ... can exist. This analysis predicts derailment at higher "
            "speeds\" (the figure's values are not in the text)",
            f"Coulomb: A = {_fmt(coulomb.point_a)}, B = {_fmt(coulomb.point_b)}; equivalent viscous: "
            f"A = {_fmt(viscous.point_a)}, B = {_fmt(viscous.point_b)}",
            None,
            "with Coulomb friction hunting is sustained down to a lower speed than with its equivalent "
            "viscous damping (the friction's effective damping falls as the amplitude grows, so a large "
            "cycle survives where a small motion decays); both cycles are bounded by the flange (about "
            "12 mm) and end in flange climb at high speed. The equivalent damping is the linear "
            "analysis' (1/8 in, 2 Hz), which the report does not state for its case.",
        )
    )
    return res


@register("suspension-dither", "Suspension dither", "Chapter 3, Suspension Dither")
def dither_study(ctx: Context) -> StudyResult:
    """Points A and B of the 5 DOF car with and without dither of the friction break-out forces."""
    cfg = ctx.config
    res = StudyResult()
    cases: list[tuple[float, float] | None] = [None] + [
        (a, f) for a in cfg.dither_amplitudes for f in cfg.dither_frequencies
    ]
    jobs = []
    for c in cfg.dither_configurations:
        for d in cases:
            label = f"config {c}, " + ("no dither" if d is None else f"dither {d[0]:g} at {d[1]:g} Hz")
            jobs.append((c, False, d, label))
    ctx.progress(f"suspension-dither: {len(jobs)} sweep pairs (5 DOF)")
    branches = _branches(ctx, jobs)
    per = len(cases)
    fig, ax = _axes(1, 2, (10.0, 4.0))
    rows = []
    moved: list[tuple[bool, bool]] = []
    for i, c in enumerate(cfg.dither_configurations):
        group = branches[i * per : (i + 1) * per]
        base = group[0]
        x = np.arange(per)
        ax[0, 0].plot(x, [b.point_a / MPH for b in group], "o-", label=f"config {c}")
        ax[0, 1].plot(x, [b.point_b / MPH for b in group], "s-", label=f"config {c}")
        for b in group[1:]:
            moved.append((b.point_a > base.point_a, b.point_b > base.point_b))
        rows += _branch_rows(group)
    labels = ["none"] + [f"{d[0]:g}@{d[1]:g}Hz" for d in cases[1:] if d is not None]
    for a, what in ((ax[0, 0], "point A [mph]"), (ax[0, 1], "point B [mph]")):
        a.set_xticks(np.arange(per), labels, rotation=30, fontsize=8)
        a.set_xlabel("dither (amplitude @ frequency)")
        a.set_ylabel(what)
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    res.figures.append(
        FigureResult(
            "points_a_b",
            "Points A and B vs break-out dither, 5 DOF half car (case index: " + ", ".join(labels) + ")",
            png(fig),
            {
                "configuration": np.array([j[0] for j in jobs], dtype=np.float64),
                "dither_amplitude": np.array([0.0 if j[2] is None else j[2][0] for j in jobs]),
                "dither_frequency_hz": np.array([0.0 if j[2] is None else j[2][1] for j in jobs]),
                "point_a_m_s": np.array([b.point_a for b in branches]),
                "point_b_m_s": np.array([b.point_b for b in branches]),
            },
        )
    )
    first = branches[:per]
    res.figures.append(
        FigureResult(
            "branches",
            f"Speed sweeps with and without dither, configuration {cfg.dither_configurations[0]} (case k = "
            + ", ".join(f"case{k} = {b.label}" for k, b in enumerate(first))
            + ")",
            png(_plot_branches(first, "dither of the break-out forces")),
            _branch_data(first),
        )
    )
    res.tables.append(Table("Points A and B with dither", BRANCH_COLUMNS, rows))
    a_up = sum(m[0] for m in moved)
    b_up = sum(m[1] for m in moved)
    res.comparisons.append(
        Comparison(
            "Chapter 3, Suspension Dither",
            '"The effect of introducing dither into the simulation in each of several different vehicle '
            "configurations was to increase the lowest speed at which hunting might occur, and to increase "
            "the highest speed of stable limit cycles. In other words, the speeds corresponding to points A "
            'and B in Figure 2-4 moved to the right."',
            f"of {len(moved)} dithered cases, A moved to higher speed in {a_up} and B in {b_up}; "
            + "; ".join(f"{r[0]}: A {r[1]:.1f}, B {r[5]:.1f} m/s" for r in rows),
            bool(moved) and a_up == len(moved) and b_up == len(moved),
            "disagrees where A or B moved left: in our model dither lets the stuck wedges and centerplate "
            "slip during the low phase of each dither period, so the suspension locks less and its "
            "friction damps a cycle less: hunting is sustained to lower speeds. The report gives neither "
            "the dither amplitude nor its frequency nor which break-outs were dithered, so its case "
            "cannot be matched; open whether its hybrid computer's friction model (a comparator with "
            "hysteresis) reacts to dither as a rigid stick/slip slider does.",
        )
    )
    res.notes.append(_criterion(cfg))
    return res


# -- Figure 2-6: random response PSDs -----------------------------------------------------------------


def _local_peak(f: FloatArray, p: FloatArray, f_max: float) -> float:
    sel = np.flatnonzero((f > 0) & (f <= f_max))
    q = p[sel]
    inner = np.flatnonzero((q[1:-1] > q[:-2]) & (q[1:-1] >= q[2:])) + 1
    if inner.size == 0:
        return math.nan
    k = inner[np.argmax(q[inner])]
    return float(f[sel[k]])


@register("random-response", "Random response PSDs", "Figure 2-6")
def random_response_study(ctx: Context) -> StudyResult:
    """PSDs of the linearised 9 DOF hopper on random alignment, kinematic peak and dropouts marked."""
    from freightdyn.analysis import eigen
    from freightdyn.analysis import response as resp
    from freightdyn.analysis.response_plots import dropout_frequencies, plot_psd_panels
    from freightdyn.track import spectrum

    cfg = ctx.config
    res = StudyResult()
    c = cfg.random_response_configuration
    v = cfg.random_response_speed
    lo, hi, n = cfg.random_response_frequencies
    freqs = np.linspace(lo, hi, int(n))
    outputs = ["front_truck.lateral", "front_truck.warp", "body.lateral", "body.roll"]
    ctx.progress(f"random-response: configuration {c}, 9 DOF, {v:.2f} m/s")
    p = presets.ln_hopper(c)
    model = freight.build(p, "9dof")
    fr = resp.frequency_response(model, v, freqs, inputs=("alignment",), outputs=outputs)
    psd = resp.response_psd(fr, spectrum(cfg.random_response_spectrum))
    spacing = 2.0 * p.body.truck_half_spacing
    wheelbase = 2.0 * p.truck.half_wheelbase
    drops = [
        (f"(n-1/2)V/L, truck centres L={spacing:.2f} m", dropout_frequencies(v, spacing, hi, symmetric=True)),
        ("nV/L, truck centres", dropout_frequencies(v, spacing, hi)),
        (
            f"(n-1/2)V/(2b), wheelbase 2b={wheelbase:.2f} m",
            dropout_frequencies(v, wheelbase, hi, symmetric=True),
        ),
    ]
    fig = plot_psd_panels(
        psd,
        outputs,
        dropouts=drops,
        kinematic_from="front_truck.lateral",
        title=(
            f"L&N hopper configuration {c}, 9 DOF, {v / MPH:.0f} mph, "
            f"{cfg.random_response_spectrum} alignment"
        ),
    )
    f = np.asarray(psd.frequency, dtype=np.float64)
    res.figures.append(
        FigureResult(
            "psds",
            "Response PSDs on random alignment (lead truck lateral and warp, car-body lateral and roll)",
            png(fig),
            {"frequency_hz": f} | {f"{o}_psd_si_per_hz": np.asarray(psd.get(o)) for o in outputs},
        )
    )
    fk = _local_peak(f, np.asarray(psd.get("front_truck.lateral")), 2.0)
    modes = eigen(model.compile(), [v])
    least = int(modes.least_damped()[0])
    f_mode = float(modes.frequency[0, least])
    body = np.asarray(psd.get("body.lateral"))
    minima = []
    for fd in drops[0][1]:
        w = np.abs(f - fd) < 0.25 * v / spacing
        if w.sum() > 2 and fd > 1.2 * fk:
            minima.append((fd, float(f[w][np.argmin(body[w])])))
    res.tables.append(
        Table(
            "RMS over the band",
            ["output", "unit", "RMS"],
            [[o, u, r] for o, u, r in zip(psd.outputs, psd.units, psd.rms, strict=True)],
        )
    )
    res.tables.append(
        Table(
            "Car-body lateral PSD minima near the chord frequencies (n-1/2)V/L",
            ["(n-1/2)V/L [Hz]", "PSD minimum within ±V/(4L) [Hz]"],
            [list(m) for m in minima],
        )
    )
    res.comparisons.append(
        Comparison(
            "Figure 2-6 (chapter 2, Linear Frequency Domain Analysis)",
            "\"The dominant kinematic mode at about 0.5 Hz is evident in the truck motion PSD's. The car "
            "body PSD's illustrate the 'dropout' phenomenon ... the car body and truck sideframes are "
            'traveling chords that do not respond at their centers to certain input wavelengths"',
            f"truck lateral PSD peak {fk:.3f} Hz at {v / MPH:.0f} mph (least-damped eigenvalue "
            f"{f_mode:.3f} Hz); "
            + (
                "body lateral minima " + ", ".join(f"{m[1]:.2f} Hz near {m[0]:.2f} Hz" for m in minima[:4])
                if minima
                else "no body minimum resolved"
            ),
            None,
            "the peak and the dropouts are there; the kinematic frequency grows with speed and the "
            "report does not state the speed or parameters of its figure, so 0.5 Hz is not a comparable "
            f"number (ours would be 0.5 Hz near {0.5 / fk * v / MPH:.0f} mph if it scaled with speed)",
        )
    )
    return res


# -- Figure 2-7: time histories on random track -----------------------------------------------------


def _histories_figure(results: Sequence[tuple[str, Any, TrackIrregularities]], speed: float) -> Any:
    want = ("truck.lateral", "truck.yaw", "truck.warp", "body.lateral", "body.roll")
    fig, ax = _axes(len(want) + 1, 1, (9.0, 10.0))
    for k, (label, r, tr) in enumerate(results):
        names = r.dof_names
        for i, w in enumerate(want):
            dof = next((d for d in names if d == w or d == f"front_{w}"), None)
            if dof is None:
                continue
            scale = 1e3
            ax[i, 0].plot(r.time, scale * r.dof(dof), lw=0.7, color=f"C{k}", label=label)
            ax[i, 0].set_ylabel(
                f"{w}\n[{'mrad' if w.endswith(('yaw', 'warp', 'roll')) else 'mm'}]", fontsize=8
            )
        if k == 0:
            x = r.distance + (tr.distance[0] if tr.distance.size else 0.0)
            ax[-1, 0].plot(r.time, 1e3 * np.interp(x, tr.distance, tr["alignment"]), lw=0.7, color="k")
    ax[-1, 0].set_ylabel("alignment under\nthe car [mm]", fontsize=8)
    ax[-1, 0].set_xlabel("time [s]")
    ax[0, 0].legend(fontsize=7)
    ax[0, 0].set_title(f"{speed / MPH:.1f} mph on random alignment", fontsize=9)
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


@register("random-track-histories", "Time histories on random track", "Figure 2-7")
def random_track_study(ctx: Context) -> StudyResult:
    """The hopper at 34.3 mph on random alignment of 0.04 in RMS: time histories."""
    from freightdyn.signals import detect_hunting
    from freightdyn.simulation import RunSpec, simulate_batch

    cfg = ctx.config
    res = StudyResult()
    c, v = cfg.random_track_configuration, cfg.random_track_speed
    models = [_car(c, m) for m in cfg.random_track_models]
    tr = random_alignment(
        _track_length(v, cfg.random_track_duration, models[0]), cfg.random_track_rms, cfg.random_track_seed
    )
    ctx.progress(f"random-track-histories: {', '.join(cfg.random_track_models)} at {v:.2f} m/s")
    runs = [
        (
            m,
            RunSpec(
                speed=v,
                duration=cfg.random_track_duration,
                step=run_step(cfg, m, v),
                track=tr,
                divergence_limit=FLANGE_LIMIT,
            ),
        )
        for m in models
    ]
    out = simulate_batch(runs, threads=0)
    labelled = [(name, r, tr) for name, r in zip(cfg.random_track_models, out, strict=True)]
    res.figures.append(
        FigureResult(
            "histories",
            f"Configuration {c} at {v / MPH:.1f} mph on random alignment of "
            f"{cfg.random_track_rms / INCH:.3f} in RMS",
            png(_histories_figure(labelled, v)),
            _padded(
                {"time_s": out[0].time}
                | {
                    f"{name}_{d}_si": r.dof(d)
                    for name, r in zip(cfg.random_track_models, out, strict=True)
                    for d in r.dof_names
                    if d.endswith(("lateral", "yaw", "warp", "roll"))
                }
            ),
        )
    )
    rows = []
    for name, r in zip(cfg.random_track_models, out, strict=True):
        truck = "truck.lateral" if "truck.lateral" in r.dof_names else "front_truck.lateral"
        x = r.dof(truck)
        fs = 1.0 / float(r.time[1] - r.time[0])
        det = detect_hunting(r.wheelset_lateral[:, 0], fs, threshold=cfg.field_runs_threshold)
        rows.append(
            [
                name,
                1e3 * float(np.sqrt(np.mean((x - x.mean()) ** 2))),
                1e3 * float(np.abs(r.wheelset_lateral[:, 0]).max()),
                1e3 * float(np.sqrt(np.mean(r.dof("body.lateral") ** 2))),
                (100.0 * det.fraction),
                r.stopped_by.kind if r.stopped_by is not None else "",
            ]
        )
    res.tables.append(
        Table(
            "Response statistics",
            [
                "model",
                "truck lateral RMS [mm]",
                "largest |leading wheelset y| [mm]",
                "body lateral RMS [mm]",
                "time hunting [%]",
                "stopped by",
            ],
            rows,
        )
    )
    res.comparisons.append(
        Comparison(
            "Figure 2-7 (chapter 2, Direct Integration)",
            '"Typical results from this program are shown in Figure 2-7 for parameter values representative '
            "of an open hopper car on a randomly irregular roadbed. Note the extremely diffuse nature of the "
            'data produced by such an analysis." (34.3 mph, random alignment; 0.04 in RMS as in chapter 5)',
            "; ".join(
                f"{r[0]}: truck lateral RMS {r[1]:.2f} mm, largest wheelset |y| {r[2]:.2f} mm, "
                f"hunting {r[4]:.0f} %"
                for r in rows
            ),
            None,
            f"the track's shape is assumed ({ALIGNMENT_SHAPE} alignment, {ALIGNMENT_BAND[0]:g}–"
            f"{ALIGNMENT_BAND[1]:g} m, scaled to the RMS); the report gives only the RMS",
        )
    )
    return res


# -- Figures 4-3 to 4-9, 5-4: simulated field runs ------------------------------------------------


def _forcer(model: Model, torque: float, release: float) -> Any:
    from freightdyn.simulation import Forcer

    names = model.dof_names
    truck = "front_truck.yaw" if "front_truck.yaw" in names else "truck.yaw"
    coord = {truck: 1.0} | ({"body.yaw": -1.0} if "body.yaw" in names else {})
    return Forcer(coord, torque, release=release)


def _truck(names: Sequence[str]) -> str:
    return "front_truck.lateral" if "front_truck.lateral" in names else "truck.lateral"


@register(
    "field-runs",
    "Test-data analyses of simulated field runs (PSDs, random decrement, forcer log decrement, % hunting)",
    "Figures 4-3 to 4-9",
)
def field_runs_study(ctx: Context) -> StudyResult:
    """Simulated test runs of the 9 DOF hopper analysed with freightdyn.signals."""
    from freightdyn.analysis import eigen
    from freightdyn.hunting import percent_hunting
    from freightdyn.signals import damping_vs_speed, detect_hunting, log_decrement, psd, random_decrement
    from freightdyn.simulation import RunSpec, simulate_batch

    cfg = ctx.config
    res = StudyResult()
    speeds = sweep_speeds(cfg.field_runs_speeds)
    dur = cfg.field_runs_duration
    thr = cfg.field_runs_threshold
    track = random_alignment(
        _track_length(float(speeds.max()), max(dur, cfg.field_runs_record_duration), _car(6, "9dof")),
        cfg.random_track_rms,
        cfg.random_track_seed,
    )
    # Figure 4-9 (and the records of Figure 4-6): one run per configuration and speed.
    stats: dict[int, Any] = {}
    records: dict[int, list[tuple[float, FloatArray]]] = {}
    fs_of: dict[int, float] = {}  # the records' sampling rate per configuration [Hz]
    for c in cfg.field_runs_configurations:
        ctx.progress(f"field-runs: configuration {c}, {speeds.size} speeds × {dur:g} s")
        st, runs = percent_hunting(
            _car(c, "9dof"),
            speeds,
            [track],
            duration=dur,
            threshold=thr,
            step=run_step(cfg, _car(c, "9dof"), float(speeds.min())),
            threads=0,
            divergence_limit=FLANGE_LIMIT,
        )
        diverged = [f"{v:g}" for v, r in zip(speeds, runs, strict=True) if r.stopped_by is not None]
        if diverged:
            res.notes.append(
                f"configuration {c}: the field runs at {', '.join(diverged)} m/s stopped (a wheelset beyond "
                f"{1e3 * FLANGE_LIMIT:g} mm); their percent hunting counts the time up to the stop"
            )
        stats[c] = st
        records[c] = [
            (float(v), r.dof(_truck(r.dof_names)))
            for v, r in zip(speeds, runs, strict=True)
            if r.time.size > 64
        ]
        fs_of[c] = 1.0 / float(runs[0].time[1] - runs[0].time[0])
    # Figure 4-3/4-4/4-5: the long record.
    rc, rv = cfg.field_runs_record_configuration, cfg.field_runs_record_speed
    ctx.progress(
        f"field-runs: record, configuration {rc} at {rv:.2f} m/s, {cfg.field_runs_record_duration:g} s"
    )
    rec = simulate_batch(
        [
            (
                _car(rc, "9dof"),
                RunSpec(
                    speed=rv,
                    duration=cfg.field_runs_record_duration,
                    step=run_step(cfg, _car(rc, "9dof"), rv),
                    track=track,
                    divergence_limit=FLANGE_LIMIT,
                ),
            )
        ],
        threads=1,
    )[0]
    x = rec.dof(_truck(rec.dof_names))
    fsr = 1.0 / float(rec.time[1] - rec.time[0])
    det = detect_hunting(rec.wheelset_lateral[:, 0], fsr, threshold=thr)
    fig, ax = _axes(size=(9.0, 3.5))
    ax[0, 0].plot(rec.time, 1e3 * x, lw=0.6)
    for b in det.bursts:
        ax[0, 0].axvspan(b.start, b.end, color="C3", alpha=0.2)
    ax[0, 0].set_xlabel("time [s]")
    ax[0, 0].set_ylabel("A-truck lateral [mm]")
    ax[0, 0].set_title(
        f"configuration {rc}, {rv / MPH:.0f} mph, random alignment (shaded: hunting, "
        f"{(100.0 * det.fraction):.0f} % of the time)",
        fontsize=9,
    )
    ax[0, 0].grid(True, alpha=0.3)
    fig.tight_layout()
    res.figures.append(
        FigureResult(
            "figure_4_3_record",
            "Figure 4-3: truck lateral response to random alignment, hunting bursts shaded",
            png(fig),
            {"time_s": rec.time, "truck_lateral_m": x, "hunting": det.mask.astype(np.float64)},
        )
    )
    spec = psd(x, fsr, unit="m")
    f_peak = _local_peak(spec.frequency, spec.density, 5.0)
    fig, ax = _axes(size=(7.0, 3.8))
    ax[0, 0].semilogy(spec.frequency, spec.density)
    ax[0, 0].axvline(f_peak, color="C3", ls="--", label=f"peak {f_peak:.2f} Hz")
    ax[0, 0].set_xlim(0, 10)
    ax[0, 0].set_xlabel("frequency [Hz]")
    ax[0, 0].set_ylabel("truck lateral PSD [m²/Hz]")
    ax[0, 0].legend()
    ax[0, 0].grid(True, alpha=0.3)
    fig.tight_layout()
    res.figures.append(
        FigureResult(
            "figure_4_4_psd",
            "Figure 4-4: PSD of the truck lateral record",
            png(fig),
            {"frequency_hz": spec.frequency, "psd_m2_per_hz": spec.density},
        )
    )
    # Figure 4-6: damping and frequency vs speed (random decrement and half power, hunting excluded),
    # with the linear model's least damped mode beside them.
    fig, ax = _axes(2, 1, (8.0, 6.0))
    data46: dict[str, Any] = {"speed_m_s": speeds}
    table46 = []
    refusals: dict[str, int] = {"randdec": 0, "halfpower": 0}
    for k, c in enumerate(cfg.field_runs_configurations):
        lin = eigen(_car(c, "9dof").compile(), speeds)
        least = lin.least_damped()
        rows_i = np.arange(speeds.size)
        zl, fl = lin.damping_ratio[rows_i, least], lin.frequency[rows_i, least]
        est: dict[str, list[float]] = {"randdec": [], "halfpower": []}
        fq: dict[str, list[float]] = {"randdec": [], "halfpower": []}
        by_speed = dict(records[c])
        for v, f_lin in zip(speeds, fl, strict=True):
            for method in ("randdec", "halfpower"):
                e = _modal(
                    damping_vs_speed, (float(v), by_speed[float(v)]), fs_of[c], float(f_lin), method, thr
                )
                if e is None:
                    refusals[method] += 1
                est[method].append(math.nan if e is None else float(e.damping_ratio))
                fq[method].append(math.nan if e is None else float(e.frequency))
        col = f"C{k}"
        ax[0, 0].plot(speeds / MPH, est["randdec"], "o-", color=col, label=f"config {c}, random decrement")
        ax[0, 0].plot(speeds / MPH, est["halfpower"], "x:", color=col, label=f"config {c}, half power")
        ax[0, 0].plot(speeds / MPH, zl, "-", color=col, lw=0.6, alpha=0.6, label=f"config {c}, linear model")
        ax[1, 0].plot(speeds / MPH, fq["randdec"], "o-", color=col)
        ax[1, 0].plot(speeds / MPH, fl, "-", color=col, lw=0.6, alpha=0.6)
        data46 |= {
            f"config{c}_randdec_zeta": column_of(est["randdec"]),
            f"config{c}_halfpower_zeta": column_of(est["halfpower"]),
            f"config{c}_randdec_frequency_hz": column_of(fq["randdec"]),
            f"config{c}_linear_zeta": zl,
            f"config{c}_linear_frequency_hz": fl,
        }
        for v, a, b, z, f1, f2 in zip(
            speeds, est["randdec"], est["halfpower"], zl, fq["randdec"], fl, strict=True
        ):
            table46.append([c, v, a, b, z, f1, f2, _pct(stats[c], v)])
    ax[0, 0].set_ylabel("damping ratio [-]")
    ax[0, 0].legend(fontsize=6, ncol=2)
    ax[1, 0].set_ylabel("frequency [Hz]")
    ax[1, 0].set_xlabel("speed [mph]")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    res.figures.append(
        FigureResult(
            "figure_4_6_damping",
            "Figure 4-6: damping ratio and frequency vs speed from the random runs",
            png(fig),
            data46,
        )
    )
    res.tables.append(
        Table(
            "Random-response estimates per run (hunting excluded)",
            [
                "configuration",
                "speed [m/s]",
                "ζ random decrement [-]",
                "ζ half power [-]",
                "ζ linear model [-]",
                "f random decrement [Hz]",
                "f linear model [Hz]",
                "time hunting [%]",
            ],
            table46,
        )
    )
    res.notes.append(
        f"Random-response estimators refused {refusals['randdec']} (random decrement) and "
        f"{refusals['halfpower']} (half power) of {len(table46)} runs: a run hunting throughout has no "
        f"stretch to analyse, and {dur:g} s gives the half-power method too few PSD bins across a lightly "
        "damped peak (it refuses rather than report an upper bound). Random decrement: positive-point "
        "triggers on the record band-passed to 0.6-1.6 times the linear model's least-damped frequency."
    )
    # Figure 4-5: a random decrement signature (the long record if it is mostly free of hunting, else the
    # record configuration's fastest run hunting less than half the time).
    if (100.0 * det.fraction) <= 70.0:
        rd_x, rd_mask, rd_label = x, det.mask, f"the {cfg.field_runs_record_duration:g} s record"
        lin_rc = eigen(_car(rc, "9dof").compile(), [rv])
        rd_f = float(lin_rc.frequency[0, lin_rc.least_damped()[0]])
    else:
        calm = [r for r in table46 if r[0] == rc and r[7] < 50.0]
        pick = max(calm, key=lambda r: r[1]) if calm else None
        if pick is not None:
            rx = dict(records[rc])[float(pick[1])]
            rd_x, rd_label = rx, f"the {dur:g} s field run at {pick[1]:g} m/s"
            rd_mask = detect_hunting(rx, fs_of[rc], threshold=thr).mask
            lin_p = eigen(_car(rc, "9dof").compile(), [float(pick[1])])
            rd_f = float(lin_p.frequency[0, lin_p.least_damped()[0]])
        else:
            rd_x, rd_mask, rd_label, rd_f = x, det.mask, "the record", math.nan
    rd: Any = None
    rd_error = ""
    try:
        rd = random_decrement(
            rd_x,
            fs_of.get(rc, fsr) if rd_x is not x else fsr,
            **_rd_options(rd_f),
            exclude=rd_mask if rd_mask.any() else None,
        )
    except FreightDynError as exc:
        rd_error = str(exc)
    if rd is not None:
        fig, ax = _axes(size=(7.0, 3.8))
        ax[0, 0].plot(rd.lags, 1e3 * rd.signature, label=f"signature ({rd.n_triggers} triggers)")
        ax[0, 0].plot(
            rd.lags, 1e3 * rd.fitted, "--", label=f"fit: {rd.frequency:.2f} Hz, ζ = {rd.damping_ratio:.3f}"
        )
        ax[0, 0].set_xlabel("lag [s]")
        ax[0, 0].set_ylabel("random decrement signature [mm]")
        ax[0, 0].set_title(f"configuration {rc}, {rd_label}", fontsize=9)
        ax[0, 0].legend()
        ax[0, 0].grid(True, alpha=0.3)
        fig.tight_layout()
        res.figures.append(
            FigureResult(
                "figure_4_5_randdec",
                f"Figure 4-5: random decrement signature and its least-squares fit ({rd_label})",
                png(fig),
                {"lag_s": rd.lags, "signature_m": rd.signature, "fitted_m": rd.fitted},
            )
        )
    else:
        res.notes.append(f"random decrement of {rd_label} refused: {rd_error}")
    # Figures 4-7 and 4-8: forcer runs (no track), log decrement of the decay after release.
    fc = cfg.field_runs_forcer_configuration
    fmodel = _car(fc, "9dof")
    fruns = [
        (
            fmodel,
            RunSpec(
                speed=float(v),
                duration=cfg.field_runs_forcer_duration,
                step=run_step(cfg, fmodel, float(min(cfg.field_runs_forcer_speeds))),
                divergence_limit=FLANGE_LIMIT,
                forcers=[_forcer(fmodel, cfg.field_runs_forcer_torque, cfg.field_runs_forcer_release)],
            ),
        )
        for v in cfg.field_runs_forcer_speeds
    ]
    ctx.progress(f"field-runs: {len(fruns)} forcer runs, configuration {fc}")
    fres = simulate_batch(fruns, threads=0)
    # Chapter 5 (Figure 5-4): the 5 DOF car at 20.44 mph, forcer on 0.04 in RMS alignment.
    hmodel = _car(6, "5dof")
    hyb = simulate_batch(
        [
            (
                hmodel,
                RunSpec(
                    speed=cfg.field_runs_hybrid_speed,
                    duration=cfg.field_runs_forcer_duration,
                    step=run_step(cfg, hmodel, cfg.field_runs_hybrid_speed),
                    track=track,
                    divergence_limit=FLANGE_LIMIT,
                    forcers=[
                        _forcer(hmodel, cfg.field_runs_forcer_torque / 2.0, cfg.field_runs_forcer_release)
                    ],
                ),
            )
        ],
        threads=1,
    )[0]
    fig, ax = _axes(2, 1, (9.0, 6.0))
    show = fres[len(fres) // 2]
    ax[0, 0].plot(show.time, 1e3 * show.wheelset_lateral[:, 0], lw=0.8)
    ax[0, 0].axvline(cfg.field_runs_forcer_release, color="0.5", ls="--")
    ax[0, 0].set_title(
        f"Figure 4-7: configuration {fc}, 9 DOF, {float(show.speed[0]) / MPH:.1f} mph, forcer released at "
        f"{cfg.field_runs_forcer_release:g} s",
        fontsize=9,
    )
    ax[0, 0].set_ylabel("A-truck leading wheelset\nlateral [mm]")
    ax[1, 0].plot(hyb.time, 1e3 * hyb.wheelset_lateral[:, 0], lw=0.8, color="C1")
    ax[1, 0].axvline(cfg.field_runs_forcer_release, color="0.5", ls="--")
    ax[1, 0].set_title(
        f"Figure 5-4: configuration 6, 5 DOF, {cfg.field_runs_hybrid_speed / MPH:.2f} mph, forcer "
        f"and {cfg.random_track_rms / INCH:.2f} in RMS alignment",
        fontsize=9,
    )
    ax[1, 0].set_ylabel("leading wheelset\nlateral [mm]")
    ax[1, 0].set_xlabel("time [s]")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    res.figures.append(
        FigureResult(
            "figure_4_7_forcer",
            "Forcer runs: truck lateral displacement, forcer held then released",
            png(fig),
            _padded(
                {
                    "time_s": show.time,
                    "fig47_leading_wheelset_lateral_m": show.wheelset_lateral[:, 0],
                    "fig54_time_s": hyb.time,
                    "fig54_leading_wheelset_lateral_m": hyb.wheelset_lateral[:, 0],
                }
            ),
        )
    )
    ftable = []
    for v, r in zip(cfg.field_runs_forcer_speeds, fres, strict=True):
        ftable.append(
            [
                f"config {fc}, 9 DOF",
                v,
                *_decay(r, cfg.field_runs_forcer_release, log_decrement),
            ]
        )
    ftable.append(
        [
            "config 6, 5 DOF on track (Figure 5-4)",
            cfg.field_runs_hybrid_speed,
            *_decay(hyb, cfg.field_runs_forcer_release, log_decrement),
        ]
    )
    res.tables.append(
        Table(
            "Forcer runs: log decrement of the decay after release",
            [
                "run",
                "speed [m/s]",
                "ζ log decrement [-]",
                "f [Hz]",
                "decay",
                "largest |y| before release [mm]",
                "note",
            ],
            ftable,
        )
    )
    fig, ax = _axes(2, 1, (7.0, 5.5))
    fv = np.array([r[1] for r in ftable[:-1]])
    fz = column_of([r[2] for r in ftable[:-1]])
    ff = column_of([r[3] for r in ftable[:-1]])
    rd_same = [r for r in table46 if r[0] == fc]
    ax[0, 0].plot(fv / MPH, fz, "o-", label="forcer, log decrement")
    if rd_same:
        ax[0, 0].plot(
            [r[1] / MPH for r in rd_same],
            [r[2] for r in rd_same],
            "s:",
            label="random runs, random decrement",
        )
    ax[0, 0].set_ylabel("damping ratio [-]")
    ax[0, 0].legend(fontsize=8)
    ax[1, 0].plot(fv / MPH, ff, "o-")
    ax[1, 0].set_ylabel("frequency [Hz]")
    ax[1, 0].set_xlabel("speed [mph]")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    res.figures.append(
        FigureResult(
            "figure_4_8_forcer_damping",
            f"Figure 4-8: damping and frequency from the forcer runs, configuration {fc}",
            png(fig),
            {"speed_m_s": fv, "zeta_logdec": fz, "frequency_hz": ff},
        )
    )
    # Figure 4-9: percent of time hunting.
    fig, ax = _axes(1, len(stats), (3.2 * len(stats), 3.6))
    data49: dict[str, Any] = {"speed_m_s": speeds}
    rows49 = []
    for k, (c, st) in enumerate(stats.items()):
        ax[0, k].bar(
            st.speeds / MPH,
            st.percent,
            width=0.7 * float(np.min(np.diff(st.speeds)) if st.speeds.size > 1 else 1.0) / MPH,
        )
        ax[0, k].set_title(f"configuration {c}", fontsize=9)
        ax[0, k].set_xlabel("speed [mph]")
        ax[0, k].set_ylim(0, 105)
        ax[0, k].grid(True, alpha=0.3)
        data49[f"config{c}_percent_hunting"] = np.array([_pct(st, v) for v in speeds])
        rows49.append([c, st.onset_speed, st.sustained_speed, *[_pct(st, v) for v in speeds]])
    ax[0, 0].set_ylabel("time hunting [%]")
    fig.tight_layout()
    res.figures.append(
        FigureResult(
            "figure_4_9_percent_hunting", "Figure 4-9: percent of time hunting vs speed", png(fig), data49
        )
    )
    res.tables.append(
        Table(
            "Percent of time hunting per speed",
            [
                "configuration",
                "no hunting at and below [m/s]",
                "sustained at and above [m/s]",
                *[f"{v:g} m/s" for v in speeds],
            ],
            rows49,
        )
    )
    # The report's statements beside our numbers.
    res.comparisons.append(
        Comparison(
            "Figure 4-3 (chapter 4, Test Results)",
            '"Figure 4-3 shows a portion of the Configuration 2, A-truck lateral displacement '
            "during an unforced "
            'tangent track run at 35 mph ... periods of hunting followed by periods of non-hunting are seen"',
            f"configuration {rc} at {rv / MPH:.0f} mph: {len(det.bursts)} hunting bursts, "
            f"{(100.0 * det.fraction):.0f} % of the time",
            bool(0 < (100.0 * det.fraction) < 100),
            f"on this track our configuration {rc} has no hunting at and below "
            f"{_fmt(stats[rc].onset_speed) if rc in stats else 'n/a'}, intermittent hunting above (table "
            "Percent of time hunting). The record is configuration "
            f"{rc}, not the report's 2: the CN 'Profile A' wheels of configurations 1-5 and 8 have no public "
            "profile, their presets are a constant conicity with no flange, so their hunting is not bounded "
            "and cannot be intermittent",
        )
    )
    res.comparisons.append(
        Comparison(
            "Figure 4-4 (chapter 4, Random Response)",
            '"The least damped mode is readily seen in this plot, the large peak at about 1.4 Hz. '
            "The smaller "
            'peak at 8 Hz is associated with the wheel revolution rate"',
            f"truck lateral PSD peak {f_peak:.2f} Hz (configuration {rc}, {rv / MPH:.0f} mph)",
            None,
            "no wheel-revolution excitation is modelled (round wheels), so no 8 Hz peak; the report does not "
            "name the configuration and speed of its Figure 4-4",
        )
    )
    if rd is not None:
        hp = [r for r in table46 if math.isfinite(r[2]) and math.isfinite(r[3])]
        ratio = float(np.median([r[3] / r[2] for r in hp])) if hp else math.nan
        res.comparisons.append(
            Comparison(
                "Figures 4-5, 4-6 (chapter 4, Random Response)",
                '"Both the PSD and Random Decrement techniques provided essentially the same results for '
                'frequency and damping ratio"',
                f"Figure 4-5 signature: {rd.frequency:.2f} Hz, ζ = {rd.damping_ratio:.3f}; half "
                "power / random "
                + (
                    f"decrement damping: median ratio {ratio:.2f} over {len(hp)} runs"
                    if hp
                    else f"decrement: no run where both estimate ({refusals['halfpower']} of {len(table46)} "
                    "refused by the half-power method)"
                ),
                bool(0.67 < ratio < 1.5) if hp else None,
                "agreement taken as within a factor 1.5 (the report gives no number)"
                if hp
                else f"not comparable: {dur:g} s runs leave the half-power method too few PSD bins "
                "across the peak; the report's runs were longer",
            )
        )
    forced = {float(v): float(z) for v, z in zip(fv, fz, strict=True) if math.isfinite(z)}
    common = [
        (forced[float(r[1])], float(r[2])) for r in rd_same if math.isfinite(r[2]) and float(r[1]) in forced
    ]
    fz_ok = [p[0] for p in common]
    rd_z = [p[1] for p in common]
    held_mm = [float(r[5]) for r in ftable[:-1] if math.isfinite(float(r[5]))] or [math.nan]
    if common:
        q = float(np.median(rd_z) / np.median(fz_ok))
        res.comparisons.append(
            Comparison(
                "Figure 4-8 (chapter 4, Forced Response Analysis)",
                '"Interestingly, these values are almost one order of magnitude less than the corresponding '
                'values found by analysis of the random response data" (configuration 5)',
                f"configuration {fc}, at the {len(common)} speeds both give a value: median ζ random "
                f"decrement {np.median(rd_z):.3f}, forcer log decrement {np.median(fz_ok):.3f} "
                f"(ratio {q:.2f})",
                bool(q > 1.0),
                (
                    "the direction agrees (the forcer decays, released with the leading wheelset at "
                    f"{np.median(held_mm):.1f} mm, the flange, are the less damped), the size does not: "
                    "the report's 'almost one order of magnitude' would be a ratio near 10. "
                    if q > 1.0
                    else "disagrees: our forcer decays (released with the leading wheelset at "
                    f"{np.median(held_mm):.1f} mm) are more damped than the random response. "
                )
                + "The report explains its ratio by "
                "friction damping falling with amplitude; our log decrement fits the whole decay down "
                "to small amplitude, where the wedges lock, and our random runs at these "
                "speeds lie just below intermittent hunting. Open: the report's forcer amplitude and the "
                "track during its runs are not known",
            )
        )
    sus = [(c, st.onset_speed, st.sustained_speed) for c, st in stats.items()]
    intermittent = [
        c
        for c, st in stats.items()
        if np.any(st.percent == 0.0) and np.any((st.percent > 0.0) & (st.percent < 99.0))
    ]
    res.comparisons.append(
        Comparison(
            "Figure 4-9 (chapter 4, Vehicle Hunting Characteristics)",
            '"There is actually a transition speed range in which intermittent hunting occurs. '
            "Below this range "
            'hunting never occurs, and above it sustained hunting always occurs."',
            "; ".join(
                f"config {c}: none at and below {_fmt(a)}, hunting "
                f"{float(np.nanmin(np.where(stats[c].percent > 0, stats[c].percent, np.nan))):.0f}–"
                f"{float(stats[c].percent.max()):.0f} % above, sustained (≥ 99 %) from {_fmt(b)}"
                if np.any(stats[c].percent > 0)
                else f"config {c}: no hunting up to {float(stats[c].speeds.max()):g} m/s"
                for c, a, b in sus
            ),
            bool(intermittent),
            "agrees when some speed has no hunting and faster ones hunt part of the time (the transition "
            "range); 'sustained' needs 99 % and may not be reached before a run ends in flange climb "
            f"(a wheelset beyond {1e3 * FLANGE_LIMIT:g} mm, see the notes). "
            f"One {dur:g} s run per speed on one track realisation "
            f"({cfg.random_track_rms / INCH:.2f} in RMS); "
            f"hunting: the leading wheelset's envelope at the hunting frequency above {1e3 * thr:g} "
            "mm for 5 cycles",
        )
    )
    return res


def _rd_options(f_mode: float) -> dict[str, Any]:
    """Random decrement options around a mode of frequency ``f_mode`` [Hz] (the linear model's).

    Positive-point triggers (every sample above the record's standard deviation: many more
    triggers than level crossings in a minute of data) on the record band-passed to 0.6–1.6 times
    the mode's frequency; signature length five periods (at least 4 s).
    """
    if not math.isfinite(f_mode) or f_mode <= 0:
        return {"trigger": "positive"}
    return {
        "trigger": "positive",
        "band": (0.6 * f_mode, 1.6 * f_mode),
        "prefilter": True,
        "duration": max(4.0, 5.0 / f_mode),
    }


def _modal(
    damping_vs_speed: Any, run: tuple[float, FloatArray], fs: float, f_mode: float, method: str, thr: float
) -> Any:
    """One run's estimate by ``method`` with the hunting bursts excluded, or None when refused."""
    opts: dict[str, Any] = (
        _rd_options(f_mode) if method == "randdec" else {"band": (0.5 * f_mode, 2.0 * f_mode)}
    )
    pts = damping_vs_speed([run], fs, method=method, threshold=thr, **opts)
    return pts[0].estimate if pts else None


def _estimates(points: Sequence[Any], speeds: FloatArray, attr: str) -> list[float]:
    """``attr`` of each speed's estimate (NaN where the estimator refused the run)."""
    by_v = {float(p.speed): p.estimate for p in points}
    return [
        float(getattr(by_v[float(v)], attr)) if by_v.get(float(v)) is not None else math.nan for v in speeds
    ]


def column_of(values: Sequence[float | None]) -> FloatArray:
    """Floats with None as NaN."""
    return np.array([math.nan if v is None else v for v in values], dtype=np.float64)


def _pct(st: Any, v: float) -> float:
    i = np.flatnonzero(np.isclose(st.speeds, v))
    return float(st.percent[i[0]]) if i.size else math.nan


def _decay(r: Any, release: float, log_decrement: Any) -> list[Any]:
    """[ζ, f [Hz], decay kind, largest |y| before release [mm], note] of the decay after ``release``.

    The signal is the leading wheelset's lateral displacement: the forcer's torque yaws the truck
    (its wheelsets move to opposite flanges), so the truck centre itself hardly moves.
    """
    x = r.wheelset_lateral[:, 0]
    t = r.time
    held = 1e3 * float(np.abs(x[(t > 0.5 * release) & (t < release)]).max()) if t.size else math.nan
    if r.stopped_by is not None:
        return [math.nan, math.nan, "", held, f"stopped: {r.stopped_by.kind}"]
    sel = t >= release
    fs = 1.0 / float(t[1] - t[0])
    try:
        d = log_decrement(x[sel], fs)
    except FreightDynError as exc:
        return [math.nan, math.nan, "", held, f"refused: {exc}"]
    return [d.damping_ratio, d.frequency, d.decay, held, ""]


def _place() -> None:
    """Put the studies in the report's order: Figures 2-4 to 2-7 after Figure 2-3, dither with chapter 3."""
    from freightdyn.study import studies as _studies  # noqa: F401  (the linear studies first)
    from freightdyn.study.registry import STUDIES

    after_stability = ["limit-cycles", "simulated-limit-cycles", "random-response", "random-track-histories"]
    order = [n for n in STUDIES if n not in after_stability and n not in ("suspension-dither", "field-runs")]
    at = order.index("stability") + 1 if "stability" in order else len(order)
    order[at:at] = after_stability
    order += ["suspension-dither", "field-runs"]
    entries = {n: STUDIES[n] for n in order if n in STUDIES}
    STUDIES.clear()
    STUDIES.update(entries)


_place()
