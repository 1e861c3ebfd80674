"""The ``response`` subcommand: forced response to track irregularities in the frequency domain.

Transfer functions of the linearised vehicle to a track input applied at every wheelset with its
delay, and with ``--psd`` the response PSDs and RMS values for a published track spectrum. The
vehicle options are those of ``stability`` (built-in cars with ``--config``/``--model``, model
files, ``--set``, the linearisation options); ``--vehicle ln-hopper-vertical`` (or
``flat-car-vertical``) is the vertical check model, driven by the vertical profile.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from freightdyn import _args, _core
from freightdyn._io import atomic_path, atomic_write, check_output
from freightdyn._plotting import require_matplotlib
from freightdyn.analysis import response as resp
from freightdyn.analysis import ride
from freightdyn.commands import stability
from freightdyn.commands._help import Formatter
from freightdyn.errors import InvalidInputError
from freightdyn.models import Linearization, Model

__all__ = ["FIGURE_2_6", "register"]

#: The outputs of the report's Figure 2-6 (9 DOF open hopper on alignment input).
FIGURE_2_6: tuple[str, ...] = ("front_truck.lateral", "front_truck.warp", "body.lateral", "body.roll")

#: Outputs of the vertical model drawn by default.
VERTICAL_DEFAULT: tuple[str, ...] = ("body.vertical", "body.pitch", "front_truck.vertical")

_INPUT_NAMES = {
    "alignment": "alignment",
    "cross-level": "cross_level",
    "cross_level": "cross_level",
    "gauge": "gauge",
    "profile": "profile",
}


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


def _vehicle(args: argparse.Namespace) -> tuple[Model | resp.VerticalModel, bool, float | None, float | None]:
    """The model, whether it is the vertical one, and its truck-centre spacing and wheelbase [m]."""
    name = args.vehicle or ""
    if name in _core.VERTICAL_VEHICLES:
        stability._reject(
            args,
            f"the vertical model {name!r}",
            ["model", "model_file", "case", "set", *(o.replace("-", "_") for o in stability.CAR_OPTIONS)],
        )
        base = name.removesuffix("-vertical")
        config = stability.DEFAULT_CONFIG[base] if args.config is None else args.config
        vm = resp.vertical_model(name, config)
        params = stability.CARS[base](config)
        return vm, True, 2 * params.body.truck_half_spacing, 2 * params.truck.half_wheelbase
    model = stability._model(args)
    spacing = wheelbase = None
    if (args.vehicle or "ln-hopper") in stability.CARS and not args.model_file:
        config = stability.DEFAULT_CONFIG[args.vehicle or "ln-hopper"] if args.config is None else args.config
        params = stability.CARS[args.vehicle or "ln-hopper"](config)
        spacing, wheelbase = 2 * params.body.truck_half_spacing, 2 * params.truck.half_wheelbase
    return model, False, spacing, wheelbase


def _outputs(args: argparse.Namespace, dofs: list[str], vertical: bool) -> list[Any]:
    outs: list[Any] = []
    if args.outputs == "all":
        outs = list(dofs)
    elif args.outputs:
        outs = [o.strip() for o in args.outputs.split(",") if o.strip()]
    else:
        default = VERTICAL_DEFAULT if vertical else FIGURE_2_6
        outs = [d for d in default if d in dofs] or list(dofs)
    for point in args.point or []:
        parts = point.split(":")
        try:
            x = float(parts[1]) if len(parts) > 1 else 0.0
            h = float(parts[2]) if len(parts) > 2 else 0.0
        except ValueError as exc:
            raise InvalidInputError(f"--point {point!r}: expected BODY[:x[:height]] in m") from exc
        if len(parts) > 3 or not parts[0]:
            raise InvalidInputError(f"--point {point!r}: expected BODY[:x[:height]] in m")
        direction = "vertical" if vertical else "lateral"
        outs.append(resp.acceleration(parts[0], direction, x=x, height=h))
    outs += [resp.force(e) for e in args.force or []]
    outs += [resp.l_over_v(e) for e in args.l_over_v or []]
    return outs


def _run(args: argparse.Namespace) -> int:
    if args.out:
        check_output("--out", args.out)
    if args.plot:
        check_output("--plot", args.plot, plot=True)
        require_matplotlib()
    speed = args.speed * stability._speed_factor(args.units)
    freqs = _grid(args.frequencies)
    model, vertical, spacing, wheelbase = _vehicle(args)
    base_model = model.model if isinstance(model, resp.VerticalModel) else model
    dofs = list(base_model.compile().dof_names)
    inputs = [_INPUT_NAMES[i] for i in (args.input or ["profile" if vertical else "alignment"])]
    spectrum = None
    if args.psd and not args.bode:
        from freightdyn.track import spectrum as named_spectrum

        spectrum = named_spectrum(args.psd)
    lin: Linearization = stability._lin(args)
    outs = _outputs(args, dofs, vertical)
    print(
        f"{base_model.name}: {len(dofs)} DOF at {args.speed:g} {args.units} ({speed:.4g} m/s), "
        f"inputs {', '.join(inputs)}, {freqs.size} frequencies {freqs[0]:g}-{freqs[-1]:g} Hz",
        file=sys.stderr,
    )
    fr = resp.frequency_response(model, speed, freqs, inputs=inputs, outputs=outs, linearization=lin)
    if spectrum is None:
        _report_transfer(args, fr)
        return 0
    psd = resp.response_psd(fr, spectrum)
    print(f"response to {args.psd} {', '.join(inputs)}: RMS over {freqs[0]:g}-{freqs[-1]:g} Hz")
    for name, unit, r in zip(psd.outputs, psd.units, psd.rms, strict=True):
        print(f"  {name:<60} {r:12.5g} {unit}")
    if args.ride:
        _report_ride(psd)
    if args.out:
        with atomic_write(args.out, newline="") as fh:
            w = csv.writer(fh)
            w.writerow(
                [
                    "frequency_hz",
                    "wavelength_m",
                    *(f"{n} [{u}^2/Hz]" for n, u in zip(psd.outputs, psd.units, strict=True)),
                ]
            )
            for k, f in enumerate(psd.frequency):
                w.writerow([f, speed / f, *psd.psd[:, k]])
        print(f"wrote {args.out} (one-sided PSD per Hz)")
    if args.plot:
        from freightdyn.analysis.response_plots import dropout_frequencies, plot_psd_panels

        drops: list[tuple[str, list[float]]] = []
        fmax = float(freqs[-1])
        if spacing is not None and wheelbase is not None:
            drops = [
                (
                    f"(n-1/2)V/L, truck centres L={spacing:.2f} m",
                    dropout_frequencies(speed, spacing, fmax, symmetric=True),
                ),
                ("nV/L, truck centres", dropout_frequencies(speed, spacing, fmax)),
                (
                    f"(n-1/2)V/(2b), wheelbase 2b={wheelbase:.2f} m",
                    dropout_frequencies(speed, wheelbase, fmax, symmetric=True),
                ),
            ]
        truck = "front_truck.lateral" if "front_truck.lateral" in psd.outputs else None
        fig: Any = plot_psd_panels(
            psd,
            [o for o in psd.outputs][:4],
            dropouts=drops,
            kinematic_from=truck,
            title=f"{base_model.name}, {args.speed:g} {args.units}, {args.psd} {', '.join(inputs)}",
        )
        with atomic_path(args.plot) as tmp:
            fig.savefig(tmp, dpi=120)
        print(f"wrote {args.plot}")
    return 0


def _report_transfer(args: argparse.Namespace, fr: resp.FrequencyResponse) -> None:
    print(f"transfer functions ({len(fr.outputs)} outputs x {len(fr.inputs)} inputs); peak |H|:")
    for o, (name, unit) in enumerate(zip(fr.outputs, fr.units, strict=True)):
        for i, inp in enumerate(fr.inputs):
            a = np.abs(fr.values[o, i])
            k = int(np.argmax(a))
            print(f"  {name:<48} / {inp:<11} {a[k]:12.5g} {unit}/m at {fr.frequency[k]:.4g} Hz")
    if args.out:
        with atomic_write(args.out, newline="") as fh:
            w = csv.writer(fh)
            head = ["frequency_hz", "wavelength_m"]
            for name, unit in zip(fr.outputs, fr.units, strict=True):
                for inp in fr.inputs:
                    head += [f"{name}/{inp} amplitude [{unit}/m]", f"{name}/{inp} phase [deg]"]
            w.writerow(head)
            for k, f in enumerate(fr.frequency):
                row: list[float] = [f, fr.speed / f]
                for o in range(len(fr.outputs)):
                    for i in range(len(fr.inputs)):
                        h = fr.values[o, i, k]
                        row += [abs(h), math.degrees(math.atan2(h.imag, h.real))]
                w.writerow(row)
        print(f"wrote {args.out} (amplitude and phase per unit input at the leading wheelset)")
    if args.plot:
        from freightdyn.analysis.response_plots import plot_bode

        fig: Any = plot_bode(fr, 0, 0)
        with atomic_path(args.plot) as tmp:
            fig.savefig(tmp, dpi=120)
        print(f"wrote {args.plot}")


def _report_ride(psd: resp.ResponsePSD) -> None:
    weighted: dict[str, float] = {}
    for name, unit, k in zip(psd.outputs, psd.units, range(len(psd.outputs)), strict=True):
        if unit != "m/s^2":
            continue
        axis, w = ("z", "Wk") if " vertical " in name else ("y", "Wd")
        a_w = ride.weighted_rms(psd.frequency, psd.psd[k], w)
        weighted.setdefault(axis, a_w)
        print(f"  ride: {name}: a_w ({w}, ISO 2631-1) = {a_w:.4g} m/s^2")
    if not weighted:
        print("  ride: no acceleration output (add --point BODY[:x[:height]])")
        return
    total = ride.total_value(weighted)
    print(f"  ride: vibration total value a_v = {total:.4g} m/s^2: {ride.comfort_reaction(total)}")


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``response`` subcommand."""
    p = sub.add_parser(
        "response",
        help="forced response: transfer functions and response PSDs to track irregularities",
        description=(
            "Frequency response of the linearised vehicle to a track input at every wheelset with "
            "its delay (the wheelbase filtering, 'dropout'). Without --psd (or with --bode) it "
            "gives transfer functions (amplitude and phase per metre of input vs frequency and "
            "wavelength); with --psd the response PSDs and RMS for a track spectrum."
        ),
        epilog=(
            "Example: freightdyn response --vehicle ln-hopper --config 6 --model 9dof --speed 40 "
            "--units mph --input alignment --psd fra-class-4 --out psd.csv --plot fig.png. "
            "--vehicle ln-hopper-vertical gives the vertical check model (input profile)."
        ),
        formatter_class=Formatter,
    )
    stability._common(p)
    p.add_argument("--speed", type=_args.cli_positive, required=True, help="forward speed in --units")
    p.add_argument(
        "--input",
        action="append",
        choices=tuple(_INPUT_NAMES),
        help="track input, repeatable (default: alignment; profile for the vertical model)",
    )
    p.add_argument(
        "--psd",
        help="track spectrum: fra-class-1 ... fra-class-6, erri-low, erri-high (default: none, "
        "transfer functions only)",
    )
    p.add_argument("--bode", action="store_true", help="transfer functions (Bode plot) even with --psd")
    p.add_argument(
        "--frequencies",
        default="0.05:20:2000",
        help="start:stop:count of the log-spaced frequency grid [Hz]",
    )
    p.add_argument(
        "--outputs",
        help="comma-separated DOF names, or 'all' (default: Figure 2-6's front_truck.lateral, "
        "front_truck.warp, body.lateral, body.roll; body and truck bounce for the vertical model)",
    )
    p.add_argument(
        "--point",
        action="append",
        metavar="BODY[:X[:H]]",
        help="acceleration of a body point at X forward and H above its centre [m], repeatable",
    )
    p.add_argument("--force", action="append", metavar="ELEMENT", help="an element's force, repeatable")
    p.add_argument(
        "--l-over-v", action="append", metavar="ELEMENT", help="a wheel/rail element's linear L/V, repeatable"
    )
    p.add_argument(
        "--ride",
        action="store_true",
        help="ISO 2631-1 weighted RMS (Wd lateral, Wk vertical) of the acceleration outputs",
    )
    p.add_argument("--out", type=Path, help="write a CSV of PSDs (with --psd) or amplitude and phase")
    p.add_argument("--plot", type=Path, help="write PSD panels (with --psd) or a Bode plot (PNG, PDF)")
    p.set_defaults(run=_run)
