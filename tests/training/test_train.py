"""kinetosis train: config errors, the smoke runs of PPO and SAC, and interrupt + resume equivalence."""

from __future__ import annotations

import functools
import gc
import json
import pickle
import shutil
import signal
import warnings

import numpy as np
import pytest
import torch
import yaml
from kinetosis.agents.sb3 import AgentConfig, agent_config_mapping, load_agent_config, load_model
from kinetosis.envs.config import ConfigError
from kinetosis.training.cli import main
from kinetosis.training.evaluate import Limits, evaluate
from kinetosis.training.train import checkpoint_dirs, read_run_configs, train
from stable_baselines3.common.callbacks import BaseCallback

TINY = {
    "ppo": {"n_steps": 32, "batch_size": 32, "n_epochs": 2},
    "sac": {"learning_starts": 40, "batch_size": 32, "buffer_size": 2000, "train_freq": 4},
}


def tiny_config(algo: str, n_timesteps: int = 256) -> AgentConfig:
    """Two envs, 3-s episodes of the bus, small networks: seconds per run."""
    return AgentConfig(algo=algo, env="kinetosis/BusBridge-v0", scenario="busbridge_1yr_speed",
                       scenario_overrides={"max_episode_seconds": 3.0}, seed=3, n_envs=2, n_timesteps=n_timesteps,
                       policy_kwargs={"net_arch": [16, 16]}, hyperparameters=TINY[algo],
                       eval={"freq": 128, "episodes": 2}, checkpoint_freq=64)


def parameters(path, algo):
    return load_model(algo, path).policy.state_dict()


@pytest.fixture(autouse=True)
def _quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        yield


def test_shipped_agent_configs_validate():
    expected = {"ppo_busbridge": "speed_factor+steer", "ppo_busbridge_quick": "speed_factor",
                "sac_busbridge": "speed_factor+steer", "ppo_carroute": "speed_factor+steer+regen",
                "sac_carroute": "speed_factor+steer+regen", "ppo_carroute_gentle": "speed_factor+steer+regen",
                "sac_carroute_gentle": "speed_factor+steer+regen"}
    for name, action_mode in expected.items():
        assert load_agent_config(name).scenario_config().action_mode == action_mode, name


def test_hyperparameter_typo_names_the_field(tmp_path):
    document = agent_config_mapping(tiny_config("ppo"))
    document["kinetosis/BusBridge-v0"]["n_step"] = 32
    path = tmp_path / "typo.yaml"
    path.write_text(yaml.safe_dump(document))
    with pytest.raises(ConfigError, match=r"kinetosis/BusBridge-v0: n_step: Extra inputs are not permitted"):
        load_agent_config(path)


def test_the_run_folder_agent_file_is_the_config_format(tmp_path):
    config = tiny_config("ppo", n_timesteps=64)
    train(config, tmp_path / "run", progress_bar=False)
    assert load_agent_config(tmp_path / "run" / "agent.yaml") == config
    assert "kinetosis" in yaml.safe_load((tmp_path / "run" / "agent.yaml").read_text())


def test_a_run_trained_on_another_observation_is_a_clear_error_naming_both_widths(tmp_path):
    from kinetosis.training.evaluate import load_run_policy

    config = tiny_config("ppo", n_timesteps=64)
    train(config, tmp_path / "run", progress_bar=False)
    scenario = config.scenario_config()
    assert load_run_policy(tmp_path / "run", scenario).model.observation_space.shape == (53,)
    wider = scenario.model_copy(update={"preview_points": 13})
    with pytest.raises(ConfigError, match=r"trained on observations 53 wide; this scenario's env gives 56"):
        load_run_policy(tmp_path / "run", wider)


def test_resume_without_checkpoint_is_a_clear_error(tmp_path, capsys):
    assert main(["train", "--resume", str(tmp_path / "nowhere")]) == 2
    assert "no such folder" in capsys.readouterr().err


class SpoilThePolicy(BaseCallback):
    """At one timestep, replace the policy's output layer by large fixed numbers (later models evaluate worse);
    a resumed run past that timestep does not do it again (its checkpoint already holds the spoilt policy)."""

    def __init__(self, at: int) -> None:
        super().__init__()
        self.at, self.started_at = at, 0

    def _on_training_start(self) -> None:
        self.started_at = self.model.num_timesteps

    def _on_step(self) -> bool:
        if self.started_at < self.at == self.num_timesteps:
            with torch.no_grad():
                self.model.policy.action_net.bias.fill_(3.0)  # the full factor at once: hard acceleration, more fuel
        return True


def test_an_interrupted_training_leaves_no_file_open(tmp_path, sigint_at):
    # the run's CSV and TensorBoard logs and both envs are closed however training ends; before, the logger's
    # progress.csv was left to the garbage collector, whose ResourceWarning surfaced in whichever test came next
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ResourceWarning)
        result = train(tiny_config("ppo", 128), tmp_path / "run", progress_bar=False, callbacks=[sigint_at(64)])
        gc.collect()
    assert result.interrupted
    assert [str(w.message) for w in caught if issubclass(w.category, ResourceWarning)] == []


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_interrupt_and_resume_gives_the_uninterrupted_model(tmp_path, algo, sigint_at):
    config = tiny_config(algo)
    train(config, tmp_path / "straight", progress_bar=False)
    interrupted = train(config, tmp_path / "broken", progress_bar=False, callbacks=[sigint_at(100)])
    # the checkpoint is taken at the next rollout start after the Ctrl-C (PPO: 64-step rollouts)
    assert interrupted.interrupted and interrupted.num_timesteps == (128 if algo == "ppo" else 104)
    assert not (tmp_path / "broken" / "final").exists()
    resumed_config, _ = read_run_configs(tmp_path / "broken")
    resumed = train(resumed_config, tmp_path / "broken", resume=True, progress_bar=False)
    assert resumed.num_timesteps == 256 and not resumed.interrupted
    for model in ("final/model.zip", "best/best_model.zip"):
        straight = parameters(tmp_path / "straight" / model, algo)
        again = parameters(tmp_path / "broken" / model, algo)
        assert straight.keys() == again.keys()
        for name in straight:
            assert torch.equal(straight[name], again[name]), (model, name)
    assert evaluations(tmp_path / "broken") == evaluations(tmp_path / "straight")


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_smoke_train_save_reload_resume_evaluate(tmp_path, algo):
    run_dir = tmp_path / "run"
    config = tiny_config(algo, n_timesteps=192)
    result = train(config, run_dir, progress_bar=False)
    assert result.num_timesteps == 192
    for name in ("agent.yaml", "scenario.yaml", "final/model.zip", "final/vecnormalize.pkl", "best/best_model.zip",
                 "best/vecnormalize.pkl", "eval/evaluations.npz"):
        assert (run_dir / name).is_file(), name
    assert checkpoint_dirs(run_dir)
    assert list((run_dir / "logs").rglob("events.out.tfevents.*")), "TensorBoard events"
    progress = (run_dir / "logs" / "run" / "progress.csv").read_text().splitlines()[0]
    assert "episode_terms_raw/msdv_m2_per_s3" in progress and "episode_msdv_m_per_s1.5/driver" in progress
    # resume with a larger budget through the CLI
    assert main(["train", "--resume", str(run_dir), "--timesteps", "320", "--no-progress"]) == 0
    assert load_model(algo, run_dir / "final" / "model.zip").num_timesteps == 320
    evaluation = evaluate([str(run_dir), "baseline:speed_limit"], config.scenario_config(), "tiny", 1, 5,
                          Limits(allow_failures=True), tmp_path / "report", plots=False)
    assert [r.label for r in evaluation] == [str(run_dir), "baseline:speed_limit"]
    document = json.loads((tmp_path / "report" / "results.json").read_text())
    assert len(document["policies"]) == 2


def evaluations(run_dir):
    with np.load(run_dir / "eval" / "evaluations.npz") as saved:
        return saved["timesteps"].tolist(), saved["results"].tolist()


@pytest.mark.slow
def test_a_resumed_run_keeps_the_best_model_and_the_evaluations_of_an_uninterrupted_one(tmp_path, sigint_at):
    """Guards issue 16, defect 1: the resume built a fresh eval callback, so best/ took the next evaluation's model
    however bad, and evaluations.npz lost every evaluation before the checkpoint."""
    config = tiny_config("ppo", n_timesteps=384)
    # the policy is spoilt after the first evaluation, so that model stays the best: the case the defect is about
    train(config, tmp_path / "straight", progress_bar=False, callbacks=[SpoilThePolicy(140)])
    straight_steps, straight_results = evaluations(tmp_path / "straight")
    means = np.mean(straight_results, axis=1)
    assert straight_steps == [128, 256, 384] and means[0] > means[1:].max()  # the first model stays the best
    train(config, tmp_path / "broken", progress_bar=False,
          callbacks=[SpoilThePolicy(140), sigint_at(150)])  # checkpoint at 192
    train(read_run_configs(tmp_path / "broken")[0], tmp_path / "broken", resume=True, progress_bar=False,
          callbacks=[SpoilThePolicy(140)])
    assert evaluations(tmp_path / "broken") == (straight_steps, straight_results)
    straight_best = parameters(tmp_path / "straight" / "best" / "best_model.zip", "ppo")
    best = parameters(tmp_path / "broken" / "best" / "best_model.zip", "ppo")
    assert all(torch.equal(straight_best[name], best[name]) for name in straight_best)
    assert not list((tmp_path / "broken" / "eval" / ".partial").iterdir())  # each evaluations.npz was renamed in


@pytest.mark.slow
def test_a_checkpoint_without_the_eval_state_resumes_with_the_evaluations_logged_up_to_it(run_copy):
    """Guards issue 16, defect 1 for run folders written before checkpoints held the eval state: the history comes
    from eval/evaluations.npz up to the checkpoint (and the best mean reward is that log's best), so it is not wiped."""
    state_file = run_copy / "checkpoints" / "step_0000000128" / "state.pkl"
    state = pickle.loads(state_file.read_bytes())
    logged = (state.pop("evaluation")["evaluations_timesteps"], evaluations(run_copy))
    state_file.write_bytes(pickle.dumps(state))
    assert logged[0] == [128] and logged[1][0] == [128]
    train(read_run_configs(run_copy)[0], run_copy, resume=True, progress_bar=False)
    steps, results = evaluations(run_copy)
    assert steps == [128, 256] and results[0] == logged[1][1][0]


class RunCommandMidTraining(BaseCallback):
    """At one timestep, run a kinetosis command line inside the training (as a second process would)."""

    def __init__(self, at: int, argv: list[str], capsys) -> None:
        super().__init__()
        self.at, self.argv, self.capsys = at, argv, capsys
        self.outcome: tuple[int, str] | None = None

    def _on_step(self) -> bool:
        if self.num_timesteps == self.at:
            code = main(self.argv)
            self.outcome = (code, self.capsys.readouterr().err)
        return True


@pytest.mark.slow
def test_a_second_training_into_a_running_run_folder_is_an_error(tmp_path, capsys):
    """Guards issue 16, defect 2: two trainings into one folder both ran, writing the same checkpoints and
    interleaving progress.csv."""
    run_dir = tmp_path / "run"
    config_file = tmp_path / "tiny.yaml"
    config_file.write_text(yaml.safe_dump(tiny_config("ppo", n_timesteps=128).model_dump(mode="json")))
    resume = RunCommandMidTraining(80, ["train", "--resume", str(run_dir), "--no-progress"], capsys)
    fresh = RunCommandMidTraining(90, ["train", str(config_file), "--run-dir", str(run_dir), "--no-progress"], capsys)
    result = train(tiny_config("ppo", n_timesteps=128), run_dir, progress_bar=False, callbacks=[resume, fresh])
    assert result.num_timesteps == 128 and not result.interrupted
    for attempt in (resume, fresh):
        code, error = attempt.outcome
        assert code == 2 and f"run folder {run_dir} is in use by another training" in error
    assert [p.name for p in checkpoint_dirs(run_dir)] == ["step_0000000064"]
    assert main(["train", "--resume", str(run_dir), "--timesteps", "192", "--no-progress"]) == 0  # lock released


@pytest.fixture(scope="module")
def unfinished_run(tmp_path_factory, sigint_at):
    """A tiny PPO run stopped by Ctrl-C: checkpoints at 64 and 128 timesteps, no final/."""
    run_dir = tmp_path_factory.mktemp("unfinished") / "run"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        result = train(tiny_config("ppo"), run_dir, progress_bar=False, callbacks=[sigint_at(100)])
    assert result.interrupted and [p.name for p in checkpoint_dirs(run_dir)] == ["step_0000000064",
                                                                                 "step_0000000128"]
    return run_dir


@pytest.fixture
def run_copy(unfinished_run, tmp_path):
    """A copy of :func:`unfinished_run` that a test may change."""
    copy = tmp_path / "run"
    shutil.copytree(unfinished_run, copy)
    return copy


@pytest.mark.slow
@pytest.mark.parametrize("timesteps", ["-5", "0", "100"])
def test_resume_with_a_bad_total_is_an_error_and_writes_no_final(run_copy, capsys, timesteps):
    """Guards issue 16, defect 7: `train --resume RUN --timesteps -5` exited 0 and wrote final/, so the unfinished run
    looked finished; a total below the timesteps already done (128) did the same."""
    assert main(["train", "--resume", str(run_copy), "--timesteps", timesteps, "--no-progress"]) == 2
    error = capsys.readouterr().err
    expected = "fewer (give the total, at least 128)" if timesteps == "100" else "n_timesteps: Input should be greater"
    assert expected in error and not (run_copy / "final").exists()


@pytest.mark.slow
@pytest.mark.parametrize(("name", "garbage"), [("state.pkl", None), ("vecnormalize.pkl", b"garbage\n"),
                                               ("model.zip", b"PK\x03\x04 not a zip")])
def test_resume_names_an_unreadable_checkpoint_file_and_falls_back_to_the_previous_checkpoint(run_copy, capsys, name,
                                                                                              garbage):
    """Guards issue 16, defect 6: a truncated state.pkl gave an UnpicklingError traceback and a garbage
    vecnormalize.pkl "invalid literal for int()" without the file's name."""
    broken = run_copy / "checkpoints" / "step_0000000128" / name
    broken.write_bytes(garbage if garbage is not None else broken.read_bytes()[: broken.stat().st_size // 2])
    assert main(["train", "--resume", str(run_copy), "--no-progress"]) == 0
    error = capsys.readouterr().err
    assert f"checkpoint step_0000000128 skipped: {broken}: cannot be read (" in error
    assert "resuming from the previous readable checkpoint, step_0000000064" in error
    assert load_model("ppo", run_copy / "final" / "model.zip").num_timesteps == 256


@pytest.mark.slow
def test_resume_with_no_readable_checkpoint_is_an_error_naming_each_file(run_copy, capsys):
    """Guards issue 16, defect 6: with every checkpoint unreadable the resume ends with an error, not a traceback."""
    for checkpoint in checkpoint_dirs(run_copy):
        (checkpoint / "state.pkl").write_bytes(b"")
    assert main(["train", "--resume", str(run_copy), "--no-progress"]) == 2
    error = capsys.readouterr().err
    assert "no readable checkpoint" in error
    assert all(f"{checkpoint / 'state.pkl'}: cannot be read" in error for checkpoint in checkpoint_dirs(run_copy))


@pytest.mark.slow
def test_evaluating_an_unfinished_run_names_the_checkpoint_it_evaluates(run_copy, tmp_path, capsys):
    """Guards issue 16, defect 9: RUN:final on an unfinished run labelled its last checkpoint "final"; and a garbage
    vecnormalize.pkl is an error naming the file."""
    scenario = read_run_configs(run_copy)[1]
    for spec in (str(run_copy), f"{run_copy}:final"):
        (result,) = evaluate([spec], scenario, "tiny", 1, 5, Limits(allow_failures=True), tmp_path / "report",
                             plots=False)
        assert result.label == f"{run_copy}:step_0000000128"
        assert "is unfinished (no final/); evaluating its latest checkpoint" in capsys.readouterr().err
    assert json.loads((tmp_path / "report" / "results.json").read_text())["policies"][0]["label"] == result.label
    (run_copy / "checkpoints" / "step_0000000128" / "vecnormalize.pkl").write_bytes(b"garbage\n")
    with pytest.raises(ConfigError, match=r"step_0000000128/vecnormalize.pkl: cannot be read \("):
        evaluate([str(run_copy)], scenario, "tiny", 1, 5, Limits(allow_failures=True), tmp_path / "again",
                 plots=False)


class RaiseSigintTwice(BaseCallback):
    """Ctrl-C, and Ctrl-C again before the checkpoint the first one asked for."""

    def _on_step(self) -> bool:
        if self.num_timesteps in (40, 42):
            signal.raise_signal(signal.SIGINT)
        return True


@pytest.mark.slow
def test_a_second_ctrl_c_stops_training_at_once_without_a_traceback(tmp_path, capsys, monkeypatch):
    """Guards issue 16, defect 9: the second Ctrl-C printed a KeyboardInterrupt traceback."""
    from kinetosis.training import train as train_module

    config_file = tmp_path / "tiny.yaml"
    config_file.write_text(yaml.safe_dump(tiny_config("ppo").model_dump(mode="json")))
    monkeypatch.setattr(train_module, "train", functools.partial(train, callbacks=[RaiseSigintTwice()]))
    try:
        code = main(["train", str(config_file), "--run-dir", str(tmp_path / "run"), "--no-progress"])
    except KeyboardInterrupt:
        pytest.fail("KeyboardInterrupt escaped main(): the user sees a traceback")
    assert code == 130 and "stopped by Ctrl-C" in capsys.readouterr().err
    assert not checkpoint_dirs(tmp_path / "run")  # stopped at once: no checkpoint after the second Ctrl-C
    assert main(["train", "--resume", str(tmp_path / "run"), "--no-progress"]) == 2
    assert "no checkpoint to resume from" in capsys.readouterr().err  # (not "in use": the lock was released)
