"""Quasi-steady aerodynamic loads on a road vehicle from the relative wind (spec excitation.md, Wind).

Coefficient tables are data (``configs/aero/<name>.yaml``): C_d, C_s, C_l, C_R, C_P, C_Y against the yaw
angle β_w from 0° to 90°, continued to ±180° by symmetry:

* mirror in β_w (left/right): C_d, C_l, C_P are even, C_s, C_R, C_Y odd;
* fore–aft mirror for |β_w| > 90° (relative flow from behind), with β' = 180° − |β_w|: C_d, C_P, C_Y change
  sign, C_s, C_l, C_R keep it. This treats the body as fore–aft symmetric, an estimate for a coach.

Continuity of the continuation requires C_s, C_R, C_Y = 0 at 0° and C_d, C_P, C_Y = 0 at 90°; the loader
checks it.

Loads (the bus report's eq. 64–69 as written in excitation.md), q = ½ ρ V_rel², A the reference (frontal)
area, L the reference length (wheelbase), l_f the front-axle-to-CoG distance, h_CoG the CoG height and
Δh the CoG's height above the roll axis:

    F_x = q A C_d                       drag, positive rearward (it opposes forward motion at β_w = 0)
    F_y = q A C_s                       side force, positive to the left (+y) for β_w > 0
    F_z = q A C_l                       lift, positive up
    M_roll  = −q A L (C_R + (h_CoG − Δh)/L · C_s)
    M_pitch = −q A L (C_P + (l_f − L/2)/L · C_l − h_CoG/L · C_d)
    M_yaw   =  q A L (C_Y − (l_f − L/2)/L · C_s)

The moments carry the report's signs unchanged, so that they enter the report's equations of motion
(spec bus13dof.md) as they stand: the force terms transfer the coefficients' reference point (mid-wheelbase,
ground level for pitch; the roll axis at h_CoG − Δh for roll) to the CoG.
"""

from __future__ import annotations

import os

import numba
import numpy as np
from kinetosis.envs.config import FrozenModel, load_yaml, resolve_config, tagged
from pydantic import model_validator

COEFFICIENTS = ("drag", "side", "lift", "roll", "pitch", "yaw")
"""Coefficient names, the order of the last axis of :func:`interpolate_coefficients`."""

LOADS = ("force_x", "force_y", "force_z", "moment_roll", "moment_pitch", "moment_yaw")
"""Load names, the order of the last axis of :func:`aero_loads` (N, N, N, N m, N m, N m)."""

_ODD_IN_YAW = np.array([False, True, False, True, False, True])  # C_s, C_R, C_Y change sign with β_w
_ODD_FORE_AFT = np.array([True, False, False, False, True, True])  # C_d, C_P, C_Y change sign front/back


class AeroCoefficients(FrozenModel):
    """Aerodynamic coefficients of one vehicle shape against yaw angle, 0–90° (dimensionless).

    Attributes
    ----------
    name, description : str
    reference : str
        What A and L mean for these coefficients (e.g. frontal area and wheelbase).
    yaw_angle_deg : list of float
        β_w grid, degrees, strictly increasing from 0 to 90.
    drag, side, lift, roll, pitch, yaw : list of float
        C_d, C_s, C_l, C_R, C_P, C_Y at the grid points.
    """

    name: str
    description: str
    reference: str
    yaw_angle_deg: tagged(list[float])
    drag: tagged(list[float])
    side: tagged(list[float])
    lift: tagged(list[float])
    roll: tagged(list[float])
    pitch: tagged(list[float])
    yaw: tagged(list[float])

    @model_validator(mode="after")
    def _consistent_table(self) -> AeroCoefficients:
        grid = np.asarray(self.yaw_angle_deg)
        if grid.size < 2 or grid[0] != 0.0 or grid[-1] != 90.0 or np.any(np.diff(grid) <= 0):
            raise ValueError("yaw_angle_deg must increase strictly from 0 to 90 degrees (at least two points)")
        for name in COEFFICIENTS:
            if len(getattr(self, name)) != grid.size:
                raise ValueError(f"{name} has {len(getattr(self, name))} values, yaw_angle_deg has {grid.size}")
        table = self.table
        for index in np.flatnonzero(_ODD_IN_YAW):
            if table[0, index] != 0.0:
                raise ValueError(f"{COEFFICIENTS[index]} must be 0 at 0 degrees (it is odd in the yaw angle)")
        for index in np.flatnonzero(_ODD_FORE_AFT):
            if table[-1, index] != 0.0:
                raise ValueError(f"{COEFFICIENTS[index]} must be 0 at 90 degrees (it changes sign front to back)")
        return self

    @property
    def table(self) -> np.ndarray:
        """The coefficients at the grid points, shape (n_points, 6), columns :data:`COEFFICIENTS`."""
        return np.column_stack([getattr(self, name) for name in COEFFICIENTS])


def load_aero(name_or_path: str | os.PathLike) -> AeroCoefficients:
    """Load shipped coefficients (``coach``, ``car``) or any aero YAML file (errors name file and field)."""
    return load_yaml(resolve_config(name_or_path, "aero"), AeroCoefficients)


def interpolate_coefficients(coefficients: AeroCoefficients, yaw_angle: np.ndarray) -> np.ndarray:
    """C_d, C_s, C_l, C_R, C_P, C_Y at yaw angles β_w (rad, any real), linear in the table, shape (*β.shape, 6)."""
    yaw_deg = np.rad2deg(np.asarray(yaw_angle, dtype=float))
    turned = 180.0 - yaw_deg
    # wrapped to [−180, 180] by floor (as the compiled pass, which thus needs no libm fmod call)
    wrapped = 180.0 - (turned - 360.0 * np.floor(turned / 360.0))
    magnitude = np.abs(wrapped)
    from_behind = magnitude > 90.0
    folded = np.where(from_behind, 180.0 - magnitude, magnitude)
    grid = np.asarray(coefficients.yaw_angle_deg)
    upper = np.clip(np.searchsorted(grid, folded, side="right"), 1, grid.size - 1)
    weight = ((folded - grid[upper - 1]) / (grid[upper] - grid[upper - 1]))[..., None]
    table = coefficients.table
    values = (1.0 - weight) * table[upper - 1] + weight * table[upper]
    sign = np.where(_ODD_IN_YAW & (wrapped < 0.0)[..., None], -1.0, 1.0)
    sign = sign * np.where(_ODD_FORE_AFT & from_behind[..., None], -1.0, 1.0)
    return sign * values


def aero_loads(
    coefficients: np.ndarray,
    relative_speed: np.ndarray,
    air_density: float,
    frontal_area: float,
    wheelbase: float,
    cog_to_front_axle: float,
    cog_height: float,
    cog_above_roll_axis: float,
) -> np.ndarray:
    """Aerodynamic forces and moments about the CoG, shape (..., 6), order :data:`LOADS` (N and N m).

    Parameters
    ----------
    coefficients : ndarray, shape (..., 6)
        From :func:`interpolate_coefficients`.
    relative_speed : ndarray, shape (...)
        V_rel, m/s.
    air_density : float
        ρ, kg/m³.
    frontal_area : float
        Reference area A, m².
    wheelbase : float
        Reference length L, m.
    cog_to_front_axle : float
        l_f, m.
    cog_height : float
        h_CoG above the ground, m.
    cog_above_roll_axis : float
        Δh (the bus report's Δh_RC2CoG), m.
    """
    for name, value in (
        ("air_density", air_density),
        ("frontal_area", frontal_area),
        ("wheelbase", wheelbase),
        ("cog_height", cog_height),
    ):
        if not np.all(np.asarray(value) > 0):
            raise ValueError(f"{name} must be > 0, got {value}")
    c_d, c_s, c_l, c_roll, c_pitch, c_yaw = np.moveaxis(np.asarray(coefficients, dtype=float), -1, 0)
    force_scale = 0.5 * air_density * np.asarray(relative_speed, dtype=float) ** 2 * frontal_area  # q A
    moment_scale = force_scale * wheelbase  # q A L
    offset = (cog_to_front_axle - 0.5 * wheelbase) / wheelbase
    return np.stack(
        [
            force_scale * c_d,  # bus report eq. 64-66: F = ½ρV²A C
            force_scale * c_s,
            force_scale * c_l,
            -moment_scale * (c_roll + (cog_height - cog_above_roll_axis) / wheelbase * c_s),  # eq. 67
            -moment_scale * (c_pitch + offset * c_l - cog_height / wheelbase * c_d),  # eq. 68
            moment_scale * (c_yaw - offset * c_s),  # eq. 69
        ],
        axis=-1,
    )


def relative_wind_loads(
    coefficients: AeroCoefficients,
    yaw_angle: np.ndarray,
    relative_speed: np.ndarray,
    air_density: float,
    frontal_area: float,
    wheelbase: float,
    cog_to_front_axle: float,
    cog_height: float,
    cog_above_roll_axis: float,
) -> np.ndarray:
    """:func:`interpolate_coefficients` then :func:`aero_loads` in one compiled pass, the same bits; shape (..., 6).

    Parameters are those of the two functions (``yaw_angle`` β_w [rad] and ``relative_speed`` V_rel [m/s] of
    one shape); the step calls this with the table arrays cached (:func:`compiled_table`).
    """
    grid, table = compiled_table(coefficients)
    return relative_wind_loads_from_table(grid, table, yaw_angle, relative_speed, air_density, frontal_area,
                                          wheelbase, cog_to_front_axle, cog_height, cog_above_roll_axis)


def compiled_table(coefficients: AeroCoefficients) -> tuple[np.ndarray, np.ndarray]:
    """The yaw grid [deg], shape (n_points,), and the coefficient table, (n_points, 6), as contiguous arrays."""
    return (np.ascontiguousarray(coefficients.yaw_angle_deg, dtype=float),
            np.ascontiguousarray(coefficients.table, dtype=float))


def relative_wind_loads_from_table(grid, table, yaw_angle, relative_speed, air_density, frontal_area, wheelbase,
                                   cog_to_front_axle, cog_height, cog_above_roll_axis) -> np.ndarray:
    """:func:`relative_wind_loads` on the arrays of :func:`compiled_table` (checks the geometry like aero_loads)."""
    for name, value in (("air_density", air_density), ("frontal_area", frontal_area), ("wheelbase", wheelbase),
                        ("cog_height", cog_height)):
        if not value > 0:
            raise ValueError(f"{name} must be > 0, got {value}")
    yaw_angle = np.asarray(yaw_angle, dtype=float)
    relative_speed = np.asarray(relative_speed, dtype=float)
    if yaw_angle.shape != relative_speed.shape:
        raise ValueError(f"yaw_angle {yaw_angle.shape} and relative_speed {relative_speed.shape} must have one shape")
    loads = np.empty(yaw_angle.shape + (len(LOADS),))
    _loads_kernel(grid, table, yaw_angle.reshape(-1), relative_speed.reshape(-1), float(air_density),
                  float(frontal_area), float(wheelbase), float(cog_to_front_axle), float(cog_height),
                  float(cog_above_roll_axis), loads.reshape(-1, len(LOADS)))
    return loads


@numba.njit(cache=True, fastmath=False)
def _loads_kernel(grid, table, yaw_angle, relative_speed, air_density, frontal_area, wheelbase, cog_to_front_axle,
                  cog_height, cog_above_roll_axis, out):
    """Per sample: interpolate_coefficients' folding and table lookup, then aero_loads' eq. 64-69, same order."""
    last = grid.shape[0] - 1
    offset = (cog_to_front_axle - 0.5 * wheelbase) / wheelbase
    roll_arm = (cog_height - cog_above_roll_axis) / wheelbase
    pitch_arm = cog_height / wheelbase
    half_density = 0.5 * air_density
    c = np.empty(6)
    for p in range(yaw_angle.shape[0]):
        yaw_deg = np.rad2deg(yaw_angle[p])
        turned = 180.0 - yaw_deg
        wrapped = 180.0 - (turned - 360.0 * np.floor(turned / 360.0))  # [−180, 180], as interpolate_coefficients
        magnitude = abs(wrapped)
        from_behind = magnitude > 90.0
        folded = 180.0 - magnitude if from_behind else magnitude
        upper = 0  # np.searchsorted(grid, folded, side="right"), clipped to [1, last]
        while upper <= last and grid[upper] <= folded:
            upper += 1
        upper = min(max(upper, 1), last)
        weight = (folded - grid[upper - 1]) / (grid[upper] - grid[upper - 1])
        for index in range(6):
            value = (1.0 - weight) * table[upper - 1, index] + weight * table[upper, index]
            odd_in_yaw = index == 1 or index == 3 or index == 5  # C_s, C_R, C_Y
            odd_fore_aft = index == 0 or index == 4 or index == 5  # C_d, C_P, C_Y
            if odd_in_yaw and wrapped < 0.0:
                value = -value
            if odd_fore_aft and from_behind:
                value = -value
            c[index] = value
        speed = relative_speed[p]
        force_scale = half_density * (speed * speed) * frontal_area  # q A
        moment_scale = force_scale * wheelbase  # q A L
        out[p, 0] = force_scale * c[0]  # bus report eq. 64-66: F = ½ρV²A C
        out[p, 1] = force_scale * c[1]
        out[p, 2] = force_scale * c[2]
        out[p, 3] = -moment_scale * (c[3] + roll_arm * c[1])  # eq. 67
        out[p, 4] = -moment_scale * (c[4] + offset * c[2] - pitch_arm * c[0])  # eq. 68
        out[p, 5] = moment_scale * (c[5] - offset * c[1])  # eq. 69
