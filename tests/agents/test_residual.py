"""Residual policies (``AgentConfig.residual``): action 0 is the controller to the bit, the run starts there, the
evaluation adds the policy to the controller as training did, and a residual run resumes exactly."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import torch
from kinetosis.agents.residual import ResidualController, combine
from kinetosis.agents.sb3 import (
    AgentConfig,
    agent_config_from_mapping,
    agent_config_mapping,
    load_model,
    make_model,
    make_vec_env,
)
from kinetosis.agents.specs import scripted_controller
from kinetosis.envs.config import ConfigError
from kinetosis.training.evaluate import load_run_policy
from kinetosis.training.train import EVAL_SEED_OFFSET, train
from pydantic import ValidationError

BASE = "baseline:comfort_anchored:jerk_max=0.3,regen_share=1"
TINY = {"ppo": {"n_steps": 32, "batch_size": 32, "n_epochs": 2},
        "sac": {"learning_starts": 40, "batch_size": 32, "buffer_size": 2000, "train_freq": 4}}


def config(algo: str = "ppo", **changes) -> AgentConfig:
    """Two car envs (speed factor, steering, regen share) of 3-s episodes, small networks, raw observations."""
    return AgentConfig.model_validate({
        "algo": algo, "env": "kinetosis/CarRoute-v0", "scenario": "carroute_salter",
        "scenario_overrides": {"max_episode_seconds": 3.0}, "seed": 4, "n_envs": 2, "n_timesteps": 256,
        "policy_kwargs": {"net_arch": [16, 16]}, "normalize": None, "hyperparameters": TINY[algo],
        "eval": {"freq": 10_000, "episodes": 2}, "checkpoint_freq": 64,
        "residual": {"controller": BASE, "scale": 0.5}, **changes})


@pytest.fixture(autouse=True)
def _quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        yield


def first_episode_returns(env, act) -> np.ndarray:
    """Each sub-env's first episode return, driven by ``act(observation)`` (a controller's or a model's)."""
    observation = env.reset()
    returns, running = np.zeros(env.num_envs), np.ones(env.num_envs, dtype=bool)
    while running.any():
        observation, reward, done, _ = env.step(act(observation))
        returns += np.where(running, reward, 0.0)
        running &= ~done
    return returns


def test_the_sum_is_scaled_and_clipped_to_the_action_bounds():
    out = combine(np.array([[0.9, -0.2, 0.0]], dtype=np.float32), np.array([[1.0, -1.0, 0.4]]), 0.5)
    np.testing.assert_allclose(out, [[1.0, -0.7, 0.2]], rtol=0, atol=1e-7)
    assert out.dtype == np.float32


def test_a_zero_residual_drives_as_its_controller_to_the_bit_through_resets():
    agent = config()
    scenario = agent.scenario_config()
    wrapped = make_vec_env(agent, scenario, 3, seed=7)
    plain = make_vec_env(agent.model_copy(update={"residual": None}), scenario, 3, seed=7)
    controller = scripted_controller(BASE, scenario)
    seen, observation = wrapped.reset(), plain.reset()
    np.testing.assert_array_equal(seen, observation)
    controller.reset(3)
    ends = 0
    for _ in range(70):  # 3-s episodes of 30 steps: every env ends and restarts twice
        seen, seen_reward, seen_done, _ = wrapped.step(np.zeros((3, 3), dtype=np.float32))
        observation, reward, done, _ = plain.step(controller.act(observation))
        if done.any():
            controller.reset(3, mask=done)
        np.testing.assert_array_equal(seen, observation)
        np.testing.assert_array_equal(seen_reward, reward)
        np.testing.assert_array_equal(seen_done, done)
        ends += int(done.sum())
    assert ends == 6


@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_a_fresh_residual_model_acts_zero_where_a_plain_one_does_not(algo):
    agent = config(algo)
    scenario = agent.scenario_config()
    residual = make_model(agent, make_vec_env(agent, scenario, 2, seed=0))
    observation = np.random.default_rng(0).normal(size=(50, *residual.observation_space.shape)).astype(np.float32)
    plain_agent = agent.model_copy(update={"residual": None})
    plain = make_model(plain_agent, make_vec_env(plain_agent, scenario, 2, seed=0))
    np.testing.assert_array_equal(residual.predict(observation, deterministic=True)[0], 0.0)
    assert np.abs(plain.predict(observation, deterministic=True)[0]).max() > 1e-4


@pytest.mark.slow
def test_the_run_starts_as_its_controller_and_evaluates_as_it_trained(tmp_path):
    agent = config(n_timesteps=256)
    scenario = agent.scenario_config()
    run = tmp_path / "run"
    train(agent, run, progress_bar=False)
    plain_agent = agent.model_copy(update={"residual": None})
    eval_seed = agent.seed + EVAL_SEED_OFFSET
    controller = scripted_controller(BASE, scenario)
    controller.reset(2)
    by_controller = first_episode_returns(make_vec_env(plain_agent, scenario, 2, seed=eval_seed), controller.act)
    # the evaluation before the first step is of action 0: the controller's own episodes (SB3's evaluate_policy
    # sums the float32 rewards in float32)
    first = np.load(run / "eval" / "evaluations.npz")["results"][0]
    np.testing.assert_allclose(np.sort(first), np.sort(by_controller), rtol=1e-6, atol=0)
    # the final policy has learnt a non-zero residual; the evaluation adds it to the controller as training did
    policy = load_run_policy(run, scenario, "final")
    assert isinstance(policy, ResidualController)
    policy.reset(2)
    evaluated = first_episode_returns(make_vec_env(plain_agent, scenario, 2, seed=eval_seed), policy.act)
    model = load_model("ppo", run / "final" / "model.zip")
    as_trained = first_episode_returns(make_vec_env(agent, scenario, 2, seed=eval_seed),
                                       lambda obs: model.predict(obs, deterministic=True)[0])
    np.testing.assert_array_equal(evaluated, as_trained)
    assert not np.array_equal(evaluated, by_controller)


@pytest.mark.slow
def test_an_interrupted_residual_run_resumes_to_the_uninterrupted_model(tmp_path, sigint_at):
    agent = config()
    train(agent, tmp_path / "straight", progress_bar=False)
    assert train(agent, tmp_path / "broken", progress_bar=False, callbacks=[sigint_at(100)]).interrupted
    train(agent, tmp_path / "broken", resume=True, progress_bar=False)  # the controller's state came back too
    straight = load_model("ppo", tmp_path / "straight" / "final" / "model.zip").policy.state_dict()
    again = load_model("ppo", tmp_path / "broken" / "final" / "model.zip").policy.state_dict()
    for name in straight:
        assert torch.equal(straight[name], again[name]), name


def test_the_residual_section_round_trips_and_bad_settings_name_the_field():
    agent = config()
    assert agent_config_from_mapping(agent_config_mapping(agent), "x") == agent
    with pytest.raises(ValidationError, match="imitate and residual cannot be combined"):
        config(imitate={"controller": BASE})
    for scale in (0.0, 2.5):
        with pytest.raises(ValidationError, match="residual.scale"):
            config(residual={"controller": BASE, "scale": scale})
    broken = config(residual={"controller": "baseline:nobody"})
    with pytest.raises(ConfigError, match="residual.controller: .*unknown baseline 'nobody'"):
        make_vec_env(broken, broken.scenario_config(), 2, seed=0)
    raw_mode = config(residual={"controller": "baseline:speed_limit"})
    with pytest.raises(ConfigError, match="residual.controller 'baseline:speed_limit' drives action mode"):
        make_vec_env(raw_mode, raw_mode.scenario_config(), 2, seed=0)
