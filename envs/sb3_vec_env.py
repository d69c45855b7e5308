"""stable-baselines3 ``VecEnv`` over the batched drive simulation (kept apart so envs import without torch).

SB3 expects same-step autoreset: when sub-environment ``i`` ends, ``step_wait`` returns the first
observation of its next episode, with the last one in ``infos[i]["terminal_observation"]`` and
``infos[i]["TimeLimit.truncated"]`` telling a time-cap truncation from a termination (``envs/same_step.py``).
:class:`DriveSB3VecEnv` steps the batch in this process; :class:`ShardedDriveSB3VecEnv` in K worker processes
(``envs/sharded_env.py``), to the same bits.

There are no separate sub-environment objects, so :meth:`DriveSB3VecEnv.get_attr` and
:meth:`DriveSB3VecEnv.env_method` answer for each sub-environment what a ``gym.make`` env of the same scenario
would: the attributes in :data:`SUB_ENV_ATTRIBUTES` and the methods in :data:`SUB_ENV_METHODS`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from kinetosis.envs.drive import DriveSimulation, ScenarioConfig
from kinetosis.envs.drive_env import action_space, check_render_mode, observation_space
from kinetosis.envs.render import DriveRenderer
from kinetosis.envs.same_step import SameStep, check_stagger_steps, info_rows, reset_all, seed_roots, stagger, step_same
from kinetosis.envs.sharded_env import (
    ShardPool,
    call_simulation_method,
    gather_info,
    set_simulation_attribute,
    simulation_attribute,
)
from stable_baselines3.common.vec_env.base_vec_env import VecEnv


class DriveSB3VecEnv(VecEnv):
    """N episodes of one scenario as an SB3 ``VecEnv`` (one batched simulation, no subprocesses).

    Parameters
    ----------
    config
        The scenario.
    num_envs
        N.
    seed
        Seeds of the sub-environments' episode sequences: an int gives env i ``seed + i`` (as a Gymnasium
        vector env would), a sequence one seed per env; None draws fresh entropy.
    env_id
        The registered id the scenario belongs to (what ``get_attr("spec")`` describes); None: no spec.
    render_mode
        None or ``"rgb_array"``: :meth:`get_images` (and SB3's ``render``) then give each sub-environment's frame.
    stagger_steps
        0, or W > 0: every :meth:`reset` then drives the batch W policy steps with the speed-limit driver
        (:meth:`~kinetosis.envs.drive.DriveSimulation.baseline_action`) and restarts env i's episode at step W − k_i,
        k_i drawn uniformly from 0..W − 1 (env i's own seed sequence), so that the episodes returned are k_i steps
        old: spread along the route rather than all at its start (:func:`~kinetosis.envs.same_step.stagger`). For
        training: every rollout then sees the whole route instead of one stretch of it for all N envs at once.
    """

    def __init__(self, config: ScenarioConfig, num_envs: int, seed: int | Sequence[int | None] | None = None,
                 env_id: str | None = None, render_mode: str | None = None, stagger_steps: int = 0) -> None:
        self.stagger_steps = check_stagger_steps(stagger_steps)
        self.config = config
        self.env_id = env_id
        self.render_mode = check_render_mode(render_mode, ("rgb_array",))
        self.simulation = DriveSimulation(config, int(num_envs))
        self._renderer: DriveRenderer | None = None
        super().__init__(int(num_envs), observation_space(self.simulation), action_space(config))
        self._roots = seed_roots(seed, self.num_envs)
        self._actions: np.ndarray | None = None

    def reset(self) -> np.ndarray:
        """Start every sub-environment's next episode (seeds set by :meth:`seed` restart the sequences)."""
        observation, info = reset_all(self.simulation, self._roots, self._seeds)
        if self.stagger_steps:
            observation, info = stagger(self.simulation, self._roots, self.stagger_steps)
        self._reset_seeds()
        self.reset_infos = info_rows(info, self.num_envs)
        return observation

    def step_async(self, actions: np.ndarray) -> None:
        """Store the actions for :meth:`step_wait`."""
        self._actions = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)

    def step_wait(self):
        """Step the batch; sub-environments that end are reset in the same call."""
        step = step_same(self.simulation, self._roots, self._actions)
        return step.observation, step.reward, step.done, step.infos()

    def close(self) -> None:
        """Nothing to release (no subprocesses)."""

    def get_images(self) -> list[np.ndarray | None]:
        """Each sub-environment's RGB frame (H, W, 3) uint8 (``render_mode="rgb_array"``), else Nones."""
        if self.render_mode is None:
            return [None] * self.num_envs
        if self._renderer is None:
            self._renderer = DriveRenderer(self.simulation)
        return [self._renderer.frame(i) for i in range(self.num_envs)]

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        """A sub-environment attribute (:data:`SUB_ENV_ATTRIBUTES`), once per selected sub-environment."""
        if attr_name not in SUB_ENV_ATTRIBUTES:
            raise AttributeError(f"DriveSB3VecEnv sub-environments have no attribute {attr_name!r}; they answer "
                                 f"{', '.join(SUB_ENV_ATTRIBUTES)}")
        value = getattr(self, SUB_ENV_ATTRIBUTES[attr_name])
        return [value for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        """Sub-environments share one batch: their attributes cannot be set one by one."""
        raise AttributeError(f"cannot set {attr_name!r}: the sub-environments of a DriveSB3VecEnv are one batched "
                             f"simulation; make a new env with another scenario instead")

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list[Any]:
        """Call a sub-environment method (:data:`SUB_ENV_METHODS`) for each selected sub-environment."""
        if method_name not in SUB_ENV_METHODS:
            raise AttributeError(f"DriveSB3VecEnv sub-environments have no method {method_name!r}; they answer "
                                 f"{', '.join(SUB_ENV_METHODS)}")
        indices = list(self._get_indices(indices))
        if method_name == "render":
            frames = self.get_images()
            return [frames[i] for i in indices]
        if method_name == "get_wrapper_attr":
            return self.get_attr(*method_args, indices=indices, **method_kwargs)
        return [None for _ in indices]  # close: nothing to release per sub-environment

    @property
    def spec(self) -> gym.envs.registration.EnvSpec | None:
        """The registered spec of ``env_id`` with this scenario as its ``scenario`` keyword (None without an id)."""
        if self.env_id is None:
            return None
        registered = gym.spec(self.env_id)
        return dataclasses.replace(registered, kwargs={**registered.kwargs, "scenario": self.config})

    @property
    def scenario(self) -> ScenarioConfig:
        """The scenario every sub-environment runs."""
        return self.config

    @property
    def single_metadata(self) -> dict[str, Any]:
        """A sub-environment's metadata, as a ``gym.make`` env of the scenario has it."""
        return {"render_modes": ["rgb_array"], "render_fps": 1.0 / self.config.policy_dt}

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        """No sub-environment is wrapped (there are no separate sub-environment objects)."""
        return [False for _ in self._get_indices(indices)]


SUB_ENV_ATTRIBUTES: dict[str, str] = {
    "render_mode": "render_mode",
    "spec": "spec",
    "metadata": "single_metadata",
    "scenario": "scenario",
    "observation_space": "observation_space",
    "action_space": "action_space",
}
"""Sub-environment attribute name -> the property of :class:`DriveSB3VecEnv` that answers it (same for all)."""

SUB_ENV_METHODS = ("render", "get_wrapper_attr", "close")
"""Sub-environment methods :meth:`DriveSB3VecEnv.env_method` calls (``get_wrapper_attr`` reads an attribute)."""


class ShardedDriveSB3VecEnv(VecEnv):
    """N episodes of one scenario as an SB3 ``VecEnv``, stepped by K worker processes (``envs/sharded_env.py``).

    Behaves as :class:`DriveSB3VecEnv` to the bit (same-step reset, env i seeded ``seed + i``); vehicle i lives
    in worker ``i mod K``. ``get_attr``, ``set_attr`` and ``env_method`` reach the simulation of the worker that
    holds each selected sub-environment (its shard of the batch). It pickles, as ``kinetosis train``'s
    checkpoints need: the workers' batches are pickled, and unpickling starts new workers that continue from them.
    :meth:`close` stops the workers and unlinks the shared memory.

    Parameters
    ----------
    config, num_envs, seed, stagger_steps
        As for :class:`DriveSB3VecEnv` (``seed`` an int or None); each worker staggers its own vehicles, to the
        same bits.
    shards
        K worker processes (1 ≤ K ≤ N).
    start_method
        ``"forkserver"`` (default) or ``"spawn"``.
    """

    def __init__(self, config: ScenarioConfig, num_envs: int, shards: int, seed: int | None = None,
                 start_method: str = "forkserver", stagger_steps: int = 0) -> None:
        self.stagger_steps = check_stagger_steps(stagger_steps)
        self.config = config
        self.shards = int(shards)
        self.start_method = start_method
        seeds = [None if seed is None else int(seed) + i for i in range(int(num_envs))]
        self.pool = ShardPool("sb3", config, int(num_envs), self.shards, False, seeds, start_method)
        super().__init__(int(num_envs), *self.pool.spaces)
        self._actions: np.ndarray | None = None

    @property
    def worker_pids(self) -> list[int]:
        """The worker processes' ids, shard 0 first."""
        return self.pool.pids

    def reset(self) -> np.ndarray:
        """Start every sub-environment's next episode (seeds set by :meth:`seed` restart the sequences)."""
        seeds = list(self._seeds)
        self.pool.request("reset", [(seeds[k::self.shards], self.stagger_steps) for k in range(self.shards)])
        self._reset_seeds()
        self.reset_infos = info_rows(gather_info(self.pool, at_reset=True), self.num_envs)
        return self.pool.arrays["observation"].copy()

    def step_async(self, actions: np.ndarray) -> None:
        """Store the actions for :meth:`step_wait`."""
        self._actions = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)

    def step_wait(self):
        """Step the batch in the workers; sub-environments that end are reset in the same call."""
        self.pool.step(self._actions, self.config.action_mode)
        arrays = self.pool.arrays
        step = SameStep(arrays["observation"].copy(), arrays["reward"].copy(), arrays["done"].copy(),
                        arrays["time_limit"].copy(), arrays["terminal_observation"],
                        gather_info(self.pool, at_reset=False))
        return step.observation, step.reward, step.done, step.infos()

    def close(self) -> None:
        """Stop the workers and unlink the shared memory."""
        self.pool.close()

    def _by_shard(self, indices) -> dict[int, list[int]]:
        """The selected global indices grouped by the worker holding them: {shard: [global index, ...]}."""
        chosen: dict[int, list[int]] = {}
        for i in self._get_indices(indices):
            chosen.setdefault(i % self.shards, []).append(i)
        return chosen

    render_mode = None
    spec = None

    @property
    def scenario(self) -> ScenarioConfig:
        """The scenario every sub-environment runs."""
        return self.config

    @property
    def single_metadata(self) -> dict[str, Any]:
        """A sub-environment's metadata (a sharded env does not render)."""
        return {"render_modes": [], "render_fps": 1.0 / self.config.policy_dt}

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        """A sub-environment attribute (:data:`SUB_ENV_ATTRIBUTES`, as :class:`DriveSB3VecEnv` answers them), else
        the simulation attribute of the worker holding each selected sub-environment."""
        if attr_name in SUB_ENV_ATTRIBUTES:
            value = getattr(self, SUB_ENV_ATTRIBUTES[attr_name])
            return [value for _ in self._get_indices(indices)]
        values = {k: self.pool.request_one(k, "call", simulation_attribute, (attr_name,), {})
                  for k in self._by_shard(indices)}
        return [values[i % self.shards] for i in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        """Set the simulation attribute in the workers holding the selected sub-environments."""
        for k in self._by_shard(indices):
            self.pool.request_one(k, "call", set_simulation_attribute, (attr_name, value), {})

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list[Any]:
        """Call a simulation method once per selected sub-environment, in the worker holding it."""
        values: dict[int, Any] = {}
        for k, chosen in self._by_shard(indices).items():
            results = self.pool.request_one(k, "call", call_simulation_method,
                                            (method_name, len(chosen), method_args, method_kwargs), {})
            values.update(zip(chosen, results, strict=True))
        return [values[i] for i in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        """No sub-environment is wrapped (there are no separate sub-environment objects)."""
        return [False for _ in self._get_indices(indices)]

    def __getstate__(self) -> dict[str, Any]:
        state = {key: value for key, value in self.__dict__.items() if key != "pool"}
        state["shard_states"] = self.pool.states()
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        shard_states = state.pop("shard_states")
        self.__dict__.update(state)
        self.pool = ShardPool("sb3", self.config, self.num_envs, self.shards, False, [None] * self.num_envs,
                              self.start_method, shard_states)


class RouteMixSB3VecEnv(VecEnv):
    """Several drive batches side by side as one SB3 ``VecEnv``: sub-environments 0..n_0−1 are the first part's,
    the next n_1 the second's, and so on; each part steps its own batched simulation, to the same bits as it would
    alone. For training on several scenarios at once (``AgentConfig.train_routes``: the same vehicle, observation and
    actions on other routes).

    Parameters
    ----------
    parts
        The batches (:class:`DriveSB3VecEnv`), with equal observation and action spaces. :meth:`seed` seeds
        sub-environment i with ``seed + i`` over all parts, as a single env would.
    """

    def __init__(self, parts: Sequence[DriveSB3VecEnv]) -> None:
        if not parts:
            raise ValueError("RouteMixSB3VecEnv needs at least one part")
        first = parts[0]
        for part in parts[1:]:
            if part.observation_space != first.observation_space or part.action_space != first.action_space:
                raise ValueError(f"RouteMixSB3VecEnv: route {part.scenario.route!r} gives observation space "
                                 f"{part.observation_space} and action space {part.action_space}, route "
                                 f"{first.scenario.route!r} {first.observation_space} and {first.action_space}: the "
                                 f"parts must share vehicle, observation and action mode")
        self.parts = list(parts)
        self._bounds = np.cumsum([0] + [part.num_envs for part in self.parts])
        super().__init__(int(self._bounds[-1]), first.observation_space, first.action_space)
        self._actions: np.ndarray | None = None

    def _split(self, values: Sequence[Any]) -> list[Sequence[Any]]:
        return [values[start:stop] for start, stop in zip(self._bounds[:-1], self._bounds[1:], strict=True)]

    def _located(self, indices) -> list[tuple[DriveSB3VecEnv, int]]:
        """(part, index within it) of each selected sub-environment."""
        located = []
        for i in self._get_indices(indices):
            j = int(np.searchsorted(self._bounds, i, side="right")) - 1
            located.append((self.parts[j], int(i - self._bounds[j])))
        return located

    def reset(self) -> np.ndarray:
        """Start every sub-environment's next episode (seeds set by :meth:`seed` go to the parts' sub-envs)."""
        observations, self.reset_infos = [], []
        for part, seeds in zip(self.parts, self._split(self._seeds), strict=True):
            part._seeds = list(seeds)
            observations.append(part.reset())
            self.reset_infos += part.reset_infos
        self._reset_seeds()
        return np.concatenate(observations)

    def step_async(self, actions: np.ndarray) -> None:
        """Store the actions for :meth:`step_wait`."""
        self._actions = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, -1)

    def step_wait(self):
        """Step every part; sub-environments that end are reset in the same call."""
        steps = [part.step(actions) for part, actions in zip(self.parts, self._split(self._actions), strict=True)]
        observation, reward, done, infos = zip(*steps, strict=True)
        return (np.concatenate(observation), np.concatenate(reward), np.concatenate(done),
                [info for part_infos in infos for info in part_infos])

    def close(self) -> None:
        """Close every part."""
        for part in self.parts:
            part.close()

    def get_images(self) -> list[np.ndarray | None]:
        """Each sub-environment's RGB frame (its part's ``render_mode``)."""
        return [image for part in self.parts for image in part.get_images()]

    def get_attr(self, attr_name: str, indices=None) -> list[Any]:
        """A sub-environment attribute (:data:`SUB_ENV_ATTRIBUTES`), from the part that holds it."""
        return [part.get_attr(attr_name, [i])[0] for part, i in self._located(indices)]

    def set_attr(self, attr_name: str, value: Any, indices=None) -> None:
        """As :meth:`DriveSB3VecEnv.set_attr`: not possible."""
        self.parts[0].set_attr(attr_name, value)

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list[Any]:
        """A sub-environment method (:data:`SUB_ENV_METHODS`), called on the part that holds it."""
        return [part.env_method(method_name, *method_args, indices=[i], **method_kwargs)[0]
                for part, i in self._located(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        """No sub-environment is wrapped."""
        return [False for _ in self._get_indices(indices)]

    @property
    def scenario(self) -> ScenarioConfig:
        """The first part's scenario (each sub-environment's: ``get_attr("scenario")``)."""
        return self.parts[0].scenario
