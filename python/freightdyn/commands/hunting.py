"""The ``hunting`` subcommand: limit-cycle branch by speed stepping, points A and B.

One row per speed of ``--speeds start:stop:step`` (in sweep order; a negative step sweeps down)
with the columns ``speed`` [--units], ``amplitude`` (largest |lateral displacement| of the leading
wheelset over the final window [m]), ``frequency`` [Hz], ``hunting`` (true/false) and ``stopped``
(the event that ended the speed's run, if any). The criterion is documented in
:mod:`freightdyn.hunting`.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from freightdyn import _args
from freightdyn._io import check_output
from freightdyn._plotting import require_matplotlib
from freightdyn.commands._help import Formatter
from freightdyn.commands.simulate import (
    SPEED_UNITS,
    add_model_options,
    add_run_options,
    model_from_args,
    run_options,
)
from freightdyn.errors import InvalidInputError

__all__ = ["register", "sweep"]


def sweep(text: str, unit: str) -> np.ndarray:
    """Speeds of ``start:stop:step`` in SI (``unit`` per value); a negative step sweeps down."""
    try:
        start, stop, step = (float(x) for x in text.split(":"))
    except ValueError:
        raise InvalidInputError(f"--speeds must be start:stop:step, got {text!r}") from None
    _args.positive("--speeds start", start, unit)
    _args.positive("--speeds stop", stop, unit)
    if step == 0 or not math.isfinite(step):
        raise InvalidInputError(f"--speeds step = {step:g} {unit}: must be finite and non-zero")
    if (stop - start) * step < 0:
        raise InvalidInputError(f"--speeds {text}: the step's sign does not lead from {start:g} to {stop:g}")
    lo, hi = min(start, stop), max(start, stop)
    n = _args.grid_count(
        ("--speeds start", lo), ("--speeds stop", hi), ("--speeds step", abs(step)), unit, 10_000
    )
    return np.asarray((start + step * np.arange(n)) * SPEED_UNITS[unit], dtype=np.float64)


def _run(args: argparse.Namespace) -> int:
    if args.out:
        check_output("--out", args.out)
    if args.plot:
        check_output("--plot", args.plot, plot=True)
        require_matplotlib()
    speeds = sweep(args.speeds, args.units)
    model = model_from_args(args)
    opts = run_options(args, model, float(speeds.max()) * args.dwell)
    if "track" in opts:
        raise InvalidInputError("--track does not apply to hunting (the branch is traced on smooth track)")
    opts.pop("initial", None)
    opts.pop("initial_velocity", None)
    show = None
    if not args.quiet and (args.progress or sys.stderr.isatty()):

        def show(done: int, total: int) -> None:
            sys.stderr.write(f"\r[{'#' * round(30 * done / total):<30}] speed {done}/{total}")
            if done >= total:
                sys.stderr.write("\n")
            sys.stderr.flush()

    # Imported here: freightdyn.hunting pulls in scipy (through freightdyn.signals), which would
    # slow every command's start by more than a second.
    from freightdyn.hunting import limit_cycle_branch

    branch = limit_cycle_branch(
        model,
        speeds,
        dwell=args.dwell,
        window=args.window,
        threshold=args.threshold,
        sustain=args.sustain,
        initial_amplitude=args.initial_amplitude,
        progress=show,
        **opts,
    )
    f = SPEED_UNITS[args.units]
    print(f"{model.name}: {speeds.size} speeds, {args.dwell:g} s each, final window {args.window:g} s")
    print(f"  {'speed [' + args.units + ']':>14} {'amplitude [mm]':>15} {'frequency [Hz]':>15} hunting")
    for v, a, fr, h, s in zip(
        branch.speed, branch.amplitude, branch.frequency, branch.hunting, branch.stopped, strict=True
    ):
        print(f"  {v / f:14.4g} {a * 1e3:15.4g} {fr:15.4g} {'yes' if h else 'no'} {s}")
    print(f"  point A (lowest speed sustaining hunting): {branch.point_a / f:.4g} {args.units}")
    print(f"  point B (highest speed with a limit cycle): {branch.point_b / f:.4g} {args.units}")
    if args.out:
        branch.to_csv(args.out, speed_unit=args.units, factor=f)
        print(f"  wrote {args.out}")
    if args.plot:
        fig = branch.plot(speed_unit=args.units, factor=f)
        fig.savefig(args.plot)
        print(f"  wrote {args.plot}")
    return 0


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``hunting`` subcommand."""
    p = sub.add_parser(
        "hunting",
        help="limit-cycle branch by speed stepping: amplitude and frequency vs speed, points A and B",
        description=(
            "Speed stepping: each speed runs --dwell seconds from the previous speed's final state "
            "(or a lateral disturbance of the leading wheelset); the final --window gives the "
            "amplitude and frequency of the leading wheelset's lateral motion and whether it hunts "
            "(amplitude >= --threshold and not decaying). Point A: lowest speed that sustains "
            "hunting; point B: highest speed with a bounded limit cycle."
        ),
        epilog=(
            "Example: freightdyn hunting --vehicle cooperrider --speeds 80:50:-0.5 "
            "--out branch.csv --plot fig.png"
        ),
        formatter_class=Formatter,
    )
    add_model_options(p)
    p.add_argument(
        "--speeds", default="80:50:-1", help="start:stop:step in --units (negative step: downwards)"
    )
    p.add_argument("--dwell", type=_args.cli_positive, default=10.0, help="time at each speed [s]")
    p.add_argument("--window", type=_args.cli_positive, default=3.0, help="final window of each speed [s]")
    p.add_argument(
        "--threshold", type=_args.cli_positive, default=1e-3, help="amplitude that counts as hunting [m]"
    )
    p.add_argument(
        "--sustain",
        type=_args.cli_positive,
        default=0.9,
        help="last/first third amplitude ratio of a sustained cycle [-]",
    )
    p.add_argument(
        "--initial-amplitude",
        type=_args.cli_positive,
        default=5e-3,
        help="lateral disturbance of the leading wheelset at the start and after a derailment [m]",
    )
    add_run_options(p)
    p.add_argument("--out", type=Path, help="CSV: speed, amplitude, frequency, hunting, stopped")
    p.add_argument("--plot", type=Path, help="limit-cycle diagram (PNG, PDF, ...)")
    p.set_defaults(run=_run)
