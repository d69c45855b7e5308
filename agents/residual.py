"""Residual policies: a trained policy that corrects a scripted controller instead of replacing it.

The env receives ``clip(u_c(o) + scale · a, −1, 1)``, where ``u_c(o)`` is the scripted controller's action for
the observation and ``a`` the policy's (residual policy learning: Silver, Allen, Tenenbaum and Kaelbling 2018,
"Residual policy learning", arXiv:1812.06298; Johannink et al. 2019, "Residual reinforcement learning for robot
control", ICRA). With ``a = 0`` the vehicle drives exactly as the controller does, on every route, so the policy
only has to learn where to depart from it; a behaviour clone instead has to learn the controller's whole action
map, which it reproduces on the states it was taught only (README, learning benchmark, T1-residual).

:class:`ResidualVecEnv` is the training side, an SB3 ``VecEnvWrapper`` on the simulation batch (under
``VecMonitor`` and ``VecNormalize``, so the controller reads raw observations); :class:`ResidualController`
the evaluation side, any :class:`~kinetosis.agents.controllers.Controller` (a loaded :class:`SB3Policy`) plus
the controller. Both are built from an agent config's ``residual`` section
(:class:`~kinetosis.agents.sb3.ResidualConfig`).
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass

import numpy as np
from kinetosis.agents.controllers import Controller, driving_scenario
from kinetosis.agents.specs import scripted_controller
from kinetosis.envs.config import ConfigError
from kinetosis.envs.drive import ScenarioConfig
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper


def residual_base(spec: str, scenario: ScenarioConfig) -> Controller:
    """The scripted controller of ``spec`` for ``scenario``; it must drive the scenario's own action mode."""
    try:
        controller = scripted_controller(spec, scenario)
    except ConfigError as error:
        raise ConfigError(f"residual.controller: {error}") from None
    if driving_scenario(controller, scenario).action_mode != scenario.action_mode:
        raise ConfigError(f"residual.controller {spec!r} drives action mode {controller.action_mode!r}, not the "
                          f"scenario's {scenario.action_mode!r}: a residual is added to actions of the policy's own "
                          f"action space (e.g. baseline:comfort_anchored)")
    return controller


def combine(base_action: np.ndarray, residual: np.ndarray, scale: float) -> np.ndarray:
    """The env's action: ``clip(base + scale · residual, −1, 1)``, float32 (N, A)."""
    combined = np.asarray(base_action, dtype=np.float64) + scale * np.asarray(residual, dtype=np.float64)
    return np.clip(combined, -1.0, 1.0).astype(np.float32)


class ResidualVecEnv(VecEnvWrapper):
    """A VecEnv whose actions are residuals on ``base``'s actions (module docstring).

    ``base`` acts on the observation the policy last received (the raw one: wrap the simulation batch, below any
    VecNormalize) and is reset with every sub-env's episode. The wrapper, controller state included, pickles with
    the batch, so a training checkpoint resumes it exactly.

    Parameters
    ----------
    venv
        The simulation batch.
    base
        The scripted controller (:func:`residual_base`).
    scale
        Policy action ±1 adds ± ``scale`` to the base action (action units).
    """

    def __init__(self, venv: VecEnv, base: Controller, scale: float) -> None:
        super().__init__(venv)
        self.base = base
        self.scale = float(scale)
        self._observation: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        """Reset the batch and the controller."""
        self._observation = self.venv.reset()
        self.base.reset(self.num_envs)
        return self._observation

    def step_async(self, actions: np.ndarray) -> None:
        """Send base action plus the scaled residual ``actions`` (N, A) to the batch."""
        if self._observation is None:
            raise RuntimeError("ResidualVecEnv: reset() before step()")
        self.venv.step_async(combine(self.base.act(self._observation), actions, self.scale))

    def step_wait(self):
        """Step the batch; the controller restarts for every sub-env whose episode ended (and was reset)."""
        observation, reward, done, infos = self.venv.step_wait()
        if done.any():
            self.base.reset(self.num_envs, mask=done)
        self._observation = observation
        return observation, reward, done, infos

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        state.pop("class_attributes", None)  # VecEnvWrapper's lookup table holds the class's mappingproxy
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self.class_attributes = dict(inspect.getmembers(self.__class__))


@dataclass
class ResidualController:
    """A :class:`Controller` that adds ``scale`` × ``policy``'s action to ``base``'s (module docstring)."""

    policy: Controller
    base: Controller
    scale: float
    name: str = "residual"

    @property
    def action_mode(self) -> str | None:
        """The mode both drive (the policy's)."""
        return getattr(self.policy, "action_mode", None)

    def reset(self, n: int, mask: np.ndarray | None = None) -> None:
        """Reset the policy and the controller (all rows, or the masked ones)."""
        self.policy.reset(n, mask)
        self.base.reset(n, mask)

    def act(self, observation: np.ndarray) -> np.ndarray:
        """Actions (N, A) float32 in [−1, 1]."""
        return combine(self.base.act(observation), self.policy.act(observation), self.scale)
