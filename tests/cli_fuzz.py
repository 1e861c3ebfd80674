"""Random command lines for fuzzing the CLI (shared by tests/test_robust_fuzz.py and the long run
benches/python/fuzz_cli.py).

Every generated command line is cheap to run (small grids, few speeds) whether valid or not, so
that a run of 10⁴–10⁵ inputs stays in minutes; the values mix good ones with the classic bad ones
(NaN, infinities, negative numbers in exponent form, huge and tiny magnitudes, text, empty).
"""

from __future__ import annotations

import random
from pathlib import Path

BAD = ["nan", "inf", "-inf", "-1", "0", "-1e-3", "1e-320", "1e308", "abc", "", "1,5", "--", "-", "1e", "0x10"]

NUM = ["1", "0.5", "2", "1e-3", "-1e-3", "3.175e-3", "10", "100", "1e5", "0.28", "8.2e10", "2.1e11", *BAD]

COMMANDS: dict[str, dict[str, list[str]]] = {
    "hertz": {
        "--wheel-radius": ["0.4191", "0.3", *NUM],
        "--wheel-profile-radius": ["inf", "-0.3", "0.5", *NUM],
        "--rail-radius": ["inf", *NUM],
        "--rail-profile-radius": ["0.254", "0.3", *NUM],
        "--angle": ["0", "0.1", *NUM],
        "--normal-force": ["1e5", "5e4", *NUM],
        "--young-modulus": ["2.1e11", *NUM],
        "--poisson-ratio": ["0.3", "0.28", *NUM],
        "--young-modulus-2": ["2.1e11", *NUM],
        "--poisson-ratio-2": ["0.3", *NUM],
        "--json": [],
    },
    "creep": {
        "--theory": ["linear", "fastsim", "shen-hedrick-elkins", "polach", "exact", "table", "nope"],
        "--a": ["0.006", *NUM],
        "--b": ["0.004", *NUM],
        "--normal-force": ["1e5", *NUM],
        "--mu": ["0.3", *NUM],
        "--shear-modulus": ["8.2e10", *NUM],
        "--poisson-ratio": ["0.28", *NUM],
        "--shear-modulus-2": ["8.2e10", *NUM],
        "--poisson-ratio-2": ["0.28", *NUM],
        "--grid": ["8 8", "10 12", "0 5", "5", "abc 3", "-1 4", "9000 9000"],
        "--cx": NUM,
        "--cy": NUM,
        "--spin": NUM,
        "--json": [],
    },
    "geometry": {
        "--wheel": ["S1002", "nope", "UIC60"],
        "--rail": ["UIC60", "S1002", "nope"],
        "--gauge": ["1.435", "1435", *NUM],
        "--gauge-height": ["0.014", *NUM],
        "--cant": ["0.025", "0.05", *NUM],
        "--flange-back": ["1.36", *NUM],
        "--nominal-radius": ["0.46", "460", *NUM],
        "--y-min": ["-0.002", "-2e-3", *NUM],
        "--y-max": ["0.002", *NUM],
        "--y-step": ["0.001", "1e-12", "0.5", *NUM],
        "--smoothing": ["0", "1e-9", "10", *NUM],
        "--yaw": ["0", "0.01", *NUM],
        "--wheel-load": ["1e4", *NUM],
        "--smoothing-method": ["spline", "quartic", "cubic"],
        "--classical-kinematics": [],
    },
    "stability": {
        "--vehicle": ["ln-hopper", "wickens-wheelset", "rigid-truck", "flat-car", "tank-car"],
        "--config": ["1", "6", "2", "0", "9", "-1", "abc"],
        "--model": ["5dof", "9dof", "99dof"],
        "--units": ["m/s", "mph", "km/h"],
        "--excitation": ["sinusoidal", "gaussian", "x"],
        "--amplitude": ["3e-3", *NUM],
        "--frequency": ["2", *NUM],
        "--case": ["a", "b", "c", "d"],
        "--speeds": ["5:30:5", "10:20:10", "5:inf:1", "1:100:1e-6", "a:b", "0:10:1", "5", "5:1:1", "1:2:0"],
    },
    "critical-speed": {
        "--vehicle": ["wickens-wheelset", "rigid-truck", "ln-hopper"],
        "--model": ["5dof", "9dof"],
        "--units": ["m/s", "mph"],
        "--v-min": ["1", "5", *NUM],
        "--v-max": ["60", "150", *NUM],
        "--tolerance": ["0.1", "1e-15", *NUM],
        "--amplitude": ["3e-3", *NUM],
        "--frequency": ["2", *NUM],
    },
    "profiles": {"--kind": ["wheel", "rail", "beam"]},
}

#: Heavier options left out unless a cheap value is chosen (keeps each run short).
REQUIRED = {
    "creep": ["--theory", "--a", "--b", "--normal-force", "--mu", "--shear-modulus", "--poisson-ratio"],
    "geometry": ["--wheel", "--rail"],
}


def command_line(rng: random.Random, tmp: Path) -> list[str]:
    """One random command line; output files go to ``tmp`` (or to a missing folder)."""
    if rng.random() < 0.03:
        return [rng.choice(["", "-x", "--help-me", "nope", "--debugx"])]
    name = rng.choice(list(COMMANDS))
    options = COMMANDS[name]
    argv = [name]
    chosen = set(REQUIRED.get(name, [])) if rng.random() < 0.8 else set()
    chosen |= set(rng.sample(list(options), k=rng.randint(0, min(5, len(options)))))
    for opt in sorted(chosen):
        values = options[opt]
        if not values:
            argv.append(opt)
            continue
        value = rng.choice(values)
        if opt == "--grid":
            argv += [opt, *value.split()]
        elif rng.random() < 0.5:
            argv += [opt, value]
        else:
            argv.append(f"{opt}={value}")
    if name == "creep" and "--theory" in argv and "exact" in argv:
        argv += ["--grid", "8", "8"]  # keep the exact theory cheap
    if name == "geometry" and rng.random() < 0.9:
        folder = tmp if rng.random() < 0.9 else tmp / "missing"
        argv += ["--out", str(folder / "table.csv")]
        if "--y-step" not in chosen:
            argv += ["--y-step", "0.002"]
    if name == "stability" and "--speeds" not in chosen:
        argv += ["--speeds", "5:30:5"]
    if name == "profiles" and rng.random() < 0.5:
        argv.append(str(tmp / "missing.prr"))
    if rng.random() < 0.05:
        argv.insert(rng.randrange(len(argv) + 1), rng.choice(BAD))
    return argv
