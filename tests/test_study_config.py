"""The study configuration file: the built-in one written by ``freightdyn init --study``, read back,
and every bad key refused with a message naming the key and its expected unit."""

from __future__ import annotations

from pathlib import Path

import pytest

from freightdyn.cli import main
from freightdyn.errors import InvalidInputError
from freightdyn.study.config import FIELDS, StudyConfig, default_config, load_config, parse_config


def test_init_writes_the_builtin_configuration_and_it_reads_back(tmp_path: Path) -> None:
    path = tmp_path / "study.toml"
    assert main(["init", "--study", str(path)]) == 0
    text = path.read_text(encoding="utf-8")
    assert load_config(path) == default_config()
    # Every key is in the file with its unit in the comment.
    for (sec, key), f in FIELDS.items():
        assert f"[{sec}]" in text
        line = next(li for li in text.splitlines() if li.startswith(f"{key} = "))
        if f.unit:
            assert f"[{f.unit}]" in line
    assert main(["init", "--study", str(path)]) == 1  # exists, no --force


def test_a_partial_file_changes_only_its_keys(tmp_path: Path) -> None:
    path = tmp_path / "s.toml"
    path.write_text(
        "[study]\nv_max = 60\nconfigurations = [6]\n[creep]\nscales = [0.5, 1.0]\n", encoding="utf-8"
    )
    cfg = load_config(path)
    assert cfg.v_max == 60.0 and cfg.configurations == (6,) and cfg.creep_scales == (0.5, 1.0)
    assert cfg.models == StudyConfig().models


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"study": {"v_max": -1.0}}, r"\[study\] v_max = -1.0: expected a number > 0 \[m/s\]"),
        ({"study": {"v_max": "fast"}}, r"\[study\] v_max = 'fast': expected a number \[m/s\]"),
        ({"study": {"v_min": 50.0, "v_max": 40.0}}, r"v_max = 40 m/s: must be > \[study\] v_min = 50 m/s"),
        ({"study": {"speed": 1.0}}, r"\[study\] speed: unknown key"),
        ({"nonsense": {}}, r"unknown section \[nonsense\]"),
        ({"torsion": {"yaw_restraint": 0.0}}, r"yaw_restraint = 0.0: expected a number > 0 \[N·m/rad\]"),
        ({"interaxle": {"shear": [1e6, "x"]}}, r"\[interaxle\] shear\[1\] = 'x': expected a number \[N/m\]"),
        (
            {"study": {"configurations": [9]}},
            r"\[study\] configurations = 9: ln-hopper configurations are 1..8",
        ),
        ({"study": {"configurations": [1.5]}}, r"configurations\[0\] = 1.5: expected an integer"),
        ({"study": {"models": ["7dof"]}}, r"\[study\] models: '7dof' is not a model"),
        ({"study": {"vehicle": "tram"}}, r"\[study\] vehicle = 'tram': expected one of ln-hopper, flat-car"),
        ({"stability": {"speeds": [10.0, 5.0, 1.0]}}, r"\[stability\] speeds = \[10.0, 5.0, 1.0\]: expected"),
        ({"geometry": {"pairs": [["S1002"]]}}, r"\[geometry\] pairs .*\[wheel, rail\]"),
        ({"asymmetric_loading": {"shifts": [1.5]}}, r"shifts: 1.5: expected a fraction .* \(-1, 1\) \[-\]"),
        ({"creep": {"scales": []}}, r"\[creep\] scales = \[\]: expected a non-empty list"),
        ({"study": {"tolerance": float("nan")}}, r"tolerance = nan: expected a finite number \[m/s\]"),
    ],
)
def test_bad_values_name_the_key_and_unit(data: dict[str, dict[str, object]], message: str) -> None:
    with pytest.raises(InvalidInputError, match=message):
        parse_config(data)


def test_bad_files_are_one_line_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "bad.toml"
    path.write_text("[study\nv_max = 1\n", encoding="utf-8")
    with pytest.raises(InvalidInputError, match="not valid TOML"):
        load_config(path)
    assert main(["study", "--config", str(path), "--out", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "not valid TOML" in err[0]
    with pytest.raises(InvalidInputError, match="cannot read"):
        load_config(tmp_path / "missing.toml")


def test_quick_is_smaller_and_keeps_the_locus_configuration() -> None:
    full, quick = default_config(), default_config().quick()
    assert full.stability_configuration in quick.configurations
    assert len(quick.configurations) < len(full.configurations)
    # The creep study's V(1.0)/V(0.5) needs both points.
    assert len(quick.creep_scales) < len(full.creep_scales)
    assert {0.5, 1.0} <= set(quick.creep_scales)
    assert len(quick.torsion_ratios) <= 4 and 1.0 in quick.torsion_ratios


def test_model_files_from_init_join_the_critical_speed_table(tmp_path: Path) -> None:
    """A vehicle written by ``freightdyn init`` runs in the study, with the built-in's critical speed."""
    import csv

    assert (
        main(
            [
                "init",
                "--vehicle",
                "ln-hopper",
                "--config",
                "8",
                "--model",
                "9dof",
                "--out",
                str(tmp_path / "car.toml"),
            ]
        )
        == 0
    )
    cfg_path = tmp_path / "study.toml"
    cfg_path.write_text(
        '[study]\nconfigurations = [8]\nmodels = ["9dof"]\nmodel_files = ["car.toml"]\n', encoding="utf-8"
    )
    assert load_config(cfg_path).model_files == (str(tmp_path / "car.toml"),)
    out = tmp_path / "r"
    assert main(["study", "--config", str(cfg_path), "--only", "stability", "--out", str(out)]) == 0
    with (out / "data" / "stability" / "table1.csv").open(encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    built_in = next(r for r in rows if r[0] == "8")
    from_file = next(r for r in rows if r[0] == "car.toml")
    assert float(from_file[2]) == float(built_in[2])
    cfg_path.write_text('[study]\nmodel_files = ["missing.toml"]\n', encoding="utf-8")
    with pytest.raises(InvalidInputError, match=r"\[study\] model_files: .*missing.toml does not exist"):
        load_config(cfg_path)
