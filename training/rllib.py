"""``kinetosis rllib-train CONFIG``: train PPO with RLlib, its env runners Ray actors each stepping a native batch.

For training beyond one machine. CONFIG is the same agent config as ``kinetosis train`` (``configs/agents``,
``algo: ppo``); its PPO hyperparameters map onto RLlib's (``learning_rate`` → ``lr``, ``n_steps`` → the rollout
fragment per env, ``batch_size`` → ``minibatch_size``, ``n_epochs`` → ``num_epochs``, ``gae_lambda`` → ``lambda_``,
``clip_range`` → ``clip_param``, ``ent_coef`` → ``entropy_coeff``, ``vf_coef`` → ``vf_loss_coeff``,
``max_grad_norm`` → ``grad_clip``; no KL penalty and no value clipping, as SB3's PPO), ``policy_kwargs.net_arch``
and ``activation_fn`` onto the default module's ``fcnet_hiddens`` and ``fcnet_activation``. Each of the
``--env-runners`` Ray actors steps one ``gym.make_vec``-style batch of ``--envs-per-runner`` vehicles (default: the
config's ``n_envs``), in ``--shards`` worker processes if given (``envs/sharded_env.py``). RLlib applies no
``VecNormalize`` (the observations are already scaled by the env's layout), has no ``log_std_init``, no
``imitate`` warm start (``kinetosis.training.imitation``) and no ``train_routes``; those settings are reported and
left out. A ``residual`` config (``kinetosis.agents.residual``) is refused: its policy's actions mean corrections.

A local Ray starts unless ``--address`` joins a cluster (``ray start --head`` on one machine, ``ray start
--address HEAD:6379`` on the others, kinetosis installed with the ``rllib`` extra on every one). The run folder
holds ``agent.yaml``, ``scenario.yaml`` and ``rllib.yaml`` (runners, versions), ``progress.csv`` (one row per
training iteration), ``checkpoints/step_<N>/`` every ``checkpoint_freq`` steps and ``final/``, each an RLlib
algorithm checkpoint written under a temporary name and renamed when complete. ``kinetosis evaluate RUN``
evaluates the final policy (``RUN:final``; or the latest checkpoint of an unfinished run) like any other.

Needs the ``rllib`` extra (``pip install -e ".[rllib]"``): ray[rllib] 2.61 pins gymnasium==1.2.2, so it goes into a
venv of its own (``.ci/run`` makes ``.venv-rllib``).
"""

from __future__ import annotations

import argparse
import csv
import math
import shutil
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from kinetosis.agents.rllib import RLlibPolicy, require_rllib
from kinetosis.agents.sb3 import AgentConfig, load_agent_config
from kinetosis.envs.config import ConfigError, atomic_write_text
from kinetosis.envs.drive import ScenarioConfig
from kinetosis.training.train import AGENT_FILE, CHECKPOINTS, SCENARIO_FILE, default_run_dir, read_run_configs
from tqdm import tqdm

RLLIB_FILE = "rllib.yaml"
"""The run folder's RLlib settings; its presence marks a run of ``kinetosis rllib-train``."""
PROGRESS_FILE = "progress.csv"
ENV_NAME = "kinetosis_drive"
"""The name the env creator is registered under in Ray's registry."""
_ACTIVATIONS = {"tanh": "tanh", "relu": "relu", "elu": "elu"}  # SB3 name → RLlib name (no leaky_relu in RLlib)


@dataclass(frozen=True)
class RLlibRun:
    """Where an RLlib run stands after :func:`train_rllib`."""

    run_dir: Path
    num_timesteps: int
    final: Path
    notes: tuple[str, ...]
    """Settings of the agent config that RLlib has no counterpart for (left out)."""


def drive_env_creator(env_config: dict[str, Any]):
    """RLlib's env creator: the native vector env of ``env_config`` (``scenario``, ``shards``, ``num_envs``).

    Registered under :data:`ENV_NAME`; RLlib calls it in every env runner (a Ray actor) with the runner's
    ``num_envs`` (``gym_env_vectorize_mode="vector_entry_point"``).
    """
    from kinetosis.envs.drive_env import DriveVectorEnv

    scenario = ScenarioConfig.model_validate(env_config["scenario"])
    num_envs = int(env_config.get("num_envs", 1))
    shards = env_config.get("shards")
    if shards is None:
        return DriveVectorEnv(scenario, num_envs)
    from kinetosis.envs.sharded_env import ShardedDriveVectorEnv

    return ShardedDriveVectorEnv(scenario, num_envs, min(int(shards), num_envs))


def ppo_config(config: AgentConfig, scenario: ScenarioConfig, env_runners: int, envs_per_runner: int,
               shards: int | None):
    """The RLlib ``PPOConfig`` of an agent config, and the notes on what it leaves out (see the module docstring)."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig

    if config.algo != "ppo":
        raise ConfigError(f"rllib-train runs PPO; the agent config's algo is {config.algo!r}")
    if config.residual is not None:
        raise ConfigError(f"residual ({config.residual.controller}): rllib-train trains plain policies, whose actions "
                          f"would not mean the same; remove the residual section (kinetosis train runs it)")
    hyper = config.typed_hyperparameters()
    if hyper.use_sde:
        raise ConfigError("hyperparameters.use_sde: RLlib's PPO has no state-dependent exploration; set it false")
    if hyper.target_kl is not None:
        raise ConfigError("hyperparameters.target_kl: SB3 stops the epochs early at it, RLlib would adapt a KL "
                          "penalty instead; remove it for rllib-train")
    net_arch = config.policy_kwargs.net_arch
    if isinstance(net_arch, dict):
        if net_arch.get("pi") != net_arch.get("vf"):
            raise ConfigError(f"policy_kwargs.net_arch {net_arch}: RLlib's default module gives the policy and the "
                              f"value function the same hidden layers; give one list")
        net_arch = net_arch["pi"]
    activation = config.policy_kwargs.activation_fn or "tanh"  # None: SB3's PPO default, tanh
    if activation not in _ACTIVATIONS:
        raise ConfigError(f"policy_kwargs.activation_fn {activation!r}: RLlib's default module takes "
                          f"{', '.join(_ACTIVATIONS)}")
    notes = []
    if config.normalize is not None:
        notes.append("normalize (VecNormalize): not applied; the observations are scaled by the env's layout")
    if config.policy_kwargs.log_std_init is not None:
        notes.append(f"policy_kwargs.log_std_init ({config.policy_kwargs.log_std_init}): RLlib starts at log std 0")
    if config.imitate is not None:
        notes.append(f"imitate ({config.imitate.controller}): no behaviour-cloning warm start; RLlib starts from "
                     f"scratch")
    if config.train_routes:
        notes.append(f"train_routes ({', '.join(config.train_routes)}): RLlib trains on the scenario's route only")
    if config.policy_kwargs.ortho_init is not None:
        notes.append("policy_kwargs.ortho_init: RLlib's default initialisation")
    rollout = hyper.n_steps * env_runners * envs_per_runner
    algorithm = (
        PPOConfig()
        .environment(ENV_NAME, env_config={"scenario": scenario.model_dump(mode="json"), "shards": shards})
        .env_runners(num_env_runners=env_runners, num_envs_per_env_runner=envs_per_runner,
                     gym_env_vectorize_mode="vector_entry_point", rollout_fragment_length=hyper.n_steps,
                     num_cpus_per_env_runner=shards or 1)  # a sharded runner's workers take a core each
        .learners(num_learners=0)
        .training(train_batch_size_per_learner=rollout, minibatch_size=min(hyper.batch_size, rollout),
                  num_epochs=hyper.n_epochs, lr=hyper.learning_rate, gamma=hyper.gamma, lambda_=hyper.gae_lambda,
                  clip_param=hyper.clip_range, entropy_coeff=hyper.ent_coef, vf_loss_coeff=hyper.vf_coef,
                  grad_clip=hyper.max_grad_norm, use_kl_loss=False, vf_clip_param=math.inf)
        .rl_module(model_config=DefaultModelConfig(fcnet_hiddens=list(net_arch),
                                                   fcnet_activation=_ACTIVATIONS[activation]))
        .debugging(seed=config.seed)
    )
    return algorithm, tuple(notes)


def _save(algorithm, folder: Path) -> Path:
    """An RLlib checkpoint in ``folder``, written under a temporary name and renamed when complete."""
    temporary = folder.with_name(f".{folder.name}.tmp")
    shutil.rmtree(temporary, ignore_errors=True)
    temporary.parent.mkdir(parents=True, exist_ok=True)
    algorithm.save_to_path(str(temporary.resolve()))
    shutil.rmtree(folder, ignore_errors=True)
    temporary.rename(folder)
    return folder


def train_rllib(config: AgentConfig, run_dir: str | Path, *, address: str | None = None, env_runners: int = 1,
                envs_per_runner: int | None = None, shards: int | None = None,
                progress_bar: bool = True) -> RLlibRun:
    """Train PPO under RLlib into ``run_dir`` (a new folder); see the module docstring for what it writes.

    Parameters
    ----------
    config
        The agent config (``algo: ppo``).
    run_dir
        The run folder; must not already hold a run.
    address
        A Ray cluster to join; None starts a local Ray (and stops it at the end).
    env_runners
        Ray actors collecting experience, each stepping its own native batch.
    envs_per_runner
        Vehicles per env runner (default: the config's ``n_envs``).
    shards
        Worker processes per env runner's batch (``envs/sharded_env.py``); None steps it in the actor itself.
    progress_bar
        Show a tqdm bar over the timesteps.
    """
    require_rllib()
    import gymnasium
    import ray
    from ray.rllib.utils.metrics import ENV_RUNNER_RESULTS, EPISODE_RETURN_MEAN, NUM_ENV_STEPS_SAMPLED_LIFETIME
    from ray.tune.registry import register_env

    if env_runners < 1:
        raise ConfigError(f"--env-runners must be >= 1, got {env_runners}")
    envs_per_runner = config.n_envs if envs_per_runner is None else envs_per_runner
    if envs_per_runner < 1:
        raise ConfigError(f"--envs-per-runner must be >= 1, got {envs_per_runner}")
    if shards is not None and not 1 <= shards <= envs_per_runner:
        raise ConfigError(f"--shards must be between 1 and the envs per runner ({envs_per_runner}), got {shards}")
    run_dir = Path(run_dir)
    if (run_dir / AGENT_FILE).exists():
        raise ConfigError(f"run folder {run_dir} already holds a run; choose another folder")
    scenario = config.scenario_config()
    algorithm_config, notes = ppo_config(config, scenario, env_runners, envs_per_runner, shards)
    run_dir.mkdir(parents=True, exist_ok=True)
    atomic_write_text(run_dir / AGENT_FILE, yaml.safe_dump(config.model_dump(mode="json"), sort_keys=False))
    atomic_write_text(run_dir / SCENARIO_FILE, yaml.safe_dump(scenario.model_dump(mode="json"), sort_keys=False))
    settings = {"env_runners": env_runners, "envs_per_runner": envs_per_runner, "shards": shards,
                "address": address, "ray": ray.__version__, "gymnasium": gymnasium.__version__,
                "left_out": list(notes)}
    atomic_write_text(run_dir / RLLIB_FILE, yaml.safe_dump(settings, sort_keys=False))
    for note in notes:
        print(f"kinetosis rllib-train: left out: {note}")

    started_ray = not ray.is_initialized()
    if started_ray:
        ray.init(address=address, include_dashboard=False) if address else ray.init(include_dashboard=False)
    register_env(ENV_NAME, drive_env_creator)
    algorithm = algorithm_config.build_algo()
    sampled, next_checkpoint = 0, config.checkpoint_freq
    clock = time.perf_counter()
    try:
        with (run_dir / PROGRESS_FILE).open("w", newline="") as handle, \
                tqdm(total=config.n_timesteps, unit="step", disable=not progress_bar, dynamic_ncols=True) as bar:
            writer = csv.writer(handle)
            writer.writerow(["timesteps", "episode_return_mean", "seconds"])
            while sampled < config.n_timesteps:
                result = algorithm.train()
                runners = result[ENV_RUNNER_RESULTS]
                now = int(runners[NUM_ENV_STEPS_SAMPLED_LIFETIME])
                bar.update(now - sampled)
                sampled = now
                writer.writerow([sampled, runners.get(EPISODE_RETURN_MEAN, ""), f"{time.perf_counter() - clock:.1f}"])
                handle.flush()
                if sampled >= next_checkpoint and sampled < config.n_timesteps:
                    _save(algorithm, run_dir / CHECKPOINTS / f"step_{sampled:010d}")
                    next_checkpoint = (sampled // config.checkpoint_freq + 1) * config.checkpoint_freq
        final = _save(algorithm, run_dir / "final")
    finally:
        algorithm.stop()
        if started_ray:
            ray.shutdown()
    print(f"kinetosis rllib-train: {sampled} timesteps ({time.perf_counter() - clock:.0f} s) in {run_dir}")
    return RLlibRun(run_dir, sampled, final, notes)


def is_rllib_run(run_dir: Path) -> bool:
    """Whether ``run_dir`` is a run folder of ``kinetosis rllib-train``."""
    return (Path(run_dir) / RLLIB_FILE).is_file()


def load_rllib_policy(run_dir: Path, scenario: ScenarioConfig, which: str = "final") -> RLlibPolicy:
    """The trained policy of an RLlib run folder: ``final`` (or the latest checkpoint of an unfinished run)."""
    run_dir = Path(run_dir)
    _, trained_on = read_run_configs(run_dir)
    if which != "final":
        raise ConfigError(f"policy {run_dir}:{which}: an RLlib run has final/ and checkpoints only; use :final")
    if trained_on.action_mode != scenario.action_mode:
        raise ConfigError(f"run {run_dir} was trained with action_mode {trained_on.action_mode!r}; the scenario has "
                          f"{scenario.action_mode!r}")
    folder = run_dir / "final"
    if not folder.is_dir():
        found = sorted(p for p in (run_dir / CHECKPOINTS).glob("step_*") if p.is_dir())
        if not found:
            raise ConfigError(f"run folder {run_dir}: no final/ and no checkpoint")
        folder = found[-1]
    return RLlibPolicy.from_checkpoint(folder, name=str(run_dir))


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``rllib-train`` subcommand."""
    parser = subparsers.add_parser(
        "rllib-train", prog="kinetosis rllib-train", help="train PPO with RLlib (env runners as Ray actors)",
        description=__doc__.split("\n\n", 1)[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("config", help="agent config with algo: ppo (e.g. ppo_busbridge) or a YAML path")
    parser.add_argument("--run-dir", type=Path, help="run folder (default: runs/<config>-rllib-seed<seed>-<time>)")
    parser.add_argument("--seed", type=int, help="override the config's seed")
    parser.add_argument("--timesteps", type=int, help="override n_timesteps (total over all envs)")
    parser.add_argument("--address", help="Ray cluster to join (e.g. HEAD:6379 or auto); default: a local Ray")
    parser.add_argument("--env-runners", type=int, default=1, help="Ray actors collecting experience (default 1)")
    parser.add_argument("--envs-per-runner", type=int, help="vehicles per env runner (default: the config's n_envs)")
    parser.add_argument("--shards", type=int, help="worker processes per env runner's batch (default: none)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Train; returns 0."""
    try:
        require_rllib()
    except ImportError as error:
        raise ConfigError(str(error)) from error
    config = load_agent_config(args.config)
    updates = {key: value for key, value in (("seed", args.seed), ("n_timesteps", args.timesteps)) if value is not None}
    if updates:
        config = AgentConfig.model_validate({**config.model_dump(), **updates})
    run_dir = args.run_dir or default_run_dir(f"{Path(args.config).stem}-rllib", config.seed)
    train_rllib(config, run_dir, address=args.address, env_runners=args.env_runners,
                envs_per_runner=args.envs_per_runner, shards=args.shards, progress_bar=not args.no_progress)
    return 0
