"""The behaviour-cloning warm start: the cloned policy acts as its demonstrator, reproducibly, and a run with one
trains and resumes like any other."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
import torch
from kinetosis.agents.sb3 import AgentConfig, agent_config_from_mapping, agent_config_mapping, make_model, make_vec_env
from kinetosis.agents.specs import scripted_controller
from kinetosis.envs.config import ConfigError
from kinetosis.training.imitation import demonstrate, imitate, relabel
from kinetosis.training.train import train

DEMONSTRATOR = "baseline:comfort_anchored:jerk_max=0.3"


def config(algo="ppo", imitate_settings=None, n_timesteps=128):
    """Four bus envs of 20-s episodes, small networks."""
    hyper = ({"n_steps": 32, "batch_size": 64, "n_epochs": 2} if algo == "ppo" else
             {"learning_starts": 40, "batch_size": 32, "buffer_size": 2000, "train_freq": 4})
    return AgentConfig(algo=algo, env="kinetosis/BusBridge-v0", scenario="busbridge_1yr_speed",
                       scenario_overrides={"max_episode_seconds": 20.0}, seed=5, n_envs=4, n_timesteps=n_timesteps,
                       policy_kwargs={"net_arch": [32, 32]}, hyperparameters=hyper,
                       eval={"freq": 10_000, "episodes": 2}, checkpoint_freq=10_000,
                       imitate=imitate_settings or {"controller": DEMONSTRATOR, "timesteps": 1600, "epochs": 40,
                                                    "batch_size": 256})


def cloned(algo, imitate_settings=None):
    agent = config(algo, imitate_settings)
    scenario = agent.scenario_config()
    env = make_vec_env(agent, scenario, agent.n_envs, seed=agent.seed)
    model = make_model(agent, env)
    record = imitate(model, env, agent.imitate, scenario, agent.seed)
    return agent, scenario, env, model, record


@pytest.fixture(autouse=True)
def _quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        yield


@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_the_cloned_policy_acts_as_its_demonstrator_on_a_fresh_drive(algo):
    agent, scenario, env, model, record = cloned(algo)
    assert record["demonstration_steps"] == 1600
    assert record["action_mse_after"] < 0.2 * record["action_mse_before"]
    # a drive it has not seen: the demonstrator's own next 400 steps, the policy's deterministic action beside it
    raw, actions, _ = demonstrate(env, agent.imitate.model_copy(update={"timesteps": 400}), scenario)
    predicted, _ = model.predict(env.normalize_obs(raw), deterministic=True)
    untrained = make_model(agent, make_vec_env(agent, scenario, agent.n_envs, seed=agent.seed))
    fresh, _ = untrained.predict(env.normalize_obs(raw), deterministic=True)
    assert np.mean((predicted - actions) ** 2) < 0.25 * np.mean((fresh - actions) ** 2)


def test_cloning_is_reproducible_to_the_bit():
    small = {"controller": DEMONSTRATOR, "timesteps": 400, "epochs": 3, "batch_size": 64, "rounds": 1}
    first, second = cloned("ppo", small)[3].policy.state_dict(), cloned("ppo", small)[3].policy.state_dict()
    for name in first:
        assert torch.equal(first[name], second[name]), name


def test_a_demonstrator_of_another_action_space_is_a_clear_error():
    agent = config(imitate_settings={"controller": "baseline:comfort", "timesteps": 64})
    scenario = agent.scenario_config()
    env = make_vec_env(agent, scenario, agent.n_envs, seed=agent.seed)
    with pytest.raises(ConfigError, match="imitate.controller 'baseline:comfort' drives action mode 'accel'"):
        imitate(make_model(agent, env), env, agent.imitate, scenario, agent.seed)
    with pytest.raises(ConfigError, match="unknown baseline 'gentlest'"):
        scripted_controller("baseline:gentlest", scenario)
    with pytest.raises(ConfigError, match="'jerk_max' must be a number"):
        scripted_controller("baseline:comfort_anchored:jerk_max=low", scenario)


def test_a_run_with_a_warm_start_records_it_and_its_config_round_trips(tmp_path):
    agent = config(n_timesteps=128)
    assert agent_config_from_mapping(agent_config_mapping(agent), "test") == agent
    train(agent, tmp_path / "run", progress_bar=False)
    record = json.loads((tmp_path / "run" / "imitation.json").read_text())
    assert record["action_mse_after"] < record["action_mse_before"]
    assert (tmp_path / "run" / "final" / "model.zip").is_file()
    # the clone is evaluated before the first RL step (eval.freq is far beyond the run), so best/ holds a candidate
    evaluations = np.load(tmp_path / "run" / "eval" / "evaluations.npz")
    assert list(evaluations["timesteps"]) == [0] and evaluations["results"].shape == (1, agent.eval.episodes)
    assert (tmp_path / "run" / "best" / "best_model.zip").is_file()


def test_dagger_rounds_label_the_clones_own_states_and_bring_its_actions_closer_there():
    """Ross et al. (2011): after a round the policy has been fitted where its own errors take it, so on the drive it
    makes itself its actions are closer to the demonstrator's than those of the plain clone (same seed and data)."""
    plain = {"controller": DEMONSTRATOR, "timesteps": 800, "epochs": 20, "batch_size": 256}
    errors = {}
    for rounds in (0, 1):
        agent, scenario, env, model, record = cloned("ppo", {**plain, "rounds": rounds})
        assert record["demonstration_steps"] == 800 * (1 + rounds)
        visited, labels = relabel(env, model, agent.imitate, scenario)
        predicted, _ = model.predict(env.normalize_obs(visited), deterministic=True)
        errors[rounds] = float(np.mean((predicted - labels) ** 2))
    assert errors[1] < errors[0]
