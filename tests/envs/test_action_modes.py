"""The driver-anchored action modes (speed_factor...) against the raw-control modes (accel...) they extend.

The references are independent of the code under test: the accel modes driven by the simulation's own
speed-limit driver (``baseline_action``), the factor's closed form, and the powertrain's energy books.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from kinetosis.agents.controllers import driving_scenario, make_baseline
from kinetosis.agents.search import run_episodes
from kinetosis.envs.bus_bridge import bus_scenario
from kinetosis.envs.car_route import car_scenario
from kinetosis.envs.config import ConfigError
from kinetosis.envs.drive import ACTION_NAMES, DriveSimulation, accel_mode, speed_factor

# accel_max and decel_max powers of two: the accel modes' action = command / limit, then limit · action, is exact,
# so the raw-control run applies the driver's command to the last bit
EXACT_LIMITS = {"accel_max": 2.0, "decel_max": 4.0}


def _drive(scenario, actions_for, n_steps: int, seed: int = 7):
    """Observations, rewards, reward terms and energy books of ``n_steps`` steps of one vehicle."""
    simulation = DriveSimulation(scenario, 1)
    observations = [simulation.reset(np.ones(1, dtype=bool), [np.random.SeedSequence(seed)])]
    rewards, terms = [], []
    for _ in range(n_steps):
        result = simulation.step(actions_for(simulation))
        observations.append(result.observation)
        rewards.append(result.reward)
        terms.append(np.array([value for value in result.reward_terms.values()]))
    return np.array(observations), np.array(rewards), np.array(terms), simulation.powertrain_state.copy()


@pytest.mark.parametrize("scenario", [
    car_scenario(action_mode="speed_factor+steer+regen", **EXACT_LIMITS),
    bus_scenario(action_mode="speed_factor", **EXACT_LIMITS),
], ids=["car", "bus"])
def test_factor_plus_one_is_the_speed_limit_driver_to_the_bit(scenario):
    # 60 s: the car brakes into its first bend (300 m) and speeds up to 60 km/h after it; the bus accelerates from
    # 60 to 80 km/h
    n_steps = 600
    plus_one = np.zeros((1, len(ACTION_NAMES[scenario.action_mode])))
    plus_one[:, 0] = 1.0
    anchored = _drive(scenario, lambda simulation: plus_one, n_steps)
    raw = _drive(scenario.model_copy(update={"action_mode": accel_mode(scenario.action_mode)}),
                 lambda simulation: simulation.baseline_action(), n_steps)
    for a, b in zip(anchored, raw, strict=True):
        np.testing.assert_array_equal(a, b)
    speeds = anchored[0][:, 0, 0] * 30.0
    assert speeds.max() - speeds.min() > 4.0  # the driver changed speed: the test compared real speed control


@given(st.floats(0.05, 2.0), st.floats(0.01, 1.0), st.lists(st.floats(-1.0, 1.0), min_size=1, max_size=50))
def test_the_factor_never_exceeds_hi_and_spans_lo_to_hi(lo, width, actions):
    hi = lo + width
    factor = speed_factor(np.array(actions), lo, hi)
    assert np.all(factor <= hi) and np.all(factor >= lo - 1e-12 * hi)
    assert speed_factor(np.array([1.0]), lo, hi)[0] == hi
    assert speed_factor(np.array([-1.0]), lo, hi)[0] == pytest.approx(lo, rel=1e-12)
    np.testing.assert_allclose(speed_factor(np.array(actions), lo, hi), lo + width * (np.array(actions) + 1) / 2,
                               rtol=1e-12, atol=1e-12)


def test_a_lower_factor_tracks_that_share_of_the_driver_target():
    # on the bus's long approach (limit 80 km/h, no curve) the speed settles at f times the target
    scenario = bus_scenario(action_mode="speed_factor", wind=False, deck_motion=False)
    hold = np.array([[0.0]])  # f = 0.85
    observations, *_ = _drive(scenario, lambda simulation: hold, 600)
    simulation = DriveSimulation(scenario, 1)
    layout = {field.name: i for i, field in enumerate(f for f in simulation.observation_layout() for _ in
                                                             range(f.width))}
    speed = observations[-1, 0, layout["speed"]] * 30.0
    target = observations[-1, 0, layout["driver_target_speed"]] * 30.0
    assert target == pytest.approx(80 / 3.6, rel=1e-6)
    assert speed == pytest.approx(0.85 * target, rel=0.01)


def test_regen_zero_is_regen_first_and_minus_one_all_friction():
    scenario = car_scenario(action_mode="speed_factor+steer+regen", max_episode_seconds=60.0)
    books = {}
    for regen in (0.0, 0.6, -0.5, -1.0):
        action = np.array([[1.0, 0.0, regen]])
        books[regen] = _drive(scenario, lambda simulation, action=action: action, 400)
    for other in (0.6, -0.5):  # every a >= -0.5 is regen first (share min(2 (a + 1), 1))
        for a, b in zip(books[0.0], books[other], strict=True):
            np.testing.assert_array_equal(a, b)
    from kinetosis.envs.vehicles.powertrain import STATE_INDEX

    regenerated = {regen: book[3][0, STATE_INDEX["regen_battery_energy"]] for regen, book in books.items()}
    friction = {regen: book[3][0, STATE_INDEX["friction_energy"]] for regen, book in books.items()}
    assert regenerated[0.0] > 10e3 and regenerated[-1.0] == 0.0  # [J]: the car braked into its first bend
    assert friction[-1.0] > friction[0.0]


def test_the_observation_carries_the_speed_loops_state_that_sets_its_next_command():
    """Under a speed factor the next command is f (k_p v_T − a_p v / v_T [braking]) + k_i I − k_p v, clipped to the
    limits and to ±j_max Δt of the last command: from the observation's own fields (speed, target, command,
    integral) the next command follows, as the driver model computes it."""
    scenario = car_scenario(action_mode="speed_factor+steer+regen", max_episode_seconds=60.0)
    simulation = DriveSimulation(scenario, 2)
    observation = simulation.reset(np.ones(2, dtype=bool), [np.random.SeedSequence(3), np.random.SeedSequence(4)])
    slices = {field.name: i for i, field in enumerate(f for f in simulation.observation_layout() for _ in
                                                      range(f.width))}
    scales = {field.name: field.scale for field in simulation.observation_layout()}
    field = lambda name: observation[:, slices[name]].astype(np.float64) * scales[name]  # noqa: E731
    np.testing.assert_array_equal(field("driver_command"), 0.0)  # a fresh loop
    action = np.array([[0.2, 0.0, 0.0], [-0.5, 0.1, -0.3]])
    largest = 0.0
    for _ in range(80):
        state = np.stack([field("driver_speed_integral"), field("driver_command")], axis=1)
        target, braking = simulation.driver_target_speed()
        factor = speed_factor(action[:, 0], scenario.speed_factor_min, scenario.speed_factor_max)
        _, predicted = simulation.driver.acceleration_numpy(state, field("speed"), target, braking,
                                                            scenario.policy_dt, factor)
        observation = simulation.step(action).observation
        np.testing.assert_allclose(field("driver_command"), predicted, atol=1e-5)  # float32 observation
        np.testing.assert_allclose(field("driver_command"), simulation.driver_state[:, 1], rtol=1e-6, atol=1e-7)
        np.testing.assert_allclose(field("driver_speed_integral"), simulation.driver_state[:, 0], rtol=1e-6,
                                   atol=1e-7)
        largest = max(largest, float(np.abs(field("driver_command")).max()))
    assert largest > 0.5  # the loop moved: m/s²


def test_driver_target_speed_changes_no_state():
    scenario = car_scenario()
    plain, probed = DriveSimulation(scenario, 2), DriveSimulation(scenario, 2)
    for simulation in (plain, probed):
        simulation.reset(np.ones(2, dtype=bool), [np.random.SeedSequence(3), np.random.SeedSequence(4)])
    action = np.array([[0.2, 0.0, 0.0], [-0.5, 0.1, -0.3]])
    for _ in range(50):
        target, braking = probed.driver_target_speed()
        again, _ = probed.driver_target_speed()
        np.testing.assert_array_equal(target, again)
        first, second = plain.step(action), probed.step(action)
        np.testing.assert_array_equal(first.observation, second.observation)
    np.testing.assert_array_equal(plain.driver_state, probed.driver_state)


def test_release_0_1_mode_names_are_an_error_naming_the_new_ones():
    with pytest.raises(ConfigError, match="renamed 'accel\\+steer'"):
        car_scenario(action_mode="speed+steer")


def test_baselines_drive_the_raw_twin_and_meet_the_same_episode():
    anchored = car_scenario(action_mode="speed_factor+steer+regen", max_episode_seconds=20.0)
    raw = anchored.model_copy(update={"action_mode": "accel+steer+regen"})
    controller = make_baseline("comfort", anchored)
    assert driving_scenario(controller, anchored).action_mode == "accel+steer+regen"
    on_anchored = run_episodes(controller, anchored, 2, seed=5)
    on_raw = run_episodes(make_baseline("comfort", raw), raw, 2, seed=5)
    np.testing.assert_array_equal(on_anchored.returns, on_raw.returns)
    with pytest.raises(ValueError, match="other channels"):
        driving_scenario(controller, anchored.model_copy(update={"action_mode": "speed_factor"}))
