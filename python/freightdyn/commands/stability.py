"""The ``stability`` and ``critical-speed`` subcommands: linear eigen analysis vs speed.

Models come from ``--model-file`` (a TOML model description) or ``--vehicle`` with ``--config`` and
``--model``: ``ln-hopper`` (configurations 1–8 of the report's Table 4-1), ``flat-car``
(configuration 1 empty, 2 loaded) with ``--model`` one of 5dof, 9dof, 11dof, 17dof, 19dof, 23dof;
or the validation cases ``wickens-wheelset`` and ``rigid-truck``. ``--case a|b|c`` selects one of
the report's three linearisation cases (:func:`freightdyn.models.presets.report_cases`). Speeds
are ``start:stop:step`` in ``--units`` (m/s or mph).
"""

from __future__ import annotations

import argparse
import csv
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from freightdyn import _args
from freightdyn._io import atomic_path, atomic_write, check_output
from freightdyn.analysis import critical_speed, eigen
from freightdyn.errors import InvalidInputError
from freightdyn.models import Linearization, Model, builders, freight, presets
from freightdyn.units import MPH

__all__ = ["CARS", "VEHICLES", "register"]


def _flat(config: int) -> freight.FreightCarParams:
    if config not in (1, 2):
        raise InvalidInputError("flat-car configurations: 1 (empty) or 2 (loaded)")
    return presets.flat_car(loaded=config == 2)


#: Built-in freight cars by name: functions of the configuration.
CARS: dict[str, Callable[[int], freight.FreightCarParams]] = {
    "ln-hopper": presets.ln_hopper,
    "flat-car": _flat,
}

#: Built-in validation models by name.
VEHICLES: dict[str, Callable[[], Model]] = {
    "wickens-wheelset": builders.restrained_wheelset,
    "rigid-truck": builders.rigid_truck,
}


def _speed_factor(units: str) -> float:
    return MPH if units == "mph" else 1.0


def _speeds(text: str, units: str) -> np.ndarray:
    try:
        start, stop, step = (float(x) for x in text.split(":"))
    except ValueError as exc:
        raise InvalidInputError(f"--speeds must be start:stop:step, got {text!r}") from exc
    u = "mph" if units == "mph" else "m/s"
    _args.positive("--speeds start", start, u)
    n = _args.grid_count(
        ("--speeds start", start), ("--speeds stop", stop), ("--speeds step", step), u, _args.MAX_SPEEDS
    )
    return (start + step * np.arange(n)) * _speed_factor(units)


def _case(args: argparse.Namespace) -> presets.LinearisationCase | None:
    return presets.report_cases()[args.case] if args.case else None


def _model(args: argparse.Namespace) -> Model:
    if args.model_file:
        return Model.load(args.model_file)
    name = args.vehicle or "ln-hopper"
    if name in VEHICLES:
        return VEHICLES[name]()
    if name not in CARS:
        known = ", ".join((*CARS, *VEHICLES))
        raise InvalidInputError(f"unknown vehicle {name!r}; built-in vehicles: {known}")
    params = CARS[name](args.config)
    case = _case(args)
    if case is not None:
        params = case.apply(params)
    return freight.build(params, args.model)


def _lin(args: argparse.Namespace) -> Linearization:
    case = _case(args)
    if case is not None:
        return case.linearization
    return Linearization(
        excitation=args.excitation, amplitude=args.amplitude, frequency=2 * math.pi * args.frequency
    )


def _common(p: argparse.ArgumentParser) -> None:
    src = p.add_mutually_exclusive_group()
    src.add_argument("--vehicle", help=f"built-in model: {', '.join((*CARS, *VEHICLES))}")
    src.add_argument("--model-file", type=Path, help="model description (TOML)")
    p.add_argument(
        "--config",
        type=_args.cli_positive_int,
        default=6,
        help="vehicle configuration (ln-hopper: 1-8; default 6)",
    )
    p.add_argument("--model", default="9dof", choices=tuple(freight.MODELS), help="model (default 9dof)")
    p.add_argument("--units", choices=("m/s", "mph"), default="m/s", help="speed units (default m/s)")
    p.add_argument(
        "--excitation",
        choices=("sinusoidal", "gaussian"),
        default="sinusoidal",
        help="linearisation of nonlinear elements (default sinusoidal)",
    )
    p.add_argument(
        "--amplitude",
        type=_args.cli_positive,
        default=3.175e-3,
        help="deflection amplitude (or RMS) of nonlinear elements [m] (default 1/8 in)",
    )
    p.add_argument(
        "--frequency",
        type=_args.cli_positive,
        default=2.0,
        help="frequency of the motion for the describing functions [Hz] (default 2)",
    )
    p.add_argument(
        "--case",
        choices=("a", "b", "c"),
        help=(
            "the report's linearisation cases (replace --amplitude and --frequency): a nominal, "
            "b small amplitude and low frequency, c as b with high conicity (freight cars only)"
        ),
    )


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``stability`` and ``critical-speed`` subcommands."""
    p = sub.add_parser("stability", help="eigenvalues, frequencies and damping ratios vs speed")
    _common(p)
    p.add_argument("--speeds", default="5:60:0.5", help="start:stop:step in --units (default 5:60:0.5)")
    p.add_argument("--out", type=Path, help="write a CSV with one row per speed and mode")
    p.add_argument("--plot", type=Path, help="write damping ratio and frequency vs speed (PNG, PDF)")
    p.set_defaults(run=_run_stability)
    q = sub.add_parser("critical-speed", help="linear critical speed and the mode that goes unstable")
    _common(q)
    q.add_argument(
        "--v-min", type=_args.cli_positive, default=1.0, help="lower end of the search in --units (default 1)"
    )
    q.add_argument(
        "--v-max",
        type=_args.cli_positive,
        default=150.0,
        help="upper end of the search in --units (default 150)",
    )
    q.add_argument(
        "--tolerance",
        type=_args.cli_positive,
        default=0.01,
        help="bracket width [m/s] (default 0.01; at least about 1e-13 m/s, the resolution of the speeds)",
    )
    q.set_defaults(run=_run_critical)


def _run_stability(args: argparse.Namespace) -> int:
    if args.out:
        check_output("--out", args.out)
    if args.plot:
        check_output("--plot", args.plot, plot=True)
    speeds = _speeds(args.speeds, args.units)
    model = _model(args)
    modes = eigen(model, speeds, _lin(args))
    factor = _speed_factor(args.units)
    least = modes.least_damped()
    print(f"{model.name}: {len(model.dof_names)} DOF, {modes.speeds.size} speeds")
    print(f"  {'speed [' + args.units + ']':>14} {'least damped ζ':>15} {'frequency [Hz]':>15}")
    stride = max(1, modes.speeds.size // 20)
    for i in range(0, modes.speeds.size, stride):
        j = least[i]
        zeta, freq = modes.damping_ratio[i, j], modes.frequency[i, j]
        print(f"  {modes.speeds[i] / factor:14.4g} {zeta:15.5f} {freq:15.4f}")
    if args.out:
        with atomic_write(args.out, newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["speed", "mode", "real", "imag", "frequency", "damping_ratio"])
            for i, v in enumerate(modes.speeds):
                for j in range(modes.eigenvalues.shape[1]):
                    lam = modes.eigenvalues[i, j]
                    w.writerow([v, j, lam.real, lam.imag, modes.frequency[i, j], modes.damping_ratio[i, j]])
        print(f"wrote {args.out} (speed in m/s, eigenvalues in 1/s, frequency in Hz)")
    if args.plot:
        from freightdyn.analysis.plots import plot_stability

        with atomic_path(args.plot) as tmp:
            plot_stability(modes, speed_unit=args.units).savefig(tmp, dpi=120)
        print(f"wrote {args.plot}")
    return 0


def _run_critical(args: argparse.Namespace) -> int:
    if not args.v_max > args.v_min:
        raise InvalidInputError(f"--v-max = {args.v_max:g}: must be > --v-min = {args.v_min:g} {args.units}")
    model = _model(args)
    f = _speed_factor(args.units)
    cs = critical_speed(
        model,
        v_min=args.v_min * f,
        v_max=args.v_max * f,
        step=(args.v_max - args.v_min) * f / 100.0,
        tolerance=args.tolerance,
        linearization=_lin(args),
    )
    if cs is None:
        print(f"{model.name}: stable from {args.v_min} to {args.v_max} {args.units}")
        return 0
    half = cs.tolerance / 2
    print(f"{model.name}: critical speed {cs.speed:.4f} m/s ({cs.speed / MPH:.4f} mph) ± {half:.2g} m/s")
    print(f"  unstable mode: {cs.frequency:.4f} Hz, eigenvalue {cs.eigenvalue:.6g} 1/s")
    for name, c in zip(cs.dof_names, cs.mode_shape, strict=True):
        phase = math.degrees(math.atan2(c.imag, c.real))
        print(f"    {name:<28} amplitude {abs(c):8.4f}  phase {phase:8.2f} deg")
    return 0
