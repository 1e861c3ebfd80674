"""The ``random-response`` subcommand: random response of the nonlinear vehicle by statistical linearisation.

Every nonlinear element (friction wedges, centre plates, wheel/rail geometry, flange clearance) is
replaced by its Gaussian equivalent gains at its own RMS values, iterated with the response RMS to
consistency (:func:`freightdyn.analysis.statlin.statistical_linearization`). A command of its own
rather than an option of ``response``: ``response`` is the linear analysis at one operating point,
this one solves for the operating points and has its own options (tolerance, iterations,
relaxation) and results (element RMS values and equivalent gains); the vehicle options are those of
``stability``. ``--out`` writes the PSDs per Hz of every DOF, element force and nonlinear element
coordinate; progress goes to stderr.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from freightdyn import _args
from freightdyn._io import atomic_path, atomic_write, check_output
from freightdyn._plotting import require_matplotlib
from freightdyn.analysis.response import ShapingFilter
from freightdyn.analysis.statlin import (
    DEFAULT_BOUC_WEN_EXPONENT,
    DEFAULT_FREQUENCIES,
    JENKINS_CLOSURES,
    RandomResponse,
    plot_random_response,
    statistical_linearization,
)
from freightdyn.commands._help import Formatter
from freightdyn.commands.stability import SPEED_UNITS, _common, _lin, _model
from freightdyn.errors import ConvergenceError, InvalidInputError

__all__ = ["register"]

_INPUT_NAMES = {"alignment": "alignment", "cross-level": "cross_level", "gauge": "gauge"}


def _grid(text: str) -> np.ndarray:
    try:
        lo_s, hi_s, n_s = text.split(":")
        lo, hi, n = float(lo_s), float(hi_s), int(n_s)
    except ValueError as exc:
        raise InvalidInputError(f"--frequencies must be start:stop:count [Hz], got {text!r}") from exc
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise InvalidInputError(f"--frequencies {text!r}: expected 0 < start < stop [Hz]")
    if not 2 <= n <= 200_000:
        raise InvalidInputError(f"--frequencies {text!r}: count {n} must lie in 2..200000")
    return np.geomspace(lo, hi, n)


def _filter(text: str) -> ShapingFilter:
    try:
        a_s, s_s = text.split(":")
        alpha, sigma = float(a_s), float(s_s)
    except ValueError as exc:
        raise InvalidInputError(f"--shaping-filter must be ALPHA:SIGMA, got {text!r}") from exc
    _args.positive("--shaping-filter ALPHA", alpha, "rad/m")
    _args.positive("--shaping-filter SIGMA", sigma, "m")
    return ShapingFilter(
        a=np.array([[-alpha]]), b=np.array([1.0]), c=np.array([sigma * math.sqrt(2 * alpha)])
    )


def _coherence(
    texts: list[str], inputs: list[str], spectrum: Any, f: np.ndarray, speed: float
) -> dict[Any, Any]:
    cross: dict[tuple[str, str], np.ndarray] = {}
    for text in texts:
        try:
            pair, value = text.split("=")
            a, b = (_INPUT_NAMES[x.strip()] for x in pair.split(":"))
            gamma = float(value)
        except (ValueError, KeyError) as exc:
            raise InvalidInputError(
                f"--coherence {text!r}: expected INPUT:INPUT=VALUE with inputs {', '.join(_INPUT_NAMES)}"
            ) from exc
        if a not in inputs or b not in inputs or a == b:
            raise InvalidInputError(f"--coherence {text!r}: name two different inputs given with --input")
        if not -1 <= gamma <= 1:
            raise InvalidInputError(f"--coherence {text!r}: the correlation {gamma} must lie in [-1, 1]")
        sa = spectrum.temporal_psd_hz(a, f, speed)
        sb = spectrum.temporal_psd_hz(b, f, speed)
        cross[(a, b)] = gamma * np.sqrt(sa * sb)
    return cross


def _start_rms(texts: list[str]) -> dict[str, float]:
    out: dict[str, float] = {}
    for text in texts:
        name, sep, value = text.rpartition("=")
        try:
            rms = float(value)
        except ValueError:
            rms = float("nan")
        if not sep or not name or not (math.isfinite(rms) and rms > 0):
            raise InvalidInputError(f"--start-rms {text!r}: expected ELEMENT=RMS with RMS > 0 [m] or [rad]")
        out[name] = rms
    return out


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``random-response`` subcommand."""
    p = sub.add_parser(
        "random-response",
        help="random response of the nonlinear vehicle to track spectra (statistical linearisation)",
        description=(
            "Statistical linearisation (the report's chapter 5): Gaussian equivalent gains of every "
            "nonlinear element at its own RMS values, iterated with the response to a track "
            "spectrum until the RMS values are consistent. Prints the RMS of every DOF and the "
            "element RMS values and gains; --out writes the PSDs, --plot the truck absolute and "
            "relative lateral displacement PSDs (Figures 5-2, 5-3). The linearisation is always "
            "Gaussian: --amplitude and --frequency only set the starting RMS [m] and rate/RMS "
            "ratio [Hz]."
        ),
        epilog=(
            "Example: freightdyn random-response --vehicle ln-hopper --config 6 --model 9dof "
            "--speed 40 --units mph --psd fra-class-4 --out psd.csv --plot fig.png"
        ),
        formatter_class=Formatter,
    )
    _common(p)
    p.add_argument("--speed", type=_args.cli_positive, required=True, help="forward speed in --units")
    p.add_argument(
        "--input",
        action="append",
        choices=tuple(_INPUT_NAMES),
        help="track input, repeatable (default: alignment)",
    )
    p.add_argument(
        "--psd",
        default="fra-class-4",
        help="track spectrum: fra-class-1 ... fra-class-6, erri-low, erri-high",
    )
    p.add_argument(
        "--coherence",
        action="append",
        metavar="IN:IN=VALUE",
        help="constant correlation between two inputs' spectra, e.g. alignment:cross-level=0.3, "
        "repeatable (default: uncorrelated)",
    )
    p.add_argument(
        "--shaping-filter",
        metavar="ALPHA:SIGMA",
        help="instead of --psd: a first-order spectrum S = (2 ALPHA SIGMA^2/pi)/(Omega^2 + ALPHA^2) "
        "of the one input (corner ALPHA [rad/m], RMS SIGMA [m]); exact variances, no PSDs",
    )
    lo, hi, n = DEFAULT_FREQUENCIES
    p.add_argument(
        "--frequencies",
        default=f"{lo:g}:{hi:g}:{n}",
        help="start:stop:count of the log-spaced frequency grid [Hz]",
    )
    p.add_argument(
        "--tolerance", type=_args.cli_positive, default=1e-6, help="relative RMS change to stop [-]"
    )
    p.add_argument("--max-iterations", type=int, default=200, help="iteration limit")
    p.add_argument(
        "--relaxation", type=_args.cli_positive, default=1.0, help="initial relaxation of the update, (0, 1]"
    )
    p.add_argument(
        "--start-rms",
        action="append",
        metavar="ELEMENT=RMS",
        help="starting RMS of one nonlinear element [m] or [rad], repeatable (default: --amplitude), "
        "e.g. to look for another fixed point from a simulation's RMS values",
    )
    p.add_argument(
        "--hold",
        action="append",
        metavar="ELEMENT",
        help="keep this nonlinear element at its starting RMS instead of iterating it, repeatable; "
        "the response's RMS of it is printed (for scans of the map RMS -> RMS')",
    )
    p.add_argument(
        "--geometry-tail",
        choices=("refuse", "hold"),
        default="refuse",
        help="geometry tables beyond their ends: 'refuse' needs +-4 sigma inside the table, 'hold' "
        "continues each table by its end values (a stated model; the simulator stops there)",
    )
    p.add_argument(
        "--jenkins-closure",
        choices=JENKINS_CLOSURES,
        default="rayleigh",
        help="friction joints with a stick stiffness: 'rayleigh' gives each one (stiffness, damping) "
        "pair; 'bouc-wen' an internal hysteretic coordinate (Wen's equivalent linearisation of a "
        "Bouc-Wen element; needs the spectrum on frequencies, not --shaping-filter)",
    )
    p.add_argument(
        "--bouc-wen-exponent",
        type=float,
        default=DEFAULT_BOUC_WEN_EXPONENT,
        help="Bouc-Wen exponent n >= 1 [-] of --jenkins-closure bouc-wen",
    )
    p.add_argument("--out", type=Path, help="write a CSV of the PSDs per Hz")
    p.add_argument("--plot", type=Path, help="write the truck lateral displacement PSD panels (PNG, PDF)")
    p.set_defaults(run=_run)


def _report(r: RandomResponse, unit: str, factor: float) -> None:
    state = "consistent" if r.converged else "NOT consistent"
    print(
        f"statistical linearisation at {r.speed / factor:g} {unit}: {state} after {r.iterations} "
        f"iterations (last change {r.history[-1] if r.history.size else float('nan'):.2e})"
    )
    print("RMS of the DOFs and element forces:")
    for name, u, v in zip(r.outputs, r.units, r.rms, strict=True):
        print(f"  {name:<48} {v:12.5g} {u}")
    print("nonlinear elements: RMS, rate RMS, response RMS, equivalent gains")
    resp = r.element_response_rms if r.element_response_rms.size else np.full(len(r.elements), np.nan)
    for e, s, sv, s2 in zip(r.elements, r.element_rms, r.element_rate_rms, resp, strict=True):
        g = ", ".join(f"{k} {v:.5g}" for k, v in r.gains[e].items())
        print(f"  {e:<40} {s:11.4e} {sv:11.4e} {s2:11.4e}  {g}")


def _run(args: argparse.Namespace) -> int:
    if args.out:
        check_output("--out", args.out)
    if args.plot:
        check_output("--plot", args.plot, plot=True)
        require_matplotlib()
    factor = SPEED_UNITS[args.units]
    speed = args.speed * factor
    if args.max_iterations < 1:
        raise InvalidInputError(f"--max-iterations {args.max_iterations} must be >= 1")
    if not 0 < args.relaxation <= 1:
        raise InvalidInputError(f"--relaxation {args.relaxation:g} must lie in (0, 1]")
    inputs = [_INPUT_NAMES[i] for i in (args.input or ["alignment"])]
    model = _model(args)
    lin = _lin(args)
    kwargs: dict[str, Any] = {
        "inputs": inputs,
        "linearization": lin,
        "tolerance": args.tolerance,
        "max_iterations": args.max_iterations,
        "relaxation": args.relaxation,
        "start_rms": _start_rms(args.start_rms or []),
        "hold": list(args.hold or []),
        "geometry_tail": args.geometry_tail,
        "jenkins_closure": args.jenkins_closure,
        "bouc_wen_exponent": args.bouc_wen_exponent,
    }
    if args.shaping_filter:
        if args.coherence or args.out or args.plot:
            raise InvalidInputError("--shaping-filter gives variances only: no --coherence, --out or --plot")
        kwargs["shaping_filter"] = _filter(args.shaping_filter)
        what = f"shaping filter {args.shaping_filter}"
    else:
        from freightdyn.track import spectrum as named_spectrum

        spectrum = named_spectrum(args.psd)
        f = _grid(args.frequencies)
        kwargs.update(spectrum=spectrum, frequency=f)
        if args.coherence:
            kwargs["cross"] = _coherence(args.coherence, inputs, spectrum, f, speed)
        what = f"{args.psd}, {f.size} frequencies {f[0]:g}-{f[-1]:g} Hz"
    print(
        f"{model.name}: {args.speed:g} {args.units} ({speed:.4g} m/s), inputs {', '.join(inputs)}, {what}",
        file=sys.stderr,
    )
    try:
        r = statistical_linearization(model, speed, **kwargs)
    except ConvergenceError as exc:
        if isinstance(exc.partial, RandomResponse):
            _report(exc.partial, args.units, factor)
        raise
    _report(r, args.units, factor)
    if args.out:
        cols = [*r.outputs, *(f"{e} coordinate" for e in r.elements)]
        units = [*r.units, *("m" for _ in r.elements)]
        data = np.vstack([r.psd, r.element_psd]) if r.elements else r.psd
        with atomic_write(args.out, newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["frequency_hz", *(f"{c} [{u}^2/Hz]" for c, u in zip(cols, units, strict=True))])
            for k, fk in enumerate(r.frequency):
                w.writerow([fk, *data[:, k]])
        print(f"wrote {args.out} (one-sided PSD per Hz)")
    if args.plot:
        fig: Any = plot_random_response(
            r, title=f"{model.name}, {args.speed:g} {args.units}, {args.psd}, statistical linearisation"
        )
        with atomic_path(args.plot) as tmp:
            fig.savefig(tmp, dpi=120)
        print(f"wrote {args.plot}")
    return 0
