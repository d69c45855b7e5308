"""Episode rollouts of any :class:`~kinetosis.agents.controllers.Controller` and the best-constant-speed search.

:func:`run_episodes` drives K episodes with the native vector env (``DriveVectorEnv``) in batches of
``num_envs``; episode ``k`` is seeded with its own seed, so it is the same episode whatever the batch size
(the env seeds vehicle ``i`` of ``reset(seed=[...])`` with its list entry, and every draw of a vehicle comes
from its own generators). :func:`best_constant_speed` runs every speed × seed pair in one batch.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from kinetosis.agents.controllers import Controller, driving_scenario, make_baseline
from kinetosis.envs.drive import ScenarioConfig
from kinetosis.envs.drive_env import DriveVectorEnv, build_scenario
from kinetosis.envs.reward import RewardReference, RewardWeights
from tqdm.auto import tqdm

TRUNCATED = "time_limit"
"""Reason recorded for an episode that hit ``max_episode_seconds`` (the env's own reasons name failures)."""


@dataclass(frozen=True)
class Episodes:
    """Per-episode results of :func:`run_episodes`; arrays with a leading axis K (episodes, in seed order).

    ``msdv`` and ``comfort_rms`` are the final values per occupant (K, M) [m/s^1.5, m/s²]; ``energy`` the final
    energy books [J] (traction, regenerated, friction, net); ``reward_terms`` the per-episode sums of each
    reward term (before weighting, in the env's units).
    """

    seeds: np.ndarray
    returns: np.ndarray
    lengths: np.ndarray  # policy steps
    travel_time: np.ndarray  # [s]
    distance: np.ndarray  # route position at the end [m]
    reasons: np.ndarray  # "route_end", a failure name, or TRUNCATED
    msdv: np.ndarray
    comfort_rms: np.ndarray
    energy: dict[str, np.ndarray]
    reward_terms: dict[str, np.ndarray]
    occupants: tuple[str, ...]

    def __len__(self) -> int:
        return len(self.seeds)

    @property
    def completed(self) -> np.ndarray:
        """(K,) True where the episode reached the route's end."""
        return self.reasons == "route_end"


def make_vector_env(env: str | ScenarioConfig, num_envs: int, **overrides: Any) -> DriveVectorEnv:
    """The native vector env of an env id (with ``ScenarioConfig`` field overrides) or of a scenario."""
    if isinstance(env, ScenarioConfig):
        if overrides:
            raise ValueError(f"overrides {sorted(overrides)} are only taken with an env id; change the scenario "
                             f"itself instead (ScenarioConfig.model_copy or build_scenario)")
        return DriveVectorEnv(env, num_envs)
    vector_env = gym.make_vec(env, num_envs=num_envs, **overrides)
    if not isinstance(vector_env, DriveVectorEnv):
        raise ValueError(f"{env!r} is not a kinetosis drive env (its vector form is {type(vector_env).__name__})")
    return vector_env


def _episode_seeds(seed: int | Sequence[int], n_episodes: int) -> np.ndarray:
    if isinstance(seed, (int, np.integer)):
        return np.arange(n_episodes, dtype=np.int64) + int(seed)
    seeds = np.asarray(list(seed), dtype=np.int64)
    if seeds.shape != (n_episodes,):
        raise ValueError(f"seed must be an int or one seed per episode ({n_episodes}), got {len(seeds)}")
    return seeds


def run_episodes(controller: Controller, env: str | ScenarioConfig, n_episodes: int, seed: int | Sequence[int],
                 num_envs: int | None = None, progress: bool = False, **overrides: Any) -> Episodes:
    """Run ``n_episodes`` episodes of ``controller`` and return their results.

    Parameters
    ----------
    controller
        Any :class:`Controller` built for this scenario; it sees batches of ``num_envs`` rows.
    env
        An env id (``"kinetosis/BusBridge-v0"``, ``"kinetosis/CarRoute-v0"``) or a ``ScenarioConfig``.
    n_episodes
        K ≥ 1.
    seed
        Seed of episode 0 (episode k gets seed + k) or one seed per episode.
    num_envs
        Batch size (default: all K episodes in one batch).
    progress
        Show a tqdm bar of policy steps.
    **overrides
        ``ScenarioConfig`` field overrides with an env id (e.g. ``max_episode_seconds=60``).
    """
    if int(n_episodes) != n_episodes or n_episodes < 1:
        raise ValueError(f"n_episodes must be a whole number >= 1, got {n_episodes}")
    seeds = _episode_seeds(seed, int(n_episodes))
    batch = len(seeds) if num_envs is None else int(num_envs)
    if not 1 <= batch <= len(seeds):
        raise ValueError(f"num_envs must lie in 1..n_episodes ({len(seeds)}), got {num_envs}")
    vector_env = make_vector_env(env, batch, **overrides)
    scenario = driving_scenario(controller, vector_env.config)
    if scenario is not vector_env.config:  # a baseline drives the raw-control twin of the scenario's action mode
        vector_env.close()
        vector_env = DriveVectorEnv(scenario, batch)
    simulation = vector_env.simulation
    rounds = [seeds[start:start + batch] for start in range(0, len(seeds), batch)]
    max_steps = int(np.ceil(vector_env.config.max_episode_seconds / vector_env.config.policy_dt))
    parts = []
    try:
        with tqdm(total=len(rounds) * max_steps, disable=not progress, desc=controller.name, unit="step") as bar:
            for round_seeds in rounds:
                # a short last round fills its spare rows with repeats of its first seed; they are dropped
                padded = np.concatenate([round_seeds, np.full(batch - len(round_seeds), round_seeds[0])])
                round_end = bar.n + max_steps
                parts.append(_run_round(controller, vector_env, padded, bar)[:len(round_seeds)])
                bar.update(max(0, round_end - bar.n))  # a round that ended early counts as done
    finally:
        vector_env.close()
    rows = [row for part in parts for row in part]
    return Episodes(
        seeds=seeds,
        returns=np.array([r["return"] for r in rows]),
        lengths=np.array([r["length"] for r in rows], dtype=np.int64),
        travel_time=np.array([r["length"] for r in rows]) * vector_env.config.policy_dt,
        distance=np.array([r["info"]["position"] for r in rows]),
        reasons=np.array([r["reason"] for r in rows], dtype=object),
        msdv=np.array([r["info"]["msdv"] for r in rows]),
        comfort_rms=np.array([r["info"]["comfort_rms"] for r in rows]),
        energy={key: np.array([r["info"]["energy"][key] for r in rows]) for key in rows[0]["info"]["energy"]},
        reward_terms={key: np.array([r["terms"][key] for r in rows]) for key in rows[0]["terms"]},
        occupants=simulation.occupant_names,
    )


def _run_round(controller: Controller, vector_env: DriveVectorEnv, seeds: np.ndarray, bar) -> list[dict[str, Any]]:
    """One batch of episodes from a reset until every row has ended; one record per row."""
    n = vector_env.num_envs
    observation, _ = vector_env.reset(seed=[int(s) for s in seeds])
    controller.reset(n)
    running = np.ones(n, dtype=bool)
    returns = np.zeros(n)
    lengths = np.zeros(n, dtype=np.int64)
    term_sums: dict[str, np.ndarray] = {}
    records: list[dict[str, Any] | None] = [None] * n
    while running.any():
        action = controller.act(observation)
        observation, reward, terminated, truncated, info = vector_env.step(action)
        bar.update(1)
        returns += np.where(running, reward, 0.0)
        lengths += running
        for key, value in info["reward_terms"].items():
            if key.startswith("_"):  # Gymnasium's "_key" masks
                continue
            term_sums[key] = term_sums.get(key, np.zeros(n)) + np.where(running, value, 0.0)
        ended = running & (terminated | truncated)
        for i in np.flatnonzero(ended):
            reason = info["termination_reason"][i] if terminated[i] else TRUNCATED
            records[i] = {
                "return": float(returns[i]), "length": int(lengths[i]), "reason": str(reason),
                "info": {"position": float(info["position"][i]), "msdv": info["msdv"][i].copy(),
                         "comfort_rms": info["comfort_rms"][i].copy(),
                         "energy": {key: float(value[i]) for key, value in info["energy"].items()
                                    if not key.startswith("_")}},
                "terms": {key: float(value[i]) for key, value in term_sums.items()},
            }
        running &= ~ended
    return records


# ---------------------------------------------------------------------------------------------- search
METRICS: dict[str, tuple[Callable[[Episodes], np.ndarray], str]] = {
    "return": (lambda e: e.returns, "max"),
    "msdv": (lambda e: e.msdv.max(axis=1), "min"),  # worst occupant [m/s^1.5]
    "comfort_rms": (lambda e: e.comfort_rms.max(axis=1), "min"),  # worst occupant [m/s²]
    "travel_time": (lambda e: e.travel_time, "min"),  # [s]
    "energy": (lambda e: e.energy["net"], "min"),  # [J]
}
"""Search metrics: per-episode value and whether the best is the largest ("max") or the smallest ("min")."""


@dataclass(frozen=True)
class SpeedSearch:
    """The table of :func:`best_constant_speed`: one row per speed, means over the seeds."""

    speeds_kmh: np.ndarray  # (S,)
    table: dict[str, np.ndarray]  # metric name → (S,) mean over seeds; "completed": share of seeds finishing
    metric: str
    best_speed_kmh: float
    episodes: Episodes  # all S × seeds episodes, speed-major

    def rows(self) -> list[dict[str, float]]:
        """The table as one dict per speed (for printing or CSV)."""
        return [{"speed_kmh": float(v), **{k: float(c[i]) for k, c in self.table.items()}}
                for i, v in enumerate(self.speeds_kmh)]


def best_constant_speed(scenario: ScenarioConfig, speeds_kmh: Sequence[float] = range(36, 109, 6),
                        seeds: Sequence[int] = (0,), metric: str = "return", max_batch: int | None = None,
                        progress: bool = True, **params: Any) -> SpeedSearch:
    """Evaluate the constant-speed baseline at each speed on ``scenario`` and pick the best by ``metric``.

    All speeds × seeds run as one vector-env batch (N = len(speeds_kmh) · len(seeds)) unless ``max_batch``
    caps it (then in chunks of whole speeds). Table values are means over the seeds; the best speed is the
    arg-max (or arg-min, :data:`METRICS`) of the metric's column among the speeds at which every seed reached
    the route's end (among all speeds if none did).

    Parameters
    ----------
    scenario
        The scenario to drive.
    speeds_kmh
        Candidate speeds [km/h].
    seeds
        Episode seeds, the same for every speed.
    metric
        A key of :data:`METRICS`.
    max_batch
        Largest vector-env batch (default: all in one).
    progress
        Show a tqdm bar.
    **params
        Other constant-speed parameters (``speed_gain``, ``regen_share``).
    """
    if metric not in METRICS:
        raise ValueError(f"metric must be one of {', '.join(METRICS)}, got {metric!r}")
    speeds = np.asarray(list(speeds_kmh), dtype=np.float64)
    seeds = np.asarray(list(seeds), dtype=np.int64)
    if speeds.size == 0 or seeds.size == 0:
        raise ValueError("speeds_kmh and seeds must each hold at least one value")
    per_chunk = len(speeds) if max_batch is None else max(1, int(max_batch) // len(seeds))
    parts = []
    for start in range(0, len(speeds), per_chunk):
        chunk = speeds[start:start + per_chunk]
        row_speeds = np.repeat(chunk, len(seeds))  # speed-major rows: speed i, seed j → row i·len(seeds) + j
        controller = make_baseline("constant_speed", scenario, speed_kmh=tuple(row_speeds), **params)
        parts.append(run_episodes(controller, scenario, len(row_speeds), np.tile(seeds, len(chunk)),
                                  progress=progress))
    episodes = _concatenate(parts)
    shape = (len(speeds), len(seeds))
    table = {name: value(episodes).reshape(shape).mean(axis=1) for name, (value, _) in METRICS.items()}
    table["completed"] = episodes.completed.reshape(shape).mean(axis=1)
    # candidates: speeds at which every seed reached the route's end (a crash is short, cheap and quick),
    # all speeds if none did
    finishing = table["completed"] == 1.0
    candidates = np.flatnonzero(finishing) if finishing.any() else np.arange(len(speeds))
    column = table[metric][candidates]
    best = int(candidates[np.argmax(column) if METRICS[metric][1] == "max" else np.argmin(column)])
    return SpeedSearch(speeds, table, metric, float(speeds[best]), episodes)


def _concatenate(parts: list[Episodes]) -> Episodes:
    if len(parts) == 1:
        return parts[0]
    first = parts[0]
    joined = {name: np.concatenate([getattr(p, name) for p in parts])
              for name in ("seeds", "returns", "lengths", "travel_time", "distance", "reasons", "msdv", "comfort_rms")}
    return Episodes(**joined,
                    energy={k: np.concatenate([p.energy[k] for p in parts]) for k in first.energy},
                    reward_terms={k: np.concatenate([p.reward_terms[k] for p in parts]) for k in first.reward_terms},
                    occupants=first.occupants)


def route_length(scenario: ScenarioConfig) -> float:
    """The length of ``scenario``'s route [m] (its road-class override changes no geometry)."""
    from kinetosis.envs.world.route import load_route

    return float(load_route(scenario.route).length)


def reward_reference(scenario: ScenarioConfig, seeds: Sequence[int] = tuple(range(1000, 1020)),
                     progress: bool = False) -> RewardReference:
    """The speed-limit driver's mean episode sums on ``scenario``: where a reward preset's prices become weights.

    The driver drives the raw-control twin of the scenario's mode (as every baseline), so the reference does not
    depend on the reward or the action mode.
    """
    # the reference's own weights: any (the sums do not depend on them) with the presets' worst-occupant rule
    scenario = scenario.model_copy(update={"reward": RewardWeights(), "reward_preset": None, "reward_reference": None})
    episodes = run_episodes(make_baseline("speed_limit", scenario), scenario, len(seeds), list(seeds),
                            progress=progress)
    if not np.all(episodes.completed):
        raise ValueError(f"reward reference: the speed-limit driver did not finish every episode "
                         f"({', '.join(sorted(set(episodes.reasons) - {'route_end'}))}); raise max_episode_seconds")
    # the reference drives the whole route (checked above): its distance is the route's length
    return RewardReference(travel_time=float(episodes.travel_time.mean()), distance=route_length(scenario),
                           msdv_squared=float(episodes.reward_terms["msdv"].mean()),
                           comfort_dose=float(episodes.reward_terms["comfort"].mean()))


def on_route(scenario: ScenarioConfig, route: str) -> ScenarioConfig:
    """``scenario`` on another route (``configs/routes`` name or path); where it prices its reward with a preset,
    the preset's reference drive is measured on that route (:func:`reward_reference`), so a second there is worth
    what it is worth on the scenario's own route relative to its reference. The reference drives the whole route
    (its episodes may take up to an hour), whatever ``max_episode_seconds`` caps the scenario's own episodes at."""
    moved = build_scenario(scenario, scenario, route=route)
    if moved.reward_preset is not None:
        whole = moved.model_copy(update={"max_episode_seconds": max(moved.max_episode_seconds, 3600.0)})
        moved = moved.model_copy(update={"reward_reference": reward_reference(whole)})
    return moved
