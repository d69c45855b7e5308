"""Thin, typed stable-baselines3 factories: the agent config, the model, the vector env and the callbacks.

The agent-config file
---------------------
An agent config (``configs/agents/NAME.yaml``, and ``agent.yaml`` in every run folder) is an rl-zoo3
hyperparameter file that ``kinetosis train`` reads too, so one file serves both::

    kinetosis/BusBridge-v0:            # rl-zoo3 reads this section (-conf FILE --env kinetosis/BusBridge-v0)
      env_kwargs: {scenario: busbridge_1yr_speed, max_episode_seconds: 120.0}   # gym.make keywords
      n_envs: 8                        # vector size (default 1, as rl-zoo3's)
      n_timesteps: 1000000             # total env steps over all envs
      policy: MlpPolicy
      policy_kwargs: {net_arch: {pi: [64, 64], vf: [64, 64]}, log_std_init: -1.0}
      normalize: {norm_obs: true, norm_reward: true}   # VecNormalize keywords; absent or false: none
      learning_rate: 3.0e-4            # every other key: a keyword of stable_baselines3.PPO or SAC
      n_steps: 512
    kinetosis:                         # what only kinetosis train reads (rl-zoo3 ignores other sections)
      algo: ppo                        # rl-zoo3 takes it from --algo
      seed: 0                          # rl-zoo3: --seed
      eval: {freq: 100000, episodes: 4}   # rl-zoo3: --eval-freq, --eval-episodes
      checkpoint_freq: 100000          # rl-zoo3: --save-freq
      torch_threads: 1                 # rl-zoo3: --num-threads
      stagger_seconds: 240             # spread the training episodes along the route first (rl-zoo3: none)
      imitate: {controller: "baseline:comfort_anchored", timesteps: 131072}   # optional warm start (rl-zoo3: none)
      train_routes: [salter_provocation, urban_loop]   # optional: train on these routes too (rl-zoo3: none)
      residual: {controller: "baseline:comfort_anchored", scale: 0.5}   # optional: the policy corrects a
                                       # scripted controller (rl-zoo3: none; it would train a plain policy)

``env_kwargs`` holds the ``scenario`` (``configs/scenarios/NAME.yaml`` or a path) and any ``ScenarioConfig``
field to override. ``policy_kwargs`` is a mapping, or rl-zoo3's Python form
(``"dict(net_arch=[64, 64], activation_fn=nn.ReLU)"``), which kinetosis reads without evaluating it (literals,
``dict(...)`` and ``nn.<Activation>`` only); leave ``activation_fn`` out for SB3's default (tanh for PPO, ReLU
for SAC), so that the mapping form stays readable by rl-zoo3. rl-zoo3's wrapper, callback, frame-stack and
noise keys are not supported by ``kinetosis train`` (an error names them). Every section is validated by a
frozen pydantic model with ``extra="forbid"``, so a misspelled hyperparameter is an error naming its dotted
path, never a silently ignored keyword. New agent configs (one file per algorithm and env) follow this format.
"""

from __future__ import annotations

import ast
import copy
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Literal

import numpy as np
import torch
from kinetosis.agents.residual import ResidualVecEnv, residual_base
from kinetosis.agents.search import on_route
from kinetosis.envs.bus_bridge import DEFAULT_SCENARIO as BUS_DEFAULT
from kinetosis.envs.car_route import DEFAULT_SCENARIO as CAR_DEFAULT
from kinetosis.envs.config import ConfigError, FrozenModel, read_yaml, resolve_config, validate_mapping
from kinetosis.envs.drive import ScenarioConfig
from kinetosis.envs.drive_env import build_scenario
from kinetosis.envs.reward import REWARD_TERM_UNITS, REWARD_TERMS, RewardWeights
from kinetosis.envs.sb3_vec_env import DriveSB3VecEnv, RouteMixSB3VecEnv, ShardedDriveSB3VecEnv
from pydantic import Field, NonNegativeFloat, PositiveFloat, PositiveInt, model_validator
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback, EvalCallback
from stable_baselines3.common.vec_env import VecEnv, VecMonitor, VecNormalize

ENV_DEFAULTS: dict[str, ScenarioConfig] = {
    "kinetosis/BusBridge-v0": BUS_DEFAULT,
    "kinetosis/CarRoute-v0": CAR_DEFAULT,
}
"""Each env id's default scenario: the base that ``scenario`` and ``scenario_overrides`` modify."""

ACTIVATIONS: dict[str, type[torch.nn.Module]] = {
    "tanh": torch.nn.Tanh,
    "relu": torch.nn.ReLU,
    "elu": torch.nn.ELU,
    "leaky_relu": torch.nn.LeakyReLU,
}


class PolicyKwargs(FrozenModel):
    """``policy_kwargs`` of the SB3 policy (the subset these tasks need, typed)."""

    net_arch: list[int] | dict[Literal["pi", "vf", "qf"], list[int]] = Field(
        [64, 64], description="hidden layer widths, shared or per network (pi/vf for PPO, pi/qf for SAC)")
    activation_fn: Literal["tanh", "relu", "elu", "leaky_relu"] | None = Field(
        None, description="hidden activation; None: SB3's default for the algorithm (tanh for PPO, ReLU for SAC)")
    log_std_init: float | None = Field(None, description="initial log standard deviation of the Gaussian policy")
    ortho_init: bool | None = Field(None, description="orthogonal initialisation (PPO only)")

    def to_sb3(self) -> dict[str, Any]:
        """The keyword dict SB3 expects (activation as a torch module class; unset entries left out)."""
        kwargs: dict[str, Any] = {"net_arch": self.net_arch}
        if self.activation_fn is not None:
            kwargs["activation_fn"] = ACTIVATIONS[self.activation_fn]
        if self.log_std_init is not None:
            kwargs["log_std_init"] = self.log_std_init
        if self.ortho_init is not None:
            kwargs["ortho_init"] = self.ortho_init
        return kwargs


class NormalizeConfig(FrozenModel):
    """``VecNormalize`` settings; its statistics are saved with every checkpoint and frozen for evaluation."""

    norm_obs: bool = True
    norm_reward: bool = True
    clip_obs: PositiveFloat = 10.0
    clip_reward: PositiveFloat = 10.0


class PPOHyperparameters(FrozenModel):
    """Keyword arguments of ``stable_baselines3.PPO`` (names and meanings as SB3's)."""

    learning_rate: PositiveFloat = 3e-4
    n_steps: PositiveInt = Field(512, description="steps per env per rollout; a rollout is n_steps * n_envs")
    batch_size: PositiveInt = 256
    n_epochs: PositiveInt = 10
    gamma: float = Field(0.99, gt=0.0, le=1.0)
    gae_lambda: float = Field(0.95, gt=0.0, le=1.0)
    clip_range: PositiveFloat = 0.2
    ent_coef: NonNegativeFloat = 0.0
    vf_coef: PositiveFloat = 0.5
    max_grad_norm: PositiveFloat = 0.5
    target_kl: PositiveFloat | None = None
    use_sde: bool = False
    sde_sample_freq: int = -1


class SACHyperparameters(FrozenModel):
    """Keyword arguments of ``stable_baselines3.SAC`` (names and meanings as SB3's)."""

    learning_rate: PositiveFloat = 3e-4
    buffer_size: PositiveInt = 300_000
    learning_starts: int = Field(1000, ge=0)
    batch_size: PositiveInt = 256
    tau: float = Field(0.005, gt=0.0, le=1.0)
    gamma: float = Field(0.99, gt=0.0, le=1.0)
    train_freq: PositiveInt = Field(1, description="env steps (of the whole batch) between updates")
    gradient_steps: int = Field(1, description="gradient steps per update; -1: as many as env steps collected")
    ent_coef: str | PositiveFloat = Field("auto", description="a fixed coefficient, 'auto' or 'auto_<initial>'")
    target_update_interval: PositiveInt = 1
    target_entropy: str | float = "auto"
    use_sde: bool = False


class EvalConfig(FrozenModel):
    """The EvalCallback: deterministic actions on a separate env with the training normalisation frozen."""

    freq: PositiveInt = Field(50_000, description="timesteps (all envs together) between evaluations")
    episodes: PositiveInt = Field(4, description="episodes per evaluation, run as one batch")


class ImitationConfig(FrozenModel):
    """A warm start by behaviour cloning before the RL run (``kinetosis.training.imitation``)."""

    controller: str = Field(description="the demonstrator: baseline:NAME[:key=value,...] or optimized:PATH "
                            "(kinetosis.agents.specs), driving the training scenario's own action mode")
    timesteps: PositiveInt = Field(131_072, description="demonstration env steps, all training envs together")
    epochs: PositiveInt = Field(20, description="passes over the demonstration")
    batch_size: PositiveInt = 2048
    learning_rate: PositiveFloat = 1e-3
    rounds: int = Field(0, ge=0, description="DAgger rounds after the first fit (Ross et al. 2011): the policy drives "
                        "timesteps more steps, the demonstrator labels the states it visited, and the policy is fitted "
                        "again on everything gathered")


class ResidualConfig(FrozenModel):
    """The policy's actions as residuals on a scripted controller's (:mod:`kinetosis.agents.residual`)."""

    controller: str = Field(description="the base: baseline:NAME[:key=value,...] or optimized:PATH "
                            "(kinetosis.agents.specs), driving the training scenario's own action mode")
    scale: float = Field(0.5, gt=0.0, le=2.0, description="policy action ±1 adds ± this to the base action (action "
                         "units; the sum is clipped to [−1, 1]); 0.5 is what the learning benchmark ran (T1-residual)")


class AgentConfig(FrozenModel):
    """One training run: algorithm, env scenario, vector size, budget, policy, normalisation, hyperparameters."""

    algo: Literal["ppo", "sac"]
    env: Literal["kinetosis/BusBridge-v0", "kinetosis/CarRoute-v0"]
    scenario: str | None = Field(None, description="scenario name (configs/scenarios) or path; None: the env's "
                                 "default scenario")
    scenario_overrides: dict[str, Any] = Field(default_factory=dict,
                                               description="ScenarioConfig fields replaced (validated)")
    seed: int = Field(0, ge=0)
    n_envs: PositiveInt = 8
    shards: PositiveInt | None = Field(None, description="step the training env in this many worker processes "
                                       "(envs/sharded_env.py, to the same bits); None: in the training process. "
                                       "It pays for large batches only (README, Performance)")
    n_timesteps: PositiveInt = Field(description="total env steps over all envs")
    policy: Literal["MlpPolicy"] = "MlpPolicy"
    policy_kwargs: PolicyKwargs = PolicyKwargs()
    normalize: NormalizeConfig | None = NormalizeConfig()
    hyperparameters: dict[str, Any] = Field(default_factory=dict, description="PPO or SAC keyword arguments")
    eval: EvalConfig = EvalConfig()
    checkpoint_freq: PositiveInt = Field(50_000, description="timesteps between checkpoints (at rollout starts)")
    stagger_seconds: NonNegativeFloat = Field(
        0.0, description="training env only: drive this long with the speed-limit driver before training, restarting "
        "env i's episode at a random point of it, so the N episodes start spread along the route (DriveSB3VecEnv "
        "stagger_steps) [s]; about one episode's length spreads them over the whole route")
    torch_threads: PositiveInt = Field(1, description="torch CPU threads (1 keeps runs bit-reproducible and "
                                       "leaves the cores to the simulation)")
    imitate: ImitationConfig | None = Field(None, description="clone a scripted controller's actions into the policy "
                                            "before the RL run (a new run only; rl-zoo3 ignores it)")
    train_routes: list[str] = Field(default_factory=list, description="training env only: more routes (configs/routes) "
                                    "besides the scenario's own, the n_envs split evenly over all of them (the own "
                                    "route first); each route's reward reference is its own speed-limit drive. "
                                    "Evaluation stays on the scenario's route")
    residual: ResidualConfig | None = Field(None, description="the policy's actions are added to a scripted "
                                            "controller's, in training and wherever the run is evaluated; its "
                                            "action network starts at zero, so the run starts as the controller")

    @model_validator(mode="after")
    def _consistent(self) -> AgentConfig:
        if self.imitate is not None and self.residual is not None:
            raise ValueError("imitate and residual cannot be combined: a residual policy starts as its controller "
                             "(action 0), a clone learns the controller's actions themselves")
        if len(set(self.train_routes)) != len(self.train_routes):
            raise ValueError(f"train_routes {self.train_routes} names a route twice")
        if self.train_routes and self.shards is not None:
            raise ValueError("train_routes and shards cannot be combined (each route is its own batch)")
        if self.n_envs < 1 + len(self.train_routes):
            raise ValueError(f"n_envs {self.n_envs} is fewer than the {1 + len(self.train_routes)} training routes "
                             f"(the scenario's and train_routes)")
        return self

    def typed_hyperparameters(self, where: str = "hyperparameters") -> PPOHyperparameters | SACHyperparameters:
        """The hyperparameters validated against the algorithm's model (typos name their field)."""
        from kinetosis.envs.config import validate_mapping

        model = PPOHyperparameters if self.algo == "ppo" else SACHyperparameters
        return validate_mapping(model, self.hyperparameters, where)

    def scenario_config(self) -> ScenarioConfig:
        """The resolved scenario: the env default, or ``scenario``, with ``scenario_overrides`` applied."""
        return build_scenario(self.scenario, ENV_DEFAULTS[self.env], **self.scenario_overrides)


class KinetosisSection(FrozenModel):
    """The ``kinetosis:`` section of an agent-config file: what rl-zoo3 takes from its command line instead."""

    algo: Literal["ppo", "sac"]
    seed: int = Field(0, ge=0)
    eval: EvalConfig = EvalConfig()
    checkpoint_freq: PositiveInt = Field(50_000, description="timesteps between checkpoints (at rollout starts)")
    torch_threads: PositiveInt = 1
    stagger_seconds: NonNegativeFloat = Field(0.0, description="AgentConfig.stagger_seconds (rl-zoo3 has none)")
    shards: PositiveInt | None = Field(None, description="AgentConfig.shards (rl-zoo3 has none)")
    imitate: ImitationConfig | None = Field(None, description="AgentConfig.imitate (rl-zoo3 has none)")
    train_routes: list[str] = Field(default_factory=list, description="AgentConfig.train_routes (rl-zoo3 has none)")
    residual: ResidualConfig | None = Field(None, description="AgentConfig.residual (rl-zoo3 has none)")


ZOO_SECTION_KEYS = ("env_kwargs", "n_envs", "n_timesteps", "policy", "policy_kwargs", "normalize")
"""Keys of an env section that are not algorithm keywords (rl-zoo3's meaning)."""

ZOO_UNSUPPORTED_KEYS = ("env_wrapper", "vec_env_wrapper", "frame_stack", "callback", "monitor_kwargs", "noise_type",
                        "noise_std", "replay_buffer_class", "replay_buffer_kwargs")
"""rl-zoo3 keys that ``kinetosis train`` does not implement (an error, never silently ignored)."""

_ACTIVATION_CLASSES = {module.__name__: name for name, module in ACTIVATIONS.items()}


def _zoo_expression(text: str, where: str) -> Any:
    """rl-zoo3's Python form of a mapping (``"dict(net_arch=[64, 64], activation_fn=nn.ReLU)"``), read safely.

    Only literals, ``dict(...)`` with keywords, lists, tuples and ``nn.<Activation>`` (also ``th.nn.``,
    ``torch.nn.``) are accepted; an activation becomes its name in :data:`ACTIVATIONS`. Nothing is evaluated.
    """

    def value(node: ast.AST) -> Any:
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "dict" and not node.args:
            return {keyword.arg: value(keyword.value) for keyword in node.keywords}
        if isinstance(node, ast.Dict):
            return {value(key): value(item) for key, item in zip(node.keys, node.values, strict=True)}
        if isinstance(node, (ast.List, ast.Tuple)):
            return [value(item) for item in node.elts]
        if isinstance(node, ast.Attribute) and node.attr in _ACTIVATION_CLASSES and ast.unparse(node.value) in (
                "nn", "th.nn", "torch.nn"):
            return _ACTIVATION_CLASSES[node.attr]
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            return -value(node.operand)
        if isinstance(node, ast.Constant):
            return node.value
        raise ConfigError(f"{where}: {ast.unparse(node)!r} in {text!r} is not supported; use literals, dict(...) "
                          f"and nn.{'/'.join(_ACTIVATION_CLASSES)}")

    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError as error:
        raise ConfigError(f"{where}: {text!r} is not a Python expression ({error.msg})") from None
    return value(tree.body)


def agent_config_from_mapping(document: Any, where: str) -> AgentConfig:
    """An :class:`AgentConfig` from the file format of the module docstring (errors name ``where`` and the key)."""
    if isinstance(document, dict) and "algo" in document:  # run folders written before the rl-zoo3 format
        config = validate_mapping(AgentConfig, document, where)
        config.typed_hyperparameters(f"{where}: hyperparameters")
        return config
    if not isinstance(document, dict):
        raise ConfigError(f"{where}: an agent config is a mapping of an env id (and 'kinetosis') to its settings")
    env_ids = [key for key in document if key != "kinetosis"]
    if len(env_ids) != 1 or env_ids[0] not in ENV_DEFAULTS:
        raise ConfigError(f"{where}: needs exactly one env section, one of {', '.join(ENV_DEFAULTS)}, besides "
                          f"'kinetosis'; found {', '.join(map(repr, env_ids)) or 'none'}")
    env_id = env_ids[0]
    section = document[env_id]
    if not isinstance(section, dict):
        raise ConfigError(f"{where}: {env_id}: must be a mapping of settings")
    unsupported = [key for key in section if key in ZOO_UNSUPPORTED_KEYS]
    if unsupported:
        raise ConfigError(f"{where}: {env_id}: {', '.join(unsupported)} not supported by kinetosis train")
    if "kinetosis" not in document:
        raise ConfigError(f"{where}: no 'kinetosis' section (algo, seed, eval, checkpoint_freq, torch_threads)")
    extra = validate_mapping(KinetosisSection, document["kinetosis"], f"{where}: kinetosis")
    env_kwargs = dict(section.get("env_kwargs") or {})
    policy_kwargs = section.get("policy_kwargs", {})
    if isinstance(policy_kwargs, str):
        policy_kwargs = _zoo_expression(policy_kwargs, f"{where}: {env_id}.policy_kwargs")
    normalize = section.get("normalize", False)
    if isinstance(normalize, str):
        normalize = _zoo_expression(normalize, f"{where}: {env_id}.normalize")
    normalize = {} if normalize is True else None if normalize in (False, None) else normalize
    hyperparameters = {key: item for key, item in section.items() if key not in ZOO_SECTION_KEYS}
    config = validate_mapping(AgentConfig, {
        "algo": extra.algo, "env": env_id, "scenario": env_kwargs.pop("scenario", None),
        "scenario_overrides": env_kwargs, "seed": extra.seed, "n_envs": section.get("n_envs", 1),
        "n_timesteps": section.get("n_timesteps"), "policy": section.get("policy", "MlpPolicy"),
        "policy_kwargs": policy_kwargs, "normalize": normalize, "hyperparameters": hyperparameters,
        "eval": extra.eval, "checkpoint_freq": extra.checkpoint_freq, "torch_threads": extra.torch_threads,
        "stagger_seconds": extra.stagger_seconds, "shards": extra.shards, "imitate": extra.imitate,
        "train_routes": extra.train_routes, "residual": extra.residual,
    }, f"{where}: {env_id}")
    config.typed_hyperparameters(f"{where}: {env_id}")
    return config


def agent_config_mapping(config: AgentConfig) -> dict[str, Any]:
    """The file form of ``config`` (the module docstring's format; :func:`agent_config_from_mapping` inverts it)."""
    policy = config.policy_kwargs.model_dump(exclude_none=True)
    if "activation_fn" in policy:  # rl-zoo3 needs the class: its Python form (kinetosis reads it without eval)
        entries = [f"{key}={policy[key]!r}" for key in policy if key != "activation_fn"]
        module = ACTIVATIONS[policy["activation_fn"]].__name__
        policy = f"dict({', '.join([*entries, f'activation_fn=nn.{module}'])})"
    section: dict[str, Any] = {}
    env_kwargs = {**({"scenario": config.scenario} if config.scenario is not None else {}),
                  **config.scenario_overrides}
    if env_kwargs:
        section["env_kwargs"] = env_kwargs
    section.update({"n_envs": config.n_envs, "n_timesteps": config.n_timesteps, "policy": config.policy,
                    "policy_kwargs": policy})
    if config.normalize is not None:
        section["normalize"] = config.normalize.model_dump()
    section.update(config.hyperparameters)
    return {config.env: section, "kinetosis": {
        "algo": config.algo, "seed": config.seed, "eval": config.eval.model_dump(),
        "checkpoint_freq": config.checkpoint_freq, "torch_threads": config.torch_threads,
        "stagger_seconds": config.stagger_seconds, **({"shards": config.shards} if config.shards else {}),
        **({"imitate": config.imitate.model_dump()} if config.imitate is not None else {}),
        **({"train_routes": list(config.train_routes)} if config.train_routes else {}),
        **({"residual": config.residual.model_dump()} if config.residual is not None else {})}}


def load_agent_config(name_or_path: str | Path) -> AgentConfig:
    """An agent config from ``configs/agents/NAME.yaml`` or a path (format: the module docstring)."""
    path = resolve_config(name_or_path, "agents")
    return agent_config_from_mapping(read_yaml(path), str(path))


def make_vec_env(config: AgentConfig, scenario: ScenarioConfig, n_envs: int, seed: int,
                 normalize_training: bool = True, stagger: bool = False, shards: int | None = None,
                 routes: Sequence[str] = ()) -> VecEnv:
    """The batched drive env for SB3: ``DriveSB3VecEnv`` → ``VecMonitor`` → ``VecNormalize`` (if configured).

    ``stagger`` applies the config's ``stagger_seconds`` (the training env; never an evaluation env). With
    ``shards`` = K the batch runs in K worker processes (``ShardedDriveSB3VecEnv``, the same bits). With ``routes``
    (the training env's ``train_routes``) the N envs are split evenly over the scenario's route and these, each
    route one batch (``RouteMixSB3VecEnv``; env i still seeded ``seed + i``). With the config's ``residual`` the
    batch is wrapped in ``ResidualVecEnv`` (its controller for ``scenario``), below the monitor.
    """
    stagger_steps = round(config.stagger_seconds / scenario.policy_dt) if stagger else 0
    if routes:
        scenarios = [scenario, *(on_route(scenario, route) for route in routes)]
        sizes = [len(rows) for rows in np.array_split(np.arange(n_envs), len(scenarios))]
        starts = np.cumsum([0, *sizes[:-1]])
        batch = RouteMixSB3VecEnv([DriveSB3VecEnv(part, size, seed=seed + int(start), env_id=config.env,
                                                  stagger_steps=stagger_steps)
                                   for part, size, start in zip(scenarios, sizes, starts, strict=True)])
    elif shards is None:
        batch = DriveSB3VecEnv(scenario, n_envs, seed=seed, env_id=config.env, stagger_steps=stagger_steps)
    else:
        batch = ShardedDriveSB3VecEnv(scenario, n_envs, shards, seed=seed, stagger_steps=stagger_steps)
    if config.residual is not None:
        batch = ResidualVecEnv(batch, residual_base(config.residual.controller, scenario), config.residual.scale)
    env: VecEnv = VecMonitor(batch)
    if config.normalize is not None:
        hyper = config.typed_hyperparameters()
        env = VecNormalize(env, training=normalize_training, gamma=hyper.gamma,
                           **config.normalize.model_dump())
        if not normalize_training:
            env.norm_reward = False  # evaluation reports the scenario's own return
    return env


def make_model(config: AgentConfig, env: VecEnv, tensorboard_log: str | None = None,
               verbose: int = 0) -> BaseAlgorithm:
    """A fresh PPO or SAC model on ``env`` with the config's policy, hyperparameters and seed; with a ``residual``
    its action mean starts at exactly zero (the last layer's weights and bias; PPO's ``action_net``, SAC's
    ``actor.mu``), so the policy starts as its controller and exploration (log_std) is around it."""
    hyper = config.typed_hyperparameters().model_dump()
    algorithm = PPO if config.algo == "ppo" else SAC
    model = algorithm(config.policy, env, policy_kwargs=config.policy_kwargs.to_sb3(), seed=config.seed,
                      tensorboard_log=tensorboard_log, verbose=verbose, device="cpu", **hyper)
    if config.residual is not None:
        last = model.actor.mu if config.algo == "sac" else model.policy.action_net
        with torch.no_grad():
            last.weight.zero_()
            last.bias.zero_()
    return model


def load_model(algo: Literal["ppo", "sac"], path: str | Path, env: VecEnv | None = None) -> BaseAlgorithm:
    """A saved PPO or SAC model (``model.zip``), on the CPU.

    With ``env``, the model keeps its saved last observation instead of resetting the env
    (``force_reset=False``), so a checkpoint's env state continues where it was.
    """
    algorithm = PPO if algo == "ppo" else SAC
    return algorithm.load(str(path), env=env, device="cpu", force_reset=False)


def tag_unit(unit: str) -> str:
    """A unit as TensorBoard tags allow it (letters, digits, ``_-./``): ``m²/s³`` -> ``m2_per_s3``."""
    return (unit.replace("²", "2").replace("³", "3").replace("^", "").replace(" ", "_").replace("/", "_per_")
            .replace("%", "percent"))


MSDV_TAG_UNIT = "m_per_s1.5"
"""MSDV's unit, m/s^1.5, in tag form."""


class DriveTermsCallback(BaseCallback):
    """Log the reward terms, raw and weighted, and each occupant's MSDV, per rollout and per episode.

    Long episodes (1200 s = 12 000 steps) rarely end within a short run, so besides the episode values the
    callback logs every rollout window (PPO: each rollout; off-policy algorithms: every ``window`` timesteps,
    written at once, as SB3 writes their logs only when an episode ends):

    * ``terms_raw_per_step/<term>_<unit>``: the term's mean per env-step over the window, in its physical unit
      per 0.1-s policy step (:data:`~kinetosis.envs.reward.REWARD_TERM_UNITS`: ``msdv_m2_per_s3`` is the MSDV²
      increment in m²/s³);
    * ``terms_weighted_per_step/<term>``: the same times its weight, in reward units; they add up to the mean
      reward per step;
    * ``msdv_so_far_m_per_s1.5/<occupant>``: the MSDV (Wf, the scenario's ``msdv_axes``) of each env's current
      episode at the window's end, mean over the envs;
    * per episode (means over the episodes that ended since the last write): ``episode_terms_raw/<term>_<unit>``
      (episode sums), ``episode_terms_weighted/<term>`` and ``episode_msdv_m_per_s1.5/<occupant>`` (final MSDV).

    Per step it only gathers the terms of ``infos`` into one array; the weighted values are the weights times
    the raw ones (the reward is linear in the terms), computed when written.

    Parameters
    ----------
    occupant_names
        Names of the occupants, in the order of ``info["msdv"]``.
    weights
        The scenario's reward weights.
    window
        Fewest timesteps (all envs together) per rollout record; 0 records every rollout.
    write
        Write the logger after each rollout record (for off-policy algorithms, whose rollouts SB3 does not write).
    """

    def __init__(self, occupant_names: tuple[str, ...], weights: RewardWeights, window: int = 0,
                 write: bool = False) -> None:
        super().__init__()
        self.occupant_names = occupant_names
        self.weights = np.array([getattr(weights, name) for name in REWARD_TERMS])
        self.window = window
        self.write = write
        self._raw_tags = [f"{name}_{tag_unit(REWARD_TERM_UNITS[name])}" for name in REWARD_TERMS]
        self._episode: np.ndarray | None = None  # (n_envs, T) sums of the running episodes
        self._window_sum = np.zeros(len(REWARD_TERMS))
        self._window_steps = 0
        self._last_msdv: list[np.ndarray] = []

    def _on_step(self) -> bool:
        infos = self.locals["infos"]
        values = np.array([[info["reward_terms"][name] for name in REWARD_TERMS] for info in infos])
        if self._episode is None:
            self._episode = np.zeros_like(values)
        self._episode += values
        self._window_sum += values.sum(axis=0)
        self._window_steps += len(infos)
        self._last_msdv = [info["msdv"] for info in infos]
        for i in np.flatnonzero(self.locals["dones"]):
            for tag, name, value, weight in zip(self._raw_tags, REWARD_TERMS, self._episode[i], self.weights,
                                                strict=True):
                self.logger.record_mean(f"episode_terms_raw/{tag}", float(value))
                self.logger.record_mean(f"episode_terms_weighted/{name}", float(weight * value))
            self._episode[i] = 0.0
            for name, value in zip(self.occupant_names, np.atleast_1d(infos[i]["msdv"]), strict=True):
                self.logger.record_mean(f"episode_msdv_{MSDV_TAG_UNIT}/{name}", float(value))
        return True

    def _on_rollout_end(self) -> None:
        if self._window_steps == 0 or self._window_steps < self.window:
            return
        mean = self._window_sum / self._window_steps
        for tag, name, value, weight in zip(self._raw_tags, REWARD_TERMS, mean, self.weights, strict=True):
            self.logger.record(f"terms_raw_per_step/{tag}", float(value))
            self.logger.record(f"terms_weighted_per_step/{name}", float(weight * value))
        so_far = np.mean([np.atleast_1d(value) for value in self._last_msdv], axis=0)
        for name, value in zip(self.occupant_names, so_far, strict=True):
            self.logger.record(f"msdv_so_far_{MSDV_TAG_UNIT}/{name}", float(value))
        self._window_sum[:] = 0.0
        self._window_steps = 0
        if self.write:
            self.logger.dump(self.num_timesteps)


class ReseededEvalCallback(EvalCallback):
    """SB3's EvalCallback, with the eval env reseeded before every evaluation, a state that a checkpoint keeps,
    and ``evaluations.npz`` replaced whole.

    Every evaluation then scores the same episodes (same roads, wind and deck motion), so the best model
    is picked on the policy, not on the draw, and a resumed run evaluates exactly as an uninterrupted one.
    :meth:`state` and :meth:`restore` carry the best mean reward and the evaluation history across a resume.
    SB3 writes ``evaluations.npz`` in place; here it writes it beside, under a hidden folder, and each
    evaluation's file is renamed over ``<log_path>/evaluations.npz``, so a crash never leaves half a file.
    With ``evaluate_at_start`` a run that starts from step 0 is evaluated before its first step too (a warm-started
    policy: the best model is then never worse, on these episodes, than the policy it started from).
    """

    def __init__(self, eval_env: VecEnv, eval_seed: int, log_path: str | None = None,
                 evaluate_at_start: bool = False, **kwargs: Any) -> None:
        self.final_log = None if log_path is None else Path(log_path) / "evaluations.npz"
        partial = None if log_path is None else str(Path(log_path) / ".partial")
        super().__init__(eval_env, log_path=partial, **kwargs)
        self.eval_seed = eval_seed
        self.evaluate_at_start = evaluate_at_start

    def _on_training_start(self) -> None:
        super()._on_training_start()
        if self.evaluate_at_start and self.num_timesteps == 0 and not self.evaluations_timesteps:
            self.n_calls = 0  # 0 is a multiple of eval_freq: one evaluation (log, best model) of the starting policy
            self._on_step()

    def _on_step(self) -> bool:
        evaluating = self.eval_freq > 0 and self.n_calls % self.eval_freq == 0
        if evaluating:
            self.eval_env.seed(self.eval_seed)
        result = super()._on_step()
        if evaluating and self.final_log is not None:
            os.replace(f"{self.log_path}.npz", self.final_log)
        return result

    _STATE = ("best_mean_reward", "last_mean_reward", "evaluations_timesteps", "evaluations_results",
              "evaluations_length", "evaluations_successes")

    def state(self) -> dict[str, Any]:
        """The best mean reward so far, the last one and the evaluation history (copies)."""
        return {name: copy.deepcopy(getattr(self, name)) for name in self._STATE}

    def restore(self, state: dict[str, Any]) -> None:
        """Continue from :meth:`state` (a resumed run's evaluations extend the history it had)."""
        for name in self._STATE:
            setattr(self, name, copy.deepcopy(state[name]))
