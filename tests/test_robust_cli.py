"""Bad input at the command line: one line naming the argument, exit status 1 or 2, no traceback.

A table of bad inputs across every command (issue 13): each must end within 10 s with status 1
(input error) or 2 (usage error) and a single stderr line that names the argument; Python
tracebacks never reach the user (``--debug`` shows them on purpose).
"""

from __future__ import annotations

import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from freightdyn.cli import EXIT_STATUSES, main
from freightdyn.models import builders

CREEP = [
    "creep",
    "--theory",
    "fastsim",
    "--a",
    "0.006",
    "--b",
    "0.004",
    "--normal-force",
    "1e5",
    "--mu",
    "0.3",
    "--shear-modulus",
    "8.2e10",
    "--poisson-ratio",
    "0.28",
]
GEOM = ["geometry", "--wheel", "S1002", "--rail", "UIC60"]


def _replace(argv: list[str], option: str, value: str) -> list[str]:
    out = list(argv)
    out[out.index(option) + 1] = value
    return out


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("bad-inputs")
    f = {
        "binary": d / "binary.toml",
        "binary_csv": d / "binary.csv",
        "semicolon": d / "cases_semicolon.csv",
        "comma_whl": d / "decimal_comma.whl",
        "short_ban": d / "truncated.ban",
        "mm_model": d / "millimetres.toml",
        "empty_model": d / "no_elements.toml",
        "bad_profile": d / "bad.csv",
        "folder": d / "a_folder",
    }
    f["binary"].write_bytes(bytes(range(256)) * 4)
    f["binary_csv"].write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\xff\xfe" * 50)
    f["semicolon"].write_text("cx;cy;spin\n0,001;0;0\n", encoding="utf-8")
    f["comma_whl"].write_text("(Sd/Sh/qR)\n0 -20\n30,98 9,12\n40 0\n", encoding="utf-8")
    pts = "".join(f"{y},{-0.02 * y * y}\n" for y in range(-30, 31, 5))
    f["short_ban"].write_text(f'XYPoints=40\n"ColumnDef=X,Y"\n{pts}', encoding="utf-8")
    toml = builders.restrained_wheelset().to_toml()
    assert re.search(r"rolling_radius = [0-9.eE+-]+", toml)
    f["mm_model"].write_text(re.sub(r"rolling_radius = [0-9.eE+-]+", "rolling_radius = 457.2", toml))
    f["empty_model"].write_text(
        'name = "bare"\n[[bodies]]\nname = "ws"\ndofs = [{ kind = "lateral", inertia = 1250.0 }]\n'
    )
    f["bad_profile"].write_text("0 0\n1 x\n", encoding="utf-8")
    f["folder"].mkdir()
    return f


def _cases(f: dict[str, Path], tmp: Path) -> list[tuple[list[str], str]]:
    out = str(tmp / "out.csv")
    missing = str(tmp / "no_such_folder" / "out.csv")
    return [
        # hertz
        (["hertz", "--normal-force", "-1"], "normal_force"),
        (["hertz", "--normal-force", "nan"], "--normal-force"),
        (["hertz", "--normal-force", "abc"], "--normal-force"),
        (["hertz", "--poisson-ratio", "0.7"], "poisson"),
        (["hertz", "--young-modulus", "-2e11"], "young"),
        (["hertz", "--rail-profile-radius", "1e-300"], "curvature"),
        (["hertz", "--normal-force", "1e-320", "--json"], "normal_force"),
        (["hertz", "--angle", "inf"], "angle"),
        (["hertz", "--bogus", "1"], "--bogus"),
        # creep
        (_replace(CREEP, "--a", "-1"), "--a"),
        (_replace(CREEP, "--mu", "-0.1"), "--mu"),
        (_replace(CREEP, "--theory", "nope"), "--theory"),
        ([*CREEP, "--grid", "0", "10"], "--grid"),
        ([*CREEP, "--grid", "10"], "--grid"),
        ([*CREEP, "--cx", "nan"], "--cx"),
        ([*CREEP, "--cases", str(tmp / "missing.csv"), "--out", out], "--cases"),
        ([*CREEP, "--cases", str(f["binary_csv"]), "--out", out], "--cases"),
        ([*CREEP, "--cases", str(f["semicolon"]), "--out", out], "cx"),
        ([*CREEP, "--cases", str(f["semicolon"]), "--out", missing], "--out"),
        ([*_replace(CREEP, "--theory", "exact"), "--grid", "600", "600", "--cx", "1e-3"], "nx"),
        (_replace(CREEP, "--poisson-ratio", "0.9"), "poisson"),
        (_replace(_replace(CREEP, "--theory", "table"), "--b", "1e-9"), "a_over_b"),
        (CREEP[:3] + CREEP[5:], "--a"),
        ([*CREEP, "--out", out], "--out"),
        # geometry
        ([*GEOM, "--y-step", "1e-12", "--out", out], "--y-step"),
        ([*GEOM, "--y-step", "0", "--out", out], "--y-step"),
        ([*GEOM, "--y-step", "-1e-3", "--out", out], "--y-step"),
        ([*GEOM, "--y-max", "-0.02", "--out", out], "--y-max"),
        ([*GEOM, "--out", missing], "--out"),
        ([*GEOM, "--out", str(f["folder"])], "--out"),
        ([*GEOM, "--out", out, "--plot", str(tmp / "fig.xyz")], "--plot"),
        (["geometry", "--wheel", "nope", "--rail", "UIC60", "--out", out], "nope"),
        (["geometry", "--wheel", str(f["comma_whl"]), "--rail", "UIC60", "--out", out], "decimal comma"),
        (["geometry", "--wheel", "S1002", "--rail", str(f["short_ban"]), "--out", out], "XYPoints"),
        (["geometry", "--wheel", "S1002", "--rail", str(f["binary"]), "--out", out], "binary.toml"),
        ([*GEOM, "--smoothing", "10", "--out", out], "smoothing"),
        ([*GEOM, "--gauge", "1435", "--out", out], "gauge"),
        ([*GEOM, "--yaw", "1", "--out", out], "yaw"),
        ([*GEOM, "--nominal-radius", "460", "--out", out], "nominal_radius"),
        ([*GEOM, "--cant", "nan", "--out", out], "--cant"),
        ([*GEOM, "--wheel-load", "-5", "--out", out], "wheel_load"),
        (GEOM, "--out"),
        # stability
        (["stability", "--speeds", "5:inf:1"], "--speeds"),
        (["stability", "--speeds", "1:100:1e-6"], "--speeds step"),
        (["stability", "--model", "23dof", "--speeds", "1:100:0.001"], "eigenvector storage"),
        (["stability", "--speeds", "a:b"], "--speeds"),
        (["stability", "--speeds", "0:10:1"], "--speeds start"),
        (["stability", "--amplitude", "nan"], "--amplitude"),
        (["stability", "--frequency=-2"], "--frequency"),
        (["stability", "--vehicle", "tank-car"], "tank-car"),
        (["stability", "--config", "9"], "config"),
        (["stability", "--model-file", str(f["binary"])], "model file"),
        (["stability", "--model-file", str(f["mm_model"])], "rolling_radius"),
        (["stability", "--model-file", str(f["empty_model"])], "elements"),
        (["stability", "--model-file", str(tmp / "none.toml")], "model file"),
        (["stability", "--out", missing], "--out"),
        (["stability", "--plot", str(tmp / "fig.unknown")], "--plot"),
        (["stability", "--model", "99dof"], "--model"),
        # critical-speed
        (["critical-speed", "--tolerance", "1e-15"], "tolerance"),
        (["critical-speed", "--tolerance", "0"], "--tolerance"),
        (["critical-speed", "--v-min", "10", "--v-max", "5"], "--v-max"),
        (["critical-speed", "--v-max", "inf"], "--v-max"),
        # profiles and usage
        (["profiles", "--kind", "rail", str(f["bad_profile"])], "bad.csv"),
        (["profiles", "--kind", "beam"], "--kind"),
        (["no-such-command"], "no-such-command"),
    ]


def _norm(text: str) -> str:
    return text.lower().replace("_", "-")


def test_bad_inputs_end_in_one_line_naming_the_argument(
    files: dict[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cases = _cases(files, tmp_path)
    assert len(cases) >= 50
    failures = []
    for argv, name in cases:
        started = time.perf_counter()
        status = main(argv)
        elapsed = time.perf_counter() - started
        captured = capsys.readouterr()
        lines = [ln for ln in captured.err.splitlines() if ln.strip()]
        ok = (
            status in (1, 2)
            and elapsed < 10.0
            and len(lines) == 1
            and lines[0].startswith("freightdyn")
            and ": error: " in lines[0]
            and _norm(name) in _norm(lines[0])
            and "Traceback" not in captured.err + captured.out
        )
        if not ok:
            failures.append((argv, name, status, round(elapsed, 2), captured.err))
    assert not failures, "\n".join(map(repr, failures))
    assert not (tmp_path / "out.csv").exists()


def test_messages_show_the_value_given() -> None:
    """The value in a message is the one the user typed (not a converted one)."""
    import contextlib
    import io

    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        assert main(["stability", "--frequency=-2"]) == 2
    assert "'-2'" in err.getvalue() and "12.57" not in err.getvalue()


def test_negative_numbers_in_exponent_form_are_values(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main([*CREEP, "--cx", "-1e-3", "--cy", "-2E-4", "--spin", "-.5", "--json"]) == 0
    out = capsys.readouterr().out
    assert '"cx": -0.001' in out and '"cy": -0.0002' in out and '"spin": -0.5' in out
    table = tmp_path / "t.csv"
    argv = [*GEOM, "--y-min", "-1e-3", "--y-max", "1e-3", "--y-step", "5e-4", "--out", str(table)]
    assert main(argv) == 0
    assert len(table.read_text().splitlines()) == 6


def test_exit_statuses_are_documented() -> None:
    assert {1, 2, 130} <= set(EXIT_STATUSES)
    readme = (Path(__file__).parents[1] / "README.md").read_text(encoding="utf-8")
    assert "exit status" in readme.lower() and "130" in readme


def test_no_traceback_in_a_real_process_unless_debug(files: dict[str, Path]) -> None:
    argv = [sys.executable, "-m", "freightdyn", "stability", "--model-file", str(files["binary"])]
    r = subprocess.run(argv, capture_output=True, text=True, timeout=60)
    assert r.returncode == 1 and "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    r = subprocess.run(
        [argv[0], "-m", "freightdyn", "--debug", *argv[3:]], capture_output=True, text=True, timeout=60
    )
    assert r.returncode != 0 and "Traceback" in r.stderr
