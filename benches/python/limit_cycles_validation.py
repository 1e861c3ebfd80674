"""Validation runs of the limit-cycle analyses for docs/validation/limit_cycles.md.

Runs the quasi-linear curve and the periodic-orbit continuation on the flanged restrained wheelset
and the Cooperrider bogie, and against the continuation long simulations of the same models
(constant-speed runs settled on the cycle at the continuation's stable orbits' speeds, and ramp-downs
at three rates for point A, extrapolated to zero rate); on the 5 DOF half car the quasi-linear curve
into the flange, the continuation's unstable branch, the shooting attempt on the flange-bounded
cycle and the stable branch from settled runs and slow ramp-downs (``five_dof``). Prints the comparison numbers and writes the
figures into docs/validation/img/.

Usage: python benches/python/limit_cycles_validation.py [--no-simulation] [--5dof]
(--5dof: the 5 DOF car's section alone, about 8 minutes on a loaded machine.)
(about 5 minutes on one quiet core; the simulations are RK4 at 1e-4 s, finer than the continuation's
1000 steps per period.)
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time
from pathlib import Path

import numpy as np

from freightdyn.analysis import eigen
from freightdyn.analysis.limit_cycles import LimitCycleBranch, continuation, plot_limit_cycles, quasi_linear
from freightdyn.errors import ConvergenceError, FreightDynError
from freightdyn.hunting import cycle_measures, leading_wheelset, limit_cycle_ramp, rate_extrapolation
from freightdyn.models import vehicles
from freightdyn.models.builders import restrained_wheelset
from freightdyn.simulation import simulate

IMG = Path(__file__).resolve().parents[2] / "docs" / "validation" / "img"
STEP = 1e-4  # simulation step [s]; constant-speed runs use min(STEP, period / 1000), never coarser than the
# continuation's 1000 RK4 steps per period
RATES = (0.4, 0.1, 0.025)  # ramp rates [m/s per s], geometric (ratio 4)


def compare(name: str, ql: LimitCycleBranch, ex: LimitCycleBranch, floor: float) -> None:
    part = ql.stable & (ql.amplitude > floor)
    order = np.argsort(ql.speed[part])
    vq, aq = ql.speed[part][order], ql.amplitude[part][order]
    sel = ex.stable & (ex.speed >= vq.min()) & (ex.speed <= vq.max())
    interp = np.interp(ex.speed[sel], vq, aq)
    err = np.abs(interp - ex.amplitude[sel]) / ex.amplitude[sel]
    print(f"{name}: {sel.sum()} stable exact orbits in {vq.min():.2f}..{vq.max():.2f} m/s")
    for v, a, q, e in zip(ex.speed[sel], ex.amplitude[sel], interp, err, strict=True):
        print(
            f"   V {v:8.3f}  exact {a * 1e3:7.3f} mm  quasi-linear {q * 1e3:7.3f} mm  diff {100 * e:5.1f} %"
        )
    print(f"   max diff {100 * err.max():.1f} %, median {100 * np.median(err):.1f} %")
    for label, b in (("quasi-linear", ql), ("continuation", ex)):
        print(
            f"   {label}: point A {b.point_a}, point B {b.point_b}, folds {b.folds}, PD {b.period_doublings}"
        )


def settled_cycle(
    compiled, v: float, h: float, disturbance: float = 5e-3, piece: float = 12.0, limit: float = 240.0
):
    """A constant-speed run settled on its cycle.

    At v [m/s], step about h [s], from a lateral disturbance [m] of the leading wheelset, continued in pieces of `piece` [s] from the last state until the cycle has
    settled (amplitude change over the last five cycles below 1e-6), at most `limit` [s] (just
    above the critical speed the growth from 5 mm to the cycle is slow). A model with Jenkins
    friction joints should take one piece (each piece restarts their sliders relaxed).

    Returns (cycle measures of the last piece, simulated time [s], the settling drift).
    """
    k, dof, coef = leading_wheelset(compiled)
    spec: dict = {"initial": {dof: disturbance / coef}}
    total = 0.0
    h = piece / math.ceil(piece / h)
    while True:
        r = simulate(compiled, v, duration=piece, step=h, decimation=5, **spec)
        total += piece
        cm = cycle_measures(r.time, r.wheelset_lateral[:, k])
        drift = abs(cm.amplitude[-1] - cm.amplitude[-6]) / cm.amplitude[-1]
        if drift < 1e-6 or total >= limit:
            return cm, total, drift
        names = compiled.dof_names
        spec = {
            "initial": {n: float(x) for n, x in zip(names, r.displacement[-1], strict=True)},
            "initial_velocity": {n: float(x) for n, x in zip(names, r.velocity[-1], strict=True)},
        }


def against_simulation(name: str, model, ex: LimitCycleBranch, ramp: tuple[float, float], fig) -> None:
    """Settled constant-speed runs at the stable orbits' speeds, and ramp-downs for point A."""
    compiled = model.compile()
    idx = np.flatnonzero(ex.stable)
    idx = idx[np.argsort(ex.speed[idx])]
    pick = idx[:: max(1, idx.size // 8)]
    sim_v, sim_a = [], []
    errs, ferrs = [], []
    print(
        f"{name}: constant-speed runs (RK4, min({STEP:g} s, T/1000), from a 5 mm disturbance) vs continuation"
    )
    t0 = time.perf_counter()
    for i in pick:
        v = float(ex.speed[i])
        h = min(STEP, 1.0 / (1000.0 * float(ex.frequency[i])))
        cm, total, drift = settled_cycle(compiled, v, h)
        e = cm.amplitude[-1] / ex.amplitude[i] - 1.0
        fe = cm.frequency[-1] / ex.frequency[i] - 1.0
        errs.append(abs(e))
        ferrs.append(abs(fe))
        sim_v.append(v)
        sim_a.append(cm.amplitude[-1])
        print(
            f"   V {v:8.3f} h {h:.3g} s  continuation {ex.amplitude[i] * 1e3:8.4f} mm {ex.frequency[i]:7.4f} Hz  "
            f"simulation {cm.amplitude[-1] * 1e3:8.4f} mm {cm.frequency[-1]:7.4f} Hz  "
            f"diff {100 * e:+.2e} % / {100 * fe:+.2e} %  settled to {drift:.1e} over 5 cycles after {total:g} s"
        )
    print(
        f"   {len(pick)} runs in {time.perf_counter() - t0:.1f} s: max |diff| amplitude "
        f"{100 * max(errs):.2e} %, frequency {100 * max(ferrs):.2e} %"
    )
    pa = ex.point_a.speed if ex.point_a is not None else math.nan
    lagged, slow = [], None
    from freightdyn._plotting import pyplot

    zfig, zax = pyplot().subplots(figsize=(7, 4))
    near = ex.stable & (ex.speed < ramp[0] + 2.0)
    o = np.argsort(ex.speed[near])
    zax.plot(
        ex.speed[near][o], ex.amplitude[near][o] * 1e3, "o-", color="C1", ms=3, label="continuation, stable"
    )
    zax.axvline(pa, color="C1", ls=":", label=f"continuation's point A {pa:.4f} m/s")
    for rate in RATES:
        t0 = time.perf_counter()
        b = limit_cycle_ramp(compiled, ramp[0], ramp[1], rate, settle=8.0, step=STEP, decimation=5)
        lagged.append(b.point_a)
        slow = b
        zax.plot(b.speed, b.amplitude * 1e3, "-", lw=0.8, label=f"ramp-down {rate:g} m/s²")
        print(
            f"   ramp {ramp[0]:g} -> {ramp[1]:g} m/s at {rate:g} m/s per s: {b.speed.size} cycles in "
            f"{time.perf_counter() - t0:.1f} s, collapse at {b.point_a:.4f} m/s "
            f"({100 * (b.point_a / pa - 1):+.3f} % from the continuation's point A {pa:.4f} m/s)"
        )
    # The square-root law of the collapse's lag below the dead band's end (docs): with
    # s = dRe(lambda)/dV at V_c from the linear eigen analysis, dV = sqrt(2 r ln(delta / threshold) / s).
    ev = np.asarray(eigen(model, [pa - 0.01, pa + 0.01]).eigenvalues)
    slope = float(np.diff(ev.real.max(axis=1))[0] / 0.02)
    for rate, a in zip(RATES, lagged, strict=True):
        pred = math.sqrt(2.0 * rate * math.log(9.1e-3 / 1e-3) / slope)
        print(
            f"   lag at {rate:g} m/s per s: measured {pa - a:.3f} m/s, square-root law {pred:.3f} m/s (s = {slope:.4f})"
        )
    for rs, exp, label in (
        (RATES[:2], 0.5, "r, r/4, exponent 1/2"),
        (RATES[1:], 0.5, "r/4, r/16, exponent 1/2"),
        (RATES, None, "three rates, exponent estimated"),
    ):
        vals = [lagged[RATES.index(r)] for r in rs]
        v0, p = rate_extrapolation(rs, vals, exponent=exp)
        print(f"   point A extrapolated ({label}): {v0:.4f} m/s (p = {p:.3f}), {100 * (v0 / pa - 1):+.3f} %")
        if exp is None:
            zax.axvline(v0, color="k", ls="--", lw=0.8, label=f"ramps extrapolated to zero rate {v0:.4f} m/s")
    zax.set_xlim(ramp[1], ramp[0])
    zax.set_xlabel("speed [m/s]")
    zax.set_ylabel("leading wheelset amplitude [mm]")
    zax.set_title(f"{name}: ramp-downs near point A")
    zax.grid(True, alpha=0.3)
    zax.legend(fontsize=8)
    zfig.tight_layout()
    zfig.savefig(IMG / f"limit_cycles_{name}_ramps.png", dpi=110)
    assert slow is not None
    # Amplitude along the slowest ramp on the stable orbits above its collapse.
    order = np.argsort(slow.speed)
    sel = ex.stable & (ex.speed > slow.point_a + 1.0) & (ex.speed < slow.speed.max() - 1.0)
    if sel.any():
        a = np.interp(ex.speed[sel], slow.speed[order], slow.amplitude[order])
        lag = np.abs(a - ex.amplitude[sel]) / ex.amplitude[sel]
        print(f"   slowest ramp vs {sel.sum()} stable orbits: max amplitude diff {100 * lag.max():.3f} %")
    ax = fig.axes[0]
    ax.plot(
        slow.speed, slow.amplitude * 1e3, "-", color="C3", lw=0.8, label=f"simulation, ramp {RATES[-1]} m/s²"
    )
    ax.plot(
        sim_v, np.array(sim_a) * 1e3, "x", color="C3", ms=7, label="simulation, settled at constant speed"
    )
    ax.legend(fontsize=8)


N5 = 2000  # RK4 steps per period of the shooting attempt on the flange-bounded cycle
RATES5 = (0.025, 0.00625, 0.0015625)  # ramp rates of the 5 DOF car [m/s per s], ratio 4
SPEEDS5 = (22.0, 23.0, 25.0, 27.5, 30.0, 32.5, 35.0, 40.0, 45.0, 50.0, 54.0)  # settled runs [m/s]


def five_dof(sim: bool) -> None:
    """The 5 DOF half car (L&N hopper, configuration 6).

    The quasi-linear curve into the flange (coarse, then fine through the corner at the flange's
    root), the continuation's unstable branch from the quasi-linear cycle at 8 mm down to its end,
    the shooting attempt on the stable flange-bounded cycle from a simulated start, and the stable
    branch from long simulations: settled constant-speed runs and ramp-downs extrapolated to zero
    rate for point A. Writes docs/validation/img/limit_cycles_5dof_stable.png.
    """
    car = vehicles.vehicle("ln-hopper", 6, "5dof")
    compiled = car.compile()
    t = time.perf_counter()
    parts = []
    for kw in (
        {"amplitude_min": 5e-4, "amplitude_step": 2.5e-4},
        {"amplitude_min": 0.0121, "amplitude_step": 5e-6, "speed_guess": 22.1},
    ):
        try:
            parts.append(quasi_linear(car, amplitude_max=0.0145, speed_max=80.0, **kw))
        except ConvergenceError as exc:
            print(f"5dof: quasi-linear from {kw['amplitude_min'] * 1e3:g} mm stopped: {exc}")
            parts.append(exc.partial)
    coarse, fine = parts
    ql = merge_quasi_linear(coarse, fine)
    print(f"5dof: quasi-linear {len(ql)} points in {time.perf_counter() - t:.2f} s")
    print(f"   fine part: point A {fine.point_a}, point B {fine.point_b}")
    for i in range(len(fine)):
        print(
            f"   A {fine.amplitude[i] * 1e3:8.4f} mm V {fine.speed[i]:8.4f} m/s f {fine.frequency[i]:.4f} Hz "
            f"stable {bool(fine.stable[i])}"
        )
    # Corner of the curve: the last unstable and the first stable point.
    # Point A: the corner (lowest speed), where the falling branch turns into the rising one.
    k = int(np.argmin(fine.speed))
    print(
        f"   corner (point A) {fine.speed[k]:.4f} m/s, {fine.amplitude[k] * 1e3:.4f} mm, {fine.frequency[k]:.4f} Hz"
    )
    t = time.perf_counter()
    try:
        un = continuation(
            car,
            start_amplitude=0.008,
            amplitude_step=2.5e-4,
            max_points=25,
            directions=(-1,),
            speed_min=5.0,
            speed_max=80.0,
        )
    except ConvergenceError as exc:
        print(f"5dof: continuation (unstable branch) stopped: {exc}")
        un = exc.partial
    print(f"5dof: continuation from 8 mm down, {len(un)} orbits in {time.perf_counter() - t:.1f} s")
    for i in range(len(un)):
        print(
            f"   V {un.speed[i]:8.4f} A {un.amplitude[i] * 1e3:8.4f} mm f {un.frequency[i]:.4f} Hz "
            f"floquet_max {un.floquet_max[i]:.4f} stable {bool(un.stable[i])}"
        )
    t = time.perf_counter()
    try:
        continuation(
            compiled,
            start_speed=25.0,
            start_amplitude=0.0125,
            steps_per_period=N5,
            max_points=3,
            directions=(1,),
            speed_min=15.0,
            speed_max=80.0,
        )
        print("5dof: the flange-bounded cycle converged (not expected; see limit_cycles.md)")
    except ConvergenceError as exc:
        print(
            f"5dof: shooting on the flange-bounded cycle from a simulated start at 25 m/s: {exc} ({time.perf_counter() - t:.1f} s)"
        )
    from freightdyn._plotting import pyplot

    fig, (ax, zx) = pyplot().subplots(1, 2, figsize=(11, 4.5))
    for a in (ax, zx):
        for stable_part, style in ((True, "-"), (False, "--")):
            a.plot(
                ql.speed,
                np.where(ql.stable == stable_part, ql.amplitude, np.nan) * 1e3,
                style,
                color="C0",
                label=f"quasi-linear, {'stable' if stable_part else 'unstable'}",
            )
        a.plot(
            un.speed,
            un.amplitude * 1e3,
            "o--",
            color="C1",
            ms=3,
            label="continuation (exact orbits), unstable",
        )
    if sim:
        sv, sa, sf = [], [], []
        print("5dof: constant-speed runs (RK4 1e-4 s, 40 s from a 12.5 mm disturbance), last ten cycles")
        for v in SPEEDS5:
            cm, _, _ = settled_cycle(compiled, v, STEP, disturbance=0.0125, piece=40.0, limit=40.0)
            a10 = cm.amplitude[-10:]
            q = float(np.interp(v, fine.speed[k:], fine.amplitude[k:], left=np.nan, right=np.nan))
            qf = float(np.interp(v, fine.speed[k:], fine.frequency[k:], left=np.nan, right=np.nan))
            print(
                f"   V {v:6.2f} simulation {cm.amplitude[-1] * 1e3:8.4f} mm (spread {np.ptp(a10) * 1e3:.4f} mm) "
                f"{cm.frequency[-1]:.4f} Hz  quasi-linear {q * 1e3:8.4f} mm {qf:.4f} Hz  "
                f"diff {100 * (q / cm.amplitude[-1] - 1):+.3f} % / {100 * (qf / cm.frequency[-1] - 1):+.2f} %"
            )
            sv.append(v)
            sa.append(cm.amplitude[-1])
            sf.append(cm.frequency[-1])
        for a in (ax, zx):
            a.plot(
                sv, np.array(sa) * 1e3, "x", color="C3", ms=7, label="simulation, settled at constant speed"
            )
        collapse = []
        for rate in RATES5:
            t0 = time.perf_counter()
            b = limit_cycle_ramp(
                compiled,
                23.0,
                20.5,
                rate,
                settle=8.0,
                initial_amplitude=0.0125,
                step=STEP,
                decimation=20,
                segment=1e4,
            )
            collapse.append(b.point_a)
            print(
                f"   ramp 23 -> 20.5 m/s at {rate:g} m/s per s: {b.speed.size} cycles in "
                f"{time.perf_counter() - t0:.1f} s, collapse (1 mm) at {b.point_a:.4f} m/s"
            )
            if rate == RATES5[-1]:
                zx.plot(
                    b.speed,
                    b.amplitude * 1e3,
                    "-",
                    color="C3",
                    lw=0.8,
                    label=f"simulation, ramp {rate:g} m/s²",
                )
        for rs, exp, label in (
            (RATES5[:2], 2.0 / 3.0, "r, r/4, exponent 2/3"),
            (RATES5[1:], 2.0 / 3.0, "r/4, r/16, exponent 2/3"),
            (RATES5, None, "three rates, exponent estimated"),
        ):
            vals = [collapse[RATES5.index(r)] for r in rs]
            try:
                v0, p = rate_extrapolation(rs, vals, exponent=exp)
            except FreightDynError as exc:
                print(f"   point A extrapolated ({label}): {exc}")
                continue
            print(
                f"   point A extrapolated ({label}): {v0:.4f} m/s (p = {p:.3f}); quasi-linear corner "
                f"{fine.speed[k]:.4f} m/s: {100 * (fine.speed[k] / v0 - 1):+.2f} %"
            )
            if exp is None:
                zx.axvline(
                    v0, color="k", ls=":", lw=0.8, label=f"ramps extrapolated to zero rate {v0:.2f} m/s"
                )
    ax.set_xlim(15.0, 60.0)
    ax.set_ylim(4.0, 13.0)
    zx.set_xlim(20.0, 56.0)
    zx.set_ylim(12.15, 12.5)
    for a in (ax, zx):
        a.set_xlabel("speed [m/s]")
        a.set_ylabel("leading wheelset amplitude [mm]")
        a.grid(True, alpha=0.3)
    ax.set_title("5 DOF L&N hopper, configuration 6")
    zx.set_title("the flange-bounded branch (zoom)")
    zx.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(IMG / "limit_cycles_5dof_stable.png", dpi=110)


def merge_quasi_linear(coarse: LimitCycleBranch, fine: LimitCycleBranch) -> LimitCycleBranch:
    """The coarse quasi-linear curve below the fine one's first amplitude, then the fine one."""
    keep = coarse.amplitude < fine.amplitude[0]
    cut = {
        f: np.concatenate([getattr(coarse, f)[keep], getattr(fine, f)])
        for f in ("speed", "amplitude", "frequency", "stable", "floquet_max", "growth_slope")
    }
    return dataclasses.replace(fine, **cut)


def run(
    name: str, model, ql_kw: dict, ex_kw: dict, floor: float, ramp: tuple[float, float], sim: bool
) -> None:
    t = time.perf_counter()
    ql = quasi_linear(model, **ql_kw)
    t_ql = time.perf_counter() - t
    t = time.perf_counter()
    try:
        ex = continuation(model, **ex_kw)
    except ConvergenceError as exc:
        print(f"{name}: continuation stopped: {exc}")
        ex = exc.partial
    t_ex = time.perf_counter() - t
    print(
        f"{name}: quasi-linear {len(ql)} points in {t_ql:.2f} s; continuation {len(ex)} orbits in {t_ex:.1f} s"
    )
    compare(name, ql, ex, floor)
    fig = plot_limit_cycles([ql, ex])
    fig.axes[0].set_title(name)
    if sim:
        against_simulation(name, model, ex, ramp, fig)
    fig.savefig(IMG / f"limit_cycles_{name}.png", dpi=110)


def main() -> None:
    sim = "--no-simulation" not in sys.argv[1:]
    if "--5dof" in sys.argv[1:]:
        five_dof(sim)
        return
    ws = restrained_wheelset().add_clearance("flange", {"wheelset.lateral": 1.0}, 9.1e-3, 1.46e7)
    run(
        "wheelset",
        ws,
        {"amplitude_min": 2e-3, "amplitude_max": 0.025, "amplitude_step": 2.5e-4, "speed_max": 400.0},
        {
            "start_amplitude": 0.02,
            "speed_min": 80.0,
            "speed_max": 300.0,
            "steps_per_period": 1000,
            "max_points": 40,
        },
        9.2e-3,
        (95.0, 80.0),
        sim,
    )
    bogie = vehicles.vehicle("cooperrider", 1, "")
    run(
        "cooperrider",
        bogie,
        {"amplitude_min": 1e-3, "amplitude_max": 0.025, "amplitude_step": 2.5e-4, "speed_max": 300.0},
        {
            "start_amplitude": 0.02,
            "speed_min": 40.0,
            "speed_max": 200.0,
            "steps_per_period": 1000,
            "max_points": 40,
        },
        9.2e-3,
        (62.0, 50.0),
        sim,
    )
    five_dof(sim)


if __name__ == "__main__":
    main()
