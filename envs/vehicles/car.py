"""Passenger-car ride-and-handling model, batched over N vehicles (spec ``car_and_powertrain.md``, car scope).

Two coupled parts, advanced together in one substep of ``dt`` seconds:

* **Handling** — a single-track (bicycle) model in the body frame with states v_x, v_y, ω_z:

      m (v̇_x − v_y ω_z) = F_xf cos δ − F_yf sin δ + F_xr − ½ ρ C_D A v_x² − F_roll − m g sin γ + F_aero,x
      m (v̇_y + v_x ω_z) = F_xf sin δ + F_yf cos δ + F_yr + F_aero,y
      I_z ω̇_z           = l_f (F_xf sin δ + F_yf cos δ) − l_r F_yr + M_aero,z

  (Jacobson et al., Chalmers *Vehicle Dynamics Compendium*, single-track model; γ the grade angle,
  F_roll = c_rr Σ F_z tanh(v_x / 0.1 m/s) the rolling resistance; the contract's aero input is the
  wind's load beyond this still-air drag).
  Each axle's lateral force is the sum of two brush tyres (:mod:`.tyres`) at the axle slip angle
  but at their own wheel loads, so lateral load transfer reduces the axle's grip as it saturates.
  Cornering stiffness is proportional to load, C_α = c_α F_z with c_α per axle (CommonRoad's convention,
  ``vehicle_dynamics_st.py``: C_α = μ C_S F_z). Longitudinal force per axle comes from the
  powertrain and brakes, shared equally by the two wheels and limited to ±0.99 μ F_z each (braking
  force is cut to what just stops the car, so brakes hold a standing car and never reverse it); the
  lateral friction left to a wheel follows the friction ellipse, μ_y = μ √(1 − (F_x / μ F_z)²).
  v_y and ω_z are integrated linearly implicitly (backward Euler with the linear-tyre Jacobian,
  stable at any speed), v_x explicitly and never below zero (the car does not reverse). Below
  ``low_speed`` the slip angle uses ``low_speed`` as its denominator, so a standing car has no
  spurious yaw; the wheels' lateral velocity is taken relative to the ground (deck sway).

* **Ride** — the sprung body's heave, roll and pitch on four corner suspensions with four
  unsprung masses (7 vertical DOF), assembled from an element list with :mod:`.multibody`
  (suspension spring-dampers, anti-roll bars as rotational springs, tyre radial springs to the
  road under each wheel) and advanced with the exact zero-order-hold discretisation of
  :mod:`.discretise`. Ride states are deviations from static equilibrium. The body is excited by
  the road and by the handling part through the inertial loads at the CoG:

      roll moment   M_x = (h_s − h_rc)(m_s a_y − F_aero,y) + M_aero,x      (about the roll axis)
      pitch moment  M_y = h_s (F_aero,x − m_s (a_x + g sin γ)) + M_aero,y  (pitch centre at the ground)
      heave force   F_z = F_aero,z

  and gravity's destabilising moments m_s g (h_s − h_rc) φ and m_s g h_s θ enter the stiffness.

**Load transfer and how the parts couple.** A wheel's vertical load is

    F_z = F_z,static + ΔF_z,geometric(a_x, a_y) + k_t (z_road − z_wheel)

The last term, the dynamic tyre force of the ride model, carries the elastic load transfer (the
roll and pitch moments above reach the ground through the springs) and the road excitation. The
geometric term is the part that does not pass through the springs: the lateral link force at
the roll-centre height, (m_s a_y − F_aero,y) share_i h_rc,i / t_i, and the unsprung masses'
inertia, m_u,i a_y r_w / t_i laterally and m_u (a_x + g sin γ) r_w / L longitudinally. In steady
state the two add up to the textbook totals m a_y h_cg / t and m a_x h_cg / L (plus the weight shift
of the rolled or pitched body; tests check both moment balances). The geometric term
uses the accelerations of the previous substep (carried in the state), which breaks the
algebraic loop loads → tyre forces → accelerations at the cost of a one-substep (5 ms) lag.

A wheel whose load falls to zero or below has lifted off and its tyre carries no force; the ride
model itself stays linear (the tyre spring is not released), so lift-off is reported, not simulated.

Frames and signs follow :mod:`.protocol`. The state array is (N, 19), columns :data:`STATE_NAMES`;
the outputs describe the end of the substep.
``CarModel.substep`` / ``substeps`` run one numba-compiled kernel (blocks of 16 cars, each block
through all substeps, with the innermost loops over the cars of the block so that they run as SIMD
lanes), ``reference_substep`` / ``reference_substeps`` the same equations in batched numpy; tests
show that they agree, and that a car's results are the same bits wherever it sits in a batch of any size.
"""

from __future__ import annotations

import dataclasses
from functools import cached_property
from pathlib import Path
from typing import Annotated

import numpy as np
from kinetosis.envs.config import FrozenModel, load_yaml, resolve_config, tagged
from kinetosis.envs.vehicles.discretise import discretise_zoh
from kinetosis.envs.vehicles.multibody import Body, Element, LinearSystem, assemble
from kinetosis.envs.vehicles.protocol import ChassisInputs, ChassisOutputs
from kinetosis.envs.vehicles.tyres import brush_lateral_force, brush_lateral_force_select
from numba import njit
from pydantic import Field, PositiveFloat, model_validator

GRAVITY = 9.81
"""Gravitational acceleration [m/s²]."""

NonNegativeFloat = Annotated[float, Field(ge=0.0)]
Coefficient = Annotated[float, Field(gt=0.0, le=2.0)]

WHEEL_NAMES = ("fl", "fr", "rl", "rr")
RIDE_COORDINATES = ("body.heave", "body.roll", "body.pitch") + tuple(f"wheel_{w}.heave" for w in WHEEL_NAMES)
STATE_NAMES = (
    "v_x",  # v_x [m/s]
    "v_y",  # v_y [m/s], inertial, body frame
    "yaw_rate",  # ω_z [rad/s]
    "accel_x_last",  # a_x of the last substep [m/s²], for the geometric load transfer
    "accel_y_last",  # a_y of the last substep [m/s²]
    *(f"{name}.displacement" for name in RIDE_COORDINATES),  # from static equilibrium [m or rad]
    *(f"{name}.velocity" for name in RIDE_COORDINATES),
)
N_STATES = len(STATE_NAMES)
_RIDE = 5  # first ride column
_N_RIDE_INPUTS = 11  # road z (4), road ż (4), body heave force, roll moment, pitch moment

# Index of each scalar in the packed parameter vector handed to the kernel.
(P_MASS, P_SPRUNG, P_UNSPRUNG_F, P_UNSPRUNG_R, P_LF, P_LR, P_HS, P_HRC_F, P_HRC_R, P_HRC, P_RW, P_IZ, P_TF, P_TR,
 P_KT, P_CA_FRONT, P_CA_REAR, P_MU, P_CRR, P_DRAG, P_LOW_SPEED) = range(21)
_N_PARAMS = 21
_N_OUTPUT_COLUMNS = 20  # speed, v_y, ω_z, accel_cog (3), angular velocity (3) and acceleration (3), roll, pitch,
_OUT_LOADS = 14  # wheel loads (4) from this column, then slip angles (2)
_INPUT_FIELDS = tuple(field.name for field in dataclasses.fields(ChassisInputs))  # kernel argument order


class SeatPosition(FrozenModel):
    """A seat-base point from the sprung-body CoG, body frame (x forward, y left, z up) [m]."""

    x: float
    y: float
    z: float


class CarParams(FrozenModel):
    """Parameters of one car (``configs/vehicles/car_*.yaml``); springs and dampers per wheel, unsprung per axle."""

    name: str
    description: str
    sprung_mass: tagged(PositiveFloat)  # m_s [kg]
    unsprung_mass_front_axle: tagged(PositiveFloat)  # both front wheels [kg]
    unsprung_mass_rear_axle: tagged(PositiveFloat)  # [kg]
    cog_to_front_axle: tagged(PositiveFloat)  # l_f [m]
    cog_to_rear_axle: tagged(PositiveFloat)  # l_r [m]
    sprung_cog_height: tagged(PositiveFloat)  # h_s above ground [m]
    roll_centre_height_front: tagged(NonNegativeFloat)  # [m]
    roll_centre_height_rear: tagged(NonNegativeFloat)  # [m]
    wheel_radius: tagged(PositiveFloat)  # r_w, also the unsprung CoG height [m]
    roll_inertia: tagged(PositiveFloat)  # I_x of the sprung body [kg m²]
    pitch_inertia: tagged(PositiveFloat)  # I_y of the sprung body [kg m²]
    yaw_inertia: tagged(PositiveFloat)  # I_z of the whole car [kg m²]
    track_front: tagged(PositiveFloat)  # [m]
    track_rear: tagged(PositiveFloat)  # [m]
    spring_rate_front: tagged(PositiveFloat)  # wheel rate per wheel [N/m]
    spring_rate_rear: tagged(PositiveFloat)  # [N/m]
    damping_front: tagged(NonNegativeFloat)  # per wheel [N s/m]
    damping_rear: tagged(NonNegativeFloat)  # [N s/m]
    anti_roll_stiffness_front: tagged(NonNegativeFloat)  # per axle [N m/rad]
    anti_roll_stiffness_rear: tagged(NonNegativeFloat)  # [N m/rad]
    tyre_radial_stiffness: tagged(PositiveFloat)  # per tyre [N/m]
    cornering_stiffness_per_load_front: tagged(PositiveFloat)  # c_α = C_α / F_z per tyre [1/rad]
    cornering_stiffness_per_load_rear: tagged(PositiveFloat)  # [1/rad]
    friction_coefficient: tagged(Coefficient)  # peak μ [-]
    rolling_resistance_coefficient: tagged(Annotated[float, Field(ge=0.0, le=0.1)])  # c_rr [-]
    drag_coefficient: tagged(Annotated[float, Field(gt=0.0, le=2.0)])  # C_D [-]
    frontal_area: tagged(PositiveFloat)  # A [m²]
    seats: tuple[SeatPosition, ...] = ()

    @model_validator(mode="after")
    def _roll_centres_below_cog(self) -> CarParams:
        for axle in ("front", "rear"):
            height = getattr(self, f"roll_centre_height_{axle}")
            if height >= self.sprung_cog_height:
                raise ValueError(
                    f"roll_centre_height_{axle} = {height} m must lie below sprung_cog_height = "
                    f"{self.sprung_cog_height} m"
                )
        return self

    @property
    def wheelbase(self) -> float:
        """L = l_f + l_r [m]."""
        return self.cog_to_front_axle + self.cog_to_rear_axle

    @property
    def unsprung_mass(self) -> float:
        """Both axles [kg]."""
        return self.unsprung_mass_front_axle + self.unsprung_mass_rear_axle

    @property
    def mass(self) -> float:
        """Total mass m = m_s + m_u,f + m_u,r [kg]."""
        return self.sprung_mass + self.unsprung_mass

    @property
    def roll_axis_height(self) -> float:
        """Roll-axis height below the CoG, interpolated between the axles' roll centres [m]."""
        return (self.roll_centre_height_front * self.cog_to_rear_axle
                + self.roll_centre_height_rear * self.cog_to_front_axle) / self.wheelbase

    @property
    def static_wheel_loads(self) -> np.ndarray:
        """Static tyre loads (4,) fl, fr, rl, rr [N]: the sprung weight split by l_r/L, l_f/L, plus unsprung."""
        front = 0.5 * (self.sprung_mass * self.cog_to_rear_axle / self.wheelbase + self.unsprung_mass_front_axle)
        rear = 0.5 * (self.sprung_mass * self.cog_to_front_axle / self.wheelbase + self.unsprung_mass_rear_axle)
        return GRAVITY * np.array([front, front, rear, rear])


def load_car_params(name_or_path: str | Path) -> CarParams:
    """Load a shipped car (``"saloon"``, ``"suv"``, ``"pod"``, ``"commonroad_bmw_320i"``...) or a YAML file."""
    candidate = Path(name_or_path)
    if not candidate.is_file() and not str(name_or_path).startswith("car_"):
        name_or_path = f"car_{name_or_path}"
    return load_yaml(resolve_config(name_or_path, "vehicles"), CarParams)


def ride_system(params: CarParams) -> LinearSystem:
    """The 7-DOF ride model M q̈ + C q̇ + K q = K_u z_road + C_u ż_road + Q, assembled from elements.

    Coordinates :data:`RIDE_COORDINATES`; inputs ``road_fl`` ... ``road_rr``. K includes gravity's
    destabilising roll and pitch terms −m_s g (h_s − h_rc) and −m_s g h_s.
    """
    p = params
    half_front, half_rear = 0.5 * p.track_front, 0.5 * p.track_rear
    wheel_x = (p.cog_to_front_axle, p.cog_to_front_axle, -p.cog_to_rear_axle, -p.cog_to_rear_axle)
    wheel_y = (half_front, -half_front, half_rear, -half_rear)
    spring = (p.spring_rate_front, p.spring_rate_front, p.spring_rate_rear, p.spring_rate_rear)
    damper = (p.damping_front, p.damping_front, p.damping_rear, p.damping_rear)
    unsprung = (p.unsprung_mass_front_axle / 2,) * 2 + (p.unsprung_mass_rear_axle / 2,) * 2
    body = Body("body", p.sprung_mass, p.roll_inertia, p.pitch_inertia, ("heave", "roll", "pitch"))
    wheels = [Body(f"wheel_{w}", m) for w, m in zip(WHEEL_NAMES, unsprung, strict=True)]
    elements = []
    for i, wheel in enumerate(wheels):
        hub = wheel.point()
        elements.append(Element(f"suspension_{WHEEL_NAMES[i]}", body.point(wheel_x[i], wheel_y[i]),
                                spring[i], damper[i], lower=hub))
        elements.append(Element(f"tyre_{WHEEL_NAMES[i]}", hub, p.tyre_radial_stiffness,
                                base_input=f"road_{WHEEL_NAMES[i]}"))
    # Anti-roll bar: torsion ½ K (φ − (z_left − z_right)/t)², body roll relative to the axle's roll.
    for axle, (left, right, track, stiffness) in {
        "front": (wheels[0], wheels[1], p.track_front, p.anti_roll_stiffness_front),
        "rear": (wheels[2], wheels[3], p.track_rear, p.anti_roll_stiffness_rear),
    }.items():
        if stiffness > 0:
            row = {**body.angle("roll"), left.coordinate("heave"): -1.0 / track, right.coordinate("heave"): 1.0 / track}
            elements.append(Element(f"anti_roll_bar_{axle}", row, stiffness))
    system = assemble([body, *wheels], elements, inputs=tuple(f"road_{w}" for w in WHEEL_NAMES))
    stiffness = system.stiffness.copy()
    stiffness[1, 1] -= p.sprung_mass * GRAVITY * (p.sprung_cog_height - p.roll_axis_height)  # gravity, rolled body
    stiffness[2, 2] -= p.sprung_mass * GRAVITY * p.sprung_cog_height  # gravity, pitched body
    return dataclasses.replace(system, stiffness=stiffness)


@dataclasses.dataclass(frozen=True)
class _RideMatrices:
    """Discrete and continuous ride matrices for one dt; inputs w = [z_road (4), ż_road (4), F_z, M_x, M_y]."""

    transition: np.ndarray  # Φ (14, 14)
    input_gain: np.ndarray  # Γ (14, 11)
    accel_state: np.ndarray  # rows of A for q̈ (7, 14)
    accel_input: np.ndarray  # rows of B for q̈ (7, 11)

    @cached_property
    def packed(self) -> np.ndarray:
        """[[Φ, Γ], [heave, roll, pitch rows of A, B]] (17, 25), C-contiguous, for the kernel."""
        top = np.hstack([self.transition, self.input_gain])
        bottom = np.hstack([self.accel_state[:3], self.accel_input[:3]])
        return np.ascontiguousarray(np.vstack([top, bottom]))


class CarModel:
    """A car behind the :class:`~kinetosis.envs.vehicles.protocol.VehicleModel` contract.

    Parameters
    ----------
    params : CarParams
        The car (see :func:`load_car_params`).
    low_speed : float
        Speed below which the slip-angle denominator is held at this value [m/s], > 0.
    air_density : float
        ρ for the still-air drag −½ ρ C_D A v_x² [kg/m³] (ISA sea level by default).
    """

    n_wheels = 4
    n_axles = 2
    state_names = STATE_NAMES

    def __init__(self, params: CarParams, low_speed: float = 1.0, air_density: float = 1.225):
        if not low_speed > 0:
            raise ValueError(f"low_speed must be > 0 m/s, got {low_speed}")
        if not air_density > 0:
            raise ValueError(f"air_density must be > 0 kg/m³, got {air_density}")
        self.params = params
        self.low_speed = float(low_speed)
        self.air_density = float(air_density)
        self.axle_x = np.array([params.cog_to_front_axle, -params.cog_to_rear_axle])
        self.track_width = np.array([params.track_front, params.track_rear])
        self.seat_positions = np.array([[s.x, s.y, s.z] for s in params.seats], dtype=float).reshape(-1, 3)
        self.mass = params.mass
        self.ride = ride_system(params)
        self._ride_cache: dict[float, _RideMatrices] = {}
        self._static_wheel_loads = params.static_wheel_loads

    @classmethod
    def from_config(cls, name_or_path: str | Path = "saloon", **options) -> CarModel:
        """A car from a shipped config name (``"saloon"``, ``"suv"``, ``"pod"``...) or a YAML path."""
        return cls(load_car_params(name_or_path), **options)

    @property
    def n_states(self) -> int:
        """Columns of the state array."""
        return N_STATES

    @property
    def static_wheel_loads(self) -> np.ndarray:
        """Tyre loads at rest on level ground, (4,) [N], wheel order FL, FR, RL, RR."""
        return self._static_wheel_loads.copy()

    @property
    def resistance_parameters(self) -> tuple[float, float]:
        """(½ ρ C_D A [kg/m], rolling coefficient c_rr [-]) of the still-air resistances the model applies."""
        p = self.params
        return 0.5 * self.air_density * p.drag_coefficient * p.frontal_area, p.rolling_resistance_coefficient

    @property
    def aero_geometry(self) -> tuple[float, float, float, float, float]:
        """Reference geometry for ``world.aero.aero_loads``: frontal area [m²], wheelbase, l_f, h_CoG, Δh [m]."""
        p = self.params
        return (p.frontal_area, p.wheelbase, p.cog_to_front_axle, p.sprung_cog_height,
                p.sprung_cog_height - p.roll_axis_height)

    @cached_property
    def packed_params(self) -> np.ndarray:
        """Scalars for the kernel, indexed by the ``P_*`` constants."""
        p = self.params
        packed = np.zeros(_N_PARAMS)
        packed[[P_MASS, P_SPRUNG, P_UNSPRUNG_F, P_UNSPRUNG_R, P_LF, P_LR, P_HS, P_HRC_F, P_HRC_R, P_HRC, P_RW, P_IZ,
                P_TF, P_TR, P_KT, P_CA_FRONT, P_CA_REAR, P_MU, P_CRR, P_DRAG, P_LOW_SPEED]] = [
            p.mass, p.sprung_mass, p.unsprung_mass_front_axle, p.unsprung_mass_rear_axle, p.cog_to_front_axle,
            p.cog_to_rear_axle, p.sprung_cog_height, p.roll_centre_height_front, p.roll_centre_height_rear,
            p.roll_axis_height, p.wheel_radius, p.yaw_inertia, p.track_front, p.track_rear, p.tyre_radial_stiffness,
            p.cornering_stiffness_per_load_front, p.cornering_stiffness_per_load_rear, p.friction_coefficient,
            p.rolling_resistance_coefficient,
            0.5 * self.air_density * p.drag_coefficient * p.frontal_area, self.low_speed,
        ]
        return packed

    def ride_matrices(self, dt: float) -> _RideMatrices:
        """Exact ZOH ride matrices for step ``dt`` [s] (computed once per dt)."""
        if not dt > 0:
            raise ValueError(f"dt must be > 0 s, got {dt}")
        key = float(dt)
        if key not in self._ride_cache:
            a, b = self.ride.state_space()  # w = [u (4), u̇ (4), Q (7)]
            b = b[:, :_N_RIDE_INPUTS]  # Q only on the body's heave, roll, pitch
            transition, gain = discretise_zoh(a, b, key)
            self._ride_cache[key] = _RideMatrices(transition, gain, a[7:].copy(), b[7:].copy())
        return self._ride_cache[key]

    def initial_state(self, n: int, speed: float | np.ndarray) -> np.ndarray:
        """State (n, 19) at static equilibrium, running straight at ``speed`` [m/s] (≥ 0)."""
        speed = np.broadcast_to(np.asarray(speed, dtype=float), (n,))
        if np.any(speed < 0) or not np.all(np.isfinite(speed)):
            raise ValueError("initial_state: speed must be finite and >= 0 m/s (the car does not reverse)")
        state = np.zeros((n, N_STATES))
        state[:, 0] = speed
        return state

    def _check(self, state: np.ndarray, inputs: ChassisInputs, sequence: bool) -> tuple[int, ...]:
        lead = inputs.check(self.n_axles, self.n_wheels, sequence=sequence)  # raises, naming the field
        if np.shape(state) != (lead[0], N_STATES):
            raise ValueError(f"state: shape {np.shape(state)}, expected ({lead[0]}, {N_STATES}) for {lead[0]} vehicles")
        return lead

    def _outputs(self, packed: np.ndarray) -> ChassisOutputs:
        """Views of the kernel's packed output columns (N, [k,] 20) as :class:`ChassisOutputs`."""
        lead = packed.shape[:-1]
        no_seats = np.zeros(lead + (0,))
        return ChassisOutputs(
            speed=packed[..., 0], lateral_velocity=packed[..., 1], yaw_rate=packed[..., 2],
            accel_cog=packed[..., 3:6], angular_velocity=packed[..., 6:9], angular_acceleration=packed[..., 9:12],
            roll=packed[..., 12], pitch=packed[..., 13], seat_heave=no_seats, seat_heave_accel=no_seats,
            wheel_loads=packed[..., _OUT_LOADS:_OUT_LOADS + 4], slip_angles=packed[..., 18:20],
        )

    def substeps(self, state: np.ndarray, inputs: ChassisInputs, dt: float,
                 n: int) -> tuple[np.ndarray, ChassisOutputs]:
        """Run ``n`` substeps of ``dt`` [s] in one compiled call; inputs and outputs carry a time axis (N, n, ...)."""
        lead = self._check(state, inputs, sequence=True)
        if lead[1] != n:
            raise ValueError(f"substeps: inputs carry {lead[1]} steps, n = {n}")
        new_state = np.array(state, dtype=np.float64, order="C")
        packed = np.empty(lead + (_N_OUTPUT_COLUMNS,))
        _kernel_sequence(new_state, *(np.ascontiguousarray(getattr(inputs, name), dtype=np.float64)
                                      for name in _INPUT_FIELDS),
                         float(dt), self.packed_params, self._static_wheel_loads, self.ride_matrices(dt).packed, packed)
        return new_state, self._outputs(packed)

    def substep(self, state: np.ndarray, inputs: ChassisInputs, dt: float) -> tuple[np.ndarray, ChassisOutputs]:
        """Advance every vehicle by ``dt`` [s] (compiled path); outputs describe the end of the step."""
        (n,) = self._check(state, inputs, sequence=False)
        new_state = np.array(state, dtype=np.float64, order="C")
        packed = np.empty((n, _N_OUTPUT_COLUMNS))
        _kernel_single(new_state, *(np.ascontiguousarray(getattr(inputs, name), dtype=np.float64)
                                    for name in _INPUT_FIELDS),
                       float(dt), self.packed_params, self._static_wheel_loads, self.ride_matrices(dt).packed, packed)
        return new_state, self._outputs(packed)

    def reference_substep(self, state: np.ndarray, inputs: ChassisInputs,
                          dt: float) -> tuple[np.ndarray, ChassisOutputs]:
        """:meth:`substep` in batched numpy (the reference the compiled kernel is tested against)."""
        self._check(state, inputs, sequence=False)
        return _reference_step(self, np.asarray(state, dtype=float), inputs, float(dt))

    def reference_substeps(self, state: np.ndarray, inputs: ChassisInputs, dt: float,
                           n: int) -> tuple[np.ndarray, ChassisOutputs]:
        """:meth:`substeps` in numpy, one :meth:`reference_substep` per time step."""
        self._check(state, inputs, sequence=True)
        collected = []
        for k in range(n):
            step_inputs = ChassisInputs(**{f.name: getattr(inputs, f.name)[:, k]
                                           for f in dataclasses.fields(ChassisInputs)})
            state, outputs = self.reference_substep(state, step_inputs, dt)
            collected.append(outputs)
        return state, ChassisOutputs(**{name: np.stack([getattr(o, name) for o in collected], axis=1)
                                        for name in ChassisOutputs.field_names()})

    def wheel_loads(self, state: np.ndarray, inputs: ChassisInputs) -> np.ndarray:
        """Tyre loads (N, 4) [N] for a state and the road under the wheels (static + geometric + tyre deflection)."""
        p = self.packed_params
        sin_grade = inputs.grade / np.sqrt(1.0 + inputs.grade**2)
        return _wheel_loads_numpy(p, self._static_wheel_loads, state[:, 3] + GRAVITY * sin_grade,
                                  state[:, 4], inputs.aero[:, 1], state[:, _RIDE + 3:_RIDE + 7], inputs.road_z)


# ---------------------------------------------------------------------------------------------
# numpy reference path
# ---------------------------------------------------------------------------------------------


def _wheel_loads_numpy(p, static, specific_ax, accel_y, aero_y, wheel_z, road_z):
    """F_z (N, 4) = static + geometric transfer (roll-centre link force, unsprung inertia) + k_t (z_road − z_wheel)."""
    wheelbase = p[P_LF] + p[P_LR]
    link_force = p[P_SPRUNG] * accel_y - aero_y  # lateral force through the roll centres [N]
    lateral_front = (link_force * p[P_LR] / wheelbase * p[P_HRC_F] + p[P_UNSPRUNG_F] * accel_y * p[P_RW]) / p[P_TF]
    lateral_rear = (link_force * p[P_LF] / wheelbase * p[P_HRC_R] + p[P_UNSPRUNG_R] * accel_y * p[P_RW]) / p[P_TR]
    longitudinal = 0.5 * (p[P_UNSPRUNG_F] + p[P_UNSPRUNG_R]) * specific_ax * p[P_RW] / wheelbase  # per wheel
    geometric = np.stack([-lateral_front - longitudinal, lateral_front - longitudinal,
                          -lateral_rear + longitudinal, lateral_rear + longitudinal], axis=1)
    return static + geometric + p[P_KT] * (road_z - wheel_z)


def _slip_angles_numpy(p, speed, lateral_velocity, yaw_rate, steer, ground_vy):
    """Axle slip angles (front, rear) [rad], positive giving a leftward force (tyres.py convention)."""
    relative_vy = lateral_velocity - ground_vy
    front_lateral = relative_vy + p[P_LF] * yaw_rate
    cos_steer, sin_steer = np.cos(steer), np.sin(steer)
    wheel_forward = speed * cos_steer + front_lateral * sin_steer  # front wheel frame
    wheel_lateral = front_lateral * cos_steer - speed * sin_steer
    front = -np.arctan(wheel_lateral / np.maximum(wheel_forward, p[P_LOW_SPEED]))
    rear = -np.arctan((relative_vy - p[P_LR] * yaw_rate) / np.maximum(speed, p[P_LOW_SPEED]))
    return front, rear, np.maximum(wheel_forward, p[P_LOW_SPEED])


def _reference_step(model: CarModel, state: np.ndarray, inputs: ChassisInputs, dt: float):
    p = model.packed_params
    static = model._static_wheel_loads
    ride = model.ride_matrices(dt)
    speed, vy, yaw_rate, ax_last, ay_last = (state[:, i] for i in range(5))
    ride_state = state[:, _RIDE:]
    steer = inputs.steer
    sin_grade = inputs.grade / np.sqrt(1.0 + inputs.grade**2)
    aero = inputs.aero
    mass, mu = p[P_MASS], p[P_MU]

    loads = _wheel_loads_numpy(p, static, ax_last + GRAVITY * sin_grade, ay_last, aero[:, 1],
                               ride_state[:, 3:7], inputs.road_z)
    carried = np.maximum(loads, 0.0)
    # Longitudinal force: half an axle's force per wheel, within 0.99 μ F_z (adhesion).
    limit = 0.99 * mu * carried
    wheel_fx = np.clip(np.repeat(inputs.axle_force_x, 2, axis=1) * 0.5, -limit, limit)
    cos_steer, sin_steer = np.cos(steer), np.sin(steer)
    resistance = p[P_DRAG] * speed**2 + p[P_CRR] * carried.sum(axis=1) * np.tanh(speed / 0.1)
    other_x = aero[:, 0] - resistance - mass * GRAVITY * sin_grade
    tyre_x = (wheel_fx[:, 0] + wheel_fx[:, 1]) * cos_steer + wheel_fx[:, 2] + wheel_fx[:, 3]
    # Brakes hold a car at rest but never drive it backwards: scale them to the force that just stops it.
    holding = -mass * (speed / dt + vy * yaw_rate) - other_x
    stopping = (speed + dt * ((tyre_x + other_x) / mass + vy * yaw_rate) < 0.0) & (tyre_x < 0.0)
    scale = np.where(stopping, np.clip(holding / np.where(stopping, tyre_x, -1.0), 0.0, 1.0), 1.0)
    wheel_fx = wheel_fx * scale[:, None]
    usage = np.abs(wheel_fx) / np.maximum(mu * carried, 1e-9)
    lateral_friction = mu * np.sqrt(1.0 - usage**2)  # friction ellipse
    front_slip, rear_slip, front_forward = _slip_angles_numpy(p, speed, vy, yaw_rate, steer, inputs.ground_vy)
    slip = np.stack([front_slip, front_slip, rear_slip, rear_slip], axis=1)
    per_load = np.array([p[P_CA_FRONT], p[P_CA_FRONT], p[P_CA_REAR], p[P_CA_REAR]])
    wheel_fy = brush_lateral_force(slip, loads, per_load * np.maximum(carried, 1.0), lateral_friction)
    fx_front, fx_rear = wheel_fx[:, 0] + wheel_fx[:, 1], wheel_fx[:, 2] + wheel_fx[:, 3]
    fy_front, fy_rear = wheel_fy[:, 0] + wheel_fy[:, 1], wheel_fy[:, 2] + wheel_fy[:, 3]
    force_x = fx_front * cos_steer - fy_front * sin_steer + fx_rear + other_x
    front_lateral_force = fx_front * sin_steer + fy_front * cos_steer
    force_y = front_lateral_force + fy_rear + aero[:, 1]
    moment_z = p[P_LF] * front_lateral_force - p[P_LR] * fy_rear + aero[:, 5]

    new_speed = np.maximum(speed + dt * (force_x / mass + vy * yaw_rate), 0.0)
    # Linearly implicit Euler for (v_y, ω_z): (I − dt J) Δ = dt f, J from the linear tyres C_α = c_α F_z.
    stiffness_front = p[P_CA_FRONT] * (carried[:, 0] + carried[:, 1]) * cos_steer / front_forward
    stiffness_rear = p[P_CA_REAR] * (carried[:, 2] + carried[:, 3]) / np.maximum(speed, p[P_LOW_SPEED])
    j11 = -(stiffness_front + stiffness_rear) / mass
    j12 = (-p[P_LF] * stiffness_front + p[P_LR] * stiffness_rear) / mass - speed
    j21 = (-p[P_LF] * stiffness_front + p[P_LR] * stiffness_rear) / p[P_IZ]
    j22 = -(p[P_LF] ** 2 * stiffness_front + p[P_LR] ** 2 * stiffness_rear) / p[P_IZ]
    rhs_y = dt * (force_y / mass - speed * yaw_rate)
    rhs_r = dt * (moment_z / p[P_IZ])
    a11, a12, a21, a22 = 1.0 - dt * j11, -dt * j12, -dt * j21, 1.0 - dt * j22
    determinant = a11 * a22 - a12 * a21
    delta_vy = (a22 * rhs_y - a12 * rhs_r) / determinant
    delta_r = (a11 * rhs_r - a21 * rhs_y) / determinant
    new_vy, new_yaw_rate = vy + delta_vy, yaw_rate + delta_r
    accel_x = (new_speed - speed) / dt - vy * yaw_rate
    accel_y = delta_vy / dt + new_speed * new_yaw_rate

    lever_roll = p[P_HS] - p[P_HRC]
    ride_inputs = np.concatenate([
        inputs.road_z, inputs.road_zdot,
        np.stack([aero[:, 2],
                  lever_roll * (p[P_SPRUNG] * accel_y - aero[:, 1]) + aero[:, 3],
                  p[P_HS] * (aero[:, 0] - p[P_SPRUNG] * (accel_x + GRAVITY * sin_grade)) + aero[:, 4]], axis=1),
    ], axis=1)
    new_ride = ride_state @ ride.transition.T + ride_inputs @ ride.input_gain.T
    ride_accel = new_ride @ ride.accel_state.T + ride_inputs @ ride.accel_input.T

    new_state = np.concatenate([np.stack([new_speed, new_vy, new_yaw_rate, accel_x, accel_y], axis=1), new_ride],
                               axis=1)
    new_loads = _wheel_loads_numpy(p, static, accel_x + GRAVITY * sin_grade, accel_y, aero[:, 1], new_ride[:, 3:7],
                                   inputs.road_z)
    out_front, out_rear, _ = _slip_angles_numpy(p, new_speed, new_vy, new_yaw_rate, steer, inputs.ground_vy)
    n = state.shape[0]
    outputs = ChassisOutputs(
        speed=new_speed,
        lateral_velocity=new_vy,
        yaw_rate=new_yaw_rate,
        accel_cog=np.stack([accel_x, accel_y, ride_accel[:, 0]], axis=1),
        angular_velocity=np.stack([new_ride[:, 8], new_ride[:, 9], new_yaw_rate], axis=1),
        angular_acceleration=np.stack([ride_accel[:, 1], ride_accel[:, 2], delta_r / dt], axis=1),
        roll=new_ride[:, 1],
        pitch=new_ride[:, 2],
        seat_heave=np.zeros((n, 0)),
        seat_heave_accel=np.zeros((n, 0)),
        wheel_loads=new_loads,
        slip_angles=np.stack([out_front, out_rear], axis=1),
    )
    return new_state, outputs


# ---------------------------------------------------------------------------------------------
# numba kernel: the same equations in lane blocks of _LANES cars, innermost loops over the lanes
# ---------------------------------------------------------------------------------------------
# Work arrays are (rows, _LANES): each row is contiguous over the lanes, so a loop over the lanes with no calls
# and selects instead of branches is vectorised by LLVM. SIMD lanes round each +, −, ×, ÷ and √ as scalar code
# does (no fastmath, so no contraction into FMA), and the libm calls (cos, sin, tanh, arctan) run one lane
# at a time in loops of their own, so a car gets the same bits whatever N is and wherever it sits in the batch;
# the last block of N mod _LANES cars runs the same loops with a shorter lane count.
_LANES = 16
_N_RIDE_STATES = 2 * len(RIDE_COORDINATES)
_RIDE_U = _N_RIDE_STATES + _N_RIDE_INPUTS  # rows of the ride block: ride state (14), then the inputs w (11)
# Rows of the drive block: this substep's inputs and the libm results that the vectorised loops read.
_COS_STEER, _SIN_STEER, _SIN_GRADE, _FORCE_FRONT, _FORCE_REAR, _GROUND_VY, _ROLLING_SHARE, _N_DRIVE_ROWS = range(8)
# Rows of the tyre block: loads F_z (4), longitudinal forces F_x (4), friction left μ_y (4), then scalars.
_LOADS, _FX, _FRICTION = 0, 4, 8
_FRONT_FORWARD, _OTHER_X, _TAN_FRONT, _TAN_REAR, _N_TYRE_ROWS = range(12, 17)
_AERO = 0  # rows of the aero block: the contract's aero loads (6)
_N_OUTPUT_ROWS = 4  # rows of the output block: heave, roll, pitch accelerations (A x + B w), then ω̇_z


@njit(cache=True, fastmath=False, boundscheck=False, error_model="numpy", inline="always")
def _wheel_loads_lanes(p, static, motion, ride, drive, aero, loads, lanes):
    """Lane form of :func:`_wheel_loads_numpy` from the accelerations in ``motion[3:5]`` and the wheel heaves in
    ``ride[3:7]``, the road in ``ride[14:18]``; writes F_z [N] into ``loads`` (4, lanes), same operation order."""
    wheelbase = p[P_LF] + p[P_LR]
    sprung, lr, lf, hrc_f, hrc_r = p[P_SPRUNG], p[P_LR], p[P_LF], p[P_HRC_F], p[P_HRC_R]
    unsprung_f, unsprung_r, wheel_radius, track_f, track_r = p[P_UNSPRUNG_F], p[P_UNSPRUNG_R], p[P_RW], p[P_TF], p[P_TR]
    half_unsprung, tyre = 0.5 * (p[P_UNSPRUNG_F] + p[P_UNSPRUNG_R]), p[P_KT]
    static_0, static_1, static_2, static_3 = static[0], static[1], static[2], static[3]
    road = _N_RIDE_STATES
    for lane in range(lanes):
        accel_y = motion[4, lane]
        specific_ax = motion[3, lane] + GRAVITY * drive[_SIN_GRADE, lane]
        link_force = sprung * accel_y - aero[1, lane]  # lateral force through the roll centres [N]
        lateral_front = (link_force * lr / wheelbase * hrc_f + unsprung_f * accel_y * wheel_radius) / track_f
        lateral_rear = (link_force * lf / wheelbase * hrc_r + unsprung_r * accel_y * wheel_radius) / track_r
        longitudinal = half_unsprung * specific_ax * wheel_radius / wheelbase  # per wheel
        loads[_LOADS, lane] = static_0 + (-lateral_front - longitudinal) + tyre * (ride[road, lane] - ride[3, lane])
        loads[_LOADS + 1, lane] = static_1 + (lateral_front - longitudinal) + tyre * (
            ride[road + 1, lane] - ride[4, lane])
        loads[_LOADS + 2, lane] = static_2 + (-lateral_rear + longitudinal) + tyre * (
            ride[road + 2, lane] - ride[5, lane])
        loads[_LOADS + 3, lane] = static_3 + (lateral_rear + longitudinal) + tyre * (
            ride[road + 3, lane] - ride[6, lane])


@njit(cache=True, fastmath=False, boundscheck=False, error_model="numpy", inline="always")
def _gain_product_lanes(matrices, first_row, n_rows, ride, product, lanes):
    """product[r, l] = Σ_j matrices[first_row + r, j] ride[j, l], j = 0 .. 24 in order (a plain loop's bits).

    One pass over the lanes per row, the sum over j unrolled inside it: passes of a few columns each would keep
    the sums in memory, whose per-pass set-up makes a single car slower than scalar code.
    """
    for r in range(n_rows):
        row = first_row + r
        for lane in range(lanes):
            total = 0.0
            for j in range(_RIDE_U):
                total += matrices[row, j] * ride[j, lane]
            product[r, lane] = total


@njit(cache=True, fastmath=False, boundscheck=False, error_model="numpy", inline="always")
def _car_block(state, first, lanes, steer, axle_force, road_z, road_zdot, ground_vy, aero_in, grade, dt, p, static,
               matrices, out, motion, ride, drive, aero, tyre, product, outputs):
    """All substeps of cars ``first`` .. ``first + lanes − 1`` (``lanes`` ≤ _LANES): the equations of
    :func:`_reference_step`, lane by lane. ``motion`` (5, _LANES) carries v_x, v_y, ω_z, a_x, a_y between substeps
    and ``ride`` (25, _LANES) the ride state over the ride inputs w; the other blocks after ``out`` are scratch.
    """
    n_steps = steer.shape[1]
    mass, mu = p[P_MASS], p[P_MU]
    lf, lr, yaw_inertia, low_speed = p[P_LF], p[P_LR], p[P_IZ], p[P_LOW_SPEED]
    lf_squared, lr_squared = p[P_LF] ** 2, p[P_LR] ** 2
    per_load_front, per_load_rear, drag, rolling = p[P_CA_FRONT], p[P_CA_REAR], p[P_DRAG], p[P_CRR]
    adhesion_limit, weight = 0.99 * mu, mass * GRAVITY
    lever_roll, sprung, cog_height = p[P_HS] - p[P_HRC], p[P_SPRUNG], p[P_HS]
    road = _N_RIDE_STATES
    for lane in range(lanes):
        for c in range(5):
            motion[c, lane] = state[first + lane, c]
        for j in range(_N_RIDE_STATES):
            ride[j, lane] = state[first + lane, _RIDE + j]
    for k in range(n_steps):
        for lane in range(lanes):  # gather this substep's inputs, with the libm calls on them and on v_x
            i = first + lane
            for w in range(4):
                ride[road + w, lane] = road_z[i, k, w]
                ride[road + 4 + w, lane] = road_zdot[i, k, w]
            for c in range(6):
                aero[_AERO + c, lane] = aero_in[i, k, c]
            drive[_COS_STEER, lane] = np.cos(steer[i, k])
            drive[_SIN_STEER, lane] = np.sin(steer[i, k])
            drive[_SIN_GRADE, lane] = grade[i, k] / np.sqrt(1.0 + grade[i, k] * grade[i, k])
            drive[_FORCE_FRONT, lane] = axle_force[i, k, 0]
            drive[_FORCE_REAR, lane] = axle_force[i, k, 1]
            drive[_GROUND_VY, lane] = ground_vy[i, k]
            drive[_ROLLING_SHARE, lane] = np.tanh(motion[0, lane] / 0.1)
        _wheel_loads_lanes(p, static, motion, ride, drive, aero, tyre, lanes)
        for lane in range(lanes):  # longitudinal forces, brakes that hold, friction ellipse, slip kinematics
            speed, vy, yaw_rate = motion[0, lane], motion[1, lane], motion[2, lane]
            cos_steer, sin_steer = drive[_COS_STEER, lane], drive[_SIN_STEER, lane]
            carried_0, carried_1 = max(tyre[_LOADS, lane], 0.0), max(tyre[_LOADS + 1, lane], 0.0)
            carried_2, carried_3 = max(tyre[_LOADS + 2, lane], 0.0), max(tyre[_LOADS + 3, lane], 0.0)
            half_front, half_rear = 0.5 * drive[_FORCE_FRONT, lane], 0.5 * drive[_FORCE_REAR, lane]
            limit_0, limit_1 = adhesion_limit * carried_0, adhesion_limit * carried_1
            limit_2, limit_3 = adhesion_limit * carried_2, adhesion_limit * carried_3
            fx_0, fx_1 = min(max(half_front, -limit_0), limit_0), min(max(half_front, -limit_1), limit_1)
            fx_2, fx_3 = min(max(half_rear, -limit_2), limit_2), min(max(half_rear, -limit_3), limit_3)
            carried_sum = (((0.0 + carried_0) + carried_1) + carried_2) + carried_3
            resistance = drag * speed**2 + rolling * carried_sum * drive[_ROLLING_SHARE, lane]
            other_x = aero[_AERO, lane] - resistance - weight * drive[_SIN_GRADE, lane]
            tyre_x = (fx_0 + fx_1) * cos_steer + fx_2 + fx_3
            # Brakes hold a car at rest but never drive it backwards: scale them to the force that just stops it.
            holding = -mass * (speed / dt + vy * yaw_rate) - other_x
            stopping = (speed + dt * ((tyre_x + other_x) / mass + vy * yaw_rate) < 0.0) & (tyre_x < 0.0)
            scale = min(max(holding / tyre_x, 0.0), 1.0) if stopping else 1.0
            fx_0, fx_1, fx_2, fx_3 = fx_0 * scale, fx_1 * scale, fx_2 * scale, fx_3 * scale
            tyre[_FX, lane], tyre[_FX + 1, lane], tyre[_FX + 2, lane], tyre[_FX + 3, lane] = fx_0, fx_1, fx_2, fx_3
            usage_0, usage_1 = abs(fx_0) / max(mu * carried_0, 1e-9), abs(fx_1) / max(mu * carried_1, 1e-9)
            usage_2, usage_3 = abs(fx_2) / max(mu * carried_2, 1e-9), abs(fx_3) / max(mu * carried_3, 1e-9)
            tyre[_FRICTION, lane] = mu * np.sqrt(1.0 - usage_0 * usage_0)  # friction ellipse
            tyre[_FRICTION + 1, lane] = mu * np.sqrt(1.0 - usage_1 * usage_1)
            tyre[_FRICTION + 2, lane] = mu * np.sqrt(1.0 - usage_2 * usage_2)
            tyre[_FRICTION + 3, lane] = mu * np.sqrt(1.0 - usage_3 * usage_3)
            tyre[_OTHER_X, lane] = other_x
            relative_vy = vy - drive[_GROUND_VY, lane]  # slip kinematics as in _slip_angles_numpy
            front_lateral = relative_vy + lf * yaw_rate
            front_forward = max(speed * cos_steer + front_lateral * sin_steer, low_speed)
            tyre[_FRONT_FORWARD, lane] = front_forward
            # σ = tan α of the slip angles α = −arctan(v_lateral / v_forward): −v_lateral / v_forward, without the
            # round trip through arctan and tan (two libm calls an axle, a fifth of the kernel's time at N = 256).
            tyre[_TAN_FRONT, lane] = -((front_lateral * cos_steer - speed * sin_steer) / front_forward)
            tyre[_TAN_REAR, lane] = -((relative_vy - lr * yaw_rate) / max(speed, low_speed))
        for lane in range(lanes):  # brush tyres, body forces, v_x explicit, (v_y, ω_z) linearly implicit
            speed, vy, yaw_rate = motion[0, lane], motion[1, lane], motion[2, lane]
            cos_steer, sin_steer = drive[_COS_STEER, lane], drive[_SIN_STEER, lane]
            load_0, load_1, load_2, load_3 = (tyre[_LOADS, lane], tyre[_LOADS + 1, lane], tyre[_LOADS + 2, lane],
                                              tyre[_LOADS + 3, lane])
            carried_0, carried_1, carried_2, carried_3 = max(load_0, 0.0), max(load_1, 0.0), max(load_2, 0.0), max(
                load_3, 0.0)
            tan_front, tan_rear = tyre[_TAN_FRONT, lane], tyre[_TAN_REAR, lane]
            fy_front = (brush_lateral_force_select(tan_front, load_0, per_load_front * max(carried_0, 1.0),
                                            tyre[_FRICTION, lane])
                        + brush_lateral_force_select(tan_front, load_1, per_load_front * max(carried_1, 1.0),
                                              tyre[_FRICTION + 1, lane]))
            fy_rear = (brush_lateral_force_select(tan_rear, load_2, per_load_rear * max(carried_2, 1.0),
                                           tyre[_FRICTION + 2, lane])
                       + brush_lateral_force_select(tan_rear, load_3, per_load_rear * max(carried_3, 1.0),
                                             tyre[_FRICTION + 3, lane]))
            fx_front = tyre[_FX, lane] + tyre[_FX + 1, lane]
            fx_rear = tyre[_FX + 2, lane] + tyre[_FX + 3, lane]
            force_x = fx_front * cos_steer - fy_front * sin_steer + fx_rear + tyre[_OTHER_X, lane]
            front_lateral_force = fx_front * sin_steer + fy_front * cos_steer
            force_y = front_lateral_force + fy_rear + aero[_AERO + 1, lane]
            moment_z = lf * front_lateral_force - lr * fy_rear + aero[_AERO + 5, lane]
            new_speed = max(speed + dt * (force_x / mass + vy * yaw_rate), 0.0)
            # Linearly implicit Euler for (v_y, ω_z): (I − dt J) Δ = dt f, J from the linear tyres C_α = c_α F_z.
            stiffness_front = per_load_front * (carried_0 + carried_1) * cos_steer / tyre[_FRONT_FORWARD, lane]
            stiffness_rear = per_load_rear * (carried_2 + carried_3) / max(speed, low_speed)
            j11 = -(stiffness_front + stiffness_rear) / mass
            j12 = (-lf * stiffness_front + lr * stiffness_rear) / mass - speed
            j21 = (-lf * stiffness_front + lr * stiffness_rear) / yaw_inertia
            j22 = -(lf_squared * stiffness_front + lr_squared * stiffness_rear) / yaw_inertia
            rhs_y = dt * (force_y / mass - speed * yaw_rate)
            rhs_r = dt * (moment_z / yaw_inertia)
            a11, a12, a21, a22 = 1.0 - dt * j11, -dt * j12, -dt * j21, 1.0 - dt * j22
            determinant = a11 * a22 - a12 * a21
            delta_vy = (a22 * rhs_y - a12 * rhs_r) / determinant
            delta_r = (a11 * rhs_r - a21 * rhs_y) / determinant
            new_vy, new_yaw_rate = vy + delta_vy, yaw_rate + delta_r
            accel_x = (new_speed - speed) / dt - vy * yaw_rate
            accel_y = delta_vy / dt + new_speed * new_yaw_rate
            motion[0, lane], motion[1, lane], motion[2, lane] = new_speed, new_vy, new_yaw_rate
            motion[3, lane], motion[4, lane] = accel_x, accel_y
            outputs[3, lane] = delta_r / dt
            ride[road + 8, lane] = aero[_AERO + 2, lane]  # heave force, roll and pitch moments on the body
            ride[road + 9, lane] = lever_roll * (sprung * accel_y - aero[_AERO + 1, lane]) + aero[_AERO + 3, lane]
            ride[road + 10, lane] = cog_height * (aero[_AERO, lane] - sprung * (
                accel_x + GRAVITY * drive[_SIN_GRADE, lane])) + aero[_AERO + 4, lane]
        _gain_product_lanes(matrices, 0, _N_RIDE_STATES, ride, product, lanes)  # exact ride step Φ x + Γ w
        for j in range(_N_RIDE_STATES):
            for lane in range(lanes):
                ride[j, lane] = product[j, lane]
        _gain_product_lanes(matrices, _N_RIDE_STATES, 3, ride, outputs, lanes)  # heave, roll, pitch rows of A x + B w
        _wheel_loads_lanes(p, static, motion, ride, drive, aero, tyre, lanes)
        for lane in range(lanes):  # slip kinematics at the end of the substep (arctan in the scatter loop)
            relative_vy = motion[1, lane] - drive[_GROUND_VY, lane]
            front_lateral = relative_vy + lf * motion[2, lane]
            cos_steer, sin_steer = drive[_COS_STEER, lane], drive[_SIN_STEER, lane]
            front_forward = max(motion[0, lane] * cos_steer + front_lateral * sin_steer, low_speed)
            tyre[_TAN_FRONT, lane] = -((front_lateral * cos_steer - motion[0, lane] * sin_steer) / front_forward)
            tyre[_TAN_REAR, lane] = -((relative_vy - lr * motion[2, lane]) / max(motion[0, lane], low_speed))
        for lane in range(lanes):  # scatter the packed outputs
            i = first + lane
            out[i, k, 0], out[i, k, 1], out[i, k, 2] = motion[0, lane], motion[1, lane], motion[2, lane]
            out[i, k, 3], out[i, k, 4], out[i, k, 5] = motion[3, lane], motion[4, lane], outputs[0, lane]  # accel_cog
            out[i, k, 6], out[i, k, 7], out[i, k, 8] = ride[8, lane], ride[9, lane], motion[2, lane]  # angular vel.
            out[i, k, 9], out[i, k, 10], out[i, k, 11] = outputs[1, lane], outputs[2, lane], outputs[3, lane]
            out[i, k, 12], out[i, k, 13] = ride[1, lane], ride[2, lane]  # roll, pitch
            for w in range(4):
                out[i, k, _OUT_LOADS + w] = tyre[_LOADS + w, lane]
            out[i, k, 18] = np.arctan(tyre[_TAN_FRONT, lane])  # slip angles α = arctan σ
            out[i, k, 19] = np.arctan(tyre[_TAN_REAR, lane])
    for lane in range(lanes):
        for c in range(5):
            state[first + lane, c] = motion[c, lane]
        for j in range(_N_RIDE_STATES):
            state[first + lane, _RIDE + j] = ride[j, lane]


@njit(cache=True, fastmath=False, boundscheck=False, error_model="numpy")
def _kernel_sequence(state, steer, axle_force, road_z, road_zdot, ground_vy, aero, grade, dt, p, static, matrices,
                     out):
    """``n_steps`` substeps of every car in lane blocks; inputs (N, n_steps, ...), outputs (N, n_steps, 20).

    ``state`` (N, 19) is advanced in place; ``matrices`` is [[Φ, Γ], [heave, roll, pitch rows of A, B]] (17, 25).
    """
    n_vehicles = steer.shape[0]
    motion, ride, drive = np.empty((5, _LANES)), np.empty((_RIDE_U, _LANES)), np.empty((_N_DRIVE_ROWS, _LANES))
    aero_block, tyre, product = np.empty((6, _LANES)), np.empty((_N_TYRE_ROWS, _LANES)), np.empty((_N_RIDE_STATES,
                                                                                               _LANES))
    outputs = np.empty((_N_OUTPUT_ROWS, _LANES))
    for first in range(0, n_vehicles, _LANES):
        _car_block(state, first, min(_LANES, n_vehicles - first), steer, axle_force, road_z, road_zdot, ground_vy,
                   aero, grade, dt, p, static, matrices, out, motion, ride, drive, aero_block, tyre, product, outputs)


@njit(cache=True, fastmath=False, boundscheck=False, error_model="numpy")
def _kernel_single(state, steer, axle_force, road_z, road_zdot, ground_vy, aero, grade, dt, p, static, matrices,
                   out):
    """One substep of every car: :func:`_kernel_sequence` on inputs (N, ...) seen as (N, 1, ...), outputs (N, 20)."""
    n = steer.shape[0]
    _kernel_sequence(state, steer.reshape((n, 1)), axle_force.reshape((n, 1, 2)), road_z.reshape((n, 1, 4)),
                     road_zdot.reshape((n, 1, 4)), ground_vy.reshape((n, 1)), aero.reshape((n, 1, 6)),
                     grade.reshape((n, 1)), dt, p, static, matrices, out.reshape((n, 1, _N_OUTPUT_COLUMNS)))
