"""Training on several routes (``AgentConfig.train_routes``): the envs split over the routes, each priced on its own
reference drive, and a run with them trains and resumes."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from kinetosis.agents.sb3 import AgentConfig, make_vec_env
from kinetosis.agents.search import on_route, route_length
from kinetosis.envs.drive import load_scenario
from kinetosis.training.train import train


def config(**changes) -> AgentConfig:
    """Five car envs of 10-s episodes over the scenario's route (salter_provocation) and urban_loop, small networks."""
    return AgentConfig.model_validate({
        "algo": "ppo", "env": "kinetosis/CarRoute-v0", "scenario": "carroute_salter",
        "scenario_overrides": {"max_episode_seconds": 10.0}, "seed": 3, "n_envs": 5, "n_timesteps": 160,
        "policy_kwargs": {"net_arch": [16]}, "hyperparameters": {"n_steps": 16, "batch_size": 40, "n_epochs": 1},
        "eval": {"freq": 10_000, "episodes": 1}, "checkpoint_freq": 40, "train_routes": ["urban_loop"], **changes})


@pytest.mark.slow
def test_a_scenario_on_another_route_is_priced_on_that_routes_reference_drive():
    moved = on_route(load_scenario("carroute_salter"), "choice_short_curvy")
    shipped = load_scenario("carroute_curvy")  # the same car on that route, its reference measured when it shipped
    assert moved.route == shipped.route
    for field in ("travel_time", "msdv_squared", "comfort_dose"):  # shipped to 4-5 significant figures
        assert getattr(moved.reward_reference, field) == pytest.approx(getattr(shipped.reward_reference, field),
                                                                       rel=2e-4), field
    assert moved.reward_reference.distance == pytest.approx(route_length(moved))


@pytest.mark.slow
def test_the_training_envs_split_over_the_routes_and_each_is_seeded_as_in_one_env():
    agent = config()
    scenario = agent.scenario_config()
    env = make_vec_env(agent, scenario, agent.n_envs, seed=agent.seed, routes=agent.train_routes)
    scenarios = env.get_attr("scenario")
    assert [s.route for s in scenarios] == [scenario.route] * 3 + ["urban_loop"] * 2
    assert scenarios[0].reward_reference == scenario.reward_reference
    assert scenarios[4].reward_reference.distance == pytest.approx(route_length(scenarios[4]))
    # env i is seeded seed + i, as in one env: the salter part's first three envs start as a 3-env batch would
    alone = make_vec_env(agent, scenario, 3, seed=agent.seed)
    np.testing.assert_array_equal(env.venv.reset()[:3], alone.venv.reset())


@pytest.mark.slow
def test_a_run_on_two_routes_trains_and_resumes(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        train(config(), tmp_path / "run", progress_bar=False)
        result = train(config(n_timesteps=240), tmp_path / "run", resume=True, progress_bar=False)
    assert result.num_timesteps >= 240 and (tmp_path / "run" / "final" / "model.zip").is_file()
