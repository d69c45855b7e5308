"""RLlib PPO on the native batches (issue 17): a tiny local-Ray run trains, checkpoints and is evaluated by
``kinetosis evaluate`` through the RLlib Controller.

Needs the ``rllib`` extra, which lives in a venv of its own (ray[rllib] 2.61 pins gymnasium==1.2.2); ``.ci/run``
makes ``.venv-rllib`` and runs this file there. Elsewhere it is skipped, saying so.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

try:
    import ray.rllib  # noqa: F401

    RLLIB = None
except ImportError as error:  # the main venv: ray without the rllib extra's packages
    RLLIB = f"the rllib extra is not installed ({error}); .ci/run tests it in .venv-rllib"

pytestmark = pytest.mark.skipif(RLLIB is not None, reason=RLLIB or "")


@pytest.fixture(scope="module")
def rllib_run(tmp_path_factory):
    """Train 1,024 steps (2 iterations) with one env runner of 4 vehicles in 2 shards: a Ray actor per runner."""
    from kinetosis.agents.sb3 import load_agent_config
    from kinetosis.training.rllib import train_rllib

    config = load_agent_config("ppo_busbridge_quick")
    config = config.model_copy(update={"n_timesteps": 1024, "checkpoint_freq": 512,
                                       "scenario_overrides": {"max_episode_seconds": 12.0}})
    config = type(config).model_validate({**config.model_dump(), "hyperparameters": {
        **config.hyperparameters, "n_steps": 128, "batch_size": 128, "n_epochs": 2}})
    run_dir = tmp_path_factory.mktemp("rllib") / "run"
    result = train_rllib(config, run_dir, env_runners=1, envs_per_runner=4, shards=2, progress_bar=False)
    return result


@pytest.mark.slow
def test_rllib_ppo_trains_checkpoints_and_records_its_versions(rllib_run):
    import gymnasium
    import ray

    run_dir = rllib_run.run_dir
    assert rllib_run.num_timesteps >= 1024
    assert (rllib_run.final / "learner_group" / "learner" / "rl_module" / "default_policy").is_dir()
    assert len(list((run_dir / "checkpoints").glob("step_*"))) == 1  # at 512 steps; the end is final/
    settings = yaml.safe_load((run_dir / "rllib.yaml").read_text())
    assert settings["ray"] == ray.__version__ and settings["gymnasium"] == gymnasium.__version__
    assert settings["shards"] == 2 and settings["envs_per_runner"] == 4
    assert any("VecNormalize" in note for note in settings["left_out"])
    assert any(note.startswith("imitate (baseline:comfort_anchored)") for note in settings["left_out"])
    rows = (run_dir / "progress.csv").read_text().splitlines()
    assert rows[0] == "timesteps,episode_return_mean,seconds" and len(rows) == 3  # two iterations of 512
    assert [int(row.split(",")[0]) for row in rows[1:]] == [512, 1024]


@pytest.mark.slow
def test_the_rllib_controller_acts_as_the_modules_mean_action(rllib_run):
    import torch
    from kinetosis.agents.rllib import RLlibPolicy
    from kinetosis.envs.drive_env import DriveVectorEnv
    from kinetosis.training.train import read_run_configs

    _, scenario = read_run_configs(rllib_run.run_dir)
    policy = RLlibPolicy.from_checkpoint(rllib_run.final)
    env = DriveVectorEnv(scenario, 3)
    observation, _ = env.reset(seed=5)
    policy.reset(3)
    action = policy.act(observation)
    # independently: PPO's diagonal Gaussian puts the means in the first half of its distribution inputs
    with torch.no_grad():
        inputs = policy.module.forward_inference({"obs": torch.from_numpy(observation)})["action_dist_inputs"]
    mean = inputs[:, : env.single_action_space.shape[0]].numpy()
    np.testing.assert_allclose(action, np.clip(mean, -1.0, 1.0), rtol=0, atol=1e-7)
    assert action.shape == (3, 1) and action.dtype == np.float32
    with pytest.raises(ValueError, match="call reset"):
        policy.act(observation[:2])


@pytest.mark.slow
def test_kinetosis_evaluate_judges_the_rllib_policy_beside_a_baseline(rllib_run, tmp_path):
    from kinetosis.training.cli import main

    out = tmp_path / "evaluation"
    code = main(["evaluate", str(rllib_run.run_dir), "baseline:speed_limit", "--episodes", "2", "--no-plots",
                 "--allow-failures", "--out", str(out)])
    assert code == 0
    results = json.loads((out / "results.json").read_text())
    text = json.dumps(results)
    assert str(rllib_run.run_dir) in text and "baseline:speed_limit" in text
    assert (out / "report.md").is_file() and (out / "results.csv").is_file()


def test_a_residual_config_is_refused_before_anything_is_written(tmp_path):
    from kinetosis.agents.sb3 import load_agent_config
    from kinetosis.envs.config import ConfigError
    from kinetosis.training.rllib import train_rllib

    config = load_agent_config("ppo_carroute_residual")
    with pytest.raises(ConfigError, match=r"residual \(baseline:comfort_anchored.*\): rllib-train trains plain"):
        train_rllib(config, tmp_path / "run", progress_bar=False)
    assert not (tmp_path / "run").exists()
