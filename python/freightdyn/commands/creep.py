"""The ``creep`` subcommand: creep forces of one contact patch, for one case or a CSV of cases.

``freightdyn creep --theory {linear,fastsim,exact,table,shen-hedrick-elkins,polach} --a A --b B
--normal-force N --mu MU [--shear-modulus G --poisson-ratio NU] [--shear-modulus-2 G2 --poisson-ratio-2 NU2]
[--grid NX NY] (--cx CX --cy CY --spin PHI | --cases cases.csv --out out.csv)``

Lengths [m], spin [1/m], forces [N], moments [N·m], moduli [Pa]; the moduli default to steel
(G = 82 GPa, ν = 0.28). ``--poisson`` / ``--poisson-2`` are deprecated spellings of
``--poisson-ratio`` / ``--poisson-ratio-2`` (the name ``hertz`` uses). The output forces ``fx, fy`` and
moment ``mz`` act on the wheel and oppose the creepage (docs/conventions.md). ``cases.csv`` has
the columns ``cx, cy, spin``; the output repeats them and adds ``fx, fy, mz``.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys

import numpy as np

from freightdyn import _args
from freightdyn._io import atomic_write, check_output
from freightdyn.commands._help import Formatter
from freightdyn.creep import (
    STEEL_POISSON_RATIO,
    STEEL_SHEAR_MODULUS,
    CreepCurve,
    CreepTable,
    combined_material,
    creep_forces,
)
from freightdyn.errors import InvalidInputError

__all__ = ["register"]


class _Deprecated(argparse.Action):
    """Store the value; when given by its deprecated spelling, say which one to use instead."""

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: object,
        option_string: str | None = None,
    ) -> None:
        if option_string is not None and option_string != self.option_strings[0]:
            print(
                f"freightdyn creep: warning: {option_string} is deprecated, use {self.option_strings[0]}",
                file=sys.stderr,
            )
        setattr(namespace, self.dest, values)


CHOICES = ("linear", "fastsim", "exact", "table", "shen-hedrick-elkins", "polach")


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``creep`` subcommand."""
    p = sub.add_parser(
        "creep",
        help="creep forces of a contact patch (linear, FASTSIM, exact, table, SHE, Polach)",
        description=(
            "Creep forces on the wheel for Kalker's creepages. Lengths in m, spin in 1/m, forces in "
            "N, moduli in Pa (steel by default). Forces act on the wheel and oppose the creepage."
        ),
        epilog=(
            "Example: freightdyn creep --theory fastsim --a 0.006 --b 0.006 --normal-force 1e5 "
            "--mu 0.3 --cy 0.001"
        ),
        formatter_class=Formatter,
    )
    p.add_argument("--theory", choices=CHOICES, required=True, help="creep theory or law")
    p.add_argument(
        "--a", type=_args.cli_positive, required=True, help="semi-axis along the rolling direction [m]"
    )
    p.add_argument("--b", type=_args.cli_positive, required=True, help="lateral semi-axis [m]")
    p.add_argument("--normal-force", type=_args.cli_positive, required=True, help="normal force N [N]")
    p.add_argument("--mu", type=_args.cli_non_negative, required=True, help="coefficient of friction [-]")
    p.add_argument(
        "--shear-modulus",
        type=_args.cli_positive,
        default=STEEL_SHEAR_MODULUS,
        help="shear modulus of the wheel [Pa] (default %(default)s: steel)",
    )
    p.add_argument(
        "--poisson-ratio",
        "--poisson",
        dest="poisson_ratio",
        action=_Deprecated,
        type=_args.cli_finite,
        default=STEEL_POISSON_RATIO,
        help="Poisson's ratio of the wheel [-] (default %(default)s: steel; --poisson is deprecated)",
    )
    p.add_argument(
        "--shear-modulus-2",
        type=_args.cli_positive,
        default=None,
        help="shear modulus of the rail [Pa] (default: as the wheel)",
    )
    p.add_argument(
        "--poisson-ratio-2",
        "--poisson-2",
        dest="poisson_ratio_2",
        action=_Deprecated,
        type=_args.cli_finite,
        default=None,
        help="Poisson's ratio of the rail [-] (default: as the wheel; --poisson-2 is deprecated)",
    )
    p.add_argument(
        "--grid",
        type=_args.cli_positive_int,
        nargs=2,
        metavar=("NX", "NY"),
        default=None,
        help="grid for fastsim (default 20 20), exact (default 40 40) and table (default 20) solves",
    )
    p.add_argument("--cx", type=_args.cli_finite, default=None, help="longitudinal creepage ξ [-]")
    p.add_argument("--cy", type=_args.cli_finite, default=None, help="lateral creepage η [-]")
    p.add_argument("--spin", type=_args.cli_finite, default=None, help="spin creepage φ [1/m]")
    p.add_argument("--cases", default=None, help="CSV file with columns cx, cy, spin")
    p.add_argument("--out", default=None, help="output CSV (with --cases): cx, cy, spin, fx, fy, mz")
    p.add_argument("--json", action="store_true", help="print a single case as JSON")
    p.set_defaults(run=_run_creep)


def _read_cases(path: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            lines = [line for line in fh if line.strip() and not line.startswith("#")]
    except OSError as exc:
        raise InvalidInputError(f"--cases: cannot read {path!r}: {exc.strerror or exc}") from exc
    except UnicodeDecodeError as exc:
        raise InvalidInputError(f"--cases: {path!r} is not UTF-8 text (a binary file?)") from exc
    if not lines:
        raise InvalidInputError(f"--cases: {path!r} is empty (need a header cx, cy, spin and rows)")
    # The separator: ',' (default), ';' or a tab, as the header line uses it.
    header = lines[0]
    delimiter = next((d for d in (",", ";", "\t") if d in header), ",")
    cols: dict[str, list[float]] = {"cx": [], "cy": [], "spin": []}
    rows = csv.reader(lines, delimiter=delimiter)
    names = [n.strip() for n in next(rows)]
    index = {}
    for c in cols:
        if c not in names:
            raise InvalidInputError(
                f"--cases {path}: missing column {c!r} (need cx, cy, spin; header read as {names})"
            )
        index[c] = names.index(c)
    for k, row in enumerate(rows, start=2):
        for c in cols:
            text = row[index[c]].strip() if index[c] < len(row) else ""
            try:
                v = float(text)
            except ValueError as exc:
                hint = " (decimal comma? write the decimal mark as '.')" if "," in text else ""
                raise InvalidInputError(
                    f"--cases {path}, line {k}: {c} = {text!r} is not a number{hint}"
                ) from exc
            if not math.isfinite(v):
                raise InvalidInputError(f"--cases {path}, line {k}: {c} = {text!r} must be finite")
            cols[c].append(v)
    return np.array(cols["cx"]), np.array(cols["cy"]), np.array(cols["spin"])


def _compute(args: argparse.Namespace, cx: np.ndarray, cy: np.ndarray, cs: np.ndarray) -> CreepCurve:
    if args.theory == "table":
        mat = combined_material(
            shear_modulus=args.shear_modulus,
            poisson_ratio=args.poisson_ratio,
            shear_modulus_2=args.shear_modulus_2,
            poisson_ratio_2=args.poisson_ratio_2,
        )
        ratio = args.a / args.b if args.b > 0 else float("nan")
        lo, hi = min(0.2, ratio), max(5.0, ratio)
        ratios = sorted({lo, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0, hi})
        grid = 20 if args.grid is None else max(args.grid)
        table = CreepTable(poisson_ratio=mat.poisson_ratio, ellipse_ratios=ratios, grid=grid)
        return table.forces(
            a=args.a,
            b=args.b,
            normal_force=args.normal_force,
            friction=args.mu,
            shear_modulus=mat.shear_modulus,
            longitudinal=cx,
            lateral=cy,
            spin=cs,
        )
    grid = args.grid if args.grid is not None else ((40, 40) if args.theory == "exact" else (20, 20))
    return creep_forces(
        theory=args.theory,
        a=args.a,
        b=args.b,
        normal_force=args.normal_force,
        friction=args.mu,
        longitudinal=cx,
        lateral=cy,
        spin=cs,
        shear_modulus=args.shear_modulus,
        poisson_ratio=args.poisson_ratio,
        shear_modulus_2=args.shear_modulus_2,
        poisson_ratio_2=args.poisson_ratio_2,
        grid=tuple(grid),
    )


def _run_creep(args: argparse.Namespace) -> int:
    single = [args.cx, args.cy, args.spin]
    if args.cases is not None:
        if any(v is not None for v in single):
            raise InvalidInputError("give either --cx/--cy/--spin or --cases, not both")
        if args.out is None:
            raise InvalidInputError("--cases needs --out")
        check_output("--out", args.out)
        cx, cy, cs = _read_cases(args.cases)
        curve = _compute(args, cx, cy, cs)
        with atomic_write(args.out, newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["cx", "cy", "spin", "fx", "fy", "mz"])
            for row in zip(
                curve.longitudinal, curve.lateral, curve.spin, curve.fx, curve.fy, curve.mz, strict=True
            ):
                w.writerow([repr(float(v)) for v in row])
        print(f"wrote {len(curve.fx)} cases to {args.out} (forces on the wheel [N], mz [N*m])")
        return 0
    if args.out is not None:
        raise InvalidInputError("--out needs --cases")
    cx, cy, cs = (np.array([0.0 if v is None else v]) for v in single)
    curve = _compute(args, cx, cy, cs)
    result = {"fx": float(curve.fx[0]), "fy": float(curve.fy[0]), "mz": float(curve.mz[0])}
    if args.json:
        inputs = {k: v for k, v in vars(args).items() if k not in ("run", "json", "command")}
        json.dump({"input": inputs, "result": result}, sys.stdout, indent=2)
        print()
        return 0
    print(
        f"creep forces on the wheel ({args.theory}): cx = {cx[0]:g}, cy = {cy[0]:g}, spin = {cs[0]:g} 1/m, "
        f"N = {args.normal_force:g} N, mu = {args.mu:g}"
    )
    print(f"  fx = {result['fx']:.6e} N")
    print(f"  fy = {result['fy']:.6e} N")
    print(f"  mz = {result['mz']:.6e} N*m")
    return 0
