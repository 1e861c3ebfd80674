"""The ``limit-cycles`` subcommand: hunting limit cycles, amplitude vs speed.

``--method quasi-linear`` (default) traces the report's quasi-linear curve (describing functions
at the amplitudes of the critical mode, continuation in amplitude,
:func:`freightdyn.analysis.limit_cycles.quasi_linear`); ``--method continuation`` continues the
exact periodic orbits of the nonlinear model in speed by shooting, with Floquet multipliers
(:func:`freightdyn.analysis.limit_cycles.continuation`; models with stick/slip friction too). The
vehicle options are those of ``stability``. ``--out`` writes one row per cycle with the columns
``speed`` (in ``--units``), ``amplitude`` [m], ``frequency`` [Hz], ``stable`` (and ``floquet_max``
for continuation); progress goes to stderr.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path
from typing import Any

from freightdyn import _args
from freightdyn._io import atomic_path, atomic_write, check_output
from freightdyn._plotting import require_matplotlib
from freightdyn.analysis.limit_cycles import LimitCycleBranch, continuation, plot_limit_cycles, quasi_linear
from freightdyn.commands._help import Formatter
from freightdyn.commands.stability import SPEED_UNITS, _common, _lin, _model
from freightdyn.errors import ConvergenceError, InvalidInputError

__all__ = ["register"]


def _range(text: str, unit: str) -> tuple[float, float]:
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError as exc:
        raise InvalidInputError(f"--speeds must be start:stop, got {text!r}") from exc
    _args.positive("--speeds start", lo, unit)
    _args.positive("--speeds stop", hi, unit)
    if not hi > lo:
        raise InvalidInputError(f"--speeds {text}: stop must be > start ({unit})")
    f = SPEED_UNITS[unit]
    return lo * f, hi * f


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``limit-cycles`` subcommand."""
    p = sub.add_parser(
        "limit-cycles",
        help="hunting limit cycles: amplitude vs speed, stable and unstable",
        description=(
            "Limit cycles of a vehicle model: the quasi-linear curve (describing functions at the "
            "amplitudes of the critical mode, continuation in amplitude) or the exact periodic "
            "orbits continued in speed with their Floquet multipliers. Prints points A (lowest "
            "speed of any cycle) and B (highest speed of a stable cycle) as in the report's "
            "Figure 2-4."
        ),
        epilog=(
            "Example: freightdyn limit-cycles --vehicle ln-hopper --config 6 --model 9dof "
            "--speeds 10:80 --units mph --method quasi-linear --plot fig.png --out branches.csv. "
            "Amplitudes [m] of the reference coordinate (default: the leading wheelset's lateral)."
        ),
        formatter_class=Formatter,
    )
    _common(p)
    p.add_argument("--speeds", default="2:100", help="speed range start:stop in --units")
    p.add_argument(
        "--method",
        choices=("quasi-linear", "continuation"),
        default="quasi-linear",
        help="harmonic balance, or shooting continuation of the exact orbits",
    )
    p.add_argument(
        "--reference",
        default=None,
        help="DOF or element whose amplitude is given (default: first wheel/rail element's lateral)",
    )
    p.add_argument("--amplitude-min", type=_args.cli_positive, default=1e-4, help="first amplitude [m]")
    p.add_argument("--amplitude-max", type=_args.cli_positive, default=0.02, help="last amplitude [m]")
    p.add_argument(
        "--amplitude-step", type=_args.cli_positive, default=2.5e-4, help="initial amplitude step [m]"
    )
    p.add_argument(
        "--start-amplitude",
        type=_args.cli_positive,
        default=0.015,
        help="continuation: amplitude of the quasi-linear cycle to start from [m]",
    )
    p.add_argument(
        "--start-speed",
        type=_args.cli_positive,
        default=None,
        help=(
            "continuation: start from the cycle simulated at this speed (in --units; --start-amplitude "
            "is then the disturbance of the leading wheelset [m]) instead of the quasi-linear cycle"
        ),
    )
    p.add_argument(
        "--settle",
        type=_args.cli_positive,
        default=20.0,
        help="continuation with --start-speed: simulated time before the cycle is taken [s]",
    )
    p.add_argument(
        "--settle-step",
        type=_args.cli_positive,
        default=1e-4,
        help="continuation with --start-speed: the simulation's step [s]",
    )
    p.add_argument(
        "--steps-per-period",
        type=_args.cli_positive_int,
        default=1000,
        help="continuation: RK4 steps per period",
    )
    p.add_argument(
        "--max-points", type=_args.cli_positive_int, default=40, help="continuation: orbits per direction"
    )
    p.add_argument(
        "--arclength-step",
        type=_args.cli_positive,
        default=0.05,
        help="continuation: initial pseudo-arclength step (scaled unknowns) [-]",
    )
    p.add_argument("--out", type=Path, help="write the branch as CSV (speed in --units, amplitude m, Hz)")
    p.add_argument("--plot", type=Path, help="write amplitude vs speed (PNG, PDF)")
    p.set_defaults(run=_run)


def _write(path: Path, b: LimitCycleBranch, unit: str) -> None:
    f = SPEED_UNITS[unit]
    cont = b.method == "continuation"
    with atomic_write(path, newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["speed", "amplitude", "frequency", "stable", *(["floquet_max"] if cont else [])])
        for i in range(len(b)):
            row: list[Any] = [b.speed[i] / f, b.amplitude[i], b.frequency[i], int(b.stable[i])]
            if cont:
                row.append(b.floquet_max[i])
            w.writerow(row)


def _run(args: argparse.Namespace) -> int:
    if args.out:
        check_output("--out", args.out)
    if args.plot:
        check_output("--plot", args.plot, plot=True)
        require_matplotlib()
    if args.excitation != "sinusoidal":
        raise InvalidInputError("--excitation gaussian does not apply: limit cycles use describing functions")
    lo, hi = _range(args.speeds, args.units)
    model = _model(args)
    lin = _lin(args)
    print(f"limit-cycles: {args.method} on {model.name} ({len(model.dof_names)} DOF) ...", file=sys.stderr)
    try:
        if args.method == "quasi-linear":
            branch = quasi_linear(
                model,
                reference=args.reference,
                amplitude_min=args.amplitude_min,
                amplitude_max=args.amplitude_max,
                amplitude_step=args.amplitude_step,
                speed_min=lo,
                speed_max=hi,
                linearization=lin,
            )
        else:
            branch = continuation(
                model,
                reference=args.reference,
                start_amplitude=args.start_amplitude,
                amplitude_step=args.amplitude_step,
                speed_min=lo,
                speed_max=hi,
                steps_per_period=args.steps_per_period,
                max_points=args.max_points,
                step=args.arclength_step,
                linearization=lin,
                start_speed=None if args.start_speed is None else args.start_speed * SPEED_UNITS[args.units],
                settle=args.settle,
                settle_step=args.settle_step,
            )
    except ConvergenceError as exc:
        partial = exc.partial
        if isinstance(partial, LimitCycleBranch) and len(partial) and args.out:
            _write(args.out, partial, args.units)
            print(f"limit-cycles: wrote the {len(partial)} points found to {args.out}", file=sys.stderr)
        raise
    print(f"limit-cycles: {len(branch)} points", file=sys.stderr)
    _report(branch, args.units)
    if args.out:
        _write(args.out, branch, args.units)
        print(f"wrote {args.out} (speed in {args.units}, amplitude in m, frequency in Hz)")
    if args.plot:
        fig: Any = plot_limit_cycles([branch], speed_unit=args.units)
        with atomic_path(args.plot) as tmp:
            fig.savefig(tmp, dpi=120)
        print(f"wrote {args.plot}")
    return 0


def _report(b: LimitCycleBranch, unit: str) -> None:
    f = SPEED_UNITS[unit]
    print(f"{b.method} limit cycles of {b.reference}: {len(b)} points")
    for name, p in (
        ("A (lowest speed of a cycle)", b.point_a),
        ("B (highest speed of a stable cycle)", b.point_b),
    ):
        if p is None:
            print(f"  point {name}: none")
        else:
            kind = "fold" if p.fold else "end of branch or plateau"
            print(f"  point {name}: {p.speed / f:.4f} {unit}, amplitude {p.amplitude * 1e3:.3f} mm ({kind})")
    for s, a in b.folds:
        print(f"  fold at {s / f:.4f} {unit}, amplitude {a * 1e3:.3f} mm")
    for s, a in b.period_doublings:
        print(f"  period doubling at {s / f:.4f} {unit}, amplitude {a * 1e3:.3f} mm")
