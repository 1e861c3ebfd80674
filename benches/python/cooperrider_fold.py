"""Point A of the Cooperrider bogie with the refdata's nonlinear laws, beside Seydel's statements (issue 15).

The builder's bogie with the Vermeulen–Johnson creep law (μ = 0.15, N = 66.82 kN per wheel) and
the dead-band flange (δ = 9.1 mm, k₀ = 14.6 MN/m), for the builder's parameters and for the
reading of the primary yaw stiffness that puts the linear critical speed at the published 68.66 m/s
(d1 = 0.978 m instead of 0.620 m for the primary longitudinal and vertical springs; see
docs/validation/stability.md). For each it prints

1. the linear critical speed and frequency (freightdyn.analysis.critical_speed);
2. a speed-stepping sweep down from a limit cycle at 70 m/s in 0.5 m/s steps (point A bracketed to
   0.5 m/s), dwell 10 s and 20 s, RK4 with events at h = 1 ms, and the bracket again at h = 0.1 ms;
3. Seydel's two runs: y1(0) = 0.1 m, all else 0, at 60 and at 70 m/s (amplitude of the leading
   wheelset over 2–3 s and over the last 3 s of a 20 s run).

With ``--continuation`` it also runs freightdyn's periodic-orbit continuation (shooting with Floquet
multipliers) down from a 11.5 mm cycle and prints its fold (about 4 minutes more per model).

It ends with the other single changes that move V_c to 68.66 m/s (stability.md) through the same
sweep and Seydel's runs.

Usage: ``python benches/python/cooperrider_fold.py [--continuation]`` (about 4 minutes on one quiet
core without the continuation).
"""

from __future__ import annotations

import sys

import numpy as np

from freightdyn.analysis import critical_speed
from freightdyn.analysis.limit_cycles import continuation
from freightdyn.errors import ConvergenceError
from freightdyn.hunting import limit_cycle_branch
from freightdyn.models import Model
from freightdyn.models.builders import cooperrider_bogie
from freightdyn.simulation import simulate

K2, K3 = 3.646e6, 3.646e6  # [N/m] per axle box (refdata params.toml)
LEAD = "leading_wheelset.lateral"


def bogie(
    d1: float | None = None, k2: float = 1.0, b: float = 1.0, i_f: float = 1.0, lam: float = 1.0
) -> Model:
    """The builder's bogie with the V–J creep law.

    ``d1`` [m] replaces the primary semi-spacing (k2 in yaw, k3 in roll); ``k2``, ``b``, ``i_f`` and
    ``lam`` are factors on the primary longitudinal stiffness, the half wheelbase, the frame's yaw
    inertia and the conicity.
    """
    d = cooperrider_bogie(creep_saturation=True).to_dict()
    for e in d["elements"]:
        if e["type"] == "wheel_rail":
            e["conicity"] *= lam
            e["position"] *= b
        if e["name"].endswith("primary_lateral"):
            e["deflection"]["frame.yaw"] *= b
        if e["name"].endswith("primary_yaw"):
            e["stiffness"] = 2.0 * K2 * d1 * d1 if d1 is not None else e["stiffness"]
            e["stiffness"] *= k2
        if d1 is not None and e["name"] == "frame.roll_primary":
            e["stiffness"] = 4.0 * K3 * d1 * d1
    for body in d["bodies"]:
        for q in body["dofs"]:
            if body["name"] == "frame" and q["kind"] == "yaw":
                q["inertia"] *= i_f
    return Model.from_dict(d)


def amplitude(m: Model, v: float, y0: float, duration: float, window: float) -> float:
    r = simulate(m, v, duration=duration, step=1e-4, decimation=10, initial={LEAD: y0})
    j = list(r.dof_names).index(LEAD)
    return float(np.abs(r.displacement[r.time >= duration - window, j]).max())


def fold(m: Model, v_min: float, v_max: float) -> None:
    try:
        b = continuation(
            m, start_amplitude=0.0115, speed_min=v_min, speed_max=v_max, max_points=60, directions=(-1,)
        )
    except ConvergenceError as exc:
        print(f"   continuation stopped: {exc}")
        b = exc.partial
    print(f"   continuation: {len(b)} orbits, folds (speed [m/s], amplitude [m]) {b.folds}")
    for v, a, st in zip(b.speed, b.amplitude, b.stable, strict=True):
        print(f"      {v:8.4f} m/s {a * 1e3:8.4f} mm {'stable' if st else 'unstable'}")


def study(label: str, m: Model) -> None:
    cs = critical_speed(m, v_min=1.0, v_max=200.0, step=1.0, tolerance=1e-6)
    assert cs is not None
    print(f"\n== {label}: linear critical speed {cs.speed:.4f} m/s, {cs.frequency:.4f} Hz")
    speeds = np.arange(70.0, 39.9, -0.5)
    for dwell, step in ((10.0, 1e-3), (20.0, 1e-3)):
        b = limit_cycle_branch(m, speeds, dwell=dwell, window=3.0, step=step, decimation=2)
        hunting = b.speed[b.hunting]
        low = float(hunting.min())
        below = float(b.speed[b.speed < low].max())
        i = int(np.flatnonzero(b.speed == low)[0])
        print(
            f"   sweep dwell {dwell:4.1f} s, h {step:g} s: point A {low:.1f} m/s "
            f"(cycle {b.amplitude[i] * 1e3:.2f} mm, {b.frequency[i]:.3f} Hz), decays at {below:.1f} m/s; "
            "cycle at 70: "
            f"{b.amplitude[0] * 1e3:.2f} mm, {b.frequency[0]:.3f} Hz"
        )
    # The bracket again with h = 0.1 ms, stepping down from the cycle at 70 m/s.
    b = limit_cycle_branch(m, [70.0, low + 0.5, low, below], dwell=20.0, window=3.0, step=1e-4, decimation=20)
    print(f"   h 1e-4 s check: speeds {b.speed.tolist()} hunting {b.hunting.tolist()}")
    for v in (60.0, 70.0):
        a3 = amplitude(m, v, 0.1, 3.0, 1.0)
        a20 = amplitude(m, v, 0.1, 20.0, 3.0)
        print(
            f"   y1(0) = 0.1 m at {v:.0f} m/s: max |y1| over 2-3 s {a3 * 1e3:.3f} mm, "
            f"over 17-20 s {a20 * 1e3:.3f} mm"
        )
    if "--continuation" in sys.argv:
        fold(m, 0.7 * cs.speed, 1.3 * cs.speed)


def candidates() -> None:
    """The single changes that move V_c to 68.66 m/s, through Seydel's statements (shorter sweep)."""
    print("\n== single changes: V_c, point A (0.5 m/s steps, dwell 10 s, h 1 ms), y1(0) = 0.1 m at 60 and 70")
    cases = [
        ("d1 = 0.978 m", bogie(d1=0.978)),
        ("k2 x2.542", bogie(k2=2.542)),
        ("b x1.313", bogie(b=1.313)),
        ("I_f x0.229", bogie(i_f=0.229)),
        ("lambda x0.666", bogie(lam=0.666)),
        ("lambda = 0.025", bogie(lam=0.5)),
    ]
    for label, m in cases:
        cs = critical_speed(m, v_min=1.0, v_max=300.0, step=1.0, tolerance=1e-4)
        assert cs is not None
        top = max(70.0, float(np.ceil(cs.speed)) + 2.0)
        br = limit_cycle_branch(m, np.arange(top, 0.6 * cs.speed, -0.5), dwell=10.0, window=3.0, step=1e-3)
        low = float(br.speed[br.hunting].min()) if br.hunting.any() else float("nan")
        a60, a70 = (amplitude(m, v, 0.1, 20.0, 3.0) for v in (60.0, 70.0))
        print(
            f"   {label:15s} V_c {cs.speed:8.3f} m/s {cs.frequency:6.3f} Hz  point A {low:5.1f} m/s  "
            f"60: {a60 * 1e3:7.3f} mm  70: {a70 * 1e3:7.3f} mm"
        )


def main() -> None:
    study("builder (d1 = 0.620 m)", bogie())
    study("primary semi-spacing d1 = 0.978 m", bogie(d1=0.978))
    candidates()


if __name__ == "__main__":
    main()
