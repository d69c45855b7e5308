"""The agent-config file (issue 15): one rl-zoo3 hyperparameter file that kinetosis train and rl-zoo3 both read.

Checked against rl-zoo3 itself: its own reader of the env section, then its train and enjoy on a tiny budget.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys

import pytest
import yaml
from kinetosis.agents.sb3 import (
    ACTIVATIONS,
    ZOO_SECTION_KEYS,
    AgentConfig,
    PPOHyperparameters,
    SACHyperparameters,
    agent_config_from_mapping,
    agent_config_mapping,
    load_agent_config,
)
from kinetosis.envs.config import ConfigError, shipped_config

SHIPPED = ("ppo_busbridge", "ppo_busbridge_quick", "ppo_carroute", "sac_carroute", "sac_busbridge",
           "ppo_carroute_gentle", "sac_carroute_gentle", "ppo_carroute_dagger", "sac_carroute_dagger",
           "ppo_carroute_routes", "ppo_carroute_residual", "ppo_carroute_residual_routes",
           "sac_carroute_residual", "ppo_carroute_residual_wide",
           "ppo_carroute_residual_wide_blind", "sac_carroute_residual_wide_blind")


def test_every_shipped_config_is_checked_here():
    folder = shipped_config("agents", "ppo_carroute.yaml").parent
    assert {path.stem for path in folder.glob("*.yaml")} - {"baselines"} == set(SHIPPED)  # baselines: controllers


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_configs_are_rl_zoo3_files(name):
    document = yaml.safe_load(shipped_config("agents", f"{name}.yaml").read_text())
    config = load_agent_config(name)
    section = document[config.env]
    # what rl-zoo3 passes to the algorithm: every key but its own (n_envs, n_timesteps, normalize, ...)
    algorithm_kwargs = {key for key in section if key not in ZOO_SECTION_KEYS} | {"policy", "policy_kwargs"}
    model = PPOHyperparameters if config.algo == "ppo" else SACHyperparameters
    assert algorithm_kwargs - {"policy", "policy_kwargs"} <= set(model.model_fields)
    assert isinstance(section["policy_kwargs"], dict)  # rl-zoo3 passes a mapping as it is
    assert config.scenario == section["env_kwargs"]["scenario"]


@pytest.mark.parametrize("name", SHIPPED)
def test_the_file_form_round_trips(name):
    config = load_agent_config(name)
    assert agent_config_from_mapping(yaml.safe_load(yaml.safe_dump(agent_config_mapping(config))), "x") == config


def test_an_activation_is_written_in_rl_zoo3s_python_form_and_read_back_without_eval():
    config = AgentConfig.model_validate({**load_agent_config("sac_carroute").model_dump(), "policy_kwargs": {
        "net_arch": [32, 32], "activation_fn": "elu", "log_std_init": -0.5}})
    mapping = agent_config_mapping(config)
    text = mapping["kinetosis/CarRoute-v0"]["policy_kwargs"]
    assert text == "dict(net_arch=[32, 32], log_std_init=-0.5, activation_fn=nn.ELU)"
    import torch.nn as nn  # noqa: F401  (the name rl-zoo3's eval sees)

    assert eval(text)["activation_fn"] is ACTIVATIONS["elu"]  # what rl-zoo3 does with it
    assert agent_config_from_mapping(mapping, "x").policy_kwargs.activation_fn == "elu"


def test_unsafe_or_unknown_expressions_are_errors():
    mapping = agent_config_mapping(load_agent_config("ppo_busbridge_quick"))
    mapping["kinetosis/BusBridge-v0"]["policy_kwargs"] = "dict(net_arch=__import__('os').getcwd())"
    with pytest.raises(ConfigError, match=r"x: kinetosis/BusBridge-v0.policy_kwargs: .*__import__.*not supported"):
        agent_config_from_mapping(mapping, "x")


@pytest.mark.parametrize(("change", "message"), [
    ({"n_step": 32}, r"kinetosis/BusBridge-v0: n_step: Extra inputs are not permitted"),
    ({"frame_stack": 4}, r"frame_stack not supported by kinetosis train"),
    ({"policy_kwargs": {"net_arch": [8], "activation": "tanh"}}, r"policy_kwargs.activation"),
])
def test_errors_name_the_key(tmp_path, change, message):
    mapping = agent_config_mapping(load_agent_config("ppo_busbridge_quick"))
    mapping["kinetosis/BusBridge-v0"].update(change)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(mapping))
    with pytest.raises(ConfigError, match=message):
        load_agent_config(path)


def test_missing_sections_are_errors():
    with pytest.raises(ConfigError, match="exactly one env section.*found 'CartPole-v1'"):
        agent_config_from_mapping({"CartPole-v1": {}, "kinetosis": {"algo": "ppo"}}, "x")
    with pytest.raises(ConfigError, match="no 'kinetosis' section"):
        agent_config_from_mapping({"kinetosis/BusBridge-v0": {"n_timesteps": 10}}, "x")
    with pytest.raises(ConfigError, match="kinetosis: algo"):
        agent_config_from_mapping({"kinetosis/BusBridge-v0": {"n_timesteps": 10}, "kinetosis": {}}, "x")


def test_rl_zoo3_defaults_hold_for_absent_keys():
    config = agent_config_from_mapping({"kinetosis/CarRoute-v0": {"n_timesteps": 10}, "kinetosis": {"algo": "sac"}},
                                       "x")
    assert config.n_envs == 1 and config.normalize is None and config.scenario is None


@pytest.mark.slow
def test_the_readme_rl_zoo3_recipe_trains_and_enjoy_loads_it(tmp_path):
    if importlib.util.find_spec("rl_zoo3") is None:  # not imported here: it patches gymnasium's TimeLimit globally
        pytest.skip("rl_zoo3 is not installed (the zoo extra)")
    config = shipped_config("agents", "ppo_busbridge_quick.yaml")
    common = ["--algo", "ppo", "--env", "kinetosis/BusBridge-v0", "--gym-packages", "kinetosis.envs",
              "-f", str(tmp_path / "logs"), "--device", "cpu"]
    trained = subprocess.run([sys.executable, "-m", "rl_zoo3.train", *common, "-conf", str(config), "-n", "256",
                              "--seed", "0", "-params", "n_steps:64", "n_epochs:1", "batch_size:64"],
                             capture_output=True, text=True, timeout=600)
    assert trained.returncode == 0, trained.stdout[-2000:] + trained.stderr[-2000:]
    run = tmp_path / "logs" / "ppo" / "kinetosis-BusBridge-v0_1"
    assert (run / "kinetosis-BusBridge-v0.zip").is_file()
    assert (run / "kinetosis-BusBridge-v0" / "vecnormalize.pkl").is_file()
    enjoyed = subprocess.run([sys.executable, "-m", "rl_zoo3.enjoy", *common, "--no-render", "-n", "50"],
                             capture_output=True, text=True, timeout=600)
    assert enjoyed.returncode == 0, enjoyed.stdout[-2000:] + enjoyed.stderr[-2000:]
    assert "Loading running average" in enjoyed.stdout  # the VecNormalize statistics of training


def test_run_folders_written_before_the_rl_zoo3_format_still_load():
    config = load_agent_config("ppo_busbridge")
    assert agent_config_from_mapping(config.model_dump(mode="json"), "old run/agent.yaml") == config


def test_train_routes_round_trip_and_bad_ones_are_errors_naming_the_field():
    mapping = agent_config_mapping(load_agent_config("ppo_carroute"))
    mapping["kinetosis"]["train_routes"] = ["salter_provocation", "urban_loop"]
    config = agent_config_from_mapping(mapping, "x")
    assert config.train_routes == ["salter_provocation", "urban_loop"]
    assert agent_config_from_mapping(yaml.safe_load(yaml.safe_dump(agent_config_mapping(config))), "x") == config
    for routes, shards, n_envs, message in ((["urban_loop", "urban_loop"], None, 64, "names a route twice"),
                                            (["urban_loop"], 2, 64, "train_routes and shards cannot be combined"),
                                            (["urban_loop", "slalom_900s"], None, 2, "n_envs 2 is fewer than the 3")):
        bad = agent_config_mapping(load_agent_config("ppo_carroute"))
        bad["kinetosis"].update({"train_routes": routes, **({"shards": shards} if shards else {})})
        bad["kinetosis/CarRoute-v0"]["n_envs"] = n_envs
        with pytest.raises(ConfigError, match=message):
            agent_config_from_mapping(bad, "x")
