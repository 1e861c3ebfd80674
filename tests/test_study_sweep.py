"""Sweeps through Dask: parameter paths, grids and samples, and resuming an interrupted sweep."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from freightdyn.analysis import critical_speed
from freightdyn.errors import InvalidInputError
from freightdyn.models import freight, presets
from freightdyn.models.vehicles import vehicle
from freightdyn.study import sweep

pytest.importorskip("distributed")
pytest.importorskip("pyarrow")

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
import study_sweep_driver as driver  # noqa: E402

COMPUTED: list[float] = []


def counted(point: Mapping[str, Any]) -> dict[str, Any]:
    """The driver's function, recording every run it computes (threads: same process)."""
    COMPUTED.append(float(point["*contact.creep_scale"]))
    return driver.slow_point({**point, "delay": 0.0})


def test_globbed_paths_set_every_matching_element() -> None:
    m = vehicle("ln-hopper", 6, "23dof")
    changed = sweep.apply_parameters(m, {"*.axle.stiffness": 1.5e6, "*contact.creep_scale": 0.5})
    els = {e["name"]: e for e in changed.to_dict()["elements"]}
    axles = [e for n, e in els.items() if n.endswith(".axle")]
    contacts = [e for e in els.values() if e["type"] == "wheel_rail"]
    assert len(axles) == 4 and all(e["stiffness"] == 1.5e6 for e in axles)
    assert len(contacts) == 4 and all(e["creep_scale"] == 0.5 for e in contacts)
    assert els["body.bending_stiffness"]["stiffness"] == m.to_dict()["elements"][0]["stiffness"]
    with pytest.raises(InvalidInputError, match=r"\*\.nothing\.stiffness"):
        sweep.apply_parameters(m, {"*.nothing.stiffness": 1.0})


def test_critical_speed_point_is_the_critical_speed_of_the_changed_car() -> None:
    """Against the same change made on the parameters (FreightCarParams.with_) and built anew."""
    got = sweep.critical_speed_point({"config": 6, "model": "9dof", "*contact.creep_scale": 0.5})
    ref = critical_speed(freight.build(presets.ln_hopper(6).with_(creep_scale=0.5), "9dof"))
    assert ref is not None and got["status"] == "critical"
    assert got["critical_speed"] == pytest.approx(ref.speed, abs=0.011)


def test_grid_and_sample() -> None:
    g = sweep.grid({"config": 6}, a=[1, 2], b=[3, 4, 5])
    assert len(g) == 6 and {(p["a"], p["b"]) for p in g} == {(a, b) for a in (1, 2) for b in (3, 4, 5)}
    s1 = sweep.sample(50, {"x": (0.2, 1.0)}, seed=3)
    s2 = sweep.sample(50, {"x": (0.2, 1.0)}, seed=3)
    x = np.array([p["x"] for p in s1])
    assert s1 == s2 and x.min() >= 0.2 and x.max() <= 1.0
    # Latin hypercube: one point in each of the 50 strata.
    assert sorted(np.floor((x - 0.2) / 0.8 * 50).astype(int)) == list(range(50))
    with pytest.raises(InvalidInputError, match="n = 0"):
        sweep.sample(0, {"x": (0.0, 1.0)})


def test_a_killed_sweep_resumes_with_every_run_once(tmp_path: Path) -> None:
    out = tmp_path / "runs"
    n = 16
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(HERE.parent / "python"), os.environ.get("PYTHONPATH", "")]),
    }
    proc = subprocess.Popen([sys.executable, str(HERE / "study_sweep_driver.py"), str(out), str(n)], env=env)
    try:
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline and len(list(out.glob("run-*.parquet"))) < 4:
            time.sleep(0.05)
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    first = sorted(out.glob("run-*.parquet"))
    assert 4 <= len(first) < n, f"kill came at {len(first)} of {n} runs"
    COMPUTED.clear()
    res = sweep.run_sweep(driver.points(n, 0.25), out, fn=counted, workers=2, processes=False)
    assert (res.skipped, res.computed) == (len(first), n - len(first))
    assert len(COMPUTED) == n - len(first)  # the finished runs were not redone
    table = sweep.read_sweep(out)
    assert table.num_rows == n
    assert sorted(table.column("run_index").to_pylist()) == list(range(n))
    assert len(set(table.column("run_key").to_pylist())) == n
    # The results are the critical speeds of each point, whichever run made them.
    scales = table.column("param:*contact.creep_scale").to_pylist()
    speeds = table.column("critical_speed").to_pylist()
    for k in (0, n - 1):
        ref = sweep.critical_speed_point(
            {"config": 6, "model": "9dof", "step": 2.0, "tolerance": 0.05, "*contact.creep_scale": scales[k]}
        )
        assert speeds[k] == pytest.approx(ref["critical_speed"], abs=1e-12)
    # A third run has nothing left to do.
    again = sweep.run_sweep(driver.points(n, 0.25), out, fn=counted, workers=1, processes=False)
    assert (again.skipped, again.computed) == (n, 0)


def test_sweep_command_writes_and_resumes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from freightdyn.cli import main

    out = tmp_path / "creep.parquet"
    args = ["sweep", "--grid", "*contact.creep_scale=0.5:1.0:0.25", "--step", "2", "--tolerance", "0.05"]
    args += ["--workers", "1", "--threads-only", "--out", str(out)]
    assert main(args) == 0
    first = capsys.readouterr().out
    assert "3 runs (0 already there, 3 computed)" in first
    assert main(args) == 0
    assert "3 runs (3 already there, 0 computed)" in capsys.readouterr().out
    speeds = sweep.read_sweep(out).column("critical_speed").to_pylist()
    ref = critical_speed(vehicle("ln-hopper", 6, "9dof"), step=2.0, tolerance=0.05)
    assert ref is not None and speeds[-1] == pytest.approx(ref.speed, abs=1e-12)
    assert main(["sweep", "--out", str(out)]) == 1
    assert "give --grid" in capsys.readouterr().err


def test_studies_through_a_dask_client_give_the_serial_numbers(tmp_path: Path) -> None:
    from freightdyn.study import run_studies

    dist = sweep.distributed_module()
    serial = run_studies(tmp_path / "a", quick=True, only=["interaxle"])
    with dist.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        with dist.Client(cluster) as client:
            spread = run_studies(tmp_path / "b", quick=True, only=["interaxle"], client=client)
    a, b = (r.runs[0].result for r in (serial, spread))
    assert a is not None and b is not None
    assert a.tables[0].rows == b.tables[0].rows


def test_a_bad_point_fails_before_the_cluster_starts(tmp_path: Path) -> None:
    out = tmp_path / "never"
    with pytest.raises(InvalidInputError, match=r"'\*contact.creep_scale' = -1.0 .*creep_scale = -1"):
        sweep.run_sweep([{"*contact.creep_scale": -1.0}], out, workers=1, processes=False)
    assert not out.exists()
    with pytest.raises(InvalidInputError, match="workers = 0"):
        sweep.run_sweep([{}], out, workers=0)
