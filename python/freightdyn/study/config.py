"""The configuration of ``freightdyn study``: one TOML file, validated key by key.

The built-in configuration (:func:`default_config`) is the report's L&N hopper in its eight test
configurations; ``freightdyn init --study FILE`` writes it out to edit, and
``freightdyn study --config FILE`` reads it back. Every physical value is in SI units (the unit
stands in brackets in the comments of the written file); every key is checked on reading, and an
unknown key, a wrong type or a value out of range raises
:class:`~freightdyn.errors.InvalidInputError` naming the key (``[creep] scales``), the value and
the expected unit.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from freightdyn.errors import InvalidInputError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["FIELDS", "StudyConfig", "default_config", "load_config", "parse_config"]


@dataclass(frozen=True)
class Field:
    """One key of the configuration file.

    Attributes:
        section: the TOML table the key lives in.
        key: the key.
        kind: ``"float"``, ``"int"``, ``"str"``, ``"floats"``, ``"ints"``, ``"strs"``, ``"paths"``
            (a possibly empty list of file names) or ``"pairs"`` (a list of two-string lists).
        unit: the unit of the value (``"m/s"``, ``"-"`` for a ratio, ``""`` for names).
        minimum: the smallest allowed value (numbers; exclusive when ``strict``).
        strict: whether ``minimum`` itself is refused.
        help: what the key means.
    """

    section: str
    key: str
    kind: str
    unit: str
    minimum: float | None
    strict: bool
    help: str


def _f(section: str, key: str, kind: str, unit: str, help: str, minimum: float | None = 0.0) -> Field:
    return Field(section, key, kind, unit, minimum, True, help)


#: Every key of the file, in the order it is written: (section, key) → field.
FIELDS: dict[tuple[str, str], Field] = {
    (f.section, f.key): f
    for f in (
        _f("study", "vehicle", "str", "", "built-in freight car: ln-hopper or flat-car", None),
        _f("study", "configurations", "ints", "", "configurations of the vehicle (ln-hopper 1-8)", 0),
        _f("study", "models", "strs", "", "models of the critical-speed table (5dof ... 23dof)", None),
        _f("study", "v_min", "float", "m/s", "lower end of every critical-speed search"),
        _f("study", "v_max", "float", "m/s", "upper end of every critical-speed search"),
        _f("study", "step", "float", "m/s", "scan step of the critical-speed search"),
        _f("study", "tolerance", "float", "m/s", "bracket width of the critical speed"),
        _f(
            "study",
            "model_files",
            "paths",
            "",
            "model files (TOML, freightdyn init --vehicle ...) added to the critical-speed table; "
            "relative to this file",
            None,
        ),
        _f("stability", "configuration", "int", "", "configuration of the root-locus plots (Figure 2-3)", 0),
        _f("stability", "speeds", "floats", "m/s", "start, stop, step of the root-locus speeds"),
        _f(
            "geometry",
            "pairs",
            "pairs",
            "",
            "built-in wheel and rail profile of each pair (Figure 2-2)",
            None,
        ),
        _f("geometry", "y_max", "float", "m", "largest lateral displacement of the tables"),
        _f("geometry", "y_step", "float", "m", "step of the lateral displacement"),
        _f("torsion", "ratios", "floats", "-", "axle torsional stiffness / nominal (Figure 3-1)"),
        _f("torsion", "lateral_restraint", "float", "N/m", "lateral spring of the flexible wheelset"),
        _f("torsion", "yaw_restraint", "float", "N·m/rad", "yaw spring of the flexible wheelset"),
        _f("torsion", "speeds", "floats", "m/s", "start, stop, step of the flexible wheelset's scan"),
        _f("torsion", "car_ratios", "floats", "-", "axle stiffness / nominal for the full 23 DOF car"),
        _f("creep", "scales", "floats", "-", "factors on Kalker's creep coefficients"),
        _f("creep", "configurations", "ints", "", "configurations of the creep-scaling study", 0),
        _f("creep", "models", "strs", "", "models of the creep-scaling study", None),
        _f("creep", "restraint_factors", "floats", "-", "factors on warp and centerplate stiffness"),
        _f(
            "creep",
            "wheelset_restraints",
            "floats",
            "N/m",
            "lateral (and yaw, N·m/rad) springs of a lone wheelset",
        ),
        _f("body_flexibility", "factors", "floats", "-", "factors on car-body bending and torsion stiffness"),
        _f("body_flexibility", "configurations", "ints", "", "ln-hopper configurations (Figure 3-2)", 0),
        _f("interaxle", "shear", "floats", "N/m", "primary lateral (shear) stiffness per wheelset"),
        _f("interaxle", "bending", "floats", "N·m/rad", "primary yaw (bending) stiffness per wheelset"),
        _f("interaxle", "configuration", "int", "", "configuration of Figure 3-3", 0),
        _f("profiles", "configuration", "int", "", "configuration of the N (new AAR) axles (Figure 3-4)", 0),
        _f("profiles", "conicity", "float", "-", "effective conicity of the profiled P wheels"),
        _f("profiles", "gravitational_stiffness_factor", "float", "-", "P's k_gy over N's"),
        _f("asymmetric_loading", "configuration", "int", "", "loaded configuration", 0),
        _f("asymmetric_loading", "shifts", "floats", "-", "front axle-load change / mean (rear −)", None),
        _f("limit_cycles", "configurations", "ints", "", "ln-hopper configurations of Figure 2-4 (9 DOF)", 0),
        _f("limit_cycles", "amplitude_max", "float", "m", "largest leading-wheelset amplitude of the curves"),
        _f("limit_cycles", "amplitude_step", "float", "m", "amplitude step of the quasi-linear curves"),
        _f(
            "limit_cycles",
            "continuation_points",
            "int",
            "",
            "orbits per direction of the exact continuation (equivalent-viscous 5 DOF car; 0: none)",
            None,
        ),
        _f("simulation", "configuration", "int", "", "ln-hopper configuration of Figure 2-5 (5 DOF)", 0),
        _f(
            "simulation",
            "time_step",
            "float",
            "s",
            "integration step of the simulated studies (RK4, events); a run whose stability limit is lower "
            "takes the integer fraction of it within 0.9 of the limit",
        ),
        _f("simulation", "dwell", "float", "s", "time at each speed of the speed-stepping sweeps"),
        _f("simulation", "window", "float", "s", "final window of each dwell for the amplitude"),
        _f("simulation", "threshold", "float", "m", "leading-wheelset amplitude that counts as hunting"),
        _f(
            "simulation",
            "down_speeds",
            "floats",
            "m/s",
            "start, stop, step of the descending sweep (point A)",
        ),
        _f("simulation", "up_speeds", "floats", "m/s", "start, stop, step of the ascending sweep (point B)"),
        _f("dither", "configurations", "ints", "", "ln-hopper configurations of the dither study (5 DOF)", 0),
        _f("dither", "amplitudes", "floats", "-", "dither amplitudes a: break-out F·(1 + a·sin 2πft)"),
        _f("dither", "frequencies", "floats", "Hz", "dither frequencies f"),
        _f("random_response", "configuration", "int", "", "ln-hopper configuration of Figure 2-6 (9 DOF)", 0),
        _f("random_response", "speed", "float", "m/s", "speed of Figure 2-6"),
        _f(
            "random_response",
            "spectrum",
            "str",
            "",
            "alignment spectrum (fra-class-1..6, erri-low/high)",
            None,
        ),
        _f("random_response", "frequencies", "floats", "Hz", "lowest, highest frequency and their number"),
        _f("random_track", "configuration", "int", "", "ln-hopper configuration of Figure 2-7", 0),
        _f("random_track", "models", "strs", "", "models run on the random track (Figure 2-7)", None),
        _f("random_track", "speed", "float", "m/s", "speed of Figure 2-7 (34.3 mph)"),
        _f("random_track", "rms", "float", "m", "RMS of the random alignment (0.04 in)"),
        _f("random_track", "duration", "float", "s", "duration of each run"),
        _f("random_track", "seed", "int", "", "seed of the random alignment", None),
        _f(
            "field_runs",
            "configurations",
            "ints",
            "",
            "ln-hopper configurations of the field runs (9 DOF)",
            0,
        ),
        _f("field_runs", "speeds", "floats", "m/s", "start, stop, step of the field-run speeds"),
        _f("field_runs", "duration", "float", "s", "duration of each field run"),
        _f("field_runs", "threshold", "float", "m", "truck lateral envelope that starts a hunting burst"),
        _f("field_runs", "record_configuration", "int", "", "configuration of the Figure 4-3 record", 0),
        _f("field_runs", "record_speed", "float", "m/s", "speed of the Figure 4-3 record (35 mph)"),
        _f("field_runs", "record_duration", "float", "s", "duration of the Figure 4-3 record"),
        _f(
            "field_runs",
            "forcer_configuration",
            "int",
            "",
            "configuration of the forcer runs (Figure 4-8)",
            0,
        ),
        _f("field_runs", "forcer_speeds", "floats", "m/s", "speeds of the forcer runs"),
        _f("field_runs", "forcer_torque", "float", "N·m", "forcer torque between front truck and car body"),
        _f("field_runs", "forcer_release", "float", "s", "release time of the forcer"),
        _f("field_runs", "forcer_duration", "float", "s", "duration of each forcer run"),
        _f(
            "field_runs",
            "hybrid_speed",
            "float",
            "m/s",
            "speed of chapter 5's forcer run on track (20.44 mph)",
        ),
    )
}


@dataclass(frozen=True)
class StudyConfig:
    """The inputs of every study (SI units; see :data:`FIELDS` for each key's meaning and unit)."""

    vehicle: str = "ln-hopper"
    configurations: tuple[int, ...] = (1, 2, 3, 4, 5, 6, 7, 8)
    models: tuple[str, ...] = ("9dof", "17dof", "19dof", "23dof")
    v_min: float = 1.0
    v_max: float = 100.0
    step: float = 1.0
    tolerance: float = 0.01
    model_files: tuple[str, ...] = ()
    stability_configuration: int = 6
    stability_speeds: tuple[float, ...] = (2.0, 40.0, 0.5)
    geometry_pairs: tuple[tuple[str, str], ...] = (
        ("CONE_1_20", "CROWNED_RAIL"),
        ("CONE_1_40", "CROWNED_RAIL"),
    )
    geometry_y_max: float = 0.012
    geometry_y_step: float = 0.00025
    torsion_ratios: tuple[float, ...] = (0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0)
    torsion_lateral_restraint: float = 1.0e6
    torsion_yaw_restraint: float = 1.0e6
    torsion_speeds: tuple[float, ...] = (5.0, 150.0, 0.5)
    torsion_car_ratios: tuple[float, ...] = (0.5, 1.0, 2.0, 5.0, 10.0, 30.0, 100.0)
    creep_scales: tuple[float, ...] = (0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0)
    creep_configurations: tuple[int, ...] = (6, 7, 8)
    creep_models: tuple[str, ...] = ("9dof", "17dof")
    creep_restraint_factors: tuple[float, ...] = (1.0, 10.0, 100.0)
    creep_wheelset_restraints: tuple[float, ...] = (1e5, 1e6, 2e6, 4e6)
    body_flexibility_factors: tuple[float, ...] = (0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0)
    body_flexibility_configurations: tuple[int, ...] = (6, 7)
    interaxle_shear: tuple[float, ...] = (1e5, 3e5, 1e6, 3e6, 1e7, 3e7, 1e8, 1e9)
    interaxle_bending: tuple[float, ...] = (1e5, 1e6, 1e7, 1e8, 1e9)
    interaxle_configuration: int = 6
    profiles_configuration: int = 6
    profiles_conicity: float = 0.31
    profiles_gravitational_stiffness_factor: float = 3.0
    asymmetric_loading_configuration: int = 7
    asymmetric_loading_shifts: tuple[float, ...] = (-0.2, -0.1, 0.0, 0.1, 0.2)
    limit_cycles_configurations: tuple[int, ...] = (6, 2)
    limit_cycles_amplitude_max: float = 0.012
    limit_cycles_amplitude_step: float = 5e-4
    limit_cycles_continuation_points: int = 12
    simulation_configuration: int = 6
    simulation_time_step: float = 5e-4
    simulation_dwell: float = 10.0
    simulation_window: float = 3.0
    simulation_threshold: float = 1e-3
    simulation_down_speeds: tuple[float, ...] = (30.0, 10.0, 1.0)
    simulation_up_speeds: tuple[float, ...] = (30.0, 120.0, 5.0)
    dither_configurations: tuple[int, ...] = (6, 7)
    dither_amplitudes: tuple[float, ...] = (0.25, 0.5)
    dither_frequencies: tuple[float, ...] = (5.0, 20.0)
    random_response_configuration: int = 6
    random_response_speed: float = 40.0 * 0.44704
    random_response_spectrum: str = "fra-class-4"
    random_response_frequencies: tuple[float, ...] = (0.05, 20.0, 800.0)
    random_track_configuration: int = 6
    random_track_models: tuple[str, ...] = ("5dof", "9dof")
    random_track_speed: float = 34.3 * 0.44704
    random_track_rms: float = 0.04 * 0.0254
    random_track_duration: float = 60.0
    random_track_seed: int = 1
    field_runs_configurations: tuple[int, ...] = (6, 7)
    field_runs_speeds: tuple[float, ...] = (14.0, 28.0, 2.0)
    field_runs_duration: float = 60.0
    field_runs_threshold: float = 5e-3
    field_runs_record_configuration: int = 6
    field_runs_record_speed: float = 35.0 * 0.44704
    field_runs_record_duration: float = 120.0
    field_runs_forcer_configuration: int = 6
    field_runs_forcer_speeds: tuple[float, ...] = (8.0, 10.0, 12.0, 14.0, 16.0, 18.0)
    field_runs_forcer_torque: float = 60e3
    field_runs_forcer_release: float = 4.0
    field_runs_forcer_duration: float = 14.0
    field_runs_hybrid_speed: float = 20.44 * 0.44704

    def quick(self) -> StudyConfig:
        """A reduced version (fewer configurations, sweep points and speeds) for ``--quick``."""

        def thin(values: tuple[Any, ...], most: int) -> tuple[Any, ...]:
            if len(values) <= most:
                return values
            idx = sorted({round(i * (len(values) - 1) / (most - 1)) for i in range(most)})
            return tuple(values[i] for i in idx)

        def coarse(speeds: tuple[float, ...], most: int) -> tuple[float, ...]:
            a, b, h = speeds
            n = abs(b - a) / abs(h)
            return (a, b, h if n <= most else math.copysign(abs(b - a) / most, h))

        start, stop, _ = self.stability_speeds
        t0, t1, _ = self.torsion_speeds
        return replace(
            self,
            configurations=tuple(
                sorted(
                    set(thin(self.configurations, 2))
                    | ({self.stability_configuration} & set(self.configurations))
                )
            ),
            tolerance=max(self.tolerance, 0.05),
            stability_speeds=(start, stop, max((stop - start) / 30.0, self.stability_speeds[2])),
            geometry_pairs=self.geometry_pairs[:1],
            geometry_y_step=max(self.geometry_y_step, 0.0005),
            torsion_ratios=thin(self.torsion_ratios, 4),
            torsion_speeds=(t0, t1, max((t1 - t0) / 60.0, self.torsion_speeds[2])),
            torsion_car_ratios=thin(self.torsion_car_ratios, 3),
            creep_scales=tuple(
                sorted(set(thin(self.creep_scales, 3)) | {x for x in self.creep_scales if x in (0.5, 1.0)})
            ),
            creep_configurations=thin(self.creep_configurations, 2),
            creep_models=self.creep_models[:1],
            creep_restraint_factors=thin(self.creep_restraint_factors, 2),
            creep_wheelset_restraints=thin(self.creep_wheelset_restraints, 2),
            body_flexibility_factors=thin(self.body_flexibility_factors, 3),
            body_flexibility_configurations=self.body_flexibility_configurations[:1],
            interaxle_shear=thin(self.interaxle_shear, 3),
            interaxle_bending=thin(self.interaxle_bending, 3),
            asymmetric_loading_shifts=thin(self.asymmetric_loading_shifts, 3),
            limit_cycles_configurations=self.limit_cycles_configurations[:1],
            limit_cycles_amplitude_step=max(self.limit_cycles_amplitude_step, 1.5e-3),
            limit_cycles_continuation_points=0,
            simulation_dwell=min(self.simulation_dwell, 4.0),
            simulation_window=min(self.simulation_window, 2.0, self.simulation_dwell),
            simulation_down_speeds=coarse(self.simulation_down_speeds, 5),
            simulation_up_speeds=coarse(self.simulation_up_speeds, 3),
            dither_configurations=self.dither_configurations[:1],
            dither_amplitudes=self.dither_amplitudes[-1:],
            dither_frequencies=self.dither_frequencies[:1],
            random_response_frequencies=(*self.random_response_frequencies[:2], 100.0),
            random_track_duration=min(self.random_track_duration, 10.0),
            field_runs_configurations=self.field_runs_configurations[:1],
            field_runs_speeds=coarse(self.field_runs_speeds, 1),
            field_runs_duration=min(self.field_runs_duration, 15.0),
            field_runs_record_duration=min(self.field_runs_record_duration, 15.0),
            field_runs_forcer_speeds=self.field_runs_forcer_speeds[:1],
            field_runs_forcer_duration=min(self.field_runs_forcer_duration, 9.0),
        )

    def to_toml(self) -> str:
        """The configuration as a TOML file with each key's unit and meaning in a comment."""
        lines = ["# freightdyn study configuration (SI units; `freightdyn study --config FILE`)"]
        section = ""
        for (sec, key), f in FIELDS.items():
            if sec != section:
                lines += ["", f"[{sec}]"]
                section = sec
            value = getattr(self, _attr(sec, key))
            unit = f" [{f.unit}]" if f.unit else ""
            lines.append(f"{key} = {_toml_value(value)}  # {f.help}{unit}")
        return "\n".join(lines) + "\n"

    def to_dict(self) -> dict[str, dict[str, Any]]:
        """The configuration as nested plain data (section → key → value), as the file holds it."""
        out: dict[str, dict[str, Any]] = {}
        for (sec, key), _ in FIELDS.items():
            v = getattr(self, _attr(sec, key))
            out.setdefault(sec, {})[key] = (
                [list(x) if isinstance(x, tuple) else x for x in v] if isinstance(v, tuple) else v
            )
        return out


def _attr(section: str, key: str) -> str:
    return key if section == "study" else f"{section}_{key}"


def _toml_value(v: Any) -> str:
    if isinstance(v, tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, float):
        return repr(v)
    return str(v)


def default_config() -> StudyConfig:
    """The built-in configuration: the L&N hopper in its eight configurations."""
    return StudyConfig()


def _number(where: str, f: Field, v: object, integer: bool) -> float | int:
    unit = f" [{f.unit}]" if f.unit and f.unit != "-" else (" [-]" if f.unit == "-" else "")
    want = "an integer" if integer else "a number"
    if isinstance(v, bool) or not isinstance(v, (int, float)) or (integer and not isinstance(v, int)):
        raise InvalidInputError(f"{where} = {v!r}: expected {want}{unit} ({f.help})")
    if not math.isfinite(v):
        raise InvalidInputError(f"{where} = {v!r}: expected a finite number{unit}")
    if f.minimum is not None and not v > f.minimum:
        raise InvalidInputError(f"{where} = {v!r}: expected {want} > {f.minimum:g}{unit} ({f.help})")
    return int(v) if integer else float(v)


def _value(f: Field, v: object) -> Any:
    where = f"[{f.section}] {f.key}"
    if f.kind == "str":
        if not isinstance(v, str) or not v:
            raise InvalidInputError(f"{where} = {v!r}: expected a name ({f.help})")
        return v
    if f.kind in ("float", "int"):
        return _number(where, f, v, f.kind == "int")
    if f.kind == "paths":
        if not isinstance(v, list) or not all(isinstance(x, str) and x for x in v):
            raise InvalidInputError(f"{where} = {v!r}: expected a list of file names ({f.help})")
        return tuple(v)
    if not isinstance(v, list) or not v:
        raise InvalidInputError(f"{where} = {v!r}: expected a non-empty list ({f.help})")
    if f.kind == "strs":
        if not all(isinstance(x, str) and x for x in v):
            raise InvalidInputError(f"{where} = {v!r}: expected a list of names ({f.help})")
        return tuple(v)
    if f.kind == "pairs":
        if not all(isinstance(x, list) and len(x) == 2 and all(isinstance(s, str) for s in x) for x in v):
            raise InvalidInputError(f"{where} = {v!r}: expected a list of [wheel, rail] name pairs")
        return tuple((str(x[0]), str(x[1])) for x in v)
    integer = f.kind == "ints"
    return tuple(_number(f"{where}[{i}]", f, x, integer) for i, x in enumerate(v))


def parse_config(data: Mapping[str, Any], base: StudyConfig | None = None) -> StudyConfig:
    """A configuration from parsed TOML (section → key → value); missing keys keep ``base``'s value.

    Raises:
        InvalidInputError: an unknown section or key, a wrong type, or a value out of range; the
            message names the key and its expected unit.
    """
    changes: dict[str, Any] = {}
    sections = {s for s, _ in FIELDS}
    for sec, table in data.items():
        if sec not in sections:
            raise InvalidInputError(f"unknown section [{sec}]; known: {', '.join(sorted(sections))}")
        if not isinstance(table, Mapping):
            raise InvalidInputError(f"[{sec}] must be a table of keys")
        for key, v in table.items():
            f = FIELDS.get((sec, key))
            if f is None:
                known = ", ".join(k for s, k in FIELDS if s == sec)
                raise InvalidInputError(f"[{sec}] {key}: unknown key; known keys: {known}")
            changes[_attr(sec, key)] = _value(f, v)
    cfg = replace(base or default_config(), **changes)
    _check(cfg)
    return cfg


def _check(cfg: StudyConfig) -> None:
    if not cfg.v_max > cfg.v_min:
        raise InvalidInputError(
            f"[study] v_max = {cfg.v_max:g} m/s: must be > [study] v_min = {cfg.v_min:g} m/s"
        )
    for name in ("stability_speeds", "torsion_speeds"):
        sec, key = name.split("_")
        v = getattr(cfg, name)
        if len(v) != 3 or not v[1] > v[0]:
            raise InvalidInputError(
                f"[{sec}] {key} = {list(v)}: expected [start, stop, step] in m/s with stop > start"
            )
    for sec, key, descending in (
        ("simulation", "down_speeds", True),
        ("simulation", "up_speeds", False),
        ("field_runs", "speeds", False),
    ):
        v = getattr(cfg, _attr(sec, key))
        if len(v) != 3 or not (v[0] > v[1] if descending else v[1] > v[0]):
            order = "start > stop (the sweep descends)" if descending else "stop > start"
            raise InvalidInputError(
                f"[{sec}] {key} = {list(v)}: expected [start, stop, step] in m/s with {order}"
            )
    lo, hi, *count = cfg.random_response_frequencies
    if len(count) != 1 or not hi > lo or count[0] < 2:
        raise InvalidInputError(
            f"[random_response] frequencies = {list(cfg.random_response_frequencies)}: expected "
            "[lowest, highest, number] in Hz with highest > lowest and number >= 2"
        )
    if cfg.simulation_window > cfg.simulation_dwell:
        raise InvalidInputError(
            f"[simulation] window = {cfg.simulation_window:g} s: must not exceed "
            f"[simulation] dwell = {cfg.simulation_dwell:g} s"
        )
    for a in cfg.dither_amplitudes:
        if not a < 1.0:
            raise InvalidInputError(
                f"[dither] amplitudes: {a:g}: expected a fraction of the break-out force in (0, 1) [-]"
            )
    for sec, key in (("limit_cycles", "continuation_points"), ("random_track", "seed")):
        if getattr(cfg, _attr(sec, key)) < 0:
            raise InvalidInputError(
                f"[{sec}] {key} = {getattr(cfg, _attr(sec, key))}: expected an integer >= 0"
            )
    from freightdyn.track import spectrum

    try:
        spectrum(cfg.random_response_spectrum)
    except InvalidInputError as exc:
        raise InvalidInputError(
            f"[random_response] spectrum = {cfg.random_response_spectrum!r}: {exc}"
        ) from None
    from freightdyn.models.freight import MODELS

    for s in cfg.asymmetric_loading_shifts:
        if not -1.0 < s < 1.0:
            raise InvalidInputError(
                f"[asymmetric_loading] shifts: {s:g}: expected a fraction of the mean axle load "
                "in (-1, 1) [-]"
            )

    counts = {"ln-hopper": 8, "flat-car": 2}
    if cfg.vehicle not in counts:
        raise InvalidInputError(f"[study] vehicle = {cfg.vehicle!r}: expected one of {', '.join(counts)}")
    for sec, key in (("study", "models"), ("creep", "models"), ("random_track", "models")):
        for m in getattr(cfg, _attr(sec, key)):
            if m not in MODELS:
                raise InvalidInputError(
                    f"[{sec}] {key}: {m!r} is not a model; expected one of {', '.join(MODELS)}"
                )
    for (sec, key), f in FIELDS.items():
        if f.kind in ("int", "ints") and "configuration" in key:
            values = getattr(cfg, _attr(sec, key))
            for c in values if isinstance(values, tuple) else (values,):
                top = counts[cfg.vehicle] if sec in ("study", "stability") else 8
                if not 1 <= c <= top:
                    vehicle = cfg.vehicle if sec in ("study", "stability") else "ln-hopper"
                    raise InvalidInputError(f"[{sec}] {key} = {c}: {vehicle} configurations are 1..{top}")


def load_config(path: str | Path, *, base: StudyConfig | None = None) -> StudyConfig:
    """Read and validate a configuration file (TOML); see :func:`parse_config`."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise InvalidInputError(f"--config {path}: cannot read: {exc.strerror}") from exc
    except UnicodeDecodeError as exc:
        raise InvalidInputError(f"--config {path}: not UTF-8 text: {exc}") from exc
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InvalidInputError(f"--config {path}: not valid TOML: {exc}") from exc
    cfg = parse_config(data, base)
    here = Path(path).resolve().parent
    files = tuple(str(here / f) if not Path(f).is_absolute() else f for f in cfg.model_files)
    for f in files:
        if not Path(f).is_file():
            raise InvalidInputError(f"[study] model_files: {f} does not exist")
    return replace(cfg, model_files=files)
