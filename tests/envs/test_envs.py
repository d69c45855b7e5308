"""Acceptance of the registered kinetosis environments (issue 5).

Checked against independent references: Gymnasium's and SB3's env checkers, the env docstrings' tables,
N single envs seeded alike (for the vector forms), the comfort library's offline weighting and MSDV, and
the reward's defining sum recomputed here.
"""

from __future__ import annotations

import re
import warnings

import gymnasium as gym
import kinetosis.envs  # noqa: F401  (registers the ids)
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from kinetosis.envs import bus_bridge, car_route
from kinetosis.envs.comfort.metrics import msdv as offline_msdv
from kinetosis.envs.comfort.weighting import weight
from kinetosis.envs.config import ConfigError
from kinetosis.envs.drive import ACTION_NAMES, TERMINATION_REASONS
from kinetosis.envs.drive_env import DriveVectorEnv
from kinetosis.envs.reward import REWARD_TERMS
from kinetosis.envs.sb3_vec_env import DriveSB3VecEnv
from stable_baselines3.common.env_checker import check_env as sb3_check_env

ENV_IDS = ("kinetosis/BusBridge-v0", "kinetosis/CarRoute-v0")
MODULES = {"kinetosis/BusBridge-v0": bus_bridge, "kinetosis/CarRoute-v0": car_route}
ACTION_MODES = {"kinetosis/BusBridge-v0": ("speed_factor", "speed_factor+steer", "accel", "accel+steer"),
                "kinetosis/CarRoute-v0": ("speed_factor", "speed_factor+steer", "speed_factor+steer+regen", "accel",
                                          "accel+steer", "accel+steer+regen")}
SHORT = {"max_episode_seconds": 3.0}


def _random_actions(space: gym.spaces.Box, n_steps: int, seed: int, n_envs: int | None = None) -> np.ndarray:
    rng = np.random.default_rng(seed)
    shape = (n_steps, *space.shape) if n_envs is None else (n_steps, n_envs, *space.shape)
    return rng.uniform(-1.0, 1.0, shape).astype(np.float32)


def _rollout(env: gym.Env, seed: int, actions: np.ndarray) -> tuple[np.ndarray, ...]:
    """Observations, rewards, terminated, truncated of a single env; reset (unseeded) when an episode ends."""
    observation, _ = env.reset(seed=seed)
    observations, rewards, terminations, truncations = [observation], [], [], []
    for action in actions:
        observation, reward, terminated, truncated, _ = env.step(action)
        observations.append(observation)
        rewards.append(reward)
        terminations.append(terminated)
        truncations.append(truncated)
        if terminated or truncated:
            observation, _ = env.reset()
            observations.append(observation)
    return np.array(observations), np.array(rewards), np.array(terminations), np.array(truncations)


# ---------------------------------------------------------------------------------------------- checkers
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_and_sb3_checkers_pass_without_warnings(env_id):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gym.make(env_id, **SHORT).unwrapped)
        sb3_check_env(gym.make(env_id, **SHORT), warn=True)


def _docstring_table(doc: str, section: str) -> list[list[str]]:
    body = doc.split(f"## {section}")[1].split("\n## ")[0]
    rows = [line for line in body.splitlines() if line.startswith("|")]
    return [[cell.strip() for cell in row.strip("|").split("|")] for row in rows[2:]]


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_spaces_match_the_docstring_tables(env_id):
    env = gym.make(env_id, action_mode="speed_factor+steer")
    simulation = env.unwrapped.simulation
    action_rows = _docstring_table(MODULES[env_id].__doc__, "Action Space")
    assert tuple(row[1] for row in action_rows[:2]) == ACTION_NAMES["speed_factor+steer"]
    assert env.action_space == gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
    # the observation table lives in the bus docstring (the car's refers to it)
    rows = _docstring_table(bus_bridge.__doc__, "Observation Space")
    documented = []
    for row in rows:
        names = [name.strip() for name in row[0].split(",")]
        widths = [simulation.config.preview_points if w.strip() == "K" else int(w) for w in row[1].split(",")]
        documented += list(zip(names, widths, [row[2]] * len(names), [row[3]] * len(names), strict=True))
    layout = simulation.observation_layout()
    assert [(name, width) for name, width, _, _ in documented] == [(f.name, f.width) for f in layout]
    for (_, _, unit, scale), field in zip(documented, layout, strict=True):
        assert unit == field.unit
        if re.fullmatch(r"[0-9.]+", scale):
            assert float(scale) == field.scale
    width = sum(f.width for f in layout)
    stated = re.search(r"D = 17 \+ 3K \(K = preview_points, default 12 → D = (\d+)\)", bus_bridge.__doc__)
    assert int(stated.group(1)) == width == 17 + 3 * 12
    assert env.observation_space.shape == (width,)


# ---------------------------------------------------------------------------------------------- determinism
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_same_seed_same_trajectory_to_the_bit(env_id):
    env_a, env_b = gym.make(env_id, **SHORT), gym.make(env_id, **SHORT)
    actions = _random_actions(env_a.action_space, 40, seed=3)
    first, second = _rollout(env_a, 11, actions), _rollout(env_b, 11, actions)
    for a, b in zip(first, second, strict=True):
        np.testing.assert_array_equal(a, b)
    other = _rollout(gym.make(env_id, **SHORT), 12, actions)
    assert not np.array_equal(first[0], other[0])  # another seed, another road


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("num_envs", [1, 8])
def test_vector_env_equals_single_envs_seeded_alike_through_autoreset(env_id, num_envs):
    # a tight lane margin with random steering ends episodes at different steps; the 2-s cap ends the rest
    overrides = {"max_episode_seconds": 2.0, "action_mode": "speed_factor+steer", "termination": {"lane_margin": 0.02}}
    vector = gym.make_vec(env_id, num_envs=num_envs, **overrides)
    assert isinstance(vector.unwrapped, DriveVectorEnv)
    n_steps = 45
    actions = _random_actions(vector.single_action_space, n_steps, seed=5, n_envs=num_envs)
    observation, _ = vector.reset(seed=100)
    observations, rewards, terminations = [observation], [], []
    for step in range(n_steps):
        observation, reward, terminated, truncated, _ = vector.step(actions[step])
        observations.append(observation)
        rewards.append(reward)
        terminations.append(terminated)
    observations, rewards, terminations = np.array(observations), np.array(rewards), np.array(terminations)
    ends = 0
    for i in range(num_envs):
        env = gym.make(env_id, **overrides)
        observation, _ = env.reset(seed=100 + i)
        # next-step autoreset: the step after an end resets (its action ignored, reward 0)
        expected_obs, expected_reward, done = [observation], [], False
        for step in range(n_steps):
            if done:
                observation, _ = env.reset()
                reward, done = 0.0, False
            else:
                observation, reward, terminated, truncated, _ = env.step(actions[step, i])
                done = terminated or truncated
                ends += done
            expected_obs.append(observation)
            expected_reward.append(reward)
        np.testing.assert_array_equal(observations[:, i], np.array(expected_obs))
        np.testing.assert_array_equal(rewards[:, i], np.array(expected_reward))
    assert ends >= 2 * num_envs  # every env went through at least one autoreset
    if num_envs == 8:
        assert len({int(np.argmax(terminations[:, i])) for i in range(num_envs)}) > 1  # ends at different steps


def test_sb3_vec_env_resets_in_the_same_step_like_single_envs():
    env_id, overrides = "kinetosis/CarRoute-v0", {"max_episode_seconds": 1.0}
    config = car_route.car_scenario(**overrides)
    vec_env = DriveSB3VecEnv(config, 3, seed=40)
    n_steps = 23
    actions = _random_actions(vec_env.action_space, n_steps, seed=8, n_envs=3)
    observation = vec_env.reset()
    singles = [gym.make(env_id, **overrides) for _ in range(3)]
    expected = np.array([env.reset(seed=40 + i)[0] for i, env in enumerate(singles)])
    np.testing.assert_array_equal(observation, expected)
    ends = 0
    for step in range(n_steps):
        observation, reward, done, infos = vec_env.step(actions[step])
        ends += int(done.sum())
        for i, env in enumerate(singles):
            single_obs, single_reward, terminated, truncated, _ = env.step(actions[step, i])
            assert reward[i] == np.float32(single_reward)
            assert done[i] == (terminated or truncated)
            if done[i]:
                np.testing.assert_array_equal(infos[i]["terminal_observation"], single_obs)
                assert infos[i]["TimeLimit.truncated"] == (truncated and not terminated)
                single_obs, _ = env.reset()
            np.testing.assert_array_equal(observation[i], single_obs)
    assert ends >= 2 * 3  # the 1-s cap ends each episode after at most 10 steps: twice or more in 23 steps


# ---------------------------------------------------------------------------------------------- reward
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_reward_is_the_weighted_sum_of_its_named_terms(env_id):
    weights = {"progress": 2.0, "time": -0.3, "msdv": -7.0, "comfort": -0.2, "lane": -1.5, "energy": -0.4,
               "speed_excess": -0.6, "terminal": -9.0, "occupant_rule": "mean"}
    env = gym.make(env_id, reward=weights, **SHORT)
    env.reset(seed=1)
    for action in _random_actions(env.action_space, 20, seed=2):
        _, reward, terminated, truncated, info = env.step(action)
        terms = info["reward_terms"]
        assert tuple(terms) == REWARD_TERMS
        assert reward == pytest.approx(sum(weights.get(name, 0.0) * terms[name] for name in REWARD_TERMS), rel=1e-12,
                                       abs=1e-15)
        if terminated or truncated:
            break


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_misspelled_reward_weight_is_an_error(env_id):
    with pytest.raises(ConfigError, match="msdvv"):
        gym.make(env_id, reward={"msdvv": -1.0})


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_msdv_term_summed_equals_offline_msdv_of_the_logged_seat_signals(env_id):
    env = gym.make(env_id, record_signals=True, max_episode_seconds=4.0, reward={"occupant_rule": "sum"})
    simulation = env.unwrapped.simulation
    env.reset(seed=4)
    axes = ["xyz".index(axis) for axis in simulation.config.msdv_axes]
    signals, term_sum = [], 0.0
    for action in _random_actions(env.action_space, 40, seed=6):
        _, _, terminated, truncated, info = env.step(action)
        signals.append(info["occupant_signals"][:, 0][:, axes])  # seat surface, msdv axes: (M, axes, k)
        term_sum += info["reward_terms"]["msdv"]
        if terminated or truncated:
            break
    record = np.concatenate(signals, axis=-1)
    assert record.shape[-1] == 40 * simulation.n_substeps
    offline = offline_msdv(weight(record, simulation.fs, "Wf"), simulation.fs) ** 2  # (M, axes)
    assert term_sum > 0
    assert term_sum == pytest.approx(offline.sum(), rel=1e-9)
    np.testing.assert_allclose(info["msdv"], np.sqrt(offline.sum(axis=-1)), rtol=1e-9)


# ---------------------------------------------------------------------------------------------- robustness
@pytest.mark.parametrize(("env_id", "mode"), [(env_id, mode) for env_id in ENV_IDS for mode in ACTION_MODES[env_id]])
def test_long_random_action_episodes_stay_finite(env_id, mode):
    env = gym.make(env_id, action_mode=mode, max_episode_seconds=40.0,
                   termination={"lane_margin": 50.0})  # random steering must not end the episode at once
    observation, _ = env.reset(seed=9)
    steps = 0
    for action in _random_actions(env.action_space, 400, seed=10):
        observation, reward, terminated, truncated, info = env.step(action)
        steps += 1
        assert np.all(np.isfinite(observation)) and np.isfinite(reward)
        assert all(np.isfinite(value) for value in info["reward_terms"].values())
        if terminated or truncated:
            break
    assert steps >= 100
    assert info["termination_reason"] in TERMINATION_REASONS


def test_regen_mode_needs_a_regenerative_powertrain():
    with pytest.raises(ValueError, match="regenerative"):
        gym.make("kinetosis/BusBridge-v0", action_mode="speed_factor+steer+regen")


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_physics_blowup_ends_the_episode_with_a_reason(env_id):
    env = gym.make(env_id, **SHORT)
    env.reset(seed=0)
    simulation = env.unwrapped.simulation
    simulation.chassis_state[0, -1] = np.nan  # a diverged state, as a numerical blow-up leaves it
    observation, reward, terminated, truncated, info = env.step(np.zeros(env.action_space.shape, np.float32))
    assert terminated and not truncated
    assert info["termination_reason"] == "physics_blowup"
    assert info["reward_terms"]["terminal"] == 1.0
    assert np.all(np.isfinite(observation))
    for column, value in ((-1, 1e9), (simulation.speed_column, 150.0)):  # beyond max_abs_state, max_speed
        env.reset()
        simulation.chassis_state[0, column] = value
        observation, _, terminated, _, info = env.step(np.zeros(env.action_space.shape, np.float32))
        assert terminated and info["termination_reason"] == "physics_blowup"
        assert np.all(np.isfinite(observation))


def test_action_of_the_wrong_shape_is_an_error_naming_the_mode():
    env = gym.make("kinetosis/CarRoute-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="speed_factor\\+steer\\+regen"):
        env.step(np.zeros(2, np.float32))


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_step_after_the_episode_ended_is_an_error_until_reset(env_id):
    """Guards issue 16, defect 9: a step after `terminated` kept simulating and paid the terminal penalty again."""
    env = gym.make(env_id, **SHORT)
    env.reset(seed=0)
    env.unwrapped.simulation.chassis_state[0, -1] = np.nan  # ends the episode (physics blow-up)
    action = np.zeros(env.action_space.shape, np.float32)
    assert env.step(action)[2]
    with pytest.raises(gym.error.ResetNeeded, match="after the episode ended"):
        env.step(action)
    env.reset()
    for _ in range(30):  # 3 s: truncated at the time cap, and then the same
        *_, terminated, truncated, _ = env.step(action)
    assert truncated and not terminated
    with pytest.raises(gym.error.ResetNeeded):
        env.step(action)


def test_a_nan_action_is_an_error_naming_the_action_not_the_shape():
    """Guards issue 16, defect 9: a NaN action was reported as a wrong shape."""
    env = gym.make("kinetosis/CarRoute-v0", action_mode="speed_factor+steer")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action must be finite: vehicle 0, steer_correction is nan$"):
        env.step(np.array([0.0, np.nan], np.float32))


def test_baseline_driver_completes_the_car_route_in_lane():
    info, worst_offset, length = _drive_baseline("kinetosis/CarRoute-v0", "salter_provocation")
    assert info["termination_reason"] == "route_end"
    assert info["position"] == pytest.approx(length, abs=3.0)
    assert worst_offset < 0.5 * 1.5  # half the lane margin

def _drive_baseline(env_id: str, route: str) -> tuple[dict, float, float]:
    env = gym.make(env_id, route=route, max_episode_seconds=3000.0)
    simulation = env.unwrapped.simulation
    env.reset(seed=0)
    worst_offset = 0.0
    while True:
        _, _, terminated, truncated, info = env.step(simulation.baseline_action()[0].astype(np.float32))
        worst_offset = max(worst_offset, abs(info["lateral_offset"]))
        if terminated or truncated:
            return info, worst_offset, simulation.route.length


@pytest.mark.slow
@pytest.mark.parametrize(("env_id", "route"), [("kinetosis/BusBridge-v0", "bjornafjorden")]
                         + [("kinetosis/CarRoute-v0", route) for route in
                            ("choice_long_smooth", "choice_rough_shortcut", "choice_short_curvy")])
def test_baseline_driver_completes_shipped_routes_in_lane(env_id, route):
    info, worst_offset, length = _drive_baseline(env_id, route)
    assert info["termination_reason"] == "route_end"
    assert info["position"] == pytest.approx(length, abs=5.0)
    assert worst_offset < 0.5 * 1.5  # half the lane margin
