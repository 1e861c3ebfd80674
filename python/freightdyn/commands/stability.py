"""The ``stability`` and ``critical-speed`` subcommands: linear eigen analysis vs speed.

Models come from ``--vehicle``: a model description file (TOML, :meth:`freightdyn.models.Model.load`;
``--model-file`` is the same), or a built-in name: ``ln-hopper`` (configurations 1–8 of the
report's Table 4-1), ``flat-car`` (configuration 1 empty, 2 loaded) with ``--model`` one of 5dof,
9dof, 11dof, 17dof, 19dof, 23dof; or the validation cases ``wickens-wheelset`` and ``rigid-truck``.
``--case a|b|c`` selects one of the report's three linearisation cases
(:func:`freightdyn.models.presets.report_cases`). The freight cars' parameters are changed with the
named options (``--creep-scale``, ``--axle-torsional-stiffness``, ...) or ``--set NAME=VALUE``
(any field of :class:`~freightdyn.models.freight.FreightCarParams`' wheelset, truck or body, through
:meth:`~freightdyn.models.freight.FreightCarParams.with_`; the validation builders' keyword
arguments). An option that does not apply to the chosen vehicle is an error. Speeds and the
tolerance are in ``--units`` (m/s, mph or km/h); values of ``--set`` may carry a unit
(``--set side_bearing_preload=2000lbf``, :data:`freightdyn.units.FACTORS`).
"""

from __future__ import annotations

import argparse
import csv
import math
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from freightdyn import _args, _core, units
from freightdyn._io import atomic_path, atomic_write, check_output
from freightdyn._plotting import require_matplotlib
from freightdyn.analysis import critical_speed, eigen
from freightdyn.commands._help import Formatter
from freightdyn.errors import InvalidInputError
from freightdyn.models import Linearization, Model, builders, freight, presets
from freightdyn.units import MPH

__all__ = ["CARS", "CAR_OPTIONS", "DEFAULT_CONFIG", "VEHICLES", "register"]


def _flat(config: int) -> freight.FreightCarParams:
    if config not in (1, 2):
        raise InvalidInputError(f"--config {config}: flat-car configurations are 1 (empty) or 2 (loaded)")
    return presets.flat_car(loaded=config == 2)


#: Built-in freight cars by name: functions of the configuration.
CARS: dict[str, Callable[[int], freight.FreightCarParams]] = {
    "ln-hopper": presets.ln_hopper,
    "flat-car": _flat,
}

#: Each car's configurations and the one used without ``--config``.
CONFIGS: dict[str, tuple[int, ...]] = {"ln-hopper": tuple(range(1, 9)), "flat-car": (1, 2)}
DEFAULT_CONFIG: dict[str, int] = {"ln-hopper": 6, "flat-car": 1}

#: Built-in validation models by name.
VEHICLES: dict[str, Callable[..., Model]] = {
    "wickens-wheelset": builders.restrained_wheelset,
    "rigid-truck": builders.rigid_truck,
}

#: Named freight-car options: option name -> (parameter of FreightCarParams.with_, help).
CAR_OPTIONS: dict[str, tuple[str, str]] = {
    "creep-scale": ("creep_scale", "factor on all creep coefficients [-] (preset 1)"),
    "conicity": ("conicity", "effective conicity λ [-] (replaces the tabulated geometry)"),
    "axle-torsional-stiffness": (
        "axle_torsional_stiffness",
        "torsional stiffness of the axle between the wheels [N·m/rad]",
    ),
    "primary-lateral-stiffness": (
        "primary_lateral_stiffness",
        "wheelset-to-side-frame lateral stiffness per wheelset [N/m] (17/19/23dof)",
    ),
    "primary-yaw-stiffness": (
        "primary_yaw_stiffness",
        "wheelset-to-side-frame yaw stiffness per wheelset [N·m/rad] (17/19/23dof)",
    ),
    "warp-stiffness": ("warp_stiffness", "truck warp stiffness [N·m/rad]"),
    "lateral-stiffness": ("lateral_stiffness", "truck-to-bolster lateral stiffness [N/m]"),
    "body-bending-stiffness": ("bending_stiffness", "car-body lateral bending stiffness [N·m/rad]"),
    "body-torsional-stiffness": ("torsional_stiffness", "car-body torsional stiffness [N·m/rad]"),
    "centerplate-friction": ("centerplate_friction", "centerplate friction coefficient [-]"),
    "side-bearing-friction": ("side_bearing_friction", "side-bearing friction coefficient [-]"),
    "side-bearing-preload": ("side_bearing_preload", "preload of each side bearing [N]"),
    "lateral-friction": ("lateral_friction", "break-out force of the wedges in lateral [N]"),
    "warp-friction": ("warp_friction", "break-out moment of the wedges against warp [N·m]"),
    "roll-friction": ("roll_friction", "break-out moment of the wedges against body roll [N·m]"),
}

#: Speed units of ``--units`` [m/s per unit].
SPEED_UNITS: dict[str, float] = {"m/s": 1.0, "mph": MPH, "km/h": 1000.0 / 3600.0}

_VALUE = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(\S*)\s*$")


def _speed_factor(unit: str) -> float:
    return SPEED_UNITS[unit]


def _speeds(text: str, unit: str) -> np.ndarray:
    try:
        start, stop, step = (float(x) for x in text.split(":"))
    except ValueError as exc:
        raise InvalidInputError(f"--speeds must be start:stop:step, got {text!r}") from exc
    _args.positive("--speeds start", start, unit)
    n = _args.grid_count(
        ("--speeds start", start), ("--speeds stop", stop), ("--speeds step", step), unit, _args.MAX_SPEEDS
    )
    return (start + step * np.arange(n)) * _speed_factor(unit)


def _value(name: str, text: str) -> float:
    """A number with an optional unit of :data:`freightdyn.units.FACTORS` (``2000lbf``), in SI."""
    m = _VALUE.match(text)
    if m is None:
        raise InvalidInputError(f"--set {name}={text!r}: expected a number with an optional unit")
    v, unit = float(m.group(1)), m.group(2)
    return units.to_si(v, unit) if unit else v


def _sets(args: argparse.Namespace) -> dict[str, float]:
    """Changes of the vehicle's parameters from ``--set`` and the named options, in SI."""
    out: dict[str, float] = {}
    for item in args.set or []:
        name, sep, text = item.partition("=")
        if not sep or not name.strip():
            raise InvalidInputError(f"--set {item!r}: expected NAME=VALUE, e.g. creep_scale=0.5")
        out[name.strip()] = _value(name.strip(), text)
    for opt, (field, _) in CAR_OPTIONS.items():
        v = getattr(args, opt.replace("-", "_"))
        if v is not None:
            out[field] = v
    return out


def _given(args: argparse.Namespace, *names: str) -> list[str]:
    """The options among ``names`` (attribute names) that were given on the command line."""
    return ["--" + n.replace("_", "-") for n in names if getattr(args, n) not in (None, [], False)]


def _reject(args: argparse.Namespace, what: str, names: list[str]) -> None:
    given = _given(args, *names)
    if given:
        raise InvalidInputError(f"{', '.join(given)} do(es) not apply to {what}")


def _case(args: argparse.Namespace) -> presets.LinearisationCase | None:
    return presets.report_cases()[args.case] if args.case else None


def _is_file(vehicle: str) -> bool:
    return vehicle.lower().endswith(".toml") or Path(vehicle).is_file()


def _model(args: argparse.Namespace) -> Model:
    car_only = ["config", "model", *(o.replace("-", "_") for o in CAR_OPTIONS)]
    source = args.model_file or (Path(args.vehicle) if args.vehicle and _is_file(args.vehicle) else None)
    if source is not None:
        _reject(args, f"a model file ({source})", [*car_only, "set"])
        if args.case == "c":
            raise InvalidInputError("--case c imposes a conicity on the freight-car presets only")
        return Model.load(source)
    name = args.vehicle or "ln-hopper"
    if name in VEHICLES:
        _reject(args, f"the validation model {name!r} (use --set NAME=VALUE for its parameters)", car_only)
        if args.case == "c":
            raise InvalidInputError("--case c imposes a conicity on the freight-car presets only")
        try:
            return VEHICLES[name](**_sets(args))
        except TypeError as exc:
            raise InvalidInputError(f"--set for {name!r}: {exc}") from exc
    if name not in CARS:
        known = ", ".join((*CARS, *VEHICLES))
        raise InvalidInputError(
            f"unknown vehicle {name!r}; built-in vehicles: {known}, or a model file (.toml)"
        )
    config = DEFAULT_CONFIG[name] if args.config is None else args.config
    params = CARS[name](config)
    case = _case(args)
    if case is not None:
        params = case.apply(params)
    changes = _sets(args)
    if changes:
        params = params.with_(**changes)
    return freight.build(params, args.model or "9dof")


def _lin(args: argparse.Namespace) -> Linearization:
    case = _case(args)
    if case is not None:
        return case.linearization
    return Linearization(
        excitation=args.excitation, amplitude=args.amplitude, frequency=2 * math.pi * args.frequency
    )


def _common(p: argparse.ArgumentParser) -> None:
    src = p.add_mutually_exclusive_group()
    src.add_argument(
        "--vehicle",
        help=f"built-in model ({', '.join((*CARS, *VEHICLES))}) or a model file (.toml) (default: ln-hopper)",
    )
    src.add_argument("--model-file", type=Path, help="model description (TOML), as --vehicle FILE")
    p.add_argument(
        "--config",
        type=int,
        default=None,
        help="freight-car configuration: ln-hopper 1-8 (Table 4-1; default 6), flat-car 1 empty "
        "or 2 loaded (default 1)",
    )
    p.add_argument(
        "--model",
        default=None,
        choices=tuple(freight.MODELS),
        help="freight-car model (default 9dof)",
    )
    p.add_argument("--units", choices=tuple(SPEED_UNITS), default="m/s", help="speed units")
    p.add_argument(
        "--excitation",
        choices=("sinusoidal", "gaussian"),
        default="sinusoidal",
        help="linearisation of nonlinear elements",
    )
    p.add_argument(
        "--amplitude",
        type=_args.cli_positive,
        default=_core.LINEARIZATION_DEFAULT_AMPLITUDE,
        help="deflection amplitude (or RMS) of nonlinear elements [m] (3.175e-3 = 1/8 in)",
    )
    p.add_argument(
        "--frequency",
        type=_args.cli_positive,
        default=_core.LINEARIZATION_DEFAULT_FREQUENCY / (2.0 * math.pi),
        help="frequency of the motion for the describing functions [Hz]",
    )
    p.add_argument(
        "--case",
        choices=("a", "b", "c"),
        help=(
            "the report's linearisation cases (replace --amplitude and --frequency): a nominal, "
            "b small amplitude and low frequency, c as b with high conicity (freight cars only)"
        ),
    )
    g = p.add_argument_group("freight-car parameters (ln-hopper, flat-car; default: the preset's value)")
    for opt, (_, text) in CAR_OPTIONS.items():
        g.add_argument(f"--{opt}", type=float, default=None, metavar="X", help=text)
    g.add_argument(
        "--set",
        action="append",
        metavar="NAME=VALUE",
        help="set any parameter by name, in SI or with a unit (creep_scale=0.5, "
        "lateral_stiffness=12000lbf/in): a field of the freight car's wheelset, truck or body, or a "
        "keyword argument of the validation builders; repeatable",
    )


_EPILOG = (
    "Example: freightdyn {cmd} --vehicle ln-hopper --config 6 --model 17dof --units mph. "
    "Speeds in --units; forces [N], stiffnesses [N/m] or [N·m/rad] unless --set gives a unit."
)


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``stability`` and ``critical-speed`` subcommands."""
    fmt = Formatter
    p = sub.add_parser(
        "stability",
        help="eigenvalues, frequencies and damping ratios vs speed",
        description=(
            "Linear stability of a vehicle model: its eigenvalues at each speed, linearised by "
            "describing functions, tracked from speed to speed. Prints the least damped mode per "
            "speed; --out writes every mode, --plot draws damping ratio and frequency vs speed."
        ),
        epilog=_EPILOG.format(cmd="stability"),
        formatter_class=fmt,
    )
    _common(p)
    p.add_argument("--speeds", default="5:60:0.5", help="start:stop:step in --units")
    p.add_argument(
        "--out",
        type=Path,
        help="write a CSV with one row per speed and mode (speed in --units, eigenvalues in 1/s)",
    )
    p.add_argument("--plot", type=Path, help="write damping ratio and frequency vs speed (PNG, PDF)")
    p.set_defaults(run=_run_stability)
    q = sub.add_parser(
        "critical-speed",
        help="linear critical speed and the mode that goes unstable",
        description=(
            "The lowest speed between --v-min and --v-max at which an eigenvalue of the linearised "
            "model crosses into the right half plane (scan in 100 steps, then bisection), with the "
            "frequency and shape of the mode that goes unstable."
        ),
        epilog=_EPILOG.format(cmd="critical-speed"),
        formatter_class=fmt,
    )
    _common(q)
    q.add_argument("--v-min", type=_args.cli_positive, default=1.0, help="lower end of the search in --units")
    q.add_argument(
        "--v-max", type=_args.cli_positive, default=150.0, help="upper end of the search in --units"
    )
    q.add_argument("--tolerance", type=_args.cli_positive, default=0.01, help="bracket width in --units")
    q.set_defaults(run=_run_critical)


def _run_stability(args: argparse.Namespace) -> int:
    if args.out:
        check_output("--out", args.out)
    if args.plot:
        check_output("--plot", args.plot, plot=True)
        require_matplotlib()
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
        column = _speed_column(args.units)
        with atomic_write(args.out, newline="") as fh:
            w = csv.writer(fh)
            w.writerow([column, "mode", "real", "imag", "frequency", "damping_ratio"])
            for i, v in enumerate(modes.speeds):
                for j in range(modes.eigenvalues.shape[1]):
                    lam = modes.eigenvalues[i, j]
                    w.writerow(
                        [v / factor, j, lam.real, lam.imag, modes.frequency[i, j], modes.damping_ratio[i, j]]
                    )
        print(f"wrote {args.out} ({column}: speed in {args.units}, eigenvalues in 1/s, frequency in Hz)")
    if args.plot:
        from freightdyn.analysis.plots import plot_stability

        fig: Any = plot_stability(modes, speed_unit=args.units)
        with atomic_path(args.plot) as tmp:
            fig.savefig(tmp, dpi=120)
        print(f"wrote {args.plot}")
    return 0


def _speed_column(unit: str) -> str:
    """The CSV column of the speed in ``unit``: speed_m_s, speed_mph or speed_km_h."""
    return "speed_" + unit.replace("/", "_")


def _run_critical(args: argparse.Namespace) -> int:
    if not args.v_max > args.v_min:
        raise InvalidInputError(f"--v-max = {args.v_max:g}: must be > --v-min = {args.v_min:g} {args.units}")
    model = _model(args)
    f = _speed_factor(args.units)
    lin = _lin(args)
    if eigen(model, [args.v_min * f], lin).eigenvalues.real.max() > 0.0:
        # A result, not an error: e.g. a truck with no restraint hunts at every speed.
        print(
            f"{model.name}: already unstable at --v-min = {args.v_min:g} {args.units}: the critical "
            "speed is below the search range"
        )
        return 0
    cs = critical_speed(
        model,
        v_min=args.v_min * f,
        v_max=args.v_max * f,
        step=(args.v_max - args.v_min) * f / 100.0,
        tolerance=args.tolerance * f,
        linearization=lin,
    )
    if cs is None:
        print(f"{model.name}: stable from {args.v_min:g} to {args.v_max:g} {args.units}")
        return 0
    half = cs.tolerance / 2
    print(
        f"{model.name}: critical speed {cs.speed / f:.4f} {args.units} ± {half / f:.2g} {args.units} "
        f"({cs.speed:.4f} m/s, {cs.speed / MPH:.4f} mph)"
    )
    print(f"  unstable mode: {cs.frequency:.4f} Hz, eigenvalue {cs.eigenvalue:.6g} 1/s")
    for name, c in zip(cs.dof_names, cs.mode_shape, strict=True):
        phase = math.degrees(math.atan2(c.imag, c.real))
        print(f"    {name:<28} amplitude {abs(c):8.4f}  phase {phase:8.2f} deg")
    return 0
