"""`calibrate`: drive the calibration procedure, observe end poses, estimate the geometry.

What is observed, per run, is what a person in a lab has: the dead-reckoned end pose D
(the platform's own) and the true end pose T as an external measurement gives it (Gaussian
noise of `MeasurementNoise`, default 2 mm and 0.2 deg). The platform's hidden parameters
are never read, only its behaviour.

The model behind the fit: the commands, and so the shaft motions and the dead reckoning,
depend only on what the controller knows (the nominal geometry and the readings), never on
the true geometry; only where the platform really goes does. So a candidate geometry θ
predicts each run's offset T - D by simulating the run on an ideal platform (no noise, no
tachometer bias) whose true geometry is θ. Least squares (scipy.optimize.least_squares)
fits θ, as relative deviations from nominal (`robot.calibration`), to the measured offsets
weighted by the measurement noise. The model is smooth and nearly linear in θ (deviations
of order 1e-3), so its Jacobian is taken once, by forward differences at the nominal
geometry, and kept. Lever arms and wheel spacings carry a prior of their drawing tolerance
(`PRIOR_RELATIVE_STD`). The uncertainties come from the covariance (JᵀJ / s² + P)⁻¹, s² the
reduced chi-square when the runs scatter more than the measurement noise alone explains
(random dead-reckoning errors of the runs themselves), P the prior's information.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import least_squares  # type: ignore[import-untyped]

from fuzzynav._types import FloatArray
from fuzzynav.control.follower import Follower
from fuzzynav.control.paths import ViaPointPath
from fuzzynav.errors import ParameterError
from fuzzynav.robot.calibration import (
    Calibration,
    calibrated_fields,
    deviation_vector,
    geometry_from_deviations,
    parameter_names,
)
from fuzzynav.robot.params import PlatformParams, SensorParams
from fuzzynav.robot.platform import Platform
from fuzzynav.sim.calibration_procedure import Strip, place_strip, procedure_paths
from fuzzynav.sim.loop import Simulation, run
from fuzzynav.sim.observers import TimeLimit
from fuzzynav.sim.plant import PlatformPlant
from fuzzynav.sim.track import FollowerController, default_time_limit
from fuzzynav.world.model import World

__all__ = ["CalibrationResult", "MeasurementNoise", "RunObservation", "calibrate"]

_JACOBIAN_STEP = 1e-4  # relative deviation (and rad) of the forward differences
#: Prior one-sigma of the relative lever-arm and wheel-spacing deviations: a drawing
#: tolerance (0.5 %: 1.75 mm of Lc, 1.1 mm of d). End poses see the common lever arm well but
#: the spacing and the arms' imbalance barely (their effects cancel to first order over a
#: shaft revolution and a turn); the prior keeps those directions near nominal instead of
#: letting them follow the runs' random errors.
PRIOR_RELATIVE_STD = {"centre_distance_m": 0.005, "wheel_spacing_m": 0.005}


@dataclass(frozen=True)
class MeasurementNoise:
    """One-sigma noise of the external end-pose measurement: position [m], heading [rad]."""

    position_m: float = 0.002
    heading_rad: float = math.radians(0.2)

    def __post_init__(self) -> None:
        for name in ("position_m", "heading_rad"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ParameterError(f"{name}: expected a noise > 0, but got {value!r}")

    @property
    def sigma(self) -> FloatArray:
        """(σx, σy, σψ) of one end pose."""
        return np.array([self.position_m, self.position_m, self.heading_rad])


@dataclass(frozen=True)
class RunObservation:
    """One run of the procedure: its path, the dead-reckoned and the measured end pose."""

    path: ViaPointPath
    estimated_end: tuple[float, float, float]  # x [m], y [m], psi [rad]
    measured_end: tuple[float, float, float]

    @property
    def offset(self) -> FloatArray:
        """Measured minus dead-reckoned end pose (x [m], y [m], psi [rad])."""
        return np.subtract(self.measured_end, self.estimated_end)


@dataclass(frozen=True)
class CalibrationResult:
    """The calibration, the runs it came from, and how well the model fits them.

    ``residual_rms`` is the RMS of the normalised residuals (1 when the runs scatter just
    as the measurement noise says); ``correlation`` the parameters' correlation matrix in
    `parameter_names` order; ``strip`` where the procedure ran.
    """

    calibration: Calibration
    runs: tuple[RunObservation, ...]
    noise: MeasurementNoise
    strip: Strip
    residual_rms: float
    deviations: FloatArray = field(repr=False)
    deviation_std: FloatArray = field(repr=False)
    correlation: FloatArray = field(repr=False)
    seed: int = 0

    @property
    def parameter_names(self) -> list[str]:
        """Names of the entries of ``deviations``."""
        return parameter_names(self.calibration.kind)


def _drive(path: ViaPointPath, params: PlatformParams, rng: np.random.Generator | None,
           phases: tuple[float, float, float]) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Follow ``path`` from its first via point: (true end pose, estimated end pose)."""
    start = tuple(float(v) for v in path.points[0])
    robot = Platform(params, rng, pose=start, shaft_angles_rad=phases)  # type: ignore[arg-type]
    plant = PlatformPlant(robot)
    follower = Follower(path.points, path.params, limit=plant.saturation_factor)
    run(Simulation(plant, FollowerController(follower, plant.dt_s)),
        [TimeLimit(default_time_limit(path))])
    return robot.true_pose, robot.estimate.pose


def _observe(paths: list[ViaPointPath], platform: PlatformParams, noise: MeasurementNoise,
             seed: int) -> tuple[RunObservation, ...]:
    """Drive every run on the real platform; measure each end pose once, with noise."""
    drive_seq, measure_seq = np.random.SeedSequence(seed).spawn(2)
    measure = np.random.default_rng(measure_seq)
    out = []
    for path, child in zip(paths, drive_seq.spawn(len(paths)), strict=True):
        rng = np.random.default_rng(child)
        phases = tuple(float(v) for v in rng.uniform(0.0, 2.0 * math.pi, 3))
        true, est = _drive(path, platform, rng, phases)  # type: ignore[arg-type]
        measured = np.asarray(true) + measure.standard_normal(3) * noise.sigma
        out.append(RunObservation(path, est, tuple(float(v) for v in measured)))  # type: ignore[arg-type]
    return tuple(out)


class _Model:
    """Predicted end-pose offsets T - D of the runs for a candidate geometry (as deviations)."""

    def __init__(self, paths: list[ViaPointPath], platform: PlatformParams) -> None:
        self.paths = paths
        self.kind = platform.kind
        self.nominal = platform.nominal
        self.base = replace(platform, sensors=SensorParams.ideal())

    def offsets(self, deviations: FloatArray) -> FloatArray:
        true = geometry_from_deviations(deviations, self.nominal, self.kind)
        params = replace(self.base, true=true)
        rows = []
        for path in self.paths:
            t, d = _drive(path, params, None, (0.0, 0.0, 0.0))
            rows.append(np.subtract(t, d))
        return np.asarray(rows)

    def jacobian(self, n: int) -> tuple[FloatArray, FloatArray]:
        """(offsets at nominal (runs, 3), d offsets / d deviation (runs * 3, n))."""
        base = self.offsets(np.zeros(n))
        columns = []
        for k in range(n):
            step = np.zeros(n)
            step[k] = _JACOBIAN_STEP
            columns.append(((self.offsets(step) - base) / _JACOBIAN_STEP).ravel())
        return base, np.column_stack(columns)


def calibrate(platform: PlatformParams, world: World, *, seed: int = 0,
              noise: MeasurementNoise | None = None,
              leg_m: float | None = None, footprint_radius_m: float = 0.45,
              ) -> CalibrationResult:
    """Calibrate ``platform`` (the real one: its truth and sensors are driven, never read)
    by the procedure of `fuzzynav.sim.calibration_procedure` placed in ``world``.

    ``seed`` seeds the runs' random errors and the measurement noise; ``leg_m`` fixes the
    legs' length (default: as long as fits, `place_strip`). The result's calibration
    applies to the platform with `Calibration.apply`.
    """
    if not isinstance(platform, PlatformParams):
        raise ParameterError(f"platform: expected PlatformParams, but got {platform!r}")
    noise = MeasurementNoise() if noise is None else noise
    strip = place_strip(world, length_m=leg_m, footprint_radius_m=footprint_radius_m)
    paths = procedure_paths(strip)
    runs = _observe(paths, platform, noise, seed)
    observed = np.asarray([r.offset for r in runs])
    n = 3 * len(calibrated_fields(platform.kind))
    model = _Model(paths, platform)
    base, jac = model.jacobian(n)
    weight = np.tile(1.0 / noise.sigma, len(runs))
    prior = _prior_weights(platform)
    jac_w = np.vstack([jac * weight[:, None], np.diag(prior)])
    m = len(weight)

    def residuals(x: FloatArray) -> FloatArray:
        data = (model.offsets(x) - observed).ravel() * weight
        return np.concatenate([data, x * prior])

    target = np.concatenate([(observed - base).ravel() * weight, np.zeros(n)])
    start = np.linalg.lstsq(jac_w, target, rcond=None)[0]  # the linear model's solution
    fit = least_squares(residuals, start, jac=lambda _x: jac_w, method="trf", x_scale=1e-3,
                        ftol=1e-6, xtol=1e-6, gtol=1e-6)
    chi2 = float(fit.fun[:m] @ fit.fun[:m])
    # runs scattering more than the measurement noise: the data count for less, the prior not
    scatter = max(1.0, chi2 / max(m - n, 1))
    data_jac = jac_w[:m]
    cov = np.linalg.inv(data_jac.T @ data_jac / scatter + np.diag(prior**2))
    std = np.sqrt(np.diag(cov))
    calibration = _calibration(platform, fit.x, std)
    return CalibrationResult(
        calibration=calibration, runs=runs, noise=noise, strip=strip,
        residual_rms=math.sqrt(chi2 / m), deviations=np.asarray(fit.x),
        deviation_std=std, correlation=cov / np.outer(std, std), seed=seed,
    )


def _prior_weights(platform: PlatformParams) -> FloatArray:
    """1 / prior sigma of every deviation (0: no prior), in `calibrated_fields` order."""
    return np.concatenate([np.full(3, 1.0 / PRIOR_RELATIVE_STD[name] if name in
                                   PRIOR_RELATIVE_STD else 0.0)
                           for name in calibrated_fields(platform.kind)])


def _calibration(platform: PlatformParams, x: FloatArray, std: FloatArray) -> Calibration:
    """The estimate as a `Calibration`: the geometry and its one-sigma values in SI."""
    kind, nominal = platform.kind, platform.nominal
    geometry = geometry_from_deviations(x, nominal, kind)
    sigmas: dict[str, tuple[float, float, float]] = {}
    for k, name in enumerate(calibrated_fields(kind)):
        part = std[3 * k: 3 * k + 3]
        scale = (np.ones(3) if name == "direction_error_rad"
                 else np.asarray(getattr(nominal, name), dtype=np.float64))
        value = part * scale
        sigmas[name] = (float(value[0]), float(value[1]), float(value[2]))
    return Calibration(kind, geometry, sigmas)


def true_deviations(platform: PlatformParams) -> FloatArray:
    """What a perfect calibration would find for ``platform`` (for tests and benchmarks:
    it reads the hidden truth), as deviations from its nominal geometry."""
    from fuzzynav.robot.calibration import effective_geometry

    effective = effective_geometry(platform.true_geometry, platform.sensors)
    return deviation_vector(effective, platform.nominal, platform.kind)
