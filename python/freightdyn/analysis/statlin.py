"""Statistical linearisation: the stationary random response of a nonlinear vehicle to track spectra.

The Rust core (``freightdyn_core::analysis::statlin``) replaces every nonlinear element by its
Gaussian equivalent gains (Booton's E[f·d]/σ² for memoryless laws, the narrow-band gain of the Jenkins
element, the wheel/rail geometry's and flange's Gaussian describing functions) at the RMS values of
its own coordinate — the relative displacement and velocity, a wheel/rail element's lateral
displacement relative to the track centre line — computes the response of that equivalent linear
system to the track spectra (inputs at every wheelset with its delay), and iterates until every RMS
value changes by less than the tolerance (the report's "Statistical Linearization Analysis",
chapters 2 and 5). The creep forces stay linear.

The spectra come either from a :class:`freightdyn.track.Spectrum` on a frequency grid (with optional
cross-spectra between the inputs), or from a rational :class:`~freightdyn.analysis.response.ShapingFilter`
of one input at one position, whose variances are exact (a Lyapunov equation).

A run that does not become consistent (iteration limit, an unstable equivalent system above its
critical speed) raises :class:`~freightdyn.errors.ConvergenceError` with the last iterate as
``partial``. ``docs/validation/limit_cycles.md`` (section "Statistical linearisation") gives the checks.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from freightdyn import _core, errors
from freightdyn.analysis.response import INPUTS, ShapingFilter, VerticalModel
from freightdyn.errors import CancelledError, ConvergenceError, InvalidInputError
from freightdyn.models import Linearization, Model

__all__ = [
    "DEFAULT_BOUC_WEN_EXPONENT",
    "DEFAULT_FREQUENCIES",
    "JENKINS_CLOSURES",
    "RandomResponse",
    "plot_random_response",
    "statistical_linearization",
]

FloatArray = npt.NDArray[np.float64]

#: The default frequency grid [Hz]: 3000 log-spaced points over 0.02–30 Hz.
DEFAULT_FREQUENCIES: tuple[float, float, int] = (0.02, 30.0, 3000)
#: The closures of the Jenkins elements (see :func:`statistical_linearization`).
JENKINS_CLOSURES: tuple[str, ...] = ("rayleigh", "bouc-wen")
#: The default Bouc–Wen exponent n [-] (the Rust core's ``DEFAULT_BOUC_WEN_EXPONENT``): the smallest
#: integer whose sinusoidal loop reproduces the Jenkins describing function within 0.1·k_s at
#: every amplitude (worst at the yield amplitude: n = 4: 0.100, n = 5: 0.086).
DEFAULT_BOUC_WEN_EXPONENT: float = 5.0


@dataclass(frozen=True)
class RandomResponse:
    """The consistent random response of the statistically linearised vehicle.

    Attributes
    ----------
    speed : float
        Forward speed [m/s].
    frequency : FloatArray
        Frequencies f [Hz] of the PSDs (empty for a shaping filter).
    outputs, units : tuple[str, ...]
        Output names (every DOF, then every element's force) and units.
    rms : FloatArray
        RMS of each output [unit].
    psd : FloatArray
        One-sided PSD per Hz, shape (outputs, frequencies) [unit²/Hz].
    elements : tuple[str, ...]
        The nonlinear elements.
    element_rms, element_rate_rms : FloatArray
        RMS of each nonlinear element's coordinate [m] or [rad] (relative to the track where the
        track moves it) and of its rate [m/s] or [rad/s].
    element_psd : FloatArray
        One-sided PSD per Hz of each nonlinear element's coordinate, (elements, frequencies).
    gains : Mapping[str, Mapping[str, float]]
        Equivalent gains of each nonlinear element: ``stiffness`` [N/m], ``damping`` [N·s/m] (or
        per radian) of one-coordinate elements; ``conicity`` [-], ``gravitational_stiffness``
        [N/m], ``contact_angle_slope`` [rad/m], ``roll_slope`` [rad/m] of wheel/rail elements;
        with ``jenkins_closure="bouc-wen"`` each Jenkins element's ``stick_stiffness`` [N/m],
        ``yield_deflection`` [m], ``exponent`` [-], Wen's ``rate_coefficient`` C_e [-] and
        ``decay_rate`` K_e [1/s], the hysteretic coordinate's RMS ``hysteretic_rms`` [m] and its
        ``correlation`` with the deflection rate [-] (per radian for rotations).
    iterations : int
        Linear systems solved.
    history : FloatArray
        Largest relative RMS change at each iteration (NaN for an unstable iterate of the Bouc–Wen
        closure, retried with half the relaxation).
    converged : bool
        Whether the RMS values became consistent.
    linearization : Linearization
        The final Gaussian linearisation (each element at its RMS values), reusable with
        :func:`freightdyn.analysis.response.frequency_response`.
    element_response_rms, element_response_rate_rms : FloatArray
        RMS of each nonlinear element's coordinate [m] or [rad] and rate [m/s] or [rad/s] in the
        response of the last equivalent system solved: equal to ``element_rms`` at a fixed point;
        for ``hold`` elements the image σ′ of the map σ → σ′ (NaN if no response was computed).
    """

    speed: float
    frequency: FloatArray
    outputs: tuple[str, ...]
    units: tuple[str, ...]
    rms: FloatArray
    psd: FloatArray = field(repr=False)
    elements: tuple[str, ...]
    element_rms: FloatArray
    element_rate_rms: FloatArray
    element_psd: FloatArray = field(repr=False)
    gains: Mapping[str, Mapping[str, float]] = field(repr=False)
    iterations: int
    history: FloatArray = field(repr=False)
    converged: bool
    linearization: Linearization = field(repr=False)
    element_response_rms: FloatArray = field(default_factory=lambda: np.zeros(0), repr=False)
    element_response_rate_rms: FloatArray = field(default_factory=lambda: np.zeros(0), repr=False)

    def _unknown(self, output: str) -> InvalidInputError:
        return InvalidInputError(
            f"unknown output {output!r}; outputs: {', '.join(self.outputs)}; "
            f"elements: {', '.join(self.elements)}"
        )

    def rms_of(self, output: str) -> float:
        """RMS of one output (a DOF name or ``"<element> force"``) or nonlinear element coordinate."""
        if output in self.outputs:
            return float(self.rms[self.outputs.index(output)])
        if output in self.elements:
            return float(self.element_rms[self.elements.index(output)])
        raise self._unknown(output)

    def psd_of(self, output: str) -> FloatArray:
        """One-sided PSD per Hz of an output or of a nonlinear element's coordinate [unit²/Hz]."""
        if self.frequency.size == 0:
            raise InvalidInputError("this response came from a shaping filter: it has no PSDs")
        if output in self.outputs:
            return np.asarray(self.psd[self.outputs.index(output)])
        if output in self.elements:
            return np.asarray(self.element_psd[self.elements.index(output)])
        raise self._unknown(output)


def _positive(name: str, value: float, unit: str) -> float:
    v = float(value)
    if not (math.isfinite(v) and v > 0):
        raise InvalidInputError(f"{name} = {value} {unit} must be finite and > 0")
    return v


def _lin_from_json(text: str) -> Linearization:
    from freightdyn.models.description import Operating

    d = json.loads(text)
    return Linearization(
        excitation=d.get("excitation", "gaussian"),
        amplitude=float(d["amplitude"]),
        frequency=float(d["frequency"]),
        elements={
            k: Operating(amplitude=v.get("amplitude"), frequency=v.get("frequency"))
            for k, v in d.get("elements", {}).items()
        },
        overrides={k: float(v) for k, v in d.get("overrides", {}).items()},
    )


def _result(d: Mapping[str, Any]) -> RandomResponse:
    w = np.asarray(d["omega"], dtype=np.float64)
    two_pi = 2 * math.pi
    return RandomResponse(
        speed=float(d["speed"]),
        frequency=w / two_pi,
        outputs=tuple(d["outputs"]),
        units=tuple(d["units"]),
        rms=np.asarray(d["rms"], dtype=np.float64),
        psd=np.ascontiguousarray(np.asarray(d["psd"], dtype=np.float64).T * two_pi),
        elements=tuple(d["elements"]),
        element_rms=np.asarray(d["element_rms"], dtype=np.float64),
        element_rate_rms=np.asarray(d["element_rate_rms"], dtype=np.float64),
        element_psd=np.ascontiguousarray(np.asarray(d["element_psd"], dtype=np.float64).T * two_pi),
        gains={e: dict(g) for e, g in zip(d["elements"], d["gains"], strict=True)},
        iterations=int(d["iterations"]),
        history=np.asarray(d["history"], dtype=np.float64),
        converged=bool(d["converged"]),
        linearization=_lin_from_json(d["linearization_json"]),
        element_response_rms=np.asarray(d["element_response_rms"], dtype=np.float64),
        element_response_rate_rms=np.asarray(d["element_response_rate_rms"], dtype=np.float64),
    )


def statistical_linearization(
    model: Model | _core.CompiledModel | VerticalModel,
    speed: float,
    spectrum: Any = None,
    *,
    inputs: Sequence[str] = ("alignment",),
    frequency: npt.ArrayLike | None = None,
    cross: Mapping[tuple[str, str], npt.ArrayLike] | None = None,
    shaping_filter: ShapingFilter | None = None,
    linearization: Linearization | None = None,
    profile_contacts: Sequence[tuple[str, float]] | None = None,
    tolerance: float = 1e-6,
    max_iterations: int = 200,
    relaxation: float = 1.0,
    start_rms: Mapping[str, float] | None = None,
    hold: Sequence[str] = (),
    geometry_tail: str = "refuse",
    jenkins_closure: str = "rayleigh",
    bouc_wen_exponent: float = DEFAULT_BOUC_WEN_EXPONENT,
) -> RandomResponse:
    """Random response of a nonlinear vehicle to track spectra by statistical linearisation.

    Parameters
    ----------
    model : Model | CompiledModel | VerticalModel
        The vehicle (a :class:`~freightdyn.analysis.response.VerticalModel` brings its profile contacts).
    speed : float
        Forward speed V [m/s].
    spectrum : freightdyn.track.Spectrum | Mapping[str, freightdyn.track.Spectrum] | None
        Track spectrum of every input channel (or one per input name), evaluated on ``frequency``;
        None with ``shaping_filter``.
    inputs : Sequence[str]
        Track inputs of :data:`freightdyn.analysis.response.INPUTS` (default alignment).
    frequency : ArrayLike | None
        Frequency grid f [Hz] (> 0, increasing) for the PSDs and the RMS integrals (trapezoidal
        rule); default :data:`DEFAULT_FREQUENCIES` (log-spaced).
    cross : Mapping[tuple[str, str], ArrayLike] | None
        One-sided temporal cross-spectra S_jk(f) = E[U_j U_k*] [m²/Hz] between two inputs at
        each frequency (S_kj is taken as the conjugate); default uncorrelated inputs.
    shaping_filter : ShapingFilter | None
        Instead of ``spectrum``: a rational spatial spectrum of the one input (acting at one
        position); the variances then come from a Lyapunov equation, exactly, and no PSD is returned.
    linearization : Linearization | None
        Overrides, and the starting point: each nonlinear element starts at its ``elements`` entry
        or the default ``amplitude`` (its RMS [m]) and ``frequency`` (rate RMS over RMS [rad/s]).
    profile_contacts : Sequence[tuple[str, float]] | None
        (element, position [m]) of elements resting on the rail, for the ``profile`` input.
    tolerance : float
        Relative change of every element RMS (displacement and rate) at which the iteration stops [-].
    max_iterations : int
        Iteration limit.
    relaxation : float
        Initial relaxation r in (0, 1] of the update σ ← σ^(1−r)·σ_new^r; it halves when the change
        does not shrink.
    start_rms : Mapping[str, float] | None
        Starting RMS [m] or [rad] of named nonlinear elements (their ``linearization`` entry's
        amplitude; the rate starts at that times the entry's or the default frequency): to look
        for other fixed points, e.g. from a simulation's RMS values or "slipping" friction gains.
    hold : Sequence[str]
        Nonlinear elements kept at their starting RMS values instead of iterated; the response's
        RMS of them is ``element_response_rms`` (for scans of the map σ → σ′).
    geometry_tail : str
        ``"refuse"`` (default): the geometry tables' Gaussian describing functions need ±4σ inside
        the table and a consistent RMS beyond that raises ConvergenceError; ``"hold"``: the tables
        are continued beyond their ends by their end values and the expectation runs over the
        whole line (a stated model: the simulated element stops with a divergence event there).
    jenkins_closure : str
        How the Jenkins elements (friction with a stick stiffness k_s, break-out F) are linearised:
        ``"rayleigh"`` (default): one (stiffness, damping) pair on the element's coordinate, the
        narrow-band Rayleigh average of its describing function; ``"bouc-wen"``: an internal
        hysteretic coordinate z with force k_s·z, Wen's equivalent linearisation of the Bouc–Wen
        element ż = ḋ − β|ḋ||z|^(n−1)z − γḋ|z|^n with β = γ = 1/(2·δ_y^n), δ_y = F/k_s [m] — a
        frequency-dependent stiffness k_s·C_e·jω/(jω − K_e) on the coordinate, C_e [-] and
        K_e [1/s] iterated with the RMS of ḋ and z and their correlation (reported in ``gains``:
        ``rate_coefficient``, ``decay_rate``, ``hysteretic_rms``, ``correlation``). The normal
        load of a load-dependent break-out is taken at its mean. Needs ``spectrum`` (not
        ``shaping_filter``).
    bouc_wen_exponent : float
        The Bouc–Wen exponent n >= 1 [-] (default :data:`DEFAULT_BOUC_WEN_EXPONENT`, the smallest
        integer whose sinusoidal loop is within 0.1·k_s of the Jenkins describing function at
        every amplitude).

    Returns
    -------
    RandomResponse

    Raises
    ------
    ConvergenceError
        The RMS values did not become consistent (iteration limit) or the equivalent system became
        unstable; ``partial`` holds the last iterate as a :class:`RandomResponse`.
    CancelledError
        Interrupted; ``partial`` as above.
    InvalidInputError
        Bad arguments.
    """
    v = _positive("speed", speed, "m/s")
    _positive("tolerance", tolerance, "")
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, int) or max_iterations < 1:
        raise InvalidInputError(f"max_iterations = {max_iterations!r} must be an integer >= 1")
    r = float(relaxation)
    if not 0 < r <= 1:
        raise InvalidInputError(f"relaxation = {relaxation} must lie in (0, 1]")
    contacts = list(profile_contacts or [])
    if isinstance(model, VerticalModel):
        contacts = contacts or list(model.profile_contacts)
        model = model.model
    names = [str(i) for i in inputs]
    for n in names:
        if n not in INPUTS:
            raise InvalidInputError(f"unknown input {n!r}; expected one of {', '.join(INPUTS)}")
    if not names or len(set(names)) != len(names):
        raise InvalidInputError(f"inputs = {names}: give at least one track input, each once")
    compiled = model if isinstance(model, _core.CompiledModel) else model.compile()
    if geometry_tail not in ("refuse", "hold"):
        raise InvalidInputError(f"geometry_tail = {geometry_tail!r}: expected 'refuse' or 'hold'")
    if jenkins_closure not in JENKINS_CLOSURES:
        raise InvalidInputError(
            f"jenkins_closure = {jenkins_closure!r}: expected one of {', '.join(JENKINS_CLOSURES)}"
        )
    n_bw = float(bouc_wen_exponent)
    if not (math.isfinite(n_bw) and n_bw >= 1.0):
        raise InvalidInputError(f"bouc_wen_exponent = {bouc_wen_exponent!r} must be finite and >= 1 [-]")
    base = linearization or Linearization()
    if start_rms:
        from freightdyn.models.description import Operating

        elements = dict(base.elements)
        for name, value in start_rms.items():
            rms = _positive(f"start_rms[{name!r}]", value, "m or rad")
            elements[name] = Operating(amplitude=rms, frequency=elements.get(name, Operating()).frequency)
        base = dataclasses.replace(base, elements=elements)
    if isinstance(hold, str):
        raise InvalidInputError(f"hold = {hold!r}: give a sequence of element names")
    held = [str(h) for h in hold]
    lin = base.to_json()
    prof = json.dumps([{"element": e, "position": float(x)} for e, x in contacts])
    omega = s = None
    filter_json = None
    if shaping_filter is not None:
        if spectrum is not None or cross is not None or frequency is not None:
            raise InvalidInputError(
                "give either spectrum (with frequency, cross) or shaping_filter, not both"
            )
        filter_json = json.dumps(
            {
                "a": np.asarray(shaping_filter.a, dtype=np.float64).ravel().tolist(),
                "b": np.asarray(shaping_filter.b, dtype=np.float64).ravel().tolist(),
                "c": np.asarray(shaping_filter.c, dtype=np.float64).ravel().tolist(),
            }
        )
    else:
        if spectrum is None:
            raise InvalidInputError("spectrum: give a track spectrum (or a shaping_filter)")
        if frequency is None:
            lo, hi, count = DEFAULT_FREQUENCIES
            f = np.geomspace(lo, hi, count)
        else:
            f = np.atleast_1d(np.asarray(frequency, dtype=np.float64))
        if (
            f.ndim != 1
            or f.size < 2
            or not np.all(np.isfinite(f))
            or np.any(f <= 0)
            or np.any(np.diff(f) <= 0)
        ):
            raise InvalidInputError("frequency: expected an increasing 1-D array of >= 2 values > 0 [Hz]")
        omega = np.ascontiguousarray(2 * math.pi * f)
        ni = len(names)
        s = np.zeros((f.size, ni, ni), dtype=np.complex128)
        for j, name in enumerate(names):
            spec = spectrum[name] if isinstance(spectrum, Mapping) else spectrum
            s[:, j, j] = spec.temporal_psd(name, omega, v)
        for (a, b), values in (cross or {}).items():
            if a not in names or b not in names or a == b:
                raise InvalidInputError(f"cross[{a!r}, {b!r}]: name two different inputs of {names}")
            ia, ib = names.index(a), names.index(b)
            val = np.asarray(values, dtype=np.complex128)
            if val.shape != f.shape:
                raise InvalidInputError(
                    f"cross[{a!r}, {b!r}] must have {f.size} values, got shape {val.shape}"
                )
            s[:, ia, ib] = val / (2 * math.pi)
            s[:, ib, ia] = np.conj(val) / (2 * math.pi)
        s = np.ascontiguousarray(s)
    d = _core.model_statistical_linearization(
        compiled,
        v,
        names,
        omega,
        s,
        filter_json,
        lin,
        prof,
        float(tolerance),
        max_iterations,
        r,
        geometry_tail,
        held,
        jenkins_closure,
        n_bw,
    )
    result = _result(d)
    if d["error"] is not None:
        name, message = d["error"]
        cls = getattr(errors, name, ConvergenceError)
        if cls is CancelledError:
            cancelled = CancelledError(message)
            cancelled.partial = result
            raise cancelled
        err = cls(message)
        if isinstance(err, ConvergenceError):
            err.partial = result
        raise err
    return result


def plot_random_response(
    result: RandomResponse,
    absolute: Sequence[str] | None = None,
    relative: Sequence[str] | None = None,
    *,
    title: str | None = None,
    reference: Mapping[str, tuple[npt.ArrayLike, npt.ArrayLike]] | None = None,
) -> Any:
    """PSD panels like the report's Figures 5-2 and 5-3: truck absolute and relative lateral displacement.

    Parameters
    ----------
    result : RandomResponse
        A grid (not shaping-filter) result.
    absolute : Sequence[str] | None
        Outputs drawn in the left column (default the DOFs ``front_truck.lateral``,
        ``rear_truck.lateral`` that exist, else the first two DOFs).
    relative : Sequence[str] | None
        Nonlinear-element coordinates drawn in the right column (default the first element of each
        truck whose name holds ``lateral``: the truck–body lateral suspension deflection).
    title : str | None
        Figure title.
    reference : Mapping[str, tuple[ArrayLike, ArrayLike]] | None
        Extra curves per panel name: (frequency [Hz], PSD [unit²/Hz]), e.g. a simulation's estimate.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from freightdyn._plotting import pyplot

    plt = pyplot()
    if result.frequency.size == 0:
        raise InvalidInputError(
            "plot_random_response needs a result on a frequency grid (not a shaping filter)"
        )
    if absolute is None:
        absolute = [o for o in ("front_truck.lateral", "rear_truck.lateral") if o in result.outputs]
        absolute = absolute or list(result.outputs[:2])
    if relative is None:
        rel: list[str] = []
        for truck in ("front_truck.", "rear_truck."):
            rel += [e for e in result.elements if e.startswith(truck) and "lateral" in e][:1]
        relative = rel
    cols = [list(absolute), list(relative)]
    rows = max(len(cols[0]), len(cols[1]), 1)
    fig, axes = plt.subplots(rows, 2 if cols[1] else 1, figsize=(10, 3.2 * rows), squeeze=False)
    for c, names in enumerate(cols):
        for r in range(rows):
            if c >= axes.shape[1]:
                break
            ax = axes[r][c]
            if r >= len(names):
                ax.set_visible(False)
                continue
            name = names[r]
            ax.loglog(result.frequency, result.psd_of(name), label="statistical linearisation")
            for label, (fr, p) in (reference or {}).items():
                if label.split(":")[0] == name:
                    ax.loglog(np.asarray(fr), np.asarray(p), lw=0.8, label=label.split(":", 1)[-1])
            kind = "absolute" if c == 0 else "relative"
            ax.set_title(f"{name} ({kind}), RMS {result.rms_of(name) * 1e3:.3g} mm", fontsize=9)
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel("PSD [m²/Hz]")
            ax.grid(True, which="both", lw=0.3)
            ax.legend(fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
