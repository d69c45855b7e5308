"""Baseline controllers and the stable-baselines3 adapter behind one :class:`Controller` protocol.

Every controller maps a batch of observations (N, D) of a kinetosis drive env to actions (N, A) float32 in
[−1, 1], so that evaluation treats learned and scripted policies alike and a vector env of N vehicles is
driven by one call. A controller may name the ``action_mode`` its actions are for; the rollouts then drive the
scenario in that mode (:func:`driving_scenario`), so a baseline and a policy trained in the driver-anchored
``speed_factor`` modes meet the same vehicle, roads and reward. The env steers with its driver model; the
baselines drive the raw-control twin of the scenario's mode (``accel...``): they set the speed through action 0
(target acceleration a: a ≥ 0 → a · accel_max, a < 0 → a · decel_max, ``ScenarioConfig``) and, where the
action mode has one, a constant regen share (action (s · 2 − 1) for share s in [0, 1]). A steering correction
action, where present, is 0.

Baselines (:func:`make_baseline`, parameters in ``configs/agents/baselines.yaml``):

* ``constant_speed``: holds ``speed_kmh`` with a P loop, a = k_p (v* − v) (the env's powertrain already
  compensates drag, rolling resistance and grade, so the loop has no steady-state error on a straight);
* ``speed_limit``: the env's own driver model (``envs/vehicles/driver.py``) on the observation's preview:
  look-ahead target speed from speed limits and its lateral-acceleration limit, PI loop with acceleration
  and jerk limits;
* ``comfort``: the same driver with a lower lateral-acceleration limit, a lateral-jerk limit on the curve
  speed, gentler acceleration, deceleration and jerk;
* ``regen_first``: the speed-limit driver with regen share 1 (all braking by the motor as far as its limits
  allow; the powertrain fills the rest with the friction brakes).
* ``comfort_anchored``: the comfort driver (its parameters, the same overrides) asked of the env through the
  driver-anchored speed channel instead of the raw acceleration (:class:`AnchoredDriver`); it drives the
  scenario's own ``speed_factor`` mode, and shows which drives that action space can express.

Observations are read with the env's public layout (``DriveSimulation.observation_layout``): physical value
= observation × scale.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np
from kinetosis.envs.config import FrozenModel, load_yaml, shipped_config, tagged, validate_mapping
from kinetosis.envs.drive import ACTION_NAMES, KMH, DriveSimulation, ScenarioConfig, accel_mode, observation_slices
from kinetosis.envs.vehicles.driver import Driver, DriverParams
from pydantic import Field, NonNegativeFloat, PositiveFloat

BASELINES = ("constant_speed", "speed_limit", "comfort", "regen_first", "comfort_anchored")
"""Names accepted by :func:`make_baseline`."""

_CURVATURE_RATE_FLOOR = 1e-12  # 1/m²; |dκ/ds| below this counts as constant curvature (no lateral-jerk limit)


@runtime_checkable
class Controller(Protocol):
    """A batched policy for the kinetosis drive envs.

    ``reset(n, mask=None)`` starts episodes: all N rows (mask None; also sets the batch size) or the rows
    where the boolean mask (n,) is True (stateful controllers clear those rows' state only).
    ``act(observation)`` maps observations (N, D) to actions (N, A) float32 in [−1, 1].
    An optional attribute ``action_mode`` names the action mode the actions are for (None or absent: the
    scenario's own); see :func:`driving_scenario`.
    """

    name: str

    def reset(self, n: int, mask: np.ndarray | None = None) -> None:
        """Start new episodes for all rows or the masked ones."""

    def act(self, observation: np.ndarray) -> np.ndarray:
        """Actions (N, A) float32 in [−1, 1] for observations (N, D)."""


# ---------------------------------------------------------------------------------------------- parameters
class _RegenShare(FrozenModel):
    regen_share: tagged(float) = Field(0.5, ge=0.0, le=1.0, description="share of each braking done by the motor [-]")


class ConstantSpeedParams(_RegenShare):
    """Constant-speed baseline: target speed(s) and the P gain of its speed loop."""

    speed_kmh: tagged(PositiveFloat) | tuple[PositiveFloat, ...] = Field(
        60.0, description="target speed [km/h]: one for every vehicle, or one per vehicle of the batch")
    speed_gain: tagged(PositiveFloat) = Field(0.5, description="k_p of a = k_p (v* − v) [1/s]")


class SpeedLimitParams(_RegenShare):
    """Speed-limit driver: the scenario's DriverParams; only the regen share is its own."""


class ComfortParams(_RegenShare):
    """Comfort driver: limits replacing those of the scenario's DriverParams, plus a lateral-jerk limit."""

    lateral_accel_max: tagged(PositiveFloat) = Field(1.2, description="a_y,max of the curve speed [m/s²]")
    lateral_jerk_max: tagged(PositiveFloat) = Field(0.6, description="j_y,max of the curve speed [m/s³]")
    accel_max: tagged(PositiveFloat) = Field(0.7, description="[m/s²]")
    decel_max: tagged(PositiveFloat) = Field(1.5, description="[m/s²]")
    planning_decel: tagged(PositiveFloat) = Field(0.8, description="a_p of the look-ahead profile [m/s²]")
    jerk_max: tagged(PositiveFloat) = Field(0.5, description="longitudinal jerk limit [m/s³]")
    speed_integral_gain: tagged(NonNegativeFloat) = Field(0.0, description="k_i of the speed loop [1/s²]")


class BaselinesConfig(FrozenModel):
    """``configs/agents/baselines.yaml``."""

    constant_speed: ConstantSpeedParams = ConstantSpeedParams()
    speed_limit: SpeedLimitParams = SpeedLimitParams()
    comfort: ComfortParams = ComfortParams()


def load_baselines(path: str | Path | None = None) -> BaselinesConfig:
    """The baseline parameters from ``path`` (default: the shipped ``configs/agents/baselines.yaml``)."""
    return load_yaml(path if path is not None else shipped_config("agents", "baselines.yaml"), BaselinesConfig)


# ---------------------------------------------------------------------------------------------- observation
@dataclass(frozen=True)
class ObservationReader:
    """Physical fields of a drive env's flat observation (value = observation × scale)."""

    slices: dict[str, slice]
    scales: dict[str, float]

    @classmethod
    def from_simulation(cls, simulation: DriveSimulation) -> ObservationReader:
        """The reader of ``simulation``'s observation layout."""
        layout = simulation.observation_layout()
        return cls(observation_slices(layout), {f.name: f.scale for f in layout})

    @property
    def width(self) -> int:
        """D, the observation width."""
        return max(s.stop for s in self.slices.values())

    def check(self, observation: np.ndarray) -> np.ndarray:
        """``observation`` as a float64 array (N, D); raises naming the expected shape."""
        observation = np.asarray(observation, dtype=np.float64)
        if observation.ndim != 2 or observation.shape[1] != self.width:
            raise ValueError(f"observation must have shape (N, {self.width}) (N vehicles, the env's observation), "
                             f"got {observation.shape}")
        return observation

    def field(self, observation: np.ndarray, name: str) -> np.ndarray:
        """Field ``name`` of a checked observation in physical units, (N, width)."""
        return observation[:, self.slices[name]] * self.scales[name]


# ---------------------------------------------------------------------------------------------- actions
@dataclass(frozen=True)
class ActionMap:
    """Turns an acceleration command [m/s²] (and a constant regen share) into the env's action vector."""

    action_mode: str
    accel_max: float  # action +1 [m/s²]
    decel_max: float  # action −1 [m/s²] (magnitude)
    regen_share: float  # [0, 1]; used only where the mode has a regen_share action

    @classmethod
    def from_scenario(cls, scenario: ScenarioConfig, regen_share: float) -> ActionMap:
        """The action mapping of the raw-control twin of ``scenario``'s mode (its accel_max, decel_max)."""
        return cls(accel_mode(scenario.action_mode), scenario.accel_max, scenario.decel_max, regen_share)

    @property
    def names(self) -> tuple[str, ...]:
        """The action components, ``ACTION_NAMES[action_mode]``."""
        return ACTION_NAMES[self.action_mode]

    def __call__(self, acceleration: np.ndarray) -> np.ndarray:
        """Actions (N, A) float32 in [−1, 1] for target accelerations (N,) [m/s²] (saturated at the limits)."""
        n = acceleration.shape[0]
        actions = np.zeros((n, len(self.names)), dtype=np.float64)
        # inverse of the env's mapping: a ≥ 0 → a · accel_max, a < 0 → a · decel_max
        actions[:, 0] = np.clip(acceleration / np.where(acceleration >= 0, self.accel_max, self.decel_max), -1.0, 1.0)
        if "regen_share" in self.names:
            actions[:, self.names.index("regen_share")] = 2.0 * self.regen_share - 1.0  # share = (a + 1) / 2
        return actions.astype(np.float32)


def _row_count(n: int) -> int:
    if int(n) != n or n < 1:
        raise ValueError(f"n must be a whole number of vehicles >= 1, got {n}")
    return int(n)


def _mask(mask, n: int) -> np.ndarray:
    mask = np.asarray(mask, dtype=bool)
    if mask.shape != (n,):
        raise ValueError(f"mask must have shape ({n},) (one flag per vehicle of the batch), got {mask.shape}")
    return mask


# ---------------------------------------------------------------------------------------------- controllers
@dataclass
class ConstantSpeed:
    """Holds a target speed with a P loop on speed: a = k_p (v* − v).

    Parameters
    ----------
    target_speed
        v* [m/s], a scalar or one per vehicle (N,).
    speed_gain
        k_p [1/s].
    reader, actions
        Observation layout and action mapping of the scenario.
    """

    target_speed: np.ndarray
    speed_gain: float
    reader: ObservationReader
    actions: ActionMap
    name: str = "constant_speed"

    @property
    def action_mode(self) -> str:
        """The raw-control mode its actions are for."""
        return self.actions.action_mode

    def reset(self, n: int, mask: np.ndarray | None = None) -> None:
        """Stateless: checks that the batch size matches the per-vehicle targets."""
        n = _row_count(n)
        if mask is not None:
            _mask(mask, n)
        if np.ndim(self.target_speed) == 1 and len(self.target_speed) != n:
            raise ValueError(f"this constant-speed controller has {len(self.target_speed)} per-vehicle targets, "
                             f"not {n}")

    def act(self, observation: np.ndarray) -> np.ndarray:
        """Actions (N, A) for observations (N, D)."""
        observation = self.reader.check(observation)
        speed = self.reader.field(observation, "speed")[:, 0]
        return self.actions(self.speed_gain * (self.target_speed - speed))


def lateral_jerk_speed(preview_curvature: np.ndarray, spacing: float, lateral_jerk_max: float) -> np.ndarray:
    """Highest speed at each preview point keeping the lateral jerk of path following at ``lateral_jerk_max``.

    At constant speed along a path the lateral acceleration is v² κ(s), so its jerk is v³ dκ/ds and
    v ≤ (j_y,max / |dκ/ds|)^(1/3). dκ/ds at point j is the larger of the forward differences on either side
    of it (one-sided at the ends of the preview).

    Parameters
    ----------
    preview_curvature
        (N, K) κ [1/m] at points ``spacing`` [m] apart, K ≥ 2.
    spacing
        Distance between preview points [m].
    lateral_jerk_max
        j_y,max [m/s³].

    Returns
    -------
    (N, K) speed [m/s] (very large where the curvature does not change).
    """
    rate = np.abs(np.diff(preview_curvature, axis=1)) / spacing  # |dκ/ds| between samples [1/m²]
    at_points = np.maximum(np.pad(rate, ((0, 0), (1, 0)), mode="edge"), np.pad(rate, ((0, 0), (0, 1)), mode="edge"))
    return np.cbrt(lateral_jerk_max / np.maximum(at_points, _CURVATURE_RATE_FLOOR))


@dataclass
class PreviewDriver:
    """The baseline driver's speed law on the observation's preview (the speed-limit and comfort baselines).

    Target speed from the preview of speed limit and curvature (``Driver.target_speed``: the lowest speed
    from which every preview point can be met braking at ``planning_decel``, each point limited by its speed
    limit and √(a_y,max/|κ|)), optionally also by :func:`lateral_jerk_speed`; the PI loop with acceleration
    and jerk limits (``Driver.acceleration``) turns it into the acceleration action. State (N, 2) per vehicle.

    Parameters
    ----------
    name
        The baseline's name.
    driver
        The driver model (its preview grid must be the env's: points at 0, Δ, 2Δ, ...).
    policy_dt
        Time between calls of :meth:`act` [s].
    reader, actions
        Observation layout and action mapping of the scenario.
    lateral_jerk_max
        j_y,max [m/s³] or None for no lateral-jerk limit.
    """

    name: str
    driver: Driver
    policy_dt: float
    reader: ObservationReader
    actions: ActionMap
    lateral_jerk_max: float | None = None
    state: np.ndarray | None = field(default=None, init=False)

    @property
    def action_mode(self) -> str:
        """The raw-control mode its actions are for."""
        return self.actions.action_mode

    def reset(self, n: int, mask: np.ndarray | None = None) -> None:
        """Zero the driver state of all n rows (mask None) or of the masked rows."""
        n = _row_count(n)
        if mask is None:
            self.state = self.driver.initial_state(n)
            return
        if self.state is None or self.state.shape[0] != n:
            raise ValueError(f"masked reset of {n} rows needs a state of {n} rows: call reset({n}) first")
        self.state = self.driver.reset(self.state, _mask(mask, n))

    def target_speed(self, observation: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Target speed (N,) [m/s] and whether a point ahead sets it, from observations (N, D)."""
        observation = self.reader.check(observation)
        curvature = self.reader.field(observation, "preview_curvature")
        speed_limit = self.reader.field(observation, "preview_speed_limit")
        if self.lateral_jerk_max is not None:
            speed_limit = np.minimum(speed_limit, lateral_jerk_speed(curvature, self.driver.preview_spacing,
                                                                     self.lateral_jerk_max))
        return self.driver.target_speed(curvature, speed_limit)

    def acceleration(self, observation: np.ndarray) -> np.ndarray:
        """The driver's acceleration command (N,) [m/s²] for observations (N, D); advances its state by
        ``policy_dt``."""
        observation = self.reader.check(observation)
        n = observation.shape[0]
        if self.state is None or self.state.shape[0] != n:
            raise ValueError(f"act on {n} rows: call reset({n}) first")
        speed = self.reader.field(observation, "speed")[:, 0]
        target, braking_ahead = self.target_speed(observation)
        self.state, acceleration = self.driver.acceleration(self.state, speed, target, braking_ahead, self.policy_dt)
        return acceleration

    def act(self, observation: np.ndarray) -> np.ndarray:
        """Actions (N, A) for observations (N, D); advances the driver state by ``policy_dt``."""
        return self.actions(self.acceleration(observation))


@dataclass
class AnchoredDriver:
    """A driver's acceleration, asked of the env through the driver-anchored speed channel (``speed_factor`` modes).

    The env's own driver tracks f · v_T, the policy's factor f on its look-ahead target speed v_T, with its PI loop
    (``Driver.acceleration``): wanted = f (k_p v_T − a_p v / v_T [braking ahead]) + k_i I − k_p v. Each step this
    controller takes the acceleration c that ``wanted`` (a :class:`PreviewDriver`, e.g. the comfort driver) would
    command and solves the loop for the factor that makes the env command it, f = (c + k_p v − k_i I) / (k_p v_T −
    a_p v / v_T [braking]), clipped to the scenario's [speed_factor_min, speed_factor_max]. The env loop's integral I
    is read from the observation (``driver_speed_integral``), so it labels states another policy drove into
    correctly (``kinetosis.training.imitation``'s DAgger rounds); the wanted driver keeps its own state (its
    jerk-limited ramp goes on from its own last command, not from what the env was made to command, which a Markov
    form ramping from ``driver_command`` loses where the clip binds). Where the clip binds the env commands what f
    allows. It shows what the speed channel can express: the comfort driver through it drives as the comfort driver
    does (tests/agents/test_controllers.py), so any policy the comfort family contains is a policy of the
    speed_factor action space.

    Parameters
    ----------
    name
        The baseline's name.
    wanted
        The driver whose acceleration is asked for (its own state advances in :meth:`act`).
    env_driver
        The scenario's driver model (what the speed factor scales).
    lowest, highest
        The scenario's speed_factor_min and speed_factor_max.
    regen_action
        The constant regen action (driver-anchored: 0 regen first), used where the mode has a regen channel.
    action_mode
        The scenario's speed_factor mode.
    """

    name: str
    wanted: PreviewDriver
    env_driver: Driver
    lowest: float
    highest: float
    regen_action: float
    action_mode: str

    @property
    def reader(self) -> ObservationReader:
        """The scenario's observation layout."""
        return self.wanted.reader

    def reset(self, n: int, mask: np.ndarray | None = None) -> None:
        """Zero the wanted driver's state for all n rows (mask None) or the masked rows."""
        self.wanted.reset(n, mask)

    def act(self, observation: np.ndarray) -> np.ndarray:
        """Actions (N, A) float32 for observations (N, D); advances the wanted driver by one policy step."""
        reader = self.reader
        observation = reader.check(observation)
        wanted = self.wanted.acceleration(observation)
        speed = reader.field(observation, "speed")[:, 0]
        integral = reader.field(observation, "driver_speed_integral")[:, 0]
        target, braking_ahead = self.env_driver.target_speed(reader.field(observation, "preview_curvature"),
                                                             reader.field(observation, "preview_speed_limit"))
        p = self.env_driver.params
        per_factor = p.speed_gain * target - np.where(braking_ahead, p.planning_decel * speed / np.maximum(target,
                                                                                                       1e-3), 0.0)
        needed = wanted + p.speed_gain * speed - p.speed_integral_gain * integral
        with np.errstate(divide="ignore", invalid="ignore"):
            factor = np.where(per_factor > 0.0, needed / per_factor, self.lowest)
        factor = np.clip(np.nan_to_num(factor, nan=self.lowest), self.lowest, self.highest)
        names = ACTION_NAMES[self.action_mode]
        actions = np.zeros((observation.shape[0], len(names)))
        actions[:, 0] = 1.0 - 2.0 * (self.highest - factor) / (self.highest - self.lowest)  # envs.drive.speed_factor⁻¹
        if "regen_share" in names:
            actions[:, names.index("regen_share")] = self.regen_action
        return np.clip(actions, -1.0, 1.0).astype(np.float32)


@dataclass
class SB3Policy:
    """A trained stable-baselines3 model as a :class:`Controller`.

    Observations are normalised with the frozen statistics of ``vecnormalize`` (``VecNormalize.normalize_obs``,
    which never updates them) when given, so evaluation uses the training normalisation. Recurrent models get
    their hidden state and episode starts carried per row.

    Parameters
    ----------
    model
        Anything with SB3's ``predict(observation, state, episode_start, deterministic)``.
    vecnormalize
        A loaded ``VecNormalize`` or None.
    deterministic
        Take the mode of the action distribution.
    """

    model: Any
    vecnormalize: Any = None
    deterministic: bool = True
    name: str = "sb3"
    action_mode: str | None = None  # the mode it was trained in (None: the scenario's)
    hidden_state: Any = field(default=None, init=False)
    episode_start: np.ndarray | None = field(default=None, init=False)

    def reset(self, n: int, mask: np.ndarray | None = None) -> None:
        """Mark all rows (mask None) or the masked ones as starting an episode."""
        n = _row_count(n)
        if mask is None:
            self.hidden_state = None
            self.episode_start = np.ones(n, dtype=bool)
            return
        if self.episode_start is None or self.episode_start.shape[0] != n:
            raise ValueError(f"masked reset of {n} rows: call reset({n}) first")
        self.episode_start = self.episode_start | _mask(mask, n)

    def act(self, observation: np.ndarray) -> np.ndarray:
        """Actions (N, A) float32 in [−1, 1] for observations (N, D)."""
        observation = np.asarray(observation, dtype=np.float32)
        n = observation.shape[0]
        if self.episode_start is None or self.episode_start.shape[0] != n:
            raise ValueError(f"act on {n} rows: call reset({n}) first")
        if self.vecnormalize is not None:
            observation = self.vecnormalize.normalize_obs(observation)
        action, self.hidden_state = self.model.predict(observation, state=self.hidden_state,
                                                       episode_start=self.episode_start,
                                                       deterministic=self.deterministic)
        self.episode_start = np.zeros(n, dtype=bool)
        return np.clip(np.asarray(action, dtype=np.float32).reshape(n, -1), -1.0, 1.0)


def driving_scenario(controller: Controller, scenario: ScenarioConfig) -> ScenarioConfig:
    """``scenario`` in the action mode ``controller`` drives (its ``action_mode``; absent or None: unchanged).

    The two modes must have the same channels (e.g. ``speed_factor+steer+regen`` and ``accel+steer+regen``): only
    the meaning of action 0 and of the regen share differs, never the vehicle, roads or reward.
    """
    mode = getattr(controller, "action_mode", None)
    if mode is None or mode == scenario.action_mode:
        return scenario
    if accel_mode(mode) != accel_mode(scenario.action_mode):
        raise ValueError(f"controller {controller.name!r} drives action_mode {mode!r}, which has other channels "
                         f"than the scenario's {scenario.action_mode!r} ({', '.join(ACTION_NAMES[mode])} vs "
                         f"{', '.join(ACTION_NAMES[scenario.action_mode])})")
    return scenario.model_copy(update={"action_mode": mode})


# ---------------------------------------------------------------------------------------------- factory
def make_baseline(name: str, scenario: ScenarioConfig, config: str | Path | None = None,
                  **params: Any) -> ConstantSpeed | PreviewDriver:
    """A baseline controller for ``scenario``.

    Parameters
    ----------
    name
        One of :data:`BASELINES`.
    scenario
        The scenario of the env it will drive (observation layout, action mode and scaling, driver).
    config
        Path of a baselines YAML (default ``configs/agents/baselines.yaml``).
    **params
        Overrides of the baseline's section, e.g. ``speed_kmh=80`` or ``lateral_accel_max=1.0``; a misspelled
        or out-of-range one raises :class:`~kinetosis.envs.config.ConfigError` naming it.
    """
    if name not in BASELINES:
        raise ValueError(f"unknown baseline {name!r}; choose one of {', '.join(BASELINES)}")
    simulation = DriveSimulation(scenario, 1)  # the env's own observation layout and driver
    reader = ObservationReader.from_simulation(simulation)
    if name == "regen_first":
        if params:
            raise ValueError(f"baseline 'regen_first' takes no parameters, got {', '.join(sorted(params))}")
        if "regen_share" not in ACTION_NAMES[scenario.action_mode]:
            raise ValueError(f"baseline 'regen_first' needs an action mode with a regen share, the scenario has "
                             f"{scenario.action_mode!r}")
        regen_first = ActionMap.from_scenario(scenario, regen_share=1.0)
        return PreviewDriver(name, simulation.driver, scenario.policy_dt, reader, regen_first)
    baselines = load_baselines(config)
    section = getattr(baselines, "comfort" if name == "comfort_anchored" else name)
    chosen = validate_mapping(type(section), {**section.model_dump(), **params}, f"make_baseline({name!r})")
    actions = ActionMap.from_scenario(scenario, chosen.regen_share)
    if name == "constant_speed":
        return ConstantSpeed(np.asarray(chosen.speed_kmh, dtype=np.float64) * KMH, chosen.speed_gain, reader, actions)
    if name == "speed_limit":
        return PreviewDriver(name, simulation.driver, scenario.policy_dt, reader, actions)
    limits = chosen.model_dump(exclude={"regen_share", "lateral_jerk_max"})
    driver_params = validate_mapping(DriverParams, {**simulation.driver.params.model_dump(), **limits},
                                     f"make_baseline({name!r}) driver parameters")
    driver = Driver(driver_params, scenario.preview_spacing, scenario.preview_points)
    comfort = PreviewDriver(name, driver, scenario.policy_dt, reader, actions, chosen.lateral_jerk_max)
    if name == "comfort":
        return comfort
    if ACTION_NAMES[scenario.action_mode][0] != "speed_factor":
        raise ValueError(f"baseline 'comfort_anchored' drives a speed_factor action mode; the scenario has "
                         f"{scenario.action_mode!r}")
    # the driver-anchored regen action whose share is the comfort section's: share = min(2 (a + 1), 1)
    return AnchoredDriver(name, comfort, simulation.driver, scenario.speed_factor_min, scenario.speed_factor_max,
                          chosen.regen_share / 2.0 - 1.0, scenario.action_mode)
