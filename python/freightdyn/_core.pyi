"""Type stubs of the compiled core ``freightdyn._core`` (conversion and error mapping only)."""

from os import PathLike
from typing import Any, final

import numpy as np
import numpy.typing as npt
from numpy.typing import NDArray

__all__ = [
    "LINEARIZATION_DEFAULT_AMPLITUDE",
    "LINEARIZATION_DEFAULT_FREQUENCY",
    "SIMULATION_WHEEL_CHANNELS",
    "SIMULATION_WHEEL_UNITS",
    "VERTICAL_VEHICLES",
    "CompiledModel",
    "CreepTable",
    "TrackSpectrum",
    "__version__",
    "_selftest_panic",
    "conicity_en15302",
    "conicity_harmonic",
    "coulomb_gaussian_damping",
    "coulomb_harmonic_damping",
    "creep_coefficients",
    "creep_exact",
    "creep_exact_coefficients",
    "creep_fastsim",
    "creep_forces_many",
    "creep_kalker_coefficients",
    "creep_material",
    "describing_function_gaussian",
    "describing_function_sinusoidal",
    "friction_den_hartog",
    "friction_simulate",
    "friction_steady_response",
    "friction_study_history",
    "geometry_table",
    "hertz_contact",
    "integrate_model",
    "model_critical_speed",
    "model_limit_cycles_continuation",
    "model_limit_cycles_continuation_from",
    "model_limit_cycles_quasilinear",
    "model_matrices",
    "model_modes",
    "model_plausibility",
    "model_quasi_linear_response",
    "model_state_matrices",
    "model_statistical_linearization",
    "profile_builtin",
    "profile_builtin_names",
    "profile_parse",
    "profile_read",
    "profile_smooth",
    "response_covariance",
    "response_output_psd",
    "response_transfer",
    "shaping_filter_psd",
    "simulate_runs",
    "simulation_stable_step",
    "solve_lyapunov",
    "spring_slider_complex_stiffness",
    "track_modes",
    "track_synthesize",
    "vehicle_apply_case",
    "vehicle_build",
    "vehicle_build_car",
    "vehicle_car_params",
    "vehicle_classic",
    "vehicle_classic_defaults",
    "vehicle_flexible_wheelset",
    "vehicle_list",
    "vehicle_ln_configurations",
    "vehicle_models",
    "vehicle_report_cases",
    "vehicle_wheelset_from_geometry",
    "vertical_vehicle",
    "viscous_band_harmonic_damping",
    "wheel_rail_forces",
    "wheel_rail_geometry_gains",
]
__version__: str
LINEARIZATION_DEFAULT_AMPLITUDE: float
LINEARIZATION_DEFAULT_FREQUENCY: float

def hertz_contact(
    *,
    curvature_1x: float,
    curvature_1y: float,
    curvature_2x: float,
    curvature_2y: float,
    angle: float,
    young_modulus_1: float,
    poisson_ratio_1: float,
    young_modulus_2: float,
    poisson_ratio_2: float,
    normal_force: float,
) -> dict[str, float]: ...
def _selftest_panic() -> None: ...

@final
class CompiledModel:
    @staticmethod
    def from_json(text: str) -> CompiledModel: ...
    @staticmethod
    def from_toml(text: str) -> CompiledModel: ...
    def to_json(self) -> str: ...
    def to_toml(self) -> str: ...
    @property
    def dof_names(self) -> list[str]: ...
    @property
    def element_names(self) -> list[str]: ...
    def with_parameter(self, path: str, value: float) -> CompiledModel: ...

def model_matrices(
    model: CompiledModel, speed: float, linearization_json: str
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def model_state_matrices(
    model: CompiledModel, speeds: npt.NDArray[np.float64], linearization_json: str
) -> npt.NDArray[np.float64]: ...
def model_modes(
    model: CompiledModel, speeds: npt.NDArray[np.float64], linearization_json: str, track: bool
) -> tuple[npt.NDArray[np.complex128], npt.NDArray[np.complex128], npt.NDArray[np.float64]]: ...
def model_critical_speed(
    model: CompiledModel, linearization_json: str, v_min: float, v_max: float, step: float, tolerance: float
) -> tuple[float, float, tuple[float, float], npt.NDArray[np.complex128]] | None: ...
def track_modes(
    eigenvalues: npt.NDArray[np.complex128], eigenvectors: npt.NDArray[np.complex128]
) -> npt.NDArray[np.int64]: ...
def friction_den_hartog(*, frequency_ratio: float, friction_ratio: float) -> dict[str, float] | None: ...
def friction_steady_response(
    *,
    model: str,
    frequency_ratios: list[float],
    friction_ratio: float,
    damping_ratio: float,
    band_ratio: float,
    stiffness_ratio: float,
    dither_amplitude: float,
    dither_frequency_ratio: float,
    method: str,
    steps_per_period: int,
    transient_cycles: int,
    measured_cycles: int,
    start: str,
) -> dict[str, npt.NDArray[Any]]: ...
def friction_simulate(
    *,
    mass: float,
    stiffness: float,
    damping: float,
    force_amplitude: float,
    angular_frequency: float,
    model: str,
    breakout_force: float,
    band_velocity: float,
    series_stiffness: float,
    load_coefficient: float,
    normal_load: float,
    dither_amplitude: float,
    dither_angular_frequency: float,
    method: str,
    step: float,
    steps: int,
    initial_displacement: float,
    initial_velocity: float,
) -> dict[str, npt.NDArray[Any]]: ...
def coulomb_harmonic_damping(
    *, breakout_force: float, amplitude: float, angular_frequency: float
) -> float: ...
def coulomb_gaussian_damping(*, breakout_force: float, velocity_rms: float) -> float: ...
def viscous_band_harmonic_damping(
    *, breakout_force: float, band_velocity: float, velocity_amplitude: float
) -> float: ...
def spring_slider_complex_stiffness(
    *, stiffness: float, breakout_force: float, amplitude: float
) -> tuple[float, float]: ...
def creep_kalker_coefficients(*, a_over_b: float, poisson_ratio: float) -> dict[str, float]: ...
def creep_exact_coefficients(
    *, a_over_b: float, poisson_ratio: float, n: int, extrapolate: bool
) -> dict[str, float]: ...
def creep_material(
    *, shear_modulus_1: float, poisson_ratio_1: float, shear_modulus_2: float, poisson_ratio_2: float
) -> dict[str, float]: ...
def creep_coefficients(
    *,
    a: float,
    b: float,
    shear_modulus_1: float,
    poisson_ratio_1: float,
    shear_modulus_2: float,
    poisson_ratio_2: float,
    scale: float,
) -> dict[str, float]: ...
def creep_fastsim(
    *,
    a: float,
    b: float,
    normal_force: float,
    friction: float,
    shear_modulus_1: float,
    poisson_ratio_1: float,
    shear_modulus_2: float,
    poisson_ratio_2: float,
    longitudinal: float,
    lateral: float,
    spin: float,
    nx: int,
    ny: int,
    bound: str,
    flexibility: str,
    window: float | None,
    scale: float,
    fields: bool,
) -> dict[str, Any]: ...
def creep_exact(
    *,
    a: float,
    b: float,
    normal_force: float,
    friction: float,
    shear_modulus_1: float,
    poisson_ratio_1: float,
    shear_modulus_2: float,
    poisson_ratio_2: float,
    longitudinal: float,
    lateral: float,
    spin: float,
    nx: int,
    ny: int,
    window: float | None,
    pressure: str,
    tolerance: float,
    max_iterations: int,
) -> dict[str, Any]: ...
def creep_forces_many(
    *,
    theory: str,
    a: float,
    b: float,
    normal_force: float,
    friction: float,
    shear_modulus_1: float,
    poisson_ratio_1: float,
    shear_modulus_2: float,
    poisson_ratio_2: float,
    nx: int,
    ny: int,
    scale: float,
    longitudinal: npt.NDArray[np.float64],
    lateral: npt.NDArray[np.float64],
    spin: npt.NDArray[np.float64],
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...

@final
class CreepTable:
    def __new__(
        cls,
        *,
        theory: str,
        poisson_ratio: float,
        ellipse_ratios: list[float],
        points: int,
        range: tuple[float, float, float],
        grid: int,
    ) -> CreepTable: ...
    def forces(
        self,
        *,
        a: float,
        b: float,
        normal_force: float,
        friction: float,
        shear_modulus: float,
        longitudinal: npt.NDArray[np.float64],
        lateral: npt.NDArray[np.float64],
        spin: npt.NDArray[np.float64],
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    @property
    def poisson_ratio(self) -> float: ...

def profile_read(
    path: str | PathLike[str],
    *,
    kind: str | None = None,
    length_unit: float = 1e-3,
    mirror_y: bool = False,
    mirror_z: str = "auto",
    canted: bool = False,
) -> dict[str, Any]: ...
def profile_parse(
    text: str,
    *,
    format: str,
    name: str = "profile",
    kind: str | None = None,
    length_unit: float = 1e-3,
    mirror_y: bool = False,
    mirror_z: str = "auto",
    canted: bool = False,
) -> dict[str, Any]: ...
def profile_builtin(name: str) -> dict[str, Any]: ...
def profile_builtin_names() -> list[tuple[str, str]]: ...
def profile_smooth(
    y: NDArray[np.float64],
    z: NDArray[np.float64],
    *,
    kind: str,
    method: str = "spline",
    smoothing: float = 0.0,
    segment: float = 0.002,
    penalty: float = 1e-6,
    step: float = 5e-5,
) -> dict[str, NDArray[np.float64]]: ...
def geometry_table(
    *,
    wheel_left: tuple[NDArray[np.float64], NDArray[np.float64], float | None],
    wheel_right: tuple[NDArray[np.float64], NDArray[np.float64], float | None],
    rail_left: tuple[NDArray[np.float64], NDArray[np.float64], bool],
    rail_right: tuple[NDArray[np.float64], NDArray[np.float64], bool],
    ys: NDArray[np.float64],
    gauge: float,
    gauge_height: float,
    cant: float,
    flange_back_distance: float,
    nominal_radius: float,
    method: str = "spline",
    smoothing: float = 0.0,
    segment: float = 0.002,
    penalty: float = 1e-6,
    step: float = 5e-5,
    two_point_tolerance: float = 1e-5,
    jump_threshold: float = 2e-3,
    yaw: float = 0.0,
    classical_kinematics: bool = False,
    wheel_load: float | None = None,
    young_modulus: float = 2.1e11,
    poisson_ratio: float = 0.28,
    patch_separation: float = 8e-3,
) -> dict[str, Any]: ...
def describing_function_sinusoidal(
    y: NDArray[np.float64], f: NDArray[np.float64], *, amplitude: float
) -> float: ...
def describing_function_gaussian(
    y: NDArray[np.float64], f: NDArray[np.float64], *, sigma: float
) -> float: ...
def conicity_harmonic(y: NDArray[np.float64], delta_r: NDArray[np.float64], *, amplitude: float) -> float: ...
def conicity_en15302(
    y: NDArray[np.float64],
    delta_r: NDArray[np.float64],
    *,
    amplitude: float,
    half_contact_distance: float,
    nominal_radius: float,
) -> float: ...

# -- vehicles (crates/freightdyn-py/src/vehicles.rs): parameters and models cross as JSON text --
def vehicle_list() -> list[tuple[str, str, int, bool]]: ...
def vehicle_models() -> list[tuple[str, int]]: ...
def vehicle_ln_configurations() -> str: ...
def vehicle_build(name: str, config: int = 1, model: str = "") -> str: ...
def vehicle_car_params(name: str, config: int) -> str: ...
def vehicle_build_car(params_json: str, model: str) -> str: ...
def vehicle_flexible_wheelset(
    wheelset_json: str, lateral_stiffness: float, yaw_stiffness: float, name: str
) -> str: ...
def vehicle_classic(kind: str, params_json: str) -> str: ...
def vehicle_classic_defaults(kind: str) -> str: ...
def vehicle_report_cases(options_json: str) -> str: ...
def vehicle_apply_case(case_json: str, params_json: str) -> str: ...
def vehicle_wheelset_from_geometry(
    columns_json: str, axle_load: float, amplitude: float, body_json: str, tabulated: bool
) -> str: ...
def wheel_rail_forces(
    model_json: str,
    element: str,
    states: npt.NDArray[np.float64],
    speed: float,
    track: npt.NDArray[np.float64] | None = None,
) -> dict[str, npt.NDArray[np.float64]]: ...
def wheel_rail_geometry_gains(
    geometry_json: str, amplitude: float, excitation: str
) -> tuple[float, float, float, float]: ...

# Track irregularities (crates/freightdyn-py/src/track.rs)
@final
class TrackSpectrum:
    @staticmethod
    def fra(track_class: int, channel: str) -> TrackSpectrum: ...
    @staticmethod
    def erri(level: str, channel: str) -> TrackSpectrum: ...
    @staticmethod
    def table(omega: list[float], psd: list[float]) -> TrackSpectrum: ...
    @staticmethod
    def rational(
        numerator: list[float], denominator: list[float], validity: tuple[float, float]
    ) -> TrackSpectrum: ...
    def psd(self, omega: NDArray[np.float64]) -> NDArray[np.float64]: ...
    def integral(self, omega_min: float, omega_max: float) -> float: ...
    @property
    def validity(self) -> tuple[float, float]: ...
    @property
    def description(self) -> str: ...

def track_synthesize(
    spectra: list[TrackSpectrum],
    *,
    length: float,
    step: float,
    omega_min: float,
    omega_max: float,
    method: str,
    seed: int,
    components: int | None = None,
    correlation: list[float] | None = None,
) -> dict[str, Any]: ...
def model_plausibility(model_json: str) -> list[str]: ...

# Forced response (issue 16).
VERTICAL_VEHICLES: list[str]

def response_transfer(
    model: CompiledModel,
    linearization_json: str,
    speed: float,
    input_names: list[str],
    profile_json: str,
    outputs_json: str,
    omega: NDArray[np.float64],
) -> tuple[NDArray[np.complex128], list[str], list[str], list[str], list[list[float]]]: ...
def response_output_psd(
    transfer: NDArray[np.complex128], input_psd: NDArray[np.complex128]
) -> NDArray[np.float64]: ...
def response_covariance(
    model: CompiledModel,
    linearization_json: str,
    speed: float,
    input_name: str,
    profile_json: str,
    outputs_json: str,
    filter_json: str,
) -> list[float]: ...
def shaping_filter_psd(filter_json: str, big_omega: NDArray[np.float64]) -> NDArray[np.float64]: ...
def solve_lyapunov(a: NDArray[np.float64], q: NDArray[np.float64]) -> NDArray[np.float64]: ...
def vertical_vehicle(name: str, config: int) -> tuple[str, list[tuple[str, float]]]: ...
def integrate_model(
    model_json: str,
    *,
    speed: float,
    initial_state: NDArray[np.float64],
    times: NDArray[np.float64],
    method: str,
    rtol: float = 1e-6,
    atol: float = 1e-9,
    step: float = 0.0,
) -> dict[str, Any]: ...

# Limit cycles (crates/freightdyn-py/src/limit_cycles.rs)
def model_limit_cycles_quasilinear(
    model: CompiledModel,
    reference: str | None,
    amplitude_min: float,
    amplitude_max: float,
    amplitude_step: float,
    speed_min: float,
    speed_max: float,
    speed_guess: float | None,
    linearization_json: str,
) -> dict[str, Any]: ...
def model_limit_cycles_continuation(
    model: CompiledModel,
    reference: str | None,
    start_amplitude: float,
    amplitude_step: float,
    speed_min: float,
    speed_max: float,
    linearization_json: str,
    steps_per_period: int,
    max_points: int,
    step: float,
    direction: float,
) -> dict[str, Any]: ...
def model_limit_cycles_continuation_from(
    model: CompiledModel,
    reference: str | None,
    initial_state: list[float],
    period: float,
    speed: float,
    settle_periods: int,
    speed_min: float,
    speed_max: float,
    steps_per_period: int,
    max_points: int,
    step: float,
    direction: float,
) -> dict[str, Any]: ...

# -- nonlinear time-domain simulation (crates/freightdyn-py/src/simulate.rs) --
SIMULATION_WHEEL_CHANNELS: list[str]
SIMULATION_WHEEL_UNITS: list[str]

def simulate_runs(
    models: list[CompiledModel],
    specs: list[str],
    threads: int = 0,
    progress: Any | None = None,
) -> list[dict[str, Any] | None]: ...
def simulation_stable_step(model: CompiledModel, speed: float, method: str) -> float | None: ...

# -- statistical linearisation (crates/freightdyn-py/src/statlin.rs) --
def model_statistical_linearization(
    model: CompiledModel,
    speed: float,
    input_names: list[str],
    omega: NDArray[np.float64] | None,
    input_psd: NDArray[np.complex128] | None,
    filter_json: str | None,
    linearization_json: str,
    profile_json: str,
    tolerance: float,
    max_iterations: int,
    relaxation: float,
    geometry_tail: str = "refuse",
    hold: list[str] | None = None,
    jenkins_closure: str = "rayleigh",
    bouc_wen_exponent: float = 5.0,
) -> dict[str, Any]: ...

# friction study history (issue 10)
def friction_study_history(
    *,
    model: str,
    frequency_ratio: float,
    friction_ratio: float,
    damping_ratio: float,
    band_ratio: float,
    stiffness_ratio: float,
    method: str,
    steps_per_period: int,
    skip_cycles: int,
    cycles: int,
) -> dict[str, npt.NDArray[Any]]: ...

# -- quasi-linear forced response (crates/freightdyn-py/src/forced.rs) --
def model_quasi_linear_response(
    model: CompiledModel,
    speed: float,
    input_name: str,
    amplitude: float,
    omega: NDArray[np.float64],
    linearization_json: str,
    profile_json: str,
    outputs_json: str,
    tolerance: float,
    max_iterations: int,
    relaxation: float,
    method: str,
    both_directions: bool,
) -> dict[str, Any]: ...
