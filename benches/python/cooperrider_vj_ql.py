"""Quasi-linear limit cycles of the Cooperrider bogie with Vermeulen–Johnson creep, against the continuation.

The builder's bogie with the refdata's creep law (Vermeulen–Johnson, μ = 0.15, axle load
133.64 kN) and its dead-band flange. The periodic-orbit continuation (shooting, Floquet
multipliers) is run from an 11.5 mm cycle down through the fold (point A) onto the unstable branch
towards the Hopf point, and up the stable branch; the quasi-linear curve (with the describing
function of creep saturation, `creep_df.rs`) is traced from 0.05 mm to 16 mm. The script prints
the comparison (stable-branch amplitude at the orbits' speeds, point A, the Hopf point) and draws
docs/validation/img/limit_cycles_cooperrider_vj.png.

Usage: ``python benches/python/cooperrider_vj_ql.py [--cache FILE.json]`` (the continuation takes
several minutes; with ``--cache`` its orbits are kept in FILE.json and read back on the next run).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from freightdyn.analysis import critical_speed
from freightdyn.analysis.limit_cycles import LimitCycleBranch, continuation, quasi_linear
from freightdyn.errors import ConvergenceError
from freightdyn.models import Model
from freightdyn.models.builders import cooperrider_bogie

IMG = Path(__file__).resolve().parents[2] / "docs" / "validation" / "img"


def vj_bogie() -> Model:
    """The builder's Cooperrider bogie with the refdata's Vermeulen–Johnson creep law."""
    return cooperrider_bogie(creep_saturation=True)


def run_continuation(m: Model) -> dict[str, Any]:
    """The continuation down from an 11.5 mm cycle (through the fold to the Hopf point) and up."""
    out: dict[str, Any] = {"speed": [], "amplitude": [], "frequency": [], "stable": [], "folds": []}
    for direction, points in ((-1, 70), (1, 40)):
        t0 = time.perf_counter()
        try:
            b = continuation(
                m,
                start_amplitude=0.0115,
                speed_min=40.0,
                speed_max=100.0,
                max_points=points,
                directions=(direction,),
            )
        except ConvergenceError as exc:
            print(f"continuation ({direction:+d}) stopped: {exc}")
            assert isinstance(exc.partial, LimitCycleBranch)
            b = exc.partial
        dt = time.perf_counter() - t0
        print(f"continuation ({direction:+d}): {len(b)} orbits in {dt:.1f} s, folds {b.folds}")
        out["speed"] += b.speed.tolist()
        out["amplitude"] += b.amplitude.tolist()
        out["frequency"] += b.frequency.tolist()
        out["stable"] += [float(s) for s in b.stable]
        out["folds"] += [list(f) for f in b.folds]
    return out


def compare(ql: LimitCycleBranch, cont: dict[str, Any], vc: float) -> dict[str, float]:
    """Print and return the comparison numbers (differences relative to the continuation)."""
    assert ql.point_a is not None
    fold_amp = ql.point_a.amplitude
    v = np.asarray(cont["speed"])
    a = np.asarray(cont["amplitude"])
    st = np.asarray(cont["stable"]) > 0.5
    out: dict[str, float] = {}
    for label, part, sel in (
        ("stable", ql.stable & (ql.amplitude > fold_amp), st),
        ("unstable", ~ql.stable & (ql.amplitude < fold_amp), ~st),
    ):
        order = np.argsort(ql.speed[part])
        vq, aq = ql.speed[part][order], ql.amplitude[part][order]
        inside = sel & (v >= vq.min()) & (v <= vq.max())
        interp = np.interp(v[inside], vq, aq)
        err = (interp - a[inside]) / a[inside]
        print(f"{label} branch: {inside.sum()} orbits in {vq.min():.3f}..{vq.max():.3f} m/s (quasi-linear)")
        for vv, aa, qq, ee in sorted(zip(v[inside], a[inside], interp, err, strict=True)):
            print(
                f"   V {vv:8.4f}  exact {aa * 1e3:8.4f} mm  quasi-linear {qq * 1e3:8.4f} mm"
                f"  {100 * ee:+6.2f} %"
            )
        k = int(np.argmax(np.abs(err)))
        print(
            f"   max |diff| {100 * abs(err[k]):.2f} % at {v[inside][k]:.3f} m/s, "
            f"median {100 * np.median(np.abs(err)):.2f} %"
        )
        out[f"{label}_max"] = float(np.max(np.abs(err)))
        out[f"{label}_vmax"] = float(vq.max())
        out[f"{label}_count"] = float(inside.sum())
    folds = [f for f in cont["folds"] if f[1] > 5e-3]
    fold = min(folds, key=lambda f: f[0])
    out["fold_speed"], out["fold_amplitude"] = float(fold[0]), float(fold[1])
    out["ql_a_speed"], out["ql_a_amplitude"] = ql.point_a.speed, ql.point_a.amplitude
    print(
        f"point A: quasi-linear {ql.point_a.speed:.4f} m/s at {ql.point_a.amplitude * 1e3:.3f} mm, "
        f"continuation fold {fold[0]:.4f} m/s at {fold[1] * 1e3:.3f} mm: "
        f"{100 * (ql.point_a.speed / fold[0] - 1):+.3f} % in speed"
    )
    small = int(np.argmin(a))
    out["hopf_ql"] = float(ql.speed[0])
    print(
        f"Hopf end: quasi-linear {ql.speed[0]:.4f} m/s at {ql.amplitude[0] * 1e3:.3f} mm, "
        f"linear critical speed {vc:.4f} m/s, continuation's smallest orbit {v[small]:.4f} m/s "
        f"at {a[small] * 1e3:.4f} mm"
    )
    return out


def figure(ql: LimitCycleBranch, cont: dict[str, Any], vc: float, path: Path) -> None:
    """Quasi-linear curve (lines) and continuation orbits (markers), point A, V_c, the flange clearance."""
    from freightdyn._plotting import pyplot

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for stable_part, style, label in ((True, "-", "stable"), (False, "--", "unstable")):
        y = np.where(ql.stable == stable_part, ql.amplitude * 1e3, np.nan)
        ax.plot(ql.speed, y, style, color="C0", label=f"quasi-linear (creep DF), {label}")
    v = np.asarray(cont["speed"])
    a = np.asarray(cont["amplitude"]) * 1e3
    st = np.asarray(cont["stable"]) > 0.5
    ax.plot(v[st], a[st], "o", ms=3.5, color="C1", label="continuation, stable")
    ax.plot(v[~st], a[~st], "o", ms=3.5, mfc="none", color="C1", label="continuation, unstable")
    if ql.point_a is not None:
        ax.plot(ql.point_a.speed, ql.point_a.amplitude * 1e3, "s", color="C0")
        pa = (ql.point_a.speed, ql.point_a.amplitude * 1e3)
        ax.annotate("A", pa, textcoords="offset points", xytext=(-12, 4))
    ax.axvline(vc, color="0.5", lw=0.8, ls=":")
    ax.annotate("V_c", (vc, 0.5), textcoords="offset points", xytext=(3, 0), color="0.4")
    ax.axhline(9.1, color="0.7", lw=0.8, ls=":")
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("leading wheelset lateral amplitude [mm]")
    ax.set_title("Cooperrider bogie, Vermeulen-Johnson creep (mu = 0.15), dead-band flange")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


def main() -> None:
    m = vj_bogie()
    cache = Path(sys.argv[sys.argv.index("--cache") + 1]) if "--cache" in sys.argv else None
    if cache is not None and cache.exists():
        cont = json.loads(cache.read_text())
    else:
        cont = run_continuation(m)
        if cache is not None:
            cache.write_text(json.dumps(cont))
    if "--continuation-only" in sys.argv:
        return
    cs = critical_speed(m, v_min=1.0, v_max=200.0, step=1.0, tolerance=1e-6)
    assert cs is not None
    t0 = time.perf_counter()
    ql = quasi_linear(
        m, amplitude_min=5e-5, amplitude_max=0.013, amplitude_step=1e-4, speed_min=30.0, speed_max=150.0
    )
    dt = time.perf_counter() - t0
    print(f"quasi-linear: {len(ql)} points in {dt:.3f} s; A {ql.point_a}, B {ql.point_b}")
    compare(ql, cont, cs.speed)
    figure(ql, cont, cs.speed, IMG / "limit_cycles_cooperrider_vj.png")


if __name__ == "__main__":
    main()
