"""Behaviour cloning as a warm start: the policy learns a scripted controller's actions before its RL run.

``kinetosis train`` calls :func:`imitate` on a new run whose agent config has an ``imitate`` section
(:class:`~kinetosis.agents.sb3.ImitationConfig`): the demonstrator (``baseline:...`` or ``optimized:...``,
:mod:`kinetosis.agents.specs`) drives the training env itself for ``timesteps`` steps (all envs together), so
VecNormalize's statistics warm up on its drive; the policy's deterministic action (PPO: the Gaussian's mean; SAC:
the squashed mean) is then fitted to the demonstrator's actions on the observations normalised with the final
statistics, by mean squared error with Adam over shuffled minibatches. With ``rounds`` > 0 it goes on as DAgger (Ross,
Gordon and Bagnell 2011, "A reduction of imitation learning and structured prediction to no-regret online
learning"): the cloned policy drives ``timesteps`` more steps, the demonstrator rides along and labels every state
it visited (``baseline:comfort_anchored`` reads the env loop's state from the observation, so its labels are right
where the clone, not it, drove), and the policy is fitted again on all the labels so far, so it learns what to do
where its own errors take it. PPO's value function is fitted alongside the first fit, to the demonstration's
discounted returns of the rewards the learner sees (normalised where VecNormalize normalises them; the last steps of
a sub-env's demonstration, whose episode goes on, are counted without a bootstrap), so its first advantages are not
those of a random critic, which would undo the cloned policy; the DAgger drives carry no demonstrator returns, so
the later fits are of the policy only. Everything is seeded by the run's seed, so a run with a warm start is as
reproducible as one without.
"""

from __future__ import annotations

import math

import numpy as np
import torch
from kinetosis.agents.controllers import driving_scenario
from kinetosis.agents.sb3 import ImitationConfig
from kinetosis.agents.specs import scripted_controller
from kinetosis.envs.config import ConfigError
from kinetosis.envs.drive import ScenarioConfig
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.vec_env import VecEnv, VecNormalize
from tqdm.auto import tqdm


def demonstrate(env: VecEnv, settings: ImitationConfig, scenario: ScenarioConfig, progress: bool = False,
                gamma: float | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Drive ``env`` with the demonstrator; returns the raw observations (S, D) it acted on, its actions (S, A) and
    the discounted returns (S,) from each step with ``gamma`` (zeros without one), in step-major order.

    Each sub-env's episodes run on through the env's own resets (the demonstrator's rows restart with them).
    """
    observations, actions, rewards, dones = _drive(env, settings, scenario, None, progress)
    returns = np.zeros(rewards.shape)
    if gamma is not None:
        following = np.zeros(env.num_envs)
        for t in range(len(rewards) - 1, -1, -1):  # G_t = r_t + γ G_{t+1}, restarting where an episode ended
            following = rewards[t] + gamma * np.where(dones[t], 0.0, following)
            returns[t] = following
    return observations, actions, returns.reshape(-1)


def relabel(env: VecEnv, model: BaseAlgorithm, settings: ImitationConfig, scenario: ScenarioConfig,
            progress: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Drive ``env`` with ``model``'s deterministic policy for ``settings.timesteps`` steps; returns the raw
    observations it visited (S, D) and the demonstrator's actions there (S, A), the demonstrator riding along."""
    observations, labels, _, _ = _drive(env, settings, scenario, model, progress)
    return observations, labels


def _drive(env: VecEnv, settings: ImitationConfig, scenario: ScenarioConfig, model: BaseAlgorithm | None,
           progress: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``settings.timesteps`` steps of ``env`` (all sub-envs together) driven by ``model``'s deterministic policy, or
    by the demonstrator where ``model`` is None, the demonstrator labelling every step: the raw observations (S, D)
    and its actions (S, A), step-major, and the rewards and dones (T, N)."""
    controller = scripted_controller(settings.controller, scenario)
    if driving_scenario(controller, scenario).action_mode != scenario.action_mode:
        raise ConfigError(f"imitate.controller {settings.controller!r} drives action mode "
                          f"{controller.action_mode!r}, not the scenario's {scenario.action_mode!r}: a policy can "
                          f"only clone actions of its own action space (e.g. baseline:comfort_anchored)")
    n = env.num_envs
    normalized = isinstance(env, VecNormalize)
    observation = env.reset()
    controller.reset(n)
    observations, labels, rewards, dones = [], [], [], []
    for _ in tqdm(range(math.ceil(settings.timesteps / n)), desc="demonstration" if model is None else "DAgger drive",
                  unit="step", disable=not progress):
        raw = env.get_original_obs() if normalized else observation
        label = controller.act(raw)
        observations.append(np.array(raw, dtype=np.float32))
        labels.append(label)
        action = label if model is None else model.predict(observation, deterministic=True)[0]
        observation, reward, done, _ = env.step(action)
        rewards.append(reward)
        dones.append(done)
        if done.any():
            controller.reset(n, mask=done)
    return np.concatenate(observations), np.concatenate(labels), np.array(rewards), np.array(dones)


def _deterministic_action(model: BaseAlgorithm, observation: torch.Tensor) -> torch.Tensor:
    """The policy's action without exploration noise, differentiable in its parameters."""
    if hasattr(model, "actor"):  # SAC: the tanh-squashed mean
        return model.actor(observation, deterministic=True)
    return model.policy.get_distribution(observation).distribution.mean  # PPO: the Gaussian's mean


def imitate(model: BaseAlgorithm, env: VecEnv, settings: ImitationConfig, scenario: ScenarioConfig, seed: int,
            progress: bool = False) -> dict[str, float]:
    """Fit ``model``'s policy to the demonstrator's actions (module docstring); returns what it did: the labelled
    steps and the mean squared action error over them before the first fit and after the last."""
    critic = not hasattr(model, "actor")  # PPO: its value function too
    raw, target, returns = demonstrate(env, settings, scenario, progress, model.gamma if critic else None)
    generator = torch.Generator().manual_seed(seed)
    normalize = env.normalize_obs if isinstance(env, VecNormalize) else (lambda values: values)
    before = _fit(model, normalize(raw), target, returns if critic else None, settings, generator, progress)
    for _ in range(settings.rounds):
        visited, labels = relabel(env, model, settings, scenario, progress)
        raw, target = np.concatenate([raw, visited]), np.concatenate([target, labels])
        _fit(model, normalize(raw), target, None, settings, generator, progress)
    after = _action_error(model, _tensor(model, normalize(raw)), _tensor(model, target))
    return {"demonstration_steps": float(len(target)), "action_mse_before": before, "action_mse_after": after}


def _tensor(model: BaseAlgorithm, values: np.ndarray) -> torch.Tensor:
    return torch.as_tensor(values, dtype=torch.float32, device=model.policy.device)


def _action_error(model: BaseAlgorithm, observation: torch.Tensor, target: torch.Tensor) -> float:
    with torch.no_grad():
        return float(torch.mean((_deterministic_action(model, observation) - target) ** 2))


def _fit(model: BaseAlgorithm, observation: np.ndarray, target: np.ndarray, returns: np.ndarray | None,
         settings: ImitationConfig, generator: torch.Generator, progress: bool) -> float:
    """``settings.epochs`` passes of Adam on the mean squared action error (plus the critic's on ``returns``, where
    given); returns the action error before."""
    observation, target = _tensor(model, observation), _tensor(model, target)
    values = None if returns is None else _tensor(model, returns)
    before = _action_error(model, observation, target)
    parameters = model.actor.parameters() if hasattr(model, "actor") else model.policy.parameters()
    optimizer = torch.optim.Adam(parameters, lr=settings.learning_rate)
    model.policy.set_training_mode(True)
    for _ in tqdm(range(settings.epochs), desc="imitation", unit="epoch", disable=not progress):
        order = torch.randperm(len(target), generator=generator)
        for start in range(0, len(target), settings.batch_size):
            batch = order[start:start + settings.batch_size].to(model.policy.device)
            loss = torch.mean((_deterministic_action(model, observation[batch]) - target[batch]) ** 2)
            if values is not None:
                loss = loss + torch.mean((model.policy.predict_values(observation[batch])[:, 0] - values[batch]) ** 2)
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
    model.policy.set_training_mode(False)
    return before
