"""``kinetosis/CarRoute-v0``: a battery-electric car drives a route with occupants anywhere in the cabin.

## Description

A passenger car (``car_saloon`` by default, also ``car_suv``, ``car_pod`` and the CommonRoad sets;
7-DOF ride on four corners, single-track handling with brush tyres and load transfer) with a
battery-electric powertrain (motor torque/power limits, regenerative braking blended with the friction
brakes, state of charge) drives any route of ``configs/routes/`` (``salter_provocation`` by default).
Occupants sit on any seat, facing forward or rearward; their ISO 2631-1 weighted accelerations at seat,
backrest and feet are metered at every 5 ms physics sample. The baseline driver model steers; the
policy sets the speed and, by action mode, corrects the steering and chooses how much of each braking
is done by the motor.

## Action Space

``Box(-1, 1, (A,), float32)``; A = 1 (``"speed_factor"``), 2 (``"speed_factor+steer"``) or 3
(``"speed_factor+steer+regen"``, the default).

| index | name | mapping |
|---|---|---|
| 0 | speed_factor | f = lo + (hi − lo)(a + 1)/2 (lo = speed_factor_min 0.7, hi = speed_factor_max 1) times the driver model's look-ahead target speed, tracked by the driver's own speed loop; a = +1 with hi = 1 is the speed-limit driver, bit for bit |
| 1 | steer_correction | added to the driver model's road-wheel angle: a · steer_correction_max (0.02 rad) |
| 2 | regen_share | share of each braking done by the motor: min(2(a + 1), 1), so a ≥ −0.5 is regen first (the motor brakes as much as its limits allow: a fresh policy's exploration about 0 stays there) and a = −1 all friction; the powertrain ramps regen at most at its onset rate and caps it at its torque, power, adhesion and state-of-charge limits, friction brakes make up the rest |

The raw control stays available as ``"accel"``, ``"accel+steer"`` and ``"accel+steer+regen"`` (release 0.1's
``"speed..."`` modes): action 0 is then the target acceleration, a ≥ 0 → a · accel_max (1.5 m/s²), a < 0 → a ·
decel_max (3 m/s²), and the regen share is (a + 1)/2. The baselines of ``kinetosis.agents`` drive the accel twin of
a scenario's mode.

## Observation Space

As ``kinetosis/BusBridge-v0`` (see ``kinetosis.envs.bus_bridge``): speed, accelerations, lane offset and
heading error, yaw rate, the preview of curvature, speed limit and roughness, wind, MSDV and comfort so
far, state of charge, distance to go and elapsed time, each scaled to order one. The energy terms also
enter the reward.

## Rewards

As BusBridge: ``Σ w_i · term_i`` over progress, time, msdv (here Wf on seat x, y and z combined),
comfort (ISO 2631-1 total value, 12 seated axes), lane, net energy (MJ; regeneration makes it
negative), speed excess and terminal penalties, and the sickness-model terms svc_msi and salter_misc (weight
0 and meters off unless ``sickness`` turns them on, as BusBridge); every term in ``info["reward_terms"]``.

Default weights (``CAR_REWARD_WEIGHTS``): progress +1, time −0.001, msdv −0.01, comfort −0.002, lane −0.3,
energy −0.3 (battery energy), speed_excess −0.1, terminal −10, occupants' worst; each weighted term's episode
sum is then about a tenth of the progress gain for the speed-limit driver (``kinetosis.envs.reward`` says
why a tenth), whose measured sums (seed 0) are: progress
2.45 km, time 231 s, msdv 20.3 m²/s³, comfort 129 m²/s³, lane 0.78 m² s, energy 0.78 MJ, speed_excess
2.2 m²/s (``benchmarks/bench_envs.py --reward-sums``).

## Starting State

On the lane centre at the route start at ``initial_speed_kmh`` (40 km/h, as Salter et al.'s provocation
route starts), battery at its configured initial state of charge.

## Episode End

Termination at the route's end (success) or on lane departure, wheel lift-off, rollover or a physics
blow-up (failures); truncation at ``max_episode_seconds`` (1200 s), by the env itself (no registered
``TimeLimit``). A ``step`` after the episode ended raises ``gymnasium.error.ResetNeeded`` until ``reset``.

## Arguments

``gym.make("kinetosis/CarRoute-v0", vehicle="car_saloon", powertrain="ev_saloon", route="salter_provocation",
action_mode="speed_factor+steer+regen", occupants=None, reward=None, scenario=None, record_signals=False,
render_mode=None, **overrides)``;
any ``ScenarioConfig`` field may be overridden by keyword (a misspelled one is an error).
``gym.make_vec("kinetosis/CarRoute-v0", num_envs=N)`` gives the native batched vector env.
``env.unwrapped.scenario`` is the resolved ``ScenarioConfig``.

## Rendering

As BusBridge (``render_mode="rgb_array"`` or ``"human"``; ``kinetosis.envs.render``).

## Version History

* v0, release 0.3: the observation gained the driver's speed-loop state (``driver_command``,
  ``driver_speed_integral``), as BusBridge's.
* v0, release 0.2: the driver-anchored ``speed_factor`` action modes are the default; release 0.1's modes are
  ``accel...`` (the old names are an error that says so); the observation gained ``driver_target_speed``.
* v0, release 0.1: initial release.
"""

from __future__ import annotations

from typing import Any

from kinetosis.envs.drive import ScenarioConfig
from kinetosis.envs.drive_env import build_scenario, make_env_class
from kinetosis.envs.occupants.points import OccupantConfig
from kinetosis.envs.reward import RewardWeights
from kinetosis.envs.vector_entry import make_vector_env

CAR_REWARD_WEIGHTS = RewardWeights(time=-0.001, msdv=-0.01, comfort=-0.002, lane=-0.3, energy=-0.3,
                                   speed_excess=-0.1)
"""The car's default weights, calibrated on the speed-limit driver's episode sums (``kinetosis.envs.reward``)."""

DEFAULT_SCENARIO = ScenarioConfig(
    vehicle="car_saloon",
    powertrain="ev_saloon",
    aero="car",
    route="salter_provocation",
    storm="none",
    wind=False,
    deck_motion=False,
    occupants=(
        OccupantConfig(name="driver", seat=0),
        OccupantConfig(name="front_passenger", seat=1),
        OccupantConfig(name="rear_left", seat=2),
        OccupantConfig(name="rear_right", seat=3),
    ),
    action_mode="speed_factor+steer+regen",
    initial_speed_kmh=40.0,
    msdv_axes=("x", "y", "z"),
    comfort_preset="iso_comfort",
    reward=CAR_REWARD_WEIGHTS,
)
"""The car defaults: the Jaguar-XE-like saloon with the I-PACE-like powertrain on ``salter_provocation``."""


def car_scenario(scenario: ScenarioConfig | str | None = None, *, vehicle: str | None = None,
                 powertrain: str | None = None, route: str | None = None, action_mode: str | None = None,
                 occupants: list[OccupantConfig | dict] | None = None, reward: dict | None = None,
                 **overrides: Any) -> ScenarioConfig:
    """The scenario of a CarRoute env (see the module docstring for the arguments)."""
    return build_scenario(scenario, DEFAULT_SCENARIO, vehicle=vehicle, powertrain=powertrain, route=route,
                          action_mode=action_mode, occupants=occupants, reward=reward, **overrides)


CarRouteEnv = make_env_class("CarRouteEnv", "kinetosis/CarRoute-v0", car_scenario, __name__)
"""Gymnasium env ``kinetosis/CarRoute-v0``; see the module docstring."""


car_route_vector_env = make_vector_env(DEFAULT_SCENARIO)
"""``vector_entry_point`` of ``kinetosis/CarRoute-v0``: ``(num_envs, scenario=None, **overrides)``."""
