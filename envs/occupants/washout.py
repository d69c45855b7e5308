"""Classical washout: turn an occupant's motion into motion-platform poses within a simulator's workspace.

The classical algorithm of Conrad & Schmidt (NASA, 1970) in the form of Reid & Nahon ("Flight simulation
motion-base drive algorithms: Part 1", UTIAS Report 296, 1985), offline, one drive at a time:

* **Translational channels** (surge x, sway y, heave z): the occupant's dynamic specific force
  f − |g| e_z, times the channel gain k_t, through a third-order high-pass
  HP₃(s) = s²/(s² + 2ζω_n s + ω_n²) · s/(s + ω_b) gives the platform acceleration; the same filter over
  s and s² gives its velocity and position. Position/force is then HP₃(s)/s² = s/((s² + 2ζω_n s + ω_n²)(s + ω_b)):
  a sustained force returns the platform to neutral (Reid & Nahon 1985, §3, the "third-order" washout).
* **Tilt coordination** (x, y): the same scaled force through a second-order low-pass
  LP(s) = ω_t²/(s² + 2ζ_t ω_t s + ω_t²) sets the tilt whose gravity component gives the sustained force.
  The tilt matches the *direction* of the vehicle's gravito-inertial force (f_x, f_y, |g|):
  φ = atan2(f_y, |g|), θ = −atan(f_x cos φ / |g|) (pure x: θ = −atan(a/g), nose up for a forward
  acceleration since positive pitch lowers the front), then each angle is rate limited to the preset's
  ``tilt_rate`` (below the canal threshold, ≈ 3 °/s, Reid & Nahon 1985 §3.2).
* **Rotational channels** (roll, pitch, yaw): the occupant's angular velocity times k_r through a
  second-order high-pass HP₂(s) = s²/(s² + 2ζω_n s + ω_n²) gives the Euler-angle rates, HP₂(s)/s the
  angles (small-angle simplification: the rates are taken as Euler rates; Reid & Nahon's T_s transform is
  the identity at the ±20° of a hexapod to within cos 20° = 0.94). Platform roll and pitch are the
  high-passed angle plus the tilt; yaw has no tilt.

Every linear filter is the bilinear (Tustin) transform of its analog form, as second-order sections run by
``scipy.signal.sosfilt`` from rest. The bilinear map of 1/s is the trapezoidal integrator, so the
position and velocity filters are exactly the trapezoidal integrals of the acceleration filter's output.
Rates and accelerations of the angles come from ``numpy.gradient`` of the angles and rates.

The cue is what an occupant at the platform's motion reference point feels (the seat point sits there):
with R = R_z(ψ) R_y(θ) R_x(φ) the world-from-platform rotation (intrinsic z-y-x, as ``points.py``),
f_cue = Rᵀ (a_platform + |g| e_z) and ω_cue = the body rates of the Euler rates
(ω_x = φ̇ − ψ̇ sin θ, ω_y = θ̇ cos φ + ψ̇ sin φ cos θ, ω_z = −θ̇ sin φ + ψ̇ cos φ cos θ).
Simplification: the translational channels take the vehicle's force as if the platform were level
(Reid & Nahon's L_IS rotation of f into the inertial frame is left out); the cue itself uses the full rotation.

Limits: each degree of freedom has an excursion, velocity and acceleration limit (a :class:`SimulatorPreset`
from ``configs/simulators/``). A sample beyond a limit raises :class:`WorkspaceLimitError` naming the channel,
the time and the value against the limit, unless ``scale="auto"``: then :func:`classical_washout` bisects
for the largest uniform factor ≤ 1 on every channel gain (translational and rotational) that keeps all limits.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Literal

import numba
import numpy as np
import scipy.signal
from kinetosis.envs.config import FrozenModel, load_yaml, resolve_config, tagged
from kinetosis.envs.occupants.points import GRAVITY
from pydantic import PositiveFloat
from scipy.spatial.transform import Rotation

TRANSLATIONAL_DOFS = ("surge", "sway", "heave")
ROTATIONAL_DOFS = ("roll", "pitch", "yaw")
DOFS = TRANSLATIONAL_DOFS + ROTATIONAL_DOFS
DOF_UNITS = {"surge": "m", "sway": "m", "heave": "m", "roll": "rad", "pitch": "rad", "yaw": "rad"}
LIMIT_KINDS = ("excursion", "velocity", "acceleration")
SCALE_TOLERANCE = 1e-4
"""Bisection stops when the bracket on the auto scale is narrower than this (the feasible end is returned)."""


class DofLimits(FrozenModel):
    """Workspace limits of one degree of freedom (symmetric, ±).

    Attributes
    ----------
    excursion : float
        Largest displacement from neutral [m, or rad for rotations].
    velocity : float
        Largest speed [m/s, or rad/s].
    acceleration : float
        Largest acceleration [m/s², or rad/s²].
    """

    excursion: tagged(PositiveFloat)
    velocity: tagged(PositiveFloat)
    acceleration: tagged(PositiveFloat)


class WorkspaceLimits(FrozenModel):
    """Limits of every degree of freedom and the tilt-coordination rate limit [rad/s]."""

    surge: DofLimits
    sway: DofLimits
    heave: DofLimits
    roll: DofLimits
    pitch: DofLimits
    yaw: DofLimits
    tilt_rate: tagged(PositiveFloat)


class TranslationalWashout(FrozenModel):
    """Gain and third-order high-pass of one translational channel.

    Attributes
    ----------
    scale : float
        Gain k_t on the dynamic specific force [-].
    natural_frequency : float
        ω_n of the second-order part [rad/s].
    damping : float
        ζ of the second-order part [-].
    break_frequency : float
        ω_b of the first-order part [rad/s].
    """

    scale: tagged(PositiveFloat)
    natural_frequency: tagged(PositiveFloat)
    damping: tagged(PositiveFloat)
    break_frequency: tagged(PositiveFloat)


class RotationalWashout(FrozenModel):
    """Gain k_r [-] and second-order high-pass (ω_n [rad/s], ζ [-]) of one rotational channel."""

    scale: tagged(PositiveFloat)
    natural_frequency: tagged(PositiveFloat)
    damping: tagged(PositiveFloat)


class TiltCoordination(FrozenModel):
    """Second-order low-pass (ω_t [rad/s], ζ_t [-]) from sustained x/y specific force to tilt."""

    natural_frequency: tagged(PositiveFloat)
    damping: tagged(PositiveFloat)


class WashoutSettings(FrozenModel):
    """Filters of the six channels and of tilt coordination."""

    surge: TranslationalWashout
    sway: TranslationalWashout
    heave: TranslationalWashout
    roll: RotationalWashout
    pitch: RotationalWashout
    yaw: RotationalWashout
    tilt: TiltCoordination


class SimulatorPreset(FrozenModel):
    """A motion simulator: its workspace limits and the washout tuned to it (``configs/simulators/*.yaml``)."""

    name: str
    description: str
    limits: WorkspaceLimits
    washout: WashoutSettings


def load_simulator(name_or_path: str | os.PathLike) -> SimulatorPreset:
    """A shipped preset by name (``"generic_hexapod"``) or a YAML file path."""
    return load_yaml(resolve_config(name_or_path, "simulators"), SimulatorPreset)


class WorkspaceLimitError(ValueError):
    """A platform channel goes beyond its limit; the message names channel, time, value and limit."""


@dataclass(frozen=True)
class LimitCheck:
    """The worst sample of one channel and limit kind.

    Attributes
    ----------
    dof : str
        Degree of freedom (``"surge"`` … ``"yaw"``).
    kind : str
        ``"excursion"``, ``"velocity"`` or ``"acceleration"``.
    peak : float
        Largest absolute value over the drive [SI unit of the kind].
    time_s : float
        Time of the peak [s].
    limit : float
        The preset's limit.
    """

    dof: str
    kind: str
    peak: float
    time_s: float
    limit: float

    @property
    def utilisation(self) -> float:
        """peak / limit [-]; above 1 the channel is over its limit."""
        return self.peak / self.limit

    @property
    def unit(self) -> str:
        """Unit of ``peak`` and ``limit``."""
        return DOF_UNITS[self.dof] + {"excursion": "", "velocity": "/s", "acceleration": "/s^2"}[self.kind]

    def describe(self) -> str:
        """One line: channel, value, time and limit."""
        return (f"{self.dof} {self.kind} reaches {self.peak:.4g} {self.unit} at t = {self.time_s:.3f} s, "
                f"beyond the limit ±{self.limit:.4g} {self.unit}")


@dataclass(frozen=True)
class WashoutResult:
    """Platform motion and the cue it gives, one row per sample.

    Attributes
    ----------
    fs_hz : float
        Sampling rate [Hz].
    scale : float
        Uniform factor applied to every channel gain [-].
    position : ndarray, shape (n, 3)
        Surge, sway, heave of the platform from neutral, world frame [m].
    velocity, acceleration : ndarray, shape (n, 3)
        Their first and second time derivatives [m/s, m/s²].
    attitude : ndarray, shape (n, 3)
        Roll φ, pitch θ, yaw ψ (intrinsic z-y-x Euler angles) [rad].
    attitude_rate, attitude_acceleration : ndarray, shape (n, 3)
        Euler-angle rates [rad/s] and their derivatives [rad/s²].
    tilt : ndarray, shape (n, 2)
        The tilt-coordination part of roll and pitch [rad].
    cue_specific_force : ndarray, shape (n, 3)
        Specific force at the occupant in the platform frame, with gravity (level at rest: (0, 0, |g|)) [m/s²].
    cue_angular_velocity : ndarray, shape (n, 3)
        Angular velocity of the platform in its own frame [rad/s].
    checks : tuple of LimitCheck
        Peak against limit for every degree of freedom and limit kind.
    """

    fs_hz: float
    scale: float
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    attitude: np.ndarray
    attitude_rate: np.ndarray
    attitude_acceleration: np.ndarray
    tilt: np.ndarray
    cue_specific_force: np.ndarray
    cue_angular_velocity: np.ndarray
    checks: tuple[LimitCheck, ...]

    @property
    def pose(self) -> np.ndarray:
        """(n, 6): surge, sway, heave [m], roll, pitch, yaw [rad]."""
        return np.concatenate([self.position, self.attitude], axis=1)

    @property
    def violations(self) -> tuple[LimitCheck, ...]:
        """Checks over their limit, worst first."""
        over = [check for check in self.checks if check.utilisation > 1.0]
        return tuple(sorted(over, key=lambda check: -check.utilisation))


def _bilinear_sos(zeros: list[float], poles: np.ndarray, gain: float, fs: float) -> np.ndarray:
    """SOS of the bilinear transform of an analog zpk filter (scipy's bilinear_zpk, fs in Hz)."""
    z, p, k = scipy.signal.bilinear_zpk(np.asarray(zeros, dtype=float), poles, gain, fs)
    return scipy.signal.zpk2sos(z, p, k)


def _second_order_poles(natural_frequency: float, damping: float) -> np.ndarray:
    """Roots of s² + 2ζω_n s + ω_n² [rad/s]."""
    return np.roots([1.0, 2.0 * damping * natural_frequency, natural_frequency**2])


@numba.njit(cache=True)
def _rate_limit(target: np.ndarray, max_step: float) -> np.ndarray:
    """Follow ``target`` (n, c) from zero with at most ``max_step`` change per sample, per column."""
    limited = np.empty_like(target)
    previous = np.zeros(target.shape[1])
    for row in range(target.shape[0]):
        for column in range(target.shape[1]):
            step = min(max(target[row, column] - previous[column], -max_step), max_step)
            previous[column] += step
            limited[row, column] = previous[column]
    return limited


def _check_inputs(specific_force, angular_velocity, fs: float) -> tuple[np.ndarray, np.ndarray, float]:
    force = np.asarray(specific_force, dtype=np.float64)
    omega = np.asarray(angular_velocity, dtype=np.float64)
    if force.ndim != 2 or force.shape[1] != 3 or force.shape[0] < 2:
        raise ValueError(f"specific_force: shape {force.shape}, expected (n_samples >= 2, 3) [m/s²]")
    if omega.shape != force.shape:
        raise ValueError(f"angular_velocity: shape {omega.shape}, expected specific_force's {force.shape} [rad/s]")
    for label, values in (("specific_force", force), ("angular_velocity", omega)):
        if not np.all(np.isfinite(values)):
            row = int(np.flatnonzero(~np.all(np.isfinite(values), axis=1))[0])
            raise ValueError(f"{label}: row {row} is not finite")
    fs = float(fs)
    if not (math.isfinite(fs) and fs > 0.0):
        raise ValueError(f"fs must be a finite sampling rate > 0 Hz, got {fs!r}")
    return force, omega, fs


def _run_washout(force: np.ndarray, omega: np.ndarray, fs: float, preset: SimulatorPreset, scale: float,
                 gravity: float) -> WashoutResult:
    settings, limits = preset.washout, preset.limits
    dynamic_force = force - np.array([0.0, 0.0, gravity])
    position, velocity, acceleration = (np.empty_like(force) for _ in range(3))
    for axis, dof in enumerate(TRANSLATIONAL_DOFS):
        channel = getattr(settings, dof)
        poles = np.append(_second_order_poles(channel.natural_frequency, channel.damping), -channel.break_frequency)
        scaled = scale * channel.scale * dynamic_force[:, axis]
        # Reid & Nahon 1985 §3: a = HP₃ k_t f; velocity and position by 1/s and 1/s² (trapezoidal under Tustin)
        for output, zeros in ((acceleration, [0.0] * 3), (velocity, [0.0] * 2), (position, [0.0])):
            output[:, axis] = scipy.signal.sosfilt(_bilinear_sos(zeros, poles, 1.0, fs), scaled)

    tilt_poles = _second_order_poles(settings.tilt.natural_frequency, settings.tilt.damping)
    tilt_sos = _bilinear_sos([], tilt_poles, settings.tilt.natural_frequency**2, fs)
    gains = np.array([settings.surge.scale, settings.sway.scale])
    sustained = scipy.signal.sosfilt(tilt_sos, scale * gains * dynamic_force[:, :2], axis=0)
    # Tilt matches the gravito-inertial direction (f_x, f_y, |g|): tan φ = f_y/g, tan θ = −f_x cos φ / g
    roll_target = np.arctan2(sustained[:, 1], gravity)
    pitch_target = -np.arctan(sustained[:, 0] * np.cos(roll_target) / gravity)
    tilt = _rate_limit(np.stack([roll_target, pitch_target], axis=1), limits.tilt_rate / fs)

    rotational_rate, rotational_angle = np.empty_like(omega), np.empty_like(omega)
    for axis, dof in enumerate(ROTATIONAL_DOFS):
        channel = getattr(settings, dof)
        poles = _second_order_poles(channel.natural_frequency, channel.damping)
        scaled = scale * channel.scale * omega[:, axis]
        rotational_rate[:, axis] = scipy.signal.sosfilt(_bilinear_sos([0.0, 0.0], poles, 1.0, fs), scaled)
        rotational_angle[:, axis] = scipy.signal.sosfilt(_bilinear_sos([0.0], poles, 1.0, fs), scaled)
    attitude = rotational_angle.copy()
    attitude[:, :2] += tilt
    attitude_rate = rotational_rate.copy()
    attitude_rate[:, :2] += np.gradient(tilt, 1.0 / fs, axis=0)
    attitude_acceleration = np.gradient(attitude_rate, 1.0 / fs, axis=0)

    roll, pitch, yaw = attitude.T
    world_from_platform = Rotation.from_euler("ZYX", np.stack([yaw, pitch, roll], axis=1))
    cue_force = world_from_platform.apply(acceleration + np.array([0.0, 0.0, gravity]), inverse=True)
    roll_rate, pitch_rate, yaw_rate = attitude_rate.T
    # body rates of intrinsic z-y-x Euler rates
    cue_omega = np.stack([
        roll_rate - yaw_rate * np.sin(pitch),
        pitch_rate * np.cos(roll) + yaw_rate * np.sin(roll) * np.cos(pitch),
        -pitch_rate * np.sin(roll) + yaw_rate * np.cos(roll) * np.cos(pitch),
    ], axis=1)

    checks = []
    signals = {"excursion": np.concatenate([position, attitude], axis=1),
               "velocity": np.concatenate([velocity, attitude_rate], axis=1),
               "acceleration": np.concatenate([acceleration, attitude_acceleration], axis=1)}
    for kind, values in signals.items():
        magnitude = np.abs(values)
        rows = np.argmax(magnitude, axis=0)
        for column, dof in enumerate(DOFS):
            checks.append(LimitCheck(dof=dof, kind=kind, peak=float(magnitude[rows[column], column]),
                                     time_s=rows[column] / fs, limit=float(getattr(getattr(limits, dof), kind))))
    return WashoutResult(fs_hz=fs, scale=scale, position=position, velocity=velocity, acceleration=acceleration,
                         attitude=attitude, attitude_rate=attitude_rate, attitude_acceleration=attitude_acceleration,
                         tilt=tilt, cue_specific_force=cue_force, cue_angular_velocity=cue_omega,
                         checks=tuple(checks))


def classical_washout(specific_force, angular_velocity, fs: float, preset: SimulatorPreset,
                      scale: float | Literal["auto"] = 1.0, gravity: float = GRAVITY) -> WashoutResult:
    """Platform motion for one drive by the classical washout (see the module docstring).

    Parameters
    ----------
    specific_force : array_like, shape (n_samples, 3)
        Occupant specific force f = a − g in the occupant frame (x forward, y left, z up), with gravity
        (level vehicle at rest: (0, 0, +|g|)) [m/s²].
    angular_velocity : array_like, shape (n_samples, 3)
        Occupant angular velocity (roll, pitch, yaw rates) [rad/s].
    fs : float
        Sampling rate [Hz].
    preset : SimulatorPreset
        Workspace limits and washout settings (:func:`load_simulator`).
    scale : float or "auto"
        Uniform factor on every channel gain; ``"auto"``: the largest factor ≤ 1 that keeps every limit,
        found by bisection to within :data:`SCALE_TOLERANCE`.
    gravity : float
        |g| [m/s²].

    Returns
    -------
    WashoutResult

    Raises
    ------
    WorkspaceLimitError
        A channel goes beyond its limit at the given (or, with ``"auto"``, at a vanishing) scale; the
        message names the worst channel, its time, value and limit.
    ValueError
        Inputs of the wrong shape, not finite, or a scale that is not positive.
    """
    force, omega, fs = _check_inputs(specific_force, angular_velocity, fs)
    if not gravity > 0.0:
        raise ValueError(f"gravity must be > 0 m/s², got {gravity!r}")
    if scale == "auto":
        return _largest_feasible(force, omega, fs, preset, gravity)
    if isinstance(scale, str) or not (math.isfinite(scale) and scale > 0.0):
        raise ValueError(f"scale must be 'auto' or a finite factor > 0, got {scale!r}")
    result = _run_washout(force, omega, fs, preset, float(scale), gravity)
    if result.violations:
        worst = result.violations[0]
        raise WorkspaceLimitError(
            f"simulator {preset.name!r} at scale {float(scale):g}: {worst.describe()} "
            f"({len(result.violations)} channel limit(s) exceeded); use scale 'auto' (--scale auto) "
            "for the largest scale that fits, or a smaller factor"
        )
    return result


def _largest_feasible(force: np.ndarray, omega: np.ndarray, fs: float, preset: SimulatorPreset,
                      gravity: float) -> WashoutResult:
    """Bisection on the uniform scale in (0, 1]: the largest feasible factor to within SCALE_TOLERANCE."""
    best = _run_washout(force, omega, fs, preset, 1.0, gravity)
    if not best.violations:
        return best
    feasible_scale, infeasible_scale, feasible = 0.0, 1.0, None
    while infeasible_scale - feasible_scale > SCALE_TOLERANCE:
        middle = 0.5 * (feasible_scale + infeasible_scale)
        trial = _run_washout(force, omega, fs, preset, middle, gravity)
        if trial.violations:
            infeasible_scale = middle
        else:
            feasible_scale, feasible = middle, trial
    if feasible is None:
        smallest = _run_washout(force, omega, fs, preset, infeasible_scale, gravity)
        raise WorkspaceLimitError(
            f"simulator {preset.name!r}: no scale above {SCALE_TOLERANCE:g} keeps the limits; at scale "
            f"{infeasible_scale:g}: {smallest.violations[0].describe()}"
        )
    return feasible
