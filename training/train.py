"""``kinetosis train CONFIG``: train PPO or SAC on a kinetosis scenario, with checkpoints that resume exactly.

CONFIG is an agent config (``configs/agents/NAME.yaml`` or a path): an rl-zoo3 hyperparameter file with a
``kinetosis:`` section (algo, seed, eval, checkpoints), the format of :mod:`kinetosis.agents.sb3`. The env
is the batched drive simulation behind SB3's ``VecMonitor`` and ``VecNormalize``. The run folder holds:

* ``agent.yaml`` and ``scenario.yaml``: the resolved configs (what ``--resume`` and ``evaluate`` read;
  ``agent.yaml`` is in the agent-config format, so rl-zoo3 reads it too);
* ``checkpoints/step_<N>/``: model, VecNormalize statistics, env and RNG state (and SAC's replay buffer),
  written at the start of a rollout (after the previous update), so resuming from one continues the
  very run that wrote it: an interrupted and resumed run ends with the same model, to the bit, as an
  uninterrupted one with the same seed;
* ``final/`` (model and VecNormalize statistics at the end), ``best/`` (EvalCallback's best model on
  deterministic actions, with the statistics it was evaluated with), ``eval/evaluations.npz``; a checkpoint
  also holds the evaluations so far and the best mean reward, so a resumed run keeps both (a worse model
  never replaces ``best/``, and the evaluation history continues);
* ``imitation.json`` where the config has an ``imitate`` section: the behaviour-cloning warm start's
  demonstration size and action errors before and after (:mod:`kinetosis.training.imitation`); such a run is
  evaluated once before its first RL step, so ``best/`` is the clone itself unless RL beats it; so is a run with a
  ``residual`` section (:mod:`kinetosis.agents.residual`), whose step-0 policy is its controller;
* ``logs/``: TensorBoard events and ``progress.csv`` with SB3's metrics and, per rollout and per episode, each
  reward term raw (its unit in the tag) and weighted, and each occupant's MSDV (``DriveTermsCallback`` in
  :mod:`kinetosis.agents.sb3` names every tag).

Ctrl-C asks for a checkpoint at the next rollout start (at most one rollout away), then stops; a second
Ctrl-C stops at once without one. ``kinetosis train --resume RUN`` continues from the latest checkpoint; one
that cannot be read (a truncated or garbled file) is named and skipped for the one before it. Every folder
(checkpoint, ``final/``, ``best/``) and ``evaluations.npz`` is written under a temporary name and renamed when
complete. A run folder is locked (``.lock``) while a training runs in it: a second ``train`` into the same
folder is an error.
"""

from __future__ import annotations

import argparse
import json
import pickle
import random
import shutil
import signal
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
import yaml
from filelock import FileLock, Timeout
from kinetosis.agents.sb3 import (
    AgentConfig,
    DriveTermsCallback,
    ReseededEvalCallback,
    agent_config_mapping,
    load_agent_config,
    load_model,
    make_model,
    make_vec_env,
)
from kinetosis.envs.config import ConfigError, atomic_write_text, check_output_folder, load_yaml, validate_mapping
from kinetosis.envs.drive import ScenarioConfig
from kinetosis.training.imitation import imitate
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.logger import configure
from stable_baselines3.common.vec_env import VecEnv, VecMonitor, VecNormalize
from tqdm import tqdm

AGENT_FILE = "agent.yaml"
SCENARIO_FILE = "scenario.yaml"
CHECKPOINTS = "checkpoints"
MODEL_FILE = "model.zip"
NORMALIZATION_FILE = "vecnormalize.pkl"
STATE_FILE = "state.pkl"
REPLAY_FILE = "replay_buffer.pkl"
IMITATION_FILE = "imitation.json"
ROLLOUT_LOG_TIMESTEPS = 2048
"""Off-policy runs: timesteps between TensorBoard records of the reward terms (on-policy: every rollout)."""
BEST_MODEL_FILE = "best_model.zip"
LOCK_FILE = ".lock"
EVAL_SEED_OFFSET = 10_000
"""The eval env's seed is the run's seed plus this, so its episodes differ from the training ones."""


class TrainingInterrupted(Exception):
    """Raised by the checkpoint callback after the checkpoint that Ctrl-C asked for is written."""


class UnreadableCheckpoint(Exception):
    """A checkpoint file could not be loaded; the message names the file and the reason."""


@dataclass(frozen=True)
class TrainResult:
    """Where a run stands after :func:`train`."""

    run_dir: Path
    num_timesteps: int
    interrupted: bool
    checkpoint: Path | None
    """The checkpoint written last (None if none was)."""


def checkpoint_dirs(run_dir: Path) -> list[Path]:
    """The run's complete checkpoints, oldest first."""
    folder = Path(run_dir) / CHECKPOINTS
    return sorted(p for p in folder.glob("step_*") if p.is_dir() and (p / MODEL_FILE).is_file())


def read_run_configs(run_dir: str | Path) -> tuple[AgentConfig, ScenarioConfig]:
    """The resolved agent and scenario configs of a run folder (clear errors if it is not one)."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise ConfigError(f"run folder {run_dir}: no such folder")
    if not (run_dir / AGENT_FILE).is_file():
        raise ConfigError(f"run folder {run_dir}: no {AGENT_FILE}; is it a folder written by `kinetosis train`?")
    return load_agent_config(run_dir / AGENT_FILE), load_yaml(run_dir / SCENARIO_FILE, ScenarioConfig)


def _rng_state(model: BaseAlgorithm) -> dict:
    """Every generator the learning loop draws from: Python's, numpy's global, torch's, the action space's."""
    return {
        "python": random.getstate(),
        "numpy": np.random.get_state(),  # noqa: NPY002 - SB3 draws minibatches from the legacy global state
        "torch": torch.get_rng_state(),
        "action_space": model.action_space.np_random.bit_generator.state,
    }


def _restore_rng(model: BaseAlgorithm, state: dict) -> None:
    random.setstate(state["python"])
    np.random.set_state(state["numpy"])  # noqa: NPY002 - see _rng_state
    torch.set_rng_state(state["torch"])
    model.action_space.np_random.bit_generator.state = state["action_space"]


def _monitor(env: VecEnv) -> VecMonitor:
    """The VecMonitor over the simulation (under the VecNormalize wrapper, if there is one)."""
    return env.venv if isinstance(env, VecNormalize) else env


_MONITOR_COUNTERS = ("episode_returns", "episode_lengths", "episode_count")


def save_checkpoint(model: BaseAlgorithm, env: VecEnv, run_dir: Path, evaluation: dict | None = None) -> Path:
    """Write ``checkpoints/step_<N>/`` for the model's current timestep (temporary folder, then a rename).

    ``evaluation`` is the eval callback's state (:meth:`ReseededEvalCallback.state`), kept with the checkpoint.
    """
    folder = Path(run_dir) / CHECKPOINTS
    final = folder / f"step_{model.num_timesteps:010d}"
    temporary = folder / f".{final.name}.tmp"
    shutil.rmtree(temporary, ignore_errors=True)
    temporary.mkdir(parents=True)
    model.save(str(temporary / MODEL_FILE))
    if isinstance(env, VecNormalize):
        env.save(str(temporary / NORMALIZATION_FILE))
    state = {
        "simulation_env": _monitor(env).venv,  # the simulation mid-episode, its seed sequences and generators
        "monitor": {name: getattr(_monitor(env), name) for name in _MONITOR_COUNTERS},
        "returns": env.returns.copy() if isinstance(env, VecNormalize) else None,
        "rng": _rng_state(model),
        "evaluation": evaluation,
    }
    (temporary / STATE_FILE).write_bytes(pickle.dumps(state))
    if hasattr(model, "replay_buffer") and model.replay_buffer is not None:
        model.save_replay_buffer(str(temporary / REPLAY_FILE))
    shutil.rmtree(final, ignore_errors=True)
    temporary.rename(final)
    return final


def save_final(model: BaseAlgorithm, env: VecEnv, folder: Path, model_file: str = MODEL_FILE) -> None:
    """The model (as ``model_file``) and its normalisation statistics in ``folder`` (written under a temporary name)."""
    temporary = folder.with_name(f".{folder.name}.tmp")
    shutil.rmtree(temporary, ignore_errors=True)
    temporary.mkdir(parents=True)
    model.save(str(temporary / model_file))
    if isinstance(env, VecNormalize):
        env.save(str(temporary / NORMALIZATION_FILE))
    shutil.rmtree(folder, ignore_errors=True)
    temporary.rename(folder)


class _InterruptFlag:
    """SIGINT handler: the first Ctrl-C sets the flag, the second raises KeyboardInterrupt."""

    def __init__(self) -> None:
        self.requested = False
        self._previous = None

    def __enter__(self) -> _InterruptFlag:
        self._previous = signal.signal(signal.SIGINT, self._handle)
        return self

    def __exit__(self, *exc) -> None:
        signal.signal(signal.SIGINT, self._previous)

    def _handle(self, signum, frame) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True
        print("\nkinetosis train: Ctrl-C: saving a checkpoint at the next rollout start (Ctrl-C again: stop now)",
              flush=True)


class RolloutCheckpointCallback(BaseCallback):
    """Checkpoint at the first rollout start at or past every multiple of ``freq`` timesteps, and on request.

    A rollout start follows the previous update, so a checkpoint holds everything the next rollout needs.
    """

    def __init__(self, run_dir: Path, freq: int, interrupt: _InterruptFlag, evaluation: ReseededEvalCallback) -> None:
        super().__init__()
        self.run_dir = run_dir
        self.freq = freq
        self.interrupt = interrupt
        self.evaluation = evaluation
        self.last: Path | None = None

    def _on_rollout_start(self) -> None:
        due = self.model.num_timesteps >= self._next_due
        if due or self.interrupt.requested:
            if self.model.num_timesteps > 0:
                self.last = save_checkpoint(self.model, self.training_env, self.run_dir, self.evaluation.state())
            self._next_due = (self.model.num_timesteps // self.freq + 1) * self.freq
        if self.interrupt.requested:
            raise TrainingInterrupted

    def _on_training_start(self) -> None:
        self._next_due = (self.model.num_timesteps // self.freq + 1) * self.freq

    def _on_step(self) -> bool:
        return True


class TqdmCallback(BaseCallback):
    """A plain tqdm progress bar over the run's total timesteps."""

    def __init__(self, total: int) -> None:
        super().__init__()
        self.total = total
        self.bar: tqdm | None = None

    def _on_training_start(self) -> None:
        self.bar = tqdm(total=self.total, initial=self.model.num_timesteps, unit="step", dynamic_ncols=True)

    def _on_step(self) -> bool:
        self.bar.update(self.training_env.num_envs)
        return True

    def _on_training_end(self) -> None:
        self.bar.close()


def _write_run_configs(config: AgentConfig, scenario: ScenarioConfig, run_dir: Path) -> None:
    atomic_write_text(run_dir / AGENT_FILE, yaml.safe_dump(agent_config_mapping(config), sort_keys=False))
    atomic_write_text(run_dir / SCENARIO_FILE, yaml.safe_dump(scenario.model_dump(mode="json"), sort_keys=False))


def _load(path: Path, load):
    """``load(path)``, with any failure to read the file turned into :class:`UnreadableCheckpoint` naming it."""
    try:
        return load(path)
    except Exception as error:  # a truncated or garbled file fails in many ways (pickle, zip, torch, numpy)
        raise UnreadableCheckpoint(f"{path}: cannot be read ({type(error).__name__}: {error})") from error


def _restore(config: AgentConfig, checkpoint: Path) -> tuple[BaseAlgorithm, VecEnv, dict | None]:
    """Model, env and eval state exactly as the checkpoint left them (normalisation, env state, RNG).

    Raises :class:`UnreadableCheckpoint` naming the first file that cannot be loaded.
    """
    state = _load(checkpoint / STATE_FILE, lambda path: pickle.loads(path.read_bytes()))
    env: VecEnv = VecMonitor(state["simulation_env"])
    for name, value in state["monitor"].items():
        setattr(env, name, value)
    if (checkpoint / NORMALIZATION_FILE).is_file():
        env = _load(checkpoint / NORMALIZATION_FILE, lambda path: VecNormalize.load(str(path), env))
        env.returns = state["returns"]
    model = _load(checkpoint / MODEL_FILE, lambda path: load_model(config.algo, path, env=env))
    if (checkpoint / REPLAY_FILE).is_file():
        _load(checkpoint / REPLAY_FILE, lambda path: model.load_replay_buffer(str(path)))
    _restore_rng(model, state["rng"])  # last: loading builds networks, which draws from torch's generator
    return model, env, state.get("evaluation")


def _restore_latest_readable(run_dir: Path, config: AgentConfig) -> tuple[BaseAlgorithm, VecEnv, dict | None]:
    """:func:`_restore` of the newest checkpoint that can be read; each one skipped is named on stderr."""
    found = checkpoint_dirs(run_dir)
    if not found:
        raise ConfigError(f"run folder {run_dir}: no checkpoint to resume from (checkpoints/step_*)")
    problems = []
    for checkpoint in reversed(found):
        try:
            restored = _restore(config, checkpoint)
        except UnreadableCheckpoint as error:
            problems.append(str(error))
            print(f"kinetosis train: checkpoint {checkpoint.name} skipped: {error}", file=sys.stderr, flush=True)
            continue
        if problems:
            print(f"kinetosis train: resuming from the previous readable checkpoint, {checkpoint.name}",
                  file=sys.stderr, flush=True)
        return restored
    raise ConfigError(f"run folder {run_dir}: no readable checkpoint:\n" + "\n".join(problems))


def _evaluation_from_log(run_dir: Path, num_timesteps: int) -> dict | None:
    """The eval state of a checkpoint older than the eval state in checkpoints, from ``eval/evaluations.npz``:
    its evaluations up to the checkpoint's timestep (None if there is no log)."""
    path = run_dir / "eval" / "evaluations.npz"
    if not path.is_file():
        return None
    with np.load(path) as saved:
        keep = saved["timesteps"] <= num_timesteps
        history = {"evaluations_timesteps": saved["timesteps"][keep].tolist(),
                   "evaluations_results": saved["results"][keep].tolist(),
                   "evaluations_length": saved["ep_lengths"][keep].tolist(),
                   "evaluations_successes": saved["successes"][keep].tolist() if "successes" in saved else []}
    means = [float(np.mean(results)) for results in history["evaluations_results"]]
    return {**history, "best_mean_reward": max(means, default=-np.inf),
            "last_mean_reward": means[-1] if means else -np.inf}


class BestModelCallback(BaseCallback):
    """On a new best evaluation: the model and the VecNormalize statistics it was evaluated with, together in
    ``folder`` (``best_model.zip``, ``vecnormalize.pkl``), written under a temporary name and renamed."""

    def __init__(self, folder: Path) -> None:
        super().__init__()
        self.folder = Path(folder)

    def _on_step(self) -> bool:
        save_final(self.model, self.model.get_vec_normalize_env(), self.folder, model_file=BEST_MODEL_FILE)
        return True


def _lock(run_dir: Path) -> FileLock:
    """The run folder's lock, held: a second training into the same folder gets a clear error."""
    lock = FileLock(run_dir / LOCK_FILE, timeout=0)
    try:
        lock.acquire()
    except Timeout:
        raise ConfigError(f"run folder {run_dir} is in use by another training (its {LOCK_FILE} is held); wait for "
                          f"it to end, or give another --run-dir") from None
    return lock


def train(config: AgentConfig, run_dir: str | Path, *, resume: bool = False, progress_bar: bool = True,
          callbacks: Sequence[BaseCallback] = ()) -> TrainResult:
    """Train (or resume) the run in ``run_dir``; see the module docstring for what it writes.

    Parameters
    ----------
    config
        The agent config (on resume, the run folder's own ``agent.yaml``, with ``n_timesteps`` at least the
        timesteps already done).
    run_dir
        The run folder; created for a new run, which must not already hold one. Locked while the training runs.
    resume
        Continue from the latest readable checkpoint in ``run_dir``.
    progress_bar
        Show a tqdm bar.
    callbacks
        Extra SB3 callbacks (run after the built-in ones).
    """
    run_dir = Path(run_dir)
    if resume:
        if not run_dir.is_dir():
            raise ConfigError(f"run folder {run_dir}: no such folder")
    else:
        check_output_folder(run_dir, "--run-dir")
        run_dir.mkdir(parents=True, exist_ok=True)
    lock = _lock(run_dir)
    try:
        return _train_locked(config, run_dir, resume, progress_bar, callbacks)
    finally:
        lock.release()


def _train_locked(config: AgentConfig, run_dir: Path, resume: bool, progress_bar: bool,
                  callbacks: Sequence[BaseCallback]) -> TrainResult:
    """:func:`train` with the run folder's lock held."""
    torch.set_num_threads(config.torch_threads)
    scenario = config.scenario_config()
    evaluation_state = None
    if resume:
        model, env, evaluation_state = _restore_latest_readable(run_dir, config)
        if evaluation_state is None:  # a checkpoint written before checkpoints held it
            evaluation_state = _evaluation_from_log(run_dir, model.num_timesteps)
        if config.n_timesteps < model.num_timesteps:
            raise ConfigError(f"run folder {run_dir} has done {model.num_timesteps} timesteps; --timesteps "
                              f"{config.n_timesteps} is fewer (give the total, at least {model.num_timesteps})")
        logs = run_dir / "logs" / f"resumed_{model.num_timesteps:010d}"
    else:
        if (run_dir / AGENT_FILE).exists():
            raise ConfigError(f"run folder {run_dir} already holds a run; use --resume {run_dir} or another folder")
        _write_run_configs(config, scenario, run_dir)
        env = make_vec_env(config, scenario, config.n_envs, seed=config.seed, stagger=True, shards=config.shards,
                           routes=config.train_routes)
        model = make_model(config, env)
        if config.imitate is not None:
            cloned = imitate(model, env, config.imitate, scenario, config.seed, progress_bar)
            atomic_write_text(run_dir / IMITATION_FILE, json.dumps(cloned, indent=1))
            print(f"kinetosis train: cloned {config.imitate.controller} from {cloned['demonstration_steps']:.0f} steps "
                  f"(action mean squared error {cloned['action_mse_before']:.4f} -> {cloned['action_mse_after']:.4f})")
        if config.residual is not None:
            print(f"kinetosis train: the policy's actions are residuals (scale {config.residual.scale}) on "
                  f"{config.residual.controller}; it starts as that controller")
        logs = run_dir / "logs" / "run"
    model.set_logger(configure(str(logs), ["csv", "tensorboard"]))

    eval_env = make_vec_env(config, scenario, config.eval.episodes, seed=config.seed + EVAL_SEED_OFFSET,
                            normalize_training=False)
    evaluation = ReseededEvalCallback(
        eval_env, config.seed + EVAL_SEED_OFFSET, n_eval_episodes=config.eval.episodes,
        eval_freq=max(1, config.eval.freq // config.n_envs), deterministic=True, verbose=0,
        log_path=str(run_dir / "eval"), callback_on_new_best=BestModelCallback(run_dir / "best"),
        # the clone, or the residual policy's controller (its action 0), is itself a candidate for best/
        evaluate_at_start=config.imitate is not None or config.residual is not None,
    )
    if evaluation_state is not None:
        evaluation.restore(evaluation_state)  # the best so far and the history: best/ is replaced only by a better one
    evaluation.n_calls = model.num_timesteps // config.n_envs  # keep the schedule of an uninterrupted run
    interrupt = _InterruptFlag()
    checkpoints = RolloutCheckpointCallback(run_dir, config.checkpoint_freq, interrupt, evaluation)
    occupant_names = tuple(occupant.name for occupant in scenario.occupants)
    # PPO writes its log after each rollout; SAC's rollouts are a few steps and SB3 writes its log only at an
    # episode's end, so the terms are written every ROLLOUT_LOG_TIMESTEPS there
    terms = (DriveTermsCallback(occupant_names, scenario.reward_weights) if config.algo == "ppo" else
             DriveTermsCallback(occupant_names, scenario.reward_weights, window=ROLLOUT_LOG_TIMESTEPS, write=True))
    built_in: list[BaseCallback] = [terms, evaluation, checkpoints]
    if progress_bar:
        built_in.append(TqdmCallback(config.n_timesteps))
    remaining = config.n_timesteps - model.num_timesteps
    interrupted = False
    started = time.perf_counter()
    try:
        with interrupt:
            try:
                if remaining > 0:
                    model.learn(remaining, callback=CallbackList([*built_in, *callbacks]), reset_num_timesteps=False,
                                log_interval=1)
            except TrainingInterrupted:
                interrupted = True
        if not interrupted:
            save_final(model, env, run_dir / "final")
    finally:  # the log files, the eval env and the training env's workers (sharded) go with the run, however it ends
        model.logger.close()
        eval_env.close()
        env.close()
    elapsed = time.perf_counter() - started
    print(f"kinetosis train: {model.num_timesteps} timesteps ({elapsed:.0f} s this session) in {run_dir}"
          + (f"; interrupted, resume with: kinetosis train --resume {run_dir}" if interrupted else ""))
    return TrainResult(run_dir, model.num_timesteps, interrupted, checkpoints.last)


def default_run_dir(config_name: str, seed: int, root: Path = Path("runs")) -> Path:
    """``runs/<config stem>-seed<seed>-<YYYYmmdd-HHMMSS>``."""
    return root / f"{Path(config_name).stem}-seed{seed}-{time.strftime('%Y%m%d-%H%M%S')}"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``train`` subcommand."""
    parser = subparsers.add_parser(
        "train", prog="kinetosis train", help="train PPO or SAC on a kinetosis scenario",
        description=__doc__.split("\n\n", 1)[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("config", nargs="?", help="agent config: a name in configs/agents (e.g. ppo_busbridge) "
                        "or a YAML path")
    parser.add_argument("--resume", type=Path, metavar="RUN", help="continue the run in this folder")
    parser.add_argument("--run-dir", type=Path, help="run folder (default: runs/<config>-seed<seed>-<time>)")
    parser.add_argument("--seed", type=int, help="override the config's seed")
    parser.add_argument("--timesteps", type=int, help="override n_timesteps (total over all envs)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Train or resume; returns 0 (130 if interrupted)."""
    updates = {key: value for key, value in (("seed", args.seed), ("n_timesteps", args.timesteps)) if value is not None}
    if args.resume is not None:
        if args.config is not None:
            raise ConfigError("give either CONFIG or --resume RUN, not both (a resumed run keeps its own config)")
        if args.seed is not None:
            raise ConfigError("--seed: a resumed run keeps its own seed")
        config, _ = read_run_configs(args.resume)
        config = _with_overrides(config, updates)
        result = train(config, args.resume, resume=True, progress_bar=not args.no_progress)
    else:
        if args.config is None:
            raise ConfigError("give an agent CONFIG (e.g. ppo_busbridge) or --resume RUN")
        config = _with_overrides(load_agent_config(args.config), updates)
        run_dir = args.run_dir or default_run_dir(args.config, config.seed)
        result = train(config, run_dir, progress_bar=not args.no_progress)
    return 130 if result.interrupted else 0


def _with_overrides(config: AgentConfig, updates: dict) -> AgentConfig:
    """The config with the command line's values, validated as the config file is (``--timesteps -5`` is an error)."""
    if not updates:
        return config
    return validate_mapping(AgentConfig, {**config.model_dump(), **updates}, "command line (--seed, --timesteps)")
