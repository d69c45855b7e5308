"""The batched drive simulation behind every kinetosis environment.

:class:`DriveSimulation` steps N vehicles at once through one policy step (DESIGN.md, "The flow of
one step"):

1. the policy's action becomes actuator commands (target acceleration, steering correction, regen
   share); the baseline driver supplies the steering (and, for baselines, the speed);
2. the powertrain turns the acceleration command into axle forces (held over the policy step);
3. the excitation along each vehicle's predicted path over the ``n_substeps`` physics samples: road
   profile under each wheel, bridge-deck motion at each axle, wind → aerodynamic loads;
4. the chassis runs ``n_substeps`` exact-discretised physics steps in one compiled call;
5. the route-frame pose (s, e_y, e_ψ) advances with the chassis velocities;
6. occupant points turn the chassis motion into specific force and angular motion at every seat,
   backrest and floor point; the ISO 2631-1 meters consume every physics sample;
7. reward terms, termination and the observation.

A single environment is the N = 1 case; the vector environments run the same code with N > 1.
Every random draw of vehicle ``i`` comes from its own generators, seeded at its reset, so a vehicle's
episode does not depend on the batch it runs in.

Approximations (documented, deliberate):

* the axle forces and the steering angle are held over the policy step (an ECU at 1/policy_dt Hz);
* the excitation is evaluated along the path predicted from the speed at the start of the policy
  step (position error ≤ ½ a Δt², about 1 cm at 2 m/s² and 0.1 s): the road is still a realisation
  of the same random surface, only shifted by that much.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numba
import numpy as np
from kinetosis.envs.comfort.meters import ComfortMeter, MSDVMeter
from kinetosis.envs.comfort.metrics import resolve_preset
from kinetosis.envs.config import FrozenModel, load_yaml, resolve_config, tagged
from kinetosis.envs.fused import OccupantMeterChain
from kinetosis.envs.kernel_cache import announce_compilation
from kinetosis.envs.occupants.points import OccupantConfig, OccupantPoint, OccupantPoints, occupant_motion
from kinetosis.envs.reward import (
    REWARD_TERMS,
    RewardReference,
    RewardWeights,
    aggregate_occupants,
    load_reward_preset,
    weight_vector,
    weighted_term_sum,
)
from kinetosis.envs.sickness.occupant_meters import SicknessConfig, SicknessMeters
from kinetosis.envs.vehicles.driver import Driver, DriverParams
from kinetosis.envs.vehicles.powertrain import STATE_INDEX as POWERTRAIN_STATE
from kinetosis.envs.vehicles.powertrain import Powertrain, load_powertrain_params
from kinetosis.envs.vehicles.protocol import ChassisInputs, ChassisOutputs, VehicleModel
from kinetosis.envs.vehicles.route_frame import integrate_route_frame
from kinetosis.envs.world.aero import compiled_table, load_aero, relative_wind_loads_from_table
from kinetosis.envs.world.bridge import DeckMotionGenerator, load_bridge
from kinetosis.envs.world.road import RoadProfile
from kinetosis.envs.world.route import Route, RouteConfig, load_route
from kinetosis.envs.world.storms import load_storm
from kinetosis.envs.world.surfaces import load_road_surfaces
from kinetosis.envs.world.wind import WindModel
from pydantic import Field, NonNegativeFloat, PositiveFloat, PositiveInt, field_validator, model_validator

ActionMode = Literal["speed_factor", "speed_factor+steer", "speed_factor+steer+regen",
                     "accel", "accel+steer", "accel+steer+regen"]
ACTION_NAMES: dict[str, tuple[str, ...]] = {
    # driver-anchored (the default): a factor on the driver model's look-ahead target speed
    "speed_factor": ("speed_factor",),
    "speed_factor+steer": ("speed_factor", "steer_correction"),
    "speed_factor+steer+regen": ("speed_factor", "steer_correction", "regen_share"),
    # the raw control: a target acceleration
    "accel": ("acceleration",),
    "accel+steer": ("acceleration", "steer_correction"),
    "accel+steer+regen": ("acceleration", "steer_correction", "regen_share"),
}
RENAMED_ACTION_MODES = {"speed": "accel", "speed+steer": "accel+steer", "speed+steer+regen": "accel+steer+regen"}
"""The action modes of release 0.1, whose action 0 was the target acceleration, and their names now."""


def accel_mode(action_mode: str) -> str:
    """The raw-control twin of an action mode: the same channels with a target acceleration as action 0."""
    return action_mode.replace("speed_factor", "accel", 1)


def speed_factor(action: np.ndarray, lowest: float, highest: float) -> np.ndarray:
    """The factor on the driver's target speed for speed-channel actions a in [−1, 1].

    f = hi − (hi − lo)(1 − a)/2, i.e. lo + (hi − lo)(a + 1)/2 written so that a = +1 gives exactly hi (and the
    speed-limit driver's bits when hi = 1) and no a ≤ 1 gives more than hi.
    """
    return highest - (highest - lowest) * (0.5 * (1.0 - action))


def driver_anchored_regen_share(action: np.ndarray) -> np.ndarray:
    """Regen share of the driver-anchored modes: a ≥ −0.5 → 1 (regen first), a = −1 → 0 (all friction), linear
    between: min(2 (a + 1), 1). A fresh policy's actions lie about 0, so its exploration stays regen first."""
    return np.minimum(2.0 * (action + 1.0), 1.0)
KMH = 1.0 / 3.6  # m/s per km/h
GRAVITY = 9.81  # m/s², as the chassis models use

TERMINATION_REASONS = ("", "route_end", "lane_departure", "wheel_lift_off", "rollover", "physics_blowup")
"""Codes of ``info["termination_reason"]``; index 0 means the episode goes on."""
DEFAULT_STEERING_PREVIEW = 25.0
"""Default pure-pursuit preview distance L_p of the driver model [m] (one preview spacing)."""
OBSERVATION_BOUND = 1000.0
"""Bound of every scaled observation component (the observation space is the box ±this)."""
_FAILURES = np.array([False, False, True, True, True, True])


class TerminationConfig(FrozenModel):
    """When an episode ends early (a failure: the terminal penalty applies)."""

    lane_margin: PositiveFloat = Field(1.5, description="|e_y| beyond which the vehicle has left its lane [m]")
    rollover_roll: PositiveFloat = Field(0.15, description="sprung-body roll angle treated as rollover [rad]")
    max_abs_state: PositiveFloat = Field(1e6, description="any |state| beyond this is a physics blow-up")
    max_speed: PositiveFloat = Field(100.0, le=1000.0, description="|v_x| beyond this is a physics blow-up [m/s]; "
                                     "the road is evaluated in chunks that allow up to 1280 m/s")


class ScenarioConfig(FrozenModel):
    """Everything that defines one environment's world, vehicle, occupants, actions and reward.

    Names refer to shipped configs (``configs/vehicles``, ``powertrains``, ``aero``, ``routes``,
    ``storms``) or are paths to YAML files of the same schema.
    """

    vehicle: str = "bus_intercity"
    powertrain: str = "diesel_coach"
    aero: str = "coach"
    route: str = "bjornafjorden"
    storm: str = "1_year"
    road_class: str | None = Field(None, description="ISO 8608 class (A-H) or rough section for the whole route")
    wind: bool = True
    deck_motion: bool = True
    road_seed_common: bool = Field(False, description="every vehicle of a batch drives the same road")
    occupants: tuple[OccupantConfig, ...] = (
        OccupantConfig(name="driver", seat=0),
        OccupantConfig(name="passenger_front", seat=1),
        OccupantConfig(name="passenger_middle", seat=2),
        OccupantConfig(name="passenger_rear", seat=3),
    )
    action_mode: ActionMode = "speed_factor"
    policy_dt: PositiveFloat = Field(0.1, description="policy step [s]")
    physics_dt: PositiveFloat = Field(0.005, description="physics step [s]; policy_dt must be a multiple")
    initial_speed_kmh: NonNegativeFloat = 60.0
    max_episode_seconds: PositiveFloat = 1200.0
    speed_factor_min: PositiveFloat = Field(
        0.7, description="speed_factor modes: action −1 → this factor on the driver's target speed [-]; 0.7 lets a "
        "policy take a curve at the comfort driver's lateral acceleration (√(1.2/2.0) = 0.77 of the driver's "
        "curve speed) and then some, and keeps every episode arriving (at most 1/0.7 = 1.43× the driver's time)")
    speed_factor_max: PositiveFloat = Field(
        1.0, description="speed_factor modes: action +1 → this factor [-]; 1 is the speed-limit driver, so the "
        "policy can never ask for more than the limits and curves allow")
    accel_max: PositiveFloat = Field(1.5, description="accel modes: action +1 → this target acceleration [m/s²]")
    decel_max: PositiveFloat = Field(3.0, description="accel modes: action −1 → minus this [m/s²]")
    steer_correction_max: PositiveFloat = Field(0.02, description="action ±1 → ± this road-wheel angle [rad]")
    preview_points: PositiveInt = Field(12, description="route preview points in the observation and driver")
    preview_spacing: PositiveFloat = Field(25.0, description="distance between preview points [m]")
    msdv_axes: tuple[Literal["x", "y", "z"], ...] = Field(("z",), description="seat axes of the MSDV term (Wf)")
    comfort_preset: str = Field("bus_study", description="multiplying-factor preset of the comfort term")
    driver: DriverParams | None = Field(None, description="driver gains; default: from the vehicle's wheelbase")
    termination: TerminationConfig = TerminationConfig()
    reward: RewardWeights = Field(RewardWeights(), description="the reward's weights (left at the defaults when "
                                  "reward_preset gives them)")
    reward_preset: str | None = Field(None, description="a reward preset (configs/rewards/NAME.yaml or a path): its "
                                      "prices, turned into weights at reward_reference, replace the reward weights")
    reward_reference: RewardReference | None = Field(
        None, description="the speed-limit driver's episode sums a preset's prices are taken at (needed with a preset)")
    reward_travellers: tagged(PositiveFloat) = Field(
        1.0, description="people aboard whose time a preset's prices count: the energy price, paid once per "
        "vehicle, is shared among them (envs/reward.py, priced_weights)")
    sickness: SicknessConfig = Field(SicknessConfig(), description="SVC and Salter meters per occupant (default off)")

    @field_validator("action_mode", mode="before")
    @classmethod
    def _renamed_mode(cls, value: Any) -> Any:
        if isinstance(value, str) and value in RENAMED_ACTION_MODES:
            raise ValueError(f"action mode {value!r} was renamed {RENAMED_ACTION_MODES[value]!r} (action 0 is the "
                             f"target acceleration); the driver-anchored modes are 'speed_factor', "
                             f"'speed_factor+steer' and 'speed_factor+steer+regen'")
        return value

    @model_validator(mode="after")
    def _consistent(self) -> ScenarioConfig:
        if not self.speed_factor_min < self.speed_factor_max:
            raise ValueError(f"speed_factor_min ({self.speed_factor_min}) must be below speed_factor_max "
                             f"({self.speed_factor_max})")
        ratio = self.policy_dt / self.physics_dt
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ValueError(f"policy_dt ({self.policy_dt} s) must be a whole multiple of "
                             f"physics_dt ({self.physics_dt} s)")
        if self.physics_dt > 0.005 + 1e-12:
            raise ValueError(f"physics_dt must be <= 0.005 s (the weightings need fs >= 200 Hz), got {self.physics_dt}")
        names = [occupant.name for occupant in self.occupants]
        repeated = sorted({name for name in names if names.count(name) > 1})
        if repeated:  # results are keyed by name: a repeated one would hide an occupant's
            raise ValueError(f"occupants: names must be distinct; {', '.join(map(repr, repeated))} given more "
                             f"than once")
        if not self.msdv_axes or len(set(self.msdv_axes)) != len(self.msdv_axes):
            raise ValueError(f"msdv_axes must be distinct axes among x, y, z, got {self.msdv_axes}")
        resolve_preset(self.comfort_preset)
        if self.reward_preset is not None:
            load_reward_preset(self.reward_preset)
            if self.reward_reference is None:
                raise ValueError(f"reward_preset {self.reward_preset!r} needs reward_reference (the speed-limit "
                                 f"driver's episode sums on this scenario; kinetosis.agents.reward_reference measures "
                                 f"them)")
            if self.reward != RewardWeights():
                raise ValueError(f"give reward weights or reward_preset ({self.reward_preset!r}), not both")
        svc = self.sickness.svc
        if svc is not None and svc.step_s is not None:
            per_physics, per_policy = svc.step_s / self.physics_dt, self.policy_dt / svc.step_s
            if not (abs(per_physics - round(per_physics)) < 1e-9 and abs(per_policy - round(per_policy)) < 1e-9
                    and svc.step_s <= 0.1):
                raise ValueError(f"sickness.svc.step_s ({svc.step_s} s) must be a whole multiple of physics_dt "
                                 f"({self.physics_dt} s) that divides policy_dt ({self.policy_dt} s), at most 0.1 s")
        for term, meter in (("svc_msi", self.sickness.svc), ("salter_misc", self.sickness.salter)):
            if getattr(self.reward_weights, term) != 0.0 and meter is None:
                raise ValueError(f"reward.{term} is non-zero but its meter is off: set sickness.{term.split('_')[0]}")
        return self

    @property
    def reward_weights(self) -> RewardWeights:
        """The weights the reward sums with: ``reward``, or ``reward_preset``'s prices at ``reward_reference``."""
        if self.reward_preset is None:
            return self.reward
        return load_reward_preset(self.reward_preset).weights(self.reward_reference, self.reward_travellers)

    @property
    def n_substeps(self) -> int:
        """Physics steps per policy step."""
        return round(self.policy_dt / self.physics_dt)


def load_scenario(name_or_path: str | Path) -> ScenarioConfig:
    """A scenario from ``configs/scenarios/NAME.yaml`` or a YAML path (errors name file and field)."""
    return load_yaml(resolve_config(name_or_path, "scenarios"), ScenarioConfig)


def _load_route(name_or_path: str, road_class: str | None) -> Route:
    """The scenario's route; ``road_class`` replaces every segment's surface."""
    if road_class is None:
        return load_route(name_or_path)
    path = resolve_config(name_or_path, "routes")
    config = load_yaml(path, RouteConfig)
    segments = [segment.model_copy(update={"surface": road_class}) for segment in config.segments]
    return Route(config.model_copy(update={"segments": segments}), where=f"{path} (road_class={road_class})")


def load_vehicle(name_or_path: str | Path) -> VehicleModel:
    """A vehicle model from a vehicle config: files named ``bus_*`` are buses, ``car_*`` cars."""
    path = resolve_config(name_or_path, "vehicles")
    if path.stem.startswith("bus"):
        from kinetosis.envs.vehicles.bus import Bus

        return Bus.from_config(path)
    if path.stem.startswith("car"):
        from kinetosis.envs.vehicles.car import CarModel

        return CarModel.from_config(path)
    raise ValueError(f"vehicle config {path}: the file name must start with 'bus' or 'car' (that picks the model)")


@dataclass(frozen=True)
class StepResult:
    """What one policy step gives every vehicle; arrays with a leading axis N."""

    observation: np.ndarray
    reward: np.ndarray
    terminated: np.ndarray
    truncated: np.ndarray
    reason: np.ndarray
    """Index into :data:`TERMINATION_REASONS` (0 while the episode goes on)."""
    reward_terms: dict[str, np.ndarray]


_SEAT_AXES = ("x", "y", "z")
_ROTATION_AXES = ("roll", "pitch", "yaw")
_SURFACES = ("seat", "backrest", "floor")


class DriveSimulation:
    """N vehicles of one scenario, stepped together (see the module docstring for the flow).

    Parameters
    ----------
    config
        The scenario.
    n_vehicles
        Batch size N.
    """

    def __init__(self, config: ScenarioConfig, n_vehicles: int = 1) -> None:
        if n_vehicles < 1:
            raise ValueError(f"n_vehicles must be >= 1, got {n_vehicles}")
        self.config = config
        self.n = int(n_vehicles)
        self.dt = config.physics_dt
        self.n_substeps = config.n_substeps
        self.fs = 1.0 / config.physics_dt

        self.vehicle = load_vehicle(config.vehicle)
        announce_compilation()  # once per process: a cold kernel cache costs the first run about a minute
        self.route: Route = _load_route(config.route, config.road_class)
        powertrain_params = load_powertrain_params(config.powertrain)
        if "regen_share" in ACTION_NAMES[config.action_mode]:
            if powertrain_params.regen is None:
                raise ValueError(f"action_mode {config.action_mode!r} needs a powertrain with regenerative braking; "
                                 f"{config.powertrain} has none")
            # the policy's regen share takes over the blending
            regen = powertrain_params.regen.model_copy(update={"blending": "commanded"})
            powertrain_params = powertrain_params.model_copy(update={"regen": regen})
        self.powertrain = Powertrain(powertrain_params, self.vehicle.mass)
        if self.powertrain.n_axles != self.vehicle.n_axles:
            raise ValueError(f"powertrain {config.powertrain} has {self.powertrain.n_axles} axles, "
                             f"vehicle {config.vehicle} {self.vehicle.n_axles}")
        self.aero = load_aero(config.aero)
        self._aero_table = compiled_table(self.aero)
        self._half_track = np.ascontiguousarray(0.5 * self.vehicle.track_width, dtype=float)  # (n_axles,) [m]
        storm = load_storm(config.storm)
        self.storm = storm
        wheelbase = float(self.vehicle.axle_x[0] - self.vehicle.axle_x[-1])
        # a 25-m steering preview: the coach's 40 m (rounded up to 50 m on the 25-m grid) cuts clothoid entries
        # so far inside that the car left its lane on salter_provocation and the bus drifted 1.2 m on the bridge
        driver_params = config.driver or DriverParams(wheelbase=wheelbase, preview_distance=DEFAULT_STEERING_PREVIEW)
        self.driver = Driver(driver_params, config.preview_spacing, config.preview_points)
        self._preview_offsets = config.preview_spacing * np.arange(config.preview_points)

        self.occupant_names = tuple(o.name for o in config.occupants)
        self.points = OccupantPoints.from_configs(self._measuring_points(config.occupants))
        self.n_occupants = len(config.occupants)
        preset = resolve_preset(config.comfort_preset)
        self.comfort_axes = tuple(preset)
        self._comfort_index = self._axis_indices(self.comfort_axes)
        self._msdv_index = self._axis_indices(tuple(f"seat_{axis}" for axis in config.msdv_axes))
        self.msdv_meter = MSDVMeter(self.fs, (self.n, self.n_occupants, len(config.msdv_axes)))
        self.comfort_meter = ComfortMeter(self.fs, (self.n, self.n_occupants), preset=config.comfort_preset)
        self._meter_chain = OccupantMeterChain(self.points, self.msdv_meter, self._channels(self._msdv_index),
                                               self.comfort_meter, self._channels(self._comfort_index))

        self._bridge = None
        if self.route.bridge_spans and config.deck_motion and storm.deck_motion is not None:
            # one bridge per route (the shipped routes have at most one span)
            span = self.route.bridge_spans[0]
            self._bridge_span = span
            self._bridge = load_bridge(span.name)
        self.total_seconds_cap = config.max_episode_seconds
        self._substep_times = self.dt * np.arange(1, self.n_substeps + 1)  # sample times within a policy step [s]
        surfaces = load_road_surfaces()
        reference = surfaces.reference_psd("A")
        self._roughness_levels = np.array([math.log(surfaces.reference_psd(name) / reference, 4)
                                           for name in self.route.surface_names])
        self._allocate()
        self.sickness = (SicknessMeters(config.sickness, config.occupants, config.vehicle, self.points, self.n,
                                        self.dt, config.policy_dt, self.route,
                                        cog_height=float(self.vehicle.aero_geometry[3]))  # h_CoG, reference geometry
                         if config.sickness.enabled else None)
        self._reward_weights = weight_vector(config.reward_weights)

    # ------------------------------------------------------------------ set-up
    def _measuring_points(self, occupants) -> list[OccupantPoint]:
        points = []
        seats = self.vehicle.seat_positions
        sprung_seats = getattr(self.vehicle, "n_seats", 0)  # vehicles with sprung seats say how many
        for occupant in occupants:
            if occupant.seat is not None and not 0 <= occupant.seat < len(seats):
                raise ValueError(f"occupant {occupant.name!r}: seat {occupant.seat} out of range; "
                                 f"{self.config.vehicle} has {len(seats)} seats (0..{len(seats) - 1})")
            heave_seat = occupant.seat if occupant.seat is not None and occupant.seat < sprung_seats else None
            base = np.array(occupant.position if occupant.position is not None else seats[occupant.seat])
            flip = np.array([-1.0, -1.0, 1.0]) if occupant.facing == "rearward" else np.ones(3)
            offsets = {"seat": np.zeros(3), "backrest": np.array(occupant.backrest_offset) * flip,
                       "floor": np.array(occupant.floor_offset) * flip}
            for surface in _SURFACES:
                points.append(OccupantPoint(
                    name=f"{occupant.name}.{surface}", position=tuple(base + offsets[surface]),
                    facing=occupant.facing, surface=surface, seat=heave_seat if surface == "seat" else None,
                ))
        return points

    def _axis_indices(self, axes: tuple[str, ...]) -> np.ndarray:
        """(n_axes, 2) rows of (surface index, component) into the (P-per-occupant, 6) motion table."""
        rows = []
        for axis in axes:
            surface, component = axis.split("_")
            column = (_SEAT_AXES + _ROTATION_AXES).index(component)
            rows.append((_SURFACES.index(surface), column))
        return np.array(rows, dtype=np.int64)

    def _channels(self, axis_index: np.ndarray) -> np.ndarray:
        """(M·n_axes, 2) rows of (point, component), occupant-major, for the meter chain (``envs/fused.py``)."""
        first_points = len(_SURFACES) * np.arange(self.n_occupants)[:, None]  # seat, backrest, floor per occupant
        points = first_points + axis_index[None, :, 0]
        components = np.broadcast_to(axis_index[None, :, 1], points.shape)
        return np.stack([points, components], axis=-1).reshape(-1, 2)

    def _allocate(self) -> None:
        n = self.n
        self.chassis_state = self.vehicle.initial_state(n, self.config.initial_speed_kmh * KMH)
        self.powertrain_state = self.powertrain.initial_state(n)
        self.driver_state = self.driver.initial_state(n)
        self.frame = np.zeros((n, 3))  # s, e_y, e_psi
        self._preview_cache: tuple[np.ndarray | None, object] = (None, None)
        self._target_cache: tuple[object, tuple[np.ndarray, np.ndarray] | None] = (None, None)  # keyed by the preview
        self.time = np.zeros(n)
        self.steps = np.zeros(n, dtype=np.int64)
        self.last_outputs: ChassisOutputs | None = None
        self._last_table: np.ndarray | None = None
        self.last_accel = np.zeros((n, 2))
        self.axle_force = np.zeros((n, self.vehicle.n_axles))
        self.wind_observation = (np.zeros(n), np.zeros(n))
        self._no_sway = np.zeros((n, self.n_substeps))  # deck sway velocity off the bridge [m/s]
        self._still_air = np.zeros((n, self.n_substeps, 6))  # wind loads without wind [N, N m]
        self.road = RoadProfile(self.route, n, float(self.vehicle.track_width[0]), seed=list(range(n)),
                                common_profile=self.config.road_seed_common)
        # placeholder streams until the first reset gives every vehicle its own (per-vehicle, batch-independent)
        # the quasi-steady loads take the horizontal wind only: no vertical turbulence to generate
        self.wind = WindModel(self.storm, n, self.dt, seed=0, vertical=False) if self.config.wind else None
        self.deck = (DeckMotionGenerator(self._bridge, self.storm, n, self.dt, seed=0)
                     if self._bridge is not None else None)

    # ------------------------------------------------------------------ reset
    def reset(self, mask: np.ndarray, seeds: list) -> np.ndarray:
        """Start new episodes for the vehicles where ``mask`` is True; returns the observation (N, D).

        ``seeds`` holds one ``numpy.random.SeedSequence`` per True entry, in order: it seeds that
        vehicle's road, wind and deck motion.
        """
        mask = np.asarray(mask, dtype=bool)
        n_reset = int(mask.sum())
        if len(seeds) != n_reset:
            raise ValueError(f"reset: {n_reset} vehicles to reset but {len(seeds)} seeds")
        if n_reset:
            children = [seed.spawn(3) for seed in seeds]
            speed = self.config.initial_speed_kmh * KMH
            fresh = self.vehicle.initial_state(self.n, speed)
            self.chassis_state[mask] = fresh[mask]
            self.powertrain_state = self.powertrain.reset(self.powertrain_state, mask)
            self.driver_state = self.driver.reset(self.driver_state, mask)
            self.frame[mask] = 0.0
            self.time[mask] = 0.0
            self.steps[mask] = 0
            self.last_accel[mask] = 0.0
            self.axle_force[mask] = 0.0
            self.wind_observation = tuple(np.where(mask, 0.0, value) for value in self.wind_observation)
            self.road.reset(mask, [child[0] for child in children])
            self.msdv_meter.reset(mask)
            self.comfort_meter.reset(mask)
            if self.sickness is not None:
                self.sickness.reset(mask)
            if self.wind is not None:
                self.wind.reset(mask, [child[1] for child in children])
            if self.deck is not None:
                self.deck.reset(mask, [child[2] for child in children])
        return self.observation()

    # ------------------------------------------------------------------ step
    def step(self, action: np.ndarray) -> StepResult:
        """Advance every vehicle by one policy step under ``action`` (N, n_actions) in [−1, 1]."""
        config = self.config
        n = self.n
        action = np.asarray(action, dtype=np.float64).reshape(n, -1)
        names = ACTION_NAMES[config.action_mode]
        if action.shape[1] != len(names):
            raise ValueError(f"action must have shape (N, {len(names)}) for mode {config.action_mode!r} "
                             f"({', '.join(names)}), got {action.shape}")
        if not np.all(np.isfinite(action)):
            bad = np.argwhere(~np.isfinite(action))[0]
            raise ValueError(f"action must be finite: vehicle {bad[0]}, {names[bad[1]]} is {action[tuple(bad)]}")
        action = np.clip(action, -1.0, 1.0)
        state = self.chassis_state
        speed = state[:, self.speed_column]
        s, e_y, e_psi = self.frame.T

        ahead = self._preview()
        steer = self.driver.steer(e_y, e_psi, speed, ahead.curvature)
        if "steer_correction" in names:
            steer = steer + config.steer_correction_max * action[:, names.index("steer_correction")]
        regen_action = action[:, names.index("regen_share")] if "regen_share" in names else None
        if names[0] == "speed_factor":
            # the driver's own speed loop tracks the policy's share of its look-ahead target speed
            target, braking_ahead = self.driver_target_speed()
            factor = speed_factor(action[:, 0], config.speed_factor_min, config.speed_factor_max)
            self.driver_state, accel_command = self.driver.acceleration(self.driver_state, speed, target,
                                                                        braking_ahead, config.policy_dt, factor)
            regen_share = None if regen_action is None else driver_anchored_regen_share(regen_action)
        else:
            accel_command = np.where(action[:, 0] >= 0, config.accel_max, config.decel_max) * action[:, 0]
            regen_share = None if regen_action is None else 0.5 * (regen_action + 1.0)
        frame_before = self.frame.copy()
        s_before = frame_before[:, 0]
        energy_before = self.net_energy()
        result = self._advance(accel_command, steer, regen_share, ahead.grade[:, 0])
        self.steps += 1
        self.time += config.policy_dt

        # ---- reward terms: rows of one (T, N) table in REWARD_TERMS order, summed by the reward's kernel
        frame = self.frame
        rule = config.reward_weights.occupant_rule
        table = np.zeros((len(REWARD_TERMS), n))
        terms = dict(zip(REWARD_TERMS, table, strict=True))  # row views
        terms["progress"][:] = (frame[:, 0] - s_before) / 1000.0
        terms["time"][:] = config.policy_dt
        terms["msdv"][:] = aggregate_occupants(sum_last_axis(result["msdv_increment"]), rule)
        terms["comfort"][:] = aggregate_occupants(result["comfort_increment"], rule)
        terms["lane"][:] = result["lane"]
        terms["energy"][:] = (self.net_energy() - energy_before) / 1e6
        terms["speed_excess"][:] = result["speed_excess"]
        if self.sickness is not None:
            sickness = self.sickness.update(self.last_outputs, self.frame, self.steps, self.time)
            terms["svc_msi"][:] = aggregate_occupants(sickness.svc_msi, rule)
            terms["salter_misc"][:] = aggregate_occupants(sickness.salter_misc, rule)
        reason = self._termination(result, table)
        blowup = reason == _PHYSICS_BLOWUP
        any_blowup = bool(blowup.any())
        if any_blowup:
            table[:, blowup] = 0.0  # a diverged vehicle's terms mean nothing; its penalty is the terminal term
            self.frame[blowup] = frame_before[blowup]
            if self.sickness is not None:
                self.sickness.reset(blowup)
        terms["terminal"][:] = _FAILURES[reason]
        reward = np.empty(n)
        weighted_term_sum(table, self._reward_weights, reward)
        terminated = reason > 0
        truncated = ~terminated & (self.time >= self.total_seconds_cap - 1e-9)
        observation = self.observation()
        if any_blowup:
            observation[blowup] = 0.0  # its meters hold non-finite values until the reset
        return StepResult(observation, reward, terminated, truncated, reason, terms)

    def baseline_action(self) -> np.ndarray:
        """The speed-limit driver's action (N, A) for the coming step, in the scenario's action mode.

        In the speed_factor modes it is the factor +1 (the driver's own target speed when ``speed_factor_max`` is 1),
        steering correction 0 and regen 0 (regen first); the step's speed loop does the rest. In the accel modes the
        driver's look-ahead target speed (:meth:`driver_target_speed`) and PI loop (:meth:`Driver.acceleration`) set
        the acceleration action (this advances the driver's speed-loop state: call once per :meth:`step`), the
        steering correction is 0 and the regen share +1 (the motor brakes as much as its limits allow).
        """
        config = self.config
        names = ACTION_NAMES[config.action_mode]
        action = np.zeros((self.n, len(names)))
        if names[0] == "speed_factor":
            action[:, 0] = 1.0
            return action
        speed = self.chassis_state[:, self.speed_column]
        target, braking_ahead = self.driver_target_speed()
        self.driver_state, command = self.driver.acceleration(self.driver_state, speed, target, braking_ahead,
                                                              config.policy_dt)
        action[:, 0] = np.clip(command / np.where(command >= 0, config.accel_max, config.decel_max), -1.0, 1.0)
        if "regen_share" in names:
            action[:, names.index("regen_share")] = 1.0
        return action

    def driver_target_speed(self) -> tuple[np.ndarray, np.ndarray]:
        """The driver model's look-ahead target speed at the current pose (N,) [m/s], and whether a point ahead sets
        it (braking towards it); reads the route preview only and changes no state."""
        ahead = self._preview()
        cached_sample, target = self._target_cache
        if cached_sample is not ahead:
            target = self.driver.target_speed(ahead.curvature, ahead.speed_limit)
            self._target_cache = (ahead, target)
        return target

    @functools.cached_property
    def speed_column(self) -> int:
        """Column of v_x in the chassis state (v_y and the yaw rate follow it)."""
        return self.vehicle.state_names.index("v_x")

    def net_energy(self) -> np.ndarray:
        """Net energy drawn from the battery or tank since the reset, (N,) [J]; regeneration lowers it."""
        ps = self.powertrain_state
        # net energy drawn from the store: battery discharge (−Δ battery) plus fuel
        return ps[:, POWERTRAIN_STATE["fuel_energy"]] - ps[:, POWERTRAIN_STATE["battery_energy_change"]]

    def _preview(self):
        """The route at the K preview points ahead of every vehicle (point 0 at the vehicle).

        One query per pose: the observation, the driver and the next step's grade share it (the cache is
        keyed by the arc lengths it was computed for).
        """
        s = self.frame[:, 0]
        cached_s, sample = self._preview_cache
        if cached_s is None or not np.array_equal(cached_s, s):
            sample = self.route.query(s[:, None] + self._preview_offsets, plan_position=False)
            self._preview_cache = (s.copy(), sample)
        return sample

    def _advance(self, accel_command, steer, regen_share, grade) -> dict[str, np.ndarray]:
        config, vehicle = self.config, self.vehicle
        n, k, dt = self.n, self.n_substeps, self.dt
        state = self.chassis_state
        speed = state[:, self.speed_column]

        # ---- powertrain at the policy rate: F = m a + resistances (drag, rolling, grade)
        lon = self._resistance(speed, grade)
        force = self.powertrain.force_for_acceleration(accel_command, lon)
        loads = self._driven_axle_load()
        self.powertrain_state, axle_force = self.powertrain.advance(
            self.powertrain_state, force, speed, loads, config.policy_dt, regen_share=regen_share
        )

        # ---- predicted path over the substeps
        s_path = self.frame[:, :1] + speed[:, None] * self._substep_times  # (N, k)
        axle_s = np.empty((n, k, vehicle.n_axles))  # (N, k, n_axles)
        _axle_positions(s_path, vehicle.axle_x, axle_s)
        elevation = self.road.elevation(axle_s)
        wheels = self._wheel_inputs(elevation, speed)
        road_z, road_zdot = wheels
        # without deck or wind the chassis reads shared zero inputs (never written: the chassis only reads them)
        ground_vy = self._add_deck_inputs(axle_s, speed, road_z, road_zdot) if self.deck is not None else self._no_sway
        aero = self._still_air
        wind_speed = wind_angle = self._no_sway[:, 0]
        path = self.route.query(s_path, plan_position=False)
        if self.wind is not None:
            heading = path.heading + self.frame[:, 2:3]
            sample = self.wind.sample(heading, speed, k, lateral_velocity=state[:, self.speed_column + 1:
                                                                               self.speed_column + 2])
            aero = self._aero_loads(sample.yaw_angle, sample.relative_speed, speed)
            wind_speed, wind_angle = sample.wind_speed[:, -1], sample.wind_angle[:, -1]
        self.wind_observation = (wind_speed, wind_angle)
        inputs = ChassisInputs(
            steer=np.repeat(steer[:, None], k, axis=1),
            axle_force_x=np.repeat(axle_force[:, None, :], k, axis=1),
            road_z=road_z, road_zdot=road_zdot, ground_vy=ground_vy, aero=aero,
            grade=path.grade,
        )
        self.chassis_state, outputs = vehicle.substeps(state, inputs, dt, k)
        self.last_outputs = outputs
        self.axle_force = axle_force

        # ---- route frame over the substeps (envs/vehicles/route_frame.py: explicit Euler per sample, compiled)
        v_x = outputs.speed
        frame = np.empty((n, 3))
        lane = np.empty(n)
        integrate_route_frame(self.frame, v_x, outputs.lateral_velocity, outputs.yaw_rate, path.curvature, dt,
                              frame, lane)
        self.frame = frame
        self.last_accel = outputs.accel_cog[:, -1, :2].copy()

        # ---- occupants and meters: one compiled pass over every sample (envs/fused.py); the per-sample table
        # is built from these outputs only when asked for (last_occupant_table)
        msdv_increment, comfort_increment = self._meter_chain.update(outputs)
        self._last_table = None

        speed_excess = np.empty(n)
        _speed_excess_integral(v_x, path.speed_limit, dt, speed_excess)
        return {
            "msdv_increment": msdv_increment,
            "comfort_increment": comfort_increment,
            "lane": lane,
            "speed_excess": speed_excess,
            "outputs": outputs,
        }

    def _resistance(self, speed: np.ndarray, grade: np.ndarray) -> np.ndarray:
        """Still-air drag, rolling resistance and grade force at the current speed [N] (positive retards)."""
        drag_area, rolling = self.vehicle.resistance_parameters
        weight = self.vehicle.mass * GRAVITY
        return (drag_area * speed * np.abs(speed) + rolling * weight * (speed > 0.0)
                + weight * grade / np.sqrt(1.0 + grade**2))

    def _driven_axle_load(self) -> np.ndarray:
        """Vertical load on the driven axles [N], (N,): the last sample's wheel loads (static before the first)."""
        static, driven = self._static_loads_and_driven_axles
        outputs = self.last_outputs
        # a vehicle restarted after a blow-up has no finite last loads: it takes the static ones
        last = static if outputs is None else outputs.wheel_loads[:, -1]
        load = np.empty(self.n)
        _driven_load(last, static, driven, load)
        return load

    @functools.cached_property
    def _static_loads_and_driven_axles(self) -> tuple[np.ndarray, np.ndarray]:
        """The static wheel loads broadcast to (N, n_wheels) [N] and the (n_axles,) mask of driven axles."""
        static = np.broadcast_to(getattr(self.vehicle, "static_wheel_loads", 0.0), (self.n, self.vehicle.n_wheels))
        return static, np.asarray(self.powertrain.params.drive.axle_share) > 0

    def _wheel_inputs(self, elevation, speed) -> tuple[np.ndarray, np.ndarray]:
        """Road z [m] and ż = v dz/ds [m/s] under each wheel (N, k, n_wheels) in wheel order FL, FR, RL, RR."""
        n, k, n_axles = elevation.z_left.shape
        z = np.empty((n, k, 2 * n_axles))
        zdot = np.empty_like(z)
        _interleave_wheels(elevation.z_left, elevation.z_right, elevation.slope_left, elevation.slope_right, speed,
                           z, zdot)
        return z, zdot

    def _add_deck_inputs(self, axle_s, speed, road_z, road_zdot) -> np.ndarray:
        """Add the deck's heave and roll under each wheel to ``road_z``, ``road_zdot`` (N, k, n_wheels) in place.

        Returns the deck's sway velocity in the vehicle frame (route-normal ≈ vehicle y) at the axles' mean, (N, k).
        """
        span = self._bridge_span
        position = axle_s - span.start
        on = (position >= 0) & (position <= span.length)
        deck = self.deck.step(np.where(on, position, -1.0), along_deck_speed=speed, acceleration=False)
        sway = np.empty(speed.shape + (road_z.shape[1],))
        _add_deck_heave_and_roll(deck.displacement, deck.velocity, self._half_track, road_z, road_zdot, sway)
        return sway

    def _aero_loads(self, yaw_angle, relative_speed, speed) -> np.ndarray:
        vehicle = self.vehicle
        # interpolate_coefficients then aero_loads, fused (envs/world/aero.py; the same bits)
        loads = relative_wind_loads_from_table(*self._aero_table, yaw_angle, relative_speed,
                                               self.storm.wind.air_density, *vehicle.aero_geometry)
        # the chassis applies still-air drag itself: pass only the wind's load beyond it (protocol.ChassisInputs)
        _beyond_still_air_drag(loads, vehicle.resistance_parameters[0], speed)
        return loads

    @property
    def last_occupant_table(self) -> np.ndarray | None:
        """The last step's occupant signals, (N, M, 3 surfaces, 6 components, k); None before the first step.

        Built on first access after a step from :attr:`last_outputs` by the numpy path
        (:func:`~kinetosis.envs.occupants.points.occupant_motion`), the reference the meters' compiled pass
        agrees with; see :meth:`_occupant_table` for the layout.
        """
        if self._last_table is None and self.last_outputs is not None:
            self._last_table = self._occupant_table(occupant_motion(self.last_outputs, self.points))
        return self._last_table

    def _occupant_table(self, motion) -> np.ndarray:
        """Occupant signals as (N, M, 3 surfaces, 6 components, k): specific force x, y, z then rotations.

        Translational components are the dynamic specific force (static 1 g removed, tilt kept); rotational
        ones the angular acceleration (the We weighting acts on rad/s²).
        """
        force = motion.dynamic_specific_force  # (N, k, P, 3)
        rotation = motion.angular_acceleration
        table = np.concatenate([force, rotation], axis=-1)  # (N, k, P, 6)
        n, k = table.shape[:2]
        table = table.reshape(n, k, self.n_occupants, len(_SURFACES), 6)
        return np.moveaxis(table, 1, -1)

    def _termination(self, result, term_table: np.ndarray) -> np.ndarray:
        """The termination reason of every vehicle, (N,) indices into :data:`TERMINATION_REASONS`.

        One compiled pass (:func:`termination_reasons`); a blown-up vehicle's physics restarts here.
        """
        config = self.config.termination
        outputs = result["outputs"]
        finite_terms = np.empty(self.n, dtype=np.bool_)
        _finite_columns(term_table, finite_terms)
        reason = np.empty(self.n, dtype=np.int64)
        any_blowup = termination_reasons(self.chassis_state, self.speed_column, finite_terms, self.frame,
                                         outputs.wheel_loads, outputs.roll, self.route.length - 1e-6,
                                         config.lane_margin, config.rollover_roll, config.max_abs_state,
                                         config.max_speed, reason)
        if any_blowup:  # the episode ends here; restart the vehicle's physics so further steps stay defined
            self._restart_physics(reason == _PHYSICS_BLOWUP)
        return reason

    def _restart_physics(self, mask: np.ndarray) -> None:
        """Chassis at its initial state, powertrain and meters fresh, for the vehicles in ``mask`` (a blow-up)."""
        self.chassis_state[mask] = self.vehicle.initial_state(self.n, self.config.initial_speed_kmh * KMH)[mask]
        self.powertrain_state = self.powertrain.reset(self.powertrain_state, mask)
        self.msdv_meter.reset(mask)
        self.comfort_meter.reset(mask)
        self.last_accel[mask] = 0.0

    # ------------------------------------------------------------------ observation
    def observation_layout(self) -> tuple[ObservationField, ...]:
        """The observation's fields in order: name, width, scale (observation = raw / scale) and unit."""
        k = self.config.preview_points
        return (
            ObservationField("speed", 1, 30.0, "m/s", "forward speed v_x"),
            ObservationField("accel_x", 1, 3.0, "m/s²", "longitudinal acceleration of the CoG (last sample)"),
            ObservationField("accel_y", 1, 3.0, "m/s²", "lateral acceleration of the CoG (last sample)"),
            ObservationField("lateral_offset", 1, 1.0, "m", "e_y, left of the lane centre positive"),
            ObservationField("heading_error", 1, 0.1, "rad", "e_ψ, vehicle heading minus route heading"),
            ObservationField("yaw_rate", 1, 0.2, "rad/s", "ω_z"),
            ObservationField("preview_curvature", k, 0.005, "1/m", "route curvature at 0, Δ, 2Δ, ... ahead"),
            ObservationField("preview_speed_limit", k, 30.0, "m/s", "speed limit at the preview points"),
            ObservationField("preview_roughness", k, 7.0, "-", "log4(G_d(n0)/G_d,A(n0)): 0 class A ... 7 class H"),
            ObservationField("wind_speed", 1, 30.0, "m/s", "wind speed at the vehicle (0 without wind)"),
            ObservationField("wind_direction", 2, 1.0, "-", "sin, cos of the wind angle relative to the heading"),
            ObservationField("msdv", 1, 10.0, "m/s^1.5", "MSDV so far, worst occupant, msdv_axes combined"),
            ObservationField("comfort_rms", 1, 1.0, "m/s²", "running total value a_v (τ = 1 s), worst occupant"),
            ObservationField("state_of_charge", 1, 1.0, "-", "battery state of charge (1 for a diesel)"),
            ObservationField("distance_to_go", 1, self.route.length, "m", "route length minus s"),
            ObservationField("elapsed_time", 1, self.config.max_episode_seconds, "s", "time since the reset"),
            ObservationField("driver_target_speed", 1, 30.0, "m/s", "the driver model's look-ahead target speed "
                             "(what speed_factor scales)"),
            ObservationField("driver_command", 1, 3.0, "m/s²", "the driver's speed loop: its last acceleration "
                             "command (what its jerk limit ramps from)"),
            ObservationField("driver_speed_integral", 1, 10.0, "m", "the driver's speed loop: its integral of the "
                             "speed error"),
        )

    def observation(self) -> np.ndarray:
        """The (N, D) float32 observation: every field of :meth:`observation_layout` divided by its scale.

        Each field is written straight into its columns (physical units, then one division by the scales).
        Scaled values are clipped to ±:data:`OBSERVATION_BOUND` (the observation space's bounds), which
        ordinary driving never reaches.
        """
        column, scales = self._observation_columns
        state, frame = self.chassis_state, self.frame
        ahead = self._preview()
        wind_speed, wind_angle = self.wind_observation
        raw = np.empty((self.n, scales.size))
        raw[:, column["speed"]] = state[:, self.speed_column]
        raw[:, column["accel_x"]] = self.last_accel[:, 0]
        raw[:, column["accel_y"]] = self.last_accel[:, 1]
        raw[:, column["lateral_offset"]] = frame[:, 1]
        raw[:, column["heading_error"]] = frame[:, 2]
        raw[:, column["yaw_rate"]] = state[:, self.speed_column + 2]
        raw[:, column["preview_curvature"]] = ahead.curvature
        raw[:, column["preview_speed_limit"]] = ahead.speed_limit
        raw[:, column["preview_roughness"]] = self._roughness_levels[ahead.surface_index]
        raw[:, column["wind_speed"]] = wind_speed
        raw[:, column["wind_direction"].start] = np.sin(wind_angle)  # sin, then cos, of the angle to the heading
        raw[:, column["wind_direction"].start + 1] = np.cos(wind_angle)
        raw[:, column["msdv"]] = np.sqrt(aggregate_occupants(sum_last_axis(self.msdv_meter.msdv_squared), "worst"))
        raw[:, column["comfort_rms"]] = np.sqrt(aggregate_occupants(self.comfort_meter.total_mean_square, "worst"))
        raw[:, column["state_of_charge"]] = self.powertrain_state[:, POWERTRAIN_STATE["soc"]]
        raw[:, column["distance_to_go"]] = self.route.length - frame[:, 0]
        raw[:, column["elapsed_time"]] = self.time
        raw[:, column["driver_target_speed"]] = self.driver_target_speed()[0]
        # the speed loop's state (DRIVER_STATES), on which its next command under a speed factor depends
        raw[:, column["driver_command"]] = self.driver_state[:, 1]
        raw[:, column["driver_speed_integral"]] = self.driver_state[:, 0]
        observation = np.empty(raw.shape, dtype=np.float32)
        _scale_and_clip(raw, scales, OBSERVATION_BOUND, observation)
        return observation

    @functools.cached_property
    def _observation_columns(self) -> tuple[dict[str, int | slice], np.ndarray]:
        """Each field's columns (the column itself for a field of width 1, else a slice) and the (D,) row of the
        scales."""
        layout = self.observation_layout()
        slices = observation_slices(layout)
        columns = {field.name: slices[field.name].start if field.width == 1 else slices[field.name] for field in layout}
        return columns, np.concatenate([np.full(field.width, field.scale) for field in layout])


_ROUTE_END, _LANE_DEPARTURE, _WHEEL_LIFT_OFF, _ROLLOVER, _PHYSICS_BLOWUP = range(1, len(TERMINATION_REASONS))


@numba.njit(cache=True)
def termination_reasons(chassis_state, speed_column, finite_terms, frame, wheel_loads, roll, route_end, lane_margin,
                        rollover_roll, max_abs_state, max_speed, reason):
    """Each vehicle's termination reason into ``reason`` (N,); returns whether any vehicle blew up.

    The last matching reason wins, in the order route end (s >= ``route_end`` [m]), lane departure
    (|e_y| > ``lane_margin`` [m]), wheel lift-off (a wheel with load <= 0 over every sample of the step: a momentary
    hop, the wheel mode's half period ≈ 50 ms, on a rough road is no failure), rollover (|roll| > ``rollover_roll``
    [rad] at any sample) and physics blow-up (a non-finite state or reward term, |state| > ``max_abs_state``,
    |v_x| > ``max_speed`` [m/s]). ``chassis_state`` (N, S), ``frame`` (N, 3: s, e_y, e_ψ), ``wheel_loads``
    (N, k, n_wheels) [N], ``roll`` (N, k) [rad].
    """
    any_blowup = False
    for i in range(chassis_state.shape[0]):
        blowup = not finite_terms[i] or abs(chassis_state[i, speed_column]) > max_speed
        for column in range(chassis_state.shape[1]):
            value = chassis_state[i, column]
            # |x| > bound is False for NaN, so non-finite states are caught by the isfinite test
            blowup = blowup or not np.isfinite(value) or abs(value) > max_abs_state
        rolled = False
        for j in range(roll.shape[1]):
            rolled = rolled or abs(roll[i, j]) > rollover_roll
        lifted = False
        for wheel in range(wheel_loads.shape[2]):
            unloaded = True
            for j in range(wheel_loads.shape[1]):
                unloaded = unloaded and wheel_loads[i, j, wheel] <= 0.0
            lifted = lifted or unloaded
        code = 0
        if frame[i, 0] >= route_end:
            code = _ROUTE_END
        if abs(frame[i, 1]) > lane_margin:
            code = _LANE_DEPARTURE
        if lifted:
            code = _WHEEL_LIFT_OFF
        if rolled:
            code = _ROLLOVER
        if blowup:
            code = _PHYSICS_BLOWUP
        reason[i] = code
        any_blowup = any_blowup or blowup
    return any_blowup


@numba.njit(cache=True, fastmath=False)
def _driven_load(last_loads, static_loads, driven, out):
    """out[i] = Σ over driven axles of the axle's wheel loads [N]; a non-finite load counts as its static value."""
    wheels_per_axle = last_loads.shape[1] // driven.shape[0]
    for i in range(last_loads.shape[0]):
        total = 0.0
        for axle in range(driven.shape[0]):
            axle_load = 0.0
            for wheel in range(axle * wheels_per_axle, (axle + 1) * wheels_per_axle):
                value = last_loads[i, wheel]
                axle_load = axle_load + (value if np.isfinite(value) else static_loads[i, wheel])
            total = total + (axle_load if driven[axle] else 0.0)
        out[i] = total


@numba.njit(cache=True, fastmath=False)
def _axle_positions(path, axle_x, out):
    """Arc length of every axle (N, k, n_axles) [m]: the path's s plus the axle's offset from the CoG."""
    for i in range(path.shape[0]):
        for j in range(path.shape[1]):
            for axle in range(axle_x.shape[0]):
                out[i, j, axle] = path[i, j] + axle_x[axle]


def sum_last_axis(values: np.ndarray) -> np.ndarray:
    """Σ over the last axis in order (numpy's reduction over a short last axis costs a call per row)."""
    values = np.ascontiguousarray(values, dtype=np.float64)
    out = np.empty(values.shape[:-1])
    _row_sums(values.reshape(-1, values.shape[-1]), out.reshape(-1))
    return out


@numba.njit(cache=True, fastmath=False)
def _finite_columns(table, out):
    """out[i] = every entry of column i of ``table`` (T, N) is finite."""
    for i in range(table.shape[1]):
        finite = True
        for row in range(table.shape[0]):
            finite = finite and np.isfinite(table[row, i])
        out[i] = finite


@numba.njit(cache=True, fastmath=False)
def _row_sums(rows, out):
    for r in range(rows.shape[0]):
        total = 0.0
        for c in range(rows.shape[1]):
            total = total + rows[r, c]
        out[r] = total


@numba.njit(cache=True, fastmath=False)
def _scale_and_clip(raw, scales, bound, out):
    """out = raw / scales clipped to ±bound, as float32 (N, D); NaN stays NaN, as with np.clip."""
    for i in range(raw.shape[0]):
        for j in range(raw.shape[1]):
            value = raw[i, j] / scales[j]
            if value > bound:
                value = bound
            elif value < -bound:
                value = -bound
            out[i, j] = value


@numba.njit(cache=True, fastmath=False)
def _speed_excess_integral(speed, limit, dt, out):
    """out[i] = Σ_j max(v_ij − v_limit,ij, 0)² Δt [m²/s] over the samples of a step (the speed_excess term)."""
    for i in range(speed.shape[0]):
        total = 0.0
        for j in range(speed.shape[1]):
            excess = max(speed[i, j] - limit[i, j], 0.0)
            total = total + excess * excess
        out[i] = dt * total


@numba.njit(cache=True, fastmath=False)
def _beyond_still_air_drag(loads, drag_area, speed):
    """Turn the wind's x force (N, k, 6) into its load beyond still-air drag in place: −F_x + ½ρ C_d A v²."""
    for i in range(loads.shape[0]):
        drag = drag_area * speed[i] ** 2
        for j in range(loads.shape[1]):
            loads[i, j, 0] = -loads[i, j, 0] + drag


@numba.njit(cache=True, fastmath=False)
def _interleave_wheels(z_left, z_right, slope_left, slope_right, speed, z, zdot):
    """The left and right tracks (N, k, n_axles) into wheel order (N, k, 2 n_axles), and ż = v · dz/ds."""
    for i in range(z.shape[0]):
        for j in range(z.shape[1]):
            for axle in range(z_left.shape[2]):
                z[i, j, 2 * axle] = z_left[i, j, axle]
                z[i, j, 2 * axle + 1] = z_right[i, j, axle]
                zdot[i, j, 2 * axle] = speed[i] * slope_left[i, j, axle]
                zdot[i, j, 2 * axle + 1] = speed[i] * slope_right[i, j, axle]


@numba.njit(cache=True, fastmath=False)
def _add_deck_heave_and_roll(displacement, velocity, half_track, road_z, road_zdot, sway):
    """Deck heave plus roll times ± half the track under each wheel, added to the road input in place.

    ``displacement`` and ``velocity`` (N, k, n_axles, 3: lateral, vertical, roll); ``road_z`` and ``road_zdot``
    (N, k, 2 n_axles) in wheel order left, right per axle. The left wheel rises with positive roll:
    z = z_road + (z_deck + θ_deck b/2 · (±1)), as the numpy form ``vertical + roll · half_track · side`` did.
    ``sway`` (N, k) receives the deck's lateral velocity averaged over the axles (the mean of numpy's sum).
    """
    n_axles = displacement.shape[2]
    for i in range(displacement.shape[0]):
        for j in range(displacement.shape[1]):
            total = 0.0
            for axle in range(n_axles):
                total = total + velocity[i, j, axle, 0]
                lift = displacement[i, j, axle, 2] * half_track[axle]
                lift_rate = velocity[i, j, axle, 2] * half_track[axle]
                left, right = 2 * axle, 2 * axle + 1
                road_z[i, j, left] = road_z[i, j, left] + (displacement[i, j, axle, 1] + lift)
                road_z[i, j, right] = road_z[i, j, right] + (displacement[i, j, axle, 1] - lift)
                road_zdot[i, j, left] = road_zdot[i, j, left] + (velocity[i, j, axle, 1] + lift_rate)
                road_zdot[i, j, right] = road_zdot[i, j, right] + (velocity[i, j, axle, 1] - lift_rate)
            sway[i, j] = total / n_axles


@dataclass(frozen=True)
class ObservationField:
    """One field of the observation vector."""

    name: str
    width: int
    scale: float
    unit: str
    description: str


def observation_slices(layout: tuple[ObservationField, ...]) -> dict[str, slice]:
    """Column slice of each field in the flat observation vector."""
    slices, start = {}, 0
    for field in layout:
        slices[field.name] = slice(start, start + field.width)
        start += field.width
    return slices
