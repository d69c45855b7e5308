"""The vehicle contract shared by the bus, the car and the environments.

A vehicle model is a parameter set plus pure functions of ``(state, inputs)`` behind the small
:class:`VehicleModel` protocol (DESIGN.md: composition over inheritance). Everything is batched:
every array has a leading axis of ``N`` vehicles.

Frames and signs: x forward, y left, z up (ISO 8855 vehicle axes); roll about x, pitch about y
(positive pitch lowers the front, a point ``x`` ahead of the CoG moves by ``-x * pitch``), yaw
about z. Wheel order: front-left, front-right, rear-left, rear-right (for two axles; a vehicle
with other axle counts keeps axle-major, left-before-right order). Axle order: front first.

Sequences: :meth:`VehicleModel.substeps` takes the same :class:`ChassisInputs` with an extra
time axis after the vehicle axis (``steer`` of shape ``(N, k)``, ``road_z`` of shape
``(N, k, n_wheels)``...) and returns :class:`ChassisOutputs` with the same extra axis.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Protocol, runtime_checkable

import numpy as np

# Trailing shape of each input field, after the (N,) or (N, k) leading axes; strings are
# resolved against the vehicle's n_axles / n_wheels.
_INPUT_TRAILING_SHAPES: dict[str, tuple[int | str, ...]] = {
    "steer": (),
    "axle_force_x": ("n_axles",),
    "road_z": ("n_wheels",),
    "road_zdot": ("n_wheels",),
    "ground_vy": (),
    "aero": (6,),
    "grade": (),
}


@dataclass(frozen=True)
class ChassisInputs:
    """Inputs to the chassis over one physics substep (held over the step), float64 arrays.

    Attributes
    ----------
    steer : (N,)
        Front road-wheel steer angle [rad], positive turns left.
    axle_force_x : (N, n_axles)
        Longitudinal tyre force summed over each axle [N], drive positive, brake negative
        (from the powertrain and brakes).
    road_z : (N, n_wheels)
        Vertical base displacement under each wheel [m] (road profile plus bridge deck).
    road_zdot : (N, n_wheels)
        Vertical base velocity under each wheel [m/s].
    ground_vy : (N,)
        Lateral velocity of the ground (bridge-deck sway) in the vehicle frame [m/s].
    aero : (N, 6)
        Wind loads Fx, Fy, Fz [N] and Mx, My, Mz [N m] about the sprung-body CoG in the vehicle
        frame (x forward, y left, z up), IN ADDITION to the still-air drag that the vehicle model
        applies itself (−½ ρ C_D A v_x²): a wind model passes its total aerodynamic loads minus
        that still-air drag in Fx, so zeros mean calm air.
    grade : (N,)
        Road grade, rise over run [-], positive uphill.
    """

    steer: np.ndarray
    axle_force_x: np.ndarray
    road_z: np.ndarray
    road_zdot: np.ndarray
    ground_vy: np.ndarray
    aero: np.ndarray
    grade: np.ndarray

    @classmethod
    def zeros(cls, n: int, n_axles: int, n_wheels: int, steps: int | None = None) -> ChassisInputs:
        """All-zero inputs for ``n`` vehicles; ``steps`` adds the time axis used by ``substeps``."""
        lead = (n,) if steps is None else (n, steps)
        sizes = {"n_axles": n_axles, "n_wheels": n_wheels}
        return cls(
            **{
                name: np.zeros(lead + tuple(sizes.get(dim, dim) for dim in trailing))
                for name, trailing in _INPUT_TRAILING_SHAPES.items()
            }
        )

    def check(self, n_axles: int, n_wheels: int, sequence: bool = False) -> tuple[int, ...]:
        """Validate every field's shape; return the leading shape ``(N,)`` or ``(N, k)``.

        Raises
        ------
        ValueError
            Naming the field, its shape and the expected one.
        """
        n_lead = 2 if sequence else 1
        try:  # the common case in a few attribute lookups: a fifth of the cost of np.shape, felt by single envs
            shapes = (self.steer.shape, self.axle_force_x.shape, self.road_z.shape, self.road_zdot.shape,
                      self.ground_vy.shape, self.aero.shape, self.grade.shape)
            lead = shapes[0]
            if len(lead) == n_lead and shapes == (lead, lead + (n_axles,), lead + (n_wheels,), lead + (n_wheels,),
                                                  lead, lead + (6,), lead):
                return lead
        except AttributeError:  # array-likes without a shape (nested lists): the general check below
            pass
        sizes = {"n_axles": n_axles, "n_wheels": n_wheels}
        lead = np.shape(self.steer)[:n_lead]
        for name, trailing in _INPUT_TRAILING_SHAPES.items():
            expected = lead + tuple(sizes.get(dim, dim) for dim in trailing)
            actual = np.shape(getattr(self, name))
            if actual != expected or len(lead) != n_lead:
                layout = "(N, k" if sequence else "(N"
                raise ValueError(
                    f"ChassisInputs.{name}: shape {actual}, expected {expected} "
                    f"(leading axes {layout}), trailing {trailing} with n_axles={n_axles}, n_wheels={n_wheels})"
                )
        return lead


@dataclass(frozen=True)
class ChassisOutputs:
    """Chassis quantities after one physics substep, float64 arrays with a leading axis N.

    Attributes
    ----------
    speed : (N,)
        Longitudinal speed v_x [m/s].
    lateral_velocity : (N,)
        Lateral velocity v_y of the vehicle frame [m/s].
    yaw_rate : (N,)
        Yaw rate ω_z [rad/s].
    accel_cog : (N, 3)
        Translational acceleration of the sprung-body CoG in the body frame, gravity NOT
        included [m/s²] (includes the centripetal term v_x ω_z in y).
    angular_velocity : (N, 3)
        Roll, pitch, yaw rates of the sprung body [rad/s].
    angular_acceleration : (N, 3)
        Roll, pitch, yaw angular accelerations of the sprung body [rad/s²].
    roll, pitch : (N,)
        Sprung-body angles [rad] (for the gravity tilt at occupant points).
    seat_heave : (N, n_seats)
        Occupant-mass heave relative to its seat base [m]; shape (N, 0) without sprung seats.
    seat_heave_accel : (N, n_seats)
        Absolute vertical acceleration of the occupant mass minus that of the body at the seat
        base [m/s²]; shape (N, 0) without sprung seats.
    wheel_loads : (N, n_wheels)
        Tyre vertical loads [N]; a value ≤ 0 means the wheel has lifted off.
    slip_angles : (N, n_axles)
        Tyre slip angle per axle [rad].
    """

    speed: np.ndarray
    lateral_velocity: np.ndarray
    yaw_rate: np.ndarray
    accel_cog: np.ndarray
    angular_velocity: np.ndarray
    angular_acceleration: np.ndarray
    roll: np.ndarray
    pitch: np.ndarray
    seat_heave: np.ndarray
    seat_heave_accel: np.ndarray
    wheel_loads: np.ndarray
    slip_angles: np.ndarray

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """Names of the output fields, in declaration order."""
        return tuple(field.name for field in fields(cls))


@runtime_checkable
class VehicleModel(Protocol):
    """What an environment needs from a vehicle (bus, car).

    Attributes
    ----------
    n_wheels, n_axles : int
        Counts; wheel order front-left, front-right, rear-left, rear-right.
    axle_x : np.ndarray, (n_axles,)
        Longitudinal axle positions from the CoG [m], positive forward.
    track_width : np.ndarray, (n_axles,)
        Track width per axle [m].
    seat_positions : np.ndarray, (n_seats, 3)
        Seat-base points from the sprung-body CoG in the body frame [m].
    mass : float
        Total vehicle mass [kg].
    state_names : tuple of str
        Name of each column of the state array.
    """

    n_wheels: int
    n_axles: int
    axle_x: np.ndarray
    track_width: np.ndarray
    seat_positions: np.ndarray
    mass: float
    state_names: tuple[str, ...]

    def initial_state(self, n: int, speed: float | np.ndarray) -> np.ndarray:
        """State (N, n_states) at static equilibrium, running straight at ``speed`` [m/s]."""
        ...

    def substep(self, state: np.ndarray, inputs: ChassisInputs, dt: float) -> tuple[np.ndarray, ChassisOutputs]:
        """Advance every vehicle by ``dt`` [s]; a pure function of (state, inputs, parameters)."""
        ...

    def substeps(
        self, state: np.ndarray, inputs: ChassisInputs, dt: float, n: int
    ) -> tuple[np.ndarray, ChassisOutputs]:
        """Run ``n`` substeps in one call; inputs and outputs carry a time axis ``(N, n, ...)``."""
        ...
