"""``kinetosis/BusBridge-v0``: an intercity bus crosses the Bjørnafjorden floating bridge in a storm.

## Description

The 13-DOF intercity bus (sprung body heave/roll/pitch, two axles, lateral and yaw motion, four
occupants on sprung seats; ``configs/vehicles/bus_intercity.yaml``) drives the ``bjornafjorden``
route: a 1.5 km approach, the ≈ 5 km curved floating bridge and a 1.5 km exit. Wind (mean, N400
turbulence along the path, aerodynamic loads from ``configs/aero/coach.yaml``), the moving bridge
deck (vertical, lateral and roll modes per storm) and an ISO 8608 road excite it. The policy shapes the
speed profile as a share of the driver model's own look-ahead target speed (and may correct its steering); the
baseline driver model steers (a 25 m preview pure-pursuit path follower) and tracks the speed. Occupants'
ISO 2631-1 weighted accelerations are metered at every 5 ms physics sample.

## Action Space

``Box(-1, 1, (A,), float32)``; A = 1 in ``action_mode="speed_factor"`` (the default), 2 in ``"speed_factor+steer"``.

| index | name | mapping |
|---|---|---|
| 0 | speed_factor | f = lo + (hi − lo)(a + 1)/2 (lo = speed_factor_min 0.7, hi = speed_factor_max 1) times the driver model's look-ahead target speed (speed limits, curve speed √(a_y,max/|κ|), braking for what lies ahead), tracked by the driver's own PI speed loop with its acceleration and jerk limits; a = +1 with hi = 1 is the speed-limit driver, bit for bit |
| 1 | steer_correction | added to the driver model's road-wheel angle: a · steer_correction_max (0.02 rad) |

The raw control stays available as ``action_mode="accel"`` / ``"accel+steer"`` (release 0.1's ``"speed"`` /
``"speed+steer"``): action 0 is then the target acceleration, a ≥ 0 → a · accel_max (1.5 m/s²), a < 0 → a ·
decel_max (3 m/s²). With it PPO learned to crawl (the README's learning section says why); the speed_factor
modes cannot stop the bus and cannot ask for more than the limits allow. ``simulation.driver_target_speed()``
reads the driver's target without advancing anything, and the observation carries it.

## Observation Space

``Box(-inf, inf, (D,), float32)``, D = 17 + 3K (K = preview_points, default 12 → D = 53). Each field is its
physical value divided by the scale:

| field | width | unit | scale | meaning |
|---|---|---|---|---|
| speed | 1 | m/s | 30 | forward speed v_x |
| accel_x, accel_y | 1, 1 | m/s² | 3 | CoG acceleration (last physics sample) |
| lateral_offset | 1 | m | 1 | e_y, left of the lane centre positive |
| heading_error | 1 | rad | 0.1 | e_ψ |
| yaw_rate | 1 | rad/s | 0.2 | ω_z |
| preview_curvature | K | 1/m | 0.005 | route curvature at 0, 25, 50, … m ahead |
| preview_speed_limit | K | m/s | 30 | speed limit at those points |
| preview_roughness | K | - | 7 | log4(G_d(n0)/G_d,A(n0)): 0 = class A … 7 = class H |
| wind_speed | 1 | m/s | 30 | wind at the vehicle |
| wind_direction | 2 | - | 1 | sin, cos of the wind angle relative to the heading |
| msdv | 1 | m/s^1.5 | 10 | ISO 2631-1 MSDV so far (Wf, seat, msdv_axes), worst occupant |
| comfort_rms | 1 | m/s² | 1 | running total value a_v (τ = 1 s), worst occupant |
| state_of_charge | 1 | - | 1 | battery SoC (1 for the diesel coach) |
| distance_to_go | 1 | m | route length | |
| elapsed_time | 1 | s | max_episode_seconds | |
| driver_target_speed | 1 | m/s | 30 | the driver model's look-ahead target speed, which speed_factor scales |
| driver_command | 1 | m/s² | 3 | the driver's speed loop: its last acceleration command (its jerk limit ramps from it) |
| driver_speed_integral | 1 | m | 10 | the driver's speed loop: its integral of the speed error |

## Rewards

``reward = Σ_i w_i · term_i`` (``kinetosis.envs.reward``); every term is in ``info["reward_terms"]``:
progress (km), time (s), msdv (ΔMSDV², m²/s³, aggregated over occupants by ``occupant_rule``), comfort
(Δ∫a_v² dt, m²/s³), lane (∫e_y² dt), energy (net MJ), speed_excess (∫max(v − v_limit, 0)² dt) and terminal
(1 on a failure). Weights are the ``reward`` field of the scenario (``RewardWeights``); a ``reward``
mapping overrides only the weights it names.

Default weights: progress +1, time −0.002, msdv −0.3, comfort −0.001, lane −0.04, energy −0.02 (diesel fuel
energy), speed_excess −1, terminal −10, occupants' worst. They make each weighted term's episode sum about a
tenth of the progress gain for the speed-limit driver (so that arriving beats stopping), whose measured sums (seed 0) are: progress 8.50 km, time 383 s,
msdv 2.97 m²/s³, comfort 639 m²/s³, lane 19.5 m² s, energy 48.2 MJ, speed_excess 0.90 m²/s
(``benchmarks/bench_envs.py --reward-sums``; the method is in ``kinetosis.envs.reward``).

Sickness-model terms: svc_msi (ΔMSI of the 6-DOF SVC model, %) and salter_misc (ΔMISC of Salter et al.'s
vision–motion model), weight 0 and meters off by default; ``sickness={"svc": {...}, "salter": {...}}`` turns
them on (``kinetosis.envs.sickness.occupant_meters``: parameters, cabin, gaze task, vision refresh, seat-fixed
or head–neck motion), and then ``info["svc_msi"]``, ``info["salter_misc"]`` and ``info["salter_time_to_misc6"]``
hold each occupant's MSI [%], MISC and time to MISC 6 [s] (NaN until reached), and
``info["salter_floor_interval_share"]`` and ``info["salter_floor_misc_share"]`` the share (0–1) of 2-s intervals
whose Salter denominator was floored and of MISC they carry (``kinetosis.envs.sickness.salter``).

## Starting State

At static equilibrium on the lane centre at the route start, at ``initial_speed_kmh`` (60 km/h); a fresh
road, turbulence and deck-motion realisation per episode, drawn from the episode's seed.

## Episode End

Termination: the route's end (success); lane departure (|e_y| > 1.5 m), a wheel without vertical load over a
whole policy step (lift-off), roll beyond 0.15 rad (rollover) or a physics blow-up (failures, terminal penalty).
``info["termination_reason"]`` names it. Truncation: ``max_episode_seconds`` (1200 s), applied by the env
itself (no ``TimeLimit`` is registered, so the cap follows the scenario; ``max_episode_steps`` adds one). A ``step``
after the episode ended raises ``gymnasium.error.ResetNeeded`` until ``reset``.

## Arguments

``gym.make("kinetosis/BusBridge-v0", storm="1_year", wind=True, road_class=None, action_mode="speed_factor",
occupants=None, reward=None, scenario=None, record_signals=False, render_mode=None, **overrides)``: ``storm`` is ``none``,
``1_year``, ``2_year`` or a storm YAML path; ``occupants`` a list of ``OccupantConfig`` mappings;
``reward`` a mapping of weights; ``scenario`` a scenario name/path to start from; any other
``ScenarioConfig`` field may be overridden by keyword (a misspelled one is an error).
``gym.make_vec("kinetosis/BusBridge-v0", num_envs=N)`` gives the native batched vector env.
``env.unwrapped.scenario`` is the resolved ``ScenarioConfig``.

## Rendering

``render_mode="rgb_array"``: ``render()`` returns a 960 × 540 RGB frame (uint8) of the drive: the plan view
around the bus (route coloured by speed limit, bridge span shaded, wind arrow), the route map, a side view
of the body's heave and pitch with the seats, and each occupant's running a_v (coloured by its ISO 2631-1
Annex C band), MSDV so far and vomiting incidence (``kinetosis.envs.render``). ``"human"`` shows the same
frames in a window at ``metadata["render_fps"]`` (10 fps: simulated time). Gymnasium's ``RecordVideo``
makes a clip (it needs moviepy). With ``render_mode=None`` (the default) ``render()`` returns None.

## Version History

* v0, release 0.3: the observation gained the driver's speed-loop state, ``driver_command`` and
  ``driver_speed_integral`` (D = 53): the next step's acceleration under a speed factor depends on it, and without it
  a policy could not tell where the loop's jerk-limited ramp stood.
* v0, release 0.2: the driver-anchored ``speed_factor`` action modes are the default; release 0.1's modes are
  ``accel``/``accel+steer`` (the old names are an error that says so); the observation gained
  ``driver_target_speed`` (D = 51).
* v0, release 0.1: initial release.
"""

from __future__ import annotations

from typing import Any

from kinetosis.envs.drive import ScenarioConfig
from kinetosis.envs.drive_env import build_scenario, make_env_class
from kinetosis.envs.occupants.points import OccupantConfig
from kinetosis.envs.vector_entry import make_vector_env

DEFAULT_SCENARIO = ScenarioConfig()
"""The bus defaults: ``bus_intercity`` with the diesel coach powertrain on ``bjornafjorden`` in the 1-year storm."""


def bus_scenario(scenario: ScenarioConfig | str | None = None, *, storm: str | None = None,
                 wind: bool | None = None, road_class: str | None = None, action_mode: str | None = None,
                 occupants: list[OccupantConfig | dict] | None = None, reward: dict | None = None,
                 **overrides: Any) -> ScenarioConfig:
    """The scenario of a BusBridge env (see the module docstring for the arguments)."""
    return build_scenario(scenario, DEFAULT_SCENARIO, storm=storm, wind=wind, road_class=road_class,
                          action_mode=action_mode, occupants=occupants, reward=reward, **overrides)


BusBridgeEnv = make_env_class("BusBridgeEnv", "kinetosis/BusBridge-v0", bus_scenario, __name__)
"""Gymnasium env ``kinetosis/BusBridge-v0``; see the module docstring."""


bus_bridge_vector_env = make_vector_env(DEFAULT_SCENARIO)
"""``vector_entry_point`` of ``kinetosis/BusBridge-v0``: ``(num_envs, scenario=None, **overrides)``."""
